//! A scripted session for tests and measurements, from `LATTE_EDITOR_SCRIPT` (JSON):
//! `{"command": "...", "locality": 0.6, "engine": "field", "screenshot": "out.png",
//!   "fps_frames": 120, "feasibility": true, "rerun": true, "paused": true, "steps": [...]}`.
//! It types the command, sets the locality, applies it, waits for the result (and says how
//! long it took), runs the steps, measures the frame rate, takes a screenshot through Bevy's
//! screenshot API and exits. Steps are what a person does with the panels — `{"apply": TEXT}`,
//! `"accept"`, `{"toggle_layer": I}`, `{"layer_locality": [I, L]}`, `{"layer_strength": [I, S]}`,
//! `{"move_layer": [I, J]}`, `{"delete_layer": I}`, `{"select_layer": I}`, `{"choose_object": NAME}`, `"undo"`, `"redo"`, `"save"`,
//! `{"drop_file": PATH}` (as the window system delivers a dropped file) and
//! `{"screenshot": PATH}` — each followed by a wait until the result is recomputed, and a line
//! `latte: step N …: layers K/M on, result R` where R digests the trajectory shown (and, with a
//! layer selected, where its handle is on screen).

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
    /// Stop the moving tip markers, so screenshots of the same result are the same picture.
    #[serde(default)]
    paused: bool,
    #[serde(default)]
    steps: Vec<Step>,
}

#[derive(Deserialize, Clone, Debug)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
enum Step {
    Apply(String),
    Accept,
    ToggleLayer(usize),
    LayerLocality(usize, f64),
    LayerStrength(usize, f64),
    MoveLayer(usize, usize),
    DeleteLayer(usize),
    SelectLayer(usize),
    ChooseObject(String),
    Undo,
    Redo,
    Save,
    DropFile(PathBuf),
    Screenshot(PathBuf),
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
    Steps,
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
    /// The next step, and the frame the current one was done at (its wait has begun).
    step: usize,
    step_done_at: Option<u32>,
}

