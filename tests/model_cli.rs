//! `latte train`, `latte eval` and the shipped model through the command line.

mod common;

use std::process::Command;

use common::*;

fn latte() -> Command {
    let _ = encoder(); // fetches the sentence encoder when missing
    common::latte()
}

fn generate(path: &std::path::Path, n: usize, seed: u64) {
    let st = latte()
        .args([
            "dataset",
            "generate",
            "--samples",
            &n.to_string(),
            "--seed",
            &seed.to_string(),
            "--out",
        ])
        .arg(path)
        .status()
        .unwrap();
    assert!(st.success());
}

/// `latte train --preset small` on `train`/`val` into `out`, batches of 16, with `extra` flags.
fn train_tiny(
    train: &std::path::Path,
    val: &std::path::Path,
    out: &std::path::Path,
    extra: &[&str],
) {
    run_ok(
        latte()
            .args([
                "train",
                "--preset",
                "small",
                "--batch-size",
                "16",
                "--val-samples",
                "32",
            ])
            .args(extra)
            .arg("--data")
            .arg(train)
            .arg("--val")
            .arg(val)
            .arg("--out")
            .arg(out),
    );
}

#[test]
fn train_then_eval_a_tiny_model() {
    let dir = out_dir("train");
    let (train, val) = (dir.join("train.jsonl"), dir.join("val.jsonl"));
    generate(&train, 96, 1);
    generate(&val, 32, 2);
    let model = dir.join("tiny.safetensors");
    let _ = std::fs::remove_file(&model);
    train_tiny(
        &train,
        &val,
        &model,
        &["--minutes", "0.15", "--eval-every", "4"],
    );
    assert!(model.exists() && model.with_extension("json").exists());
    let card: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(model.with_extension("json")).unwrap())
            .unwrap();
    assert!(card["training"]["steps"].as_u64().unwrap() > 0);
    assert_eq!(
        card["sentence_encoder"],
        "sentence-transformers/all-MiniLM-L6-v2"
    );

    let out = run_ok(
        latte()
            .args(["eval", "--json", "--data"])
            .arg(&val)
            .arg("--model")
            .arg(&model),
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = report["rows"].as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["naive", "no-language", "tiny", "tiny kept"]);
    // What `latte apply` keeps of the network's change never puts more of it where the
    // generator changes nothing.
    for (kind, raw) in rows[2]["stray_change"].as_object().unwrap() {
        let kept = rows[3]["stray_change"][kind].as_f64().unwrap();
        assert!(
            kept <= raw.as_f64().unwrap() + 1e-9,
            "{kind}: kept {kept} > raw {raw}"
        );
    }
    for r in rows {
        for k in ["mse", "mae", "dtw", "dfd"] {
            assert!(r["overall"][k].as_f64().unwrap().is_finite());
        }
        assert!(r["by_type"].as_object().unwrap().len() >= 2);
        assert!(r["ms_per_sample"].as_f64().is_some());
    }
    assert!(rows[2]["target_accuracy"].as_f64().unwrap() > 0.9);

    // Fine-tuning starts from the given weights: with a vanishing learning rate the result is
    // the model it started from.
    let tuned = dir.join("tuned.safetensors");
    let _ = std::fs::remove_file(&tuned);
    let init = model.to_str().unwrap();
    train_tiny(
        &train,
        &val,
        &tuned,
        &[
            "--minutes",
            "0.05",
            "--eval-every",
            "2",
            "--lr",
            "1e-12",
            "--init",
            init,
        ],
    );
    let mse = |weights: &std::path::Path| -> f64 {
        let out = run_ok(
            latte()
                .args(["eval", "--json", "--data"])
                .arg(&val)
                .arg("--model")
                .arg(weights),
        );
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        report["rows"][2]["overall"]["mse"].as_f64().unwrap()
    };
    let (before, after) = (mse(&model), mse(&tuned));
    assert!(
        (before - after).abs() <= 1e-3 * before,
        "fine-tuning at lr 1e-12 changed the validation MSE from {before} to {after}"
    );

    // A model of another configuration is refused before any work, naming the flag.
    let out = latte()
        .args(["train", "--preset", "light", "--data"])
        .arg(&train)
        .arg("--val")
        .arg(&val)
        .arg("--init")
        .arg(&model)
        .arg("--out")
        .arg(dir.join("light.safetensors"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--init") && err.contains("configuration"),
        "{err}"
    );
}

