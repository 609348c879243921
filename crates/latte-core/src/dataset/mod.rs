//! Procedural training data (paper §III-D): random spline trajectories, random objects, templated
//! commands, and the vector-field relaxation that produces the modified trajectory. Everything
//! is in the model frame. Samples are written as JSON Lines, the project's interchange format.

use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::Path;

use anyhow::{Context, Result, bail};
use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::geometry::{field, spline};
use crate::metrics::{MetricsMean, sample_metrics};
use crate::trajectory::{FRAME_HALF_SPAN, MODEL_WAYPOINTS, ModelFrame, Trajectory, Waypoint};
use crate::vocab;
pub use crate::vocab::{ChangeType, Field, Label};

/// Object names used for training (written for this project).
pub fn train_names() -> &'static [&'static str] {
    static NAMES: std::sync::OnceLock<Vec<&'static str>> = std::sync::OnceLock::new();
    NAMES.get_or_init(|| parse_names(include_str!("../../../../assets/names/train.txt")))
}

/// 100 further names never used in training, for generalisation tests.
pub fn heldout_names() -> &'static [&'static str] {
    static NAMES: std::sync::OnceLock<Vec<&'static str>> = std::sync::OnceLock::new();
    NAMES.get_or_init(|| parse_names(include_str!("../../../../assets/names/heldout.txt")))
}

fn parse_names(text: &'static str) -> Vec<&'static str> {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect()
}

/// Which name list objects are drawn from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NameSet {
    #[default]
    Train,
    Heldout,
}

impl crate::Choice for NameSet {
    const ALL: &'static [Self] = &[NameSet::Train, NameSet::Heldout];
    const NAMES: &'static [&'static str] = &["train", "heldout"];
}

/// How commands are worded: the paper's templates, or everyday language from the lexicon.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Language {
    /// The reference generator's 50 + 38 + 26 templates (reproduces the paper).
    Templates,
    /// The lexicon's free-language grammar (negations, complaints, politeness, word orders).
    #[default]
    Free,
}

impl crate::Choice for Language {
    const ALL: &'static [Self] = &[Language::Templates, Language::Free];
    const NAMES: &'static [&'static str] = &["templates", "free"];
}

#[derive(Clone, Debug)]
pub struct GeneratorConfig {
    pub language: Language,
    pub min_objects: usize,
    pub max_objects: usize,
    pub iterations: usize,
    pub names: NameSet,
    /// Samples with any output value beyond this are redrawn (the reference's ±0.78 filter).
    pub filter_limit: f64,
    /// Share of samples whose path is flat (constant height, as a ground robot or a drone at
    /// one altitude moves), with their objects near that plane. The reference draws none; 0
    /// leaves every dataset byte-identical.
    pub planar: f64,
    /// Share of object commands whose object is placed close to the path (within
    /// `NEAR_PATH_RANGE` of a waypoint), where people name the objects a path passes and where
    /// uniform placement rarely puts one. 0 leaves every dataset byte-identical.
    pub near_path: f64,
}

/// How far from a waypoint a `near_path` object is placed (model frame).
pub const NEAR_PATH_RANGE: std::ops::Range<f64> = 0.02..0.12;
/// Heights of a planar sample's objects, relative to the path's plane (model frame).
pub const PLANAR_OBJECT_HEIGHT: std::ops::Range<f64> = -0.05..0.15;

impl GeneratorConfig {
    /// The options checked against the name lists, each error naming the flag.
    pub fn validate(&self) -> Result<()> {
        let names = match self.names {
            NameSet::Train => train_names().len(),
            NameSet::Heldout => heldout_names().len(),
        };
        if self.min_objects < 2 || self.min_objects > self.max_objects {
            bail!(
                "--max-objects {} must be at least 2 (and at least the minimum, {})",
                self.max_objects,
                self.min_objects
            );
        }
        if self.max_objects > names {
            bail!(
                "--max-objects {} is more than the {names} distinct names of the {} list",
                self.max_objects,
                crate::Choice::name(self.names)
            );
        }
        if !(self.filter_limit.is_finite() && self.filter_limit > 0.0) {
            bail!("the filter limit {} must be positive", self.filter_limit);
        }
        for (flag, share) in [("--planar", self.planar), ("--near-path", self.near_path)] {
            if !(0.0..=1.0).contains(&share) {
                bail!("{flag} {share} is a share of the samples: give a number from 0 to 1");
            }
        }
        Ok(())
    }
}

