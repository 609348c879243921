//! The command-line contract: exit codes, output formats, errors that name the problem.

mod common;

use common::*;

#[test]
fn usage_errors_exit_2() {
    let out = latte().arg("--no-such-flag").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = latte().args(["apply", "--scene"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_broken_scene_is_a_runtime_error_that_names_the_field() {
    let dir = out_dir("broken-scene");
    let path = dir.join("broken.ron");
    let text = std::fs::read_to_string(root().join("scenes/tabletop.ron"))
        .unwrap()
        .replacen("radius: 0.040", "radius: -0.040", 1);
    std::fs::write(&path, text).unwrap();
    let out = latte()
        .args([
            "apply",
            "--engine",
            "field",
            "--command",
            "go left",
            "--scene",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("broken.ron:") && err.contains("objects[0].shape.Cylinder.radius"),
        "{err}"
    );
}

#[test]
fn dataset_generate_and_stats() {
    let dir = out_dir("dataset");
    let path = dir.join("d.jsonl");
    let st = latte()
        .args([
            "dataset",
            "generate",
            "--samples",
            "300",
            "--seed",
            "3",
            "--out",
        ])
        .arg(&path)
        .status()
        .unwrap();
    assert!(st.success());
    let out = run_ok(latte().args(["dataset", "stats", "--json"]).arg(&path));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["samples"], 300);
    let total: u64 = ["dist", "speed", "cartesian"]
        .iter()
        .map(|k| v["counts"][k].as_u64().unwrap())
        .sum();
    assert_eq!(total, 300);
    assert!(v["naive"]["mse"].as_f64().unwrap() > 0.0);
    // Same seed, other thread count: identical bytes.
    let path2 = dir.join("d2.jsonl");
    let st = latte()
        .args([
            "dataset",
            "generate",
            "--samples",
            "300",
            "--seed",
            "3",
            "--threads",
            "1",
            "--out",
        ])
        .arg(&path2)
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(&path2).unwrap()
    );
}

#[test]
fn models_list_names_the_directory() {
    let out = run_ok(latte().args(["models", "list"]));
    assert!(String::from_utf8_lossy(&out.stdout).contains("all-MiniLM-L6-v2"));
}

#[test]
fn a_missing_model_directory_says_how_to_fetch() {
    let dir = out_dir("no-models");
    let out = latte()
        .args([
            "apply",
            "--engine",
            "field",
            "--command",
            "go left",
            "--models-dir",
        ])
        .arg(&dir)
        .arg("--scene")
        .arg(root().join("scenes/tabletop.ron"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("latte models fetch"));
}
