//! The `latte` binary: parses the command line, turns it into latte-core's options and runs one
//! function per mode (editor, record, apply, dataset, train, eval, models, bench).

mod bench;
mod cli;
mod editor;
mod progress;

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;

use cli::{
    ApplyArgs, Cli, Command, DatasetCommand, EvalArgs, ModelsCommand, RecordArgs, TrainArgs,
    ViewerArgs,
};
use latte_core::dataset::{self, GeneratorConfig};
use latte_core::device::DeviceChoice;
use latte_core::language::{self, models};
use latte_core::layers;
use latte_core::metrics::Metrics;
use latte_core::model::{self, LoadedModel, ModelConfig, ModelSource};
use latte_core::pipeline::{EditRequest, Engine, Pipeline};
use latte_core::scene::Scene;
use latte_view::record::RecordOptions;
use progress::{Bars, TrainReporter};

fn main() -> ExitCode {
    init_process();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader went away (`latte … | head`): stop quietly, as a pipe-killed tool would.
        Err(e) if is_broken_pipe(&e) => ExitCode::from(141),
        Err(e) => {
            eprintln!("latte: error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Writes `text` and a newline to standard output; a full disk or a closed pipe is an error
/// (println! would panic).
fn say(text: impl std::fmt::Display) -> Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")
        .and_then(|()| out.flush())
        .context("cannot write to standard output")
}

/// Process-wide settings that must be in place before any thread starts.
///
/// - candle's CPU backend asks rayon for its thread count on every matmul, and rayon re-reads
///   /proc/cpuinfo unless RAYON_NUM_THREADS is set.
/// - With RUST_BACKTRACE set, wgpu-core's lock tracing (on in the optimised dev profile, which
///   keeps debug assertions) captures a backtrace on every buffer mapping, about a frame per
///   second in the editor. Library backtraces are never shown to users, so they are turned off
///   unless RUST_LIB_BACKTRACE asks for them; panics keep theirs.
fn init_process() {
    let set_default = |key: &str, value: &str| {
        if std::env::var_os(key).is_none() {
            // SAFETY: called at the top of main, before any other thread exists.
            unsafe { std::env::set_var(key, value) };
        }
    };
    let n = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    set_default("RAYON_NUM_THREADS", &n.to_string());
    set_default("RUST_LIB_BACKTRACE", "0");
}

/// Whether `-q` asked for errors only.
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// A warning for the user on standard error, unless `-q`.
fn warning(message: impl std::fmt::Display) {
    if !QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        eprintln!("latte: warning: {message}");
    }
}

/// The libraries' log output (the Rerun SDK's included, through the `log` bridge) on standard
/// error: warnings by default, more with -v, only errors with -q; `RUST_LOG` overrides. The
/// editor is left out: Bevy installs its own subscriber, which reads `RUST_LOG` too.
fn init_logging(g: &cli::GlobalArgs) {
    use tracing_subscriber::EnvFilter;
    QUIET.store(g.quiet, std::sync::atomic::Ordering::Relaxed);
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| {
        let level = match (g.quiet, g.verbose) {
            (true, _) => "error",
            (false, 0) => "warn",
            (false, 1) => "info",
            _ => "debug",
        };
        EnvFilter::new(level)
    });
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .without_time()
        .try_init();
}

fn run(cli: Cli) -> Result<()> {
    let models_dir = models::models_dir(cli.global.models_dir.as_deref());
    let device = cli.global.device;
    let editor = cli.command.is_none() && cli.record.is_none();
    if !editor {
        init_logging(&cli.global);
    }
    match cli.command {
        None if cli.record.is_some() => record_mode(cli, &models_dir),
        None => {
            let scene = cli.scene_flag.or(cli.scene);
            editor::run(
                scene.as_deref(),
                &models_dir,
                cli.edit.model_source(),
                device,
            )
        }
        Some(Command::Apply(a)) => apply(&a, &models_dir, device),
        Some(Command::Record(r)) => {
            latte_view::record::run(&record_options(r, &models_dir, device)?)
        }
        Some(Command::Dataset(DatasetCommand::Generate {
            samples,
            seed,
            out,
            threads,
            names,
            language,
            format,
            max_objects,
            iterations,
            shard,
            planar,
            near_path,
        })) => {
            let cfg = GeneratorConfig {
                max_objects,
                iterations,
                names,
                language,
                planar,
                near_path,
                ..Default::default()
            };
            cfg.validate()?;
            dataset_generate(samples, shard, seed, &out, threads, &cfg, format)
        }
        Some(Command::Dataset(DatasetCommand::Stats { file, json })) => dataset_stats(&file, json),
        Some(Command::Train(t)) => train(t, &models_dir, device),
        Some(Command::Eval(e)) => eval(e, &models_dir, device),
        Some(Command::Models(ModelsCommand::Fetch { clip })) => {
            for line in models::fetch(&models_dir, clip, &Bars::default())? {
                say(line)?;
            }
            Ok(())
        }
        Some(Command::Models(ModelsCommand::List)) => {
            say(format!("models directory: {}", models_dir.display()))?;
            for line in models::list(&models_dir) {
                say(line)?;
            }
            say(wordnet_line())?;
            Ok(())
        }
        Some(Command::Models(ModelsCommand::Verify)) => models_verify(&models_dir),
        Some(Command::Bench(b)) => bench(b.json, &models_dir),
    }
}

