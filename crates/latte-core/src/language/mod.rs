//! Language and vision: the frozen sentence encoder, CLIP, grounding commands to objects, and
//! the model files they need.

pub mod clip;
pub mod describe;
pub mod everyday;
pub mod grounding;
pub mod models;
pub mod row_bert;
pub mod sentence;
pub mod thesaurus;

pub use grounding::{Grounder, Grounding, GroundingMode};
pub use sentence::{Backend, Embedding, SentenceEncoder};

use std::path::Path;
use std::sync::Arc;

use anyhow::{Result, bail};

/// Loads the sentence encoder from the models directory, with the on-disk embedding cache.
/// `$LATTE_SENTENCE_BACKEND` (`row-kernels` or `candle`) overrides the CPU's default backend.
pub fn load_sentence_encoder(models_dir: &Path) -> Result<Arc<SentenceEncoder>> {
    let dir = models::require(&models::SENTENCE_ENCODER, models_dir)?;
    let cache = models::embedding_cache_dir();
    let backend = match std::env::var("LATTE_SENTENCE_BACKEND").as_deref() {
        Err(_) | Ok("") => SentenceEncoder::default_backend(),
        Ok("row-kernels") => Backend::RowKernels,
        Ok("candle") => Backend::Candle,
        Ok(other) => bail!("LATTE_SENTENCE_BACKEND={other:?}: use `row-kernels` or `candle`"),
    };
    let mut encoder =
        SentenceEncoder::load_with(&dir, models::SENTENCE_ENCODER.repo, Some(&cache), backend)?;
    if !models::matches_pins(&models::SENTENCE_ENCODER, models_dir)? {
        encoder.add_warning(format!(
            "{} holds files that are not the pinned {} (see `latte models verify`)",
            dir.display(),
            models::SENTENCE_ENCODER.repo
        ));
    }
    Ok(Arc::new(encoder))
}
