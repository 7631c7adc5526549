//! One REPS iteration from samples to a policy: fit the model learner on (s, a) -> s', set up
//! the value features on centres drawn from the sampled states, solve the dual for the sample
//! weights, choose the support set, and fit one weighted GP per action.

use std::time::Instant;

use faer::Mat;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use crate::advantage::{advantage_weights, AdvantageProblem};
use crate::error::LearnError;
use crate::gp::{GpData, LinearPrior, WeightedGp};
use crate::hyper::{choose, LambdaRule};
use crate::kernel::Kernel;
use crate::lstd::{self, ValueFit};
use crate::model::TransitionModel;
use crate::policy::{MultiGpPolicy, PolicyMetadata, SupportRecord};
use crate::reps::{self, RepsConfig, RepsProblem, RepsSolution};
use crate::support_set::random_subset;

pub use crate::samples::Samples;
pub use crate::support_set::{choose_support, SupportMethod};

/// What the GPs are fitted with.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Weighting {
    /// The dual's weights `exp(delta / eta)` (eq. 9): the paper's.
    #[default]
    Joint,
    /// Weights from the part of delta that follows the exploration noise (`crate::advantage`),
    /// with the same KL bound.
    Advantage,
}

/// The GP of one action.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActionConfig {
    pub kernel: Kernel,
    pub lambda: LambdaRule,
    /// Set the bandwidths to this multiple of the median distance (over all the samples'
    /// states, not only the support, which may crowd in one region).
    pub median_bandwidths: Option<f64>,
    /// Let the marginal likelihood also choose the kernel scale, inside these bounds.
    pub scale_bounds: Option<(f64, f64)>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IterationConfig {
    pub state_names: Vec<String>,
    pub action_names: Vec<String>,
    pub action_limits: Vec<(f64, f64)>,
    /// Over the state followed by the action.
    pub model_kernel: Kernel,
    pub model_lambda: f64,
    pub model_median_bandwidths: Option<f64>,
    /// Over the state: the features of V.
    pub value_kernel: Kernel,
    pub value_centres: usize,
    pub value_median_bandwidths: Option<f64>,
    pub reps: RepsConfig,
    #[serde(default)]
    pub weighting: Weighting,
    /// Whose Bellman errors the advantage weights take: the dual's, or those of a value
    /// function fitted by LSTD (`crate::lstd`). Only with `weighting: advantage`.
    #[serde(default)]
    pub value_fit: ValueFit,
    pub actions: Vec<ActionConfig>,
    pub linear: Option<LinearPrior>,
    pub support_points: usize,
    pub support_method: SupportMethod,
    /// Learn the difference to this controller (residual learning); None: the actions.
    #[serde(default)]
    pub base: Option<crate::base::BaseController>,
    /// Add the zero state with a zero correction as a support point of full weight: at the
    /// target and at rest the learned part must not move the robot (it keeps noisy data near
    /// the target from leaving a bias there that the robot would settle off by).
    #[serde(default)]
    pub anchor_at_zero: bool,
    /// How many samples of full weight the anchor counts as. It enters the support this many
    /// times: `N` coincident points of noise `lambda` are one of noise `lambda / N`, while the
    /// samples' weights stay scaled to a largest of one (so `lambda` keeps its meaning).
    #[serde(default = "one")]
    pub anchor_weight: usize,
    /// The GPs are fitted to the behaviour's mean action plus this fraction of the exploration
    /// noise, `mean + step (a - mean)`, in (0, 1]; 1 (the paper's): the actions themselves. A
    /// step size on the policy: each update moves the mean this fraction of the way to the
    /// weighted fit of the batch, and the new batch's noise enters the fit scaled by it (its
    /// variance by its square), which damps the jumps of the fitted policy from one batch to
    /// the next. Below 1 it needs the samples' behaviour means.
    #[serde(default = "full_step")]
    pub noise_step: f64,
}

fn one() -> usize {
    1
}

fn full_step() -> f64 {
    1.0
}

/// Seconds spent in each part.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    pub model_s: f64,
    pub dual_s: f64,
    pub policy_s: f64,
}

/// The weights the GPs were fitted with (relative: the largest is one), and their temperature
/// and KL to uniform.
#[derive(Debug, Clone, PartialEq)]
pub struct FitWeights {
    pub relative: Vec<f64>,
    pub eta: f64,
    pub kl: f64,
}

#[derive(Debug, Clone)]
pub struct IterationOutput {
    pub policy: MultiGpPolicy,
    pub reps: RepsSolution,
    pub fit_weights: FitWeights,
    pub lambdas: Vec<f64>,
    pub timings: Timings,
}

