//! Streaming the editor to a Rerun viewer (the toolbar's "stream to Rerun" toggle, off by
//! default): each new result (command, understanding, grounding per object, both trajectories,
//! the profiles), the accepted trajectory whenever the document changes, and the objects where
//! they are now, one `step` per result, with the recorder's layout. A viewer that is not there is an error in the status line, never a hang.

use bevy::prelude::*;
use latte_core::trajectory::Waypoint;
use latte_view::record;
use latte_view::rerun;
use latte_view::stream::{DEFAULT_URL, Sink};

use super::{Document, EditorSet, Session, UiState};

#[derive(Resource, Default)]
pub struct LiveView {
    stream: Option<rerun::RecordingStream>,
    step: i64,
    /// The modified trajectory logged last, so each result is sent once.
    last: Option<Vec<Waypoint>>,
    /// The accepted trajectory last sent (the edit stack's result).
    accepted: Option<Vec<latte_core::trajectory::Waypoint>>,
}

/// The viewer to stream to: `$LATTE_RERUN_URL`, else Rerun's default.
fn viewer_url() -> String {
    std::env::var("LATTE_RERUN_URL").unwrap_or_else(|_| DEFAULT_URL.into())
}

pub struct LiveViewPlugin;

impl Plugin for LiveViewPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<LiveView>().add_systems(
            Update,
            stream_results
                .run_if(
                    resource_changed::<Session>
                        .or_else(resource_changed::<UiState>)
                        .or_else(resource_changed::<Document>),
                )
                .in_set(EditorSet::Sync),
        );
    }
}

fn stream_results(
    mut live: ResMut<LiveView>,
    mut state: ResMut<UiState>,
    mut session: ResMut<Session>,
    doc: Res<Document>,
) {
    if !state.stream_to_rerun {
        if live.stream.take().is_some() {
            session.status = "stopped streaming to Rerun".into();
        }
        return;
    }
    if live.stream.is_none() {
        let url = viewer_url();
        let opened = latte_view::stream::open(
            "latte-editor",
            &Sink::Connect(url.clone()),
            None,
            record::blueprint(),
        )
        .and_then(|rec| record::log_scene(&rec, &doc.scene).map(|()| rec));
        match opened {
            Ok(rec) => {
                live.stream = Some(rec);
                live.last = None;
                live.accepted = None;
                session.status = format!("streaming each result to the Rerun viewer at {url}");
            }
            Err(e) => {
                eprintln!("latte: error: {e:#}");
                session.error = Some(format!("{e:#}"));
                state.stream_to_rerun = false;
                return;
            }
        }
    }
    // The trajectory the document holds now (the edit stack's result, after undo, moved
    // objects): its own entity, so the viewer shows what was accepted beside each preview.
    let accepted = session.stack.as_ref().map_or(&doc.original, |s| &s.result);
    if live.accepted.as_ref() != Some(&accepted.waypoints) {
        let step = live.step;
        if let Some(rec) = live.stream.as_ref() {
            rec.set_time_sequence("step", step);
            let points: Vec<[f32; 3]> = accepted
                .waypoints
                .iter()
                .map(|w| w.position.map(|c| c as f32))
                .collect();
            let logged = record::log_objects(rec, &doc.scene).and_then(|()| {
                rec.log(
                    "world/trajectory/accepted",
                    &rerun::LineStrips3D::new([points])
                        .with_colors([rerun::Color::from_rgb(40, 160, 60)]),
                )
                .map_err(anyhow::Error::from)
            });
            if let Err(e) = logged {
                session.error = Some(format!("Rerun stream: {e:#}"));
                state.stream_to_rerun = false;
                return;
            }
            live.accepted = Some(accepted.waypoints.clone());
        }
    }
    let Some(edit) = &session.result else {
        return;
    };
    if live.last.as_ref() == Some(&edit.modified.waypoints) {
        return;
    }
    let step = live.step;
    let Some(rec) = live.stream.as_ref() else {
        return;
    };
    rec.set_time_sequence("step", step);
    let logged =
        record::log_objects(rec, &doc.scene).and_then(|()| record::log_result(rec, edit, step));
    match logged {
        Ok(()) => {
            live.last = Some(edit.modified.waypoints.clone());
            live.step += 1;
        }
        Err(e) => {
            session.error = Some(format!("Rerun stream: {e:#}"));
            state.stream_to_rerun = false;
        }
    }
}
