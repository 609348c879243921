//! Inference off the main thread: the UI sends jobs, a worker runs the pipeline, the UI shows the
//! newest finished result. Stale jobs queued behind a newer one are skipped.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::mpsc::{Receiver, Sender, channel};

use bevy::prelude::*;

use latte_core::language::models;
use latte_core::model::ModelSource;
use latte_core::pipeline::{Edit, EditRequest, Engine, Pipeline};
use latte_core::scene::Scene;

use super::{Document, Session};

pub struct Job {
    pub id: u64,
    /// The document revision the job was computed for; a result for another one is stale.
    pub revision: u64,
    pub scene: Scene,
    pub scene_dir: Option<PathBuf>,
    pub command: String,
    pub locality: f64,
    pub engine: Engine,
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
        command: String,
        result: Result<Edit, String>,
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
}

impl Inference {
    pub fn busy(&self) -> bool {
        self.latest_shown < self.latest_sent
    }

    pub fn submit(&mut self, doc: &Document, session: &Session, command: &str) {
        self.next_id += 1;
        self.latest_sent = self.next_id;
        let _ = self.tx.send(Job {
            id: self.next_id,
            revision: doc.revision,
            scene: doc.scene.clone(),
            scene_dir: doc.path.parent().map(PathBuf::from),
            command: command.into(),
            locality: session.locality,
            engine: session.engine,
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
    while let Ok(mut job) = jobs.recv() {
        while let Ok(newer) = jobs.try_recv() {
            job = newer;
        }
        let result = guarded(|| {
            pipeline
                .edit(&EditRequest {
                    scene: &job.scene,
                    command: &job.command,
                    locality: job.locality,
                    engine: job.engine,
                    images_dir: job.scene_dir.as_deref(),
                })
                .map_err(|e| format!("{e:#}"))
        });
        if replies
            .send(Reply::Done {
                id: job.id,
                revision: job.revision,
                command: job.command,
                result,
            })
            .is_err()
        {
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
                command,
                result,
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
                match result {
                    Ok(r) => show_result(&mut session, command, r),
                    // The command text and the scene stay as they were.
                    Err(e) => session.error = Some(e),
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

/// Re-runs the active command when its inputs change (locality dragged, object moved).
fn rerun_preview(
    mut inf: ResMut<Inference>,
    doc: Res<Document>,
    session: Res<Session>,
    mut last: Local<Option<(u64, u64, u8)>>,
) {
    let Some(cmd) = session.active.as_deref() else {
        *last = None;
        return;
    };
    let key = (
        session.locality.to_bits(),
        doc.revision,
        session.engine as u8,
    );
    if *last != Some(key) && inf.ready {
        *last = Some(key);
        inf.submit(&doc, &session, cmd);
    }
}
