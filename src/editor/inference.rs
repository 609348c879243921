//! Inference off the main thread: the UI sends jobs, a worker runs the pipeline, the UI shows the
//! newest finished result. Stale jobs queued behind a newer one are skipped.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::mpsc::{Receiver, Sender, channel};

use bevy::prelude::*;

use latte_core::language::models;
use latte_core::layers::{self, Layer, Replay, ReplayCache};
use latte_core::model::ModelSource;
use latte_core::pipeline::{Edit, Engine, Pipeline};
use latte_core::scene::Scene;

use super::{Document, Session};

pub struct Job {
    pub id: u64,
    /// The document revision the job was computed for; a result for another one is stale.
    pub revision: u64,
    /// The scene with its edit stack, replayed first.
    pub scene: Scene,
    pub scene_dir: Option<PathBuf>,
    /// The command being tried, applied on top of the stack's result.
    pub preview: Option<Layer>,
}

pub enum Reply {
    Fetching,
    Ready {
        model: Option<String>,
    },
    Failed(String),
    Done {
        id: u64,
        revision: u64,
        stack: Result<Replay, String>,
        /// The preview's command and what it gave.
        preview: Option<(String, Result<Edit, String>)>,
    },
}

#[derive(Resource)]
pub struct Inference {
    tx: Sender<Job>,
    rx: Mutex<Receiver<Reply>>,
    next_id: u64,
    pub latest_sent: u64,
    pub latest_shown: u64,
    pub ready: bool,
    pub model_name: Option<String>,
    /// The inputs of the last job: the document revision and the previewed layer.
    submitted: Option<(u64, Option<Layer>)>,
}

impl Inference {
    pub fn busy(&self) -> bool {
        self.latest_shown < self.latest_sent
    }

    /// Nothing is left to compute for the document as it is now.
    pub fn settled(&self, doc: &Document, session: &Session) -> bool {
        let idle = doc.scene.edits.is_empty() && session.active.is_none();
        !self.busy() && (idle || self.submitted.as_ref().map(|s| s.0) == Some(doc.revision))
    }

    /// Replays the document's edit stack and tries the session's active command on top.
    pub fn submit(&mut self, doc: &Document, session: &Session) {
        self.next_id += 1;
        self.latest_sent = self.next_id;
        let preview = session.active.as_ref().map(|c| session.preview_layer(c));
        self.submitted = Some((doc.revision, preview.clone()));
        let _ = self.tx.send(Job {
            id: self.next_id,
            revision: doc.revision,
            scene: doc.scene.clone(),
            scene_dir: doc.path.parent().map(PathBuf::from),
            preview,
        });
    }
}

pub struct InferencePlugin {
    pub models_dir: PathBuf,
    pub model: ModelSource,
    pub device: latte_core::device::DeviceChoice,
}

impl Plugin for InferencePlugin {
    fn build(&self, app: &mut App) {
        let (job_tx, job_rx) = channel::<Job>();
        let (reply_tx, reply_rx) = channel::<Reply>();
        let (models_dir, model, device) =
            (self.models_dir.clone(), self.model.clone(), self.device);
        std::thread::spawn(move || worker(models_dir, model, device, job_rx, reply_tx));
        app.insert_resource(Inference {
            tx: job_tx,
            rx: Mutex::new(reply_rx),
            next_id: 0,
            latest_sent: 0,
            latest_shown: 0,
            ready: false,
            model_name: None,
            submitted: None,
        })
        .add_systems(
            Update,
            (receive, rerun_preview)
                .chain()
                .in_set(super::EditorSet::Receive),
        );
    }
}

