//! `latte eval`: the paper's metrics for naive copy, the no-language ablation and each model,
//! overall and per change type, with target-identification accuracy and inference time.

use std::collections::BTreeMap;
use std::time::Instant;

use anyhow::Result;
use serde::Serialize;

use super::train::{Prepared, prepare};
use super::{LoadedModel, ModelInput};
use crate::dataset::Sample;
use crate::language::Grounder;
use crate::metrics::{Metrics, MetricsMean, sample_metrics};
use crate::trajectory::{Trajectory, Waypoint};

#[derive(Clone, Debug, Serialize)]
pub struct EvalRow {
    pub name: String,
    pub overall: Metrics,
    pub by_type: BTreeMap<String, Metrics>,
    pub target_accuracy: Option<f64>,
    pub ms_per_sample: f64,
    /// Per change type (dist, speed): the share of the row's change that falls on waypoints the
    /// generator leaves untouched, i.e. change where the command did not put it.
    pub stray_change: BTreeMap<String, f64>,
}

/// A waypoint the generator moved less than this (position for distance, speed for speed
/// changes) counts as untouched.
const UNTOUCHED: f64 = 1e-4;

/// The share of each row's change (|prediction − input|) on the generator's untouched
/// waypoints, per change type; cartesian changes move every waypoint and are left out.
fn stray_change(samples: &[Sample], preds: &[Vec<Waypoint>]) -> BTreeMap<String, f64> {
    let mut sums: BTreeMap<String, (f64, f64)> = BTreeMap::new();
    for (s, p) in samples.iter().zip(preds) {
        let change = |a: &Waypoint, b: &Waypoint| match s.change_type {
            crate::vocab::ChangeType::Dist => crate::trajectory::distance3(a.position, b.position),
            crate::vocab::ChangeType::Speed => (a.speed - b.speed).abs(),
            crate::vocab::ChangeType::Cartesian => 0.0,
        };
        if s.change_type == crate::vocab::ChangeType::Cartesian {
            continue;
        }
        let e = sums.entry(s.change_type.name().into()).or_default();
        for ((input, truth), pred) in s.input_traj.iter().zip(&s.output_traj).zip(p) {
            let moved = change(input, pred);
            e.1 += moved;
            if change(input, truth) <= UNTOUCHED {
                e.0 += moved;
            }
        }
    }
    sums.into_iter()
        .map(|(k, (stray, all))| (k, if all > 0.0 { stray / all } else { 0.0 }))
        .collect()
}

#[derive(Clone, Debug, Serialize)]
pub struct EvalReport {
    pub samples: usize,
    pub rows: Vec<EvalRow>,
}

fn row(
    name: &str,
    samples: &[Sample],
    preds: &[Vec<Waypoint>],
    accuracy: Option<f64>,
    ms: f64,
) -> EvalRow {
    let mut all = MetricsMean::default();
    let mut by: BTreeMap<String, MetricsMean> = BTreeMap::new();
    for (s, p) in samples.iter().zip(preds) {
        let m = sample_metrics(p, &s.output_traj);
        all.add(m);
        by.entry(s.change_type.name().into()).or_default().add(m);
    }
    EvalRow {
        name: name.into(),
        overall: all.mean(),
        by_type: by.into_iter().map(|(k, v)| (k, v.mean())).collect(),
        target_accuracy: accuracy,
        ms_per_sample: ms,
        stray_change: stray_change(samples, preds),
    }
}

/// Share of object-referring samples whose grounding argmax is the named object.
pub fn target_accuracy(samples: &[Sample], grounder: &Grounder) -> Result<Option<f64>> {
    let mut hits = 0usize;
    let mut total = 0usize;
    for s in samples {
        let Some(truth) = s.referred_object() else {
            continue;
        };
        let g = grounder.ground_names(&s.text, &s.obj_names)?;
        let best = g
            .scores
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, _)| i);
        total += 1;
        hits += (best == Some(truth)) as usize;
    }
    Ok((total > 0).then(|| hits as f64 / total as f64))
}

/// Each prediction kept as the model engine keeps its network's change (`confine::to_effect`):
/// to the effect the lexicon reads (else the model's intent head's best reading) and the
/// grounded object.
fn confined(
    model: &LoadedModel,
    samples: &[Sample],
    prepared: &[Prepared],
    preds: &[Vec<Waypoint>],
) -> Result<Vec<Vec<Waypoint>>> {
    let mut out = Vec::with_capacity(preds.len());
    for ((s, p), pred) in samples.iter().zip(prepared).zip(preds) {
        let referred = p.referred;
        let effect = match crate::lexicon::read(&s.text, referred.is_some()) {
            Some(r) => Some(r.sense.effect(referred.is_some())),
            None => model.read_intent(&p.input)?.map(|e| e[0].0),
        };
        let Some(effect) = effect else {
            out.push(pred.clone());
            continue;
        };
        let input = Trajectory::new(s.input_traj.clone());
        let kept = crate::confine::to_effect(
            effect,
            &input,
            &Trajectory::new(pred.clone()),
            referred.map(|i| s.obj_poses[i]),
            s.locality_factor,
        );
        out.push(kept.waypoints);
    }
    Ok(out)
}

