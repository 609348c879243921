//! The edit stack: layers saved in the scene file, replayed in order from the scene's own
//! trajectory, switched off, re-tuned and bound to an object; `latte apply` and `latte record`
//! replay it.

mod common;

use common::*;
use latte_core::layers::{self, Layer, ReplayCache};
use latte_core::pipeline::{Engine, Pipeline};
use latte_core::scene::Scene;
use latte_core::trajectory::Trajectory;

fn field_layer(command: &str, locality: f64) -> Layer {
    Layer::new(command, Engine::Field, locality)
}

fn max_gap(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.len(), b.len());
    a.waypoints
        .iter()
        .zip(&b.waypoints)
        .map(|(p, q)| {
            let (p, q) = (p.to_array(), q.to_array());
            (0..4).map(|c| (p[c] - q[c]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

fn tabletop_with(edits: Vec<Layer>) -> Scene {
    Scene {
        edits,
        ..scene("tabletop")
    }
}

#[test]
fn layers_chain_and_a_disabled_layer_is_as_if_it_were_not_there() {
    let pipeline = Pipeline::new(encoder(), None).unwrap();
    let first = field_layer("stay further away from the laptop", 0.6);
    let second = field_layer("go slower near the glass", 0.5);
    let one = tabletop_with(vec![first.clone()]);
    let two = tabletop_with(vec![first.clone(), second.clone()]);
    let r1 = layers::replay(&pipeline, &one, None, &mut ReplayCache::default()).unwrap();
    let r2 = layers::replay(&pipeline, &two, None, &mut ReplayCache::default()).unwrap();
    // The second layer starts from the first one's result.
    let e2 = r2.edits[1].as_ref().unwrap();
    assert!(max_gap(&e2.original, &r1.result) < 1e-12);
    assert!(
        max_gap(&r2.result, &r1.result) > 1e-3,
        "the second layer changed nothing"
    );
    let off = tabletop_with(vec![
        first.clone(),
        Layer {
            enabled: false,
            ..second.clone()
        },
    ]);
    let r_off = layers::replay(&pipeline, &off, None, &mut ReplayCache::default()).unwrap();
    assert!(r_off.edits[1].is_none());
    assert!(max_gap(&r_off.result, &r1.result) < 1e-12);
    // Reordered: both still act, on a different input, so the result differs.
    let swapped = tabletop_with(vec![second, first]);
    let r_swapped = layers::replay(&pipeline, &swapped, None, &mut ReplayCache::default()).unwrap();
    assert_eq!(r_swapped.edits.iter().flatten().count(), 2);
}

#[test]
fn re_tuning_one_layer_recomputes_it_and_reuses_the_ones_before() {
    let pipeline = Pipeline::new(encoder(), None).unwrap();
    let mut cache = ReplayCache::default();
    let mut scene = tabletop_with(vec![
        field_layer("stay further away from the laptop", 0.6),
        field_layer("move closer to the cup", 0.3),
    ]);
    let before = layers::replay(&pipeline, &scene, None, &mut cache).unwrap();
    scene.edits[1].locality = 0.9;
    let after = layers::replay(&pipeline, &scene, None, &mut cache).unwrap();
    let (b0, a0) = (
        before.edits[0].as_ref().unwrap(),
        after.edits[0].as_ref().unwrap(),
    );
    assert_eq!(b0.modified, a0.modified);
    assert!(
        max_gap(&before.result, &after.result) > 1e-3,
        "a wider locality must give a different result"
    );
    // The cache gives what a fresh replay gives.
    let fresh = layers::replay(&pipeline, &scene, None, &mut ReplayCache::default()).unwrap();
    assert_eq!(fresh.result, after.result);
}

#[test]
fn strength_scales_the_change_and_a_bound_object_overrides_grounding() {
    let pipeline = Pipeline::new(encoder(), None).unwrap();
    let base = scene("tabletop").trajectory();
    let run = |layer: Layer| {
        let s = tabletop_with(vec![layer]);
        layers::replay(&pipeline, &s, None, &mut ReplayCache::default()).unwrap()
    };
    let full = run(field_layer("stay further away from the laptop", 0.6));
    let none = run(Layer {
        strength: 0.0,
        ..field_layer("stay further away from the laptop", 0.6)
    });
    let half = run(Layer {
        strength: 0.5,
        ..field_layer("stay further away from the laptop", 0.6)
    });
    let moved = |r: &layers::Replay| max_gap(&r.result, &base);
    assert!(
        moved(&none) < 1e-6,
        "strength 0 moved the path by {}",
        moved(&none)
    );
    assert!(moved(&half) > 0.2 * moved(&full) && moved(&half) < 0.8 * moved(&full));
    // The layer's object overrides the one the command names.
    let bound = run(Layer {
        object: Some("glass".into()),
        ..field_layer("stay further away from the glass", 0.6)
    });
    let rebound = run(Layer {
        object: Some("phone".into()),
        ..field_layer("stay further away from the glass", 0.6)
    });
    assert_eq!(bound.edits[0].as_ref().unwrap().referred(), Some("glass"));
    assert_eq!(rebound.edits[0].as_ref().unwrap().referred(), Some("phone"));
    assert!(max_gap(&bound.result, &rebound.result) > 1e-3);
}

#[test]
fn the_edit_stack_round_trips_through_the_scene_file_and_is_checked_on_load() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["ron", "json"] {
        let path = dir.path().join(format!("stack.{ext}"));
        let scene = tabletop_with(vec![
            field_layer("stay further away from the laptop", 0.6),
            Layer {
                strength: 0.75,
                object: Some("cup".into()),
                enabled: false,
                ..Layer::new("go slower near it", Engine::Model, 0.4)
            },
        ]);
        scene.save(&path).unwrap();
        assert_eq!(Scene::load(&path).unwrap().scene, scene, "{ext}");
    }
    let text = std::fs::read_to_string(dir.path().join("stack.ron")).unwrap();
    let bad = text.replace("object: Some(\"cup\")", "object: Some(\"teapot\")");
    assert_ne!(bad, text);
    let bad_path = dir.path().join("bad.ron");
    std::fs::write(&bad_path, bad).unwrap();
    let e = Scene::load(&bad_path).unwrap_err().to_string();
    assert!(
        e.contains("bad.ron") && e.contains("edits[1]") && e.contains("teapot"),
        "{e}"
    );
    let strong = text.replace("strength: 0.75", "strength: 7.0");
    std::fs::write(&bad_path, strong).unwrap();
    let e = Scene::load(&bad_path).unwrap_err().to_string();
    assert!(e.contains("edits[1]") && e.contains("strength 7"), "{e}");
    let blank = text.replace("command: \"go slower near it\"", "command: \"  \"");
    assert_ne!(blank, text);
    std::fs::write(&bad_path, blank).unwrap();
    let e = Scene::load(&bad_path).unwrap_err().to_string();
    assert!(e.contains("edits[1]") && e.contains("empty"), "{e}");
}

#[test]
fn latte_apply_replays_the_stack_and_applies_a_command_on_top() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stack.ron");
    tabletop_with(vec![
        field_layer("stay further away from the laptop", 0.6),
        field_layer("go slower near the glass", 0.5),
    ])
    .save(&path)
    .unwrap();
    let out = run_ok(latte().args(["apply", "--scene"]).arg(&path));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let layers = report["layers"].as_array().unwrap();
    assert_eq!(layers.len(), 2);
    assert_eq!(
        layers[0]["layer"]["command"],
        "stay further away from the laptop"
    );
    assert_eq!(layers[1]["result"]["referred"], "glass");
    assert_eq!(report["modified"], layers[1]["result"]["modified"]);
    // A command goes on top of the stack: its input is the stack's result.
    let out = run_ok(apply_field("move up", &path).args(["--strength", "0.5"]));
    let on_top: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(on_top["original"], report["modified"]);
    // Without a command or a stack there is nothing to do, and the message says what to give.
    let plain = root().join("scenes/tabletop.ron");
    let out = latte()
        .args(["apply", "--scene"])
        .arg(&plain)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("tabletop.ron") && err.contains("--command"),
        "{err}"
    );
}

#[test]
fn latte_record_replays_the_stack_as_steps() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stack.ron");
    tabletop_with(vec![
        field_layer("stay further away from the laptop", 0.6),
        Layer {
            enabled: false,
            ..field_layer("move up", 0.5)
        },
        field_layer("go slower near the glass", 0.5),
    ])
    .save(&path)
    .unwrap();
    let rrd = dir.path().join("stack.rrd");
    let out = run_ok(
        latte()
            .args(["record", "--no-render", "--scene"])
            .arg(&path)
            .arg("--out")
            .arg(&rrd),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("recorded 2 step(s)"), "{err}");
    assert!(
        err.contains("step 1: \"go slower near the glass\""),
        "{err}"
    );
    assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);
}

