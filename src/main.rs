use std::io::Write;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};

use latte::cli::{Cli, Command, DatasetCommand, ModelsCommand, RecordArgs};
use latte::dataset::{self, GeneratorConfig};
use latte::language::{self, models};
use latte::model::{self, LoadedModel, ModelConfig};
use latte::pipeline::Pipeline;
use latte::scene::Scene;

fn main() -> ExitCode {
    latte::init_process();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("latte: error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    let models_dir = models::models_dir(cli.global.models_dir.as_deref());
    match cli.command {
        None => {
            if let Some(out) = cli.record {
                let scene = cli
                    .scene_flag
                    .or(cli.scene)
                    .context("--record needs --scene FILE")?;
                if cli.commands.is_empty() {
                    bail!("--record needs at least one --command TEXT");
                }
                let args = RecordArgs {
                    scene,
                    commands: cli.commands,
                    edit: cli.edit,
                    out,
                    screenshot: None,
                    no_render: false,
                };
                return latte::record::run(&args, &cli.global);
            }
            let scene = cli
                .scene_flag
                .or(cli.scene)
                .unwrap_or_else(Scene::default_path);
            latte::editor::run(&scene, &cli.global, cli.edit.model)
        }
        Some(Command::Apply(a)) => {
            let loaded = Scene::load(&a.scene)?;
            for w in &loaded.warnings {
                eprintln!("latte: warning: {w}");
            }
            let pipeline = Pipeline::load(&models_dir, a.edit.model.clone(), a.edit.engine)?;
            let result = pipeline.apply_in(
                &loaded.scene,
                loaded.path.parent(),
                &a.command,
                a.edit.locality,
                a.edit.engine,
            )?;
            let json = serde_json::to_string_pretty(&result)?;
            match &a.out {
                Some(p) => std::fs::write(p, json + "\n")
                    .with_context(|| format!("cannot write {}", p.display()))?,
                None => println!("{json}"),
            }
            if let Some(p) = &a.export {
                latte::pipeline::write_export(p, &result.modified)?;
            }
            Ok(())
        }
        Some(Command::Record(r)) => latte::record::run(&r, &cli.global),
        Some(Command::Dataset(DatasetCommand::Generate {
            samples,
            seed,
            out,
            threads,
            names,
            max_objects,
            iterations,
        })) => {
            if max_objects < 2 {
                bail!("--max-objects must be at least 2");
            }
            let cfg = GeneratorConfig {
                max_objects,
                iterations,
                names,
                ..Default::default()
            };
            let pb = ProgressBar::new(samples as u64);
            pb.set_style(
                ProgressStyle::with_template(
                    "generating [{bar:30}] {pos}/{len} samples ({per_sec}, ETA {eta})",
                )
                .unwrap(),
            );
            let start = std::time::Instant::now();
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads.unwrap_or(0))
                .build()?;
            let data = pool.install(|| dataset::generate(samples, seed, &cfg, &|n| pb.inc(n)));
            pb.finish_and_clear();
            let secs = start.elapsed().as_secs_f64();
            dataset::write_jsonl(&out, &data)?;
            eprintln!(
                "latte: {samples} samples in {secs:.2} s ({:.0} samples/s) → {}",
                samples as f64 / secs,
                out.display()
            );
            Ok(())
        }
        Some(Command::Dataset(DatasetCommand::Stats { file, json })) => {
            let data = dataset::read_jsonl(&file)?;
            let stats = dataset::stats(&data);
            if json {
                println!("{}", serde_json::to_string_pretty(&stats)?);
            } else {
                println!("{}: {} samples", file.display(), stats.samples);
                for (k, v) in &stats.counts {
                    println!("  {k:10} {v}");
                }
                let row = |name: &str, m: &latte::metrics::Metrics| {
                    println!(
                        "  {name:10} MSE {:.5}  MAE {:.4}  DTW {:.3}  DFD {:.4}",
                        m.mse, m.mae, m.dtw, m.dfd
                    )
                };
                println!("naive copy:");
                row("overall", &stats.naive);
                for (k, m) in &stats.naive_by_type {
                    row(k, m);
                }
            }
            Ok(())
        }
        Some(Command::Train(t)) => {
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
            let encoder = language::load_sentence_encoder(&models_dir)?;
            let opts = model::train::TrainOptions {
                data: t.data,
                val: t.val,
                config,
                preset: t.preset,
                out: t.out,
                resume: t.resume,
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
                log_rrd: t.log_rrd,
                command_line: std::env::args().collect::<Vec<_>>().join(" "),
            };
            model::train::train(&opts, encoder)?;
            Ok(())
        }
        Some(Command::Eval(e)) => {
            let mut data = dataset::read_jsonl(&e.data)?;
            if let Some(n) = e.limit {
                data.truncate(n);
            }
            let encoder = language::load_sentence_encoder(&models_dir)?;
            let grounder = language::Grounder::new(encoder);
            let paths = if e.models.is_empty() {
                vec![model::default_model_path()]
            } else {
                e.models
            };
            let models: Vec<LoadedModel> = paths
                .iter()
                .map(|p| LoadedModel::load(p))
                .collect::<Result<_>>()?;
            let report = model::eval::evaluate(&data, &models, &grounder)?;
            if e.json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", model::eval::format_table(&report));
            }
            Ok(())
        }
        Some(Command::Models(ModelsCommand::Fetch { clip })) => {
            for line in models::fetch(&models_dir, clip)? {
                println!("{line}");
            }
            Ok(())
        }
        Some(Command::Models(ModelsCommand::List)) => {
            println!("models directory: {}", models_dir.display());
            for line in models::list(&models_dir) {
                println!("{line}");
            }
            Ok(())
        }
        Some(Command::Bench(b)) => {
            let report = latte::bench::run(&models_dir)?;
            if b.json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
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
            }
            Ok(())
        }
    }
}