/// Set by the observer of a step's screenshot once it is written.
#[derive(Resource, Default)]
struct ShotWritten(bool);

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
                    step: 0,
                    step_done_at: None,
                })
                .init_resource::<ShotWritten>()
                .init_state::<Stage>()
                .add_systems(
                    Update,
                    (
                        count_frames,
                        wait_ready.run_if(in_state(Stage::WaitReady)),
                        wait_result.run_if(in_state(Stage::WaitResult)),
                        run_steps.run_if(in_state(Stage::Steps)),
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
    mut playback: ResMut<super::Playback>,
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
    if run.script.paused {
        playback.playing = false;
        playback.time = 0.0;
    }
    match run.script.command.clone() {
        Some(c) => {
            session.command = c;
            super::ui::apply_command(&doc, &mut session, &mut inf);
            run.applied = Some((Instant::now(), run.frames));
            next.set(Stage::WaitResult);
        }
        None => next.set(Stage::Steps),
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
    next.set(Stage::Steps);
}

/// Does each step as the panels would, then waits for the worker to catch up (and for a
/// step's screenshot to be written) before the next.
#[allow(clippy::too_many_arguments)]
fn run_steps(
    mut run: ResMut<Run>,
    mut doc: ResMut<Document>,
    mut session: ResMut<Session>,
    mut ui: ResMut<super::UiState>,
    mut inf: ResMut<Inference>,
    mut shot: ResMut<ShotWritten>,
    camera: Single<(&Camera, &GlobalTransform), With<Camera3d>>,
    mut drops: MessageWriter<bevy::window::FileDragAndDrop>,
    window: Single<Entity, With<bevy::window::PrimaryWindow>>,
    mut commands: Commands,
    mut next: ResMut<NextState<Stage>>,
) {
    if let Some(at) = run.step_done_at {
        // A few frames for the change to reach the worker, then its reply.
        if run.frames < at + 3 || !inf.settled(&doc, &session) || !shot.0 {
            return;
        }
        let step = &run.script.steps[run.step];
        let on = doc.scene.edits.iter().filter(|l| l.enabled).count();
        let (referred, understood) = session
            .result
            .as_ref()
            .map(|r| (r.referred().map(str::to_string), r.understood()))
            .unwrap_or_default();
        let handle = super::camera::handle_on_screen(&doc, &session, &ui, *camera)
            .map(|(grab, from)| {
                format!(
                    ", handle ({:.0}, {:.0}) from ({:.0}, {:.0})",
                    grab.x, grab.y, from.x, from.y
                )
            })
            .unwrap_or_default();
        // The middle waypoint of the scene's trajectory and each object's centre, in window
        // coordinates, for sessions that drag or click them.
        let (cam, cam_tf) = *camera;
        let on_screen = |p: [f64; 3]| {
            cam.world_to_viewport(cam_tf, latte_view::view3d::to_bevy(p))
                .map(|v| format!("({:.0}, {:.0})", v.x, v.y))
                .unwrap_or_else(|_| "(off screen)".into())
        };
        let middle = doc.original.len() / 2;
        let objects: Vec<String> = doc
            .scene
            .objects
            .iter()
            .map(|o| format!("{} {}", o.name, on_screen(o.position)))
            .collect();
        let waypoint = format!(
            ", waypoint {middle} at {}, objects at {}",
            on_screen(doc.original.waypoints[middle].position),
            objects.join(" | ")
        );
        println!(
            "latte: step {} {step:?}: doc {}, layers {on}/{} on, result {}, preview acts on {}, understood {}, status {}{}{handle}{waypoint}",
            run.step + 1,
            doc.path.display(),
            doc.scene.edits.len(),
            digest(session.current(&doc)),
            referred.as_deref().unwrap_or("-"),
            understood.as_deref().unwrap_or("-"),
            session.status,
            session
                .error
                .as_ref()
                .map(|e| format!(", error {e}"))
                .unwrap_or_default()
        );
        run.step += 1;
        run.step_done_at = None;
    }
    let Some(step) = run.script.steps.get(run.step).cloned() else {
        next.set(Stage::Measure);
        return;
    };
    shot.0 = true;
    let layers = doc.scene.edits.len();
    let check = |i: usize| {
        if i >= layers {
            eprintln!("latte: error: step {step:?}: there are only {layers} layers");
        }
        i < layers
    };
    match &step {
        Step::Apply(text) => {
            session.command = text.clone();
            super::ui::apply_command(&doc, &mut session, &mut inf);
        }
        Step::Accept => super::accept(&mut doc, &mut session),
        Step::ToggleLayer(i) if check(*i) => {
            super::edit_layers(&mut doc, None, |e| e[*i].enabled = !e[*i].enabled)
        }
        Step::LayerLocality(i, l) if check(*i) => {
            super::edit_layers(&mut doc, None, |e| e[*i].locality = *l)
        }
        Step::LayerStrength(i, v) if check(*i) => {
            super::edit_layers(&mut doc, None, |e| e[*i].strength = *v)
        }
        Step::MoveLayer(i, j) if check(*i) && check(*j) => {
            super::edit_layers(&mut doc, None, |e| {
                let l = e.remove(*i);
                e.insert(*j, l);
            })
        }
        Step::DeleteLayer(i) if check(*i) => super::edit_layers(&mut doc, None, |e| {
            e.remove(*i);
        }),
        Step::SelectLayer(i) if check(*i) => ui.selected_layer = Some(*i),
        Step::ChooseObject(name) => session.object = Some(name.clone()),
        Step::Undo => super::undo(&mut doc, &mut session),
        Step::Redo => super::redo(&mut doc, &mut session),
        Step::Save => super::save(&mut doc, &mut session),
        Step::DropFile(path) => {
            drops.write(bevy::window::FileDragAndDrop::DroppedFile {
                window: *window,
                path_buf: path.clone(),
            });
        }
        Step::Screenshot(path) => {
            shot.0 = false;
            let path = path.clone();
            commands.spawn(Screenshot::primary_window()).observe(
                move |captured: On<ScreenshotCaptured>, mut shot: ResMut<ShotWritten>| {
                    if let Err(e) = save_screenshot(&path, &captured.image) {
                        eprintln!("latte: error: {e:#}");
                    }
                    shot.0 = true;
                },
            );
        }
        _ => {}
    }
    run.step_done_at = Some(run.frames);
}

/// A short digest of a trajectory's numbers: equal trajectories give equal digests.
fn digest(t: &latte_core::trajectory::Trajectory) -> String {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for w in &t.waypoints {
        for v in w.to_array() {
            v.to_bits().hash(&mut h);
        }
    }
    format!("{:016x}", h.finish())
}

fn measure(
    mut run: ResMut<Run>,
    diagnostics: Res<bevy::diagnostic::DiagnosticsStore>,
    session: Res<Session>,
    doc: Res<Document>,
    mut next: ResMut<NextState<Stage>>,
) {
    let Some(t) = run.fps_start else {
        println!(
            "latte: session: doc {}, locality {:.2}, engine {}, {} command(s) in the history",
            doc.path.display(),
            session.locality,
            latte_core::Choice::name(session.engine),
            session.history.len()
        );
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