/// Whether grounding has WordNet, for `latte models list`.
fn wordnet_line() -> String {
    use latte_core::language::thesaurus::Thesaurus;
    let (state, place) = match Thesaurus::locate() {
        Some(dir) if dir.as_os_str() == "off" => ("off", "switched off (LATTE_WORDNET=off)".into()),
        Some(dir) if Thesaurus::shared().is_some() => ("present", dir.display().to_string()),
        Some(dir) => ("missing", format!("{} (unreadable)", dir.display())),
        None => (
            "missing",
            "not installed: apt install wordnet-base, or set LATTE_WORDNET".into(),
        ),
    };
    format!(
        "{state:8} {:40} {place}  (grounding: synonyms and kinds of things no table lists)",
        "WordNet 3.0 nouns"
    )
}

/// Every installed file of the sentence encoder against its pinned digest; exit 1 on a mismatch.
fn models_verify(models_dir: &Path) -> Result<()> {
    let spec = &models::SENTENCE_ENCODER;
    match models::verify(spec, models_dir) {
        Ok(lines) => {
            for l in lines {
                say(l)?;
            }
            Ok(())
        }
        Err(lines) => {
            for l in &lines {
                say(l)?;
            }
            bail!(
                "{} is not installed as pinned; run `latte models fetch`",
                spec.repo
            )
        }
    }
}

/// What the user should know about the sentence encoder (its cache is off, its files are not
/// the pinned ones).
fn warn_about_encoder(encoder: &language::SentenceEncoder) {
    for w in encoder.warnings() {
        warning(w);
    }
}

/// `latte --scene S --command C --record OUT.rrd`: the same as `latte record`.
fn record_mode(cli: Cli, models_dir: &Path) -> Result<()> {
    let out = cli.record.context("--record needs an output file")?;
    let scene = cli
        .scene_flag
        .or(cli.scene)
        .context("--record needs --scene FILE")?;
    latte_view::record::run(&RecordOptions {
        device: cli.global.device,
        scene,
        commands: cli.commands,
        locality: cli.edit.locality,
        engine: cli.edit.engine,
        model: cli.edit.model_source(),
        models_dir: models_dir.into(),
        sink: latte_view::stream::Sink::File(out),
        screenshot: None,
        render: true,
    })
}

fn record_options(r: RecordArgs, models_dir: &Path, device: DeviceChoice) -> Result<RecordOptions> {
    Ok(RecordOptions {
        device,
        model: r.edit.model_source(),
        models_dir: models_dir.into(),
        scene: r.scene,
        commands: r.commands,
        locality: r.edit.locality,
        engine: r.edit.engine,
        sink: latte_view::stream::Sink::from_flags(r.out, r.viewer.connect, r.viewer.spawn)?,
        screenshot: r.screenshot,
        render: !r.no_render,
    })
}

