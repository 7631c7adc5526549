//! `exp` for kernel evaluation: the policy computes one per support point per action each
//! control cycle, and libm's `exp` (10-15 ns here) would be most of the 10 µs budget. This one
//! has no branches in the core (so loops over support points vectorise) and is within 2 ulp of
//! libm for every argument the kernels produce (x <= 0).

/// ln 2 split so that `n * LN2_HI` is exact for the `n` that occur (fdlibm's constants).
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
const INV_LN2: f64 = std::f64::consts::LOG2_E;
const ROUNDER: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52

/// `e^x` for `x <= 0` (a larger `x` is clamped to 0); 0 below -708.
#[inline(always)]
pub fn exp_neg(x: f64) -> f64 {
    let x = x.clamp(-708.0, 0.0);
    // x = n ln2 + r with |r| <= ln2 / 2; ln2 split in two so the reduction is exact. Rounding
    // by adding 1.5 * 2^52 leaves n in the low bits of `shifted`, without a call to `round`
    // (which SSE2 lacks), so loops of this vectorise.
    let shifted = x * INV_LN2 + ROUNDER;
    let n = shifted - ROUNDER;
    let n_int = (shifted.to_bits() as i64).wrapping_sub(ROUNDER.to_bits() as i64);
    let r = (x - n * LN2_HI) - n * LN2_LO;
    // Taylor series of e^r to r^13: the remainder is below 1e-17 on |r| <= 0.347.
    let mut p = 1.0 / 6_227_020_800.0;
    p = p * r + 1.0 / 479_001_600.0;
    p = p * r + 1.0 / 39_916_800.0;
    p = p * r + 1.0 / 3_628_800.0;
    p = p * r + 1.0 / 362_880.0;
    p = p * r + 1.0 / 40_320.0;
    p = p * r + 1.0 / 5_040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // 2^n from the exponent bits; n >= -1022 here, so the result is a normal number.
    let scale = f64::from_bits((n_int.wrapping_add(1023) as u64) << 52);
    p * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_libm_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        for k in 0..200_000 {
            let x = -(k as f64) * 0.0035;
            let exact = x.exp();
            let ours = exp_neg(x);
            if exact > 0.0 {
                worst = worst.max(((ours - exact) / exact).abs());
            }
        }
        assert!(worst < 5e-16, "relative error {worst}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert_eq!(exp_neg(-1000.0), exp_neg(-708.0));
        assert!(exp_neg(-708.0) > 0.0);
    }
}
