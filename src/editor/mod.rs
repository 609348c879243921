//! The editor: a Bevy window with the shared 3D view, an orbit camera with object picking and
//! dragging, egui panels (command box, locality slider, engine, history, grounding, side-by-side
//! speed profiles) and inference on a worker thread so the UI never blocks.
//!
//! State is split by what it is: the [`Document`] (scene and undo history), the [`Session`]
//! (commands and the last result), [`UiState`] (widgets) and [`Playback`]. Each frame runs
//! [`EditorSet::Receive`] → [`EditorSet::Sync`] → the view's draw set; egui runs in its own pass.

mod camera;
mod inference;
mod live;
mod prefs;
mod script;
mod ui;

use std::path::{Path, PathBuf};

use bevy::prelude::*;
use bevy::window::WindowCloseRequested;
use bevy_egui::{EguiPlugin, EguiPrimaryContextPass};

use latte_core::layers::{Layer, Replay};
use latte_core::model::ModelSource;
use latte_core::pipeline::{DEFAULT_LOCALITY, Edit, Engine};
use latte_core::scene::{LoadedScene, Platform, Scene, SceneError, TrajectorySpec, Workspace};
use latte_core::trajectory::{Trajectory, Waypoint};
use latte_view::view3d::{SceneViewPlugin, ViewSet, ViewState};

/// A step that would lose unsaved edits, waiting for the user's answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Pending {
    Quit,
    Open(PathBuf),
}

/// The document: the scene being edited, where it lives, and its undo history.
#[derive(Resource)]
pub struct Document {
    pub path: PathBuf,
    pub scene: Scene,
    /// The scene's trajectory as waypoints (a spline fit for `Via` scenes), refreshed by
    /// `touched`, so nothing re-fits it every frame.
    pub original: Trajectory,
    saved: Option<Scene>,
    undo: Vec<Scene>,
    redo: Vec<Scene>,
    /// Bumped on every change of the scene; views compare it instead of the scene.
    pub revision: u64,
    /// The file at `path` failed to load: never overwrite it with the placeholder scene.
    protect_path: bool,
    /// The key of the last coalesced checkpoint (see `checkpoint_coalesced`).
    coalesce: Option<String>,
}

impl Document {
    fn new(
        loaded: Result<LoadedScene, SceneError>,
        fallback_path: PathBuf,
    ) -> (Self, Vec<String>, Option<String>) {
        let (path, scene, notes, error) = match loaded {
            Ok(l) => (l.path, l.scene, l.warnings, None),
            Err(e) => (fallback_path, empty_scene(), vec![], Some(e.to_string())),
        };
        let doc = Self {
            original: scene.trajectory(),
            saved: Some(scene.clone()),
            scene,
            path,
            undo: Vec::new(),
            redo: Vec::new(),
            revision: 1,
            protect_path: error.is_some(),
            coalesce: None,
        };
        (doc, notes, error)
    }

