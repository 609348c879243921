//! `latte train`: imitation learning on generated data. Huber loss, AdamW, linear warm-up then
//! reduce-on-plateau, a fresh shuffle every epoch, shift/scale augmentation applied to the
//! trajectory and objects alike, periodic checkpoints with resume, and model selection on the
//! free-running validation error.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use candle_core::{DType, Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarBuilder, VarMap};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::config::{DecoderKind, ModelConfig};
use super::network::{Batch, Latte, huber};
use super::{ModelCard, ModelInput, make_batch, save};
use crate::dataset::Sample;
use crate::language::{Grounder, SentenceEncoder};
use crate::trajectory::Waypoint;
use crate::{Progress, Unit};

#[derive(Clone, Debug)]
pub struct TrainOptions {
    pub data: PathBuf,
    pub val: PathBuf,
    pub config: ModelConfig,
    pub preset: String,
    pub out: PathBuf,
    pub resume: bool,
    /// Start from these weights (a latte model with the same configuration) instead of random
    /// ones: fine-tuning, with a fresh optimizer and schedule.
    pub init: Option<PathBuf>,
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
    /// Where the network trains (`--device`).
    pub device: crate::device::DeviceChoice,
    /// Recorded in the model card.
    pub command_line: String,
}

impl TrainOptions {
    /// Every option checked before any work, each error naming the flag and the fix.
    pub fn validate(&self) -> Result<()> {
        super::check_weights_path(&self.out, "--out")?;
        let inputs: Vec<&Path> = [self.data.as_path(), self.val.as_path()]
            .into_iter()
            .chain(self.init.as_deref())
            .collect();
        crate::durable::refuse_overwrite(&self.out, &inputs, "--out")?;
        for (flag, value) in [
            ("--batch-size", self.batch_size),
            ("--eval-every", self.eval_every),
            ("--val-samples", self.val_samples),
            ("--epochs", self.max_epochs),
        ] {
            if value == 0 {
                bail!("{flag} must be at least 1");
            }
        }
        let positive = |flag: &str, v: f64| -> Result<()> {
            if !(v.is_finite() && v > 0.0) {
                bail!("{flag} {v:?} must be a positive number");
            }
            Ok(())
        };
        if let Some(init) = &self.init {
            check_init_card(init, &self.config)?;
        }
        positive("--lr", self.lr)?;
        positive("--huber-delta", self.huber_delta)?;
        positive("--minutes", self.minutes)?;
        positive("--checkpoint-minutes", self.checkpoint_minutes)?;
        if !(self.weight_decay.is_finite() && (0.0..1.0).contains(&self.weight_decay)) {
            bail!("--weight-decay {:?} must be in [0, 1)", self.weight_decay);
        }
        // The model frame is 0.6 wide: larger shifts or scales move data out of it.
        if !(self.shift.is_finite() && (0.0..=0.3).contains(&self.shift)) {
            bail!(
                "--shift {:?} must be in [0, 0.3] (model-frame units)",
                self.shift
            );
        }
        if !(self.scale.is_finite() && (0.0..=0.5).contains(&self.scale)) {
            bail!("--scale {:?} must be in [0, 0.5]", self.scale);
        }
        self.config
            .validate()
            .context("the preset's configuration is not usable")
    }
}

/// One training pair: inputs and the target trajectory, in the model frame.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub input: ModelInput,
    pub target: Vec<Waypoint>,
    /// The object grounding settled on, if any (`Grounding::referred`).
    pub referred: Option<usize>,
    /// What the intent head should read (`intent::effect_of`); `None`: not learned from.
    pub effect: Option<crate::intent::Effect>,
}

