//! The LATTE model: configuration, network, inputs, files, training and evaluation.

pub mod config;
pub mod eval;
pub mod network;
mod rows;
pub mod train;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use serde::{Deserialize, Serialize};

pub use config::{DecoderKind, Fixes, ModelConfig};
pub use network::{Batch, Latte};

use crate::language::Embedding;
use crate::trajectory::Waypoint;

/// Everything the network sees for one command, in the model frame.
#[derive(Clone, Debug)]
pub struct ModelInput {
    pub text: Embedding,
    pub locality: f64,
    /// Grounding probability per real object.
    pub grounding: Vec<f32>,
    pub objects: Vec<[f64; 3]>,
    pub waypoints: Vec<Waypoint>,
}

impl ModelInput {
    /// When a scene has more objects than the model has slots, the most likely referents are
    /// kept. Returns the kept object indices, in slot order.
    pub fn kept_objects(&self, slots: usize) -> Vec<usize> {
        let mut idx: Vec<usize> = (0..self.objects.len()).collect();
        if idx.len() > slots {
            idx.sort_by(|&a, &b| self.grounding[b].total_cmp(&self.grounding[a]));
            idx.truncate(slots);
            idx.sort();
        }
        idx
    }
}

/// Packs inputs into tensors.
pub fn make_batch(inputs: &[&ModelInput], cfg: &ModelConfig, device: &Device) -> Result<Batch> {
    let b = inputs.len();
    let m = cfg.max_objects;
    let n = inputs.first().map(|i| i.waypoints.len()).unwrap_or(0);
    let f = cfg.input_feature_dim();
    let q = cfg.query_dim();
    let mut objects = vec![0f32; b * m * 4];
    let mut mask = vec![0f32; b * m];
    let mut waypoints = vec![0f32; b * n * 4];
    let mut features = vec![0f32; b * f];
    let mut queries = vec![0f32; b * n * q];
    for (r, inp) in inputs.iter().enumerate() {
        if inp.waypoints.len() != n {
            bail!(
                "every input in a batch needs {n} waypoints, got {}",
                inp.waypoints.len()
            );
        }
        if inp.text.len() != cfg.text_dim {
            bail!(
                "sentence embedding has {} values but the model expects {}",
                inp.text.len(),
                cfg.text_dim
            );
        }
        let kept = inp.kept_objects(m);
        let total: f32 = kept.iter().map(|&k| inp.grounding[k]).sum();
        let mut referent = [0f64; 3];
        for (slot, &k) in kept.iter().enumerate() {
            let p = inp.objects[k];
            for c in 0..3 {
                objects[(r * m + slot) * 4 + c] = p[c] as f32;
                referent[c] += p[c] * (inp.grounding[k] / total.max(1e-12)) as f64;
            }
            mask[r * m + slot] = 1.0;
        }
        let fr = &mut features[r * f..(r + 1) * f];
        fr[..cfg.text_dim].copy_from_slice(&inp.text);
        fr[cfg.text_dim] = inp.locality as f32;
        for (slot, &k) in kept.iter().enumerate() {
            fr[cfg.text_dim + 1 + slot] = inp.grounding[k];
            for c in 0..3 {
                fr[cfg.text_dim + 1 + m + 3 * slot + c] = inp.objects[k][c] as f32;
            }
        }
        for (i, w) in inp.waypoints.iter().enumerate() {
            let w = w.to_array();
            for c in 0..4 {
                waypoints[(r * n + i) * 4 + c] = w[c] as f32;
            }
            let qr = &mut queries[(r * n + i) * q..(r * n + i + 1) * q];
            let rel: [f64; 3] = if kept.is_empty() {
                [0.0; 3]
            } else {
                std::array::from_fn(|c| w[c] - referent[c])
            };
            let dist = crate::trajectory::norm3(rel);
            let unit = rel.map(|c| c / dist.max(1e-6));
            let vals = [
                w[0],
                w[1],
                w[2],
                w[3],
                rel[0],
                rel[1],
                rel[2],
                dist,
                inp.locality,
                inp.locality - dist,
            ]
            .into_iter()
            .chain(unit.into_iter().filter(|_| cfg.query_direction));
            for (dst, v) in qr.iter_mut().zip(vals) {
                *dst = v as f32;
            }
        }
    }
    Ok(Batch {
        objects: Tensor::from_vec(objects, (b, m, 4), device)?,
        object_mask: Tensor::from_vec(mask, (b, m), device)?,
        waypoints: Tensor::from_vec(waypoints, (b, n, 4), device)?,
        features: Tensor::from_vec(features, (b, f), device)?,
        query_features: Tensor::from_vec(queries, (b, n, q), device)?,
    })
}

