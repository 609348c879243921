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
/// command and presses Enter, accepts it with Ctrl+Enter and saves with Ctrl+S; the screenshot
/// must show the modified path, the file the new layer, and F12 must have written a
/// screenshot of its own.
#[test]
fn typing_a_command_into_the_real_window_applies_it() {
    if Command::new("xdotool").arg("version").output().is_err() {
        panic!("xdotool is not installed (apt-get install xdotool)");
    }
    let shot = out_dir("editor").join("xdotool.png");
    // Long enough for every key below (about 12 s at 60 fps).
    let script = serde_json::json!({ "screenshot": shot, "fps_frames": 720 });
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
        # Chords as a hand plays them: Ctrl held over several frames.
        xdotool keydown ctrl; sleep 0.2; xdotool key Return; sleep 0.2; xdotool keyup ctrl
        sleep 1
        xdotool keydown ctrl; sleep 0.2; xdotool key s; sleep 0.2; xdotool keyup ctrl
        sleep 1
        xdotool key F12
        wait $editor
    "#;
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("typed.ron");
    std::fs::copy(root().join("scenes/tabletop.ron"), &scene).unwrap();
    // F12 writes its screenshot into the editor's current folder.
    let cwd = out_dir("editor-f12");
    for old in std::fs::read_dir(&cwd).unwrap().flatten() {
        std::fs::remove_file(old.path()).ok();
    }
    let out = Command::new("xvfb-run")
        .current_dir(&cwd)
        .args(["-a", "-s", "-screen 0 1280x720x24", "sh", "-c", session])
        .env("LATTE", env!("CARGO_BIN_EXE_latte"))
        .env("SCENE", &scene)
        .env("LATTE_EDITOR_SCRIPT", script.to_string())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let saved = latte_core::scene::Scene::load(&scene).unwrap().scene;
    let layers: Vec<&str> = saved.edits.iter().map(|l| l.command.as_str()).collect();
    assert_eq!(
        layers,
        ["go to the left"],
        "Ctrl+Enter, Ctrl+S did not save the layer"
    );
    let img = image::open(&shot).unwrap().to_rgba8();
    // The modified path (blue) in the 3D view, between the side panels and above the plots.
    let blue = (40..490)
        .flat_map(|y| (340..1020).map(move |x| (x, y)))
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

/// The selected layer's handle and the point it is drawn from, as the scripted session logs
/// them: `$1 $2` the handle, `$3 $4` its centre or tail.
const HANDLE_POSITIONS: &str =
    r"s/.*handle (\([0-9.-]*\), \([0-9.-]*\)) from (\([0-9.-]*\), \([0-9.-]*\)).*/\1 \2 \3 \4/p";

/// The editor on `scene` under Xvfb with the scripted session `script`, driven by real X input
/// (xdotool): once the editor's standard output matches `ready` (a grep pattern), the sed
/// expression `positions` reads window positions from it into `$1`, `$2`…, the window is
/// focused, the shell `moves` run, and Ctrl+S saves. Returns the editor's standard output.
fn run_with_x_input(
    scene: &std::path::Path,
    script: &serde_json::Value,
    ready: &str,
    positions: &str,
    moves: &str,
) -> String {
    let session = format!(
        r#"
        "$LATTE" "$SCENE" > "$LOG" & editor=$!
        window=$(xdotool search --sync --name '^latte' | head -n 1)
        for i in $(seq 1 200); do grep -q "$READY" "$LOG" && break; sleep 0.1; done
        set -- $(sed -n "$POSITIONS" "$LOG")
        xdotool windowfocus --sync "$window"
        {moves}
        xdotool keydown ctrl; sleep 0.2; xdotool key s; sleep 0.2; xdotool keyup ctrl
        wait $editor
    "#
    );
    if Command::new("xdotool").arg("version").output().is_err() {
        panic!("xdotool is not installed (apt-get install xdotool)");
    }
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("editor.log");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24", "sh", "-c", &session])
        .env("LATTE", env!("CARGO_BIN_EXE_latte"))
        .env("SCENE", scene)
        .env("LOG", &log)
        .env("READY", ready)
        .env("POSITIONS", positions)
        .env("LATTE_EDITOR_SCRIPT", script.to_string())
        .output()
        .unwrap();
    let stdout = std::fs::read_to_string(&log).unwrap_or_default();
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// A copy of the tabletop scene, `NAME.ron` in `dir`, whose edit stack is one field-engine
/// layer, and a scripted session that selects the layer, then stays open (about 15 s) for
/// real X input and takes its screenshot to `shot`.
fn one_layer_session(
    dir: &std::path::Path,
    name: &str,
    command: &str,
    locality: f64,
    shot: &std::path::Path,
) -> (std::path::PathBuf, serde_json::Value) {
    let scene = dir.join(format!("{name}.ron"));
    let mut s = latte_core::scene::Scene::load(&root().join("scenes/tabletop.ron"))
        .unwrap()
        .scene;
    s.edits = vec![latte_core::layers::Layer::new(
        command,
        latte_core::pipeline::Engine::Field,
        locality,
    )];
    s.save(&scene).unwrap();
    let script = serde_json::json!({
        "engine": "field",
        "paused": true,
        "screenshot": shot,
        "fps_frames": 900,
        "steps": [{"select_layer": 0}],
    });
    (scene, script)
}

/// The `result` digest and the whole line of each `latte: step` line of a session.
fn steps(stdout: &str) -> Vec<(String, String)> {
    stdout
        .lines()
        .filter(|l| l.starts_with("latte: step "))
        .map(|l| {
            let digest = l
                .split("result ")
                .nth(1)
                .and_then(|r| r.split(',').next())
                .unwrap_or_default()
                .to_string();
            (digest, l.to_string())
        })
        .collect()
}

/// Pixels that differ between two screenshots inside the 3D view (between the side panels,
/// above the plots).
fn view_changes(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    (60..480)
        .flat_map(|y| (345..1015).map(move |x| (x, y)))
        .filter(|&(x, y)| a.get_pixel(x, y) != b.get_pixel(x, y))
        .count()
}

/// Layers as a person uses them: accept two commands, switch the second off (the path is the
/// first one's again, on screen too), re-tune the first, undo, and save the stack in the file.
#[test]
fn edit_layers_toggle_retune_undo_and_save() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("layers.ron");
    std::fs::copy(root().join("scenes/tabletop.ron"), &scene).unwrap();
    let out_dir = out_dir("editor-layers");
    let shot = |n: &str| out_dir.join(n);
    let script = serde_json::json!({
        "command": "stay further away from the laptop",
        "locality": 0.6,
        "engine": "field",
        "paused": true,
        "screenshot": shot("end.png"),
        "fps_frames": 5,
        "steps": [
            "accept",
            {"screenshot": shot("one-layer.png")},
            {"apply": "move up"},
            "accept",
            {"screenshot": shot("two-layers.png")},
            {"toggle_layer": 1},
            {"screenshot": shot("second-off.png")},
            {"toggle_layer": 1},
            {"layer_locality": [0, 0.3]},
            "undo",
            "save",
            {"move_layer": [1, 0]},
            "undo",
            {"delete_layer": 1},
            "undo",
        ],
    });
    let out = run_editor(&scene, &script);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = steps(&stdout);
    assert_eq!(s.len(), 15, "{stdout}");
    let d = |i: usize| s[i].0.as_str();
    assert!(s[0].1.contains("layers 1/1 on"), "{}", s[0].1);
    assert!(s[3].1.contains("layers 2/2 on"), "{}", s[3].1);
    assert_ne!(d(3), d(0), "the second layer changed nothing");
    // Switched off: exactly the first layer's result; on again: the two layers' result.
    assert!(s[5].1.contains("layers 1/2 on"), "{}", s[5].1);
    assert_eq!(d(5), d(0));
    assert_eq!(d(7), d(3));
    // A narrower first layer gives a different result; undo brings the last one back.
    assert_ne!(d(8), d(7));
    assert_eq!(d(9), d(7));
    // Reordered, the layers act on other inputs; deleting the second leaves the first's
    // result; each is one undo step.
    assert_ne!(d(11), d(10));
    assert_eq!(d(12), d(10));
    assert!(s[13].1.contains("layers 1/1 on"), "{}", s[13].1);
    assert_eq!(d(13), d(0));
    assert_eq!(d(14), d(10));
    // The screenshots agree: the 3D view with the second layer off is the one-layer view.
    let img = |n: &str| image::open(shot(n)).unwrap().to_rgba8();
    let (one, two, off) = (
        img("one-layer.png"),
        img("two-layers.png"),
        img("second-off.png"),
    );
    let moved = view_changes(&one, &two);
    assert!(moved > 300, "raising the path changed only {moved} pixels");
    let back = view_changes(&one, &off);
    assert!(
        back * 20 < moved,
        "with the second layer off, {back} pixels differ from the one-layer view ({moved} for the second layer)"
    );
    // The stack is in the file, as it was after the undo.
    let saved = latte_core::scene::Scene::load(&scene).unwrap().scene;
    let commands: Vec<(&str, f64, bool)> = saved
        .edits
        .iter()
        .map(|l| (l.command.as_str(), l.locality, l.enabled))
        .collect();
    assert_eq!(
        commands,
        [
            ("stay further away from the laptop", 0.6, true),
            ("move up", 0.6, true)
        ]
    );
}

/// A scene file dropped on the window opens; with unsaved changes the editor asks first; a
/// file that is not a scene is refused with a message.
#[test]
fn a_dropped_scene_file_opens() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.ron"), dir.path().join("b.ron"));
    std::fs::copy(root().join("scenes/tabletop.ron"), &a).unwrap();
    std::fs::copy(root().join("scenes/kitchen.ron"), &b).unwrap();
    let notes = dir.path().join("notes.txt");
    std::fs::write(&notes, "not a scene").unwrap();
    let script = serde_json::json!({
        "engine": "field",
        "screenshot": out_dir("editor").join("dropped.png"),
        "fps_frames": 5,
        "steps": [
            {"drop_file": notes},
            {"drop_file": b},
            {"apply": "go slower near the kettle"},
            "accept",
            {"drop_file": a},
        ],
    });
    let out = run_editor(&a, &script);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    let s = steps(&stdout);
    assert_eq!(s.len(), 5, "{stdout}");
    assert!(s[0].1.contains("not a scene file"), "{}", s[0].1);
    assert!(
        s[1].1.contains("b.ron") && s[1].1.contains("opened"),
        "{}",
        s[1].1
    );
    // Unsaved: the drop waits for the user's answer, the kitchen stays open.
    assert!(
        s[4].1.contains("doc ") && s[4].1.contains("b.ron"),
        "{}",
        s[4].1
    );
}

