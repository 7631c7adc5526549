//! From rewards to weights, shared by the REPS dual and its bandit case: rewards standardised
//! at any scale, the softmax of eq. 9 with the largest term taken out, and the KL to uniform.

/// Standardises rewards: `(r - mean) / sd` and `sd` (1 when all rewards are equal).
///
/// Works for any finite rewards: they are first brought into [-1, 1] by their midpoint and half
/// range, both computed from halves, so neither a spread below 1e-150 (whose square underflows)
/// nor magnitudes above 1e154 (whose square overflows) reach the variance.
pub fn standardise(rewards: &[f64]) -> (Vec<f64>, f64) {
    let low = rewards.iter().cloned().fold(f64::INFINITY, f64::min);
    let high = rewards.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    // `high - low` may overflow; its half may not.
    let half_range = 0.5 * high - 0.5 * low;
    if !(half_range > 0.0 && half_range.is_finite()) {
        return (vec![0.0; rewards.len()], 1.0);
    }
    let middle = 0.5 * low + 0.5 * high;
    let unit: Vec<f64> = rewards.iter().map(|r| (r - middle) / half_range).collect();
    let n = unit.len() as f64;
    let mean = unit.iter().sum::<f64>() / n;
    // At least one value is near -1 and one near 1: the deviation is well above zero.
    let sd = (unit.iter().map(|u| (u - mean) * (u - mean)).sum::<f64>() / n).sqrt();
    (
        unit.iter().map(|u| (u - mean) / sd).collect(),
        sd * half_range,
    )
}

/// Softmax of `delta / eta` with the maximum taken out; returns `(p, max, log mean exp)`.
pub(crate) fn softmax(delta: &[f64], eta: f64) -> (Vec<f64>, f64, f64) {
    let max = delta.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let mut p: Vec<f64> = delta.iter().map(|d| ((d - max) / eta).exp()).collect();
    let sum: f64 = p.iter().sum();
    for v in &mut p {
        *v /= sum;
    }
    let log_mean = (sum / delta.len() as f64).ln();
    (p, max, log_mean)
}

/// `sum p log(n p)`.
pub fn kl_to_uniform(p: &[f64]) -> f64 {
    let n = p.len() as f64;
    p.iter()
        .filter(|&&v| v > 0.0)
        .map(|&v| v * (n * v).ln())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standardised_rewards_have_mean_zero_and_deviation_one_at_any_scale() {
        let base = [-1.5, 0.25, 2.0, 0.0, -0.75, 3.5];
        for scale in [1e-305, 1e-160, 1.0, 1e160, 1e305] {
            let scaled: Vec<f64> = base.iter().map(|r| r * scale).collect();
            let (z, sd) = standardise(&scaled);
            let n = z.len() as f64;
            let mean = z.iter().sum::<f64>() / n;
            let var = z.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
            assert!(
                mean.abs() < 1e-15 && (var - 1.0).abs() < 1e-14,
                "scale {scale:e}"
            );
            // z sd + mean gives the rewards back.
            let back = z[2] * sd - z[0] * sd;
            assert!(
                (back - 3.5 * scale).abs() <= 1e-14 * 3.5 * scale,
                "scale {scale:e}"
            );
        }
        // Equal rewards: zeros, deviation one.
        assert_eq!(standardise(&[7.0; 4]), (vec![0.0; 4], 1.0));
        // Extremes of both signs: the range overflows, its half does not.
        let (z, sd) = standardise(&[-f64::MAX, f64::MAX]);
        assert_eq!(z, vec![-1.0, 1.0]);
        assert_eq!(sd, f64::MAX);
    }
}
