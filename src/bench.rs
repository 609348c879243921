//! `latte bench`: the speed of each stage on this machine, against the project's targets.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use candle_core::{DType, Device};
use candle_nn::{VarBuilder, VarMap};
use serde::Serialize;

use latte_core::constraints::Admissible;
use latte_core::dataset::{self, GeneratorConfig};
use latte_core::execution;
use latte_core::language::{self, Backend};
use latte_core::model::{DecoderKind, Latte, LoadedModel, ModelCard, ModelConfig};
use latte_core::pipeline::{EditRequest, Engine, Pipeline};
use latte_core::scene::Scene;

#[derive(Clone, Debug, Serialize)]
pub struct BenchResult {
    pub name: String,
    pub value: f64,
    pub unit: String,
    pub comparison: String,
    pub target: f64,
    pub met: bool,
}

fn result(name: &str, value: f64, unit: &str, at_most: bool, target: f64) -> BenchResult {
    BenchResult {
        name: name.into(),
        value,
        unit: unit.into(),
        comparison: if at_most { "≤".into() } else { "≥".into() },
        target,
        met: if at_most {
            value <= target
        } else {
            value >= target
        },
    }
}

/// One edit of `scene` with `engine` at the default locality.
fn edit(pipeline: &Pipeline, scene: &Scene, command: &str, engine: Engine) -> Result<()> {
    pipeline.edit(&EditRequest {
        engine,
        ..EditRequest::new(scene, command)
    })?;
    Ok(())
}

/// Mean milliseconds of `f` over `n` runs after two warm-up runs.
fn time_ms(n: usize, mut f: impl FnMut() -> Result<()>) -> Result<f64> {
    f()?;
    f()?;
    let t = Instant::now();
    for _ in 0..n {
        f()?;
    }
    Ok(t.elapsed().as_secs_f64() * 1000.0 / n as f64)
}