impl Default for GeneratorConfig {
    fn default() -> Self {
        Self {
            language: Language::Free,
            min_objects: 2,
            max_objects: 6,
            iterations: field::DEFAULT_ITERATIONS,
            names: NameSet::Train,
            filter_limit: 0.78,
            planar: 0.0,
            near_path: 0.0,
        }
    }
}

/// One training example, exactly the interchange format's keys.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    pub text: String,
    pub change_type: ChangeType,
    pub locality_factor: f64,
    pub obj_names: Vec<String>,
    pub obj_poses: Vec<[f64; 3]>,
    pub input_traj: Vec<Waypoint>,
    pub output_traj: Vec<Waypoint>,
}

impl Sample {
    /// The object the command names, if any (by whole-word match of the names in the text).
    pub fn referred_object(&self) -> Option<usize> {
        match self.change_type {
            ChangeType::Cartesian => None,
            _ => vocab::referred_object(&self.text, &self.obj_names),
        }
    }
}

/// The base trajectory of paper §III-D: a lattice random walk, two rounds of spline fitting (an
/// interpolating one for position, a smoothing one for speed), 40 waypoints, normalised to the
/// model frame. A fit that cannot be made (fewer than 4 points) starts over, as the reference does.
pub fn base_trajectory(rng: &mut impl Rng) -> Trajectory {
    loop {
        let steps = rng.random_range(50..100usize);
        let mut pos = [0.0f64; 3];
        let mut speed = 0.0f64;
        let mut points = Vec::with_capacity(steps);
        let mut speeds = Vec::with_capacity(steps);
        for _ in 0..steps {
            let r = rng.random_range(0..6usize);
            pos[r / 2] += if r % 2 == 0 { -1.0 } else { 1.0 };
            points.push(pos);
            speed += match rng.random_range(0..6usize) {
                0 => -1.0,
                1 => 1.0,
                _ => 0.0,
            };
            speeds.push(speed);
        }
        let n_int = rng.random_range(3..15usize);
        let Ok(stage1) = spline::interpolate_parametric(&points, n_int) else {
            continue;
        };
        let Ok(speed1) = smooth_speed(&speeds, n_int) else {
            continue;
        };
        let Ok(stage2) = spline::interpolate_parametric(&stage1, MODEL_WAYPOINTS) else {
            continue;
        };
        let Ok(speed2) = smooth_speed(&speed1, MODEL_WAYPOINTS) else {
            continue;
        };
        let traj = Trajectory::new(
            stage2
                .iter()
                .zip(&speed2)
                .map(|(p, &v)| Waypoint::new(*p, v))
                .collect(),
        );
        if traj.waypoints.iter().any(|w| !w.is_finite()) {
            continue;
        }
        return ModelFrame::fit(&traj).to_model(&traj);
    }
}

/// The path at one height (its lowest), refitted to the model frame.
fn flatten(input: &Trajectory) -> Trajectory {
    let plane = input
        .waypoints
        .iter()
        .map(|w| w.position[2])
        .fold(f64::INFINITY, f64::min);
    let flat = Trajectory::new(
        input
            .waypoints
            .iter()
            .map(|w| Waypoint::new([w.position[0], w.position[1], plane], w.speed))
            .collect(),
    );
    ModelFrame::fit(&flat).to_model(&flat)
}

