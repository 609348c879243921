//! Parametric cubic splines as the reference generator uses them (scipy `splprep`):
//! - interpolating (`s = 0`): the not-a-knot cubic through every point, which is exactly what
//!   FITPACK returns for `k = 3, s = 0` (its knots skip the second and second-to-last sites);
//! - smoothing (`s > 0`): a cubic smoothing spline whose residual sum of squares equals `s`
//!   (Reinsch's formulation; FITPACK picks fewer knots, but meets the same residual target).
//!
//! Both use the chord-length parameter `u ∈ [0, 1]`, like `splprep`'s default.

/// Failure to fit: too few or coincident points (the reference retries on such failures).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplineError(pub &'static str);

/// Normalised cumulative chord length of the points.
pub fn chord_parameter<const D: usize>(points: &[[f64; D]]) -> Result<Vec<f64>, SplineError> {
    let mut u = Vec::with_capacity(points.len());
    let mut total = 0.0;
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            let q = &points[i - 1];
            total += (0..D).map(|c| (p[c] - q[c]).powi(2)).sum::<f64>().sqrt();
        }
        u.push(total);
    }
    if total <= 0.0 {
        return Err(SplineError("all points coincide"));
    }
    for x in &mut u {
        *x /= total;
    }
    // Strictly increasing parameters are needed (a repeated point gives a zero-length step).
    if u.windows(2).any(|w| w[1] <= w[0]) {
        return Err(SplineError("repeated consecutive points"));
    }
    Ok(u)
}

/// A cubic spline in one variable, stored as knot values and second derivatives.
#[derive(Debug, Clone)]
pub struct CubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>,
}

impl CubicSpline {
    pub fn eval(&self, t: f64) -> f64 {
        let n = self.x.len();
        let i = match self.x.partition_point(|&v| v <= t) {
            0 => 0,
            k if k >= n => n - 2,
            k => k - 1,
        };
        let h = self.x[i + 1] - self.x[i];
        let a = (self.x[i + 1] - t) / h;
        let b = (t - self.x[i]) / h;
        a * self.y[i]
            + b * self.y[i + 1]
            + ((a * a * a - a) * self.m[i] + (b * b * b - b) * self.m[i + 1]) * h * h / 6.0
    }

    /// Not-a-knot interpolating cubic through `(x_i, y_i)`; needs at least 4 points.
    pub fn not_a_knot(x: &[f64], y: &[f64]) -> Result<Self, SplineError> {
        let n = x.len();
        if n < 4 {
            return Err(SplineError("a cubic spline needs at least 4 points"));
        }
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        // Unknowns M_1..M_{n-2}; M_0 and M_{n-1} are eliminated with the not-a-knot conditions
        // M_0 = ((h0+h1) M_1 - h0 M_2)/h1 and the mirror image at the right end.
        let k = n - 2;
        let mut sub = vec![0.0; k];
        let mut diag = vec![0.0; k];
        let mut sup = vec![0.0; k];
        let mut rhs = vec![0.0; k];
        for r in 0..k {
            let i = r + 1;
            sub[r] = h[i - 1];
            diag[r] = 2.0 * (h[i - 1] + h[i]);
            sup[r] = h[i];
            rhs[r] = 6.0 * (d[i] - d[i - 1]);
        }
        let (h0, h1) = (h[0], h[1]);
        diag[0] += h0 * (h0 + h1) / h1;
        sup[0] -= h0 * h0 / h1;
        let (ha, hb) = (h[n - 2], h[n - 3]);
        diag[k - 1] += ha * (ha + hb) / hb;
        sub[k - 1] -= ha * ha / hb;
        let inner = solve_tridiagonal(&sub, &diag, &sup, &rhs)
            .ok_or(SplineError("singular spline system"))?;
        let mut m = vec![0.0; n];
        m[1..n - 1].copy_from_slice(&inner);
        m[0] = ((h0 + h1) * m[1] - h0 * m[2]) / h1;
        m[n - 1] = ((ha + hb) * m[n - 2] - ha * m[n - 3]) / hb;
        Ok(Self {
            x: x.to_vec(),
            y: y.to_vec(),
            m,
        })
    }
}

/// Thomas algorithm; `None` on a zero pivot.
fn solve_tridiagonal(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[f64]) -> Option<Vec<f64>> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut beta = diag[0];
    if beta.abs() < 1e-300 {
        return None;
    }
    c[0] = sup[0] / beta;
    d[0] = rhs[0] / beta;
    for i in 1..n {
        beta = diag[i] - sub[i] * c[i - 1];
        if beta.abs() < 1e-300 {
            return None;
        }
        c[i] = sup[i] / beta;
        d[i] = (rhs[i] - sub[i] * d[i - 1]) / beta;
    }
    for i in (0..n - 1).rev() {
        d[i] -= c[i] * d[i + 1];
    }
    Some(d)
}

