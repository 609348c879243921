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

/// candle's CPU backend asks rayon for its thread count on every matmul, and rayon re-reads
/// /proc/cpuinfo unless RAYON_NUM_THREADS is set: set it once, before any thread starts.
pub fn init_threads() {
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        let n = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1);
        // SAFETY: called at the top of main, before any other thread exists.
        unsafe { std::env::set_var("RAYON_NUM_THREADS", n.to_string()) };
    }
}
