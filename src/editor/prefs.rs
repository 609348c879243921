//! What the editor remembers between runs: recent files, command history, locality, engine,
//! the camera of each recent scene and the window size, in `editor.json` under
//! `$LATTE_CONFIG_DIR`, else the user's config directory (`$XDG_CONFIG_HOME/latte`, by
//! default `~/.config/latte`). Scripted sessions use it only when `LATTE_CONFIG_DIR` is set,
//! so tests never read a person's settings. A missing file means defaults; an unreadable one
//! is reported and left alone (a newer save replaces it durably).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use latte_core::pipeline::Engine;

use super::camera::Orbit;
use super::{Document, Session};

/// Recent files kept.
const RECENT: usize = 10;
/// Commands of history kept.
const HISTORY: usize = 200;
/// At most one write this often while something keeps changing (a slider drag).
const WRITE_INTERVAL: Duration = Duration::from_secs(1);

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Prefs {
    pub recent: Vec<PathBuf>,
    pub history: Vec<String>,
    pub locality: Option<f64>,
    pub engine: Option<Engine>,
    /// Orbit camera per scene file: target x, y, z, yaw, pitch, distance.
    pub cameras: BTreeMap<PathBuf, [f32; 6]>,
    /// Logical width and height.
    pub window: Option<[u32; 2]>,
}

/// Where the preferences live; `None` when they are off (a scripted session).
pub fn file() -> Option<PathBuf> {
    if let Some(dir) = std::env::var_os("LATTE_CONFIG_DIR") {
        return Some(PathBuf::from(dir).join("editor.json"));
    }
    if std::env::var_os("LATTE_EDITOR_SCRIPT").is_some() {
        return None;
    }
    directories::ProjectDirs::from("", "", "latte").map(|d| d.config_dir().join("editor.json"))
}

/// The saved preferences, or defaults with a warning when the file cannot be read.
pub fn load(path: Option<&Path>) -> (Prefs, Option<String>) {
    let Some(path) = path else {
        return (Prefs::default(), None);
    };
    match std::fs::read_to_string(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (Prefs::default(), None),
        Err(e) => (
            Prefs::default(),
            Some(format!(
                "{}: cannot read the editor settings: {e}",
                path.display()
            )),
        ),
        Ok(text) => match serde_json::from_str(&text) {
            Ok(p) => (p, None),
            Err(e) => (
                Prefs::default(),
                Some(format!(
                    "{}: the editor settings are not valid ({e}); using defaults (the file is replaced on the next change)",
                    path.display()
                )),
            ),
        },
    }
}

/// The preferences as loaded and as the editor has them now.
#[derive(Resource)]
pub struct PrefsStore {
    path: Option<PathBuf>,
    pub prefs: Prefs,
    written: Prefs,
    last_write: Option<Instant>,
}

impl PrefsStore {
    pub fn new(path: Option<PathBuf>, prefs: Prefs) -> Self {
        Self {
            path,
            written: prefs.clone(),
            prefs,
            last_write: None,
        }
    }

    /// `path` goes to the front of the recent files.
    pub fn opened(&mut self, path: &Path) {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.into());
        self.prefs.recent.retain(|p| *p != path);
        self.prefs.recent.insert(0, path);
        self.prefs.recent.truncate(RECENT);
        let recent = &self.prefs.recent;
        self.prefs.cameras.retain(|p, _| recent.contains(p));
    }

    pub fn camera(&self, scene: &Path) -> Option<[f32; 6]> {
        let path = std::path::absolute(scene).ok()?;
        self.prefs.cameras.get(&path).copied()
    }

    fn write(&mut self) -> Result<(), String> {
        let Some(path) = &self.path else {
            return Ok(());
        };
        self.last_write = Some(Instant::now());
        self.written = self.prefs.clone();
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        let text = serde_json::to_string_pretty(&self.prefs).expect("preferences serialise");
        latte_core::durable::write(path, text.as_bytes())
            .map_err(|e| format!("{}: cannot save the editor settings: {e:#}", path.display()))
    }
}

pub struct PrefsPlugin;

impl Plugin for PrefsPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(Update, (collect, save_changed).chain())
            .add_systems(Last, save_on_exit);
    }
}

/// Copies what is remembered from the editor into the store.
fn collect(
    mut store: ResMut<PrefsStore>,
    doc: Res<Document>,
    session: Res<Session>,
    window: Single<&Window, With<bevy::window::PrimaryWindow>>,
    orbit: Single<&Orbit>,
    mut registered: Local<Option<PathBuf>>,
    mut absolute: Local<Option<(PathBuf, PathBuf)>>,
) {
    // Looked at on the disk only when the document changed (opened, saved): this runs every
    // frame.
    if doc.is_changed() && registered.as_ref() != Some(&doc.path) && doc.path.is_file() {
        store.opened(&doc.path);
        *registered = Some(doc.path.clone());
    }
    if absolute.as_ref().map(|(p, _)| p) != Some(&doc.path) {
        let full = std::path::absolute(&doc.path).unwrap_or_else(|_| doc.path.clone());
        *absolute = Some((doc.path.clone(), full));
    }
    let p = &mut store.prefs;
    let start = session.history.len().saturating_sub(HISTORY);
    if p.history[..] != session.history[start..] {
        p.history = session.history[start..].to_vec();
    }
    p.locality = Some(session.locality);
    p.engine = Some(session.engine);
    let size = [
        window.resolution.width().round() as u32,
        window.resolution.height().round() as u32,
    ];
    p.window = Some(size);
    if let Some((_, path)) = absolute.as_ref()
        && p.recent.contains(path)
    {
        let o = *orbit;
        let cam = [
            o.target.x, o.target.y, o.target.z, o.yaw, o.pitch, o.distance,
        ];
        if p.cameras.get(path) != Some(&cam) {
            p.cameras.insert(path.clone(), cam);
        }
    }
}

fn save_changed(mut store: ResMut<PrefsStore>, mut session: ResMut<Session>) {
    if store.prefs == store.written
        || store
            .last_write
            .is_some_and(|t| t.elapsed() < WRITE_INTERVAL)
    {
        return;
    }
    if let Err(e) = store.write() {
        session.error = Some(e);
    }
}

fn save_on_exit(mut store: ResMut<PrefsStore>, mut exits: MessageReader<AppExit>) {
    if exits.read().next().is_some()
        && store.prefs != store.written
        && let Err(e) = store.write()
    {
        eprintln!("latte: warning: {e}");
    }
}

/// The session starts where the last one stopped.
pub fn restore(prefs: &Prefs, session: &mut Session) {
    session.history = prefs.history.clone();
    if let Some(l) = prefs.locality.filter(|l| (0.1..=1.0).contains(l)) {
        session.locality = l;
    }
    if let Some(e) = prefs.engine {
        session.engine = e;
    }
}

/// The window size to open with: the remembered one, never smaller than 640 × 400.
pub fn window_size(prefs: &Prefs) -> (u32, u32) {
    prefs
        .window
        .map_or((1280, 720), |[w, h]| (w.max(640), h.max(400)))
}