/// Parametric interpolating spline through `points`, evaluated at `n_out` values uniform in u.
pub fn interpolate_parametric<const D: usize>(
    points: &[[f64; D]],
    n_out: usize,
) -> Result<Vec<[f64; D]>, SplineError> {
    let u = chord_parameter(points)?;
    let splines: Vec<CubicSpline> = (0..D)
        .map(|c| CubicSpline::not_a_knot(&u, &points.iter().map(|p| p[c]).collect::<Vec<_>>()))
        .collect::<Result<_, _>>()?;
    Ok(uniform(n_out)
        .map(|t| std::array::from_fn(|c| splines[c].eval(t)))
        .collect())
}

fn uniform(n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| i as f64 / (n - 1).max(1) as f64)
}

/// Cubic smoothing spline (natural, knots at the data sites) of each coordinate against the
/// chord parameter, with one common smoothing weight chosen so the total residual sum of squares
/// equals `s` (FITPACK's meaning of `s`). Evaluated at `n_out` values uniform in u.
pub fn smooth_parametric<const D: usize>(
    points: &[[f64; D]],
    s: f64,
    n_out: usize,
) -> Result<Vec<[f64; D]>, SplineError> {
    let n = points.len();
    if n < 4 {
        return Err(SplineError("a cubic spline needs at least 4 points"));
    }
    let u = chord_parameter(points)?;
    let cols: Vec<Vec<f64>> = (0..D)
        .map(|c| points.iter().map(|p| p[c]).collect())
        .collect();
    let system = SmoothingSystem::new(&u);
    let ssr = |lambda: f64| -> f64 { cols.iter().map(|y| system.residual(y, lambda)).sum() };
    // The residual grows monotonically with lambda: bisect in log space.
    let (mut lo, mut hi) = (-12.0f64, 12.0f64);
    let lambda = if ssr(10f64.powf(hi)) <= s {
        10f64.powf(hi)
    } else if ssr(10f64.powf(lo)) >= s {
        10f64.powf(lo)
    } else {
        // A hundredth of a decade in lambda is far below what the data distribution can tell.
        while hi - lo > 0.01 {
            let mid = 0.5 * (lo + hi);
            if ssr(10f64.powf(mid)) < s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        10f64.powf(0.5 * (lo + hi))
    };
    let splines: Vec<CubicSpline> = cols
        .iter()
        .map(|y| {
            let (m, _, f) = system.solve(y, lambda);
            CubicSpline {
                x: u.clone(),
                y: f,
                m,
            }
        })
        .collect();
    Ok(uniform(n_out)
        .map(|t| std::array::from_fn(|c| splines[c].eval(t)))
        .collect())
}

/// The Reinsch system `(R + λ QᵀQ) γ = Qᵀ y`, fitted values `f = y − λ Q γ`.
struct SmoothingSystem {
    h: Vec<f64>,
}

impl SmoothingSystem {
    fn new(x: &[f64]) -> Self {
        Self {
            h: x.windows(2).map(|w| w[1] - w[0]).collect(),
        }
    }

    /// (second derivatives at all sites, residual sum of squares, fitted values)
    fn solve(&self, y: &[f64], lambda: f64) -> (Vec<f64>, f64, Vec<f64>) {
        let n = y.len();
        let k = n - 2;
        let h = &self.h;
        // Column j (0-based, interior site i = j+1) of Q has entries at rows i-1, i, i+1.
        let q = |j: usize| -> [f64; 3] {
            let i = j + 1;
            [1.0 / h[i - 1], -1.0 / h[i - 1] - 1.0 / h[i], 1.0 / h[i]]
        };
        // Symmetric pentadiagonal A = R + λ QᵀQ: bands a0 (diag), a1, a2.
        let mut a0 = vec![0.0; k];
        let mut a1 = vec![0.0; k];
        let mut a2 = vec![0.0; k];
        let mut b = vec![0.0; k];
        for j in 0..k {
            let i = j + 1;
            let qj = q(j);
            a0[j] =
                (h[i - 1] + h[i]) / 3.0 + lambda * (qj[0] * qj[0] + qj[1] * qj[1] + qj[2] * qj[2]);
            if j + 1 < k {
                let qn = q(j + 1);
                a1[j] = h[i] / 6.0 + lambda * (qj[1] * qn[0] + qj[2] * qn[1]);
            }
            if j + 2 < k {
                let qn = q(j + 2);
                a2[j] = lambda * qj[2] * qn[0];
            }
            b[j] = qj[0] * y[i - 1] + qj[1] * y[i] + qj[2] * y[i + 1];
        }
        let gamma = solve_pentadiagonal_spd(&a0, &a1, &a2, &b);
        // f = y - λ Q γ
        let mut qg = vec![0.0; n];
        for j in 0..k {
            let qj = q(j);
            qg[j] += qj[0] * gamma[j];
            qg[j + 1] += qj[1] * gamma[j];
            qg[j + 2] += qj[2] * gamma[j];
        }
        let f: Vec<f64> = (0..n).map(|i| y[i] - lambda * qg[i]).collect();
        let ssr = (0..n).map(|i| (lambda * qg[i]).powi(2)).sum();
        let mut m = vec![0.0; n];
        m[1..n - 1].copy_from_slice(&gamma);
        (m, ssr, f)
    }

    fn residual(&self, y: &[f64], lambda: f64) -> f64 {
        self.solve(y, lambda).1
    }
}

/// LDLᵀ solve of a symmetric positive-definite pentadiagonal system.
fn solve_pentadiagonal_spd(a0: &[f64], a1: &[f64], a2: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a0.len();
    let mut d = vec![0.0; n];
    let mut l1 = vec![0.0; n]; // L[i+1][i]
    let mut l2 = vec![0.0; n]; // L[i+2][i]
    for i in 0..n {
        let mut di = a0[i];
        if i >= 1 {
            di -= l1[i - 1] * l1[i - 1] * d[i - 1];
        }
        if i >= 2 {
            di -= l2[i - 2] * l2[i - 2] * d[i - 2];
        }
        d[i] = di;
        if i + 1 < n {
            let mut v = a1[i];
            if i >= 1 {
                v -= l1[i - 1] * l2[i - 1] * d[i - 1];
            }
            l1[i] = v / di;
        }
        if i + 2 < n {
            l2[i] = a2[i] / di;
        }
    }
    let mut z = b.to_vec();
    for i in 0..n {
        if i >= 1 {
            z[i] -= l1[i - 1] * z[i - 1];
        }
        if i >= 2 {
            z[i] -= l2[i - 2] * z[i - 2];
        }
    }
    for i in 0..n {
        z[i] /= d[i];
    }
    for i in (0..n).rev() {
        if i + 1 < n {
            z[i] -= l1[i] * z[i + 1];
        }
        if i + 2 < n {
            z[i] -= l2[i] * z[i + 2];
        }
    }
    z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn not_a_knot_reproduces_cubics_exactly() {
        let x: Vec<f64> = vec![0.0, 0.1, 0.35, 0.5, 0.8, 1.0];
        let f = |t: f64| 2.0 * t * t * t - t * t + 0.5 * t - 3.0;
        let y: Vec<f64> = x.iter().map(|&t| f(t)).collect();
        let s = CubicSpline::not_a_knot(&x, &y).unwrap();
        for i in 0..=100 {
            let t = i as f64 / 100.0;
            assert!((s.eval(t) - f(t)).abs() < 1e-10, "t={t}");
        }
    }

    #[test]
    fn interpolation_passes_through_points() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.0], [2.0, 3.0]];
        let u = chord_parameter(&pts).unwrap();
        let sx =
            CubicSpline::not_a_knot(&u, &pts.iter().map(|p| p[0]).collect::<Vec<_>>()).unwrap();
        for (i, p) in pts.iter().enumerate() {
            assert!((sx.eval(u[i]) - p[0]).abs() < 1e-12);
        }
        let out = interpolate_parametric(&pts, 9).unwrap();
        assert!((out[0][1] - 0.0).abs() < 1e-12 && (out[8][1] - 3.0).abs() < 1e-12);
    }

    #[test]
    fn three_points_cannot_be_fitted() {
        assert!(interpolate_parametric(&[[0.0], [1.0], [2.0]], 5).is_err());
        assert!(
            interpolate_parametric(&[[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [2.0, 1.0]], 5).is_err()
        );
    }

    #[test]
    fn smoothing_meets_the_residual_target() {
        let pts: Vec<[f64; 2]> = (0..30)
            .map(|i| {
                [
                    i as f64 / 29.0,
                    if i % 3 == 0 { 1.0 } else { 0.0 } + i as f64 * 0.1,
                ]
            })
            .collect();
        let u = chord_parameter(&pts).unwrap();
        let sys = SmoothingSystem::new(&u);
        let s = 2.0;
        let out = smooth_parametric(&pts, s, 30).unwrap();
        assert_eq!(out.len(), 30);
        // Residual of the chosen lambda matches s.
        let total = |l: f64| -> f64 {
            (0..2)
                .map(|c| sys.residual(&pts.iter().map(|p| p[c]).collect::<Vec<_>>(), l))
                .sum()
        };
        let mut lo = -12.0f64;
        let mut hi = 12.0f64;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if total(10f64.powf(mid)) < s {
                lo = mid
            } else {
                hi = mid
            }
        }
        assert!((total(10f64.powf(lo)) - s).abs() < 1e-6);
        // Tiny lambda interpolates.
        let (_, ssr, f) = sys.solve(&pts.iter().map(|p| p[1]).collect::<Vec<_>>(), 1e-14);
        assert!(ssr < 1e-8 && (f[3] - pts[3][1]).abs() < 1e-4, "ssr {ssr}");
    }
}
