//! Sentence embeddings with a BERT-family encoder (default `sentence-transformers/all-MiniLM-L6-v2`,
//! 384-d): tokenised from its `tokenizer.json`, mean-pooled over the attention mask and
//! L2-normalised. Results are cached in memory and on disk, keyed by (model id, text). The forward
//! pass is [`RowBert`] where the CPU has AVX2/FMA, else candle-transformers' `bert` ([`Backend`]).

use std::collections::HashMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result, bail};
use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use candle_transformers::models::bert::{BertModel, Config};
use tokenizers::Tokenizer;

use super::row_bert::RowBert;

/// A unit-length sentence embedding.
pub type Embedding = Arc<Vec<f32>>;

pub struct SentenceEncoder {
    forward: Forward,
    tokenizer: Tokenizer,
    device: Device,
    model_id: String,
    dim: usize,
    memory: Mutex<HashMap<String, Embedding>>,
    disk: Option<Mutex<DiskCache>>,
}

enum Forward {
    Candle(BertModel),
    RowKernels(RowBert),
}

/// Which implementation runs the encoder's forward pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// [`RowBert`]: AVX2/FMA kernels; the default where the CPU has them.
    RowKernels,
    /// candle-transformers' `bert`: any CPU, and the reference the kernels are tested against.
    Candle,
}

/// Files a sentence-encoder directory must hold.
pub const SENTENCE_FILES: [&str; 3] = ["config.json", "tokenizer.json", "model.safetensors"];

/// Sizes a forward pass divides by or allocates from, checked before any weight is read.
fn check_bert_config(c: &Config) -> Result<()> {
    for (field, value) in [
        ("vocab_size", c.vocab_size),
        ("hidden_size", c.hidden_size),
        ("num_hidden_layers", c.num_hidden_layers),
        ("num_attention_heads", c.num_attention_heads),
        ("intermediate_size", c.intermediate_size),
        ("max_position_embeddings", c.max_position_embeddings),
    ] {
        if value == 0 {
            bail!("{field} is 0; it must be positive (all-MiniLM-L6-v2 has a config with 384 hidden units and 12 heads)");
        }
    }
    if !c.hidden_size.is_multiple_of(c.num_attention_heads) {
        bail!(
            "hidden_size {} is not a multiple of num_attention_heads {}",
            c.hidden_size,
            c.num_attention_heads
        );
    }
    if !(c.layer_norm_eps.is_finite() && c.layer_norm_eps > 0.0) {
        bail!("layer_norm_eps {} must be a small positive number", c.layer_norm_eps);
    }
    Ok(())
}

impl SentenceEncoder {
    /// The backend [`Self::load`] picks on this CPU.
    pub fn default_backend() -> Backend {
        if RowBert::supported() {
            Backend::RowKernels
        } else {
            Backend::Candle
        }
    }

    /// Loads the encoder in `dir` with the default backend; `cache_dir`, when given, holds the
    /// on-disk embedding cache.
    pub fn load(dir: &Path, model_id: &str, cache_dir: Option<&Path>) -> Result<Self> {
        Self::load_with(dir, model_id, cache_dir, Self::default_backend())
    }

    /// [`Self::load`] with the given backend.
    pub fn load_with(
        dir: &Path,
        model_id: &str,
        cache_dir: Option<&Path>,
        backend: Backend,
    ) -> Result<Self> {
        for f in SENTENCE_FILES {
            if !dir.join(f).exists() {
                bail!(
                    "{}: missing {f}; run `latte models fetch` to download the sentence encoder",
                    dir.display()
                );
            }
        }
        let device = Device::Cpu;
        let config: Config = serde_json::from_str(&std::fs::read_to_string(
            dir.join("config.json"),
        )?)
        .with_context(|| format!("{}: not a BERT config", dir.join("config.json").display()))?;
        check_bert_config(&config)
            .with_context(|| format!("{}: not a usable BERT config", dir.join("config.json").display()))?;
        let weights = candle_core::safetensors::load(dir.join("model.safetensors"), &device)
            .with_context(|| {
                format!(
                    "{}: cannot read the weights",
                    dir.join("model.safetensors").display()
                )
            })?;
        let forward = match backend {
            Backend::RowKernels => RowBert::load(weights, &config).map(Forward::RowKernels),
            Backend::Candle => candle_bert(weights, &config, &device).map(Forward::Candle),
        }
        .with_context(|| format!("{}: the weights do not fit the BERT config", dir.display()))?;
        let mut tokenizer = Tokenizer::from_file(dir.join("tokenizer.json"))
            .map_err(|e| anyhow::anyhow!("{}: {e}", dir.join("tokenizer.json").display()))?;
        // The shipped tokenizer pads every input to 128 tokens: pad per batch instead.
        tokenizer.with_padding(None);
        tokenizer
            .with_truncation(Some(tokenizers::TruncationParams {
                max_length: 256,
                ..Default::default()
            }))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let disk = match cache_dir {
            Some(d) => Some(Mutex::new(DiskCache::open(
                &d.join(format!("{}.bin", sanitize(model_id))),
                config.hidden_size,
            )?)),
            None => None,
        };
        Ok(Self {
            forward,
            tokenizer,
            device,
            model_id: model_id.into(),
            dim: config.hidden_size,
            memory: Mutex::new(HashMap::new()),
            disk,
        })
    }

