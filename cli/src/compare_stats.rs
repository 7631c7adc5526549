//! The statistics of `stp compare`'s matches: the Wilson interval of a share, and the Student t
//! interval of a mean with the t quantile computed exactly for the match count (20 matches are
//! too few for the normal's 1.96).

use std::f64::consts::PI;

/// The standard normal's 97.5 % quantile (95 % two-sided).
pub const Z_975: f64 = 1.959_963_984_540_054;

/// The 95 % Wilson score interval of `successes` out of `n` (None for n = 0). Unlike the normal
/// approximation it stays inside [0, 1] and is not empty at 0 or n successes.
pub fn wilson_interval(successes: u64, n: u64) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let n_f = n as f64;
    let p = successes.min(n) as f64 / n_f;
    let z2 = Z_975 * Z_975;
    let denominator = 1.0 + z2 / n_f;
    let centre = (p + z2 / (2.0 * n_f)) / denominator;
    let half = Z_975 / denominator * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt();
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

/// P(|T| < t) for Student's t with `df` degrees of freedom, exactly for integer df (Abramowitz
/// and Stegun 26.7.3 and 26.7.4: a finite series in the angle atan(t / sqrt(df))).
pub fn t_two_sided_cdf(t: f64, df: u64) -> f64 {
    if df == 0 {
        return f64::NAN;
    }
    let theta = (t.abs() / (df as f64).sqrt()).atan();
    let (s, c) = theta.sin_cos();
    let c2 = c * c;
    if df % 2 == 0 {
        // sin(theta) (1 + 1/2 cos^2 + 1*3/(2*4) cos^4 + ... up to cos^(df-2)).
        let (mut term, mut sum) = (1.0, 1.0);
        for k in (2..=df.saturating_sub(2)).step_by(2) {
            term *= (k - 1) as f64 / k as f64 * c2;
            sum += term;
        }
        s * sum
    } else if df == 1 {
        2.0 * theta / PI
    } else {
        // 2/pi (theta + sin(theta) (cos + 2/3 cos^3 + 2*4/(3*5) cos^5 + ... up to cos^(df-2))).
        let (mut term, mut sum) = (c, c);
        for k in (3..=df - 2).step_by(2) {
            term *= (k - 1) as f64 / k as f64 * c2;
            sum += term;
        }
        2.0 / PI * (theta + s * sum)
    }
}

/// Student's t 97.5 % quantile for `df` degrees of freedom (the 95 % two-sided interval's
/// factor), by bisection on the exact distribution; NaN for df = 0.
pub fn t_quantile_975(df: u64) -> f64 {
    if df == 0 {
        return f64::NAN;
    }
    // df = 1 needs 12.71; the upper end leaves room and the CDF is monotone in t.
    let (mut low, mut high) = (0.0f64, 1000.0f64);
    for _ in 0..100 {
        let mid = 0.5 * (low + high);
        if t_two_sided_cdf(mid, df) < 0.95 {
            low = mid;
        } else {
            high = mid;
        }
    }
    0.5 * (low + high)
}

/// A mean and its 95 % interval (Student t over the values, df = n - 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanInterval {
    pub mean: f64,
    /// None with fewer than two values (no spread to estimate).
    pub ci95: Option<(f64, f64)>,
    pub t_quantile: Option<f64>,
}

/// None for no values.
pub fn mean_t_interval(values: &[f64]) -> Option<MeanInterval> {
    if values.is_empty() {
        return None;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return Some(MeanInterval {
            mean,
            ci95: None,
            t_quantile: None,
        });
    }
    let variance = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let t = t_quantile_975(values.len() as u64 - 1);
    let half = t * (variance / n).sqrt();
    Some(MeanInterval {
        mean,
        ci95: Some((mean - half, mean + half)),
        t_quantile: Some(t),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_the_known_intervals() {
        // 9 of 20: 0.258 - 0.658 (Wilson 1927, as tabulated e.g. by Newcombe 1998's method 3).
        let (low, high) = wilson_interval(9, 20).expect("n > 0");
        assert!((low - 0.2582).abs() < 5e-4, "{low}");
        assert!((high - 0.6579).abs() < 5e-4, "{high}");
        // 0 of 20 is not the empty interval [0, 0].
        let (low, high) = wilson_interval(0, 20).expect("n > 0");
        assert!(low.abs() < 1e-12, "{low}");
        assert!((high - 0.1611).abs() < 5e-4, "{high}");
        let (low, high) = wilson_interval(20, 20).expect("n > 0");
        assert!((low - 0.8389).abs() < 5e-4, "{low}");
        assert!((high - 1.0).abs() < 1e-12, "{high}");
        assert_eq!(wilson_interval(0, 0), None);
    }

    #[test]
    fn t_quantiles_match_the_table() {
        for (df, table) in [
            (1, 12.706),
            (2, 4.303),
            (3, 3.182),
            (9, 2.262),
            (10, 2.228),
            (19, 2.093),
            (30, 2.042),
            (120, 1.980),
        ] {
            let t = t_quantile_975(df);
            assert!((t - table).abs() < 1e-3, "df {df}: {t} against {table}");
        }
        assert!((t_quantile_975(100_000) - Z_975).abs() < 1e-4);
        assert!(t_quantile_975(0).is_nan());
    }

    #[test]
    fn the_t_interval_is_the_mean_plus_minus_t_standard_errors() {
        // Mean 1, sample standard deviation 1, n = 4: 1 +- 3.182 / 2.
        let m = mean_t_interval(&[0.0, 1.0, 1.0, 2.0].map(|x| (x - 1.0) * (1.5f64).sqrt() + 1.0))
            .expect("values");
        assert!((m.mean - 1.0).abs() < 1e-12);
        let (low, high) = m.ci95.expect("n > 1");
        assert!((high - 1.0 - 3.182 / 2.0).abs() < 1e-3, "{high}");
        assert!((1.0 - low - 3.182 / 2.0).abs() < 1e-3, "{low}");
        let one = mean_t_interval(&[3.0]).expect("a value");
        assert_eq!((one.mean, one.ci95), (3.0, None));
        assert_eq!(mean_t_interval(&[]), None);
    }
}
