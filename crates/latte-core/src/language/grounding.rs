//! Which object a command refers to: CLIP text–image similarity when CLIP weights and object
//! images are there, otherwise the sentence encoder's similarity between the command and each
//! object's name. Raw cosines are kept for display; the model gets a masked softmax.

use std::sync::Arc;

use anyhow::Result;
use serde::Serialize;

use super::clip::Clip;
use super::sentence::{SentenceEncoder, cosine};

/// Softmax temperature over name similarities (calibrated on generated data; see the README).
pub const TEXT_TEMPERATURE: f32 = 0.05;
/// Below this best similarity the command is taken to name no object.
pub const TEXT_MIN_SCORE: f32 = 0.35;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GroundingMode {
    Text,
    Image,
}

#[derive(Clone, Debug, Serialize)]
pub struct Grounding {
    pub mode: GroundingMode,
    /// Raw cosine similarity per object.
    pub scores: Vec<f32>,
    /// Softmax of scores / temperature over the real objects.
    pub probs: Vec<f32>,
    /// The object the command names, or `None` when the evidence is weak.
    pub referred: Option<usize>,
}

pub fn softmax(scores: &[f32], temperature: f32) -> Vec<f32> {
    if scores.is_empty() {
        return vec![];
    }
    let m = scores.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let e: Vec<f32> = scores
        .iter()
        .map(|s| ((s - m) / temperature).exp())
        .collect();
    let z: f32 = e.iter().sum();
    e.iter().map(|v| v / z).collect()
}

pub struct Grounder {
    pub encoder: Arc<SentenceEncoder>,
    pub clip: Option<Arc<Clip>>,
    pub temperature: f32,
    pub min_score: f32,
}

impl Grounder {
    pub fn new(encoder: Arc<SentenceEncoder>) -> Self {
        Self {
            encoder,
            clip: None,
            temperature: TEXT_TEMPERATURE,
            min_score: TEXT_MIN_SCORE,
        }
    }

    /// Text mode: the command against each object name.
    pub fn ground_names(&self, command: &str, names: &[String]) -> Result<Grounding> {
        let mut texts: Vec<&str> = vec![command];
        texts.extend(names.iter().map(|s| s.as_str()));
        let embs = self.encoder.encode_batch(&texts)?;
        let scores: Vec<f32> = embs[1..].iter().map(|e| cosine(&embs[0], e)).collect();
        Ok(self.finish(GroundingMode::Text, scores, self.min_score))
    }

    /// Image mode: CLIP similarity of the command with each object's image (one image per
    /// object, preprocessed). Falls back to names when CLIP is not loaded.
    pub fn ground_images(
        &self,
        command: &str,
        images: &[candle_core::Tensor],
        names: &[String],
    ) -> Result<Grounding> {
        let Some(clip) = &self.clip else {
            return self.ground_names(command, names);
        };
        let scores = clip.similarity(&[command], images)?.remove(0);
        // CLIP cosines between a sentence and a picture sit in a narrow band; the threshold
        // for "names no object" is relative to the spread.
        let spread = scores.iter().copied().fold(f32::NEG_INFINITY, f32::max)
            - scores.iter().copied().fold(f32::INFINITY, f32::min);
        let g = self.finish(GroundingMode::Image, scores, f32::NEG_INFINITY);
        Ok(Grounding {
            referred: if spread > 0.02 { g.referred } else { None },
            ..g
        })
    }

    fn finish(&self, mode: GroundingMode, scores: Vec<f32>, min_score: f32) -> Grounding {
        let probs = softmax(&scores, self.temperature);
        let best = scores
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .filter(|(_, s)| **s >= min_score)
            .map(|(i, _)| i);
        Grounding {
            mode,
            scores,
            probs,
            referred: best,
        }
    }
}
