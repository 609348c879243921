//! Arbitrary and mutated bytes through every parser a user's file or text reaches: none may
//! panic, and whatever they accept must be usable. Bounded (proptest's default 256 cases each).

use std::path::Path;

use latte_core::dataset::{GeneratorConfig, generate, read_jsonl, write_jsonl};
use latte_core::pipeline::check_command;
use latte_core::scene::Scene;
use proptest::prelude::*;

fn tabletop() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/tabletop.ron"))
        .unwrap()
}

/// `text` with the bytes in `at..at + len` replaced by `insert` (on char boundaries).
fn mutate(text: &str, at: usize, len: usize, insert: &str) -> String {
    let mut start = at % (text.len() + 1);
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    let mut end = (start + len).min(text.len());
    while !text.is_char_boundary(end) {
        end += 1;
    }
    format!("{}{insert}{}", &text[..start], &text[end..])
}

/// An accepted scene is usable: its trajectory is finite and it saves and loads back equal.
fn accepted_scene_is_usable(scene: &Scene, ext: &str) -> Result<(), TestCaseError> {
    let t = scene.trajectory();
    prop_assert!(t.waypoints.iter().all(|w| w.is_finite()));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(format!("s.{ext}"));
    scene.save(&path).unwrap();
    prop_assert_eq!(&Scene::load(&path).unwrap().scene, scene);
    Ok(())
}

proptest! {
    #[test]
    fn scene_parser_never_panics_on_arbitrary_text(text in any::<String>()) {
        let _ = Scene::parse(&text, Path::new("fuzz.ron"));
        let _ = Scene::parse(&text, Path::new("fuzz.json"));
    }

    #[test]
    fn mutated_scenes_are_rejected_or_usable(
        at in 0usize..4000,
        len in 0usize..12,
        insert in prop_oneof![
            Just(String::new()), Just("NaN".to_string()), Just("-1e308".to_string()),
            Just("inf".to_string()), Just(")".to_string()), Just("(".to_string()),
            Just(",".to_string()), Just("0".to_string()), Just("\"".to_string()),
            "[ -~]{0,6}",
        ],
    ) {
        let text = mutate(&tabletop(), at, len, &insert);
        if let Ok(scene) = Scene::parse(&text, Path::new("fuzz.ron")) {
            accepted_scene_is_usable(&scene, "ron")?;
        }
    }

    #[test]
    fn command_check_never_panics(text in any::<String>()) {
        if let Ok(c) = check_command(&text) {
            prop_assert!(!c.is_empty() && c.chars().count() <= 300);
            prop_assert!(c.chars().any(char::is_alphabetic));
        }
    }

    #[test]
    fn dataset_reader_never_panics_on_arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.jsonl");
        std::fs::write(&path, &bytes).unwrap();
        let _ = read_jsonl(&path);
    }

    #[test]
    fn mutated_datasets_are_rejected_or_finite(
        at in 0usize..20_000,
        len in 0usize..8,
        insert in prop_oneof![Just(String::new()), Just("1e400".to_string()), Just("null".to_string()),
                              Just("]".to_string()), Just("-".to_string()), "[ -~]{0,4}"],
    ) {
        static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
        let text = TEXT.get_or_init(|| {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("d.jsonl");
            write_jsonl(&path, &generate(3, 5, &GeneratorConfig::default(), &|_| {})).unwrap();
            std::fs::read_to_string(path).unwrap()
        });
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.jsonl");
        std::fs::write(&path, mutate(text, at, len, &insert)).unwrap();
        if let Ok(samples) = read_jsonl(&path) {
            for s in samples {
                prop_assert!(s.input_traj.iter().chain(&s.output_traj).all(|w| w.is_finite()));
                prop_assert_eq!(s.input_traj.len(), s.output_traj.len());
            }
        }
    }
}
