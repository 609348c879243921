//! The paper's trajectory metrics (paper §IV-B): computed on waypoints 1..N−1 (the start is shared),
//! all four channels together, Euclidean distance in R⁴; per sample, then averaged.

use serde::{Deserialize, Serialize};

use crate::trajectory::Waypoint;

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub mse: f64,
    pub mae: f64,
    pub dtw: f64,
    pub dfd: f64,
}

/// Euclidean distance in R⁴ (position and speed together, as the paper measures).
fn dist4(a: &Waypoint, b: &Waypoint) -> f64 {
    let (a, b) = (a.to_array(), b.to_array());
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2) + (a[3] - b[3]).powi(2))
        .sqrt()
}

fn channel_differences(p: &Waypoint, t: &Waypoint) -> [f64; 4] {
    let (p, t) = (p.to_array(), t.to_array());
    std::array::from_fn(|c| p[c] - t[c])
}

/// Mean of squared element differences.
pub fn mse(pred: &[Waypoint], truth: &[Waypoint]) -> f64 {
    let s: f64 = pred
        .iter()
        .zip(truth)
        .map(|(p, t)| channel_differences(p, t).map(|d| d * d).iter().sum::<f64>())
        .sum();
    s / (4 * pred.len()) as f64
}

/// Mean of absolute element differences.
pub fn mae(pred: &[Waypoint], truth: &[Waypoint]) -> f64 {
    let s: f64 = pred
        .iter()
        .zip(truth)
        .map(|(p, t)| channel_differences(p, t).map(f64::abs).iter().sum::<f64>())
        .sum();
    s / (4 * pred.len()) as f64
}

/// Classic unconstrained dynamic time warping: the cost summed along the best warping path
/// (not normalised).
pub fn dtw(a: &[Waypoint], b: &[Waypoint]) -> f64 {
    warp(a, b, |cost, best| cost + best)
}

/// Discrete Fréchet distance.
pub fn dfd(a: &[Waypoint], b: &[Waypoint]) -> f64 {
    warp(a, b, f64::max)
}

/// D(0,0) = c(0,0); D(i,j) = combine(c(i,j), min(D(i−1,j), D(i,j−1), D(i−1,j−1))).
fn warp(a: &[Waypoint], b: &[Waypoint], combine: impl Fn(f64, f64) -> f64) -> f64 {
    let (n, m) = (a.len(), b.len());
    if n == 0 || m == 0 {
        return 0.0;
    }
    let mut prev = vec![f64::INFINITY; m];
    let mut cur = vec![f64::INFINITY; m];
    for i in 0..n {
        for j in 0..m {
            let c = dist4(&a[i], &b[j]);
            cur[j] = if i == 0 && j == 0 {
                c
            } else {
                let mut best = f64::INFINITY;
                if i > 0 {
                    best = best.min(prev[j]);
                }
                if j > 0 {
                    best = best.min(cur[j - 1]);
                }
                if i > 0 && j > 0 {
                    best = best.min(prev[j - 1]);
                }
                combine(c, best)
            };
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[m - 1]
}

/// All four metrics for one sample, on waypoints 1.. (the shared start is excluded).
pub fn sample_metrics(pred: &[Waypoint], truth: &[Waypoint]) -> Metrics {
    let (p, t) = (&pred[1.min(pred.len())..], &truth[1.min(truth.len())..]);
    Metrics {
        mse: mse(p, t),
        mae: mae(p, t),
        dtw: dtw(p, t),
        dfd: dfd(p, t),
    }
}

/// Running mean of per-sample metrics.
#[derive(Clone, Copy, Debug, Default)]
pub struct MetricsMean {
    sum: Metrics,
    pub count: usize,
}

impl MetricsMean {
    pub fn add(&mut self, m: Metrics) {
        self.sum.mse += m.mse;
        self.sum.mae += m.mae;
        self.sum.dtw += m.dtw;
        self.sum.dfd += m.dfd;
        self.count += 1;
    }

    pub fn mean(&self) -> Metrics {
        let n = self.count.max(1) as f64;
        Metrics {
            mse: self.sum.mse / n,
            mae: self.sum.mae / n,
            dtw: self.sum.dtw / n,
            dfd: self.sum.dfd / n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[f64]) -> Vec<Waypoint> {
        v.iter()
            .map(|&x| Waypoint::new([x, 0.0, 0.0], 0.0))
            .collect()
    }

    fn rows<const N: usize>(r: [[f64; 4]; N]) -> Vec<Waypoint> {
        r.into_iter().map(Waypoint::from_array).collect()
    }

    #[test]
    fn mse_and_mae_by_hand() {
        let a = rows([[1.0, 2.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]);
        let b = rows([[0.0; 4]; 2]);
        // squares: 1 + 4 + 1 = 6 over 8 elements; abs: 1 + 2 + 1 = 4 over 8.
        assert!((mse(&a, &b) - 0.75).abs() < 1e-15);
        assert!((mae(&a, &b) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn dtw_by_hand() {
        // a = 0,1,2 ; b = 0,2 : best path (0,0)=0, (1,0)=1 or (1,1)=1, (2,1)=0 → 1.
        assert!((dtw(&pts(&[0.0, 1.0, 2.0]), &pts(&[0.0, 2.0])) - 1.0).abs() < 1e-15);
        // Identical sequences cost nothing; a constant offset of 1 over 3 points costs 3.
        assert_eq!(dtw(&pts(&[0.0, 1.0, 2.0]), &pts(&[0.0, 1.0, 2.0])), 0.0);
        assert!((dtw(&pts(&[0.0, 1.0, 2.0]), &pts(&[1.0, 2.0, 3.0])) - 2.0).abs() < 1e-15);
        // Euclidean in R⁴: a (3,4) offset in (x, v) costs 5.
        assert!((dtw(&rows([[0.0; 4]]), &rows([[3.0, 0.0, 0.0, 4.0]])) - 5.0).abs() < 1e-15);
    }

    #[test]
    fn dfd_by_hand() {
        assert!((dfd(&pts(&[0.0, 1.0, 2.0]), &pts(&[1.0, 2.0, 3.0])) - 1.0).abs() < 1e-15);
        // Frechet takes the bottleneck: 0,5 vs 0,0 → 5.
        assert!((dfd(&pts(&[0.0, 5.0]), &pts(&[0.0, 0.0])) - 5.0).abs() < 1e-15);
        assert!((dfd(&pts(&[0.0, 1.0, 2.0]), &pts(&[0.0, 2.0])) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn sample_metrics_skip_the_start() {
        let a = rows([[9.0, 9.0, 9.0, 9.0], [0.0; 4], [0.0; 4]]);
        let b = rows([[0.0; 4]; 3]);
        assert_eq!(sample_metrics(&a, &b), Metrics::default());
    }
}
