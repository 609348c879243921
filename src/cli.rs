//! The command line, as its man page would read.

use std::path::PathBuf;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand};

use latte_core::Choice;
use latte_core::dataset::NameSet;
use latte_core::export::{ExportFormat, GeoOrigin};
use latte_core::model::{DecoderKind, ModelSource};
use latte_core::pipeline::{DEFAULT_LOCALITY, Engine};

fn parse_home(text: &str) -> Result<GeoOrigin, String> {
    let v: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|e| format!("{p:?}: {e}")))
        .collect::<Result<_, _>>()?;
    match v[..] {
        [latitude, longitude, altitude]
            if (-90.0..=90.0).contains(&latitude)
                && (-180.0..=180.0).contains(&longitude)
                && altitude.is_finite() =>
        {
            Ok(GeoOrigin {
                latitude,
                longitude,
                altitude,
            })
        }
        _ => Err("give LAT,LON,ALT with latitude in [-90, 90] and longitude in [-180, 180]".into()),
    }
}

/// A value parser for one of latte-core's named choices (its names are the possible values).
fn choice<T: Choice + Clone + Send + Sync>() -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(T::NAMES)
        .map(|name| T::from_name(&name).expect("clap only passes the listed names"))
}

/// Reshape a robot trajectory by saying what you want, and see the result in 3D.
///
/// With no subcommand, opens the editor on SCENE (default: the tabletop scene). With --scene,
/// --command and --record, records the edit to a Rerun file without opening a window.
#[derive(Parser, Debug)]
#[command(name = "latte", version)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Scene file to open in the editor (.ron or .json).
    pub scene: Option<PathBuf>,
    /// Scene for --record.
    #[arg(long = "scene", value_name = "FILE")]
    pub scene_flag: Option<PathBuf>,
    /// Command(s) for --record, applied in order.
    #[arg(long = "command", value_name = "TEXT")]
    pub commands: Vec<String>,
    /// Record to this .rrd file instead of opening the editor (same as `latte record`).
    #[arg(long, value_name = "FILE.rrd")]
    pub record: Option<PathBuf>,
    #[command(flatten)]
    pub edit: EditArgs,
    #[command(flatten)]
    pub global: GlobalArgs,
}

#[derive(Args, Debug, Clone)]
pub struct GlobalArgs {
    /// Directory holding model files (default: $LATTE_MODELS, else $LATTE_HOME/models,
    /// else ~/.cache/latte/models).
    #[arg(long, global = true, value_name = "DIR")]
    pub models_dir: Option<PathBuf>,
    /// Where the LATTE network runs: cpu, cuda, cuda:N or metal (GPUs need a build with
    /// `--features cuda` or `--features metal`).
    #[arg(long, global = true, default_value = "cpu", value_name = "DEVICE")]
    pub device: latte_core::device::DeviceChoice,
    /// More log output (-v: info, -vv: debug); RUST_LOG, when set, decides instead.
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    pub verbose: u8,
    /// Only errors: no warnings, from latte or the libraries.
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
}

/// How a command is applied: shared by the record mode, `apply` and `record`.
#[derive(Args, Debug, Clone)]
pub struct EditArgs {
    /// How far along the path the change reaches (model-frame radius, 0.3–0.9 trained).
    #[arg(long, default_value_t = DEFAULT_LOCALITY)]
    pub locality: f64,
    #[arg(long, value_parser = choice::<Engine>(), default_value = "model")]
    pub engine: Engine,
    /// Trained LATTE model (default: latte-small, built in).
    #[arg(long, value_name = "PATH")]
    pub model: Option<PathBuf>,
}

