//! The LATTE network (paper §III-B): a geometry encoder over object and waypoint tokens, a memory of
//! encoder outputs plus feature tokens (language, locality, grounding, object poses), and a
//! multimodal decoder — autoregressive (the paper) or parallel (one pass, residual output).

use candle_core::{D, DType, Device, Module, Result, Tensor};
use candle_nn::{LayerNorm, Linear, VarBuilder, layer_norm, linear, linear_no_bias};

use super::rows::Proj;

use super::config::{DecoderKind, ModelConfig};

/// Additive attention bias for masked keys.
const NEG: f64 = -1e9;

struct Attention {
    q: Proj,
    k: Proj,
    v: Proj,
    o: Proj,
    heads: usize,
    head_dim: usize,
    scale: f64,
}

impl Attention {
    fn new(vb: VarBuilder, cfg: &ModelConfig) -> Result<Self> {
        let d = cfg.d_model;
        let head_dim = d / cfg.heads;
        Ok(Self {
            q: Proj::new(linear(d, d, vb.pp("q"))?),
            k: Proj::new(linear(d, d, vb.pp("k"))?),
            v: Proj::new(linear(d, d, vb.pp("v"))?),
            o: Proj::new(linear(d, d, vb.pp("o"))?),
            heads: cfg.heads,
            head_dim,
            // The reference used unscaled logits (Keras `use_scale=False`).
            scale: if cfg.fixes.scaled_attention {
                1.0 / (head_dim as f64).sqrt()
            } else {
                1.0
            },
        })
    }

    fn split(&self, x: &Tensor) -> Result<Tensor> {
        let (b, t, _) = x.dims3()?;
        x.reshape((b, t, self.heads, self.head_dim))?
            .transpose(1, 2)?
            .contiguous()
    }

    /// Keys and values of `mem`, split into heads: (B, H, T, hd) each.
    fn keys_values(&self, mem: &Tensor) -> Result<(Tensor, Tensor)> {
        Ok((
            self.split(&self.k.forward(mem)?)?,
            self.split(&self.v.forward(mem)?)?,
        ))
    }

    fn attend(&self, x: &Tensor, k: &Tensor, v: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        let (b, t, d) = x.dims3()?;
        let q = self.split(&self.q.forward(x)?)?;
        let mut logits = (q.matmul(&k.t()?)? * self.scale)?;
        if let Some(bias) = bias {
            logits = logits.broadcast_add(bias)?;
        }
        let att = candle_nn::ops::softmax_last_dim(&logits)?;
        let out = att.matmul(v)?.transpose(1, 2)?.reshape((b, t, d))?;
        self.o.forward(&out)
    }

    fn forward(&self, x: &Tensor, mem: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        let (k, v) = self.keys_values(mem)?;
        self.attend(x, &k, &v, bias)
    }
}

struct FeedForward {
    up: Proj,
    down: Proj,
}

impl FeedForward {
    fn new(vb: VarBuilder, cfg: &ModelConfig) -> Result<Self> {
        Ok(Self {
            up: Proj::new(linear(cfg.d_model, cfg.dff, vb.pp("up"))?),
            down: Proj::new(linear(cfg.dff, cfg.d_model, vb.pp("down"))?),
        })
    }

    fn forward(&self, x: &Tensor) -> Result<Tensor> {
        self.down.forward(&self.up.forward(x)?.relu()?)
    }
}

struct EncoderLayer {
    att: Attention,
    ffn: FeedForward,
    ln1: LayerNorm,
    ln2: LayerNorm,
    pre_norm: bool,
}

impl EncoderLayer {
    fn new(vb: VarBuilder, cfg: &ModelConfig) -> Result<Self> {
        Ok(Self {
            att: Attention::new(vb.pp("att"), cfg)?,
            ffn: FeedForward::new(vb.pp("ffn"), cfg)?,
            ln1: layer_norm(cfg.d_model, 1e-6, vb.pp("ln1"))?,
            ln2: layer_norm(cfg.d_model, 1e-6, vb.pp("ln2"))?,
            pre_norm: cfg.pre_norm,
        })
    }

    fn forward(&self, x: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        if self.pre_norm {
            let h = self.ln1.forward(x)?;
            let x = (x + self.att.forward(&h, &h, bias)?)?;
            &x + self.ffn.forward(&self.ln2.forward(&x)?)?
        } else {
            let x = self.ln1.forward(&(x + self.att.forward(x, x, bias)?)?)?;
            self.ln2.forward(&(&x + self.ffn.forward(&x)?)?)
        }
    }
}

