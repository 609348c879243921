//! `latte train`: imitation learning on generated data. Huber loss, AdamW, linear warm-up then
//! reduce-on-plateau, a fresh shuffle every epoch, shift/scale augmentation applied to the
//! trajectory and objects alike, periodic checkpoints with resume, and model selection on the
//! free-running validation error.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use candle_core::{DType, Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarBuilder, VarMap};
use indicatif::{ProgressBar, ProgressStyle};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::config::{DecoderKind, ModelConfig};
use super::network::{Latte, huber};
use super::{ModelCard, ModelInput, make_batch, save};
use crate::dataset::Sample;
use crate::language::{Grounder, SentenceEncoder};
use crate::trajectory::Waypoint;

#[derive(Clone, Debug)]
pub struct TrainOptions {
    pub data: PathBuf,
    pub val: PathBuf,
    pub config: ModelConfig,
    pub preset: String,
    pub out: PathBuf,
    pub resume: bool,
    pub batch_size: usize,
    pub lr: f64,
    pub warmup_steps: usize,
    pub huber_delta: f64,
    pub weight_decay: f64,
    /// Stop after this many minutes of training (the best weights so far are kept).
    pub minutes: f64,
    pub max_epochs: usize,
    pub seed: u64,
    pub shift: f64,
    pub scale: f64,
    pub eval_every: usize,
    pub val_samples: usize,
    pub checkpoint_minutes: f64,
    pub log_rrd: Option<PathBuf>,
    pub command_line: String,
}

/// One training pair: inputs and the target trajectory, in the model frame.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub input: ModelInput,
    pub target: Vec<Waypoint>,
}

/// Sentence embeddings (once per unique text and name) and grounding for every sample.
pub fn prepare(samples: &[Sample], grounder: &Grounder, what: &str) -> Result<Vec<Prepared>> {
    let mut texts: Vec<&str> = samples.iter().map(|s| s.text.as_str()).collect();
    texts.extend(
        samples
            .iter()
            .flat_map(|s| s.obj_names.iter().map(|n| n.as_str())),
    );
    texts.sort_unstable();
    texts.dedup();
    let pb = ProgressBar::new(texts.len() as u64);
    pb.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} texts ({eta})").unwrap(),
    );
    pb.set_message(format!("embedding {what}"));
    for chunk in texts.chunks(256) {
        grounder.encoder.encode_batch(chunk)?;
        pb.inc(chunk.len() as u64);
    }
    pb.finish_and_clear();
    samples
        .iter()
        .map(|s| {
            let g = grounder.ground_names(&s.text, &s.obj_names)?;
            Ok(Prepared {
                input: ModelInput {
                    text: grounder.encoder.encode(&s.text)?,
                    locality: s.locality_factor,
                    grounding: g.probs,
                    objects: s.obj_poses.clone(),
                    waypoints: s.input_traj.clone(),
                },
                target: s.output_traj.clone(),
            })
        })
        .collect()
}

/// Random shift (and mild scale about the trajectory's centre) of all positions alike.
fn augment(p: &Prepared, rng: &mut impl Rng, shift: f64, scale: f64) -> Prepared {
    let d: [f64; 3] = std::array::from_fn(|_| {
        if shift > 0.0 {
            rng.random_range(-shift..shift)
        } else {
            0.0
        }
    });
    let k = if scale > 0.0 {
        rng.random_range(1.0 - scale..1.0 + scale)
    } else {
        1.0
    };
    let n = p.input.waypoints.len() as f64;
    let c: [f64; 3] =
        std::array::from_fn(|a| p.input.waypoints.iter().map(|w| w[a]).sum::<f64>() / n);
    let map =
        |x: [f64; 3]| -> [f64; 3] { std::array::from_fn(|a| c[a] + k * (x[a] - c[a]) + d[a]) };
    let map_w = |w: &Waypoint| -> Waypoint {
        let q = map([w[0], w[1], w[2]]);
        [q[0], q[1], q[2], w[3]]
    };
    Prepared {
        input: ModelInput {
            objects: p.input.objects.iter().map(|&o| map(o)).collect(),
            waypoints: p.input.waypoints.iter().map(map_w).collect(),
            ..p.input.clone()
        },
        target: p.target.iter().map(map_w).collect(),
    }
}

fn targets(items: &[&Prepared], device: &Device) -> Result<Tensor> {
    let n = items[0].target.len();
    let v: Vec<f32> = items
        .iter()
        .flat_map(|p| p.target.iter().flat_map(|w| w.map(|x| x as f32)))
        .collect();
    Ok(Tensor::from_vec(v, (items.len(), n, 4), device)?)
}

