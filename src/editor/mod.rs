//! The editor: a Bevy window with the shared 3D view, an orbit camera with object picking and
//! dragging, egui panels (command box, locality slider, engine, history, grounding, side-by-side
//! speed profiles) and inference on a worker thread so the UI never blocks.

mod camera;
mod inference;
mod script;
mod ui;

use std::path::{Path, PathBuf};

use bevy::prelude::*;
use bevy::window::WindowCloseRequested;
use bevy_egui::{EguiPlugin, EguiPrimaryContextPass};

use crate::cli::GlobalArgs;
use crate::language::models;
use crate::pipeline::{ApplyResult, Engine};
use crate::scene::{Scene, TrajectorySpec};
use crate::view3d::{SceneViewPlugin, ViewState};

/// A step that would lose unsaved edits, waiting for the user's answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Pending {
    Quit,
    Open(PathBuf),
}

#[derive(Resource)]
pub struct Editor {
    pub scene_path: PathBuf,
    pub scene: Scene,
    pub saved: Option<Scene>,
    pub command: String,
    pub history: Vec<String>,
    pub history_pos: Option<usize>,
    /// (command, outcome) of recent applications, newest last.
    pub log: Vec<(String, String)>,
    /// The command the preview shows, re-run when the locality or the scene changes.
    pub active: Option<String>,
    pub locality: f64,
    pub engine: Engine,
    pub result: Option<ApplyResult>,
    pub status: String,
    pub error: Option<String>,
    pub undo: Vec<Scene>,
    pub redo: Vec<Scene>,
    pub pending: Option<Pending>,
    pub open_path: String,
    pub export_path: String,
    pub color_by_speed: bool,
    pub playing: bool,
    pub play_time: f64,
    pub plot_over_time: bool,
    pub revision: u64,
    pub selected: Option<usize>,
    /// The file at `scene_path` failed to load: never overwrite it with the placeholder scene.
    pub protect_path: bool,
}

impl Editor {
    fn new(path: &Path) -> Self {
        let (scene, saved, error) = match Scene::load(path) {
            Ok(l) => {
                for w in &l.warnings {
                    eprintln!("latte: warning: {w}");
                }
                (l.scene.clone(), Some(l.scene), None)
            }
            Err(e) => {
                eprintln!("latte: error: {e}");
                (empty_scene(), Some(empty_scene()), Some(e.to_string()))
            }
        };
        let protect = error.is_some();
        Self {
            scene_path: path.into(),
            scene,
            saved,
            command: String::new(),
            history: Vec::new(),
            history_pos: None,
            log: Vec::new(),
            active: None,
            locality: 0.5,
            engine: Engine::Model,
            result: None,
            status: "type a command and press Enter".into(),
            error,
            undo: Vec::new(),
            redo: Vec::new(),
            pending: None,
            open_path: path.display().to_string(),
            export_path: "trajectory.csv".into(),
            color_by_speed: false,
            playing: true,
            play_time: 0.0,
            plot_over_time: false,
            revision: 1,
            selected: None,
            protect_path: protect,
        }
    }

    pub fn dirty(&self) -> bool {
        self.saved.as_ref() != Some(&self.scene)
    }

    /// Records the current scene for undo before an edit.
    pub fn checkpoint(&mut self) {
        self.push_undo(self.scene.clone());
    }

    /// Records `before` as the state an edit started from.
    pub fn push_undo(&mut self, before: Scene) {
        self.undo.push(before);
        self.redo.clear();
    }

    pub fn touched(&mut self) {
        self.revision += 1;
    }

    pub fn undo(&mut self) {
        if let Some(s) = self.undo.pop() {
            let current = self.restore(s);
            self.redo.push(current);
        }
    }

    pub fn redo(&mut self) {
        if let Some(s) = self.redo.pop() {
            let current = self.restore(s);
            self.undo.push(current);
        }
    }

    /// Puts `scene` back as the current one and returns the scene it replaces.
    fn restore(&mut self, scene: Scene) -> Scene {
        self.result = None;
        self.active = None;
        self.touched();
        std::mem::replace(&mut self.scene, scene)
    }

    /// The modified trajectory becomes the original, so commands chain.
    pub fn accept(&mut self) {
        if let Some(r) = self.result.take() {
            self.checkpoint();
            self.scene.trajectory = TrajectorySpec::Waypoints(r.modified);
            self.active = None;
            self.status = "accepted: the modified trajectory is now the original".into();
            self.touched();
        }
    }

    pub fn open(&mut self, path: &Path) {
        match Scene::load(path) {
            Ok(l) => {
                self.checkpoint();
                self.scene = l.scene.clone();
                self.saved = Some(l.scene);
                self.scene_path = path.into();
                self.protect_path = false;
                self.result = None;
                self.active = None;
                self.error = None;
                self.status = format!("opened {}", path.display());
                for w in l.warnings {
                    self.status = w;
                }
                self.touched();
            }
            Err(e) => {
                eprintln!("latte: error: {e}");
                self.error = Some(e.to_string());
            }
        }
    }

    pub fn save(&mut self) {
        if self.protect_path {
            self.error = Some(format!(
                "{} did not load, so it is not overwritten; fix it and Open it again",
                self.scene_path.display()
            ));
            return;
        }
        match self.scene.save(&self.scene_path) {
            Ok(()) => {
                self.saved = Some(self.scene.clone());
                self.status = format!("saved {}", self.scene_path.display());
            }
            Err(e) => self.error = Some(format!("{}: cannot save: {e}", self.scene_path.display())),
        }
    }
}