/// Two objects the command fits alike: the edit says so and offers both; naming one settles it.
#[test]
fn an_ambiguous_object_is_questioned_and_a_bound_one_is_not() {
    let pipeline = Pipeline::new(encoder(), None).unwrap();
    let mut scene = scene("tabletop");
    // Two mugs: "the mug" fits both.
    scene.objects[0].name = "left mug".into();
    scene.objects[1].name = "right mug".into();
    let req = |object| latte_core::pipeline::EditRequest {
        engine: Engine::Field,
        object,
        ..latte_core::pipeline::EditRequest::new(&scene, "stay further away from the mug")
    };
    let edit = pipeline.edit(&req(None)).unwrap();
    let question = edit.object_question().expect("no question for two mugs");
    let offered: Vec<&str> = question
        .iter()
        .map(|(i, _)| edit.object_names[*i].as_str())
        .collect();
    assert!(
        offered.contains(&"left mug") && offered.contains(&"right mug"),
        "{offered:?}"
    );
    assert!(
        edit.warnings.iter().any(|w| w.contains("score alike")),
        "{:?}",
        edit.warnings
    );
    let bound = pipeline.edit(&req(Some("right mug"))).unwrap();
    assert_eq!(bound.referred(), Some("right mug"));
    assert!(!bound.warnings.iter().any(|w| w.contains("score alike")));
}