impl EditArgs {
    pub fn model_source(&self) -> ModelSource {
        ModelSource::or_builtin(self.model.clone())
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Apply a command to a scene and write the result as JSON.
    Apply(ApplyArgs),
    /// Record one or more commands to a Rerun .rrd file (no window needed).
    Record(RecordArgs),
    /// Generate or inspect training data.
    #[command(subcommand)]
    Dataset(DatasetCommand),
    /// Train a LATTE model on generated data.
    Train(TrainArgs),
    /// Evaluate models: the paper's metrics on a dataset (--data), or free-form commands (--intent).
    Eval(EvalArgs),
    /// Fetch or list model files.
    #[command(subcommand)]
    Models(ModelsCommand),
    /// Measure the speed of each stage against its target.
    Bench(BenchArgs),
}

#[derive(Args, Debug)]
pub struct ApplyArgs {
    #[arg(long, value_name = "FILE")]
    pub scene: PathBuf,
    /// The command, applied on top of the scene's edit stack. Without it the stack is replayed
    /// and the JSON reports every layer.
    #[arg(long, value_name = "TEXT")]
    pub command: Option<String>,
    #[command(flatten)]
    pub edit: EditArgs,
    /// How much of the engine's change is applied (0–2; 1 as the engine made it).
    #[arg(long, default_value_t = 1.0, requires = "command")]
    pub strength: f64,
    /// The object the command means, instead of the one grounding picks.
    #[arg(long, value_name = "NAME", requires = "command")]
    pub object: Option<String>,
    /// Write the JSON here instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Also write the final trajectory for a controller: .csv / .json (t, x, y, z, v), .yaml
    /// (ROS 2 MultiDOFJointTrajectory), .path.yaml (ROS 2 Path) or .plan (QGroundControl).
    #[arg(long, value_name = "FILE")]
    pub export: Option<PathBuf>,
    /// The export's format when its file name does not say.
    #[arg(long, value_parser = choice::<ExportFormat>(), requires = "export")]
    pub export_format: Option<ExportFormat>,
    /// For .plan exports: where the scene's origin is, as LAT,LON,ALT (degrees, metres AMSL;
    /// default PX4's simulation home 47.397742,8.545594,488).
    #[arg(long, value_name = "LAT,LON,ALT", value_parser = parse_home, requires = "export")]
    pub home: Option<GeoOrigin>,
}

#[derive(Args, Debug)]
pub struct RecordArgs {
    #[arg(long, value_name = "FILE")]
    pub scene: PathBuf,
    /// Commands applied in sequence after the scene's edit stack, each result the next
    /// one's input; without any, the stack alone is recorded.
    #[arg(long = "command", value_name = "TEXT")]
    pub commands: Vec<String>,
    #[command(flatten)]
    pub edit: EditArgs,
    /// Write the recording to this file (or stream it: --connect, --spawn).
    #[arg(long, value_name = "FILE.rrd", required_unless_present_any = ["connect", "spawn"], conflicts_with_all = ["connect", "spawn"])]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub viewer: ViewerArgs,
    /// Also write the rendered 3D view of the last step as PNG.
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// Skip the rendered images (no GPU or software Vulkan needed).
    #[arg(long)]
    pub no_render: bool,
}

/// Live viewing in Rerun instead of a file.
#[derive(Args, Debug)]
pub struct ViewerArgs {
    /// Stream to a running Rerun viewer (default URL rerun+http://127.0.0.1:9876/proxy).
    #[arg(long, value_name = "URL", num_args = 0..=1, conflicts_with = "spawn")]
    pub connect: Option<Option<String>>,
    /// Start a Rerun viewer (the `rerun` binary on the PATH) and stream to it.
    #[arg(long)]
    pub spawn: bool,
}

#[derive(Subcommand, Debug)]
pub enum DatasetCommand {
    /// Generate samples (JSON Lines or Arrow IPC).
    Generate {
        #[arg(long)]
        samples: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long, value_name = "FILE.jsonl")]
        out: PathBuf,
        /// Worker threads (default: all cores). The output does not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Object names to draw from.
        #[arg(long, value_parser = choice::<NameSet>(), default_value = "train")]
        names: NameSet,
        /// How commands are worded: everyday language from the lexicon's grammar, or the
        /// paper's templates (to reproduce the paper).
        #[arg(long, value_parser = choice::<latte_core::dataset::Language>(), default_value = "free")]
        language: latte_core::dataset::Language,
        /// jsonl (the authors' format) or arrow (an Arrow IPC / Feather v2 file for pyarrow,
        /// polars and data loaders); train, eval and stats read both.
        #[arg(long, value_parser = choice::<latte_core::dataset::Format>(), default_value = "jsonl")]
        format: latte_core::dataset::Format,
        #[arg(long, default_value_t = 6)]
        max_objects: usize,
        /// Relaxation iterations (1000 reproduces the paper's distribution).
        #[arg(long, default_value_t = 1000)]
        iterations: usize,
        /// Write only shard I of N (0 ≤ I < N) of the --samples-sample dataset; shards 0..N−1
        /// concatenated are the whole file, byte for byte.
        #[arg(long, value_name = "I/N", default_value = "0/1")]
        shard: latte_core::dataset::Shard,
        /// Share of samples (0–1) whose path is flat, as a ground robot's or a drone's at one
        /// altitude, with their objects near its plane (0, the paper's distribution, by default).
        #[arg(long, value_name = "SHARE", default_value_t = 0.0)]
        planar: f64,
        /// Share of object commands (0–1) whose object is placed close to the path, which
        /// uniform placement rarely does (0, the paper's distribution, by default).
        #[arg(long, value_name = "SHARE", default_value_t = 0.0)]
        near_path: f64,
    },
    /// Counts per change type and the naive-copy metrics.
    Stats {
        file: PathBuf,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Args, Debug)]