/// What is stored beside the weights (`NAME.json` next to `NAME.safetensors`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ModelCard {
    pub config: ModelConfig,
    pub sentence_encoder: String,
    #[serde(default)]
    pub training: serde_json::Value,
}

pub fn card_path(weights: &Path) -> PathBuf {
    weights.with_extension("json")
}

/// Where a model comes from: the one compiled into latte, or a weights file with its card.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum ModelSource {
    /// latte-small, embedded in the binary (`assets/models/latte-small.*`).
    #[default]
    BuiltIn,
    File(PathBuf),
}

impl ModelSource {
    /// A file when one is given, else the built-in model.
    pub fn or_builtin(path: Option<PathBuf>) -> Self {
        path.map_or(ModelSource::BuiltIn, ModelSource::File)
    }

    pub fn load(&self) -> Result<LoadedModel> {
        self.load_on(&Device::Cpu)
    }

    /// Loads the model onto `device` (see `crate::device`).
    pub fn load_on(&self, device: &Device) -> Result<LoadedModel> {
        match self {
            ModelSource::BuiltIn => LoadedModel::builtin_on(device),
            ModelSource::File(path) => LoadedModel::load_on(path, device),
        }
    }
}

impl std::fmt::Display for ModelSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelSource::BuiltIn => write!(f, "{BUILTIN_MODEL} (built-in)"),
            ModelSource::File(path) => write!(f, "{}", path.display()),
        }
    }
}

/// The name of the model compiled into latte.
pub const BUILTIN_MODEL: &str = "latte-small";
const BUILTIN_WEIGHTS: &[u8] = include_bytes!("../../../../assets/models/latte-small.safetensors");
const BUILTIN_CARD: &str = include_str!("../../../../assets/models/latte-small.json");

/// A model ready for inference.
pub struct LoadedModel {
    pub name: String,
    pub source: ModelSource,
    pub card: ModelCard,
    pub net: Latte,
    /// Where the network's weights live and its inputs go.
    pub device: Device,
}

impl LoadedModel {
    /// Loads `path` and the model card beside it.
    pub fn load(path: &Path) -> Result<Self> {
        Self::load_on(path, &Device::Cpu)
    }

    pub fn load_on(path: &Path, device: &Device) -> Result<Self> {
        let card_file = card_path(path);
        let text = std::fs::read_to_string(&card_file).with_context(|| {
            format!(
                "{}: missing model card (the JSON beside the weights)",
                card_file.display()
            )
        })?;
        let card = parse_card(&text, &card_file.display().to_string())?;
        if !path.exists() {
            bail!(
                "{}: model weights not found (train one with `latte train`, or pass --model)",
                path.display()
            );
        }
        // SAFETY: the weights file is mapped read-only and not modified while in use.
        let file = unsafe { candle_core::safetensors::MmapedSafetensors::new(path) }
            .with_context(|| format!("{}: cannot read the weights", path.display()))?;
        let shapes = tensor_shapes(file.tensors());
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("model")
            .to_string();
        Self::build(
            name,
            ModelSource::File(path.into()),
            card,
            shapes,
            Box::new(file),
            device,
        )
    }

    /// The model compiled into latte.
    pub fn builtin() -> Result<Self> {
        Self::builtin_on(&Device::Cpu)
    }

