//! latte: reshape robot trajectories with natural-language commands (LATTE, Bucker et al.).
//!
//! The core — trajectories, scenes, data, language, the model, constraints, metrics — knows
//! nothing of Bevy; the editor and the recorder are thin layers over it.

pub mod bench;
pub mod cli;
pub mod constraints;
pub mod dataset;
pub mod editor;
pub mod field_engine;
pub mod language;
pub mod metrics;
pub mod model;
pub mod pipeline;
pub mod record;
pub mod scene;
pub mod trajectory;
pub mod view3d;

/// Process-wide settings that must be in place before any thread starts; call at the top of
/// main.
///
/// - candle's CPU backend asks rayon for its thread count on every matmul, and rayon re-reads
///   /proc/cpuinfo unless RAYON_NUM_THREADS is set.
/// - With RUST_BACKTRACE set, wgpu-core's lock tracing (on in this crate's optimised dev
///   profile, which keeps debug assertions) captures a backtrace on every buffer mapping, about
///   a frame per second in the editor. Library backtraces are never shown to users, so they are
///   turned off unless RUST_LIB_BACKTRACE asks for them; panics keep theirs.
pub fn init_process() {
    let set_default = |key: &str, value: &str| {
        if std::env::var_os(key).is_none() {
            // SAFETY: called at the top of main, before any other thread exists.
            unsafe { std::env::set_var(key, value) };
        }
    };
    let n = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    set_default("RAYON_NUM_THREADS", &n.to_string());
    set_default("RUST_LIB_BACKTRACE", "0");
}