/// Cached keys and values of one decoder layer during autoregressive generation.
struct LayerCache {
    self_kv: Option<(Tensor, Tensor)>,
    cross_kv: (Tensor, Tensor),
}

struct DecoderLayer {
    self_att: Attention,
    cross_att: Attention,
    ffn: FeedForward,
    ln_self: LayerNorm,
    /// `None` when the reference's shared LayerNorm is kept (self- and cross-attention use one).
    ln_cross: Option<LayerNorm>,
    ln_ffn: LayerNorm,
    pre_norm: bool,
}

impl DecoderLayer {
    fn new(vb: VarBuilder, cfg: &ModelConfig) -> Result<Self> {
        Ok(Self {
            self_att: Attention::new(vb.pp("self_att"), cfg)?,
            cross_att: Attention::new(vb.pp("cross_att"), cfg)?,
            ffn: FeedForward::new(vb.pp("ffn"), cfg)?,
            ln_self: layer_norm(cfg.d_model, 1e-6, vb.pp("ln_self"))?,
            ln_cross: if cfg.fixes.separate_layernorms {
                Some(layer_norm(cfg.d_model, 1e-6, vb.pp("ln_cross"))?)
            } else {
                None
            },
            ln_ffn: layer_norm(cfg.d_model, 1e-6, vb.pp("ln_ffn"))?,
            pre_norm: cfg.pre_norm,
        })
    }

    fn ln_cross(&self) -> &LayerNorm {
        self.ln_cross.as_ref().unwrap_or(&self.ln_self)
    }

    /// `self_kv`: keys/values for self-attention (the queries' own for a full pass, or the
    /// cache extended by the new step).
    fn forward_with(
        &self,
        x: &Tensor,
        self_kv: (&Tensor, &Tensor),
        self_bias: Option<&Tensor>,
        cross_kv: (&Tensor, &Tensor),
        mem_bias: Option<&Tensor>,
    ) -> Result<Tensor> {
        if self.pre_norm {
            let h = self.ln_self.forward(x)?;
            let x = (x + self.self_att.attend(&h, self_kv.0, self_kv.1, self_bias)?)?;
            let h = self.ln_cross().forward(&x)?;
            let x = (&x
                + self
                    .cross_att
                    .attend(&h, cross_kv.0, cross_kv.1, mem_bias)?)?;
            &x + self.ffn.forward(&self.ln_ffn.forward(&x)?)?
        } else {
            let x = self
                .ln_self
                .forward(&(x + self.self_att.attend(x, self_kv.0, self_kv.1, self_bias)?)?)?;
            let x = self.ln_cross().forward(
                &(&x + self
                    .cross_att
                    .attend(&x, cross_kv.0, cross_kv.1, mem_bias)?)?,
            )?;
            self.ln_ffn.forward(&(&x + self.ffn.forward(&x)?)?)
        }
    }

    /// What self-attention takes its keys and values from: post-norm attends over the raw
    /// queries, pre-norm over the normed ones.
    fn self_source(&self, x: &Tensor) -> Result<Tensor> {
        if self.pre_norm {
            self.ln_self.forward(x)
        } else {
            Ok(x.clone())
        }
    }

    fn forward(
        &self,
        x: &Tensor,
        self_bias: Option<&Tensor>,
        mem: &Tensor,
        mem_bias: Option<&Tensor>,
    ) -> Result<Tensor> {
        let (sk, sv) = self.self_att.keys_values(&self.self_source(x)?)?;
        let (ck, cv) = self.cross_att.keys_values(mem)?;
        self.forward_with(x, (&sk, &sv), self_bias, (&ck, &cv), mem_bias)
    }

    /// One autoregressive step for the newest token `x` (B, 1, d), extending the cache.
    fn step(
        &self,
        x: &Tensor,
        cache: &mut LayerCache,
        mem_bias: Option<&Tensor>,
    ) -> Result<Tensor> {
        let (k, v) = self.self_att.keys_values(&self.self_source(x)?)?;
        let (k, v) = match cache.self_kv.take() {
            Some((ck, cv)) => (Tensor::cat(&[&ck, &k], 2)?, Tensor::cat(&[&cv, &v], 2)?),
            None => (k, v),
        };
        let out = self.forward_with(
            x,
            (&k, &v),
            None,
            (&cache.cross_kv.0, &cache.cross_kv.1),
            mem_bias,
        )?;
        cache.self_kv = Some((k, v));
        Ok(out)
    }
}