/// A point `NEAR_PATH_RANGE` from a random interior waypoint, in a random direction, kept
/// inside the model frame.
fn near_point(rng: &mut impl Rng, input: &Trajectory) -> [f64; 3] {
    let n = input.len();
    let anchor = input.waypoints[rng.random_range(1..n - 1)].position;
    let radius = rng.random_range(NEAR_PATH_RANGE);
    let dir: [f64; 3] = loop {
        let d: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let len = crate::trajectory::norm3(d);
        if (1e-3..=1.0).contains(&len) {
            break d.map(|c| c / len);
        }
    };
    std::array::from_fn(|c| (anchor[c] + radius * dir[c]).clamp(-FRAME_HALF_SPAN, FRAME_HALF_SPAN))
}

/// The reference's speed smoothing: a parametric smoothing spline through `(j/(m−1), v_j)` with
/// scipy's default `s = m − √(2m)`, evaluated uniformly in the chord parameter, keeping only v.
fn smooth_speed(v: &[f64], n_out: usize) -> Result<Vec<f64>, spline::SplineError> {
    let m = v.len();
    let pts: Vec<[f64; 2]> = v
        .iter()
        .enumerate()
        .map(|(j, &v)| [j as f64 / (m - 1).max(1) as f64, v])
        .collect();
    let s = m as f64 - (2.0 * m as f64).sqrt();
    Ok(spline::smooth_parametric(&pts, s, n_out)?
        .into_iter()
        .map(|p| p[1])
        .collect())
}

/// One sample with the label it was made from.
pub fn generate_sample(rng: &mut impl Rng, cfg: &GeneratorConfig) -> (Sample, Label) {
    let names = match cfg.names {
        NameSet::Train => train_names(),
        NameSet::Heldout => heldout_names(),
    };
    loop {
        let mut input = base_trajectory(rng);
        // Random draws for the two options happen only when they are asked for, so datasets
        // made without them stay byte-identical.
        let planar = cfg.planar > 0.0 && rng.random_bool(cfg.planar);
        if planar {
            input = flatten(&input);
        }
        let m = rng.random_range(cfg.min_objects..=cfg.max_objects);
        let obj_names: Vec<String> = names
            .choose_multiple(rng, m)
            .map(|s| s.to_string())
            .collect();
        let mut obj_poses: Vec<[f64; 3]> = (0..m)
            .map(|_| std::array::from_fn(|_| rng.random_range(-FRAME_HALF_SPAN..FRAME_HALF_SPAN)))
            .collect();
        if planar {
            let plane = input.waypoints[0].position[2];
            for p in &mut obj_poses {
                p[2] = plane + rng.random_range(PLANAR_OBJECT_HEIGHT);
            }
        }
        let label = match cfg.language {
            Language::Templates => {
                let change_type = *ChangeType::ALL.choose(rng).unwrap();
                // A uniform draw over every label of the type, drawn exactly as `slice::choose`
                // would (so datasets stay byte-identical) but building only the chosen object's
                // labels.
                let count = vocab::label_count(change_type, obj_names.len());
                vocab::label_at(
                    change_type,
                    &obj_names,
                    rng.random_range(0..count as u32) as usize,
                )
            }
            Language::Free => crate::lexicon::free_label(rng, &obj_names),
        };
        if cfg.near_path > 0.0
            && let Some(object) = label.field.object()
            && rng.random_bool(cfg.near_path)
        {
            obj_poses[object] = near_point(rng, &input);
        }
        let change_type = label.field.change_type();
        let locality_factor = rng.random_range(0.3..0.9);
        let output = field::relax(
            &input,
            &label.field,
            &obj_poses,
            locality_factor,
            cfg.iterations,
        );
        let ok = output
            .waypoints
            .iter()
            .flat_map(|w| w.to_array())
            .all(|v| v.is_finite() && v.abs() <= cfg.filter_limit);
        if !ok {
            continue;
        }
        let sample = Sample {
            text: label.text.clone(),
            change_type,
            locality_factor,
            obj_names,
            obj_poses,
            input_traj: input.waypoints,
            output_traj: output.waypoints,
        };
        return (sample, label);
    }
}

/// The random stream of sample `index`: the same for any thread count.
pub fn sample_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}