/// Sentence embeddings (once per unique text and name) and grounding for every sample.
pub fn prepare(
    samples: &[Sample],
    grounder: &Grounder,
    what: &str,
    progress: &dyn Progress,
) -> Result<Vec<Prepared>> {
    let mut texts: Vec<&str> = samples.iter().map(|s| s.text.as_str()).collect();
    texts.extend(
        samples
            .iter()
            .flat_map(|s| s.obj_names.iter().map(|n| n.as_str())),
    );
    let phrases: Vec<String> = samples
        .iter()
        .flat_map(|s| {
            crate::language::grounding::reference_phrases(&s.text, grounder.thesaurus.as_deref())
        })
        .collect();
    texts.extend(phrases.iter().map(String::as_str));
    texts.sort_unstable();
    texts.dedup();
    progress.begin(
        &format!("embedding {what}"),
        texts.len() as u64,
        Unit::Items,
    );
    let embedded = texts.chunks(256).try_for_each(|chunk| {
        grounder.encoder.encode_batch(chunk)?;
        progress.advance(chunk.len() as u64);
        Ok::<_, anyhow::Error>(())
    });
    progress.end();
    embedded?;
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
                referred: g.referred,
                effect: crate::intent::effect_of(s),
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
        std::array::from_fn(|a| p.input.waypoints.iter().map(|w| w.position[a]).sum::<f64>() / n);
    let map =
        |x: [f64; 3]| -> [f64; 3] { std::array::from_fn(|a| c[a] + k * (x[a] - c[a]) + d[a]) };
    let map_w = |w: &Waypoint| Waypoint::new(map(w.position), w.speed);
    Prepared {
        input: ModelInput {
            objects: p.input.objects.iter().map(|&o| map(o)).collect(),
            waypoints: p.input.waypoints.iter().map(map_w).collect(),
            ..p.input.clone()
        },
        target: p.target.iter().map(map_w).collect(),
        referred: p.referred,
        effect: p.effect,
    }
}

fn targets(items: &[&Prepared], device: &Device) -> Result<Tensor> {
    let n = items[0].target.len();
    let v: Vec<f32> = items
        .iter()
        .flat_map(|p| p.target.iter().flat_map(|w| w.to_array().map(|x| x as f32)))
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
    let loss = huber(&pred, &truth, delta)?;
    match intent_loss(net, &batch, items)? {
        Some(ce) => Ok((loss + (ce * INTENT_LOSS_WEIGHT)?)?),
        None => Ok(loss),
    }
}

/// Weight of the intent head's cross-entropy in the loss. The head reads only the sentence
/// embedding and shares no weights with the trajectory network, so the weight sets its pace
/// under the shared learning rate, not a trade-off.
const INTENT_LOSS_WEIGHT: f64 = 0.05;

/// Cross-entropy of the intent head on the batch's labelled items.
fn intent_loss(net: &Latte, batch: &Batch, items: &[&Prepared]) -> Result<Option<Tensor>> {
    let Some(logits) = net.intent_logits(batch)? else {
        return Ok(None);
    };
    let (rows, labels): (Vec<u32>, Vec<u32>) = items
        .iter()
        .enumerate()
        .filter_map(|(r, p)| p.effect.map(|e| (r as u32, e.index() as u32)))
        .unzip();
    if rows.is_empty() {
        return Ok(None);
    }
    let device = logits.device().clone();
    let n = rows.len();
    let picked = logits.index_select(&Tensor::from_vec(rows, n, &device)?, 0)?;
    let labels = Tensor::from_vec(labels, n, &device)?;
    Ok(Some(candle_nn::loss::cross_entropy(&picked, &labels)?))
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

/// What training tells its caller as it goes: progress bars, logs, curves.
pub trait TrainObserver: Progress {
    /// After every optimiser step; `loss` is this batch's, `smoothed` a running mean.
    fn on_step(&mut self, _state: &TrainState, _loss: f64, _smoothed: f64, _lr: f64) {}
    /// After every validation (the free-running MSE on the validation set).
    fn on_validation(&mut self, _state: &TrainState, _val_mse: f64, _lr: f64) {}
}

impl TrainObserver for () {}

/// The checkpoint manifest beside `--out`: it names the weights file it belongs to and that
/// file's digest, so weights and training state can never disagree. Weights of each checkpoint
/// go to a new file; the manifest is replaced after them, and only then the old weights removed,
/// so a kill at any moment leaves a complete checkpoint.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct CheckpointManifest {
    /// File name of the weights, in the manifest's folder.
    weights: String,
    weights_sha256: String,
    state: TrainState,
}

