//! A scripted session for tests and measurements, from `LATTE_EDITOR_SCRIPT` (JSON):
//! `{"command": "...", "locality": 0.6, "engine": "field", "screenshot": "out.png",
//!   "fps_frames": 120, "feasibility": true, "rerun": true}`. It types the command, sets the locality, applies it, waits for the
//! result (and says how long it took), measures the frame rate, takes a screenshot through
//! Bevy's screenshot API and exits.

use std::path::PathBuf;
use std::time::Instant;

use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use serde::Deserialize;

use latte_core::pipeline::Engine;

use super::inference::Inference;
use super::{Document, Session};

#[derive(Deserialize, Clone)]
struct Script {
    command: Option<String>,
    locality: Option<f64>,
    engine: Option<Engine>,
    /// Show the feasibility plots instead of the speed profiles, and colour the modified path
    /// by clearance.
    #[serde(default)]
    feasibility: bool,
    /// Turn on "stream to Rerun" before applying the command.
    #[serde(default)]
    rerun: bool,
    /// Open the F1 overlay.
    #[serde(default)]
    help: bool,
    screenshot: PathBuf,
    #[serde(default = "default_fps_frames")]
    fps_frames: u32,
}

fn default_fps_frames() -> u32 {
    90
}

/// Where the scripted session is.
#[derive(States, Debug, Clone, PartialEq, Eq, Hash, Default)]
enum Stage {
    #[default]
    WaitReady,
    WaitResult,
    Measure,
    /// The screenshot is requested; its observer saves it and ends the session.
    Shoot,
}

#[derive(Resource)]
struct Run {
    script: Script,
    /// Frames since start (a time-out), then since the frame-rate measurement began.
    frames: u32,
    fps_start: Option<Instant>,
    applied: Option<(Instant, u32)>,
}

/// Frames a session may take before it gives up.
const MAX_FRAMES: u32 = 3000;

pub struct ScriptPlugin;

impl Plugin for ScriptPlugin {
    fn build(&self, app: &mut App) {
        let Ok(text) = std::env::var("LATTE_EDITOR_SCRIPT") else {
            return;
        };
        match serde_json::from_str::<Script>(&text) {
            Ok(script) => {
                app.insert_resource(Run {
                    script,
                    frames: 0,
                    fps_start: None,
                    applied: None,
                })
                .init_state::<Stage>()
                .add_systems(
                    Update,
                    (
                        count_frames,
                        wait_ready.run_if(in_state(Stage::WaitReady)),
                        wait_result.run_if(in_state(Stage::WaitResult)),
                        measure.run_if(in_state(Stage::Measure)),
                    )
                        .chain()
                        .in_set(super::EditorSet::Receive),
                )
                .add_systems(OnEnter(Stage::Shoot), shoot);
            }
            Err(e) => eprintln!("latte: error: LATTE_EDITOR_SCRIPT is not a valid script: {e}"),
        }
    }
}

fn count_frames(mut run: ResMut<Run>, stage: Res<State<Stage>>, mut exit: MessageWriter<AppExit>) {
    run.frames += 1;
    if run.frames > MAX_FRAMES {
        eprintln!(
            "latte: error: scripted session timed out in stage {:?}",
            stage.get()
        );
        exit.write(AppExit::error());
    }
}

/// Types the command, sets locality and engine, and applies it once the pipeline is loaded.
fn wait_ready(
    mut run: ResMut<Run>,
    doc: Res<Document>,
    mut ui: ResMut<super::UiState>,
    mut session: ResMut<Session>,
    mut inf: ResMut<Inference>,
    mut next: ResMut<NextState<Stage>>,
) {
    if !inf.ready {
        return;
    }
    if let Some(l) = run.script.locality {
        session.locality = l;
    }
    if let Some(e) = run.script.engine {
        session.engine = e;
    }
    ui.show_feasibility = run.script.feasibility;
    ui.color_by_clearance = run.script.feasibility;
    ui.stream_to_rerun = run.script.rerun;
    ui.show_help = run.script.help;
    match run.script.command.clone() {
        Some(c) => {
            session.command = c;
            super::ui::apply_command(&doc, &mut session, &mut inf);
            run.applied = Some((Instant::now(), run.frames));
            next.set(Stage::WaitResult);
        }
        None => next.set(Stage::Measure),
    }
}

fn wait_result(
    run: Res<Run>,
    session: Res<Session>,
    inf: Res<Inference>,
    mut next: ResMut<NextState<Stage>>,
) {
    if inf.busy() {
        return;
    }
    if let Some(e) = &session.error {
        eprintln!("latte: scripted command failed: {e}");
    }
    println!("latte: status: {}", session.status);
    if let Some((t, f)) = run.applied {
        println!(
            "latte: command to result in {:.0} ms ({} frames)",
            t.elapsed().as_secs_f64() * 1000.0,
            run.frames - f
        );
    }
    next.set(Stage::Measure);
}

fn measure(
    mut run: ResMut<Run>,
    diagnostics: Res<bevy::diagnostic::DiagnosticsStore>,
    mut next: ResMut<NextState<Stage>>,
) {
    let Some(t) = run.fps_start else {
        run.fps_start = Some(Instant::now());
        run.frames = 0;
        return;
    };
    if run.frames < run.script.fps_frames {
        return;
    }
    let fps = run.frames as f64 / t.elapsed().as_secs_f64();
    // Bevy's own figure: the mean over its last 20 frame times.
    let bevy_fps = diagnostics
        .get(&bevy::diagnostic::FrameTimeDiagnosticsPlugin::FPS)
        .and_then(|d| d.average())
        .unwrap_or(f64::NAN);
    println!(
        "latte: editor frame rate {fps:.1} fps over {} frames \
         (Bevy frame-time diagnostics: {bevy_fps:.1} fps)",
        run.frames
    );
    next.set(Stage::Shoot);
}

/// Requests a screenshot of the window; the session ends when it has been written.
fn shoot(mut commands: Commands, run: Res<Run>) {
    let path = run.script.screenshot.clone();
    if let Some(dir) = path.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    commands.spawn(Screenshot::primary_window()).observe(
        move |captured: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
            match save_screenshot(&path, &captured.image) {
                Ok(()) => {
                    println!("latte: screenshot {}", path.display());
                    exit.write(AppExit::Success);
                }
                Err(e) => {
                    eprintln!("latte: error: {e:#}");
                    exit.write(AppExit::error());
                }
            }
        },
    );
}

fn save_screenshot(path: &std::path::Path, image: &Image) -> anyhow::Result<()> {
    let picture = image
        .clone()
        .try_into_dynamic()
        .map_err(|e| anyhow::anyhow!("cannot read the screenshot: {e:?}"))?;
    picture
        .to_rgb8()
        .save(path)
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))
}