/// Model inputs for a batch, already in the model frame.
pub struct Batch {
    /// (B, M, 4): object centres (x, y, z, 0).
    pub objects: Tensor,
    /// (B, M): 1 for a real object, 0 for a padded slot.
    pub object_mask: Tensor,
    /// (B, N, 4): the original waypoints.
    pub waypoints: Tensor,
    /// (B, F): [sentence embedding, locality, grounding (M), object positions (3M)].
    pub features: Tensor,
    /// (B, N, Q): per-waypoint geometry relative to the referred object (parallel decoder).
    pub query_features: Tensor,
}

pub struct Latte {
    cfg: ModelConfig,
    geo_lift: Linear,
    enc_pos: Tensor,
    encoder: Vec<EncoderLayer>,
    feature_tokens: Vec<Linear>,
    target_lift: Proj,
    query_lift: Option<Linear>,
    dec_pos: Tensor,
    decoder: Vec<DecoderLayer>,
    /// Final LayerNorm of a pre-norm decoder's residual stream.
    ln_out: Option<LayerNorm>,
    head: Vec<Proj>,
    out: Proj,
    /// Sentence embedding → hidden → one logit per `intent::Effect` (config.intent_head).
    intent: Option<(Linear, Linear)>,
    device: Device,
}

impl Latte {
    pub fn new(vb: VarBuilder, cfg: &ModelConfig) -> Result<Self> {
        let d = cfg.d_model;
        let pos_init = candle_nn::Init::Uniform {
            lo: -0.05,
            up: 0.05,
        };
        let enc_pos = vb.get_with_hints((cfg.position_table, d), "enc_pos", pos_init)?;
        let dec_pos = vb.get_with_hints((cfg.position_table, d), "dec_pos", pos_init)?;
        let mut head = Vec::new();
        let mut width = if cfg.concat_features {
            d + cfg.feature_dim()
        } else {
            d
        };
        for i in 0..cfg.head_layers {
            head.push(Proj::new(linear(
                width,
                cfg.head_hidden,
                vb.pp(format!("head{i}")),
            )?));
            width = cfg.head_hidden;
        }
        Ok(Self {
            geo_lift: linear_no_bias(4, d, vb.pp("geo_lift"))?,
            enc_pos,
            encoder: (0..cfg.enc_layers)
                .map(|i| EncoderLayer::new(vb.pp(format!("enc{i}")), cfg))
                .collect::<Result<_>>()?,
            feature_tokens: (0..cfg.feature_tokens)
                .map(|i| linear_no_bias(cfg.feature_dim(), d, vb.pp(format!("feature{i}"))))
                .collect::<Result<_>>()?,
            target_lift: Proj::new(linear_no_bias(4, d, vb.pp("target_lift"))?),
            query_lift: match cfg.decoder {
                DecoderKind::Parallel => Some(linear(cfg.query_dim(), d, vb.pp("query_lift"))?),
                DecoderKind::Autoregressive => None,
            },
            dec_pos,
            decoder: (0..cfg.dec_layers)
                .map(|i| DecoderLayer::new(vb.pp(format!("dec{i}")), cfg))
                .collect::<Result<_>>()?,
            ln_out: if cfg.pre_norm {
                Some(layer_norm(d, 1e-6, vb.pp("ln_out"))?)
            } else {
                None
            },
            head,
            // Zero-initialised output: an untrained parallel model starts as the naive copy.
            out: Proj::new(Linear::new(
                vb.pp("out")
                    .get_with_hints((4, width), "weight", candle_nn::Init::Const(0.0))?,
                Some(
                    vb.pp("out")
                        .get_with_hints(4, "bias", candle_nn::Init::Const(0.0))?,
                ),
            )),
            intent: if cfg.intent_head {
                Some((
                    linear(cfg.text_dim, cfg.head_hidden, vb.pp("intent0"))?,
                    linear(
                        cfg.head_hidden,
                        crate::intent::Effect::ALL.len(),
                        vb.pp("intent1"),
                    )?,
                ))
            } else {
                None
            },
            cfg: cfg.clone(),
            device: vb.device().clone(),
        })
    }

    /// The feature vector the network is conditioned on: the batch's, followed by the intent
    /// head's probabilities when the model has one (the trajectory network then learns from the
    /// head's reading of the command as well as from the embedding).
    fn features(&self, batch: &Batch) -> Result<Tensor> {
        match self.intent_logits(batch)? {
            Some(logits) => Tensor::cat(
                &[&batch.features, &candle_nn::ops::softmax_last_dim(&logits)?],
                1,
            ),
            None => Ok(batch.features.clone()),
        }
    }