/// Training loss of one batch.
pub fn batch_loss(net: &Latte, items: &[&Prepared], delta: f64, device: &Device) -> Result<Tensor> {
    let cfg = net.config();
    let inputs: Vec<&ModelInput> = items.iter().map(|p| &p.input).collect();
    let batch = make_batch(&inputs, cfg, device)?;
    let target = targets(items, device)?;
    let n = target.dim(1)?;
    let truth = target.narrow(1, 1, n - 1)?;
    let pred = match cfg.decoder {
        DecoderKind::Parallel => net.forward_parallel(&batch)?.narrow(1, 1, n - 1)?,
        DecoderKind::Autoregressive => net.forward_teacher(&batch, &target.narrow(1, 0, n - 1)?)?,
    };
    Ok(huber(&pred, &truth, delta)?)
}

/// Free-running mean squared error on waypoints 1.. (what model selection uses).
pub fn free_running_mse(net: &Latte, items: &[Prepared], device: &Device) -> Result<f64> {
    let mut sum = 0.0;
    let mut count = 0usize;
    for chunk in items.chunks(128) {
        let refs: Vec<&Prepared> = chunk.iter().collect();
        let inputs: Vec<&ModelInput> = refs.iter().map(|p| &p.input).collect();
        let batch = make_batch(&inputs, net.config(), device)?;
        let pred = net.generate(&batch, true)?;
        let target = targets(&refs, device)?;
        let n = target.dim(1)?;
        let se = (pred.narrow(1, 1, n - 1)? - target.narrow(1, 1, n - 1)?)?
            .sqr()?
            .sum_all()?
            .to_scalar::<f32>()?;
        sum += se as f64;
        count += chunk.len() * (n - 1) * 4;
    }
    Ok(sum / count.max(1) as f64)
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct TrainState {
    pub step: usize,
    pub epoch: usize,
    pub lr: f64,
    pub best_val_mse: Option<f64>,
    pub best_step: usize,
    pub evals_since_best: usize,
    pub wall_seconds: f64,
    pub samples_seen: usize,
}

fn checkpoint_path(out: &Path) -> PathBuf {
    out.with_extension("checkpoint.safetensors")
}

pub fn train(opts: &TrainOptions, encoder: std::sync::Arc<SentenceEncoder>) -> Result<TrainState> {
    let device = Device::Cpu;
    let cfg = &opts.config;
    if cfg.text_dim != encoder.dim() {
        bail!(
            "the preset expects {}-d sentence embeddings but the encoder gives {}",
            cfg.text_dim,
            encoder.dim()
        );
    }
    let train_samples = crate::dataset::read_jsonl(&opts.data)?;
    let val_samples = crate::dataset::read_jsonl(&opts.val)?;
    let grounder = Grounder::new(encoder.clone());
    let train_set = prepare(&train_samples, &grounder, "training set")?;
    let mut val_set = prepare(&val_samples, &grounder, "validation set")?;
    val_set.truncate(opts.val_samples);
    eprintln!(
        "latte: {} training and {} validation samples",
        train_set.len(),
        val_set.len()
    );

    let varmap = VarMap::new();
    let vb = VarBuilder::from_varmap(&varmap, DType::F32, &device);
    let net = Latte::new(vb, cfg)?;
    let params: usize = varmap.all_vars().iter().map(|v| v.elem_count()).sum();
    eprintln!(
        "latte: model {} ({params} parameters, {:?} decoder)",
        opts.preset, cfg.decoder
    );

    let ckpt = checkpoint_path(&opts.out);
    let mut state = TrainState {
        lr: opts.lr,
        ..Default::default()
    };
    if opts.resume {
        let state_file = ckpt.with_extension("json");
        if ckpt.exists() && state_file.exists() {
            let mut vm = varmap.clone();
            vm.load(&ckpt)
                .with_context(|| format!("cannot resume from {}", ckpt.display()))?;
            state = serde_json::from_str(&std::fs::read_to_string(&state_file)?)?;
            eprintln!(
                "latte: resumed at step {} (optimizer moments restart)",
                state.step
            );
        } else {
            eprintln!(
                "latte: nothing to resume at {}; starting fresh",
                ckpt.display()
            );
        }
    }
    let mut opt = AdamW::new(
        varmap.all_vars(),
        ParamsAdamW {
            lr: state.lr,
            weight_decay: opts.weight_decay,
            ..Default::default()
        },
    )?;
    let card = |state: &TrainState| ModelCard {
        config: cfg.clone(),
        sentence_encoder: encoder.model_id().to_string(),
        training: serde_json::json!({
            "preset": opts.preset,
            "decoder": cfg.decoder,
            "parameters": params,
            "train_data": opts.data.display().to_string(),
            "train_samples": train_set.len(),
            "val_data": opts.val.display().to_string(),
            "val_samples": val_set.len(),
            "seed": opts.seed,
            "batch_size": opts.batch_size,
            "lr": opts.lr,
            "huber_delta": opts.huber_delta,
            "augment": {"shift": opts.shift, "scale": opts.scale},
            "steps": state.step,
            "epochs": state.epoch,
            "samples_seen": state.samples_seen,
            "wall_seconds": state.wall_seconds,
            "best_val_mse": state.best_val_mse,
            "best_step": state.best_step,
            "command": opts.command_line,
        }),
    };

    let rec = match &opts.log_rrd {
        Some(p) => Some(rerun::RecordingStreamBuilder::new("latte-train").save(p)?),
        None => None,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed ^ state.epoch as u64);
    let start = Instant::now();
    let base_wall = state.wall_seconds;
    let budget = opts.minutes * 60.0;
    let steps_per_epoch = train_set.len().div_ceil(opts.batch_size);
    let pb = ProgressBar::new((budget.max(1.0)) as u64);
    pb.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {msg} (ETA {eta})")
            .unwrap()
            .progress_chars("=> "),
    );
    let mut last_ckpt = Instant::now();
    let mut running = None::<f64>;
    'epochs: while state.epoch < opts.max_epochs {
        let mut order: Vec<usize> = (0..train_set.len()).collect();
        order.shuffle(&mut rng);
        for chunk in order.chunks(opts.batch_size) {
            if start.elapsed().as_secs_f64() >= budget {
                break 'epochs;
            }
            let items: Vec<Prepared> = chunk
                .iter()
                .map(|&i| augment(&train_set[i], &mut rng, opts.shift, opts.scale))
                .collect();
            let refs: Vec<&Prepared> = items.iter().collect();
            let loss = batch_loss(&net, &refs, opts.huber_delta, &device)?;
            let lr = if state.step < opts.warmup_steps {
                opts.lr * (state.step + 1) as f64 / opts.warmup_steps as f64
            } else {
                state.lr
            };
            opt.set_learning_rate(lr);
            opt.backward_step(&loss)?;
            let l = loss.to_scalar::<f32>()? as f64;
            if !l.is_finite() {
                bail!(
                    "training diverged at step {} (loss {l}); lower --lr",
                    state.step
                );
            }
            running = Some(running.map_or(l, |r| 0.98 * r + 0.02 * l));
            state.step += 1;
            state.samples_seen += chunk.len();
            if let Some(rec) = &rec {
                rec.set_time_sequence("step", state.step as i64);
                rec.log("train/loss", &rerun::Scalars::single(l))?;
            }
            if state.step % opts.eval_every == 0 {
                let val = free_running_mse(&net, &val_set, &device)?;
                if let Some(rec) = &rec {
                    rec.log("val/mse", &rerun::Scalars::single(val))?;
                }
                let improved = state.best_val_mse.is_none_or(|b| val < b * 0.995);
                if improved {
                    state.best_val_mse = Some(val);
                    state.best_step = state.step;
                    state.evals_since_best = 0;
                    state.wall_seconds = base_wall + start.elapsed().as_secs_f64();
                    save(&varmap, &card(&state), &opts.out)?;
                } else {
                    state.evals_since_best += 1;
                    if state.evals_since_best >= 4 && state.step > opts.warmup_steps {
                        state.lr *= 0.5;
                        state.evals_since_best = 0;
                    }
                }
                pb.suspend(|| eprintln!(
                    "step {:6}  epoch {:3}  loss {:.3e}  val mse {:.3e}  best {:.3e}  lr {:.1e}",
                    state.step,
                    state.epoch,
                    running.unwrap_or(0.0),
                    val,
                    state.best_val_mse.unwrap_or(f64::NAN),
                    lr
                ));
            }
            if last_ckpt.elapsed().as_secs_f64() > opts.checkpoint_minutes * 60.0 {
                state.wall_seconds = base_wall + start.elapsed().as_secs_f64();
                varmap.save(checkpoint_path(&opts.out))?;
                std::fs::write(
                    ckpt.with_extension("json"),
                    serde_json::to_string_pretty(&state)?,
                )?;
                last_ckpt = Instant::now();
            }
            pb.set_position(start.elapsed().as_secs_f64() as u64);
            pb.set_message(format!(
                "step {} epoch {}/{} loss {:.3e}",
                state.step,
                state.epoch,
                steps_per_epoch,
                running.unwrap_or(0.0)
            ));
        }
        state.epoch += 1;
    }
    pb.finish_and_clear();
    // A final validation so the last steps count too.
    let val = free_running_mse(&net, &val_set, &device)?;
    state.wall_seconds = base_wall + start.elapsed().as_secs_f64();
    if state.best_val_mse.is_none_or(|b| val < b) {
        state.best_val_mse = Some(val);
        state.best_step = state.step;
        save(&varmap, &card(&state), &opts.out)?;
    } else {
        // The best weights stay; the card records how long training ran (same config).
        std::fs::write(
            super::card_path(&opts.out),
            serde_json::to_string_pretty(&card(&state))?,
        )?;
    }
    eprintln!(
        "latte: {} steps, {} samples in {:.0} s; best free-running val MSE {:.4e} at step {} → {}",
        state.step,
        state.samples_seen,
        state.wall_seconds,
        state.best_val_mse.unwrap_or(f64::NAN),
        state.best_step,
        opts.out.display()
    );
    Ok(state)
}
