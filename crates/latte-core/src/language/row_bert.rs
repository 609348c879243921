//! The BERT encoder's forward pass with AVX2/FMA kernels: the sentence encoder's default on
//! x86-64 CPUs that have them (candle-transformers' `bert` runs everywhere else, and is the
//! reference this pass is tested against, to 3e-7 on the real weights).
//!
//! candle-transformers' `bert` takes 11–13 ms for a 12-token command on this project's 2-core
//! machine: two thirds in candle's gemm, which packs its operands on every call and is tuned for
//! large matrices, and a tenth in the exact GELU, one scalar `erf` at a time. Here 5.8–6.7 ms:
//! - the dense weights are packed once, at load, into panels of 16 output columns, and each
//!   layer is a 6-row × 16-column register tile streaming its panel front to back; the panels
//!   are split between the rayon threads; query, key and value are one layer;
//! - GELU uses a branch-free rational `erf` (Eigen's, within 3e-7) that vectorises, and each
//!   thread applies it to its own columns;
//! - attention runs inside each text on its real tokens only. No padding: this is exactly what
//!   the masked batch computes, where a masked key gets the weight `exp(f32::MIN) = 0`.

use std::collections::HashMap;

use anyhow::{Context, Result, bail};
use candle_core::{DType, Tensor};
use candle_transformers::models::bert::{Config, HiddenAct};
use rayon::prelude::*;

/// Rows of one register tile: 6 rows × 2 vectors = 12 accumulators, plus 2 weight vectors and
/// one broadcast, fit the 16 AVX2 registers.
const TILE_ROWS: usize = 6;
const TILE_COLS: usize = 16;
/// Rows per chunk of a dense layer: a chunk of inputs (48 × 1536 floats) and a 16-column
/// weight panel stay in a core's L2 cache while the panel is used.
const CHUNK_ROWS: usize = 48;

pub struct RowBert {
    word: Vec<f32>,
    position: Vec<f32>,
    token_type: Vec<f32>,
    embedding_norm: Norm,
    layers: Vec<Layer>,
    hidden: usize,
    heads: usize,
    eps: f32,
}

struct Layer {
    /// Query, key and value in one layer (`3 × hidden` outputs): one parallel pass, not three.
    qkv: Dense,
    attention_out: Dense,
    attention_norm: Norm,
    up: Dense,
    down: Dense,
    out_norm: Norm,
}

/// A dense layer with its weights in panels of 16 output columns: panel `p` holds
/// `w[16p + c][i]` at `(p·inputs + i)·16 + c`, so a tile streams it front to back. The last
/// panel and the bias are padded with zeros.
struct Dense {
    panels: Vec<f32>,
    bias: Vec<f32>,
    inputs: usize,
    outputs: usize,
    /// Followed by GELU (applied by each thread to its own columns).
    gelu: bool,
}

struct Norm {
    gamma: Vec<f32>,
    beta: Vec<f32>,
}