    pub fn builtin_on(device: &Device) -> Result<Self> {
        let card = parse_card(BUILTIN_CARD, "the built-in model card")?;
        let file = candle_core::safetensors::SliceSafetensors::new(BUILTIN_WEIGHTS)
            .context("the built-in model's weights cannot be read")?;
        let shapes = tensor_shapes(file.tensors());
        Self::build(
            BUILTIN_MODEL.into(),
            ModelSource::BuiltIn,
            card,
            shapes,
            Box::new(file),
            device,
        )
    }

    /// Checks the card (a usable network, describing exactly these tensors) and builds the
    /// network from `weights`, read once.
    fn build(
        name: String,
        source: ModelSource,
        card: ModelCard,
        shapes: std::collections::BTreeMap<String, Vec<usize>>,
        weights: Box<dyn candle_nn::var_builder::SimpleBackend + '_>,
        device: &Device,
    ) -> Result<Self> {
        card.config.validate().with_context(|| {
            format!("{source}: the model card does not describe a usable model")
        })?;
        check_tensors(&card.config, shapes)
            .with_context(|| format!("{source}: the weights do not match the model card"))?;
        let vb = VarBuilder::from_backend(weights, DType::F32, device.clone());
        let net = Latte::new(vb, &card.config)
            .with_context(|| format!("{source}: weights do not fit the model card"))?;
        Ok(Self {
            name,
            source,
            card,
            net,
            device: device.clone(),
        })
    }

    /// The SHA-256 of the weights (the built-in ones, or the file's).
    pub fn weights_sha256(&self) -> Result<String> {
        match &self.source {
            ModelSource::BuiltIn => {
                use sha2::{Digest, Sha256};
                Ok(format!("{:x}", Sha256::digest(BUILTIN_WEIGHTS)))
            }
            ModelSource::File(p) => crate::durable::sha256_file(p),
        }
    }

    /// What the intent head reads from one input: each effect with its probability, most likely
    /// first (`None` for a model without the head).
    pub fn read_intent(
        &self,
        input: &ModelInput,
    ) -> Result<Option<Vec<(crate::intent::Effect, f32)>>> {
        let batch = make_batch(&[input], &self.card.config, &self.device)?;
        let Some(logits) = self.net.intent_logits(&batch)? else {
            return Ok(None);
        };
        let probs = candle_nn::ops::softmax_last_dim(&logits)?
            .squeeze(0)?
            .to_vec1::<f32>()?;
        if probs.iter().any(|p| !p.is_finite()) {
            bail!(
                "{}: the intent head produced non-finite probabilities",
                self.name
            );
        }
        let mut out: Vec<(crate::intent::Effect, f32)> =
            crate::intent::Effect::ALL.into_iter().zip(probs).collect();
        out.sort_by(|a, b| b.1.total_cmp(&a.1));
        Ok(Some(out))
    }

    /// Free-running predictions for a batch of inputs: (batch, N) waypoints, checked finite.
    pub fn predict(&self, inputs: &[&ModelInput]) -> Result<Vec<Vec<Waypoint>>> {
        let batch = make_batch(inputs, &self.card.config, &self.device)?;
        let run = || {
            self.net
                .generate(&batch, true)?
                .to_dtype(DType::F64)?
                .to_vec3::<f64>()
        };
        let out = on_inference_pool(inputs.len(), run)?;
        let out: Vec<Vec<Waypoint>> = out
            .into_iter()
            .map(|s| {
                s.into_iter()
                    .map(|w| Waypoint::from_array([w[0], w[1], w[2], w[3]]))
                    .collect()
            })
            .collect();
        if out.iter().flatten().any(|w| !w.is_finite()) {
            bail!("{}: the model produced non-finite waypoints", self.name);
        }
        Ok(out)
    }
}