fn apply(a: &ApplyArgs, models_dir: &Path, device: DeviceChoice) -> Result<()> {
    let loaded = Scene::load(&a.scene)?;
    for w in &loaded.warnings {
        warning(w);
    }
    for (flag, out) in [("--out", &a.out), ("--export", &a.export)] {
        if let Some(out) = out {
            latte_core::durable::refuse_overwrite(out, &[a.scene.as_path()], flag)?;
        }
    }
    let scene = &loaded.scene;
    let engine = match a.edit.engine {
        Engine::Model => Engine::Model,
        Engine::Field => layers::engine_to_load(&scene.edits),
    };
    let pipeline = Pipeline::load_on(models_dir, &a.edit.model_source(), engine, device)?;
    warn_about_encoder(&pipeline.grounder.encoder);
    let images_dir = loaded.path.parent();
    if a.command.is_none() && scene.edits.is_empty() {
        bail!(
            "{}: the scene has no edit stack to replay; give --command TEXT, or add `edits: [...]` to the scene (or accept a command in the editor and save)",
            a.scene.display()
        );
    }
    let stack = layers::replay(&pipeline, scene, images_dir, &mut Default::default())?;
    for (i, edit) in stack.edits.iter().enumerate() {
        for w in edit.iter().flat_map(|e| &e.warnings) {
            warning(&format!(
                "layer {} (\"{}\"): {w}",
                i + 1,
                scene.edits[i].command
            ));
        }
    }
    let (json, result) = match &a.command {
        // On top of the scene's stack, as the editor previews it.
        Some(command) => {
            let edit = pipeline.edit(&EditRequest {
                scene: &stack.on_top(scene),
                command,
                locality: a.edit.locality,
                engine: a.edit.engine,
                images_dir,
                strength: a.strength,
                object: a.object.as_deref(),
            })?;
            // The report holds them too; a person at the terminal should not have to dig.
            for w in &edit.warnings {
                warning(w);
            }
            (serde_json::to_string_pretty(&edit.report())?, edit.modified)
        }
        None => (
            serde_json::to_string_pretty(&stack.report(scene))?,
            stack.result,
        ),
    };
    match &a.out {
        Some(p) => latte_core::durable::write(p, (json + "\n").as_bytes())?,
        None => say(json)?,
    }
    if let Some(p) = &a.export {
        let mut opts = latte_core::export::ExportOptions::for_path(p).or_else(|e| {
            a.export_format
                .map(|format| latte_core::export::ExportOptions {
                    format,
                    frame_id: "latte_scene".into(),
                    home: latte_core::export::DEFAULT_HOME,
                })
                .ok_or(e)
        })?;
        if let Some(f) = a.export_format {
            opts.format = f;
        }
        if let Some(h) = a.home {
            opts.home = h;
        }
        latte_core::export::write(p, &result.waypoints, &opts)?;
    }
    Ok(())
}

fn dataset_generate(
    samples: usize,
    shard: dataset::Shard,
    seed: u64,
    out: &Path,
    threads: Option<usize>,
    cfg: &GeneratorConfig,
    format: dataset::Format,
) -> Result<()> {
    let range = shard.range(samples);
    let bar = progress::samples_bar(range.len() as u64);
    let start = std::time::Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()?;
    let written = pool.install(|| {
        dataset::generate_to_file(out, samples, shard, seed, cfg, format, &|n| bar.inc(n))
    });
    bar.finish_and_clear();
    let written = written?;
    let secs = start.elapsed().as_secs_f64();
    eprintln!(
        "latte: {written} samples (indices {}..{} of {samples}) in {secs:.2} s ({:.0} samples/s) → {}",
        range.start,
        range.end,
        written as f64 / secs.max(1e-9),
        out.display()
    );
    Ok(())
}

fn dataset_stats(file: &Path, json: bool) -> Result<()> {
    let data = dataset::read_dataset(file)?;
    let stats = dataset::stats(&data);
    if json {
        return say(serde_json::to_string_pretty(&stats)?);
    }
    let mut text = format!("{}: {} samples\n", file.display(), stats.samples);
    for (k, v) in &stats.counts {
        text += &format!("  {k:10} {v}\n");
    }
    let row = |name: &str, m: &Metrics| {
        format!(
            "  {name:10} MSE {:.5}  MAE {:.4}  DTW {:.3}  DFD {:.4}\n",
            m.mse, m.mae, m.dtw, m.dfd
        )
    };
    text += "naive copy:\n";
    text += &row("overall", &stats.naive);
    for (k, m) in &stats.naive_by_type {
        text += &row(k, m);
    }
    say(text.trim_end())
}

/// Raw `latte train` arguments → the trainer's options.
fn train_options(t: TrainArgs, device: DeviceChoice) -> Result<model::train::TrainOptions> {
    let mut config = ModelConfig::preset(&t.preset).with_context(|| {
        format!(
            "unknown preset {}; choose one of {}",
            t.preset,
            ModelConfig::PRESETS.join(", ")
        )
    })?;
    if let Some(d) = t.decoder {
        config.decoder = d;
    }
    if t.reference_defects {
        config.fixes = model::Fixes::NONE;
    }
    Ok(model::train::TrainOptions {
        data: t.data,
        val: t.val,
        config,
        preset: t.preset,
        out: t.out,
        resume: t.resume,
        init: t.init,
        batch_size: t.batch_size,
        lr: t.lr,
        warmup_steps: t.warmup_steps,
        huber_delta: t.huber_delta,
        weight_decay: t.weight_decay,
        minutes: t.minutes,
        max_epochs: t.epochs,
        seed: t.seed,
        shift: t.shift,
        scale: t.scale,
        eval_every: t.eval_every,
        val_samples: t.val_samples,
        checkpoint_minutes: t.checkpoint_minutes,
        device,
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
    })
}

