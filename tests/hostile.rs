//! Hostile input through the command line: every case ends with exit 1 and a message that names
//! the flag, file or field — never a panic (exit 101) — and no input file is lost.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use common::*;

/// Runs `cmd`, which must fail cleanly (exit 1) with every one of `words` in its message.
fn fails_with(cmd: &mut Command, words: &[&str]) -> Output {
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{cmd:?}: {err}");
    for w in words {
        assert!(err.contains(w), "{cmd:?}: {w:?} not in: {err}");
    }
    out
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = out_dir(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn dataset(dir: &Path, n: usize) -> PathBuf {
    let path = dir.join("d.jsonl");
    run_ok(
        latte()
            .args(["dataset", "generate", "--samples", &n.to_string(), "--out"])
            .arg(&path),
    );
    path
}

#[test]
fn standard_output_errors_end_cleanly() {
    let full = latte()
        .args(["models", "list"])
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(full.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&full.stderr).contains("No space left"));
    // A reader that is gone: quiet, with the pipe's exit code.
    let mut child = latte()
        .args(["dataset", "stats"])
        .arg(dataset(&fresh_dir("hostile-pipe"), 20))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(141), "{out:?}");
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn training_flags_out_of_range_are_errors_that_name_the_flag() {
    let dir = fresh_dir("hostile-train");
    let data = dataset(&dir, 20);
    let train = |extra: &[&str]| {
        let mut c = latte();
        c.args(["train", "--minutes", "0.01", "--data"])
            .arg(&data)
            .arg("--val")
            .arg(&data)
            .args(extra);
        c
    };
    let out = dir.join("m.safetensors");
    let out = out.to_str().unwrap();
    for (flags, named) in [
        (vec!["--batch-size", "0"], "--batch-size"),
        (vec!["--eval-every", "0"], "--eval-every"),
        (vec!["--shift", "1e308"], "--shift"),
        (vec!["--scale", "inf"], "--scale"),
        (vec!["--lr", "NaN"], "--lr"),
        (vec!["--checkpoint-minutes=-1"], "--checkpoint-minutes"),
    ] {
        let mut args = flags.clone();
        args.extend(["--out", out]);
        fails_with(&mut train(&args), &[named]);
    }
    // The card would land on the weights.
    fails_with(
        &mut train(&["--out", dir.join("m.json").to_str().unwrap()]),
        &["NAME.safetensors"],
    );
    // The output would replace the training data.
    fails_with(&mut train(&["--out", data.to_str().unwrap()]), &["--out"]);
    assert!(std::fs::metadata(&data).unwrap().len() > 0);
}

#[test]
fn dataset_and_eval_options_are_checked() {
    let dir = fresh_dir("hostile-dataset");
    fails_with(
        latte()
            .args([
                "dataset",
                "generate",
                "--samples",
                "5",
                "--max-objects",
                "400",
                "--out",
            ])
            .arg(dir.join("x.jsonl")),
        &["--max-objects", "336"],
    );
    let data = dataset(&dir, 5);
    fails_with(
        latte().args(["eval", "--limit", "0", "--data"]).arg(&data),
        &["--limit"],
    );
    // Finite but absurd values would overflow the metrics to null.
    let text = std::fs::read_to_string(&data).unwrap();
    let line = text.lines().next().unwrap();
    let mut sample: serde_json::Value = serde_json::from_str(line).unwrap();
    sample["output_traj"][3][1] = serde_json::json!(1e300);
    let huge = dir.join("huge.jsonl");
    std::fs::write(&huge, format!("{sample}\n")).unwrap();
    fails_with(
        latte().args(["dataset", "stats"]).arg(&huge),
        &["huge.jsonl:1", "model frame"],
    );
}

#[test]
fn apply_never_writes_over_its_scene() {
    let dir = fresh_dir("hostile-apply");
    let scene = dir.join("s.ron");
    std::fs::copy(root().join("scenes/tabletop.ron"), &scene).unwrap();
    let before = std::fs::read(&scene).unwrap();
    for flag in ["--out", "--export"] {
        fails_with(
            apply_field("go left", &scene)
                .arg(flag)
                .arg(dir.join(".").join("s.ron")),
            &[flag, "also an input"],
        );
    }
    assert_eq!(std::fs::read(&scene).unwrap(), before);
}

#[test]
fn broken_scene_fields_are_named() {
    let dir = fresh_dir("hostile-scene");
    let text = std::fs::read_to_string(root().join("scenes/tabletop.ron")).unwrap();
    let start = text.find("trajectory: Waypoints(").unwrap();
    let end = start + text[start..].find("]),").unwrap() + 3;
    let via = format!(
        "{}trajectory: Via(points: [(-0.4, -0.1, 0.2), (0.0, 0.1, 0.3), (0.4, 0.3, 0.2)], speed: 0.1, sped: 3),{}",
        &text[..start],
        &text[end..]
    );
    for (name, broken, field) in [
        (
            "colour-range.ron",
            text.replacen("Some((0.90, 0.90", "Some((0.90, 2.0", 1),
            "objects[0].color",
        ),
        (
            "colour-nan.ron",
            text.replacen("Some((0.90, 0.90", "Some((NaN, 0.90", 1),
            "objects[0].color",
        ),
        ("via.ron", via, "trajectory.Via.sped"),
    ] {
        assert_ne!(broken, text, "{name}: the test's edit did not apply");
        let path = dir.join(name);
        std::fs::write(&path, broken).unwrap();
        fails_with(&mut apply_field("go left", &path), &[name, field]);
    }
}

#[test]
fn broken_model_files_are_errors_not_panics() {
    encoder(); // installed, fetched if missing
    let dir = fresh_dir("hostile-models");
    let scene = root().join("scenes/tabletop.ron");
    // A model card with zero attention heads.
    let weights = dir.join("m.safetensors");
    std::fs::copy(
        root().join("assets/models/latte-small.safetensors"),
        &weights,
    )
    .unwrap();
    let honest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("assets/models/latte-small.json")).unwrap(),
    )
    .unwrap();
    // `latte apply` with the weights above and `card` beside them.
    let apply_with_card = |card: &serde_json::Value| {
        std::fs::write(dir.join("m.json"), card.to_string()).unwrap();
        let mut c = latte();
        c.args(["apply", "--command", "go left", "--scene"])
            .arg(&scene)
            .arg("--model")
            .arg(&weights);
        c
    };
    let mut card = honest.clone();
    card["config"]["heads"] = serde_json::json!(0);
    fails_with(
        &mut apply_with_card(&card),
        &["m.safetensors", "config.heads"],
    );
    // Cards that misstate what the weights are.
    for (field, lie, named) in [
        ("decoder", serde_json::json!("autoregressive"), "query_lift"),
        ("feature_tokens", serde_json::json!(2), "feature"),
    ] {
        let mut card = honest.clone();
        assert_ne!(card["config"][field], lie);
        card["config"][field] = lie;
        fails_with(
            &mut apply_with_card(&card),
            &["do not match the model card", named],
        );
    }
    let mut card = honest.clone();
    card["sentence_encoder"] = serde_json::json!("someone/else");
    fails_with(&mut apply_with_card(&card), &["someone/else"]);
    // An encoder whose config has no hidden units.
    let installed = latte_core::language::models::models_dir(None)
        .join("sentence-transformers/all-MiniLM-L6-v2");
    let models = dir.join("models");
    let copy = models.join("sentence-transformers/all-MiniLM-L6-v2");
    std::fs::create_dir_all(&copy).unwrap();
    for f in ["tokenizer.json", "model.safetensors"] {
        std::os::unix::fs::symlink(installed.join(f), copy.join(f)).unwrap();
    }
    let config = std::fs::read_to_string(installed.join("config.json")).unwrap();
    let mut config: serde_json::Value = serde_json::from_str(&config).unwrap();
    config["hidden_size"] = serde_json::json!(0);
    std::fs::write(copy.join("config.json"), config.to_string()).unwrap();
    let apply_with_models = || {
        let mut c = apply_field("go left", &scene);
        c.arg("--models-dir").arg(&models);
        c
    };
    fails_with(&mut apply_with_models(), &["config.json", "hidden_size"]);
    // Weights of the right format and shapes, all zero: they load, but cannot embed.
    let bytes = std::fs::read(installed.join("model.safetensors")).unwrap();
    let header_len = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let mut zeroed = bytes[..8 + header_len].to_vec();
    zeroed.resize(bytes.len(), 0);
    std::fs::write(
        copy.join("config.json"),
        std::fs::read(installed.join("config.json")).unwrap(),
    )
    .unwrap();
    std::fs::remove_file(copy.join("model.safetensors")).unwrap();
    std::fs::write(copy.join("model.safetensors"), zeroed).unwrap();
    fails_with(
        &mut apply_with_models(),
        &["degenerate embeddings", "latte models verify"],
    );
}