/// `count` samples from `seed`, in parallel; `progress` is called with the number finished.
pub fn generate(
    count: usize,
    seed: u64,
    cfg: &GeneratorConfig,
    progress: &(dyn Fn(u64) + Sync),
) -> Vec<Sample> {
    const CHUNK: usize = 256;
    let chunks: Vec<Vec<Sample>> = (0..count.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let range = c * CHUNK..((c + 1) * CHUNK).min(count);
            let n = range.len();
            let out = range
                .map(|i| generate_sample(&mut sample_rng(seed, i as u64), cfg).0)
                .collect();
            progress(n as u64);
            out
        })
        .collect();
    chunks.into_iter().flatten().collect()
}

/// One of `count` disjoint, contiguous slices of a dataset's sample indices (shard `index`
/// holds `[total·index/count, total·(index+1)/count)`), so shards 0‥count−1 written one after
/// the other are the whole dataset, byte for byte.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    pub fn range(&self, total: usize) -> std::ops::Range<usize> {
        let at = |k: usize| ((total as u128 * k as u128) / self.count as u128) as usize;
        at(self.index)..at(self.index + 1)
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `I/N` with 0 ≤ I < N.
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("{s:?}: give the shard as I/N, e.g. 0/4"))?;
        let (index, count): (usize, usize) = (
            i.trim().parse().map_err(|e| format!("{i:?}: {e}"))?,
            n.trim().parse().map_err(|e| format!("{n:?}: {e}"))?,
        );
        if count == 0 || index >= count {
            return Err(format!("shard {index}/{count}: need 0 ≤ I < N"));
        }
        Ok(Shard { index, count })
    }
}

/// How a dataset file is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Format {
    /// JSON Lines, the authors' interchange format.
    #[default]
    Jsonl,
    /// Arrow IPC file (Feather v2): columns for pyarrow, polars and data loaders.
    Arrow,
}

impl crate::Choice for Format {
    const ALL: &'static [Self] = &[Format::Jsonl, Format::Arrow];
    const NAMES: &'static [&'static str] = &["jsonl", "arrow"];
}

/// Reads a dataset in either format (Arrow IPC files are told by their magic bytes).
pub fn read_dataset(path: &Path) -> Result<Vec<Sample>> {
    let mut head = [0u8; 6];
    let is_arrow = std::fs::File::open(path)
        .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut head))
        .is_ok()
        && head == *arrow::MAGIC;
    if is_arrow {
        arrow::read(path)
    } else {
        read_jsonl(path)
    }
}

/// Samples per block of streamed generation: generated in parallel, then written in order.
const STREAM_BLOCK: usize = 4096;