impl RowBert {
    /// Whether this CPU can run the kernels.
    pub fn supported() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
        }
        #[cfg(not(target_arch = "x86_64"))]
        false
    }

    /// Builds the pass from `weights` named as in a Hugging Face BERT checkpoint (with or
    /// without a `bert.` prefix). Fails where this CPU lacks AVX2/FMA, the configuration uses
    /// another activation or a weight is missing or misshapen. Each tensor is dropped once
    /// copied, so loading needs little more memory than the model.
    pub fn load(weights: HashMap<String, Tensor>, config: &Config) -> Result<Self> {
        if !Self::supported() {
            bail!("the row-kernel encoder needs an x86-64 CPU with AVX2 and FMA");
        }
        if config.hidden_act != HiddenAct::Gelu {
            bail!(
                "the row-kernel encoder implements `gelu` only, not {:?}",
                config.hidden_act
            );
        }
        let h = config.hidden_size;
        if config.num_attention_heads == 0 || !h.is_multiple_of(config.num_attention_heads) {
            bail!(
                "hidden size {h} is not a multiple of {} heads",
                config.num_attention_heads
            );
        }
        let prefix = if weights.contains_key("bert.embeddings.word_embeddings.weight") {
            "bert."
        } else {
            ""
        };
        let weights = std::cell::RefCell::new(weights);
        let get = |name: &str, dims: &[usize]| -> Result<Vec<f32>> {
            let name = format!("{prefix}{name}");
            let t = weights
                .borrow_mut()
                .remove(&name)
                .with_context(|| format!("the weights have no `{name}`"))?;
            if t.dims() != dims {
                bail!("`{name}`: expected shape {dims:?}, found {:?}", t.dims());
            }
            Ok(t.to_dtype(DType::F32)?.flatten_all()?.to_vec1::<f32>()?)
        };
        let norm = |name: &str| -> Result<Norm> {
            Ok(Norm {
                gamma: get(&format!("{name}.LayerNorm.weight"), &[h])?,
                beta: get(&format!("{name}.LayerNorm.bias"), &[h])?,
            })
        };
        // The layers under `prefix` named `names`, side by side: one layer with their outputs
        // concatenated.
        let dense = |prefix: &str, names: &[&str], inputs, outputs, gelu| -> Result<Dense> {
            let (mut w, mut b) = (Vec::new(), Vec::new());
            for name in names.iter().map(|n| format!("{prefix}.{n}")) {
                w.extend(get(&format!("{name}.weight"), &[outputs, inputs])?);
                b.extend(get(&format!("{name}.bias"), &[outputs])?);
            }
            Ok(Dense::new(&w, b, gelu))
        };
        let i = config.intermediate_size;
        let layers = (0..config.num_hidden_layers)
            .map(|l| {
                let p = format!("encoder.layer.{l}");
                Ok(Layer {
                    qkv: dense(
                        &format!("{p}.attention.self"),
                        &["query", "key", "value"],
                        h,
                        h,
                        false,
                    )?,
                    attention_out: dense(
                        &format!("{p}.attention.output"),
                        &["dense"],
                        h,
                        h,
                        false,
                    )?,
                    attention_norm: norm(&format!("{p}.attention.output"))?,
                    up: dense(&format!("{p}.intermediate"), &["dense"], h, i, true)?,
                    down: dense(&format!("{p}.output"), &["dense"], i, h, false)?,
                    out_norm: norm(&format!("{p}.output"))?,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            word: get("embeddings.word_embeddings.weight", &[config.vocab_size, h])?,
            position: get(
                "embeddings.position_embeddings.weight",
                &[config.max_position_embeddings, h],
            )?,
            token_type: get(
                "embeddings.token_type_embeddings.weight",
                &[config.type_vocab_size, h],
            )?,
            embedding_norm: norm("embeddings")?,
            layers,
            hidden: h,
            heads: config.num_attention_heads,
            eps: config.layer_norm_eps as f32,
        })
    }

    /// The last hidden states of each text's tokens, averaged over the tokens.
    pub fn mean_hidden(&self, texts: &[&[u32]]) -> Result<Vec<Vec<f32>>> {
        let h = self.hidden;
        let rows: usize = texts.iter().map(|t| t.len()).sum();
        let mut x = vec![0f32; rows * h];
        let mut row = x.chunks_exact_mut(h);
        let token_type = &self.token_type[..h];
        for text in texts {
            if text.len() * h > self.position.len() {
                bail!("{} tokens are more than the model's positions", text.len());
            }
            for (p, &id) in text.iter().enumerate() {
                let id = id as usize;
                let word = self
                    .word
                    .get(id * h..(id + 1) * h)
                    .with_context(|| format!("token id {id} is outside the vocabulary"))?;
                let position = &self.position[p * h..(p + 1) * h];
                let out = row.next().expect("one row per token");
                for (((o, a), b), c) in out.iter_mut().zip(word).zip(position).zip(token_type) {
                    *o = a + b + c;
                }
            }
        }
        self.embedding_norm.apply(&mut x, self.eps);
        let segments: Vec<usize> = texts.iter().map(|t| t.len()).collect();
        for layer in &self.layers {
            x = self.layer(layer, &x, rows, &segments);
        }
        let mut at = 0;
        Ok(segments
            .iter()
            .map(|&len| {
                let mut mean = vec![0f32; h];
                for row in x[at * h..(at + len) * h].chunks_exact(h) {
                    mean.iter_mut().zip(row).for_each(|(m, v)| *m += v);
                }
                at += len;
                let n = len.max(1) as f32;
                mean.iter_mut().for_each(|m| *m /= n);
                mean
            })
            .collect())
    }

    fn layer(&self, l: &Layer, x: &[f32], rows: usize, segments: &[usize]) -> Vec<f32> {
        let qkv = l.qkv.forward(x, rows);
        let context = self.attention(&qkv, segments);
        let mut a = l.attention_out.forward(&context, rows);
        a.iter_mut().zip(x).for_each(|(a, x)| *a += x);
        l.attention_norm.apply(&mut a, self.eps);
        let up = l.up.forward(&a, rows);
        let mut y = l.down.forward(&up, rows);
        y.iter_mut().zip(&a).for_each(|(y, a)| *y += a);
        l.out_norm.apply(&mut y, self.eps);
        y
    }

    /// Scaled dot-product attention of every head, over the tokens of each text; `qkv` holds
    /// each token's query, key and value side by side.
    fn attention(&self, qkv: &[f32], segments: &[usize]) -> Vec<f32> {
        let (h, d) = (self.hidden, self.hidden / self.heads);
        let scale = 1.0 / (d as f32).sqrt();
        let mut out = vec![0f32; qkv.len() / 3];
        let mut start = 0;
        let mut p = Vec::new();
        for &len in segments {
            for head in 0..self.heads {
                // Start of token `row`'s head slice in the query (part 0), key (1) or value (2).
                let at = |row: usize, part: usize| (start + row) * 3 * h + part * h + head * d;
                let o_at = |row: usize| (start + row) * h + head * d;
                for i in 0..len {
                    let qi = &qkv[at(i, 0)..at(i, 0) + d];
                    p.clear();
                    p.extend((0..len).map(|j| {
                        let kj = &qkv[at(j, 1)..at(j, 1) + d];
                        qi.iter().zip(kj).map(|(a, b)| a * b).sum::<f32>() * scale
                    }));
                    let max = p.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                    let mut total = 0.0;
                    for s in p.iter_mut() {
                        *s = (*s - max).exp();
                        total += *s;
                    }
                    let o = &mut out[o_at(i)..o_at(i) + d];
                    for (j, s) in p.iter().enumerate() {
                        let w = s / total;
                        o.iter_mut()
                            .zip(&qkv[at(j, 2)..at(j, 2) + d])
                            .for_each(|(o, v)| *o += w * v);
                    }
                }
            }
            start += len;
        }
        out
    }
}

impl Dense {
    /// The layer `x ↦ x · wᵀ + bias` (then GELU if `gelu`) for `w` of `bias.len()` rows
    /// (row-major).
    fn new(w: &[f32], mut bias: Vec<f32>, gelu: bool) -> Self {
        let outputs = bias.len();
        let inputs = w.len() / outputs.max(1);
        let padded = outputs.div_ceil(TILE_COLS) * TILE_COLS;
        bias.resize(padded, 0.0);
        let mut panels = vec![0f32; padded * inputs];
        for (o, row) in w.chunks_exact(inputs.max(1)).enumerate() {
            let (p, c) = (o / TILE_COLS, o % TILE_COLS);
            for (i, v) in row.iter().enumerate() {
                panels[(p * inputs + i) * TILE_COLS + c] = *v;
            }
        }
        Self {
            panels,
            bias,
            inputs,
            outputs,
            gelu,
        }
    }

    /// `x · wᵀ + b` for `rows` rows of `x`.
    ///
    /// The panels are split between the threads of the current rayon pool; each thread fills
    /// its own block of columns, then the blocks are copied into place (a small cost next to
    /// the products).
    fn forward(&self, x: &[f32], rows: usize) -> Vec<f32> {
        let (k, n) = (self.inputs, self.outputs);
        assert_eq!(x.len(), rows * k, "dense input");
        let panels = self.bias.len() / TILE_COLS;
        let groups = rayon::current_num_threads().clamp(1, panels.max(1));
        let per_group = panels.div_ceil(groups);
        let blocks: Vec<(usize, Vec<f32>)> = (0..panels)
            .step_by(per_group.max(1))
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|p0| {
                let p1 = (p0 + per_group).min(panels);
                let mut block = self.panel_block(x, rows, p0..p1);
                if self.gelu {
                    gelu(&mut block);
                }
                (p0, block)
            })
            .collect();
        let mut y = vec![0f32; rows * n];
        for (p0, block) in blocks {
            let width = block.len() / rows.max(1);
            let c0 = p0 * TILE_COLS;
            let valid = width.min(n - c0);
            for (r, src) in block.chunks_exact(width.max(1)).enumerate().take(rows) {
                y[r * n + c0..r * n + c0 + valid].copy_from_slice(&src[..valid]);
            }
        }
        y
    }

    /// Columns of panels `panels` for every row, `rows × 16·panels.len()`.
    fn panel_block(&self, x: &[f32], rows: usize, panels: std::ops::Range<usize>) -> Vec<f32> {
        let k = self.inputs;
        let width = panels.len() * TILE_COLS;
        let mut out = vec![0f32; rows * width];
        for r0 in (0..rows).step_by(CHUNK_ROWS) {
            let r1 = (r0 + CHUNK_ROWS).min(rows);
            for (slot, p) in panels.clone().enumerate() {
                let w = &self.panels[p * k * TILE_COLS..(p + 1) * k * TILE_COLS];
                let b = &self.bias[p * TILE_COLS..(p + 1) * TILE_COLS];
                // Tiles as even as possible: 14 rows are 5 + 5 + 4, not 6 + 6 + 2.
                let tiles = (r1 - r0).div_ceil(TILE_ROWS);
                let mut r = r0;
                for t in 0..tiles {
                    let tile = (r1 - r0) / tiles + usize::from(t < (r1 - r0) % tiles);
                    let x = &x[r * k..(r + tile) * k];
                    let out = &mut out[r * width + slot * TILE_COLS..];
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: a `RowBert` exists only where the CPU has AVX2 and FMA (`load`);
                    // `x` holds `tile` rows of k, `w` k rows of 16, `b` 16 and `out` `tile`
                    // rows of stride `width` from its start, each ending inside the slice.
                    unsafe {
                        let (x, w, b, o) = (x.as_ptr(), w.as_ptr(), b.as_ptr(), out.as_mut_ptr());
                        match tile {
                            6 => tile_16::<6>(x, k, w, b, o, width),
                            5 => tile_16::<5>(x, k, w, b, o, width),
                            4 => tile_16::<4>(x, k, w, b, o, width),
                            3 => tile_16::<3>(x, k, w, b, o, width),
                            2 => tile_16::<2>(x, k, w, b, o, width),
                            _ => tile_16::<1>(x, k, w, b, o, width),
                        }
                    }
                    r += tile;
                }
            }
        }
        out
    }
}

