//! The layering holds: latte-core's dependency tree has no UI, recorder or CLI crate.

use std::process::Command;

#[test]
fn the_core_depends_on_no_ui_recorder_or_cli_crate() {
    let out = Command::new(env!("CARGO"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "tree",
            "--offline",
            "-p",
            "latte-core",
            "-e",
            "normal,build",
            "--prefix",
            "none",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tree = String::from_utf8_lossy(&out.stdout);
    let crates: Vec<&str> = tree
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert!(crates.len() > 20, "unexpectedly small tree:\n{tree}");
    assert!(crates.contains(&"candle-core"), "{tree}");
    for line in &crates {
        for banned in [
            "bevy",
            "rerun",
            "re_",
            "clap",
            "indicatif",
            "egui",
            "winit",
            "wgpu",
        ] {
            assert!(
                !line.starts_with(banned),
                "latte-core depends on {line} (no {banned}* crate belongs in the core)"
            );
        }
    }
}