    pub fn dirty(&self) -> bool {
        self.saved.as_ref() != Some(&self.scene)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Records the current scene for undo before an edit.
    pub fn checkpoint(&mut self) {
        self.push_undo(self.scene.clone());
    }

    /// `checkpoint`, unless the last one was made under the same `key` with nothing in
    /// between (one slider drag, one undo step).
    pub fn checkpoint_coalesced(&mut self, key: Option<&str>) {
        if key.is_none() || self.coalesce.as_deref() != key {
            self.checkpoint();
        }
        self.coalesce = key.map(str::to_string);
    }

    /// The next coalesced checkpoint starts a new undo step (a slider drag ended).
    pub fn end_coalesce(&mut self) {
        self.coalesce = None;
    }

    /// Records `before` as the state an edit started from.
    pub fn push_undo(&mut self, before: Scene) {
        self.undo.push(before);
        self.redo.clear();
        self.coalesce = None;
    }

    /// Call after every change of `scene`.
    pub fn touched(&mut self) {
        self.original = self.scene.trajectory();
        self.revision += 1;
    }

    /// Steps back; false when there is nothing to undo.
    pub fn undo(&mut self) -> bool {
        let Some(s) = self.undo.pop() else {
            return false;
        };
        let current = self.restore(s);
        self.redo.push(current);
        true
    }

    pub fn redo(&mut self) -> bool {
        let Some(s) = self.redo.pop() else {
            return false;
        };
        let current = self.restore(s);
        self.undo.push(current);
        true
    }

    /// Puts `scene` back as the current one and returns the scene it replaces.
    fn restore(&mut self, scene: Scene) -> Scene {
        self.coalesce = None;
        let replaced = std::mem::replace(&mut self.scene, scene);
        self.touched();
        replaced
    }

    /// `waypoints` become the scene's own trajectory and the edit stack is emptied (Flatten),
    /// undoably.
    pub fn set_trajectory(&mut self, waypoints: Vec<Waypoint>) {
        self.checkpoint();
        self.scene.trajectory = TrajectorySpec::Waypoints(waypoints);
        self.scene.edits.clear();
        self.touched();
    }

    /// Replaces the document with the scene at `path`; on failure nothing changes. The undo
    /// history belongs to the old file and goes with it, so an undo can never put the old
    /// scene under the new file's name.
    pub fn open(&mut self, path: &Path) -> Result<Vec<String>, SceneError> {
        let l = Scene::load(path)?;
        self.undo.clear();
        self.redo.clear();
        self.coalesce = None;
        self.scene = l.scene.clone();
        self.saved = Some(l.scene);
        self.path = path.into();
        self.protect_path = false;
        self.touched();
        Ok(l.warnings)
    }

    /// Saves atomically to `path`.
    pub fn save(&mut self) -> Result<(), String> {
        if self.protect_path {
            return Err(format!(
                "{} did not load, so it is not overwritten; fix it and Open it again",
                self.path.display()
            ));
        }
        self.scene
            .save(&self.path)
            .map_err(|e| format!("{}: cannot save: {e:#}", self.path.display()))?;
        self.saved = Some(self.scene.clone());
        Ok(())
    }
}

/// The command session: what is typed, what was applied, and the last result.
#[derive(Resource)]
pub struct Session {
    pub command: String,
    pub history: Vec<String>,
    pub history_pos: Option<usize>,
    /// (command, outcome) of recent applications, newest last.
    pub log: Vec<(String, String)>,
    /// The command the preview shows, re-run when the locality or the scene changes.
    pub active: Option<String>,
    pub locality: f64,
    pub engine: Engine,
    /// The object the user chose for the active command (grounding decides when `None`).
    pub object: Option<String>,
    /// The preview: the active command applied on top of the edit stack.
    pub result: Option<Edit>,
    /// The document's edit stack, replayed (`None` while it has no layers).
    pub stack: Option<Replay>,
    pub status: String,
    pub error: Option<String>,
}

impl Session {
    fn new(status: String, error: Option<String>) -> Self {
        Self {
            command: String::new(),
            history: Vec::new(),
            history_pos: None,
            log: Vec::new(),
            active: None,
            locality: DEFAULT_LOCALITY,
            engine: Engine::Model,
            object: None,
            result: None,
            stack: None,
            status,
            error,
        }
    }

    /// The layer the active command would become.
    pub fn preview_layer(&self, command: &str) -> Layer {
        Layer {
            object: self.object.clone(),
            ..Layer::new(command, self.engine, self.locality)
        }
    }

    /// The trajectory shown as the result: the preview's, else the stack's, else the scene's.
    pub fn current<'a>(&'a self, doc: &'a Document) -> &'a Trajectory {
        self.shown().map_or(&doc.original, |e| &e.modified)
    }

    /// The edit whose result is shown: the preview, else the stack's last enabled layer.
    pub fn shown(&self) -> Option<&Edit> {
        self.result
            .as_ref()
            .or_else(|| self.stack.as_ref().and_then(Replay::last))
    }