/// Runs inference for `batch` samples where it is fastest: one command's tensors are tiny, and
/// splitting each matmul across threads costs more than it saves (6.5 ms vs 3.7 ms for the
/// parallel decoder here), so small batches run on a single-thread pool.
fn on_inference_pool<R: Send>(batch: usize, run: impl FnOnce() -> R + Send) -> R {
    static POOL: std::sync::OnceLock<rayon::ThreadPool> = std::sync::OnceLock::new();
    if batch > 4 {
        return run();
    }
    POOL.get_or_init(|| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a one-thread pool")
    })
    .install(run)
}

/// Fails unless `path` names weights as `NAME.safetensors` (their card goes beside them as
/// `NAME.json`, so any other name would put the card over the weights).
pub fn check_weights_path(path: &Path, flag: &str) -> Result<()> {
    if path.extension().and_then(|e| e.to_str()) != Some("safetensors") {
        bail!(
            "{flag} {}: model weights are written as NAME.safetensors (the model card goes beside them as NAME.json)",
            path.display()
        );
    }
    Ok(())
}

/// Saves weights and card durably: both are written to temporary files first, then the weights
/// and then the card replace the old ones, so a failure before that leaves the old pair.
pub fn save(varmap: &VarMap, card: &ModelCard, path: &Path) -> Result<()> {
    check_weights_path(path, "the model path")?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let weights = crate::durable::Staged::new(path)?;
    let card_file = crate::durable::Staged::new(&card_path(path))?;
    let saved = (move || -> Result<()> {
        varmap
            .save(weights.path())
            .with_context(|| format!("cannot write {}", weights.path().display()))?;
        std::fs::write(card_file.path(), serde_json::to_string_pretty(card)?)?;
        weights.commit()?;
        card_file.commit()
    })();
    saved.with_context(|| format!("{}: the model was not saved", path.display()))
}

/// Name → shape of every tensor in a weights file.
fn tensor_shapes(
    views: Vec<(String, safetensors::tensor::TensorView<'_>)>,
) -> std::collections::BTreeMap<String, Vec<usize>> {
    views
        .into_iter()
        .map(|(name, v)| (name, v.shape().to_vec()))
        .collect()
}

/// The weights hold exactly the tensors a network of `config` (already validated) has, with
/// the same shapes: a card that misstates the decoder, the feature tokens or a size is caught
/// here, not by a silent load of half the weights.
fn check_tensors(
    config: &ModelConfig,
    found: std::collections::BTreeMap<String, Vec<usize>>,
) -> Result<()> {
    let vm = VarMap::new();
    Latte::new(
        VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu),
        config,
    )?;
    let expected: std::collections::BTreeMap<String, Vec<usize>> = vm
        .data()
        .lock()
        .map_err(|_| anyhow::anyhow!("the parameter map is poisoned"))?
        .iter()
        .map(|(k, v)| (k.clone(), v.dims().to_vec()))
        .collect();
    let missing: Vec<&String> = expected
        .keys()
        .filter(|k| !found.contains_key(*k))
        .collect();
    let extra: Vec<&String> = found
        .keys()
        .filter(|k| !expected.contains_key(*k))
        .collect();
    let reshaped: Vec<String> = expected
        .iter()
        .filter_map(|(k, shape)| {
            let got = found.get(k)?;
            (got != shape).then(|| format!("{k} is {got:?}, the card implies {shape:?}"))
        })
        .collect();
    if !(missing.is_empty() && extra.is_empty() && reshaped.is_empty()) {
        bail!(
            "the card ({:?} decoder, {} feature tokens, d_model {}) does not describe these weights: missing {missing:?}, not in the card {extra:?}{}",
            config.decoder,
            config.feature_tokens,
            config.d_model,
            if reshaped.is_empty() {
                String::new()
            } else {
                format!(", {}", reshaped.join(", "))
            }
        );
    }
    Ok(())
}

fn parse_card(text: &str, what: &str) -> Result<ModelCard> {
    serde_json::from_str(text).with_context(|| format!("{what}: not a latte model card"))
}

#[cfg(test)]
mod tests;