fn manifest_path(out: &Path) -> PathBuf {
    out.with_extension("checkpoint.json")
}

/// Warm-up, then reduce-on-plateau: the learning rate of the next step.
/// `--init` must be a latte model of the configuration being trained.
fn check_init_card(init: &Path, config: &ModelConfig) -> Result<()> {
    let card_file = super::card_path(init);
    let text = std::fs::read_to_string(&card_file).with_context(|| {
        format!(
            "--init {}: cannot read its model card {} (the JSON beside the weights)",
            init.display(),
            card_file.display()
        )
    })?;
    let card = super::parse_card(&text, &card_file.display().to_string())?;
    if card.config != *config {
        bail!(
            "--init {}: its configuration (in {}) is not the one being trained; give the --preset and --decoder it was trained with",
            init.display(),
            card_file.display()
        );
    }
    Ok(())
}

fn scheduled_lr(opts: &TrainOptions, state: &TrainState) -> f64 {
    if state.step < opts.warmup_steps {
        opts.lr * (state.step + 1) as f64 / opts.warmup_steps as f64
    } else {
        state.lr
    }
}

/// The network, its optimiser and data, and where training stands.
struct Trainer<'a> {
    opts: &'a TrainOptions,
    device: Device,
    varmap: VarMap,
    net: Latte,
    optimizer: AdamW,
    train_set: Vec<Prepared>,
    val_set: Vec<Prepared>,
    sentence_encoder: String,
    parameters: usize,
    state: TrainState,
    smoothed_loss: Option<f64>,
}

impl<'a> Trainer<'a> {
    fn new(
        opts: &'a TrainOptions,
        encoder: std::sync::Arc<SentenceEncoder>,
        observer: &mut dyn TrainObserver,
    ) -> Result<Self> {
        opts.validate()?;
        let device = opts.device.open()?;
        let cfg = &opts.config;
        if cfg.text_dim != encoder.dim() {
            bail!(
                "the preset expects {}-d sentence embeddings but the encoder gives {}",
                cfg.text_dim,
                encoder.dim()
            );
        }
        let sentence_encoder = encoder.model_id().to_string();
        let grounder = Grounder::new(encoder);
        let train_samples = crate::dataset::read_dataset(&opts.data)?;
        let val_samples = crate::dataset::read_dataset(&opts.val)?;
        let train_set = prepare(&train_samples, &grounder, "training set", &*observer)?;
        let mut val_set = prepare(&val_samples, &grounder, "validation set", &*observer)?;
        val_set.truncate(opts.val_samples);
        observer.note(&format!(
            "{} training and {} validation samples",
            train_set.len(),
            val_set.len()
        ));
        let varmap = VarMap::new();
        let net = Latte::new(VarBuilder::from_varmap(&varmap, DType::F32, &device), cfg)?;
        let parameters = varmap.all_vars().iter().map(|v| v.elem_count()).sum();
        observer.note(&format!(
            "model {} ({parameters} parameters, {:?} decoder)",
            opts.preset, cfg.decoder
        ));
        if let Some(init) = &opts.init {
            Self::load_init(&varmap, init, observer)?;
        }
        let mut state = TrainState {
            lr: opts.lr,
            ..Default::default()
        };
        if opts.resume {
            state = Self::resume(&varmap, &opts.out, observer)?.unwrap_or(state);
        }
        let optimizer = AdamW::new(
            varmap.all_vars(),
            ParamsAdamW {
                lr: state.lr,
                weight_decay: opts.weight_decay,
                ..Default::default()
            },
        )?;
        Ok(Self {
            opts,
            device,
            varmap,
            net,
            optimizer,
            train_set,
            val_set,
            sentence_encoder,
            parameters,
            state,
            smoothed_loss: None,
        })
    }

    /// Loads `--init`'s weights into `varmap` (`validate` checked its card).
    fn load_init(varmap: &VarMap, init: &Path, observer: &mut dyn TrainObserver) -> Result<()> {
        let mut vm = varmap.clone();
        vm.load(init)
            .with_context(|| format!("--init {}: cannot load its weights", init.display()))?;
        observer.note(&format!("starting from the weights of {}", init.display()));
        Ok(())
    }