/// Settings persist in the config directory: the second session starts with the first one's
/// engine, locality, history and recent file.
#[test]
fn the_editor_remembers_engine_locality_history_and_recent_files() {
    let config = tempfile::tempdir().unwrap();
    let scene = root().join("scenes/tabletop.ron");
    let env = [("LATTE_CONFIG_DIR", config.path().display().to_string())];
    let first = serde_json::json!({
        "command": "go slower near the glass",
        "engine": "field",
        "locality": 0.7,
        "screenshot": out_dir("editor").join("prefs-1.png"),
        "fps_frames": 5,
    });
    let out = run_editor_with(&scene, &first, &env);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = config.path().join("editor.json");
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(saved["history"][0], "go slower near the glass");
    assert_eq!(saved["engine"], "field");
    assert!(
        saved["recent"][0]
            .as_str()
            .unwrap()
            .ends_with("tabletop.ron")
    );
    // The camera of each recent scene and the window size.
    let cameras = saved["cameras"].as_object().unwrap();
    let (path, camera) = cameras.iter().next().unwrap();
    assert!(path.ends_with("tabletop.ron"), "{path}");
    assert_eq!(camera.as_array().unwrap().len(), 6);
    assert_eq!(saved["window"], serde_json::json!([1280, 720]));
    let second = serde_json::json!({
        "screenshot": out_dir("editor").join("prefs-2.png"),
        "fps_frames": 5,
    });
    let out = run_editor_with(&scene, &second, &env);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("locality 0.70, engine field, 1 command(s) in the history"),
        "{stdout}"
    );
    // A broken settings file is reported, not fatal, and not a reason to lose the session.
    std::fs::write(&file, "{ not json").unwrap();
    let out = run_editor_with(&scene, &second, &env);
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("editor.json") && stderr.contains("not valid"),
        "{stderr}"
    );
}

