//! Shared test fixtures: the sentence encoder and hand-written paraphrases over the example scenes.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::{Arc, OnceLock};

use latte_core::language::{SentenceEncoder, load_sentence_encoder, models};
use latte_core::trajectory::{Waypoint, distance3};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `latte` binary under test.
pub fn latte() -> Command {
    Command::new(env!("CARGO_BIN_EXE_latte"))
}

/// `latte apply --engine field --command COMMAND --scene SCENE`, for more arguments to follow.
pub fn apply_field(command: &str, scene: &std::path::Path) -> Command {
    let mut c = latte();
    c.args([
        "apply",
        "--engine",
        "field",
        "--command",
        command,
        "--scene",
    ])
    .arg(scene);
    c
}

/// Runs `cmd`, which must succeed; a failure shows the command and its standard error.
pub fn run_ok(cmd: &mut Command) -> Output {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{cmd:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

pub fn out_dir(name: &str) -> PathBuf {
    let d = root().join("target").join("test-output").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The sentence encoder; a missing one fails with the command that fetches it.
pub fn encoder() -> Arc<SentenceEncoder> {
    static ENC: OnceLock<Arc<SentenceEncoder>> = OnceLock::new();
    ENC.get_or_init(|| {
        let dir = models::models_dir(None);
        if !models::is_present(&models::SENTENCE_ENCODER, &dir) {
            models::fetch(&dir, false, &())
                .unwrap_or_else(|e| panic!("cannot fetch the sentence encoder: {e:#}"));
        }
        load_sentence_encoder(&dir).unwrap_or_else(|e| panic!("{e:#}"))
    })
    .clone()
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Effect {
    Closer,
    Further,
    Faster,
    Slower,
    Left,
    Right,
    Front,
    Back,
    Up,
    Down,
}

/// (scene, command, referred object, effect): written for this project, using no template words.
pub const PARAPHRASES: &[(&str, &str, Option<&str>, Effect)] = &[
    (
        "tabletop",
        "get nearer to the cup",
        Some("cup"),
        Effect::Closer,
    ),
    (
        "tabletop",
        "hug the glass more tightly",
        Some("glass"),
        Effect::Closer,
    ),
    (
        "tabletop",
        "approach the bottle",
        Some("bottle"),
        Effect::Closer,
    ),
    (
        "tabletop",
        "keep clear of the laptop",
        Some("laptop"),
        Effect::Further,
    ),
    (
        "tabletop",
        "give the phone a wide berth",
        Some("phone"),
        Effect::Further,
    ),
    (
        "tabletop",
        "avoid the glass",
        Some("glass"),
        Effect::Further,
    ),
    (
        "tabletop",
        "steer clear of the bottle",
        Some("bottle"),
        Effect::Further,
    ),
    (
        "tabletop",
        "move in tighter around the cup",
        Some("cup"),
        Effect::Closer,
    ),
    (
        "tabletop",
        "slow down around the glass",
        Some("glass"),
        Effect::Slower,
    ),
    (
        "tabletop",
        "take it easy near the laptop",
        Some("laptop"),
        Effect::Slower,
    ),
    (
        "tabletop",
        "speed up next to the phone",
        Some("phone"),
        Effect::Faster,
    ),
    (
        "tabletop",
        "hurry past the cup",
        Some("cup"),
        Effect::Faster,
    ),
    (
        "tabletop",
        "be careful around the bottle",
        Some("bottle"),
        Effect::Slower,
    ),
    (
        "tabletop",
        "rush by the laptop",
        Some("laptop"),
        Effect::Faster,
    ),
    (
        "tabletop",
        "shift the whole path leftward",
        None,
        Effect::Left,
    ),
    ("tabletop", "move everything higher", None, Effect::Up),
    ("tabletop", "lower the path", None, Effect::Down),
    (
        "tabletop",
        "shift toward the right side",
        None,
        Effect::Right,
    ),
    ("tabletop", "push the route forward", None, Effect::Front),
    ("tabletop", "pull the path backward", None, Effect::Back),
    (
        "room",
        "fly nearer to the lamp",
        Some("lamp"),
        Effect::Closer,
    ),
    (
        "room",
        "keep your distance from the television",
        Some("television"),
        Effect::Further,
    ),
    (
        "room",
        "stay well clear of the plant",
        Some("plant"),
        Effect::Further,
    ),
    (
        "room",
        "swing wide around the sofa",
        Some("sofa"),
        Effect::Further,
    ),
    (
        "room",
        "come in close to the bookcase",
        Some("bookcase"),
        Effect::Closer,
    ),
    (
        "room",
        "brush past the chair",
        Some("chair"),
        Effect::Closer,
    ),
    (
        "room",
        "decelerate near the table",
        Some("table"),
        Effect::Slower,
    ),
    (
        "room",
        "zip quickly past the lamp",
        Some("lamp"),
        Effect::Faster,
    ),
    (
        "room",
        "move gently around the television",
        Some("television"),
        Effect::Slower,
    ),
    (
        "room",
        "pick up the pace near the sofa",
        Some("sofa"),
        Effect::Faster,
    ),
    ("room", "fly higher", None, Effect::Up),
    ("room", "descend a little", None, Effect::Down),
    ("room", "drift rightward", None, Effect::Right),
    ("room", "veer leftward", None, Effect::Left),
    ("room", "move ahead", None, Effect::Front),
    ("room", "retreat backward", None, Effect::Back),
    (
        "floor",
        "get close to the crate",
        Some("crate"),
        Effect::Closer,
    ),
    (
        "floor",
        "give the bucket more room",
        Some("bucket"),
        Effect::Further,
    ),
    (
        "floor",
        "circle wide of the traffic cone",
        Some("traffic cone"),
        Effect::Further,
    ),
    ("floor", "hug the ball", Some("ball"), Effect::Closer),
    (
        "floor",
        "creep past the toolbox slowly",
        Some("toolbox"),
        Effect::Slower,
    ),
    (
        "floor",
        "sprint past the crate",
        Some("crate"),
        Effect::Faster,
    ),
    (
        "floor",
        "crawl near the bucket",
        Some("bucket"),
        Effect::Slower,
    ),
    ("floor", "shift leftward", None, Effect::Left),
    ("floor", "move rightward a bit", None, Effect::Right),
    ("floor", "edge forward", None, Effect::Front),
    (
        "kitchen",
        "get nearer to the kettle",
        Some("kettle"),
        Effect::Closer,
    ),
    (
        "kitchen",
        "keep clear of the knife",
        Some("knife"),
        Effect::Further,
    ),
    (
        "kitchen",
        "avoid the toaster",
        Some("toaster"),
        Effect::Further,
    ),
    ("kitchen", "approach the mug", Some("mug"), Effect::Closer),
    (
        "kitchen",
        "slow down around the kettle",
        Some("kettle"),
        Effect::Slower,
    ),
    (
        "kitchen",
        "speed up near the plate",
        Some("plate"),
        Effect::Faster,
    ),
    (
        "kitchen",
        "be gentle near the teapot",
        Some("teapot"),
        Effect::Slower,
    ),
    ("kitchen", "hurry past the jar", Some("jar"), Effect::Faster),
    (
        "kitchen",
        "move toward the bowl",
        Some("bowl"),
        Effect::Closer,
    ),
    (
        "kitchen",
        "stay well clear of the phone",
        Some("phone"),
        Effect::Further,
    ),
    ("kitchen", "lift the path higher", None, Effect::Up),
    ("kitchen", "drop lower", None, Effect::Down),
    ("kitchen", "slide leftward", None, Effect::Left),
    ("kitchen", "shift rightward", None, Effect::Right),
    (
        "kitchen",
        "take more care near the spoon",
        Some("spoon"),
        Effect::Slower,
    ),
    (
        "kitchen",
        "press in tight to the laptop",
        Some("laptop"),
        Effect::Closer,
    ),
    (
        "kitchen",
        "rush past the bottle",
        Some("bottle"),
        Effect::Faster,
    ),
    (
        "kitchen",
        "keep far from the glass",
        Some("glass"),
        Effect::Further,
    ),
    ("tabletop", "speed everything up", None, Effect::Faster),
    ("room", "take it slowly overall", None, Effect::Slower),
];

/// Written after the field engine's word lists were last changed and never used to tune them:
/// an honest held-out check.
pub const FRESH_PARAPHRASES: &[(&str, &str, Option<&str>, Effect)] = &[
    (
        "tabletop",
        "move near the glass",
        Some("glass"),
        Effect::Closer,
    ),
    (
        "tabletop",
        "stay out of the laptop's way",
        Some("laptop"),
        Effect::Further,
    ),
    (
        "tabletop",
        "take the route around the bottle more widely",
        Some("bottle"),
        Effect::Further,
    ),
    (
        "tabletop",
        "go quicker beside the cup",
        Some("cup"),
        Effect::Faster,
    ),
    (
        "tabletop",
        "ease up when you pass the phone",
        Some("phone"),
        Effect::Slower,
    ),
    (
        "tabletop",
        "nudge the path to the left a bit",
        None,
        Effect::Left,
    ),
    (
        "room",
        "give the lamp some space",
        Some("lamp"),
        Effect::Further,
    ),
    (
        "room",
        "hover close by the plant",
        Some("plant"),
        Effect::Closer,
    ),
    (
        "room",
        "fly past the sofa at a leisurely pace",
        Some("sofa"),
        Effect::Slower,
    ),
    ("room", "climb a bit", None, Effect::Up),
    ("room", "sink toward the floor", None, Effect::Down),
    (
        "floor",
        "keep away from the ball",
        Some("ball"),
        Effect::Further,
    ),
    (
        "floor",
        "skirt the crate closely",
        Some("crate"),
        Effect::Closer,
    ),
    (
        "floor",
        "hurry along near the traffic cone",
        Some("traffic cone"),
        Effect::Faster,
    ),
    ("floor", "veer to the right", None, Effect::Right),
    (
        "kitchen",
        "keep the knife at arm's length",
        Some("knife"),
        Effect::Further,
    ),
    (
        "kitchen",
        "go easy around the teapot",
        Some("teapot"),
        Effect::Slower,
    ),
    ("kitchen", "shave past the jar", Some("jar"), Effect::Closer),
    ("kitchen", "raise the whole path", None, Effect::Up),
    (
        "kitchen",
        "whizz by the toaster",
        Some("toaster"),
        Effect::Faster,
    ),
];

pub fn scene(name: &str) -> latte_core::scene::Scene {
    latte_core::scene::Scene::load(&root().join("scenes").join(format!("{name}.ron")))
        .unwrap()
        .scene
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = v.collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Whether `modified` moved from `original` in the direction `effect` names.
pub fn moved_as_asked(
    effect: Effect,
    original: &[Waypoint],
    modified: &[Waypoint],
    object: Option<[f64; 3]>,
) -> bool {
    let d = |w: &Waypoint, p: [f64; 3]| distance3(w.position, p);
    let delta =
        |f: &dyn Fn(&Waypoint) -> f64| mean(modified.iter().map(f)) - mean(original.iter().map(f));
    let eps = 1e-4;
    match effect {
        Effect::Closer => object.is_some_and(|p| delta(&|w| d(w, p)) < -eps),
        Effect::Further => object.is_some_and(|p| delta(&|w| d(w, p)) > eps),
        Effect::Faster => delta(&|w| w.speed) > eps,
        Effect::Slower => delta(&|w| w.speed) < -eps,
        Effect::Left => delta(&|w| w.position[0]) < -eps,
        Effect::Right => delta(&|w| w.position[0]) > eps,
        Effect::Front => delta(&|w| w.position[1]) > eps,
        Effect::Back => delta(&|w| w.position[1]) < -eps,
        Effect::Up => delta(&|w| w.position[2]) > eps,
        Effect::Down => delta(&|w| w.position[2]) < -eps,
    }
}
