//! Linear layers for a few input rows (one autoregressive step).
//!
//! For one row, candle's gemm spends most of its time packing operands: an autoregressive step
//! of the `light` decoder ran at 9 GB/s of weights, a quarter of what this machine's memory
//! gives one core. A plain dot product per output, over the weight rows as stored, reads each
//! weight once. Used only when nothing needs gradients (inference weights are not variables),
//! so training keeps candle's differentiable path.

use candle_core::{CpuStorage, CustomOp2, CustomOp3, DType, Layout, Module, Result, Shape, Tensor};
use candle_nn::Linear;

/// Inputs with more rows than this go through candle's matmul, which is faster there.
const MAX_ROWS: usize = 4;

/// A `Linear` whose forward takes the dot-product path for a few rows at inference.
#[derive(Clone, Debug)]
pub struct Proj {
    linear: Linear,
    /// The weights in half precision, made on first use: inference weights never change, and
    /// half the bytes keep a decoder step's weights (5 MB for `light`) inside the L3 cache.
    half: std::sync::OnceLock<Option<HalfWeights>>,
}

#[derive(Clone, Debug)]
struct HalfWeights {
    w: Vec<u16>,
    b: Option<Vec<f32>>,
}

impl Proj {
    pub fn new(linear: Linear) -> Self {
        Self {
            linear,
            half: std::sync::OnceLock::new(),
        }
    }

    fn half(&self) -> Option<&HalfWeights> {
        if !has_f16c() {
            return None;
        }
        self.half
            .get_or_init(|| {
                let w = self
                    .linear
                    .weight()
                    .flatten_all()
                    .ok()?
                    .to_vec1::<f32>()
                    .ok()?;
                let b = match self.linear.bias() {
                    Some(b) => Some(b.to_vec1::<f32>().ok()?),
                    None => None,
                };
                let w = w
                    .iter()
                    .map(|v| half::f16::from_f32(*v).to_bits())
                    .collect();
                Some(HalfWeights { w, b })
            })
            .as_ref()
    }
}

impl Module for Proj {
    fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let w = self.linear.weight();
        let (n, k) = w.dims2()?;
        let rows = x.elem_count() / k.max(1);
        let fast = rows <= MAX_ROWS
            && x.dim(candle_core::D::Minus1)? == k
            && x.device().is_cpu()
            && x.dtype() == DType::F32
            && w.dtype() == DType::F32
            && !x.track_op()
            && !w.track_op()
            && self
                .linear
                .bias()
                .is_none_or(|b| !b.track_op() && b.dims1().is_ok_and(|m| m == n));
        if !fast {
            return self.linear.forward(x);
        }
        let x = x.contiguous()?;
        if let Some(h) = self.half() {
            return x.apply_op1_no_bwd(&HalfRowsMatmul { h, n, k });
        }
        let w = w.contiguous()?;
        match self.linear.bias() {
            Some(b) => x.apply_op3_no_bwd(&w, &b.contiguous()?, &RowsMatmul),
            None => x.apply_op2_no_bwd(&w, &RowsMatmul),
        }
    }
}

/// `x · wᵀ (+ b)` for contiguous f32 `x` (…, k), `w` (n, k), `b` (n).
struct RowsMatmul;

fn f32s<'a>(s: &'a CpuStorage, l: &Layout) -> Result<&'a [f32]> {
    let CpuStorage::F32(v) = s else {
        candle_core::bail!("rows-matmul: f32 only")
    };
    let (start, end) = l
        .contiguous_offsets()
        .ok_or_else(|| candle_core::Error::Msg("rows-matmul: contiguous only".into()))?;
    Ok(&v[start..end])
}

fn rows_matmul(
    x: &[f32],
    xl: &Layout,
    w: &[f32],
    wl: &Layout,
    b: Option<&[f32]>,
) -> Result<(CpuStorage, Shape)> {
    let (n, k) = wl.shape().dims2()?;
    let mut dims = xl.shape().dims().to_vec();
    *dims.last_mut().expect("rank ≥ 1") = n;
    let mut y = Vec::with_capacity(x.len() / k * n);
    for row in x.chunks_exact(k) {
        let start = y.len();
        y.resize(start + n, 0.0);
        dots(row, w, &mut y[start..]);
        if let Some(b) = b {
            for (v, b) in y[start..].iter_mut().zip(b) {
                *v += b;
            }
        }
    }
    Ok((CpuStorage::F32(y), Shape::from(dims)))
}