/// The selected layer's handle, dragged with real X input: the ring of a distance layer is
/// pulled outward, which widens its locality; Ctrl+S saves the re-tuned layer.
#[test]
fn dragging_a_layer_handle_retunes_its_locality() {
    let dir = tempfile::tempdir().unwrap();
    let shot = out_dir("editor").join("handle.png");
    let (scene, script) = one_layer_session(
        dir.path(),
        "handle",
        "stay further away from the laptop",
        0.4,
        &shot,
    );
    let moves = r#"
        # 60 pixels further out from the ring's centre, in two moves.
        half=$(awk -v x=$1 -v y=$2 -v cx=$3 -v cy=$4 'BEGIN { d = sqrt((x-cx)^2 + (y-cy)^2); printf "%d %d", x + 30*(x-cx)/d, y + 30*(y-cy)/d }')
        far=$(awk -v x=$1 -v y=$2 -v cx=$3 -v cy=$4 'BEGIN { d = sqrt((x-cx)^2 + (y-cy)^2); printf "%d %d", x + 60*(x-cx)/d, y + 60*(y-cy)/d }')
        xdotool mousemove --window "$window" $1 $2; sleep 0.3
        xdotool mousedown 1; sleep 0.3
        xdotool mousemove --window "$window" $half; sleep 0.3
        xdotool mousemove --window "$window" $far; sleep 0.3
        xdotool mouseup 1; sleep 0.5
    "#;
    let stdout = run_with_x_input(&scene, &script, r"handle (", HANDLE_POSITIONS, moves);
    assert!(stdout.contains("handle ("), "no handle on screen: {stdout}");
    let saved = latte_core::scene::Scene::load(&scene).unwrap().scene;
    let locality = saved.edits[0].locality;
    assert!(
        locality > 0.45,
        "dragging the ring outward left the locality at {locality}\n{stdout}"
    );
    // The handle is drawn: orange pixels in the 3D view.
    let img = image::open(&shot).unwrap().to_rgba8();
    let orange = (40..490)
        .flat_map(|y| (340..1020).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let p = img.get_pixel(x, y);
            p[0] > 200 && (80..160).contains(&p[1]) && p[2] < 60
        })
        .count();
    assert!(orange > 100, "no handle drawn: {orange} orange pixels");
}