    /// The intent head's logits (B, 12) over `intent::Effect::ALL`, when the model has one.
    pub fn intent_logits(&self, batch: &Batch) -> Result<Option<Tensor>> {
        let Some((hidden, out)) = &self.intent else {
            return Ok(None);
        };
        let text = batch.features.narrow(1, 0, self.cfg.text_dim)?;
        Ok(Some(out.forward(&hidden.forward(&text)?.gelu()?)?))
    }

    pub fn config(&self) -> &ModelConfig {
        &self.cfg
    }

    /// Encoder over [objects, waypoints] → memory [encoded tokens, feature tokens] and the
    /// memory's key bias (padded objects invisible when the fix is on).
    fn memory(&self, batch: &Batch, features: &Tensor) -> Result<(Tensor, Option<Tensor>)> {
        let (b, m, _) = batch.objects.dims3()?;
        let n = batch.waypoints.dim(1)?;
        let scale = (self.cfg.d_model as f64).sqrt();
        let obj = (self.geo_lift.forward(&batch.objects)? * scale)?;
        let wps = (self.geo_lift.forward(&batch.waypoints)? * scale)?;
        let (obj, wps) = if self.cfg.fixes.unordered_objects {
            // Objects are a set: no positional embedding; waypoints take rows 0..n.
            (
                obj,
                wps.broadcast_add(&self.enc_pos.narrow(0, 0, n)?.unsqueeze(0)?)?,
            )
        } else {
            (
                obj.broadcast_add(&self.enc_pos.narrow(0, 0, m)?.unsqueeze(0)?)?,
                wps.broadcast_add(&self.enc_pos.narrow(0, m, n)?.unsqueeze(0)?)?,
            )
        };
        let mut x = Tensor::cat(&[&obj, &wps], 1)?;
        let key_mask = if self.cfg.fixes.key_padding_mask {
            let ones = Tensor::ones((b, n + self.cfg.feature_tokens), DType::F32, &self.device)?;
            Some(Tensor::cat(&[&batch.object_mask, &ones], 1)?)
        } else {
            None
        };
        // (B, 1, 1, T) additive bias over keys.
        let bias_for = |len: usize| -> Result<Option<Tensor>> {
            match &key_mask {
                Some(mask) => Ok(Some(
                    ((mask.narrow(1, 0, len)? - 1.0)? * -NEG)?
                        .unsqueeze(1)?
                        .unsqueeze(1)?,
                )),
                None => Ok(None),
            }
        };
        let enc_bias = bias_for(m + n)?;
        for layer in &self.encoder {
            x = layer.forward(&x, enc_bias.as_ref())?;
        }
        let tokens: Vec<Tensor> = self
            .feature_tokens
            .iter()
            .map(|f| f.forward(features)?.unsqueeze(1))
            .collect::<Result<_>>()?;
        let mut parts = vec![x];
        parts.extend(tokens);
        let mem = Tensor::cat(&parts, 1)?;
        Ok((mem, bias_for(m + n + self.cfg.feature_tokens)?))
    }

    fn head(&self, x: &Tensor, features: &Tensor) -> Result<Tensor> {
        let mut h = match &self.ln_out {
            Some(ln) => ln.forward(x)?,
            None => x.clone(),
        };
        if self.cfg.concat_features {
            let (b, t, _) = h.dims3()?;
            let f = features
                .unsqueeze(1)?
                .broadcast_as((b, t, self.cfg.feature_dim()))?;
            h = Tensor::cat(&[&h, &f.contiguous()?], 2)?;
        }
        for l in &self.head {
            h = l.forward(&h)?.relu()?;
        }
        self.out.forward(&h)
    }

    fn causal_bias(&self, t: usize) -> Result<Tensor> {
        let v: Vec<f32> = (0..t)
            .flat_map(|i| (0..t).map(move |j| if j > i { NEG as f32 } else { 0.0 }))
            .collect();
        Tensor::from_vec(v, (1, 1, t, t), &self.device)
    }

    fn embed_targets(&self, targets: &Tensor, offset: usize) -> Result<Tensor> {
        let t = targets.dim(1)?;
        let e = (self.target_lift.forward(targets)?.relu()? * (self.cfg.d_model as f64).sqrt())?;
        e.broadcast_add(&self.dec_pos.narrow(0, offset, t)?.unsqueeze(0)?)
    }

