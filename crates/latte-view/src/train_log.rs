//! Training curves as a Rerun recording (`latte train --log-rrd`).

use std::path::Path;

use anyhow::{Context, Result};

/// A Rerun recording of the loss and the validation error on the `step` timeline.
pub struct TrainLog {
    rec: rerun::RecordingStream,
}

impl TrainLog {
    pub fn create(path: &Path) -> Result<Self> {
        let rec = rerun::RecordingStreamBuilder::new("latte-train")
            .save(path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Self { rec })
    }

    pub fn loss(&self, step: usize, loss: f64) -> Result<()> {
        self.rec.set_time_sequence("step", step as i64);
        self.rec.log("train/loss", &rerun::Scalars::single(loss))?;
        Ok(())
    }

    pub fn validation(&self, step: usize, val_mse: f64) -> Result<()> {
        self.rec.set_time_sequence("step", step as i64);
        self.rec.log("val/mse", &rerun::Scalars::single(val_mse))?;
        Ok(())
    }
}