/// A waypoint of the scene's trajectory, dragged up with Shift held (real X input): it rises,
/// its neighbours follow less, the fixed start stays, and the saved file holds the new path.
#[test]
fn shift_dragging_a_waypoint_raises_the_path_smoothly() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("waypoint.ron");
    std::fs::copy(root().join("scenes/tabletop.ron"), &scene).unwrap();
    let before = latte_core::scene::Scene::load(&scene)
        .unwrap()
        .scene
        .trajectory();
    let script = serde_json::json!({
        "engine": "field",
        "paused": true,
        "screenshot": out_dir("editor").join("waypoint.png"),
        "fps_frames": 900,
        "steps": ["redo"],
    });
    let moves = r#"
        xdotool mousemove --window "$window" $2 $3; sleep 0.3
        xdotool keydown shift; sleep 0.2
        xdotool mousedown 1; sleep 0.3
        xdotool mousemove --window "$window" $2 $(($3 - 20)); sleep 0.3
        xdotool mousemove --window "$window" $2 $(($3 - 40)); sleep 0.3
        xdotool mouseup 1; sleep 0.2
        xdotool keyup shift; sleep 0.5
    "#;
    let stdout = run_with_x_input(
        &scene,
        &script,
        r"waypoint .* at (",
        r"s/.*waypoint \([0-9]*\) at (\([0-9.-]*\), \([0-9.-]*\)).*/\1 \2 \3/p",
        moves,
    );
    let middle: usize = stdout
        .split("waypoint ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no waypoint position in {stdout}"));
    let after = latte_core::scene::Scene::load(&scene)
        .unwrap()
        .scene
        .trajectory();
    assert_eq!(after.len(), before.len());
    let lift = |i: usize| after.waypoints[i].position[2] - before.waypoints[i].position[2];
    assert!(
        lift(middle) > 0.01,
        "the waypoint rose by {}\n{stdout}",
        lift(middle)
    );
    assert!(lift(middle - 1) > 0.0 && lift(middle - 1) < lift(middle));
    assert_eq!(after.waypoints[0], before.waypoints[0]);
    // Up only: x and y stay.
    for (a, b) in after.waypoints.iter().zip(&before.waypoints) {
        assert!((a.position[0] - b.position[0]).abs() < 1e-9);
        assert!((a.position[1] - b.position[1]).abs() < 1e-9);
    }
}

