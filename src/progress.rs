//! Progress bars (indicatif) and notes for latte-core's long work, and the training reporter
//! that also writes the curves to Rerun.

use std::sync::Mutex;

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};

use latte_core::model::train::{TrainObserver, TrainState};
use latte_core::{Progress, Unit};
use latte_view::train_log::TrainLog;

/// One bar at a time on stderr; notes print above it.
#[derive(Default)]
pub struct Bars {
    bar: Mutex<Option<ProgressBar>>,
}

impl Bars {
    fn with_bar(&self, f: impl FnOnce(&ProgressBar)) {
        if let Some(bar) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
            f(bar);
        }
    }

    fn set_message(&self, message: String) {
        self.with_bar(|b| b.set_message(message));
    }
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ")
}

impl Progress for Bars {
    fn begin(&self, what: &str, total: u64, unit: Unit) {
        let template = match unit {
            Unit::Bytes => "{msg:30} [{bar:30}] {bytes}/{total_bytes} ({eta})",
            Unit::Items => "{msg} [{bar:30}] {pos}/{len} ({eta})",
            Unit::Seconds => "{elapsed_precise} [{bar:30}] {msg} (ETA {eta})",
        };
        let bar = ProgressBar::new(total).with_style(style(template));
        bar.set_message(what.to_string());
        *self.bar.lock().unwrap_or_else(|e| e.into_inner()) = Some(bar);
    }

    fn advance(&self, done: u64) {
        self.with_bar(|b| b.inc(done));
    }

    fn end(&self) {
        if let Some(bar) = self.bar.lock().unwrap_or_else(|e| e.into_inner()).take() {
            bar.finish_and_clear();
        }
    }

    fn note(&self, message: &str) {
        let line = format!("latte: {message}");
        match self.bar.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
            Some(bar) => bar.suspend(|| eprintln!("{line}")),
            None => eprintln!("{line}"),
        }
    }
}

/// The bar `latte dataset generate` shows.
pub fn samples_bar(samples: u64) -> ProgressBar {
    ProgressBar::new(samples).with_style(style(
        "generating [{bar:30}] {pos}/{len} samples ({per_sec}, ETA {eta})",
    ))
}

/// `latte train`'s output: a time bar, a line per validation, and the curves in Rerun.
pub struct TrainReporter {
    bars: Bars,
    log: Option<TrainLog>,
    /// The first failure to write the curves; training goes on and it is reported at the end.
    log_error: Option<anyhow::Error>,
}

impl TrainReporter {
    pub fn new(curves: Option<&latte_view::stream::Sink>) -> Result<Self> {
        Ok(Self {
            bars: Bars::default(),
            log: curves.map(TrainLog::create).transpose()?,
            log_error: None,
        })
    }

    fn logged(&mut self, result: Result<()>) {
        if let Err(e) = result {
            self.log_error.get_or_insert(e);
        }
    }

    pub fn finish(self) -> Result<()> {
        if let Some(e) = self.log_error {
            return Err(e);
        }
        self.log.map_or(Ok(()), TrainLog::finish)
    }
}

impl Progress for TrainReporter {
    fn begin(&self, what: &str, total: u64, unit: Unit) {
        self.bars.begin(what, total, unit);
    }

    fn advance(&self, done: u64) {
        self.bars.advance(done);
    }

    fn end(&self) {
        self.bars.end();
    }

    fn note(&self, message: &str) {
        self.bars.note(message);
    }
}

impl TrainObserver for TrainReporter {
    fn on_step(&mut self, state: &TrainState, _loss: f64, smoothed: f64, lr: f64) {
        let logged = self
            .log
            .as_ref()
            .map_or(Ok(()), |l| l.step(state.step, smoothed, lr));
        self.logged(logged);
        self.bars.set_message(format!(
            "step {} epoch {} loss {smoothed:.3e}",
            state.step, state.epoch
        ));
    }

    fn on_validation(&mut self, state: &TrainState, val_mse: f64, lr: f64) {
        let logged = self
            .log
            .as_ref()
            .map_or(Ok(()), |l| l.validation(state.step, val_mse));
        self.logged(logged);
        self.bars.note(&format!(
            "step {:6}  epoch {:3}  val mse {val_mse:.3e}  best {:.3e}  lr {lr:.1e}",
            state.step,
            state.epoch,
            state.best_val_mse.unwrap_or(f64::NAN),
        ));
    }
}