fn worker(
    models_dir: PathBuf,
    model: ModelSource,
    device: latte_core::device::DeviceChoice,
    jobs: Receiver<Job>,
    replies: Sender<Reply>,
) {
    // First start on a new machine: fetch the sentence encoder (the UI shows the wait).
    if !models::is_present(&models::SENTENCE_ENCODER, &models_dir) {
        let _ = replies.send(Reply::Fetching);
        if let Err(e) = models::fetch(&models_dir, false, &crate::progress::Bars::default()) {
            let _ = replies.send(Reply::Failed(format!("{e:#}")));
            return;
        }
    }
    // The field engine needs only the encoder, so a missing model is not fatal here.
    let loaded = guarded(|| {
        Pipeline::load_on(&models_dir, &model, Engine::Field, device).map_err(|e| format!("{e:#}"))
    });
    let pipeline = match loaded {
        Ok(p) => {
            let _ = replies.send(Reply::Ready {
                model: p.model.as_ref().map(|m| m.name.clone()),
            });
            p
        }
        Err(e) => {
            let _ = replies.send(Reply::Failed(e));
            return;
        }
    };
    let mut cache = ReplayCache::default();
    while let Ok(mut job) = jobs.recv() {
        while let Ok(newer) = jobs.try_recv() {
            job = newer;
        }
        let dir = job.scene_dir.as_deref();
        let stack = guarded(|| {
            layers::replay(&pipeline, &job.scene, dir, &mut cache).map_err(|e| format!("{e:#}"))
        });
        let preview = job.preview.as_ref().map(|layer| {
            let result = match &stack {
                Ok(replay) => guarded(|| {
                    pipeline
                        .edit(&layer.request(&replay.on_top(&job.scene), dir))
                        .map_err(|e| format!("{e:#}"))
                }),
                Err(_) => {
                    Err("the edit stack failed (see above); fix or disable that layer".into())
                }
            };
            (layer.command.clone(), result)
        });
        let done = Reply::Done {
            id: job.id,
            revision: job.revision,
            stack,
            preview,
        };
        if replies.send(done).is_err() {
            return;
        }
    }
}

/// Runs `work`, turning a panic into an error the UI shows: the worker keeps serving and the
/// UI never waits for a reply that will not come.
fn guarded<T>(work: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown cause".into());
        Err(format!(
            "inference failed inside latte ({what}); nothing was changed. Please report it"
        ))
    })
}

fn receive(mut inf: ResMut<Inference>, doc: Res<Document>, mut session: ResMut<Session>) {
    let replies: Vec<Reply> = inf
        .rx
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .try_iter()
        .collect();
    for reply in replies {
        match reply {
            Reply::Ready { model } => {
                inf.ready = true;
                session.status = match &model {
                    Some(m) => format!("ready: model {m} and the field engine"),
                    None => {
                        session.engine = Engine::Field;
                        "ready: no trained model found, using the field engine".into()
                    }
                };
                inf.model_name = model;
            }
            Reply::Fetching => {
                session.status = "fetching the sentence encoder (first start)…".into()
            }
            Reply::Failed(e) => {
                eprintln!("latte: error: {e}");
                session.error = Some(e);
            }
            Reply::Done {
                id,
                revision,
                stack,
                preview,
            } => {
                if id < inf.latest_shown {
                    continue;
                }
                inf.latest_shown = id;
                // Computed for a scene that has changed since (a drag, an undo, an open): the
                // preview re-runs on the current one instead.
                if revision != doc.revision {
                    continue;
                }
                match stack {
                    Ok(replay) => session.stack = Some(replay),
                    Err(e) => {
                        session.stack = None;
                        session.error = Some(e);
                    }
                }
                match preview {
                    Some((command, Ok(r))) => show_result(&mut session, command, r),
                    // The command text and the scene stay as they were.
                    Some((_, Err(e))) => session.error = Some(e),
                    None => {}
                }
            }
        }
    }
}

/// A finished edit becomes the preview, with a line in the recent commands.
fn show_result(session: &mut Session, command: String, r: Edit) {
    let outcome = match (r.understood(), r.adjusted.len()) {
        (Some(u), n) => format!("{u}; {n} adjusted"),
        (None, n) => format!("{} · {n} adjusted", r.referred().unwrap_or("no object")),
    };
    match session.log.last_mut() {
        Some(last) if last.0 == command => last.1 = outcome,
        _ => session.log.push((command, outcome)),
    }
    session.status = if r.warnings.is_empty() {
        "applied".into()
    } else {
        r.warnings.join("; ")
    };
    session.error = None;
    session.result = Some(r);
}

/// Re-runs the stack and the active command when their inputs change (a layer re-tuned, the
/// locality dragged, an object moved, the preview's object chosen).
fn rerun_preview(mut inf: ResMut<Inference>, doc: Res<Document>, mut session: ResMut<Session>) {
    let preview = session.active.as_ref().map(|c| session.preview_layer(c));
    if preview.is_none() && doc.scene.edits.is_empty() {
        inf.submitted = None;
        if session.stack.is_some() {
            session.stack = None;
        }
        return;
    }
    if inf.submitted != Some((doc.revision, preview)) && inf.ready {
        inf.submit(&doc, &session);
    }
}