impl CustomOp2 for RowsMatmul {
    fn name(&self) -> &'static str {
        "rows-matmul"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        rows_matmul(f32s(s1, l1)?, l1, f32s(s2, l2)?, l2, None)
    }
}

impl CustomOp3 for RowsMatmul {
    fn name(&self) -> &'static str {
        "rows-matmul-bias"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
        s3: &CpuStorage,
        l3: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        rows_matmul(f32s(s1, l1)?, l1, f32s(s2, l2)?, l2, Some(f32s(s3, l3)?))
    }
}

/// `x · wᵀ (+ b)` with the half-precision copy of the weights (f32 arithmetic).
struct HalfRowsMatmul<'a> {
    h: &'a HalfWeights,
    n: usize,
    k: usize,
}

impl candle_core::CustomOp1 for HalfRowsMatmul<'_> {
    fn name(&self) -> &'static str {
        "rows-matmul-f16"
    }

    fn cpu_fwd(&self, s: &CpuStorage, l: &Layout) -> Result<(CpuStorage, Shape)> {
        let x = f32s(s, l)?;
        let (n, k) = (self.n, self.k);
        let mut dims = l.shape().dims().to_vec();
        *dims.last_mut().expect("rank ≥ 1") = n;
        let mut y = vec![0f32; x.len() / k * n];
        for (row, out) in x.chunks_exact(k).zip(y.chunks_exact_mut(n)) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `half()` only hands out weights where the CPU has F16C, AVX2 and FMA.
            unsafe {
                dots_f16(row, &self.h.w, out)
            };
            if let Some(b) = &self.h.b {
                for (v, b) in out.iter_mut().zip(b) {
                    *v += b;
                }
            }
        }
        Ok((CpuStorage::F32(y), Shape::from(dims)))
    }
}

fn has_f16c() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
            && std::arch::is_x86_feature_detected!("f16c")
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// As `dots_avx2`, with weights stored as f16 and widened on load.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,f16c")]
fn dots_f16(x: &[f32], w: &[u16], out: &mut [f32]) {
    use std::arch::x86_64::*;
    let k = x.len();
    let main = k - k % 8;
    assert!(w.len() >= out.len() * k);
    let widen = |p: *const u16| unsafe { _mm256_cvtph_ps(_mm_loadu_si128(p as *const __m128i)) };
    let hsum = |v: __m256| {
        let s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps::<1>(v));
        let s = _mm_hadd_ps(s, s);
        _mm_cvtss_f32(_mm_hadd_ps(s, s))
    };
    let scalar = |xs: &[f32], ws: &[u16]| -> f32 {
        xs.iter()
            .zip(ws)
            .map(|(a, b)| a * half::f16::from_bits(*b).to_f32())
            .sum()
    };
    let full = out.len() - out.len() % 4;
    for j in (0..full).step_by(4) {
        let (mut a0, mut a1, mut a2, mut a3) = (
            _mm256_setzero_ps(),
            _mm256_setzero_ps(),
            _mm256_setzero_ps(),
            _mm256_setzero_ps(),
        );
        let rows = &w[j * k..(j + 4) * k];
        let (xp, wp) = (x.as_ptr(), rows.as_ptr());
        let mut c = 0;
        while c < main {
            // SAFETY: as in `dots_avx2`.
            unsafe {
                let xv = _mm256_loadu_ps(xp.add(c));
                a0 = _mm256_fmadd_ps(xv, widen(wp.add(c)), a0);
                a1 = _mm256_fmadd_ps(xv, widen(wp.add(k + c)), a1);
                a2 = _mm256_fmadd_ps(xv, widen(wp.add(2 * k + c)), a2);
                a3 = _mm256_fmadd_ps(xv, widen(wp.add(3 * k + c)), a3);
            }
            c += 8;
        }
        for (r, a) in [a0, a1, a2, a3].into_iter().enumerate() {
            let row = &rows[r * k..(r + 1) * k];
            out[j + r] = hsum(a) + scalar(&x[main..], &row[main..]);
        }
    }
    for (o, row) in out[full..].iter_mut().zip(w[full * k..].chunks_exact(k)) {
        *o = scalar(x, row);
    }
}

/// `out[j] = x · w[j]` for the rows of `w` (row-major, `out.len()` rows of `x.len()`).
fn dots(x: &[f32], w: &[f32], out: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports the features the function is compiled for.
        return unsafe { dots_avx2(x, w, out) };
    }
    dots_lanes(x, w, out)
}