/// With a layer selected, a click on an object in the 3D view (real X input) binds the layer
/// to that object; Ctrl+S saves the binding.
#[test]
fn clicking_an_object_binds_the_selected_layer_to_it() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, script) = one_layer_session(
        dir.path(),
        "bind",
        "go slower near the laptop",
        0.3,
        &out_dir("editor").join("bind.png"),
    );
    let moves = r#"
        xdotool mousemove --window "$window" $1 $2; sleep 0.3
        xdotool click 1; sleep 0.5
    "#;
    let stdout = run_with_x_input(
        &scene,
        &script,
        r"objects at",
        r"s/.*bottle (\([0-9.-]*\), \([0-9.-]*\)).*/\1 \2/p",
        moves,
    );
    assert!(stdout.contains("bottle ("), "{stdout}");
    let saved = latte_core::scene::Scene::load(&scene).unwrap().scene;
    assert_eq!(
        saved.edits[0].object.as_deref(),
        Some("bottle"),
        "the click did not bind the layer\n{stdout}"
    );
}

/// A shift layer's handle is an arrow: dragging its tip further out (real X input) raises the
/// layer's strength; Ctrl+S saves it.
#[test]
fn dragging_a_shift_layers_arrow_raises_its_strength() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, script) = one_layer_session(
        dir.path(),
        "arrow",
        "move up",
        0.5,
        &out_dir("editor").join("arrow.png"),
    );
    // 50 pixels further along the arrow, from its tail through its tip.
    let moves = r#"
        far=$(awk -v x=$1 -v y=$2 -v cx=$3 -v cy=$4 'BEGIN { d = sqrt((x-cx)^2 + (y-cy)^2); printf "%d %d", x + 50*(x-cx)/d, y + 50*(y-cy)/d }')
        xdotool mousemove --window "$window" $1 $2; sleep 0.3
        xdotool mousedown 1; sleep 0.3
        xdotool mousemove --window "$window" $far; sleep 0.4
        xdotool mouseup 1; sleep 0.5
    "#;
    let stdout = run_with_x_input(&scene, &script, r"handle (", HANDLE_POSITIONS, moves);
    assert!(stdout.contains("handle ("), "no arrow on screen: {stdout}");
    let saved = latte_core::scene::Scene::load(&scene).unwrap().scene;
    let strength = saved.edits[0].strength;
    assert!(
        strength > 1.2,
        "dragging the arrow's tip outward left the strength at {strength}\n{stdout}"
    );
}