    /// The preview no longer matches the scene (undo, redo, open).
    pub fn clear_result(&mut self) {
        self.result = None;
        self.active = None;
        self.object = None;
    }
}

/// Widget state: text fields, toggles, the selection and a waiting question.
#[derive(Resource)]
pub struct UiState {
    pub pending: Option<Pending>,
    pub open_path: String,
    pub export_path: String,
    pub color_by_speed: bool,
    pub color_by_clearance: bool,
    pub plot_over_time: bool,
    /// The bottom panel shows speed, acceleration and clearance against the limits.
    pub show_feasibility: bool,
    pub selected: Option<usize>,
    /// Send each result to a running Rerun viewer (see `live`).
    pub stream_to_rerun: bool,
    /// The F1 overlay of what one can say.
    pub show_help: bool,
    /// The edit layer being re-tuned; a click on an object binds it to this layer.
    pub selected_layer: Option<usize>,
}

/// The moving tip markers.
#[derive(Resource)]
pub struct Playback {
    pub playing: bool,
    pub time: f64,
}

/// Editor actions that touch more than one resource.
pub fn undo(doc: &mut Document, session: &mut Session) {
    if doc.undo() {
        session.clear_result();
    }
}

pub fn redo(doc: &mut Document, session: &mut Session) {
    if doc.redo() {
        session.clear_result();
    }
}

/// The previewed command becomes the top layer of the edit stack, so commands chain and each
/// stays re-tunable.
pub fn accept(doc: &mut Document, session: &mut Session) {
    let (Some(r), Some(command)) = (session.result.take(), session.active.take()) else {
        return;
    };
    let layer = session.preview_layer(&command);
    session.object = None;
    doc.checkpoint();
    doc.scene.edits.push(layer);
    doc.touched();
    // Shown at once; the worker's replay (which reuses every earlier layer) confirms it.
    let mut stack = session.stack.take().unwrap_or_else(|| Replay {
        edits: vec![],
        result: doc.original.clone(),
    });
    stack.edits.resize(doc.scene.edits.len() - 1, None);
    stack.result = r.modified.clone();
    stack.edits.push(Some(r));
    session.stack = Some(stack);
    session.status = format!(
        "accepted as layer {}: \"{command}\" (re-tune, switch off or reorder it under Edit layers)",
        doc.scene.edits.len()
    );
}

/// Changes the edit stack undoably. Slider drags pass the same `coalesce` key every frame, so
/// one drag is one undo step.
pub fn edit_layers(
    doc: &mut Document,
    coalesce: Option<&str>,
    change: impl FnOnce(&mut Vec<Layer>),
) {
    let before = doc.scene.edits.clone();
    let mut edits = before.clone();
    change(&mut edits);
    if edits == before {
        return;
    }
    doc.checkpoint_coalesced(coalesce);
    doc.scene.edits = edits;
    doc.touched();
}

/// Bakes the stack's result into the scene's trajectory and empties the stack (undoable).
pub fn flatten(doc: &mut Document, session: &mut Session) {
    let Some(stack) = session.stack.take() else {
        return;
    };
    doc.set_trajectory(stack.result.waypoints);
    session.status = "flattened: the layers' result is now the scene's trajectory".into();
}

pub fn open(doc: &mut Document, session: &mut Session, path: &Path) {
    match doc.open(path) {
        Ok(warnings) => {
            session.clear_result();
            session.stack = None;
            session.error = None;
            session.status = warnings
                .into_iter()
                .last()
                .unwrap_or_else(|| format!("opened {}", path.display()));
        }
        Err(e) => {
            eprintln!("latte: error: {e}");
            session.error = Some(e.to_string());
        }
    }
}

pub fn save(doc: &mut Document, session: &mut Session) {
    match doc.save() {
        Ok(()) => session.status = format!("saved {}", doc.path.display()),
        Err(e) => session.error = Some(e),
    }
}

fn empty_scene() -> Scene {
    Scene {
        name: "empty".into(),
        objects: vec![],
        trajectory: TrajectorySpec::Waypoints(vec![
            Waypoint::new([0.0, 0.0, 0.2], 0.1),
            Waypoint::new([0.5, 0.0, 0.2], 0.1),
        ]),
        workspace: Workspace {
            min: [-0.5, -0.5, 0.0],
            max: [1.0, 0.5, 0.5],
        },
        platform: Platform::Drone { min_altitude: 0.0 },
        clearance: 0.02,
        speed_limits: Default::default(),
        fixed: Default::default(),
        edits: vec![],
    }
}

/// Order of the editor's frame: worker replies land, then the view is synced, then drawn.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum EditorSet {
    /// Inference replies and scripted input change the session.
    Receive,
    /// The document and session are copied into the shared view where they changed.
    Sync,
}