    pub fn dim(&self) -> usize {
        self.dim
    }

    pub fn model_id(&self) -> &str {
        &self.model_id
    }

    pub fn backend(&self) -> Backend {
        match self.forward {
            Forward::Candle(_) => Backend::Candle,
            Forward::RowKernels(_) => Backend::RowKernels,
        }
    }

    pub fn encode(&self, text: &str) -> Result<Embedding> {
        Ok(self.encode_batch(&[text])?.remove(0))
    }

    /// Embeds many texts; cached ones cost nothing, the rest run in batches.
    pub fn encode_batch(&self, texts: &[&str]) -> Result<Vec<Embedding>> {
        let mut out: Vec<Option<Embedding>> = vec![None; texts.len()];
        let mut todo: Vec<(usize, &str)> = Vec::new();
        {
            let mem = self.memory.lock().unwrap();
            let disk = self.disk.as_ref().map(|d| d.lock().unwrap());
            for (i, t) in texts.iter().enumerate() {
                if let Some(e) = mem
                    .get(*t)
                    .or_else(|| disk.as_ref().and_then(|d| d.entries.get(*t)))
                {
                    out[i] = Some(e.clone());
                } else {
                    todo.push((i, t));
                }
            }
        }
        // Sort by length so each batch pads little.
        todo.sort_by(|a, b| (a.1.len(), a.1).cmp(&(b.1.len(), b.1)));
        todo.dedup_by(|a, b| a.1 == b.1);
        for chunk in todo.chunks(32) {
            let batch: Vec<&str> = chunk.iter().map(|(_, t)| *t).collect();
            let embs = self.encode_uncached(&batch)?;
            let mut mem = self.memory.lock().unwrap();
            let mut disk = self.disk.as_ref().map(|d| d.lock().unwrap());
            for ((_, t), e) in chunk.iter().zip(embs) {
                let e = Arc::new(e);
                mem.insert(t.to_string(), e.clone());
                if let Some(d) = disk.as_mut() {
                    d.insert(t, e.clone());
                }
            }
        }
        let mem = self.memory.lock().unwrap();
        let disk = self.disk.as_ref().map(|d| d.lock().unwrap());
        Ok(texts
            .iter()
            .enumerate()
            .map(|(i, t)| {
                out[i].clone().unwrap_or_else(|| {
                    mem.get(*t)
                        .or_else(|| disk.as_ref().and_then(|d| d.entries.get(*t)))
                        .cloned()
                        .expect("embedded above")
                })
            })
            .collect())
    }

    /// One forward pass over a batch (no caches).
    pub fn encode_uncached(&self, texts: &[&str]) -> Result<Vec<Vec<f32>>> {
        let enc = self
            .tokenizer
            .encode_batch(texts.to_vec(), true)
            .map_err(|e| anyhow::anyhow!("tokenizer: {e}"))?;
        match &self.forward {
            Forward::RowKernels(rows) => encode_on_rows(rows, &enc),
            Forward::Candle(model) => encode_on_candle(model, &enc, &self.device),
        }
    }
}

/// candle-transformers' `bert` over `weights`. candle's Linear multiplies by `w.t()`; storing each
/// projection matrix transposed makes that view contiguous, so the matmul does not re-pack it
/// on every call.
fn candle_bert(
    weights: HashMap<String, Tensor>,
    config: &Config,
    device: &Device,
) -> Result<BertModel> {
    let weights: HashMap<String, Tensor> = weights
        .into_iter()
        .map(|(name, t)| {
            let linear = t.rank() == 2 && name.ends_with(".weight") && !name.contains("embeddings");
            let t = if linear { t.t()?.contiguous()?.t()? } else { t };
            Ok((name, t))
        })
        .collect::<Result<_>>()?;
    let vb = VarBuilder::from_tensors(weights, DType::F32, device);
    Ok(BertModel::load(vb, config)?)
}