    /// Loads the checkpoint beside `out` into `varmap`, if there is one.
    fn resume(
        varmap: &VarMap,
        out: &Path,
        observer: &mut dyn TrainObserver,
    ) -> Result<Option<TrainState>> {
        let manifest_file = manifest_path(out);
        if !manifest_file.exists() {
            observer.note(&format!(
                "nothing to resume at {}; starting fresh",
                manifest_file.display()
            ));
            return Ok(None);
        }
        let manifest: CheckpointManifest =
            serde_json::from_str(&std::fs::read_to_string(&manifest_file)?).with_context(|| {
                format!(
                    "{}: not a latte checkpoint manifest; delete it to start fresh",
                    manifest_file.display()
                )
            })?;
        let weights = manifest_file.with_file_name(&manifest.weights);
        let digest = crate::durable::sha256_file(&weights)?;
        if digest != manifest.weights_sha256 {
            bail!(
                "{}: its SHA-256 does not match {} (the file was changed or cut short); delete both to start fresh",
                weights.display(),
                manifest_file.display()
            );
        }
        let mut vm = varmap.clone();
        vm.load(&weights)
            .with_context(|| format!("cannot resume from {}", weights.display()))?;
        let state = manifest.state;
        observer.note(&format!(
            "resumed at step {} (optimizer moments restart)",
            state.step
        ));
        Ok(Some(state))
    }