pub fn run(models_dir: &Path) -> Result<Vec<BenchResult>> {
    let mut out = Vec::new();
    let t = Instant::now();
    let n = 4000;
    dataset::generate(n, 1, &GeneratorConfig::default(), &|_| {});
    out.push(result(
        "dataset generation (all cores)",
        n as f64 / t.elapsed().as_secs_f64(),
        "samples/s",
        false,
        2000.0,
    ));

    // Built in, so that the benchmark runs wherever the binary is (not only in its checkout).
    let kitchen = Scene::parse(
        include_str!("../scenes/kitchen.ron"),
        Path::new("scenes/kitchen.ron"),
    )?;
    let original = kitchen.trajectory().resample(40);
    let mut predicted = original.clone();
    for (i, w) in predicted.waypoints.iter_mut().enumerate() {
        w.position[2] -= 0.15 * (i as f64 / 39.0 * std::f64::consts::PI).sin();
        w.speed *= 1.5;
    }
    let region = Admissible::from_scene(&kitchen);
    let limits = kitchen.limits(&original);
    out.push(result(
        "post-processing + re-timing, 40 waypoints, 14 objects",
        time_ms(200, || {
            let adjusted = region.shape(&original, &predicted, kitchen.fixed);
            execution::retime(&adjusted.trajectory, &original, &limits);
            Ok(())
        })?,
        "ms",
        true,
        1.0,
    ));

    let encoder = language::load_sentence_encoder(models_dir)?;
    let backend = match encoder.backend() {
        Backend::RowKernels => "row kernels",
        Backend::Candle => "candle-transformers bert",
    };
    // 11 words and one of four more: 12 word pieces (14 tokens with [CLS] and [SEP]).
    let command = "please go a little slower when passing close to the glass";
    let mut k = 0;
    out.push(result(
        &format!("sentence encoder ({backend}), one 12-token command"),
        time_ms(20, || {
            k += 1;
            let text = format!("{command} {}", ["now", "then", "too", "here"][k % 4]);
            encoder.encode_uncached(&[&text])?;
            Ok(())
        })?,
        "ms",
        true,
        10.0,
    ));
    let batch: Vec<String> = (0..64)
        .map(|i| format!("stay further away from object number {i}"))
        .collect();
    let refs: Vec<&str> = batch.iter().map(|s| s.as_str()).collect();
    let ms = time_ms(3, || {
        encoder.encode_uncached(&refs)?;
        Ok(())
    })?;
    out.push(result(
        &format!("sentence encoder ({backend}), batched"),
        64.0 * 1000.0 / ms,
        "texts/s",
        false,
        100.0,
    ));

    let model = Arc::new(LoadedModel::builtin()?);
    let decoder = model.card.config.decoder;
    let name = format!("command → trajectory, {} ({decoder:?})", model.name);
    let pipeline = Pipeline::new(encoder.clone(), Some(model))?;
    edit(&pipeline, &kitchen, command, Engine::Model)?;
    out.push(result(
        &name,
        time_ms(20, || edit(&pipeline, &kitchen, command, Engine::Model))?,
        "ms",
        true,
        if decoder == DecoderKind::Parallel {
            5.0
        } else {
            40.0
        },
    ));
    // The editor's edit stack: five layers replayed from the scene's trajectory, and again
    // after the last one is re-tuned (the four before it come from the replay cache).
    let stack = Scene {
        edits: [
            "stay further away from the kettle",
            "go slower near the toaster",
            "move a bit to the left",
            "get closer to the bowl",
            "raise it a little",
        ]
        .iter()
        .map(|c| latte_core::layers::Layer::new(c, Engine::Model, 0.5))
        .collect(),
        ..kitchen.clone()
    };
    out.push(result(
        "edit stack, 5 layers (latte-small) on the kitchen scene, replayed",
        time_ms(10, || {
            let cache = &mut latte_core::layers::ReplayCache::default();
            latte_core::layers::replay(&pipeline, &stack, None, cache)?;
            Ok(())
        })?,
        "ms",
        true,
        50.0,
    ));
    let mut cache = latte_core::layers::ReplayCache::default();
    let mut retuned = stack.clone();
    let mut step = 0;
    out.push(result(
        "edit stack, the last of 5 layers re-tuned",
        time_ms(10, || {
            step += 1;
            retuned.edits[4].locality = 0.3 + 0.05 * (step % 8) as f64;
            latte_core::layers::replay(&pipeline, &retuned, None, &mut cache)?;
            Ok(())
        })?,
        "ms",
        true,
        50.0,
    ));
    // How smooth edits are: over a command of every change type on the kitchen scene, the
    // worst excess of the sharpest turn over 1.5× the original's (the bound is +10°).
    let mut excess = f64::NEG_INFINITY;
    for template in execution::COMMANDS_OF_EVERY_CHANGE {
        let command = template.replace("{obj}", "kettle");
        let edit = pipeline.edit(&EditRequest::new(&kitchen, &command))?;
        excess = excess.max(
            execution::sharpest_turn_deg(&edit.modified)
                - execution::TURN_FACTOR * execution::sharpest_turn_deg(&edit.original),
        );
    }
    out.push(result(
        "sharpest turn − 1.5× original's, worst of 12 commands",
        excess,
        "degrees",
        true,
        10.0,
    ));
    let pipeline = Pipeline::new(encoder.clone(), None)?;
    out.push(result(
        "command → trajectory, field engine",
        time_ms(10, || edit(&pipeline, &kitchen, command, Engine::Field))?,
        "ms",
        true,
        40.0,
    ));
    // The paper's autoregressive decoder at the `light` size through the whole pipeline
    // (saved, loaded like a shipped model, grounding and post-processing included). Untrained:
    // the speed does not depend on the weights.
    let dir = std::env::temp_dir().join(format!("latte-bench-{}", std::process::id()));
    let weights = dir.join("light-autoregressive.safetensors");
    let cfg = ModelConfig::light();
    let vm = VarMap::new();
    Latte::new(VarBuilder::from_varmap(&vm, DType::F32, &Device::Cpu), &cfg)?;
    let card = ModelCard {
        config: cfg,
        sentence_encoder: encoder.model_id().into(),
        training: serde_json::json!({"note": "untrained, for `latte bench`"}),
    };
    latte_core::model::save(&vm, &card, &weights)?;
    let light = Arc::new(LoadedModel::load(&weights)?);
    let _ = std::fs::remove_dir_all(&dir);
    let pipeline = Pipeline::new(encoder.clone(), Some(light))?;
    out.push(result(
        "command → trajectory, light (Autoregressive, KV cache, 39 steps)",
        time_ms(10, || edit(&pipeline, &kitchen, command, Engine::Model))?,
        "ms",
        true,
        40.0,
    ));
    Ok(out)
}
