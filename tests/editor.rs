//! The real editor under Xvfb with a scripted session: type a command, set the locality, apply,
//! screenshot through Bevy, exit. The picture must show the 3D view with red and blue
//! trajectories and the panels.

mod common;

use std::process::Command;

use common::*;

fn reddish(p: &image::Rgba<u8>) -> bool {
    p[0] > 170 && p[1] < 80 && p[2] < 80
}

fn bluish(p: &image::Rgba<u8>) -> bool {
    p[2] > 170 && p[0] < 90 && p[1] < 140
}

/// The editor on `scene` under Xvfb at 1280×720, driven by the scripted session `script`.
fn run_editor(scene: &std::path::Path, script: &serde_json::Value) -> std::process::Output {
    run_editor_with(scene, script, &[])
}

/// A scripted session with more environment variables.
fn run_editor_with(
    scene: &std::path::Path,
    script: &serde_json::Value,
    env: &[(&str, String)],
) -> std::process::Output {
    let mut c = Command::new("xvfb-run");
    c.args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(env!("CARGO_BIN_EXE_latte"))
        .arg(scene)
        .env("LATTE_EDITOR_SCRIPT", script.to_string());
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

#[test]
fn scripted_editor_session_renders_trajectories_and_panels() {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        panic!("xvfb-run is not installed (apt-get install xvfb xauth)");
    }
    let shot = out_dir("editor").join("editor.png");
    let script = serde_json::json!({
        "command": "stay further away from the laptop",
        "locality": 0.6,
        "engine": "field",
        "screenshot": shot,
        "fps_frames": 30,
    });
    let out = run_editor(&root().join("scenes/tabletop.ron"), &script);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{stdout}");
    let img = image::open(&shot).unwrap().to_rgba8();
    assert_eq!((img.width(), img.height()), (1280, 720));
    // The 3D area: right of the 330-px command panel, above the 220-px profile and status panels.
    let (mut red, mut blue) = (0, 0);
    for y in 40..480 {
        for x in 340..1280 {
            let p = img.get_pixel(x, y);
            red += reddish(p) as usize;
            blue += bluish(p) as usize;
        }
    }
    assert!(
        red > 100 && blue > 100,
        "trajectory pixels: red {red}, blue {blue}"
    );
    // Panels: text in the command panel, red and blue lines in the speed profiles below the 3D
    // view; the 3D background is light.
    let count = |xs: std::ops::Range<u32>,
                 ys: std::ops::Range<u32>,
                 f: &dyn Fn(&image::Rgba<u8>) -> bool| {
        ys.flat_map(|y| xs.clone().map(move |x| (x, y)))
            .filter(|&(x, y)| f(img.get_pixel(x, y)))
            .count()
    };
    let text = |p: &image::Rgba<u8>| (p[0] as u32 + p[1] as u32 + p[2] as u32) < 400;
    let panel_text = count(0..320, 30..480, &text);
    assert!(
        panel_text > 500,
        "command panel missing: {panel_text} text pixels"
    );
    let (plot_red, plot_blue) = (
        count(0..1280, 520..690, &reddish),
        count(0..1280, 520..690, &bluish),
    );
    assert!(
        plot_red > 50 && plot_blue > 50,
        "speed profiles missing: red {plot_red}, blue {plot_blue}"
    );
    assert!(!text(img.get_pixel(900, 100)), "3D view missing");
}

#[test]
fn a_broken_scene_is_shown_and_the_editor_keeps_running() {
    let dir = out_dir("editor-broken");
    let scene = dir.join("broken.ron");
    std::fs::write(&scene, "(name: \"x\", objects: [(name: \"cup\", position: (0.0, 0.0), shape: Sphere(radius: 0.1))]").unwrap();
    let shot = dir.join("broken.png");
    let script = serde_json::json!({"screenshot": shot, "fps_frames": 5});
    let out = run_editor(&scene, &script);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("broken.ron:1:") && stderr.contains("objects[0].position"),
        "{stderr}"
    );
    // The status line shows the error in red.
    let img = image::open(&shot).unwrap().to_rgba8();
    let red = (700..720)
        .flat_map(|y| (0..600).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let p = img.get_pixel(x, y);
            p[0] > 150 && p[1] < 90 && p[2] < 90
        });
    assert!(red.count() > 20, "no error shown in the status line");
}

#[test]
fn the_feasibility_panel_draws_the_result_against_its_limits() {
    let shot = out_dir("editor").join("feasibility.png");
    let script = serde_json::json!({
        "command": "go much slower near the laptop",
        "engine": "field",
        "feasibility": true,
        "screenshot": shot,
        "fps_frames": 10,
    });
    let out = run_editor(&root().join("scenes/tabletop.ron"), &script);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&shot).unwrap().to_rgba8();
    // Blue series and orange limit lines in each of the three plots of the bottom panel.
    let orange = |p: &image::Rgba<u8>| p[0] > 170 && (90..160).contains(&p[1]) && p[2] < 60;
    for third in 0..3u32 {
        let xs = third * 426..(third + 1) * 426;
        let (mut o, mut b) = (0, 0);
        for y in 520..690 {
            for x in xs.clone() {
                let p = img.get_pixel(x, y);
                o += orange(p) as usize;
                b += bluish(p) as usize;
            }
        }
        assert!(o > 30 && b > 30, "plot {third}: orange {o}, blue {b}");
    }
    // The modified path is coloured by clearance: bright green where it is far from objects
    // (the axis arrows' corner, which has a green arrow of its own, is left out).
    let green = (40..480)
        .flat_map(|y| (340..1280).map(move |x| (x, y)))
        .filter(|&(x, y)| !(x < 620 && y > 400))
        .filter(|&(x, y)| {
            let p = img.get_pixel(x, y);
            p[1] > 170 && p[0] < 70 && p[2] < 70
        })
        .count();
    assert!(
        green > 40,
        "path not coloured by clearance: {green} green pixels"
    );
}

