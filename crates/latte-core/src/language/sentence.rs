//! Sentence embeddings with a BERT-family encoder (default `sentence-transformers/all-MiniLM-L6-v2`,
//! 384-d): tokenised from its `tokenizer.json`, mean-pooled over the attention mask and
//! L2-normalised. Results are cached in memory and on disk, keyed by (model id, text). The forward
//! pass is [`RowBert`] where the CPU has AVX2/FMA, else candle-transformers' `bert` ([`Backend`]).

use std::collections::HashMap;
use std::io::Write;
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
    /// What the user should know about this encoder (its cache is off, its files are not the
    /// pinned ones).
    warnings: Vec<String>,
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
            bail!(
                "{field} is 0; it must be positive (all-MiniLM-L6-v2 has a config with 384 hidden units and 12 heads)"
            );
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
        bail!(
            "layer_norm_eps {} must be a small positive number",
            c.layer_norm_eps
        );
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
        check_bert_config(&config).with_context(|| {
            format!(
                "{}: not a usable BERT config",
                dir.join("config.json").display()
            )
        })?;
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
        // Keyed by the encoder's own files, so another model under the same name never reads
        // these embeddings. The cache only saves time: when it cannot be used, latte runs
        // without it and says why.
        let (disk, cache_warning) = match cache_dir {
            Some(d) => match open_cache(d, dir, model_id, config.hidden_size) {
                Ok(c) => (Some(Mutex::new(c)), None),
                Err(e) => (None, Some(format!("the embedding cache is off: {e:#}"))),
            },
            None => (None, None),
        };
        Self {
            forward,
            tokenizer,
            device,
            model_id: model_id.into(),
            dim: config.hidden_size,
            memory: Mutex::new(HashMap::new()),
            disk,
            warnings: cache_warning.into_iter().collect(),
        }
        .checked()
    }

    /// Refuses weights that load but cannot embed (zeroed or scrambled files): two different
    /// commands must give finite, unit-length and different vectors.
    fn checked(self) -> Result<Self> {
        let probe = self.encode_uncached(&["stay further away from the cup", "go a lot faster"])?;
        let unit = |v: &[f32]| {
            v.iter().all(|x| x.is_finite())
                && (v.iter().map(|x| x * x).sum::<f32>().sqrt() - 1.0).abs() < 1e-3
        };
        if !probe.iter().all(|v| unit(v)) || cosine(&probe[0], &probe[1]) > 0.99 {
            bail!(
                "the sentence encoder's weights load but produce degenerate embeddings; run `latte models verify` and `latte models fetch`"
            );
        }
        Ok(self)
    }

    /// Tells the user something about this encoder, with its other warnings.
    pub fn add_warning(&mut self, warning: String) {
        self.warnings.push(warning);
    }

    /// What the user should know about this encoder (see [`Self::add_warning`]).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Whether `word` (lowercase) is a whole word of the encoder's vocabulary: a real word,
    /// not a misspelling to correct.
    pub fn knows_word(&self, word: &str) -> bool {
        self.tokenizer.token_to_id(word).is_some()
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

/// The cache file for the encoder in `model_dir`: its name carries a digest of the encoder's
/// config and weights.
fn open_cache(cache_dir: &Path, model_dir: &Path, model_id: &str, dim: usize) -> Result<DiskCache> {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    for f in SENTENCE_FILES {
        h.update(super::models::file_digest(&model_dir.join(f))?.as_bytes());
    }
    let key = format!("{:x}", h.finalize());
    let path = cache_dir.join(format!("{}-{}.bin", sanitize(model_id), &key[..16]));
    DiskCache::open(&path, dim)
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

/// The on-disk embedding cache: a header (magic, width), then records of
/// `[text length u32][text][width × f32][first 8 bytes of the record's SHA-256]`. On open, a
/// record that is torn, fails its checksum, holds a non-finite value or is not unit length ends
/// the readable part; the file is then rewritten with the good records before anything is
/// appended, so damage never spreads.
struct DiskCache {
    path: PathBuf,
    dim: usize,
    entries: HashMap<String, Embedding>,
    file: Option<std::fs::File>,
}

const CACHE_MAGIC: &[u8; 8] = b"LATTEEC2";

fn record_checksum(body: &[u8]) -> [u8; 8] {
    use sha2::{Digest, Sha256};
    let d = Sha256::digest(body);
    d[..8].try_into().expect("a SHA-256 has 32 bytes")
}

fn encode_record(text: &str, e: &[f32]) -> Vec<u8> {
    let mut rec = Vec::with_capacity(4 + text.len() + 4 * e.len() + 8);
    rec.extend_from_slice(&(text.len() as u32).to_le_bytes());
    rec.extend_from_slice(text.as_bytes());
    for v in e {
        rec.extend_from_slice(&v.to_le_bytes());
    }
    let sum = record_checksum(&rec);
    rec.extend_from_slice(&sum);
    rec
}

fn cache_header(dim: usize) -> Vec<u8> {
    let mut h = CACHE_MAGIC.to_vec();
    h.extend_from_slice(&(dim as u32).to_le_bytes());
    h
}

/// The good records of a cache file's bytes, and whether everything in it was good.
fn decode_records(bytes: &[u8], dim: usize) -> (Vec<(String, Embedding)>, bool) {
    let header = cache_header(dim);
    if !bytes.starts_with(&header) {
        return (Vec::new(), bytes.is_empty());
    }
    let mut out = Vec::new();
    let mut at = header.len();
    while at < bytes.len() {
        let Some(n) = bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")) as usize)
        else {
            return (out, false);
        };
        let body_end = at + 4 + n + 4 * dim;
        let Some(body) = bytes.get(at..body_end) else {
            return (out, false);
        };
        let Some(sum) = bytes.get(body_end..body_end + 8) else {
            return (out, false);
        };
        if sum != record_checksum(body) {
            return (out, false);
        }
        let Ok(text) = std::str::from_utf8(&body[4..4 + n]) else {
            return (out, false);
        };
        let v: Vec<f32> = body[4 + n..]
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
            .collect();
        let norm = v.iter().map(|x| x * x).sum::<f32>().sqrt();
        if !v.iter().all(|x| x.is_finite()) || (norm - 1.0).abs() > 1e-3 {
            return (out, false);
        }
        out.push((text.to_string(), Arc::new(v)));
        at = body_end + 8;
    }
    (out, true)
}

impl DiskCache {
    fn open(path: &Path, dim: usize) -> Result<Self> {
        let bytes = match std::fs::read(path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
            Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
        };
        let (records, clean) = decode_records(&bytes, dim);
        if !clean {
            // Keep what is good and drop the rest, before any append lands after damage.
            let mut good = cache_header(dim);
            for (t, e) in &records {
                good.extend(encode_record(t, e));
            }
            crate::durable::write(path, &good)?;
        }
        Ok(Self {
            path: path.into(),
            dim,
            entries: records.into_iter().collect(),
            file: None,
        })
    }

    fn insert(&mut self, text: &str, e: Embedding) {
        if self.entries.contains_key(text)
            || e.len() != self.dim
            || !e.iter().all(|x| x.is_finite())
        {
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
            if let Some(f) = self.file.as_mut()
                && f.metadata().is_ok_and(|m| m.len() == 0)
            {
                let _ = f.write_all(&cache_header(self.dim));
            }
        }
        if let Some(f) = self.file.as_mut() {
            // The cache is an optimisation: a failed write only costs a recomputation later.
            let _ = f.write_all(&encode_record(text, &e));
        }
        self.entries.insert(text.to_string(), e);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(dim: usize, k: usize) -> Embedding {
        let mut v = vec![0.0; dim];
        v[k % dim] = 1.0;
        Arc::new(v)
    }

    fn cache_with(path: &Path, texts: &[&str]) {
        let mut c = DiskCache::open(path, 4).unwrap();
        for (k, t) in texts.iter().enumerate() {
            c.insert(t, unit(4, k));
        }
    }

    #[test]
    fn records_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.bin");
        cache_with(&p, &["go left", "stay away"]);
        let c = DiskCache::open(&p, 4).unwrap();
        assert_eq!(c.entries.len(), 2);
        assert_eq!(c.entries["stay away"], unit(4, 1));
    }

    #[test]
    fn a_torn_or_damaged_record_is_dropped_and_the_file_repaired() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.bin");
        cache_with(&p, &["one", "two", "three"]);
        let good = std::fs::read(&p).unwrap();
        // Torn last record: the first two survive, and appends land after a clean end.
        std::fs::write(&p, &good[..good.len() - 5]).unwrap();
        let mut c = DiskCache::open(&p, 4).unwrap();
        assert_eq!(c.entries.len(), 2);
        c.insert("four", unit(4, 3));
        drop(c);
        let c = DiskCache::open(&p, 4).unwrap();
        assert_eq!(c.entries.len(), 3, "{:?}", c.entries.keys());
        assert!(c.entries.contains_key("four"));
        // A flipped bit inside the second record's vector fails its checksum.
        let mut bytes = good.clone();
        let second = cache_header(4).len() + encode_record("one", &unit(4, 0)).len();
        bytes[second + 4 + 3 + 2] ^= 0x40;
        std::fs::write(&p, &bytes).unwrap();
        let c = DiskCache::open(&p, 4).unwrap();
        assert_eq!(c.entries.len(), 1);
        assert!(c.entries.contains_key("one"));
    }

    #[test]
    fn non_finite_and_non_unit_vectors_are_never_read_back() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.bin");
        let mut bytes = cache_header(4);
        bytes.extend(encode_record("ok", &unit(4, 0)));
        bytes.extend(encode_record("nan", &[f32::NAN, 0.0, 0.0, 0.0]));
        bytes.extend(encode_record("huge", &[1e33, 0.0, 0.0, 0.0]));
        std::fs::write(&p, &bytes).unwrap();
        let c = DiskCache::open(&p, 4).unwrap();
        assert_eq!(c.entries.keys().collect::<Vec<_>>(), vec!["ok"]);
        // A file from another format or width is not read as embeddings.
        std::fs::write(&p, b"old format bytes").unwrap();
        assert!(DiskCache::open(&p, 4).unwrap().entries.is_empty());
    }

    #[test]
    fn a_cache_path_that_cannot_be_read_is_an_error_not_garbage() {
        let dir = tempfile::tempdir().unwrap();
        assert!(DiskCache::open(dir.path(), 4).is_err());
    }
}

#[cfg(test)]
mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Whatever bytes a cache file holds, opening it never panics and yields only unit vectors.
        #[test]
        fn any_cache_bytes_open_to_unit_vectors(
            tail in proptest::collection::vec(any::<u8>(), 0..400),
            with_header in any::<bool>(),
        ) {
            let dir = tempfile::tempdir().unwrap();
            let p = dir.path().join("c.bin");
            let mut bytes = if with_header { cache_header(4) } else { Vec::new() };
            bytes.extend(tail);
            std::fs::write(&p, &bytes).unwrap();
            let c = DiskCache::open(&p, 4).unwrap();
            for e in c.entries.values() {
                let norm = e.iter().map(|x| x * x).sum::<f32>().sqrt();
                prop_assert!(e.len() == 4 && (norm - 1.0).abs() <= 1e-3);
            }
        }
    }
}