    /// Parallel decoder: all waypoints in one pass, as residuals on the originals; waypoint 0
    /// is the original's. Returns (B, N, 4).
    pub fn forward_parallel(&self, batch: &Batch) -> Result<Tensor> {
        let features = self.features(batch)?;
        let (mem, mem_bias) = self.memory(batch, &features)?;
        let n = batch.waypoints.dim(1)?;
        let lift = self
            .query_lift
            .as_ref()
            .expect("parallel decoder has a query lift");
        let mut x = lift
            .forward(&batch.query_features)?
            .broadcast_add(&self.dec_pos.narrow(0, 0, n)?.unsqueeze(0)?)?;
        for layer in &self.decoder {
            x = layer.forward(&x, None, &mem, mem_bias.as_ref())?;
        }
        let residual = self.head(&x, &features)?;
        let keep: Vec<f32> = (0..n).map(|i| if i == 0 { 0.0 } else { 1.0 }).collect();
        let keep = Tensor::from_vec(keep, (1, n, 1), &self.device)?;
        &batch.waypoints + residual.broadcast_mul(&keep)?
    }

    /// Autoregressive decoder with teacher forcing: predicts waypoints 1..N from the given
    /// previous ones `prefix` (B, T, 4) = ground truth 0..T−1. Returns (B, T, 4).
    pub fn forward_teacher(&self, batch: &Batch, prefix: &Tensor) -> Result<Tensor> {
        let features = self.features(batch)?;
        let (mem, mem_bias) = self.memory(batch, &features)?;
        self.decode_full(prefix, &mem, mem_bias.as_ref(), &features)
    }

    fn decode_full(
        &self,
        prefix: &Tensor,
        mem: &Tensor,
        mem_bias: Option<&Tensor>,
        features: &Tensor,
    ) -> Result<Tensor> {
        let t = prefix.dim(1)?;
        let causal = self.causal_bias(t)?;
        let mut x = self.embed_targets(prefix, 0)?;
        for layer in &self.decoder {
            x = layer.forward(&x, Some(&causal), mem, mem_bias)?;
        }
        self.head(&x, features)?.tanh()
    }

    /// Free-running generation: (B, N, 4) including the start waypoint. Autoregressive models
    /// decode step by step with a key/value cache; `use_cache = false` recomputes the whole
    /// prefix each step (the reference's way; kept for testing).
    pub fn generate(&self, batch: &Batch, use_cache: bool) -> Result<Tensor> {
        if self.cfg.decoder == DecoderKind::Parallel {
            return self.forward_parallel(batch);
        }
        let n = batch.waypoints.dim(1)?;
        let features = self.features(batch)?;
        let (mem, mem_bias) = self.memory(batch, &features)?;
        let start = batch.waypoints.narrow(1, 0, 1)?;
        let mut out = vec![start.clone()];
        if !use_cache {
            let mut prefix = start;
            for _ in 1..n {
                let y = self.decode_full(&prefix, &mem, mem_bias.as_ref(), &features)?;
                let last = y.narrow(1, y.dim(1)? - 1, 1)?;
                prefix = Tensor::cat(&[&prefix, &last], 1)?;
            }
            return Ok(prefix);
        }
        let mut caches: Vec<LayerCache> = self
            .decoder
            .iter()
            .map(|l| {
                Ok(LayerCache {
                    self_kv: None,
                    cross_kv: l.cross_att.keys_values(&mem)?,
                })
            })
            .collect::<Result<_>>()?;
        let mut last = start;
        for step in 0..n - 1 {
            let mut x = self.embed_targets(&last, step)?;
            for (layer, cache) in self.decoder.iter().zip(caches.iter_mut()) {
                x = layer.step(&x, cache, mem_bias.as_ref())?;
            }
            last = self.head(&x, &features)?.tanh()?;
            out.push(last.clone());
        }
        Tensor::cat(&out, 1)
    }
}

/// Huber loss averaged over all elements.
pub fn huber(pred: &Tensor, target: &Tensor, delta: f64) -> Result<Tensor> {
    let abs = (pred - target)?.abs()?;
    let quad = abs.clamp(0.0, delta)?;
    let lin = (&abs - &quad)?;
    ((quad.sqr()? * 0.5)? + (lin * delta)?)?.mean_all()
}

/// Mean squared error over all elements.
pub fn mse(pred: &Tensor, target: &Tensor) -> Result<Tensor> {
    (pred - target)?.sqr()?.mean_all()
}

/// Per-sample last-dim helper used by tests.
pub fn max_abs(t: &Tensor) -> Result<f32> {
    t.abs()?.flatten_all()?.max(D::Minus1)?.to_scalar::<f32>()
}