/// Generates `shard` of the `total`-sample dataset `seed` and streams it to `path` a block at a
/// time, so memory stays flat for any size: as JSON Lines (the bytes `write_jsonl` writes for
/// the same samples) or as an Arrow IPC file with one record batch per block. Returns the
/// number of samples written.
pub fn generate_to_file(
    path: &Path,
    total: usize,
    shard: Shard,
    seed: u64,
    cfg: &GeneratorConfig,
    format: Format,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<usize> {
    let range = shard.range(total);
    let written = range.len();
    let blocks = || {
        (range.start..range.end).step_by(STREAM_BLOCK).map(|start| {
            let end = (start + STREAM_BLOCK).min(range.end);
            let block: Vec<Sample> = (start..end)
                .into_par_iter()
                .map(|i| generate_sample(&mut sample_rng(seed, i as u64), cfg).0)
                .collect();
            progress(block.len() as u64);
            block
        })
    };
    crate::durable::write_with(path, |w| {
        match format {
            Format::Jsonl => {
                for block in blocks() {
                    for s in &block {
                        serde_json::to_writer(&mut *w, s)?;
                        w.write_all(b"\n")?;
                    }
                }
            }
            Format::Arrow => {
                let mut writer = arrow_ipc::writer::FileWriter::try_new(&mut *w, &arrow::schema())?;
                for block in blocks() {
                    writer.write(&arrow::batch(&block)?)?;
                }
                writer.finish()?;
            }
        }
        Ok(())
    })?;
    Ok(written)
}

pub fn write_jsonl(path: &Path, samples: &[Sample]) -> Result<()> {
    crate::durable::write_with(path, |w| {
        for s in samples {
            serde_json::to_writer(&mut *w, s)?;
            w.write_all(b"\n")?;
        }
        Ok(())
    })
}

/// Reads a JSON Lines dataset, checking every sample's shape; errors name file and line.
pub fn read_jsonl(path: &Path) -> Result<Vec<Sample>> {
    let file = std::fs::File::open(path).with_context(|| {
        format!(
            "cannot open dataset {} (make one with `latte dataset generate`)",
            path.display()
        )
    })?;
    let mut out = Vec::new();
    for (i, line) in std::io::BufReader::new(file).lines().enumerate() {
        let line =
            line.with_context(|| format!("{}:{}: cannot read line", path.display(), i + 1))?;
        if line.trim().is_empty() {
            continue;
        }
        let s: Sample = serde_json::from_str(&line)
            .with_context(|| format!("{}:{}: not a dataset sample", path.display(), i + 1))?;
        validate_sample(&s).with_context(|| format!("{}:{}", path.display(), i + 1))?;
        out.push(s);
    }
    if out.is_empty() {
        bail!("{}: the dataset has no samples", path.display());
    }
    Ok(out)
}

/// The largest magnitude a dataset value may have (the model frame spans ±0.3).
pub const MAX_MODEL_FRAME_VALUE: f64 = 1000.0;

fn validate_sample(s: &Sample) -> Result<()> {
    if s.obj_names.len() != s.obj_poses.len() {
        bail!(
            "obj_names has {} entries but obj_poses has {}",
            s.obj_names.len(),
            s.obj_poses.len()
        );
    }
    if s.input_traj.len() != s.output_traj.len() || s.input_traj.len() < 2 {
        bail!(
            "input_traj and output_traj must have the same length ≥ 2 (got {} and {})",
            s.input_traj.len(),
            s.output_traj.len()
        );
    }
    let finite = s
        .input_traj
        .iter()
        .chain(&s.output_traj)
        .flat_map(|w| w.to_array())
        .chain(s.obj_poses.iter().flatten().copied())
        .all(|v| v.is_finite());
    if !finite || !s.locality_factor.is_finite() {
        bail!("non-finite number in the sample");
    }
    // Samples live in the model frame (the generator keeps every value within ±0.78); values
    // far outside it are not a trajectory in that frame and would overflow the metrics.
    let largest = s
        .input_traj
        .iter()
        .chain(&s.output_traj)
        .flat_map(|w| w.to_array())
        .chain(s.obj_poses.iter().flatten().copied())
        .chain([s.locality_factor])
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if largest > MAX_MODEL_FRAME_VALUE {
        bail!(
            "a value of magnitude {largest:e} is far outside the model frame (|v| ≤ {MAX_MODEL_FRAME_VALUE}); samples are normalised as in the paper"
        );
    }
    Ok(())
}

/// Counts and naive-copy metrics of a dataset, overall and per change type.
#[derive(Clone, Debug, Serialize)]
pub struct DatasetStats {
    pub samples: usize,
    pub counts: BTreeMap<String, usize>,
    pub naive: crate::metrics::Metrics,
    pub naive_by_type: BTreeMap<String, crate::metrics::Metrics>,
}

pub fn stats(samples: &[Sample]) -> DatasetStats {
    let mut all = MetricsMean::default();
    let mut by_type: BTreeMap<String, MetricsMean> = BTreeMap::new();
    for s in samples {
        let m = sample_metrics(&s.input_traj, &s.output_traj);
        all.add(m);
        by_type
            .entry(s.change_type.name().to_string())
            .or_default()
            .add(m);
    }
    DatasetStats {
        samples: samples.len(),
        counts: by_type.iter().map(|(k, v)| (k.clone(), v.count)).collect(),
        naive: all.mean(),
        naive_by_type: by_type.iter().map(|(k, v)| (k.clone(), v.mean())).collect(),
    }
}

pub mod arrow;

#[cfg(test)]
mod tests;
