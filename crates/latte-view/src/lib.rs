//! latte-view: the 3D view of a scene and its trajectories (a Bevy plugin shared by the editor
//! and the recorder), and the Rerun recorder, both thin layers over latte-core.

pub mod record;
pub mod stream;
pub mod train_log;
pub mod view3d;

/// Re-exported so the app logs with the same Rerun as the recorder.
pub use rerun;
