//! Linear layers for a few input rows (one autoregressive step).
//!
//! For one row, candle's gemm spends most of its time packing operands: the `light` decoder's
//! 39 steps took 46 ms. Here the weights are kept in half precision (made once: inference
//! weights never change) so that a step's 5 MB of them stay in this machine's 8 MB L3 cache, and
//! a row kernel reads each weight once with f32 arithmetic: 25–28 ms. Only for inference —
//! weights that are variables (training) and CPUs without AVX2/FMA/F16C take candle's path.

use candle_core::{CpuStorage, CustomOp1, DType, Layout, Module, Result, Shape, Tensor};
use candle_nn::Linear;

/// Inputs with more rows than this go through candle's matmul, which is faster there.
const MAX_ROWS: usize = 4;

/// A `Linear` whose forward takes the half-precision row path for a few rows at inference.
#[derive(Clone, Debug)]
pub struct Proj {
    linear: Linear,
    /// The weights in half precision, made on first use (`None`: not possible here).
    half: std::sync::OnceLock<Option<HalfWeights>>,
}

#[derive(Clone, Debug)]
struct HalfWeights {
    w: Vec<u16>,
    b: Option<Vec<f32>>,
    n: usize,
    k: usize,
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
                let (n, k) = self.linear.weight().dims2().ok()?;
                let w = self
                    .linear
                    .weight()
                    .flatten_all()
                    .ok()?
                    .to_vec1::<f32>()
                    .ok()?;
                let b = match self.linear.bias() {
                    Some(b) => {
                        let b = b.to_vec1::<f32>().ok()?;
                        // A bias that does not fit: leave the layer to candle (which reports it).
                        (b.len() == n).then_some(Some(b))?
                    }
                    None => None,
                };
                let w = w
                    .iter()
                    .map(|v| half::f16::from_f32(*v).to_bits())
                    .collect();
                Some(HalfWeights { w, b, n, k })
            })
            .as_ref()
    }
}

impl Module for Proj {
    fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let w = self.linear.weight();
        let k = w.dim(1)?;
        let fast = x.elem_count() / k.max(1) <= MAX_ROWS
            && x.dim(candle_core::D::Minus1)? == k
            && x.device().is_cpu()
            && x.dtype() == DType::F32
            && w.dtype() == DType::F32
            && !x.track_op()
            && !w.track_op()
            && self.linear.bias().is_none_or(|b| !b.track_op());
        match fast.then(|| self.half()).flatten() {
            Some(h) => x.contiguous()?.apply_op1_no_bwd(&HalfRowsMatmul(h)),
            None => self.linear.forward(x),
        }
    }
}

/// `x · wᵀ (+ b)` with the half-precision copy of the weights (f32 arithmetic).
struct HalfRowsMatmul<'a>(&'a HalfWeights);

impl CustomOp1 for HalfRowsMatmul<'_> {
    fn name(&self) -> &'static str {
        "rows-matmul-f16"
    }

    fn cpu_fwd(&self, s: &CpuStorage, l: &Layout) -> Result<(CpuStorage, Shape)> {
        let CpuStorage::F32(x) = s else {
            candle_core::bail!("rows-matmul: f32 only")
        };
        let (start, end) = l
            .contiguous_offsets()
            .ok_or_else(|| candle_core::Error::Msg("rows-matmul: contiguous only".into()))?;
        let x = &x[start..end];
        let h = self.0;
        let mut dims = l.shape().dims().to_vec();
        *dims.last_mut().expect("rank ≥ 1") = h.n;
        let mut y = vec![0f32; x.len() / h.k * h.n];
        for (row, out) in x.chunks_exact(h.k).zip(y.chunks_exact_mut(h.n)) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `half()` only makes weights where the CPU has F16C, AVX2 and FMA.
            unsafe {
                dots_f16(row, &h.w, out)
            };
            if let Some(b) = &h.b {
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

/// `out[j] = x · w[j]` for the f16 rows of `w` (row-major, `out.len()` rows of `x.len()`).
///
/// Four weight rows at a time, each with its own accumulator register: the four FMA chains run
/// in parallel, each `x` chunk is loaded once for all four, and the horizontal sums (the slow
/// part of a lone dot product) are amortised over four outputs. The compiler does not find this
/// vectorisation on its own, hence the intrinsics.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,f16c")]
fn dots_f16(x: &[f32], w: &[u16], out: &mut [f32]) {
    use std::arch::x86_64::*;
    let k = x.len();
    let main = k - k % 8;
    assert!(w.len() >= out.len() * k);
    // SAFETY (all loads below): chunk c..c+8 with c + 8 ≤ main ≤ k lies inside row r of the
    // four-row block `rows` (r·k + c + 8 ≤ 4k = rows.len()) and inside `x`.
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