    fn card(&self) -> ModelCard {
        let (opts, state) = (self.opts, &self.state);
        ModelCard {
            config: opts.config.clone(),
            sentence_encoder: self.sentence_encoder.clone(),
            training: serde_json::json!({
                "preset": opts.preset,
                "decoder": opts.config.decoder,
                "parameters": self.parameters,
                "train_data": opts.data.display().to_string(),
                "train_samples": self.train_set.len(),
                "val_data": opts.val.display().to_string(),
                "val_samples": self.val_set.len(),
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
        }
    }

    /// One optimiser step on the samples `batch` (indices into the training set).
    fn step(
        &mut self,
        batch: &[usize],
        rng: &mut impl Rng,
        observer: &mut dyn TrainObserver,
    ) -> Result<()> {
        let opts = self.opts;
        let items: Vec<Prepared> = batch
            .iter()
            .map(|&i| augment(&self.train_set[i], rng, opts.shift, opts.scale))
            .collect();
        let refs: Vec<&Prepared> = items.iter().collect();
        let loss = batch_loss(&self.net, &refs, opts.huber_delta, &self.device)?;
        let lr = scheduled_lr(opts, &self.state);
        self.optimizer.set_learning_rate(lr);
        self.optimizer.backward_step(&loss)?;
        let l = loss.to_scalar::<f32>()? as f64;
        if !l.is_finite() {
            bail!(
                "training diverged at step {} (loss {l}); lower --lr",
                self.state.step
            );
        }
        let smoothed = self.smoothed_loss.map_or(l, |r| 0.98 * r + 0.02 * l);
        self.smoothed_loss = Some(smoothed);
        self.state.step += 1;
        self.state.samples_seen += batch.len();
        observer.on_step(&self.state, l, smoothed, lr);
        Ok(())
    }

    /// Validates; keeps the weights when they are the best so far, and halves the learning
    /// rate after four validations without improvement.
    fn evaluate(&mut self, wall_seconds: f64, observer: &mut dyn TrainObserver) -> Result<()> {
        let val = free_running_mse(&self.net, &self.val_set, &self.device)?;
        let state = &mut self.state;
        if state.best_val_mse.is_none_or(|b| val < b * 0.995) {
            state.best_val_mse = Some(val);
            state.best_step = state.step;
            state.evals_since_best = 0;
            state.wall_seconds = wall_seconds;
            save(&self.varmap, &self.card(), &self.opts.out)?;
        } else {
            state.evals_since_best += 1;
            if state.evals_since_best >= 4 && state.step > self.opts.warmup_steps {
                state.lr *= 0.5;
                state.evals_since_best = 0;
            }
        }
        observer.on_validation(&self.state, val, scheduled_lr(self.opts, &self.state));
        Ok(())
    }

    /// Saves weights and state beside `--out`, for `--resume`.
    fn checkpoint(&mut self, wall_seconds: f64) -> Result<()> {
        self.state.wall_seconds = wall_seconds;
        let out = &self.opts.out;
        let manifest_file = manifest_path(out);
        let previous: Option<CheckpointManifest> = std::fs::read_to_string(&manifest_file)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok());
        let weights = out.with_extension(format!("checkpoint-{}.safetensors", self.state.step));
        let staged = crate::durable::Staged::new(&weights)?;
        self.varmap
            .save(staged.path())
            .with_context(|| format!("cannot write {}", staged.path().display()))?;
        staged.commit()?;
        let manifest = CheckpointManifest {
            weights: weights
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            weights_sha256: crate::durable::sha256_file(&weights)?,
            state: self.state.clone(),
        };
        crate::durable::write(
            &manifest_file,
            serde_json::to_string_pretty(&manifest)?.as_bytes(),
        )?;
        if let Some(old) = previous.filter(|p| p.weights != manifest.weights) {
            let _ = std::fs::remove_file(manifest_file.with_file_name(old.weights));
        }
        Ok(())
    }

    /// A final validation so the last steps count too; the card records how long training ran.
    fn finish(&mut self, wall_seconds: f64) -> Result<()> {
        let val = free_running_mse(&self.net, &self.val_set, &self.device)?;
        self.state.wall_seconds = wall_seconds;
        if self.state.best_val_mse.is_none_or(|b| val < b) {
            self.state.best_val_mse = Some(val);
            self.state.best_step = self.state.step;
            save(&self.varmap, &self.card(), &self.opts.out)?;
        } else {
            // The best weights stay (same config).
            crate::durable::write(
                &super::card_path(&self.opts.out),
                serde_json::to_string_pretty(&self.card())?.as_bytes(),
            )?;
        }
        Ok(())
    }
}

/// Trains until the time budget (`minutes`) or `max_epochs` runs out; the best weights by
/// free-running validation error are at `opts.out`, with their card.
pub fn train(
    opts: &TrainOptions,
    encoder: std::sync::Arc<SentenceEncoder>,
    observer: &mut dyn TrainObserver,
) -> Result<TrainState> {
    let mut trainer = Trainer::new(opts, encoder, observer)?;
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed ^ trainer.state.epoch as u64);
    let start = Instant::now();
    let base_wall = trainer.state.wall_seconds;
    let wall = || base_wall + start.elapsed().as_secs_f64();
    let budget = opts.minutes * 60.0;
    let mut last_checkpoint = Instant::now();
    observer.begin("training", budget.max(1.0) as u64, Unit::Seconds);
    let mut seconds_reported = 0;
    'epochs: while trainer.state.epoch < opts.max_epochs {
        let mut order: Vec<usize> = (0..trainer.train_set.len()).collect();
        order.shuffle(&mut rng);
        for batch in order.chunks(opts.batch_size) {
            if start.elapsed().as_secs_f64() >= budget {
                break 'epochs;
            }
            trainer.step(batch, &mut rng, observer)?;
            if trainer.state.step % opts.eval_every == 0 {
                trainer.evaluate(wall(), observer)?;
            }
            if last_checkpoint.elapsed().as_secs_f64() > opts.checkpoint_minutes * 60.0 {
                trainer.checkpoint(wall())?;
                last_checkpoint = Instant::now();
            }
            let seconds = start.elapsed().as_secs();
            observer.advance(seconds.saturating_sub(seconds_reported));
            seconds_reported = seconds_reported.max(seconds);
        }
        trainer.state.epoch += 1;
    }
    observer.end();
    trainer.finish(wall())?;
    let state = trainer.state;
    observer.note(&format!(
        "{} steps, {} samples in {:.0} s; best free-running val MSE {:.4e} at step {} → {}",
        state.step,
        state.samples_seen,
        state.wall_seconds,
        state.best_val_mse.unwrap_or(f64::NAN),
        state.best_step,
        opts.out.display()
    ));
    Ok(state)
}