/// Each text on its own tokens, without padding (see [`RowBert`]), mean-pooled, L2-normalised.
fn encode_on_rows(rows: &RowBert, enc: &[tokenizers::Encoding]) -> Result<Vec<Vec<f32>>> {
    let ids: Vec<Vec<u32>> = enc
        .iter()
        .map(|e| {
            e.get_ids()
                .iter()
                .zip(e.get_attention_mask())
                .filter(|(_, m)| **m == 1)
                .map(|(id, _)| *id)
                .collect()
        })
        .collect();
    let ids: Vec<&[u32]> = ids.iter().map(|t| t.as_slice()).collect();
    let mut means = rows.mean_hidden(&ids)?;
    for m in &mut means {
        let norm = m.iter().map(|v| v * v).sum::<f32>().sqrt().max(1e-12);
        m.iter_mut().for_each(|v| *v /= norm);
    }
    Ok(means)
}

/// One padded batch through candle-transformers' `bert`, mean over the attention mask,
/// L2-normalised.
fn encode_on_candle(
    model: &BertModel,
    enc: &[tokenizers::Encoding],
    device: &Device,
) -> Result<Vec<Vec<f32>>> {
    let len = enc
        .iter()
        .map(|e| e.get_ids().len())
        .max()
        .unwrap_or(1)
        .max(1);
    let b = enc.len();
    let mut ids = vec![0u32; b * len];
    let mut mask = vec![0u32; b * len];
    for (r, e) in enc.iter().enumerate() {
        for (c, (&id, &m)) in e.get_ids().iter().zip(e.get_attention_mask()).enumerate() {
            ids[r * len + c] = id;
            mask[r * len + c] = m;
        }
    }
    let ids = Tensor::from_vec(ids, (b, len), device)?;
    let mask = Tensor::from_vec(mask, (b, len), device)?;
    let types = ids.zeros_like()?;
    let hidden = model.forward(&ids, &types, Some(&mask))?; // (b, len, dim)
    let m = mask.to_dtype(DType::F32)?.unsqueeze(2)?;
    let summed = hidden.broadcast_mul(&m)?.sum(1)?;
    let counts = m.sum(1)?.clamp(1e-9, f64::MAX)?;
    let mean = summed.broadcast_div(&counts)?;
    let norm = mean.sqr()?.sum_keepdim(1)?.sqrt()?.clamp(1e-12, f64::MAX)?;
    Ok(mean.broadcast_div(&norm)?.to_vec2::<f32>()?)
}

/// Cosine similarity of two unit vectors.
pub fn cosine(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn sanitize(id: &str) -> String {
    id.chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Append-only file of `(text, embedding)` records: `u32` text length, UTF-8 text, `dim` f32s.
struct DiskCache {
    path: PathBuf,
    dim: usize,
    entries: HashMap<String, Embedding>,
    file: Option<std::fs::File>,
}

impl DiskCache {
    fn open(path: &Path, dim: usize) -> Result<Self> {
        let mut entries = HashMap::new();
        if let Ok(mut f) = std::fs::File::open(path) {
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes)?;
            let mut at = 0;
            // A torn last record (a crash mid-write) is ignored.
            while at + 4 <= bytes.len() {
                let n = u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
                let end = at + 4 + n + 4 * dim;
                if end > bytes.len() {
                    break;
                }
                let Ok(text) = std::str::from_utf8(&bytes[at + 4..at + 4 + n]) else {
                    break;
                };
                let v: Vec<f32> = bytes[at + 4 + n..end]
                    .chunks_exact(4)
                    .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
                    .collect();
                entries.insert(text.to_string(), Arc::new(v));
                at = end;
            }
        }
        Ok(Self {
            path: path.into(),
            dim,
            entries,
            file: None,
        })
    }

    fn insert(&mut self, text: &str, e: Embedding) {
        if self.entries.contains_key(text) || e.len() != self.dim {
            return;
        }
        if self.file.is_none() {
            if let Some(dir) = self.path.parent() {
                let _ = std::fs::create_dir_all(dir);
            }
            self.file = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&self.path)
                .ok();
        }
        if let Some(f) = self.file.as_mut() {
            let mut rec = Vec::with_capacity(4 + text.len() + 4 * e.len());
            rec.extend_from_slice(&(text.len() as u32).to_le_bytes());
            rec.extend_from_slice(text.as_bytes());
            for v in e.iter() {
                rec.extend_from_slice(&v.to_le_bytes());
            }
            // The cache is an optimisation: a failed write only costs a recomputation later.
            let _ = f.write_all(&rec);
        }
        self.entries.insert(text.to_string(), e);
    }
}
