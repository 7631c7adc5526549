//! Episodic REPS over the braking law's parameters (the paper's eqs. 3-4, the case without a
//! state): a Gaussian over `ln` of the law's acceleration, gain and angular acceleration (and,
//! with `per_direction`, the coefficients of how its deceleration depends on the direction);
//! each iteration draws candidate laws, drives each on the same seeded moves (common random
//! numbers, so candidates differ by their law and not by their moves), weights the candidates
//! by `exp(R / eta)` with `eta` for KL = epsilon, and refits the Gaussian to the weighted
//! candidates. Where the step-based REPS of the GP correction sees one held action change the
//! next state by a centimetre, a candidate law's return shows what it does over whole moves.

use std::sync::Arc;

use learn::iteration::IterationConfig;
use learn::{BaseController, BrakingBase, BrakingLaw};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use crate::arena::Arena;
pub use crate::config::LawSearchSettings;
use crate::evaluation::base_only_policy;
use crate::{TrainConfig, TrainError};

/// One line of the search's log.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LawSearchLog {
    pub iteration: u32,
    /// Mean return over the candidates' moves.
    pub mean_candidate_return: f64,
    pub best_candidate_return: f64,
    /// The Gaussian's mean after the update, as a law.
    pub acceleration: f64,
    pub gain: f64,
    pub angular_acceleration: f64,
    /// The law's direction coefficients (zero unless the search has them).
    #[serde(default)]
    pub direction: [f64; 2],
    /// Its deviations (of the `ln` parameters, then of the direction coefficients).
    pub deviation: Vec<f64>,
    pub eta: f64,
    pub kl: f64,
    /// Robot time spent on the training so far (every robot's, summed), s.
    #[serde(default)]
    pub robot_seconds: f64,
    /// The mean law on the evaluation moves, with `evaluate_each` (its robot time is counted
    /// in the next line's `robot_seconds`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evaluation: Option<LawEvaluation>,
}

/// A law's evaluation, the figures of an iteration log line.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LawEvaluation {
    pub eval_return: f64,
    pub eval_mean_offset_m: f64,
    pub eval_median_offset_m: f64,
    pub eval_median_time_s: Option<f64>,
    pub eval_failures: usize,
}

/// `ln` of the acceleration, the gain and the angular acceleration; with `per_direction` the
/// two direction coefficients after them (as they are: they are exponents already).
fn to_parameters(law: &BrakingLaw, per_direction: bool) -> Vec<f64> {
    let mut p = vec![
        law.acceleration.ln(),
        law.gain.ln(),
        law.angular_acceleration.ln(),
    ];
    if per_direction {
        p.extend_from_slice(&law.direction);
    }
    p
}

fn to_law(start: &BrakingLaw, p: &[f64]) -> BrakingLaw {
    let mut law = BrakingLaw {
        acceleration: p[0].exp(),
        gain: p[1].exp(),
        angular_acceleration: p[2].exp(),
        ..*start
    };
    if let [c2, c4] = p[3..] {
        // Within what the law accepts (its check), whatever a wide Gaussian draws.
        law.direction = [c2.clamp(-3.0, 3.0), c4.clamp(-3.0, 3.0)];
    }
    law
}

/// The mean return of `law` alone (zero correction) on `count` moves drawn with `seed`.
fn law_return(
    arena: &mut dyn Arena,
    config: &TrainConfig,
    iteration_config: &IterationConfig,
    law: BrakingLaw,
    count: usize,
    seed: u64,
) -> Result<f64, TrainError> {
    let base = BrakingBase {
        law,
        fade_radius: config.learner.fade_radius,
    };
    let policy = base_only_policy(iteration_config, BaseController::Braking(base))?;
    Ok(arena
        .evaluate_on(config, Some(Arc::new(policy)), count, seed)?
        .mean_return)
}

/// Where a search stands: what a checkpoint keeps of it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SearchState {
    pub start: BrakingLaw,
    rng: Pcg64Mcg,
    mean: Vec<f64>,
    deviation: Vec<f64>,
    pub log: Vec<LawSearchLog>,
}