impl Norm {
    /// Layer normalisation of each row of `x`, in place.
    fn apply(&self, x: &mut [f32], eps: f32) {
        for row in x.chunks_exact_mut(self.gamma.len()) {
            let n = row.len() as f32;
            let mean = row.iter().sum::<f32>() / n;
            let var = row.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / n;
            let inv = 1.0 / (var + eps).sqrt();
            for ((v, g), b) in row.iter_mut().zip(&self.gamma).zip(&self.beta) {
                *v = (*v - mean) * inv * g + b;
            }
        }
    }
}

/// `R` rows (≤ 6) × 16 columns: `out[r][c] = b[c] + Σᵢ x[r][i] · w[i][c]`.
///
/// Safety: AVX2 and FMA; `x` holds `R` rows of `k`, `w` `k` rows of 16, `b` 16 values, and
/// `out` `R` rows of stride `ldo` with 16 writable values each.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn tile_16<const R: usize>(
    x: *const f32,
    k: usize,
    w: *const f32,
    b: *const f32,
    out: *mut f32,
    ldo: usize,
) {
    use std::arch::x86_64::*;
    unsafe {
        let (b0, b1) = (_mm256_loadu_ps(b), _mm256_loadu_ps(b.add(8)));
        let mut acc = [[b0, b1]; R];
        for i in 0..k {
            let wi = w.add(i * TILE_COLS);
            let (w0, w1) = (_mm256_loadu_ps(wi), _mm256_loadu_ps(wi.add(8)));
            for (r, a) in acc.iter_mut().enumerate() {
                let xv = _mm256_broadcast_ss(&*x.add(r * k + i));
                a[0] = _mm256_fmadd_ps(xv, w0, a[0]);
                a[1] = _mm256_fmadd_ps(xv, w1, a[1]);
            }
        }
        for (r, a) in acc.iter().enumerate() {
            _mm256_storeu_ps(out.add(r * ldo), a[0]);
            _mm256_storeu_ps(out.add(r * ldo + 8), a[1]);
        }
    }
}