#[test]
fn checkpoints_resume_and_a_damaged_one_is_refused() {
    encoder();
    let dir = fresh_dir("hostile-checkpoint");
    let data = dataset(&dir, 24);
    let out = dir.join("m.safetensors");
    let train = |extra: &[&str]| {
        let mut c = latte();
        c.args([
            "train",
            "--minutes",
            "0.04",
            "--checkpoint-minutes",
            "0.002",
            "--eval-every",
            "2",
            "--batch-size",
            "8",
            "--val-samples",
            "8",
            "--data",
        ])
        .arg(&data)
        .arg("--val")
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .args(extra);
        c
    };
    run_ok(&mut train(&[]));
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("m.checkpoint.json")).unwrap())
            .unwrap();
    let weights = dir.join(manifest["weights"].as_str().unwrap());
    assert!(weights.is_file(), "{manifest}");
    let checkpoints = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            name.to_string_lossy().starts_with("m.checkpoint-")
        })
        .count();
    assert_eq!(checkpoints, 1, "older checkpoint weights are removed");
    let resumed = run_ok(&mut train(&["--resume"]));
    assert!(
        String::from_utf8_lossy(&resumed.stderr).contains("resumed at step"),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    // Cut the (new) checkpoint's weights short: resuming must refuse it.
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("m.checkpoint.json")).unwrap())
            .unwrap();
    let weights = dir.join(manifest["weights"].as_str().unwrap());
    let bytes = std::fs::read(&weights).unwrap();
    std::fs::write(&weights, &bytes[..bytes.len() / 2]).unwrap();
    fails_with(&mut train(&["--resume"]), &["SHA-256", "checkpoint"]);
}

#[test]
fn a_failed_recording_writes_nothing_and_never_replaces_the_scene() {
    let dir = fresh_dir("hostile-record");
    let scene = dir.join("s.ron");
    std::fs::copy(root().join("scenes/tabletop.ron"), &scene).unwrap();
    let out = dir.join("r.rrd");
    let record = |command: &str, out: &Path| {
        let mut c = latte();
        c.args([
            "record",
            "--engine",
            "field",
            "--no-render",
            "--command",
            "go left",
            "--command",
        ])
        .arg(command)
        .arg("--scene")
        .arg(&scene)
        .arg("--out")
        .arg(out);
        c
    };
    fails_with(
        &mut record("   ", &out),
        &["command is empty", "nothing was written"],
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        left,
        vec![std::ffi::OsString::from("s.ron")],
        "partial files were left"
    );
    fails_with(&mut record("go right", &scene), &["--out", "also an input"]);
    assert_eq!(
        std::fs::read(&scene).unwrap(),
        std::fs::read(root().join("scenes/tabletop.ron")).unwrap()
    );
    run_ok(&mut record("go right", &out));
    assert!(std::fs::metadata(&out).unwrap().len() > 0);
}
