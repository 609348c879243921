//! latte-core: reshape robot trajectories with natural-language commands (LATTE, Bucker et al.).
//!
//! Everything that is not a user interface: trajectories and the model frame, scenes, the
//! editing geometry (splines and vector fields), the command vocabulary, language (sentence
//! encoder, grounding, CLIP), the LATTE network with its training and evaluation, the data
//! generator, the field engine, post-processing into the admissible region, metrics, and the
//! pipeline that ties one edit together. It knows nothing of Bevy, Rerun or the command line:
//! progress reaches callers through callbacks, options arrive as plain structs.

pub mod amount;
pub mod confine;
pub mod constraints;
pub mod dataset;
pub mod device;
pub mod durable;
pub mod execution;
pub mod export;
pub mod field_engine;
pub mod geometry;
pub mod intent;
pub mod language;
pub mod layers;
pub mod lexicon;
pub mod metrics;
pub mod model;
pub mod pipeline;
pub mod scene;
pub mod trajectory;
pub mod vocab;

/// An option chosen by name on the command line and in files (the lowercase serde names).
pub trait Choice: Copy + PartialEq + 'static {
    const ALL: &'static [Self];
    /// The names of `ALL`, in the same order.
    const NAMES: &'static [&'static str];

    fn name(self) -> &'static str {
        let i = Self::ALL.iter().position(|c| *c == self).unwrap_or(0);
        Self::NAMES[i]
    }

    fn from_name(name: &str) -> Option<Self> {
        let i = Self::NAMES.iter().position(|n| *n == name)?;
        Some(Self::ALL[i])
    }
}

/// What a stage of long work counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    Items,
    Bytes,
    /// Seconds of a time budget.
    Seconds,
}

/// Where long work says how far it has got and what is worth telling the user: the app draws
/// progress bars and prints notes; `()` ignores everything.
pub trait Progress: Sync {
    /// A new stage of `total` units (0 when unknown).
    fn begin(&self, _what: &str, _total: u64, _unit: Unit) {}
    fn advance(&self, _done: u64) {}
    /// The stage is over.
    fn end(&self) {}
    /// A line for the user (what happened, a fallback taken).
    fn note(&self, _message: &str) {}
}

impl Progress for () {}
