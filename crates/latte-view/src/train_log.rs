//! Training curves as a Rerun recording (`latte train --log-rrd`, `--connect`, `--spawn`): the
//! loss smoothed and sampled (so an hour's run stays small), the learning rate and the
//! validation error, on the `step` timeline, with a layout that opens ready.

use anyhow::Result;

use crate::stream::Sink;

/// Training steps per logged point of the smoothed loss and the learning rate.
pub const LOG_EVERY: usize = 25;

/// A Rerun recording of a training run.
pub struct TrainLog {
    rec: rerun::RecordingStream,
    staged: Option<latte_core::durable::Staged>,
}

/// Loss, validation error and learning rate, one plot each, on `step`.
pub fn blueprint() -> rerun::blueprint::Blueprint {
    use rerun::blueprint::*;
    Blueprint::new(Vertical::new([
        TimeSeriesView::new("training loss (smoothed)")
            .with_origin("/train")
            .into(),
        TimeSeriesView::new("validation: free-running MSE")
            .with_origin("/val")
            .into(),
        TimeSeriesView::new("learning rate")
            .with_origin("/lr")
            .into(),
    ]))
    .with_time_panel(TimePanel::new().with_timeline("step"))
}

impl TrainLog {
    pub fn create(sink: &Sink) -> Result<Self> {
        let staged = match sink {
            Sink::File(path) => Some(latte_core::durable::Staged::new(path)?),
            _ => None,
        };
        let rec = crate::stream::open(
            "latte-train",
            sink,
            staged.as_ref().map(|s| s.path()),
            blueprint(),
        )?;
        Ok(Self { rec, staged })
    }

    /// Called every step; logs every `LOG_EVERY`-th.
    pub fn step(&self, step: usize, smoothed_loss: f64, lr: f64) -> Result<()> {
        if !step.is_multiple_of(LOG_EVERY) {
            return Ok(());
        }
        self.rec.set_time_sequence("step", step as i64);
        self.rec
            .log("train/loss", &rerun::Scalars::single(smoothed_loss))?;
        self.rec.log("lr", &rerun::Scalars::single(lr))?;
        Ok(())
    }

    pub fn validation(&self, step: usize, val_mse: f64) -> Result<()> {
        self.rec.set_time_sequence("step", step as i64);
        self.rec.log("val/mse", &rerun::Scalars::single(val_mse))?;
        Ok(())
    }

    /// Flushes the stream; a file replaces its target only now, complete.
    pub fn finish(self) -> Result<()> {
        self.rec.flush_blocking()?;
        drop(self.rec);
        if let Some(s) = self.staged {
            s.commit()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thousand_step_log_is_small_and_holds_its_series() {
        let dir = std::env::temp_dir().join(format!("latte-train-log-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("curves.rrd");
        let log = TrainLog::create(&Sink::File(path.clone())).unwrap();
        for step in 0..1000 {
            log.step(step, 1.0 / (step as f64 + 1.0), 1e-3).unwrap();
            if step % 100 == 0 {
                log.validation(step, 0.5 / (step as f64 + 1.0)).unwrap();
            }
        }
        log.finish().unwrap();
        let size = std::fs::metadata(&path).unwrap().len();
        assert!(size <= 200_000, "{size} bytes");
        let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
        let mut rows: std::collections::BTreeMap<String, usize> = Default::default();
        use rerun::external::re_log_encoding::DecoderApp;
        use rerun::external::re_log_types::LogMsg;
        for msg in DecoderApp::decode_eager(file).unwrap() {
            if let LogMsg::ArrowMsg(_, arrow) = msg.unwrap() {
                let chunk = rerun::log::Chunk::from_arrow_msg(&arrow).unwrap();
                *rows.entry(chunk.entity_path().to_string()).or_default() += chunk.num_rows();
            }
        }
        assert_eq!(rows.get("/train/loss"), Some(&(1000 / LOG_EVERY)));
        assert_eq!(rows.get("/lr"), Some(&(1000 / LOG_EVERY)));
        assert_eq!(rows.get("/val/mse"), Some(&10));
        std::fs::remove_dir_all(&dir).ok();
    }
}