pub struct TrainArgs {
    #[arg(long, value_name = "TRAIN.jsonl")]
    pub data: PathBuf,
    #[arg(long, value_name = "VAL.jsonl")]
    pub val: PathBuf,
    /// small | light | paper
    #[arg(long, default_value = "small")]
    pub preset: String,
    #[arg(long, value_parser = choice::<DecoderKind>())]
    pub decoder: Option<DecoderKind>,
    #[arg(long, value_name = "FILE.safetensors")]
    pub out: PathBuf,
    /// Continue from the last checkpoint beside --out.
    #[arg(long, conflicts_with = "init")]
    pub resume: bool,
    /// Start from a trained model's weights (same preset and decoder) instead of random ones,
    /// with a fresh optimizer and schedule: fine-tuning.
    #[arg(long, value_name = "FILE.safetensors")]
    pub init: Option<PathBuf>,
    #[arg(long, default_value_t = 32)]
    pub batch_size: usize,
    #[arg(long, default_value_t = 1e-3)]
    pub lr: f64,
    #[arg(long, default_value_t = 300)]
    pub warmup_steps: usize,
    #[arg(long, default_value_t = 0.1)]
    pub huber_delta: f64,
    #[arg(long, default_value_t = 0.01)]
    pub weight_decay: f64,
    /// Stop after this many minutes.
    #[arg(long, default_value_t = 60.0)]
    pub minutes: f64,
    #[arg(long, default_value_t = 1000)]
    pub epochs: usize,
    #[arg(long, default_value_t = 42)]
    pub seed: u64,
    /// Augmentation: uniform xyz shift of up to ±SHIFT.
    #[arg(long, default_value_t = 0.1)]
    pub shift: f64,
    /// Augmentation: xyz scale by 1 ± SCALE about the path's centre.
    #[arg(long, default_value_t = 0.05)]
    pub scale: f64,
    #[arg(long, default_value_t = 250)]
    pub eval_every: usize,
    #[arg(long, default_value_t = 500)]
    pub val_samples: usize,
    #[arg(long, default_value_t = 5.0)]
    pub checkpoint_minutes: f64,
    /// Log the training curves to this Rerun file.
    #[arg(long, value_name = "FILE.rrd", conflicts_with_all = ["connect", "spawn"])]
    pub log_rrd: Option<PathBuf>,
    #[command(flatten)]
    pub viewer: ViewerArgs,
    /// Turn off the fixes of the reference's defects (for comparison).
    #[arg(long)]
    pub reference_defects: bool,
}

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// A generated dataset: the paper's metrics for naive copy, the ablation and the models.
    #[arg(long, value_name = "FILE.jsonl", required_unless_present_any = ["intent", "grounding"])]
    pub data: Option<PathBuf>,
    /// Instead: `{"scene", "text", "object"}` object references, scored on whether grounding
    /// finds the object meant (e.g. assets/eval/grounding-heldout.jsonl).
    #[arg(long, value_name = "FILE.jsonl", conflicts_with_all = ["data", "intent", "limit"])]
    pub grounding: Option<PathBuf>,
    /// With --grounding or --intent: list each case the engine got wrong, with what it read
    /// (off by default, so a held-out set can be scored without being read).
    #[arg(long)]
    pub show_misses: bool,
    /// Instead: `{"text", "effect"}` commands, scored on whether each edit moved the trajectory
    /// as asked (e.g. assets/eval/intent-heldout.jsonl).
    #[arg(long, value_name = "FILE.jsonl", conflicts_with_all = ["data", "limit"])]
    pub intent: Option<PathBuf>,
    /// Scenes for --intent (default: the four shipped scenes).
    #[arg(long = "scene", value_name = "FILE", requires = "intent")]
    pub scenes: Vec<PathBuf>,
    /// Engine for --intent.
    #[arg(long, value_parser = choice::<Engine>(), default_value = "model", requires = "intent")]
    pub engine: Engine,
    /// Models to evaluate (default: the built-in model).
    #[arg(long = "model", value_name = "PATH")]
    pub models: Vec<PathBuf>,
    #[arg(long)]
    pub json: bool,
    /// Evaluate only the first N samples.
    #[arg(long)]
    pub limit: Option<usize>,
}

#[derive(Subcommand, Debug)]
pub enum ModelsCommand {
    /// Download the model files into the models directory.
    Fetch {
        /// Also try CLIP ViT-B/32 (needs the Hugging Face hub).
        #[arg(long)]
        clip: bool,
    },
    /// Show which model files are present and where.
    List,
    /// Check the installed model files against their pinned SHA-256 digests.
    Verify,
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[arg(long)]
    pub json: bool,
}