pub struct EditorPlugin {
    /// The scene to open; `None` opens the default one.
    pub scene: Option<PathBuf>,
    /// The remembered settings (see `prefs`): where they live, and what they hold.
    pub prefs: (Option<PathBuf>, prefs::Prefs),
    pub models_dir: PathBuf,
    pub model: ModelSource,
    pub device: latte_core::device::DeviceChoice,
}

impl Plugin for EditorPlugin {
    fn build(&self, app: &mut App) {
        let (loaded, fallback) = match &self.scene {
            Some(p) => (Scene::load(p), p.clone()),
            None => (
                Scene::load_default(),
                PathBuf::from(latte_core::scene::DEFAULT_SCENE_FILE),
            ),
        };
        let (doc, notes, error) = Document::new(loaded, fallback);
        for w in &notes {
            eprintln!("latte: warning: {w}");
        }
        if let Some(e) = &error {
            eprintln!("latte: error: {e}");
        }
        let status = notes
            .last()
            .cloned()
            .unwrap_or_else(|| "type a command and press Enter (F1: what you can say)".into());
        let mut session = Session::new(status, error);
        let (prefs_path, saved) = self.prefs.clone();
        prefs::restore(&saved, &mut session);
        app.insert_resource(UiState {
            pending: None,
            open_path: doc.path.display().to_string(),
            export_path: "trajectory.csv".into(),
            color_by_speed: false,
            color_by_clearance: false,
            plot_over_time: false,
            show_feasibility: false,
            selected: None,
            stream_to_rerun: false,
            show_help: false,
            selected_layer: None,
        })
        .insert_resource(doc)
        .insert_resource(session)
        .insert_resource(prefs::PrefsStore::new(prefs_path, saved))
        .insert_resource(Playback {
            playing: true,
            time: 0.0,
        })
        .configure_sets(
            Update,
            (EditorSet::Receive, EditorSet::Sync, ViewSet::Draw).chain(),
        )
        .add_plugins(SceneViewPlugin)
        .add_plugins(inference::InferencePlugin {
            models_dir: self.models_dir.clone(),
            model: self.model.clone(),
            device: self.device,
        })
        .add_plugins(camera::CameraPlugin)
        .add_plugins(live::LiveViewPlugin)
        .add_plugins(script::ScriptPlugin)
        .add_plugins(prefs::PrefsPlugin)
        .add_systems(Startup, spawn_ui_camera)
        .add_systems(EguiPrimaryContextPass, ui::panels)
        .add_systems(
            Update,
            (
                sync_view.run_if(
                    resource_changed::<Document>
                        .or_else(resource_changed::<Session>)
                        .or_else(resource_changed::<UiState>),
                ),
                sync_playback,
            )
                .in_set(EditorSet::Sync),
        )
        .add_systems(Update, (handle_close, screenshot_key, open_dropped))
        .add_systems(Update, window_title.run_if(resource_changed::<Document>));
    }
}

