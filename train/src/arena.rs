//! Where the training's robot time is spent: the in-process field (`InProcess`, the fast path,
//! a fresh simulator for every evaluation move) or an external field over LCM
//! (`external::ExternalField`). The training loop (`run`) and the law search ask an arena for
//! samples and for evaluations, so the same learning runs on either.

use std::sync::Arc;

use learn::{MultiGpPolicy, Samples, SharedEvaluator};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

use crate::evaluation::evaluate_on;
use crate::field_robot::FieldRobot;
use crate::sampler::{collect, Behaviour, SampleStats};
use crate::trials::TrialSummary;
use crate::{TrainConfig, TrainError};

/// What picks the actions of a batch (see `sampler::Behaviour`, which each robot builds from
/// it).
#[derive(Clone)]
pub enum Explore {
    /// A fixed law (None: standing still) plus Gaussian noise of these deviations.
    Noisy {
        base: Option<learn::BaseController>,
        noise: [f64; 3],
    },
    /// The policy's mean plus its predictive deviation times `noise_scale`.
    Policy {
        policy: Arc<MultiGpPolicy>,
        noise_scale: f64,
    },
}

/// Which part of the training an iteration belongs to (an external field starts each one
/// from the same state, so a resumed run repeats an uninterrupted one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The evaluations before learning (pd_move, the starting law).
    References,
    LawSearch,
    /// The references between the stages (the searched law, the prior).
    BaseReferences,
    Correction,
}

pub trait Arena {
    /// `policy`'s mean (None: `pd_move`) on `count` moves drawn with `seed`, with the
    /// configuration's evaluation length, reward and sample period.
    fn evaluate_on(
        &mut self,
        config: &TrainConfig,
        policy: Option<Arc<MultiGpPolicy>>,
        count: usize,
        seed: u64,
    ) -> Result<TrialSummary, TrainError>;

    /// `config.samples_per_iteration` samples explored with `explore`.
    fn collect(
        &mut self,
        config: &TrainConfig,
        explore: &Explore,
        iteration: u32,
    ) -> Result<(Samples, SampleStats), TrainError>;

    /// Called before each iteration of each stage.
    fn begin(&mut self, _stage: Stage, _iteration: u32) -> Result<(), TrainError> {
        Ok(())
    }

    /// Robot time spent so far (seconds of every robot driven, summed).
    fn robot_seconds(&self) -> f64;
}

/// The in-process field: one robot whose simulator lives across the batches, and one random
/// stream for all of them; every evaluation move on a fresh simulator of its own.
pub struct InProcess {
    field: FieldRobot,
    rng: Pcg64Mcg,
    robot_seconds: f64,
}

impl InProcess {
    pub fn new(config: &TrainConfig) -> Result<InProcess, TrainError> {
        Ok(InProcess {
            field: FieldRobot::with_robot(
                config.model,
                &config.realism,
                config.seed,
                config.robot_spec()?.as_ref(),
            )?,
            rng: Pcg64Mcg::seed_from_u64(config.seed),
            robot_seconds: 0.0,
        })
    }
}

impl Arena for InProcess {
    fn evaluate_on(
        &mut self,
        config: &TrainConfig,
        policy: Option<Arc<MultiGpPolicy>>,
        count: usize,
        seed: u64,
    ) -> Result<TrialSummary, TrainError> {
        let summary = evaluate_on(config, policy, count, seed)?;
        self.robot_seconds += summary.robot_seconds();
        Ok(summary)
    }

    fn collect(
        &mut self,
        config: &TrainConfig,
        explore: &Explore,
        _iteration: u32,
    ) -> Result<(Samples, SampleStats), TrainError> {
        let started = self.field.sim.time();
        let mut explorer = Explorer::new(explore);
        let mut behaviour = explorer.behaviour();
        let out = collect(
            &mut self.field,
            &mut behaviour,
            &config.sampling,
            &config.reward,
            config.samples_per_iteration,
            &mut self.rng,
        );
        self.robot_seconds += self.field.sim.time() - started;
        out
    }

    fn robot_seconds(&self) -> f64 {
        self.robot_seconds
    }
}

/// One robot's way of exploring: `Explore` with the policy's evaluator of its own.
pub struct Explorer {
    explore: Explore,
    evaluator: Option<SharedEvaluator>,
}

impl Explorer {
    pub fn new(explore: &Explore) -> Explorer {
        let evaluator = match explore {
            Explore::Policy { policy, .. } => Some(SharedEvaluator::new(policy.clone())),
            Explore::Noisy { .. } => None,
        };
        Explorer {
            explore: explore.clone(),
            evaluator,
        }
    }

    pub fn behaviour(&mut self) -> Behaviour<'_> {
        match (&self.explore, self.evaluator.as_mut()) {
            (Explore::Policy { noise_scale, .. }, Some(evaluator)) => Behaviour::Policy {
                evaluator,
                noise_scale: *noise_scale,
            },
            (Explore::Noisy { base, noise }, _) => Behaviour::Noisy {
                base: base.clone(),
                noise: *noise,
            },
            // `new` made the evaluator of every policy.
            (Explore::Policy { .. }, None) => Behaviour::Noisy {
                base: None,
                noise: [0.0; 3],
            },
        }
    }
}