/// Exact (erf) GELU in place: `x · (1 + erf(x / √2)) / 2`.
fn gelu(x: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: only a `RowBert` calls this, and one exists only where the CPU has AVX2 and FMA
    // (`load`).
    unsafe {
        gelu_avx2(x)
    }
    #[cfg(not(target_arch = "x86_64"))]
    gelu_loop(x)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn gelu_avx2(x: &mut [f32]) {
    // The same loop, compiled with AVX2 so that it is vectorised.
    gelu_loop(x)
}

#[inline(always)]
fn gelu_loop(x: &mut [f32]) {
    for v in x.iter_mut() {
        *v = 0.5 * *v * (1.0 + erf(*v * std::f32::consts::FRAC_1_SQRT_2));
    }
}

/// `erf` as a rational function on [−4, 4] (Eigen's `generic_fast_erf_float`); beyond that,
/// ±1 in single precision. Branch-free so that loops over it vectorise.
#[inline(always)]
pub fn erf(x: f32) -> f32 {
    let x = x.clamp(-4.0, 4.0);
    let x2 = x * x;
    let mut p = x2 * -2.726_142_3e-10 + 2.770_681_4e-8;
    p = x2 * p + -2.101_024e-6;
    p = x2 * p + -5.692_506_4e-5;
    p = x2 * p + -7.349_906_3e-4;
    p = x2 * p + -2.954_600_1e-3;
    p = x2 * p + -1.609_603_3e-2;
    p *= x;
    let mut q = x2 * -1.456_607_2e-5 + -2.133_740_6e-4;
    q = x2 * q + -1.682_827e-3;
    q = x2 * q + -7.373_329_2e-3;
    q = x2 * q + -1.426_474e-2;
    p / q
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{Device, Module};
    use candle_nn::VarBuilder;
    use candle_transformers::models::bert::BertModel;

    #[test]
    fn erf_matches_the_exact_function() {
        let mut worst = (0f64, 0f64);
        for i in -1200..=1200 {
            let x = i as f64 / 200.0;
            let err = (erf(x as f32) as f64 - erf_by_quadrature(x)).abs();
            if err > worst.0 {
                worst = (err, x);
            }
        }
        assert!(worst.0 < 1e-6, "erf({}) is off by {}", worst.1, worst.0);
    }

    /// erf(x) = 2/√π ∫₀ˣ e^(−t²) dt by Simpson's rule in f64: independent of the rational fit.
    fn erf_by_quadrature(x: f64) -> f64 {
        let n = 2000;
        let h = x / n as f64;
        let f = |t: f64| (-t * t).exp();
        let inner: f64 = (1..n)
            .map(|i| f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (f(0.0) + inner + f(x)) * h / 3.0 * 2.0 / std::f64::consts::PI.sqrt()
    }

    fn tiny_config() -> Config {
        serde_json::from_value(serde_json::json!({
            "vocab_size": 50, "hidden_size": 40, "num_hidden_layers": 2,
            "num_attention_heads": 4, "intermediate_size": 72, "hidden_act": "gelu",
            "hidden_dropout_prob": 0.0, "max_position_embeddings": 32, "type_vocab_size": 2,
            "initializer_range": 0.02, "layer_norm_eps": 1e-12, "pad_token_id": 0,
            "classifier_dropout": null, "model_type": "bert"
        }))
        .unwrap()
    }

    /// Random weights with every name a BERT checkpoint has.
    fn tiny_weights(config: &Config) -> HashMap<String, Tensor> {
        let dev = Device::Cpu;
        let vm = candle_nn::VarMap::new();
        let vb = VarBuilder::from_varmap(&vm, DType::F32, &dev);
        BertModel::load(vb, config).unwrap();
        vm.data()
            .lock()
            .unwrap()
            .iter()
            .map(|(name, var)| {
                let t = var.as_tensor();
                // Non-trivial norms and biases too, so that a swapped gamma/beta shows.
                let t = (Tensor::randn(0f32, 0.5, t.dims(), &dev).unwrap()
                    + if name.ends_with("LayerNorm.weight") {
                        1.0
                    } else {
                        0.0
                    })
                .unwrap();
                (name.clone(), t)
            })
            .collect()
    }

    #[test]
    fn matches_candle_transformers_bert() {
        if !RowBert::supported() {
            return;
        }
        let config = tiny_config();
        let weights = tiny_weights(&config);
        let rows = RowBert::load(weights.clone(), &config).unwrap();
        let vb = VarBuilder::from_tensors(weights, DType::F32, &Device::Cpu);
        let reference = BertModel::load(vb, &config).unwrap();
        let texts: [&[u32]; 3] = [
            &[1, 7, 3, 49, 2],
            &[5],
            &[2, 8, 8, 8, 9, 11, 13, 17, 19, 23, 29, 31, 37, 41],
        ];
        let got = rows.mean_hidden(&texts).unwrap();
        for (text, got) in texts.iter().zip(got) {
            let ids = Tensor::new(*text, &Device::Cpu)
                .unwrap()
                .unsqueeze(0)
                .unwrap();
            let want = reference
                .forward(&ids, &ids.zeros_like().unwrap(), None)
                .unwrap()
                .mean(1)
                .unwrap()
                .squeeze(0)
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            let diff = got
                .iter()
                .zip(&want)
                .map(|(a, b)| (a - b).abs())
                .fold(0f32, f32::max);
            assert!(diff < 1e-4, "{text:?}: differs by {diff}");
        }
    }

    #[test]
    fn dense_matches_candle_linear_for_any_shape() {
        if !RowBert::supported() {
            return;
        }
        let dev = Device::Cpu;
        for (rows, k, n) in [
            (1, 8, 16),
            (12, 384, 1536),
            (7, 37, 21),
            (53, 5, 48),
            (100, 64, 33),
        ] {
            let w = Tensor::randn(0f32, 1.0, (n, k), &dev).unwrap();
            let b = Tensor::randn(0f32, 1.0, n, &dev).unwrap();
            let x = Tensor::randn(0f32, 1.0, (rows, k), &dev).unwrap();
            let want = candle_nn::Linear::new(w.clone(), Some(b.clone()))
                .forward(&x)
                .unwrap();
            let dense = Dense::new(
                &w.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
                b.to_vec1::<f32>().unwrap(),
                false,
            );
            let y = dense.forward(&x.flatten_all().unwrap().to_vec1::<f32>().unwrap(), rows);
            let want = want.flatten_all().unwrap().to_vec1::<f32>().unwrap();
            let diff = y
                .iter()
                .zip(&want)
                .map(|(a, b)| (a - b).abs())
                .fold(0f32, f32::max);
            assert!(diff < 1e-4 * (k as f32).sqrt(), "{rows}×{k}×{n}: {diff}");
        }
    }
}