fn train(t: TrainArgs, models_dir: &Path, device: DeviceChoice) -> Result<()> {
    let curves = match (&t.log_rrd, &t.viewer) {
        (
            None,
            ViewerArgs {
                connect: None,
                spawn: false,
            },
        ) => None,
        (file, v) => Some(latte_view::stream::Sink::from_flags(
            file.clone(),
            v.connect.clone(),
            v.spawn,
        )?),
    };
    let opts = train_options(t, device)?;
    opts.validate()?;
    let encoder = language::load_sentence_encoder(models_dir)?;
    warn_about_encoder(&encoder);
    let mut reporter = TrainReporter::new(curves.as_ref())?;
    model::train::train(&opts, encoder, &mut reporter)?;
    reporter.finish()
}

/// `latte eval --intent`: did each edit move the trajectory as its command asks?
fn eval_intent(e: &EvalArgs, intent: &Path, models_dir: &Path, device: DeviceChoice) -> Result<()> {
    let cases = latte_core::intent::read_cases(intent)?;
    let paths: Vec<std::path::PathBuf> = if e.scenes.is_empty() {
        ["tabletop", "room", "floor", "kitchen"]
            .iter()
            .map(|n| Path::new("scenes").join(format!("{n}.ron")))
            .collect()
    } else {
        e.scenes.clone()
    };
    let scenes: Vec<(String, Scene)> = paths
        .iter()
        .map(|p| Ok((p.display().to_string(), Scene::load(p)?.scene)))
        .collect::<Result<_>>()?;
    let model = ModelSource::or_builtin(e.models.first().cloned());
    let pipeline = Pipeline::load_on(models_dir, &model, e.engine, device)?;
    warn_about_encoder(&pipeline.grounder.encoder);
    let mut report =
        latte_core::intent::evaluate(&pipeline, &scenes, &cases, e.engine, &Bars::default())?;
    // A held-out set is scored without being read: its misses only on request.
    if !e.show_misses {
        report.misses.clear();
    }
    if e.json {
        say(serde_json::to_string_pretty(&report)?)
    } else {
        say(latte_core::intent::format_table(&report).trim_end())
    }
}

fn eval(e: EvalArgs, models_dir: &Path, device: DeviceChoice) -> Result<()> {
    if let Some(intent) = &e.intent {
        return eval_intent(&e, intent, models_dir, device);
    }
    if let Some(file) = &e.grounding {
        let encoder = language::load_sentence_encoder(models_dir)?;
        warn_about_encoder(&encoder);
        let mut report =
            latte_core::intent::evaluate_grounding(&language::Grounder::new(encoder), file)?;
        // A held-out set is scored without being read: its misses only on request.
        if !e.show_misses {
            report.misses.clear();
        }
        return if e.json {
            say(serde_json::to_string_pretty(&report)?)
        } else {
            say(latte_core::intent::format_grounding(&report).trim_end())
        };
    }
    if e.show_misses {
        bail!("--show-misses goes with --intent or --grounding");
    }
    if e.limit == Some(0) {
        bail!("--limit must be at least 1");
    }
    let data_path = e
        .data
        .as_ref()
        .context("--data FILE.jsonl or --intent FILE.jsonl")?;
    let mut data = dataset::read_dataset(data_path)?;
    if let Some(n) = e.limit {
        data.truncate(n);
    }
    let encoder = language::load_sentence_encoder(models_dir)?;
    warn_about_encoder(&encoder);
    let grounder = language::Grounder::new(encoder);
    let sources: Vec<ModelSource> = if e.models.is_empty() {
        vec![ModelSource::BuiltIn]
    } else {
        e.models.into_iter().map(ModelSource::File).collect()
    };
    let on = device.open()?;
    let models: Vec<LoadedModel> = sources
        .iter()
        .map(|s| s.load_on(&on))
        .collect::<Result<_>>()?;
    let report = model::eval::evaluate(&data, &models, &grounder, &Bars::default())?;
    if e.json {
        say(serde_json::to_string_pretty(&report)?)
    } else {
        say(model::eval::format_table(&report).trim_end())
    }
}

fn bench(json: bool, models_dir: &Path) -> Result<()> {
    let report = bench::run(models_dir)?;
    if json {
        return say(serde_json::to_string_pretty(&report)?);
    }
    let mut out = std::io::stdout().lock();
    for r in &report {
        writeln!(
            out,
            "{:48} {:>10.3} {:<10} target {} {:<10} {}",
            r.name,
            r.value,
            r.unit,
            r.comparison,
            r.target,
            if r.met { "ok" } else { "MISSED" }
        )?;
    }
    Ok(())
}