fn rows(m: &Mat<f64>, indices: &[usize]) -> Mat<f64> {
    Mat::from_fn(indices.len(), m.ncols(), |i, j| m[(indices[i], j)])
}

/// The actions the GPs are fitted to: `mean + step (a - mean)` with the behaviour's means
/// (`IterationConfig::noise_step`); with a step of 1 the actions themselves.
fn fitted_actions(samples: &Samples, step: f64) -> Result<Mat<f64>, LearnError> {
    if step == 1.0 {
        return Ok(samples.actions.clone());
    }
    let means = samples
        .behaviour_means
        .as_ref()
        .ok_or(LearnError::Invalid {
            what: "samples",
            detail: "a noise_step below 1 needs the behaviour's mean action of every sample".into(),
        })?;
    Ok(Mat::from_fn(
        samples.actions.nrows(),
        samples.actions.ncols(),
        |i, j| means[(i, j)] + step * (samples.actions[(i, j)] - means[(i, j)]),
    ))
}

/// Runs one iteration; `seed` draws the centres and (for weighted sampling) the support.
pub fn reps_iteration(
    samples: &Samples,
    config: &IterationConfig,
    iteration: u32,
    seed: u64,
    created_by: &str,
) -> Result<IterationOutput, LearnError> {
    samples.check()?;
    let n = samples.len();
    let (ds, da) = (samples.states.ncols(), samples.actions.ncols());
    if config.actions.len() != da
        || config.action_names.len() != da
        || config.action_limits.len() != da
    {
        return Err(LearnError::Shape {
            what: "iteration config",
            detail: format!(
                "{da} action columns, {} action configs, {} names, {} limits",
                config.actions.len(),
                config.action_names.len(),
                config.action_limits.len()
            ),
        });
    }
    if config.state_names.len() != ds {
        return Err(LearnError::Shape {
            what: "iteration config",
            detail: format!(
                "{ds} state columns, {} state names",
                config.state_names.len()
            ),
        });
    }
    if !(config.noise_step > 0.0 && config.noise_step <= 1.0) {
        return Err(LearnError::Invalid {
            what: "iteration config",
            detail: format!("noise_step must be in (0, 1], is {}", config.noise_step),
        });
    }
    let mut rng =
        Pcg64Mcg::seed_from_u64(seed ^ (iteration as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));

    // Model learner.
    let started = Instant::now();
    let inputs = Mat::from_fn(n, ds + da, |i, j| {
        if j < ds {
            samples.states[(i, j)]
        } else {
            samples.actions[(i, j - ds)]
        }
    });
    let mut model_kernel = config.model_kernel.clone();
    if let Some(factor) = config.model_median_bandwidths {
        model_kernel.set_median_bandwidths(inputs.as_ref(), factor);
    }
    let model = TransitionModel::fit(&model_kernel, inputs.as_ref(), config.model_lambda)?;
    let mut value_kernel = config.value_kernel.clone();
    if let Some(factor) = config.value_median_bandwidths {
        value_kernel.set_median_bandwidths(samples.states.as_ref(), factor);
    }
    let centre_rows = random_subset(n, config.value_centres.max(1), &mut rng);
    let centres = rows(&samples.states, &centre_rows);
    let centre_features = value_kernel.features(centres.as_ref());
    let phi = value_kernel.cross_features(
        value_kernel.features(samples.states.as_ref()).as_ref(),
        centre_features.as_ref(),
    );
    let phi_next = value_kernel.cross_features(
        value_kernel.features(samples.next_states.as_ref()).as_ref(),
        centre_features.as_ref(),
    );
    let expected = model.expected_at_samples(phi_next.as_ref())?;
    let h = &expected - &phi;
    let centre_gram =
        value_kernel.cross_features(centre_features.as_ref(), centre_features.as_ref());
    let model_s = started.elapsed().as_secs_f64();

    // Dual.
    let started = Instant::now();
    let solution = reps::solve(
        &RepsProblem {
            rewards: &samples.rewards,
            h: h.as_ref(),
            centre_gram: centre_gram.as_ref(),
        },
        &config.reps,
    )?;
    // A policy fitted with the weights of a failed solve (eta running off to 1e100 on an
    // unbounded dual) would look like any other.
    if !solution.converged {
        return Err(LearnError::NotConverged {
            what: "REPS dual",
            detail: format!(
                "after {} Newton steps eta is {:e} and KL {} for epsilon {}, the largest \
                 gradient entry {:e} (tolerance {:e}); a larger value_regulariser or fewer \
                 value_centres keep the dual bounded",
                solution.iterations,
                solution.eta,
                solution.kl,
                config.reps.epsilon,
                solution.constraint_violation,
                config.reps.gradient_tolerance
            ),
        });
    }
    let fit_weights = match config.weighting {
        Weighting::Joint => FitWeights {
            relative: solution.relative_weights.clone(),
            eta: solution.eta,
            kl: solution.kl,
        },
        Weighting::Advantage => {
            let means = samples
                .behaviour_means
                .as_ref()
                .ok_or(LearnError::Invalid {
                    what: "samples",
                    detail: "advantage weighting needs the behaviour's mean action of every sample"
                        .into(),
                })?;
            let noise = &samples.actions - means;
            let delta = match config.value_fit {
                ValueFit::Dual => solution.delta.clone(),
                ValueFit::Lstd { discount } => {
                    lstd::td_errors(phi.as_ref(), phi_next.as_ref(), &samples.rewards, discount)?
                }
            };
            let out = advantage_weights(
                &AdvantageProblem {
                    delta: &delta,
                    value_features: phi.as_ref(),
                    states: samples.states.as_ref(),
                    noise: noise.as_ref(),
                    state_kernel: &value_kernel,
                },
                config.reps.epsilon,
            )?;
            FitWeights {
                relative: out.relative_weights,
                eta: out.eta,
                kl: out.kl,
            }
        }
    };
    let dual_s = started.elapsed().as_secs_f64();

    // Policy.
    let started = Instant::now();
    let support = choose_support(
        &fit_weights.relative,
        config.support_points,
        config.support_method,
        &mut rng,
    );
    if support.is_empty() {
        return Err(LearnError::Invalid {
            what: "support set",
            detail: "no sample has a positive weight".into(),
        });
    }
    let anchors = if config.anchor_at_zero {
        config.anchor_weight.max(1)
    } else {
        0
    };
    let x = Mat::from_fn(support.len() + anchors, ds, |i, j| {
        support.get(i).map_or(0.0, |&k| samples.states[(k, j)])
    });
    let mut weights: Vec<f64> = support.iter().map(|&i| fit_weights.relative[i]).collect();
    weights.extend(std::iter::repeat_n(1.0, anchors));
    // The base controller's action at each support point (subtracted from the targets).
    let base_actions: Vec<Vec<f64>> = support
        .iter()
        .map(|&i| {
            let mut out = vec![0.0; da];
            if let Some(base) = &config.base {
                let state: Vec<f64> = (0..ds).map(|j| samples.states[(i, j)]).collect();
                base.action(&state, &mut out);
            }
            out
        })
        .collect();
    let fitted_actions = fitted_actions(samples, config.noise_step)?;
    let mut gps = Vec::with_capacity(da);
    let mut lambdas = Vec::with_capacity(da);
    for (a, action) in config.actions.iter().enumerate() {
        let mut targets: Vec<f64> = support
            .iter()
            .zip(&base_actions)
            .map(|(&i, b)| fitted_actions[(i, a)] - b[a])
            .collect();
        targets.extend(std::iter::repeat_n(0.0, anchors));
        let data = GpData {
            inputs: x.as_ref(),
            targets: &targets,
            weights: &weights,
        };
        let mut kernel = action.kernel.clone();
        if let Some(factor) = action.median_bandwidths {
            kernel.set_median_bandwidths(samples.states.as_ref(), factor);
        }
        let lambda = choose(
            &action.lambda,
            iteration,
            &mut kernel,
            action.scale_bounds,
            data,
            config.linear,
        )?;
        gps.push(WeightedGp::fit(&kernel, data, lambda, config.linear)?);
        lambdas.push(lambda);
    }
    let policy_s = started.elapsed().as_secs_f64();
    let mean_reward = samples.rewards.iter().sum::<f64>() / n.max(1) as f64;
    let policy = MultiGpPolicy {
        state_names: config.state_names.clone(),
        action_names: config.action_names.clone(),
        action_limits: config.action_limits.clone(),
        gps,
        base: config.base.clone(),
        support: SupportRecord {
            method: match config.support_method {
                SupportMethod::HighestWeight => "highest_weight",
                SupportMethod::WeightedSample => "weighted_sample",
                SupportMethod::Spread => "spread",
            }
            .to_string(),
            max_points: config.support_points,
            from_samples: n,
            chosen: support.len(),
        },
        metadata: PolicyMetadata {
            iteration,
            seed,
            samples: n,
            mean_reward,
            created_by: created_by.to_string(),
        },
    };
    Ok(IterationOutput {
        policy,
        reps: solution,
        fit_weights,
        lambdas,
        timings: Timings {
            model_s,
            dual_s,
            policy_s,
        },
    })
}