/// Four weight rows at a time, each with its own accumulator register: the four FMA chains run
/// in parallel, each `x` chunk is loaded once for all four, and the horizontal sums (the slow
/// part of a lone dot product) are amortised over four outputs. (The compiler does not find
/// this vectorisation on its own.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn dots_avx2(x: &[f32], w: &[f32], out: &mut [f32]) {
    use std::arch::x86_64::*;
    let k = x.len();
    let main = k - k % 8;
    assert!(w.len() >= out.len() * k);
    let full = out.len() - out.len() % 4;
    let hsum = |v: __m256| {
        let s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps::<1>(v));
        let s = _mm_hadd_ps(s, s);
        _mm_cvtss_f32(_mm_hadd_ps(s, s))
    };
    for j in (0..full).step_by(4) {
        // Four named accumulators: in an array the compiler keeps them on the stack.
        let (mut a0, mut a1, mut a2, mut a3) = (
            _mm256_setzero_ps(),
            _mm256_setzero_ps(),
            _mm256_setzero_ps(),
            _mm256_setzero_ps(),
        );
        let rows = &w[j * k..(j + 4) * k];
        let (xp, wp) = (x.as_ptr(), rows.as_ptr());
        let mut c = 0;
        while c < main {
            // SAFETY: c + 8 ≤ main ≤ k, and row r's chunk ends at r·k + c + 8 ≤ 4k = rows.len().
            unsafe {
                let xv = _mm256_loadu_ps(xp.add(c));
                a0 = _mm256_fmadd_ps(xv, _mm256_loadu_ps(wp.add(c)), a0);
                a1 = _mm256_fmadd_ps(xv, _mm256_loadu_ps(wp.add(k + c)), a1);
                a2 = _mm256_fmadd_ps(xv, _mm256_loadu_ps(wp.add(2 * k + c)), a2);
                a3 = _mm256_fmadd_ps(xv, _mm256_loadu_ps(wp.add(3 * k + c)), a3);
            }
            c += 8;
        }
        for (r, a) in [a0, a1, a2, a3].into_iter().enumerate() {
            let row = &rows[r * k..(r + 1) * k];
            let tail: f32 = x[main..].iter().zip(&row[main..]).map(|(a, b)| a * b).sum();
            out[j + r] = hsum(a) + tail;
        }
    }
    dots_lanes(x, &w[full * k..], &mut out[full..]);
}

fn dots_lanes(x: &[f32], w: &[f32], out: &mut [f32]) {
    for (o, row) in out.iter_mut().zip(w.chunks_exact(x.len())) {
        *o = x.iter().zip(row).map(|(a, b)| a * b).sum();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    #[test]
    fn rows_path_matches_candle_linear() {
        let dev = Device::Cpu;
        for (rows, k, n, bias) in [(1, 256, 512, true), (3, 37, 5, false), (4, 8, 1, true)] {
            let w = Tensor::randn(0f32, 1.0, (n, k), &dev).unwrap();
            let b = bias.then(|| Tensor::randn(0f32, 1.0, n, &dev).unwrap());
            let lin = Linear::new(w, b);
            let x = Tensor::randn(0f32, 1.0, (1, rows, k), &dev).unwrap();
            let want = lin.forward(&x).unwrap();
            let got = Proj::new(lin).forward(&x).unwrap();
            assert_eq!(got.dims(), want.dims());
            let diff = (got - want)
                .unwrap()
                .abs()
                .unwrap()
                .flatten_all()
                .unwrap()
                .max(0)
                .unwrap()
                .to_scalar::<f32>()
                .unwrap();
            // Half-precision weights: relative error about 2⁻¹¹ per weight.
            assert!(
                diff < 2e-3 * (k as f32).sqrt(),
                "rows {rows}, k {k}: {diff}"
            );
        }
    }

    #[test]
    fn variables_keep_the_differentiable_path() {
        let dev = Device::Cpu;
        let w = candle_core::Var::randn(0f32, 1.0, (3, 4), &dev).unwrap();
        let lin = Proj::new(Linear::new(w.as_tensor().clone(), None));
        let x = Tensor::ones((1, 1, 4), DType::F32, &dev).unwrap();
        let y = lin.forward(&x).unwrap().sum_all().unwrap();
        let grads = y.backward().unwrap();
        assert!(grads.get(w.as_tensor()).is_some());
    }
}
