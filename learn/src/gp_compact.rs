//! A GP's Cholesky factor in single precision: the predictive deviation at control rate (the
//! fit and the double-precision evaluation are `gp`'s).

use crate::gp::WeightedGp;

/// The Cholesky factor of a GP in single precision, for the predictive deviation at control
/// rate: a 500-point factor is 1 MB in double precision, three of them do not fit in this
/// machine's 2 MB per-core cache and the forward substitution then waits on memory (150 us);
/// in single precision they fit (under 50 us). The deviation only sets exploration noise, and it
/// stays within about 1e-6 of the scale of the double-precision one (tested).
#[derive(Debug, Clone)]
pub struct CompactFactor {
    rows: Vec<f32>,
    inverse_diagonal: Vec<f32>,
    v: Vec<f32>,
    /// The SIMD instruction set found at run time (AVX2/AVX-512 here); the substitution loop is
    /// compiled for each and dispatched, safely, by `pulp`.
    arch: pulp::Arch,
}

impl CompactFactor {
    pub fn new(gp: &WeightedGp) -> CompactFactor {
        let n = gp.support_len;
        let mut rows = Vec::with_capacity(n * (n + 1) / 2);
        let mut inverse_diagonal = Vec::with_capacity(n);
        let mut offset = 0;
        for i in 0..n {
            rows.extend(gp.cholesky[offset..offset + i].iter().map(|&v| v as f32));
            inverse_diagonal.push((1.0 / gp.cholesky[offset + i]) as f32);
            offset += i + 1;
        }
        CompactFactor {
            rows,
            inverse_diagonal,
            v: vec![0.0; n],
            arch: pulp::Arch::new(),
        }
    }

    /// `||L^-1 k||^2` for the kernel vector `k`.
    pub fn explained(&mut self, k: &[f64]) -> f64 {
        let CompactFactor {
            rows,
            inverse_diagonal,
            v,
            arch,
        } = self;
        arch.dispatch(Substitution {
            rows,
            inverse_diagonal,
            v,
            k,
        })
    }
}

/// Forward substitution `v = L^-1 k`, returning `||v||^2`, for one instruction set.
struct Substitution<'a> {
    rows: &'a [f32],
    inverse_diagonal: &'a [f32],
    v: &'a mut [f32],
    k: &'a [f64],
}

impl pulp::WithSimd for Substitution<'_> {
    type Output = f64;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> f64 {
        let n = self.v.len();
        let mut offset = 0;
        let mut total = 0.0f64;
        for i in 0..n {
            let partial = simd_dot(simd, &self.rows[offset..offset + i], &self.v[..i]);
            let vi = (self.k[i] as f32 - partial) * self.inverse_diagonal[i];
            self.v[i] = vi;
            total += (vi as f64) * (vi as f64);
            offset += i;
        }
        total
    }
}

/// A dot product in vector registers, four accumulators so the multiply-adds overlap.
#[inline(always)]
fn simd_dot<S: pulp::Simd>(simd: S, a: &[f32], b: &[f32]) -> f32 {
    let (a_head, a_tail) = S::as_simd_f32s(a);
    let (b_head, b_tail) = S::as_simd_f32s(b);
    let zero = simd.splat_f32s(0.0);
    let mut acc = [zero; 4];
    for (ca, cb) in a_head.chunks_exact(4).zip(b_head.chunks_exact(4)) {
        for l in 0..4 {
            acc[l] = simd.mul_add_f32s(ca[l], cb[l], acc[l]);
        }
    }
    let done = a_head.len() / 4 * 4;
    for (x, y) in a_head[done..].iter().zip(&b_head[done..]) {
        acc[0] = simd.mul_add_f32s(*x, *y, acc[0]);
    }
    let sum = simd.add_f32s(simd.add_f32s(acc[0], acc[1]), simd.add_f32s(acc[2], acc[3]));
    let mut total = simd.reduce_sum_f32s(sum);
    for (x, y) in a_tail.iter().zip(b_tail) {
        total += x * y;
    }
    total
}