#[test]
fn shipped_model_applies_to_every_scene_within_the_constraints() {
    for name in ["tabletop", "room", "floor", "kitchen"] {
        let out = run_ok(
            latte()
                .args([
                    "apply",
                    "--engine",
                    "model",
                    "--command",
                    "go slower near the bottle",
                    "--scene",
                ])
                .arg(root().join(format!("scenes/{name}.ron"))),
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let modified = v["modified"].as_array().unwrap();
        assert_eq!(modified.len(), 40);
        assert_eq!(
            v["modified"][0], v["original"][0],
            "{name}: waypoint 0 moved"
        );
        let scene = scene(name);
        let region = latte_core::constraints::Admissible::from_scene(&scene);
        for w in modified {
            let w: latte_core::trajectory::Waypoint = serde_json::from_value(w.clone()).unwrap();
            assert!(w.is_finite());
            assert!(region.waypoint_ok(&w), "{name}: {w:?} outside K");
        }
    }
}

#[test]
fn intent_eval_scores_each_effect_before_and_after_post_processing() {
    let dir = out_dir("intent");
    let file = dir.join("intent.jsonl");
    std::fs::write(
        &file,
        "{\"text\": \"go to the left\", \"effect\": \"left\"}\n\
         {\"text\": \"stay further away from the {obj}\", \"effect\": \"further\"}\n",
    )
    .unwrap();
    let out = run_ok(
        latte()
            .args(["eval", "--engine", "field", "--json", "--intent"])
            .arg(&file)
            .arg("--scene")
            .arg(root().join("scenes/tabletop.ron")),
    );
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["overall"]["runs"], 2);
    assert_eq!(r["per_effect"]["left"]["modified_as_asked"], 1, "{r}");
    assert_eq!(r["per_effect"]["further"]["predicted_as_asked"], 1, "{r}");
    // A line that names no object for an object effect is refused with its line number.
    std::fs::write(&file, "{\"text\": \"hug it\", \"effect\": \"closer\"}\n").unwrap();
    let bad = latte()
        .args(["eval", "--intent"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("intent.jsonl:1"));
}

/// The shipped model, on the floor scene's crate (which the network that shipped before it
/// got wrong), never moves the path away for "closer".
#[test]
fn the_model_never_acts_against_its_own_reading() {
    use latte_core::intent::{Effect, Outcome, judge};
    use latte_core::pipeline::EditRequest;
    let scene = common::scene("floor");
    let crate_at = position_of(&scene, "crate");
    let pipeline = builtin_pipeline();
    for command in [
        "stay closer to the crate",
        "pass a bit closer to the crate",
        "drive closer to the crate",
        "keep a smaller distance from the crate",
    ] {
        let edit = pipeline.edit(&EditRequest::new(&scene, command)).unwrap();
        for path in [&edit.predicted, &edit.modified] {
            assert_ne!(
                judge(Effect::Closer, &edit.original, path, Some(crate_at)),
                Outcome::Opposite,
                "{command:?} moved away from the crate"
            );
        }
    }
}

/// Both engines read a command with the lexicon first: the model is given the paper's template
/// of that reading and says so, and a complaint moves the path the way it means.
#[test]
fn the_model_is_given_the_template_of_what_the_lexicon_read() {
    use latte_core::intent::{Effect, Outcome, judge};
    use latte_core::pipeline::{EditRequest, Engine};
    let scene = common::scene("tabletop");
    let cup = position_of(&scene, "cup");
    let pipeline = builtin_pipeline();
    let edit = pipeline
        .edit(&EditRequest::new(
            &scene,
            "you are way too close to the cup",
        ))
        .unwrap();
    let understood = edit.understood().unwrap();
    assert!(
        understood.contains("the model was given \"stay much further away from the cup\""),
        "{understood}"
    );
    assert_eq!(
        judge(Effect::Further, &edit.original, &edit.modified, Some(cup)),
        Outcome::AsAsked
    );
    // A ground robot refuses a vertical shift, whichever engine reads it.
    let floor = common::scene("floor");
    for engine in [Engine::Model, Engine::Field] {
        let edit = pipeline
            .edit(&EditRequest {
                engine,
                ..EditRequest::new(&floor, "go up a bit")
            })
            .unwrap();
        assert!(warns(&edit, "drives on the ground"), "{:?}", edit.warnings);
        assert_eq!(
            judge(Effect::Up, &edit.original, &edit.modified, None),
            Outcome::Unmoved
        );
    }
}

/// An object whose name the network never met can turn its change around; it is then asked
/// again under a name it was trained on, and says so: under its own name the network moved the
/// café's path toward the espresso machine for "further".
#[test]
fn an_unseen_name_that_turns_the_network_around_is_given_a_trained_one() {
    use latte_core::intent::{Effect, Outcome, judge};
    use latte_core::pipeline::{EditRequest, STAND_IN_NAME, trained_name};
    assert!(trained_name("Cup") && trained_name(STAND_IN_NAME));
    assert!(!trained_name("espresso machine"));
    let scene = latte_core::scene::Scene::load(&root().join("assets/eval/scenes/cafe.ron"))
        .unwrap()
        .scene;
    let machine = position_of(&scene, "espresso machine");
    let pipeline = builtin_pipeline();
    for (command, effect) in [
        ("keep off the espresso machine", Effect::Further),
        ("get further from the espresso machine", Effect::Further),
    ] {
        let edit = pipeline.edit(&EditRequest::new(&scene, command)).unwrap();
        let understood = edit.understood().unwrap();
        assert!(
            understood.contains(&format!(
                "the model was given \"stay further away from the {STAND_IN_NAME}\", a name from its training for the espresso machine"
            )),
            "{command}: {understood}"
        );
        assert_eq!(
            judge(effect, &edit.original, &edit.modified, Some(machine)),
            Outcome::AsAsked,
            "{command}: {:?}",
            edit.warnings
        );
    }
}

/// "Slow down near the pharmacist": she stands beside the counter, her centre 0.9 m from the
/// arm's path, and the change near her fades out before it reaches the path. Neither engine
/// changes anything noticeable; the edit says so and what to do, and doing it works.
#[test]
fn a_change_that_fades_out_before_the_path_says_to_raise_the_locality() {
    use latte_core::intent::{Effect, Outcome, judge};
    use latte_core::pipeline::{EditRequest, Engine};
    let scene = latte_core::scene::Scene::load(&root().join("assets/eval/scenes/pharmacy.ron"))
        .unwrap()
        .scene;
    let pharmacist = position_of(&scene, "pharmacist");
    let pipeline = builtin_pipeline();
    for engine in [Engine::Model, Engine::Field] {
        let request = EditRequest {
            engine,
            ..EditRequest::new(&scene, "go slower near the pharmacist")
        };
        let edit = pipeline.edit(&request).unwrap();
        let moved = judge(
            Effect::SlowerNear,
            &edit.original,
            &edit.modified,
            Some(pharmacist),
        );
        assert_eq!(moved, Outcome::Unmoved, "{engine:?}");
        assert!(
            warns(&edit, "too small to notice") && warns(&edit, "raise the locality"),
            "{engine:?}: {:?}",
            edit.warnings
        );
        let wider = pipeline
            .edit(&EditRequest {
                locality: 0.9,
                ..request
            })
            .unwrap();
        let moved = judge(
            Effect::SlowerNear,
            &wider.original,
            &wider.modified,
            Some(pharmacist),
        );
        assert_eq!(moved, Outcome::AsAsked, "{engine:?}: {:?}", wider.warnings);
        assert!(!warns(&wider, "too small to notice"), "{engine:?}");
    }
}

#[test]
fn intent_misses_are_listed_only_when_asked_for() {
    let dir = out_dir("intent-misses");
    let file = dir.join("intent.jsonl");
    // The floor scene's robot drives on the ground: "up" cannot move it.
    std::fs::write(&file, "{\"text\": \"go up a bit\", \"effect\": \"up\"}\n").unwrap();
    let run = |extra: &[&str]| {
        let out = run_ok(
            latte()
                .args(["eval", "--engine", "field", "--intent"])
                .arg(&file)
                .arg("--scene")
                .arg(root().join("scenes/floor.ron"))
                .args(extra),
        );
        String::from_utf8_lossy(&out.stdout).to_string()
    };
    let quiet = run(&[]);
    assert!(!quiet.contains("miss:"), "{quiet}");
    assert!(
        quiet.contains("1 runs ask what the platform cannot do"),
        "{quiet}"
    );
    let listed = run(&["--show-misses"]);
    assert!(
        listed.contains("miss: \"go up a bit\"") && listed.contains("drives on the ground"),
        "{listed}"
    );
    let wrong = latte()
        .args(["eval", "--data", "x.jsonl", "--show-misses"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&wrong.stderr).contains("--show-misses goes with"));
}

/// The pipeline with the shipped model.
fn builtin_pipeline() -> latte_core::pipeline::Pipeline {
    latte_core::pipeline::Pipeline::new(
        common::encoder(),
        Some(std::sync::Arc::new(
            latte_core::model::LoadedModel::builtin().unwrap(),
        )),
    )
    .unwrap()
}

fn position_of(scene: &latte_core::scene::Scene, name: &str) -> [f64; 3] {
    scene
        .objects
        .iter()
        .find(|o| o.name == name)
        .unwrap()
        .position
}

/// "Slower near the X" changes speeds only, and only within the locality radius of the X: the
/// network's change elsewhere is taken out before post-processing.
#[test]
fn a_speed_change_near_an_object_stays_near_it() {
    use latte_core::pipeline::EditRequest;
    use latte_core::trajectory::{ModelFrame, distance3};
    let scene = common::scene("tabletop");
    let pipeline = builtin_pipeline();
    for (command, object) in [
        ("go much slower near the laptop", "laptop"),
        ("speed up near the cup", "cup"),
    ] {
        let mut req = EditRequest::new(&scene, command);
        req.locality = 0.35;
        let edit = pipeline.edit(&req).unwrap();
        assert_eq!(edit.referred(), Some(object), "{command}");
        let frame = ModelFrame::fit(&edit.original);
        let at = frame.point_to_model(position_of(&scene, object));
        let mut near_changed = 0;
        for (a, b) in edit
            .original
            .waypoints
            .iter()
            .zip(&edit.predicted.waypoints)
        {
            assert!(
                distance3(a.position, b.position) < 1e-9,
                "{command}: a waypoint moved"
            );
            let d = distance3(frame.point_to_model(a.position), at);
            if d >= req.locality {
                assert!(
                    (a.speed - b.speed).abs() < 1e-9,
                    "{command}: speed changed {d:.2} from the {object}, beyond the locality"
                );
            } else {
                near_changed += ((a.speed - b.speed).abs() > 1e-4) as usize;
            }
        }
        assert!(
            near_changed > 0,
            "{command}: nothing changed near the {object}"
        );
    }
}

/// The warnings of `latte apply --engine ENGINE --command COMMAND [EXTRA] --scene SCENE`, as JSON.
fn apply_warnings(scene: &std::path::Path, engine: &str, command: &str, extra: &[&str]) -> String {
    let out = run_ok(
        latte()
            .args(["apply", "--engine", engine, "--command", command])
            .args(extra)
            .arg("--scene")
            .arg(scene),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["warnings"].to_string()
}

/// A path that already runs at the scene's top speed cannot go faster: the edit says so, names
/// the setting to change, and `latte eval --intent` counts the run as one the platform cannot do.
#[test]
fn faster_at_the_speed_limit_is_reported_as_impossible() {
    let dir = out_dir("speed-limit");
    let file = dir.join("intent.jsonl");
    std::fs::write(
        &file,
        "{\"text\": \"go faster\", \"effect\": \"faster\"}\n{\"text\": \"go to the left\", \"effect\": \"left\"}\n",
    )
    .unwrap();
    // The warehouse drone flies at 1.0 m/s, the default top speed.
    let scene = root().join("assets/eval/scenes/warehouse.ron");
    for engine in ["field", "model"] {
        let warnings = apply_warnings(&scene, engine, "go faster", &[]);
        assert!(
            warnings.contains("cannot go faster") && warnings.contains("speed_limits.max"),
            "{engine}: {warnings}"
        );
        let out = run_ok(
            latte()
                .args(["eval", "--engine", engine, "--intent"])
                .arg(&file)
                .arg("--scene")
                .arg(&scene),
        );
        let text = String::from_utf8_lossy(&out.stdout);
        // The share without it counts only the possible run, which moved as asked.
        assert!(
            text.contains("1 runs ask what the platform cannot do")
                && text.contains("as asked 100.0% / 100.0% of 1"),
            "{engine}: {text}"
        );
    }
    // The tabletop arm has room to speed up: no such warning there.
    let tabletop = root().join("scenes/tabletop.ron");
    assert!(!apply_warnings(&tabletop, "field", "go faster", &[]).contains("cannot go faster"));
}

/// A change near an object that the locality does not reach from the path says so, for both
/// engines, and names the locality it would take.
#[test]
fn an_object_beyond_the_locality_is_reported() {
    let scene = root().join("scenes/tabletop.ron");
    let warnings = |engine: &str, locality: &str| {
        apply_warnings(
            &scene,
            engine,
            "go slower near the laptop",
            &["--locality", locality],
        )
    };
    for engine in ["field", "model"] {
        let far = warnings(engine, "0.05");
        assert!(
            far.contains("the laptop is")
                && far.contains("little or nothing near it changes")
                && far.contains("raise the locality above"),
            "{engine}: {far}"
        );
        assert!(
            !warnings(engine, "0.5").contains("nothing near"),
            "{engine}"
        );
    }
}

/// Whether one of the edit's warnings contains `text`.
fn warns(edit: &latte_core::pipeline::Edit, text: &str) -> bool {
    edit.warnings.iter().any(|w| w.contains(text))
}

/// A network that ignores its input: every waypoint but the first moves by `shift`
/// (model frame, `[x, y, z, v]`), and its intent head reads `reads` with near certainty. The
/// checks that stop a wrong move must not depend on the shipped model making one.
fn rigged_pipeline(
    name: &str,
    shift: [f32; 4],
    reads: latte_core::intent::Effect,
) -> latte_core::pipeline::Pipeline {
    use candle_core::{DType, Device, Tensor};
    use candle_nn::{VarBuilder, VarMap};
    use latte_core::model::{Latte, LoadedModel, ModelCard, ModelConfig};
    let cfg = ModelConfig::small();
    let vm = VarMap::new();
    Latte::new(VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu), &cfg).unwrap();
    for (var_name, var) in vm.data().lock().unwrap().iter() {
        let value = match var_name.as_str() {
            "out.bias" => Tensor::new(&shift, &Device::Cpu).unwrap(),
            "intent1.bias" => {
                let logits: Vec<f32> = latte_core::intent::Effect::ALL
                    .iter()
                    .map(|&e| if e == reads { 20.0 } else { 0.0 })
                    .collect();
                Tensor::new(logits.as_slice(), &Device::Cpu).unwrap()
            }
            _ => var.zeros_like().unwrap(),
        };
        var.set(&value).unwrap();
    }
    let path = out_dir("rigged").join(format!("{name}.safetensors"));
    let card = ModelCard {
        config: cfg,
        sentence_encoder: "sentence-transformers/all-MiniLM-L6-v2".into(),
        training: serde_json::Value::Null,
    };
    latte_core::model::save(&vm, &card, &path).unwrap();
    latte_core::pipeline::Pipeline::new(
        common::encoder(),
        Some(std::sync::Arc::new(LoadedModel::load(&path).unwrap())),
    )
    .unwrap()
}

/// Check 2: a path that moves against the model's own reading is not acted on.
#[test]
fn a_network_that_moves_against_its_reading_is_not_acted_on() {
    use latte_core::intent::Effect;
    use latte_core::pipeline::EditRequest;
    let scene = common::scene("tabletop");
    // Reads "left", moves right; the lexicon cannot read the command (it has a table word,
    // "wider", so it is not refused outright), so the head decides.
    let pipeline = rigged_pipeline("right-reads-left", [0.05, 0.0, 0.0, 0.0], Effect::Left);
    let edit = pipeline
        .edit(&EditRequest::new(&scene, "make a wider loop"))
        .unwrap();
    assert!(
        warns(&edit, "moves the opposite way"),
        "{:?}",
        edit.warnings
    );
    assert_eq!(edit.modified.waypoints, edit.original.waypoints);
    // The same network, reading what it does, acts.
    let honest = rigged_pipeline("right-reads-right", [0.05, 0.0, 0.0, 0.0], Effect::Right);
    let edit = honest
        .edit(&EditRequest::new(&scene, "make a wider loop"))
        .unwrap();
    assert!(
        edit.modified.waypoints[20].position[0] > edit.original.waypoints[20].position[0] + 0.01
    );
}

/// Check 3: post-processing cannot turn an edit into its opposite. On the floor scene a path
/// that sinks (away from the crate's centre, above the ground robot's plane) while moving in
/// toward the crate is further in 3-D, but flattened onto the plane it is closer.
#[test]
fn the_final_path_never_moves_against_the_reading() {
    use latte_core::intent::{Effect, Outcome, judge};
    use latte_core::pipeline::EditRequest;
    let scene = common::scene("floor");
    let crate_at = position_of(&scene, "crate");
    let pipeline = rigged_pipeline("sink-toward", [0.0, 0.02, -0.1, 0.0], Effect::Further);
    let edit = pipeline
        .edit(&EditRequest::new(
            &scene,
            "stay further away from the crate",
        ))
        .unwrap();
    // The engine's own path passed check 2 (it is not closer in 3-D); the final one would be.
    assert!(
        !edit
            .warnings
            .iter()
            .any(|w| w.contains("moves the opposite way")),
        "{:?}",
        edit.warnings
    );
    assert!(warns(&edit, "after the constraints"), "{:?}", edit.warnings);
    assert_eq!(edit.modified.waypoints, edit.original.waypoints);
    // The shipped model, on commands it once got wrong there, never ends closer either.
    let shipped = builtin_pipeline();
    for command in [
        "stay further away from the crate",
        "keep off the crate",
        "get further from the crate",
    ] {
        let edit = shipped.edit(&EditRequest::new(&scene, command)).unwrap();
        assert_ne!(
            judge(
                Effect::Further,
                &edit.original,
                &edit.modified,
                Some(crate_at)
            ),
            Outcome::Opposite,
            "{command:?} ended closer to the crate"
        );
    }
}

/// "hello" asks for nothing: neither engine guesses at it (the model's intent head had read it as
/// "faster", 91 % sure), and the edit says why.
#[test]
fn a_command_with_no_word_for_a_change_leaves_the_path_alone() {
    let scene = root().join("scenes/tabletop.ron");
    for engine in ["model", "field"] {
        for command in ["hello", "thanks"] {
            let out = run_ok(
                latte()
                    .args(["apply", "--engine", engine, "--command", command, "--scene"])
                    .arg(&scene),
            );
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(v["modified"], v["original"], "{engine}: {command}");
            assert!(
                v["warnings"]
                    .to_string()
                    .contains("has no word latte reads as a change"),
                "{engine}: {command}: {}",
                v["warnings"]
            );
        }
    }
}

/// Edits each command on the tabletop with both engines; each must move the path as its
/// effect asks, and the reading must name its cue where one is given.
fn assert_edits_as_asked(cases: &[(&str, latte_core::intent::Effect, Option<&str>)]) {
    use latte_core::intent::{Outcome, judge};
    use latte_core::pipeline::{EditRequest, Engine};
    let pipeline = builtin_pipeline();
    let scene = common::scene("tabletop");
    for engine in [Engine::Model, Engine::Field] {
        for &(command, effect, cue) in cases {
            let edit = pipeline
                .edit(&EditRequest {
                    engine,
                    ..EditRequest::new(&scene, command)
                })
                .unwrap();
            let outcome = judge(effect, &edit.original, &edit.modified, None);
            assert_eq!(outcome, Outcome::AsAsked, "{engine:?}: {command:?}");
            if let Some(cue) = cue {
                let understood = edit.understood().unwrap();
                assert!(
                    understood.contains(cue),
                    "{engine:?}: {command:?}: {understood}"
                );
            }
        }
    }
}

/// An engineer's axis notation and machine words move the path as meant with either engine,
/// and the reading names what was typed.
#[test]
fn axis_notation_and_machine_words_edit_as_meant_with_both_engines() {
    use latte_core::intent::Effect;
    assert_edits_as_asked(&[
        ("translate along +x", Effect::Right, Some("+x")),
        (
            "shift in the negative y direction",
            Effect::Back,
            Some("negative y"),
        ),
        ("drop the feed rate", Effect::Slower, Some("drop … rate")),
        (
            "shorten the cycle time",
            Effect::Faster,
            Some("shorten … time"),
        ),
    ]);
}

/// "Not … enough" asks for more of what it names, never the opposite: with both engines the
/// path moves the way the denied words point.
#[test]
fn short_of_a_change_edits_as_meant_with_both_engines() {
    use latte_core::intent::Effect;
    assert_edits_as_asked(&[
        ("the path is not far enough to the left", Effect::Left, None),
        ("the speed isn't slow enough", Effect::Slower, None),
        ("the pace is not high enough", Effect::Faster, None),
    ]);
}

/// Hedged complaints and warnings of a mishap move the path the other way from what they say
/// the robot does.
#[test]
fn hedges_and_warnings_edit_as_meant_with_both_engines() {
    use latte_core::intent::Effect;
    assert_edits_as_asked(&[
        ("i reckon you're a touch slow", Effect::Faster, None),
        ("bit slow, isn't it?", Effect::Faster, None),
        (
            "you'll hit the ceiling if you stay that high",
            Effect::Down,
            None,
        ),
    ]);
}

/// A negative question asks for what follows it; a question about what the robot does asks for
/// the other way (both engines).
#[test]
fn questions_edit_as_meant_with_both_engines() {
    use latte_core::intent::Effect;
    assert_edits_as_asked(&[
        ("can't you go a bit faster?", Effect::Faster, None),
        ("why the hurry?", Effect::Slower, None),
        ("do you have to stay so far back?", Effect::Front, None),
    ]);
}
