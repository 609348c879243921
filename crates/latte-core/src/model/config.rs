//! Model configuration and presets.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DecoderKind {
    /// The paper's decoder: causal self-attention, one waypoint per step.
    Autoregressive,
    /// One non-autoregressive pass whose queries are the original waypoints; residual output.
    Parallel,
}

impl crate::Choice for DecoderKind {
    const ALL: &'static [Self] = &[DecoderKind::Autoregressive, DecoderKind::Parallel];
    const NAMES: &'static [&'static str] = &["autoregressive", "parallel"];
}

/// The reference's defects, each fixed by default and switchable for comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Fixes {
    /// Scale attention logits by 1/√d_head (the reference did not).
    pub scaled_attention: bool,
    /// Padded object slots are masked out of attention (the reference saw them as objects at 0).
    pub key_padding_mask: bool,
    /// Separate LayerNorms after self- and cross-attention (the reference shared one).
    pub separate_layernorms: bool,
    /// Object tokens carry no positional embedding, so their order does not matter.
    pub unordered_objects: bool,
}

impl Fixes {
    pub const ALL: Fixes = Fixes {
        scaled_attention: true,
        key_padding_mask: true,
        separate_layernorms: true,
        unordered_objects: true,
    };
    pub const NONE: Fixes = Fixes {
        scaled_attention: false,
        key_padding_mask: false,
        separate_layernorms: false,
        unordered_objects: false,
    };
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelConfig {
    pub d_model: usize,
    pub heads: usize,
    pub enc_layers: usize,
    pub dec_layers: usize,
    pub dff: usize,
    pub feature_tokens: usize,
    pub head_hidden: usize,
    pub head_layers: usize,
    /// Rows of each learned positional table.
    pub position_table: usize,
    pub max_objects: usize,
    /// Width of the sentence embedding.
    pub text_dim: usize,
    pub decoder: DecoderKind,
    pub fixes: Fixes,
    /// LayerNorm before each sub-layer (trains more easily) instead of after (the reference).
    pub pre_norm: bool,
    /// Tile the feature vector onto every decoder output before the head (the authors'
    /// `concat_emb` variant), so each waypoint's head sees the command directly.
    #[serde(default)]
    pub concat_features: bool,
    /// A small classifier on the sentence embedding that reads which of the twelve effects
    /// (`intent::Effect`) a command asks for: what the model understood, and how sure it is.
    #[serde(default)]
    pub intent_head: bool,
    /// The parallel decoder's queries also carry the unit direction to the referred object,
    /// which a distance change moves each waypoint along; without it the network learned a
    /// translation toward the object, which moves a path that passes close to the object away
    /// from it.
    #[serde(default)]
    pub query_direction: bool,
}

/// Per-waypoint query inputs of the parallel decoder: waypoint (4), offset to the referred
/// object (3), its distance, the locality factor and locality minus distance; with
/// `query_direction`, the unit offset (3) after them.
pub const QUERY_DIM: usize = 10;

impl ModelConfig {
    /// The sizes the network divides by or allocates from, checked before it is built (a
    /// model card with `"heads": 0` is an error, not a panic).
    pub fn validate(&self) -> anyhow::Result<()> {
        for (field, value) in [
            ("d_model", self.d_model),
            ("heads", self.heads),
            ("dec_layers", self.dec_layers),
            ("dff", self.dff),
            ("feature_tokens", self.feature_tokens),
            ("head_hidden", self.head_hidden),
            ("head_layers", self.head_layers),
            ("max_objects", self.max_objects),
            ("text_dim", self.text_dim),
        ] {
            if value == 0 {
                anyhow::bail!("config.{field} is 0; it must be positive");
            }
        }
        if !self.d_model.is_multiple_of(self.heads) {
            anyhow::bail!(
                "config.d_model {} is not a multiple of config.heads {}",
                self.d_model,
                self.heads
            );
        }
        // Positions index waypoints (40) and, with the reference's ordered objects, the objects
        // after them; the table must hold them all.
        let needed = crate::trajectory::MODEL_WAYPOINTS + self.max_objects;
        if self.position_table < needed {
            anyhow::bail!(
                "config.position_table {} is smaller than the {needed} positions the model uses",
                self.position_table
            );
        }
        for (field, value) in [
            ("d_model", self.d_model),
            ("dff", self.dff),
            ("head_hidden", self.head_hidden),
        ] {
            if value > 1 << 16 {
                anyhow::bail!("config.{field} {value} is implausibly large (at most 65536)");
            }
        }
        if self.enc_layers > 64
            || self.dec_layers > 64
            || self.head_layers > 64
            || self.max_objects > 256
        {
            anyhow::bail!("the model card's layer or object counts are implausibly large");
        }
        Ok(())
    }

    /// Width of the feature vector the network is conditioned on.
    pub fn feature_dim(&self) -> usize {
        let intent = if self.intent_head {
            crate::intent::Effect::ALL.len()
        } else {
            0
        };
        self.input_feature_dim() + intent
    }

    /// Width of the feature vector of a batch: the sentence embedding, the locality, the
    /// grounding probabilities and the object positions.
    pub fn input_feature_dim(&self) -> usize {
        self.text_dim + 1 + self.max_objects + 3 * self.max_objects
    }

    pub fn query_dim(&self) -> usize {
        QUERY_DIM + if self.query_direction { 3 } else { 0 }
    }

    fn base(d_model: usize, heads: usize, enc_layers: usize, dec_layers: usize) -> Self {
        Self {
            d_model,
            heads,
            enc_layers,
            dec_layers,
            dff: 512,
            feature_tokens: 4,
            head_hidden: 512,
            head_layers: 3,
            position_table: 100,
            max_objects: 6,
            text_dim: 384,
            decoder: DecoderKind::Autoregressive,
            fixes: Fixes::ALL,
            pre_norm: true,
            concat_features: false,
            intent_head: false,
            query_direction: false,
        }
    }

    /// The paper's reference configuration: 1 encoder, 5 decoder layers, d 400, 8 heads.
    pub fn paper() -> Self {
        Self::base(400, 8, 1, 5)
    }

    /// The paper's lighter row: 1 encoder, 3 decoder layers, d 256.
    pub fn light() -> Self {
        Self::base(256, 8, 1, 3)
    }

    /// Sized for training on a laptop CPU in well under an hour.
    pub fn small() -> Self {
        Self {
            dff: 256,
            head_hidden: 256,
            head_layers: 2,
            decoder: DecoderKind::Parallel,
            concat_features: true,
            intent_head: true,
            query_direction: true,
            ..Self::base(128, 4, 1, 3)
        }
    }

    /// The authors' exact layer inventory (DistilBERT's 768-d [CLS], shared decoder LayerNorm,
    /// post-norm, no fixes) for `enc`/`dec` layers of width `d`: its parameter count is the
    /// paper's Table I.
    pub fn reference_layout(enc: usize, dec: usize, d: usize) -> Self {
        Self {
            text_dim: 768,
            fixes: Fixes::NONE,
            pre_norm: false,
            ..Self::base(d, 8, enc, dec)
        }
    }

    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "paper" => Some(Self::paper()),
            "light" => Some(Self::light()),
            "small" => Some(Self::small()),
            _ => None,
        }
    }

    pub const PRESETS: [&'static str; 3] = ["small", "light", "paper"];
}