impl SearchState {
    pub fn new(config: &TrainConfig, start: BrakingLaw, search: &LawSearchSettings) -> Self {
        SearchState {
            start,
            rng: Pcg64Mcg::seed_from_u64(config.seed ^ 0x1a57_5eed),
            mean: to_parameters(&start, search.per_direction),
            deviation: vec![
                search.start_deviation;
                to_parameters(&start, search.per_direction).len()
            ],
            log: Vec::new(),
        }
    }

    /// The iterations done.
    pub fn done(&self) -> u32 {
        self.log.len() as u32
    }

    /// The law the search's Gaussian has as its mean now.
    pub fn law(&self) -> BrakingLaw {
        to_law(&self.start, &self.mean)
    }

    /// One iteration: candidates drawn, driven, weighted; the Gaussian refitted.
    pub fn iterate(
        &mut self,
        arena: &mut dyn Arena,
        config: &TrainConfig,
        iteration_config: &IterationConfig,
        search: &LawSearchSettings,
    ) -> Result<&LawSearchLog, TrainError> {
        let iteration = self.done();
        // Apart from the evaluation's and the comparison's move seeds.
        let seed = config
            .seed
            .wrapping_mul(1_000_033)
            .wrapping_add(iteration as u64);
        let mut candidates = Vec::with_capacity(search.candidates);
        let mut returns = Vec::with_capacity(search.candidates);
        for _ in 0..search.candidates {
            let mut p = self.mean.clone();
            for (value, sd) in p.iter_mut().zip(&self.deviation) {
                let z: f64 = StandardNormal.sample(&mut self.rng);
                *value += sd * z;
            }
            let law = to_law(&self.start, &p);
            returns.push(law_return(
                arena,
                config,
                iteration_config,
                law,
                search.moves,
                seed,
            )?);
            candidates.push(p);
        }
        let bandit = learn::reps::solve_bandit(&returns, search.epsilon)?;
        let w = &bandit.weights;
        for j in 0..self.mean.len() {
            let m: f64 = w.iter().zip(&candidates).map(|(w, c)| w * c[j]).sum();
            let var: f64 = w
                .iter()
                .zip(&candidates)
                .map(|(w, c)| w * (c[j] - m).powi(2))
                .sum();
            self.mean[j] = m;
            self.deviation[j] = var.sqrt().max(search.min_deviation);
        }
        let law = self.law();
        self.log.push(LawSearchLog {
            iteration,
            mean_candidate_return: returns.iter().sum::<f64>() / returns.len() as f64,
            best_candidate_return: returns.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            acceleration: law.acceleration,
            gain: law.gain,
            angular_acceleration: law.angular_acceleration,
            direction: law.direction,
            deviation: self.deviation.clone(),
            eta: bandit.eta,
            kl: bandit.kl,
            robot_seconds: arena.robot_seconds(),
            evaluation: None,
        });
        if search.evaluate_each {
            let base = BrakingBase {
                law,
                fade_radius: config.learner.fade_radius,
            };
            let policy = base_only_policy(iteration_config, BaseController::Braking(base))?;
            let e = &config.evaluation;
            let s = arena.evaluate_on(config, Some(Arc::new(policy)), e.rollouts, e.seed)?;
            if let Some(line) = self.log.last_mut() {
                line.evaluation = Some(LawEvaluation {
                    eval_return: s.mean_return,
                    eval_mean_offset_m: s.mean_offset_m,
                    eval_median_offset_m: s.median_offset_m,
                    eval_median_time_s: s.median_time_s,
                    eval_failures: s.failures,
                });
            }
        }
        Ok(&self.log[self.log.len() - 1])
    }
}

/// Runs the whole search from `start` in process; returns the final mean law and the log.
pub fn search(
    config: &TrainConfig,
    iteration_config: &IterationConfig,
    start: BrakingLaw,
    search: &LawSearchSettings,
    mut on_iteration: impl FnMut(&LawSearchLog),
) -> Result<(BrakingLaw, Vec<LawSearchLog>), TrainError> {
    let mut arena = crate::arena::InProcess::new(config)?;
    let mut state = SearchState::new(config, start, search);
    while state.done() < search.iterations {
        on_iteration(state.iterate(&mut arena, config, iteration_config, search)?);
    }
    Ok((state.law(), state.log))
}
