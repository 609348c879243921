//! Language and vision: the frozen sentence encoder, CLIP, grounding commands to objects, and
//! the model files they need.

pub mod clip;
pub mod grounding;
pub mod models;
pub mod row_bert;
pub mod sentence;

pub use grounding::{Grounder, Grounding, GroundingMode};
pub use sentence::{Backend, Embedding, SentenceEncoder};

use std::path::Path;
use std::sync::Arc;

use anyhow::Result;

/// Loads the sentence encoder from the models directory, with the on-disk embedding cache.
pub fn load_sentence_encoder(models_dir: &Path) -> Result<Arc<SentenceEncoder>> {
    let dir = models::require(&models::SENTENCE_ENCODER, models_dir)?;
    let cache = models::embedding_cache_dir();
    Ok(Arc::new(SentenceEncoder::load(
        &dir,
        models::SENTENCE_ENCODER.repo,
        Some(&cache),
    )?))
}