fn predict_all(model: &LoadedModel, inputs: &[&ModelInput]) -> Result<(Vec<Vec<Waypoint>>, f64)> {
    let t = Instant::now();
    let mut out = Vec::with_capacity(inputs.len());
    for chunk in inputs.chunks(64) {
        out.extend(model.predict(chunk)?);
    }
    Ok((
        out,
        t.elapsed().as_secs_f64() * 1000.0 / inputs.len().max(1) as f64,
    ))
}

pub fn evaluate(
    samples: &[Sample],
    models: &[LoadedModel],
    grounder: &Grounder,
    progress: &dyn crate::Progress,
) -> Result<EvalReport> {
    if samples.is_empty() {
        anyhow::bail!("there are no samples to evaluate (is --limit 0?)");
    }
    let accuracy = target_accuracy(samples, grounder)?;
    let mut rows = vec![row(
        "naive",
        samples,
        &samples
            .iter()
            .map(|s| s.input_traj.clone())
            .collect::<Vec<_>>(),
        None,
        0.0,
    )];
    if models.is_empty() {
        return Ok(EvalReport {
            samples: samples.len(),
            rows,
        });
    }
    let prepared: Vec<Prepared> = prepare(samples, grounder, "evaluation set", progress)?;
    // No-language ablation: the first model given an empty command.
    let empty = grounder.encoder.encode("")?;
    let blind: Vec<ModelInput> = prepared
        .iter()
        .map(|p| ModelInput {
            text: empty.clone(),
            grounding: vec![1.0 / p.input.objects.len().max(1) as f32; p.input.objects.len()],
            ..p.input.clone()
        })
        .collect();
    let (preds, ms) = predict_all(&models[0], &blind.iter().collect::<Vec<_>>())?;
    rows.push(row("no-language", samples, &preds, None, ms));
    let inputs: Vec<&ModelInput> = prepared.iter().map(|p| &p.input).collect();
    for m in models {
        let (preds, ms) = predict_all(m, &inputs)?;
        rows.push(row(&m.name, samples, &preds, accuracy, ms));
        let kept = confined(m, samples, &prepared, &preds)?;
        rows.push(row(
            &format!("{} kept", m.name),
            samples,
            &kept,
            accuracy,
            ms,
        ));
    }
    Ok(EvalReport {
        samples: samples.len(),
        rows,
    })
}

/// The table as text, with each metric's ratio to naive.
pub fn format_table(report: &EvalReport) -> String {
    let naive = report.rows[0].overall;
    let mut s = format!("{} samples\n", report.samples);
    s += &format!(
        "{:<16} {:>9} {:>6} {:>9} {:>6} {:>7} {:>6} {:>7} {:>6} {:>8} {:>9}\n",
        "row", "MSE", "×", "MAE", "×", "DTW", "×", "DFD", "×", "target", "ms/sample"
    );
    for r in &report.rows {
        let o = r.overall;
        s += &format!(
            "{:<16} {:>9.5} {:>6.2} {:>9.5} {:>6.2} {:>7.3} {:>6.2} {:>7.4} {:>6.2} {:>8} {:>9.2}\n",
            r.name,
            o.mse,
            o.mse / naive.mse,
            o.mae,
            o.mae / naive.mae,
            o.dtw,
            o.dtw / naive.dtw,
            o.dfd,
            o.dfd / naive.dfd,
            r.target_accuracy
                .map(|a| format!("{:.1}%", 100.0 * a))
                .unwrap_or_else(|| "-".into()),
            r.ms_per_sample
        );
    }
    s += "\nper change type (MSE / DTW):\n";
    for r in &report.rows {
        s += &format!("{:<16}", r.name);
        for (k, m) in &r.by_type {
            let nk = report.rows[0].by_type.get(k).copied().unwrap_or_default();
            s += &format!(
                "  {k}: {:.5} ({:.2}×) / {:.3} ({:.2}×)",
                m.mse,
                m.mse / nk.mse,
                m.dtw,
                m.dtw / nk.dtw
            );
        }
        s += "\n";
    }
    s += "\nchange on waypoints the generator leaves untouched (share of the row's change):\n";
    for r in report.rows.iter().skip(1) {
        s += &format!("{:<16}", r.name);
        for (k, v) in &r.stray_change {
            s += &format!("  {k}: {:.1}%", 100.0 * v);
        }
        s += "\n";
    }
    s
}
