//! From rewards to weights, shared by the REPS dual and its bandit case: rewards standardised,
//! the softmax of eq. 9 with the largest term taken out, and the KL to uniform.

/// Standardises rewards: `(r - mean) / sd` and `sd` (1 when all rewards are equal).
pub fn standardise(rewards: &[f64]) -> (Vec<f64>, f64) {
    let n = rewards.len().max(1) as f64;
    let mean = rewards.iter().sum::<f64>() / n;
    let var = rewards.iter().map(|r| (r - mean) * (r - mean)).sum::<f64>() / n;
    let sd = if var > 1e-300 { var.sqrt() } else { 1.0 };
    (rewards.iter().map(|r| (r - mean) / sd).collect(), sd)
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