/// The window title names the file and marks unsaved changes.
fn window_title(
    doc: Res<Document>,
    mut window: Single<&mut Window, With<bevy::window::PrimaryWindow>>,
) {
    let title = format!(
        "latte — {}{}",
        doc.path.display(),
        if doc.dirty() { " •" } else { "" }
    );
    if window.title != title {
        window.title = title;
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

/// Copies what the view draws from the document and the session; the scene itself only when
/// its revision changed.
fn sync_view(
    doc: Res<Document>,
    session: Res<Session>,
    ui: Res<UiState>,
    mut view: ResMut<ViewState>,
) {
    if view.revision != doc.revision || view.scene.is_none() {
        view.scene = Some(doc.scene.clone());
        view.scene_dir = doc.path.parent().map(PathBuf::from);
        view.original = doc.original.waypoints.clone();
        view.revision = doc.revision;
    }
    let result = session.shown();
    let modified = result.map(|r| &r.modified.waypoints);
    if view.modified.as_ref() != modified {
        view.modified = modified.cloned();
    }
    let adjusted = result.map(|r| r.adjusted.as_slice()).unwrap_or_default();
    if view.adjusted != adjusted {
        view.adjusted = adjusted.to_vec();
    }
    view.highlight = result.and_then(|r| r.grounding.referred);
    view.color_by_speed = ui.color_by_speed;
    let clearance = result.filter(|_| ui.color_by_clearance).map(|r| {
        r.feasibility
            .iter()
            .map(|f| f.clearance.unwrap_or(f64::INFINITY))
            .collect()
    });
    if view.modified_clearance != clearance {
        view.modified_clearance = clearance;
    }
    view.selected = ui.selected;
}

fn sync_playback(time: Res<Time>, mut playback: ResMut<Playback>, mut view: ResMut<ViewState>) {
    if playback.playing {
        playback.time += time.delta_secs_f64();
    }
    if view.playback != Some(playback.time) {
        view.playback = Some(playback.time);
    }
}

/// F12 writes a screenshot of the window to `latte-screenshot-SECONDS.png` in the current
/// folder and names it in the status line.
fn screenshot_key(mut commands: Commands, keys: Res<ButtonInput<KeyCode>>) {
    if !keys.just_pressed(KeyCode::F12) {
        return;
    }
    let seconds = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let path = PathBuf::from(format!("latte-screenshot-{seconds}.png"));
    commands
        .spawn(bevy::render::view::screenshot::Screenshot::primary_window())
        .observe(
            move |captured: On<bevy::render::view::screenshot::ScreenshotCaptured>,
                  mut session: ResMut<Session>| {
                let saved = captured
                    .image
                    .clone()
                    .try_into_dynamic()
                    .map_err(|e| anyhow::anyhow!("cannot read the screenshot: {e:?}"))
                    .and_then(|img| latte_view::record::save_png(&path, &img.to_rgba8()));
                match saved {
                    Ok(()) => session.status = format!("screenshot saved to {}", path.display()),
                    Err(e) => session.error = Some(format!("{e:#}")),
                }
            },
        );
}

/// A scene file dropped on the window opens (asking first when there are unsaved changes).
fn open_dropped(
    mut drops: MessageReader<bevy::window::FileDragAndDrop>,
    mut doc: ResMut<Document>,
    mut session: ResMut<Session>,
    mut ui: ResMut<UiState>,
) {
    for drop in drops.read() {
        let bevy::window::FileDragAndDrop::DroppedFile { path_buf, .. } = drop else {
            continue;
        };
        request_open(&mut doc, &mut session, &mut ui, path_buf.clone());
    }
}

/// Opens `path`, or asks first when the scene has unsaved changes; only scene files are taken.
pub fn request_open(doc: &mut Document, session: &mut Session, ui: &mut UiState, path: PathBuf) {
    let scene_file = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("ron") || e.eq_ignore_ascii_case("json"));
    if !scene_file {
        session.error = Some(format!(
            "{}: not a scene file; open a .ron or .json scene",
            path.display()
        ));
        return;
    }
    ui.open_path = path.display().to_string();
    if doc.dirty() {
        ui.pending = Some(Pending::Open(path));
    } else {
        open(doc, session, &path);
    }
}

fn handle_close(
    doc: Res<Document>,
    mut ui: ResMut<UiState>,
    mut requests: MessageReader<WindowCloseRequested>,
    mut exit: MessageWriter<AppExit>,
) {
    for _ in requests.read() {
        if doc.dirty() {
            ui.pending = Some(Pending::Quit);
        } else {
            exit.write(AppExit::Success);
        }
    }
}

pub fn run(
    scene: Option<&Path>,
    models_dir: &Path,
    model: ModelSource,
    device: latte_core::device::DeviceChoice,
) -> anyhow::Result<()> {
    let title = scene.map_or_else(
        || latte_core::scene::DEFAULT_SCENE_FILE.to_string(),
        |s| s.display().to_string(),
    );
    // A scripted session's screenshot must show every pipeline: compile each when first
    // needed. Interactive sessions compile in the background and never stall a frame.
    let scripted = std::env::var_os("LATTE_EDITOR_SCRIPT").is_some();
    let prefs_path = prefs::file();
    let (saved, warning) = prefs::load(prefs_path.as_deref());
    if let Some(w) = warning {
        eprintln!("latte: warning: {w}");
    }
    let size = prefs::window_size(&saved);
    App::new()
        .add_plugins(
            DefaultPlugins
                .set(WindowPlugin {
                    primary_window: Some(Window {
                        title: format!("latte — {title}"),
                        resolution: size.into(),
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
            scene: scene.map(PathBuf::from),
            prefs: (prefs_path, saved),
            models_dir: models_dir.into(),
            model,
            device,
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

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_file(dir: &Path, name: &str, scene_name: &str) -> PathBuf {
        let mut scene = empty_scene();
        scene.name = scene_name.into();
        let path = dir.join(name);
        scene.save(&path).unwrap();
        path
    }

    #[test]
    fn opening_a_file_starts_its_own_history() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (
            scene_file(dir.path(), "a.ron", "A"),
            scene_file(dir.path(), "b.ron", "B"),
        );
        let (mut doc, _, error) = Document::new(Scene::load(&a), a.clone());
        assert!(error.is_none());
        doc.set_trajectory(vec![
            Waypoint::new([0.0; 3], 0.2),
            Waypoint::new([0.3, 0.0, 0.2], 0.2),
        ]);
        assert!(doc.can_undo());
        doc.open(&b).unwrap();
        assert!(
            !doc.undo(),
            "undo after Open must not bring back a.ron's scene"
        );
        assert_eq!(
            (doc.scene.name.as_str(), doc.path.as_path()),
            ("B", b.as_path())
        );
        doc.save().unwrap();
        assert_eq!(Scene::load(&b).unwrap().scene.name, "B");
        assert_eq!(Scene::load(&a).unwrap().scene.name, "A");
    }

    #[test]
    fn a_scene_that_failed_to_load_is_never_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        let broken = dir.path().join("broken.ron");
        std::fs::write(&broken, "(name: ").unwrap();
        let (mut doc, _, error) = Document::new(Scene::load(&broken), broken.clone());
        assert!(error.is_some());
        assert!(doc.save().is_err());
        assert_eq!(std::fs::read_to_string(&broken).unwrap(), "(name: ");
    }

    #[test]
    fn the_cached_original_follows_every_change() {
        let dir = tempfile::tempdir().unwrap();
        let a = scene_file(dir.path(), "a.ron", "A");
        let (mut doc, _, _) = Document::new(Scene::load(&a), a);
        let revision = doc.revision;
        let new = vec![
            Waypoint::new([0.0; 3], 0.3),
            Waypoint::new([0.1, 0.0, 0.2], 0.3),
        ];
        doc.set_trajectory(new.clone());
        assert_eq!(doc.original.waypoints, new);
        assert!(doc.revision > revision);
        assert!(doc.undo());
        assert_eq!(doc.original, doc.scene.trajectory());
    }
}
