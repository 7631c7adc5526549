//! The support set of the policy's GPs: which weighted samples they are fitted to, and the
//! seeded subsets an iteration draws.

use rand::RngExt;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SupportMethod {
    /// The samples with the largest weights.
    HighestWeight,
    /// Drawn without replacement with probability proportional to weight (seeded).
    WeightedSample,
    /// A uniform random subset of the samples with a positive weight (seeded); their weights
    /// still set each point's noise. Covers the states visited, where the other two crowd the
    /// support where the reward is high (near the target) and leave the rest to the prior.
    Spread,
}

/// `k` distinct indices of `0..n`, drawn by a seeded partial shuffle.
pub(crate) fn random_subset(n: usize, k: usize, rng: &mut Pcg64Mcg) -> Vec<usize> {
    let mut indices: Vec<usize> = (0..n).collect();
    let k = k.min(n);
    for i in 0..k {
        let j = i + (rng.random::<u64>() % (n - i) as u64) as usize;
        indices.swap(i, j);
    }
    indices.truncate(k);
    indices.sort_unstable();
    indices
}

/// The support set: at most `max` sample indices, by `method`.
pub fn choose_support(
    weights: &[f64],
    max: usize,
    method: SupportMethod,
    rng: &mut Pcg64Mcg,
) -> Vec<usize> {
    let positive: Vec<usize> = (0..weights.len()).filter(|&i| weights[i] > 0.0).collect();
    let mut chosen = match method {
        SupportMethod::HighestWeight => {
            let mut order = positive;
            order.sort_by(|&a, &b| weights[b].total_cmp(&weights[a]).then(a.cmp(&b)));
            order.truncate(max);
            order
        }
        SupportMethod::WeightedSample => {
            // Efraimidis-Spirakis: the largest keys u^(1/w) are a weighted sample without
            // replacement; compared as log(u) / w.
            let mut keyed: Vec<(f64, usize)> = positive
                .iter()
                .map(|&i| {
                    let u: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
                    (u.ln() / weights[i], i)
                })
                .collect();
            keyed.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            keyed.into_iter().take(max).map(|(_, i)| i).collect()
        }
        SupportMethod::Spread => {
            let picked = random_subset(positive.len(), max, rng);
            picked.into_iter().map(|k| positive[k]).collect()
        }
    };
    chosen.sort_unstable();
    chosen
}