#[test]
fn streaming_to_rerun_without_a_viewer_is_reported_and_the_edit_still_applies() {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let shot = out_dir("editor").join("rerun-missing.png");
    let script = serde_json::json!({
        "command": "go to the left",
        "engine": "field",
        "rerun": true,
        "screenshot": shot,
        "fps_frames": 5,
    });
    let out = run_editor_with(
        &root().join("scenes/tabletop.ron"),
        &script,
        &[(
            "LATTE_RERUN_URL",
            format!("rerun+http://127.0.0.1:{port}/proxy"),
        )],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("no Rerun viewer is listening"), "{stderr}");
    // The toggle turned itself off and the command was still applied.
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("latte: command to result in"), "{stdout}");
    assert!(image::open(&shot).is_ok());
}

#[test]
fn f1_shows_what_one_can_say_over_the_view() {
    let shots = ["help-off.png", "help-on.png"].map(|n| out_dir("editor").join(n));
    for (shot, help) in shots.iter().zip([false, true]) {
        let script = serde_json::json!({
            "engine": "field",
            "help": help,
            "screenshot": shot,
            "fps_frames": 5,
        });
        let out = run_editor(&root().join("scenes/tabletop.ron"), &script);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let [off, on] = shots.map(|s| image::open(s).unwrap().to_rgba8());
    // The overlay is centred: most of the window's middle changes, and it holds text (dark
    // pixels on the light theme's window fill).
    let changed = (260..460)
        .flat_map(|y| (440..840).map(move |x| (x, y)))
        .filter(|&(x, y)| off.get_pixel(x, y) != on.get_pixel(x, y))
        .count();
    assert!(
        changed > 200 * 400 / 3,
        "only {changed} pixels changed where the overlay goes"
    );
    let dark = (200..520)
        .flat_map(|y| (420..860).map(move |x| (x, y)))
        .filter(|&(x, y)| on.get_pixel(x, y).0[..3].iter().all(|&c| c < 130))
        .count();
    assert!(dark > 1500, "no text in the overlay: {dark} dark pixels");
}

/// The editor as a person uses it: real X input (xdotool) clicks the command box, types a
/// command and presses Enter; the screenshot must show the modified path, and F12 must have
/// written a screenshot of its own.
#[test]
fn typing_a_command_into_the_real_window_applies_it() {
    if Command::new("xdotool").arg("version").output().is_err() {
        panic!("xdotool is not installed (apt-get install xdotool)");
    }
    let shot = out_dir("editor").join("xdotool.png");
    let script = serde_json::json!({ "screenshot": shot, "fps_frames": 420 });
    let session = r#"
        "$LATTE" "$SCENE" & editor=$!
        window=$(xdotool search --sync --name '^latte' | head -n 1)
        sleep 4
        # Xvfb has no window manager: focus the window directly, then click into the box.
        xdotool windowfocus --sync "$window"
        xdotool mousemove --window "$window" 150 104 click 1
        sleep 0.5
        xdotool type --delay 40 'go to the left'
        xdotool key Return
        sleep 2
        xdotool key F12
        wait $editor
    "#;
    // F12 writes its screenshot into the editor's current folder.
    let cwd = out_dir("editor-f12");
    for old in std::fs::read_dir(&cwd).unwrap().flatten() {
        std::fs::remove_file(old.path()).ok();
    }
    let out = Command::new("xvfb-run")
        .current_dir(&cwd)
        .args(["-a", "-s", "-screen 0 1280x720x24", "sh", "-c", session])
        .env("LATTE", env!("CARGO_BIN_EXE_latte"))
        .env("SCENE", root().join("scenes/tabletop.ron"))
        .env("LATTE_EDITOR_SCRIPT", script.to_string())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let img = image::open(&shot).unwrap().to_rgba8();
    // The modified path (blue) in the 3D view, right of the command panel and above the plots.
    let blue = (40..490)
        .flat_map(|y| (340..1280).map(move |x| (x, y)))
        .filter(|&(x, y)| bluish(img.get_pixel(x, y)))
        .count();
    assert!(
        blue > 150,
        "no modified path after typing the command: {blue} blue pixels"
    );
    let shots: Vec<_> = std::fs::read_dir(&cwd)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.to_string_lossy().contains("latte-screenshot-"))
        .collect();
    assert_eq!(shots.len(), 1, "F12 wrote {shots:?}");
    let f12 = image::open(&shots[0]).unwrap();
    assert_eq!((f12.width(), f12.height()), (1280, 720));
}
