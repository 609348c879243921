//! A scripted session for tests and measurements, from `LATTE_EDITOR_SCRIPT` (JSON):
//! `{"command": "...", "locality": 0.6, "engine": "field", "screenshot": "out.png",
//!   "fps_frames": 120}`. It types the command, sets the locality, applies it, waits for the
//! result (and says how long it took), measures the frame rate, takes a screenshot through
//! Bevy's screenshot API and exits.

use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use serde::Deserialize;

use super::Editor;
use super::inference::Inference;
use crate::pipeline::Engine;

#[derive(Deserialize, Clone)]
struct Script {
    command: Option<String>,
    locality: Option<f64>,
    engine: Option<Engine>,
    screenshot: std::path::PathBuf,
    #[serde(default = "default_fps_frames")]
    fps_frames: u32,
}

fn default_fps_frames() -> u32 {
    90
}

#[derive(Resource)]
struct Run {
    script: Script,
    stage: Stage,
    frames: u32,
    fps_start: Option<std::time::Instant>,
    applied: Option<(std::time::Instant, u32)>,
}

#[derive(PartialEq, Debug)]
enum Stage {
    WaitReady,
    WaitResult,
    Measure,
    Shoot,
    WaitFile,
}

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
                    stage: Stage::WaitReady,
                    frames: 0,
                    fps_start: None,
                    applied: None,
                })
                .add_systems(Update, step);
            }
            Err(e) => eprintln!("latte: error: LATTE_EDITOR_SCRIPT is not a valid script: {e}"),
        }
    }
}

fn step(
    mut commands: Commands,
    mut run: ResMut<Run>,
    mut editor: ResMut<Editor>,
    mut inf: ResMut<Inference>,
    mut exit: MessageWriter<AppExit>,
    diagnostics: Res<bevy::diagnostic::DiagnosticsStore>,
) {
    run.frames += 1;
    if run.frames > 3000 {
        eprintln!(
            "latte: error: scripted session timed out in stage {:?}",
            run.stage
        );
        exit.write(AppExit::error());
        return;
    }
    match run.stage {
        Stage::WaitReady => {
            if inf.ready {
                if let Some(l) = run.script.locality {
                    editor.locality = l;
                }
                if let Some(e) = run.script.engine {
                    editor.engine = e;
                }
                match run.script.command.clone() {
                    Some(c) => {
                        editor.command = c;
                        super::ui::apply_command(&mut editor, &mut inf);
                        run.applied = Some((std::time::Instant::now(), run.frames));
                        run.stage = Stage::WaitResult;
                    }
                    None => run.stage = Stage::Measure,
                }
            }
        }
        Stage::WaitResult => {
            if !inf.busy() {
                if let Some(e) = &editor.error {
                    eprintln!("latte: scripted command failed: {e}");
                }
                if let Some((t, f)) = run.applied {
                    println!(
                        "latte: command to result in {:.0} ms ({} frames)",
                        t.elapsed().as_secs_f64() * 1000.0,
                        run.frames - f
                    );
                }
                run.stage = Stage::Measure;
            }
        }
        Stage::Measure => match run.fps_start {
            None => {
                run.fps_start = Some(std::time::Instant::now());
                run.frames = 0;
            }
            Some(t) if run.frames >= run.script.fps_frames => {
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
                run.stage = Stage::Shoot;
            }
            _ => {}
        },
        Stage::Shoot => {
            if let Some(dir) = run.script.screenshot.parent() {
                let _ = std::fs::create_dir_all(dir);
            }
            let _ = std::fs::remove_file(&run.script.screenshot);
            commands
                .spawn(Screenshot::primary_window())
                .observe(save_to_disk(run.script.screenshot.clone()));
            run.stage = Stage::WaitFile;
        }
        Stage::WaitFile => {
            if std::fs::metadata(&run.script.screenshot)
                .map(|m| m.len() > 0)
                .unwrap_or(false)
            {
                // Let the encoder finish writing.
                std::thread::sleep(std::time::Duration::from_millis(300));
                println!("latte: screenshot {}", run.script.screenshot.display());
                exit.write(AppExit::Success);
            }
        }
    }
}