fn empty_scene() -> Scene {
    Scene {
        name: "empty".into(),
        objects: vec![],
        trajectory: TrajectorySpec::Waypoints(vec![[0.0, 0.0, 0.2, 0.1], [0.5, 0.0, 0.2, 0.1]]),
        workspace: crate::scene::Workspace {
            min: [-0.5, -0.5, 0.0],
            max: [1.0, 0.5, 0.5],
        },
        platform: crate::scene::Platform::Drone { min_altitude: 0.0 },
        clearance: 0.02,
        speed_limits: Default::default(),
    }
}

pub struct EditorPlugin {
    pub scene: PathBuf,
    pub models_dir: PathBuf,
    pub model: Option<PathBuf>,
}

impl Plugin for EditorPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(Editor::new(&self.scene))
            .add_plugins(SceneViewPlugin)
            .add_plugins(inference::InferencePlugin {
                models_dir: self.models_dir.clone(),
                model: self.model.clone(),
            })
            .add_plugins(camera::CameraPlugin)
            .add_plugins(script::ScriptPlugin)
            .add_systems(Startup, spawn_ui_camera)
            .add_systems(EguiPrimaryContextPass, ui::panels)
            .add_systems(Update, (sync_view, playback, handle_close));
    }
}

/// egui gets a camera of its own, so narrowing the 3D camera's viewport to the space the
/// panels leave does not move the panels. It loads the 3D camera's image (same target, no MSAA,
/// so they share it), draws the panels over it and is the one camera that writes the window.
fn spawn_ui_camera(mut commands: Commands, mut settings: ResMut<bevy_egui::EguiGlobalSettings>) {
    settings.auto_create_primary_context = false;
    commands.spawn((
        bevy_egui::PrimaryEguiContext,
        Camera2d,
        Msaa::Off,
        bevy::camera::visibility::RenderLayers::none(),
        Camera {
            order: 1,
            output_mode: bevy::camera::CameraOutputMode::Write {
                blend_state: Some(bevy::render::render_resource::BlendState::REPLACE),
                clear_color: ClearColorConfig::None,
            },
            clear_color: ClearColorConfig::None,
            ..default()
        },
    ));
}

fn sync_view(editor: Res<Editor>, mut view: ResMut<ViewState>) {
    if view.revision != editor.revision || view.scene.is_none() {
        view.scene = Some(editor.scene.clone());
        view.scene_dir = editor.scene_path.parent().map(std::path::PathBuf::from);
        view.revision = editor.revision;
    }
    view.original = editor.scene.trajectory().waypoints;
    view.modified = editor.result.as_ref().map(|r| r.modified.clone());
    view.adjusted = editor
        .result
        .as_ref()
        .map(|r| r.adjusted.clone())
        .unwrap_or_default();
    view.highlight = editor
        .result
        .as_ref()
        .and_then(|r| r.grounding_detail.as_ref())
        .and_then(|g| g.referred);
    view.color_by_speed = editor.color_by_speed;
    view.selected = editor.selected;
    view.playback = Some(editor.play_time);
}

fn playback(mut editor: ResMut<Editor>, time: Res<Time>) {
    if editor.playing {
        editor.play_time += time.delta_secs_f64();
    }
}

fn handle_close(
    mut editor: ResMut<Editor>,
    mut requests: MessageReader<WindowCloseRequested>,
    mut exit: MessageWriter<AppExit>,
) {
    for _ in requests.read() {
        if editor.dirty() {
            editor.pending = Some(Pending::Quit);
        } else {
            exit.write(AppExit::Success);
        }
    }
}

pub fn run(scene: &Path, global: &GlobalArgs, model: Option<PathBuf>) -> anyhow::Result<()> {
    let models_dir = models::models_dir(global.models_dir.as_deref());
    // A scripted session's screenshot must show every pipeline: compile each when first
    // needed. Interactive sessions compile in the background and never stall a frame.
    let scripted = std::env::var_os("LATTE_EDITOR_SCRIPT").is_some();
    App::new()
        .add_plugins(
            DefaultPlugins
                .set(WindowPlugin {
                    primary_window: Some(Window {
                        title: format!("latte — {}", scene.display()),
                        resolution: (1280u32, 720u32).into(),
                        ..default()
                    }),
                    close_when_requested: false,
                    ..default()
                })
                .set(bevy::render::RenderPlugin {
                    synchronous_pipeline_compilation: scripted,
                    ..default()
                }),
        )
        .add_plugins(EguiPlugin {
            bindless_mode_array_size: None,
            ..default()
        })
        .add_plugins(FastEguiShader)
        .add_plugins(bevy::diagnostic::FrameTimeDiagnosticsPlugin::default())
        .add_plugins(EditorPlugin {
            scene: scene.into(),
            models_dir,
            model,
        })
        .run();
    Ok(())
}

/// Replaces bevy_egui's shader with one that converts colours per vertex instead of per pixel
/// (see `assets/shaders/egui_fast.wgsl`). Added after `EguiPlugin`, which registers the original
/// under the same handle; bindless mode stays off because the replacement has no bindless path.
struct FastEguiShader;

impl Plugin for FastEguiShader {
    fn build(&self, app: &mut App) {
        let shader = bevy::shader::Shader::from_wgsl(
            include_str!("../../assets/shaders/egui_fast.wgsl"),
            "latte/egui_fast.wgsl",
        );
        let _ = app
            .world_mut()
            .resource_mut::<Assets<bevy::shader::Shader>>()
            .insert(bevy_egui::render::EGUI_SHADER_HANDLE.id(), shader);
    }
}
