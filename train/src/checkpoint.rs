//! The training's state after every iteration, written to a file so that a run stopped by a
//! crash or a dropped connection resumes where it was (`stp train --resume`). Written whole to
//! a temporary file and renamed over the last one: a crash while writing leaves the previous
//! checkpoint.

use std::path::{Path, PathBuf};

use faer::Mat;
use learn::{BrakingLaw, MultiGpPolicy, Samples};
use serde::{Deserialize, Serialize};

use crate::law_search::SearchState;
use crate::run::IterationLog;
use crate::trials::TrialSummary;
use crate::{TrainConfig, TrainError};

/// The format's version: a checkpoint of another is refused.
pub const VERSION: u32 = 1;

/// Samples as rows (a checkpoint is JSON; floats round-trip exactly).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SamplesRecord {
    states: Vec<Vec<f64>>,
    actions: Vec<Vec<f64>>,
    rewards: Vec<f64>,
    next_states: Vec<Vec<f64>>,
    behaviour_means: Option<Vec<Vec<f64>>>,
}

fn rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn matrix(rows: &[Vec<f64>], width: usize, what: &str) -> Result<Mat<f64>, String> {
    if let Some((i, r)) = rows.iter().enumerate().find(|(_, r)| r.len() != width) {
        return Err(format!(
            "{what} row {i} has {} numbers, not {width}",
            r.len()
        ));
    }
    Ok(Mat::from_fn(rows.len(), width, |i, j| rows[i][j]))
}

impl SamplesRecord {
    pub fn of(s: &Samples) -> SamplesRecord {
        SamplesRecord {
            states: rows(&s.states),
            actions: rows(&s.actions),
            rewards: s.rewards.clone(),
            next_states: rows(&s.next_states),
            behaviour_means: s.behaviour_means.as_ref().map(rows),
        }
    }

    pub fn samples(&self) -> Result<Samples, String> {
        let n = self.rewards.len();
        if self.states.len() != n || self.actions.len() != n || self.next_states.len() != n {
            return Err(format!(
                "{} states, {} actions, {} next states for {n} rewards",
                self.states.len(),
                self.actions.len(),
                self.next_states.len()
            ));
        }
        Ok(Samples {
            states: matrix(&self.states, 6, "state")?,
            actions: matrix(&self.actions, 3, "action")?,
            rewards: self.rewards.clone(),
            next_states: matrix(&self.next_states, 6, "next state")?,
            behaviour_means: match &self.behaviour_means {
                Some(m) => Some(matrix(m, 3, "behaviour mean")?),
                None => None,
            },
        })
    }
}

/// The best policy so far: its evaluation return and iteration.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Best {
    pub eval_return: f64,
    pub iteration: u32,
    pub policy: MultiGpPolicy,
}

/// Everything a resumed run needs. Parts are filled in as the training gets to them.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrainState {
    pub version: u32,
    /// The configuration the run was started with: resuming with another is refused.
    pub config: TrainConfig,
    pub pd_reference: Option<TrialSummary>,
    /// The law search: its starting law alone on the evaluation moves, and where it stands.
    pub start_reference: Option<TrialSummary>,
    pub search: Option<SearchState>,
    /// The law the corrections are learned on (the search's result).
    pub law: Option<BrakingLaw>,
    pub base_reference: Option<TrialSummary>,
    pub prior_reference: Option<TrialSummary>,
    /// The correction stage: the batches kept, the policy exploring, the best, the log.
    pub batches: Vec<SamplesRecord>,
    pub current: Option<MultiGpPolicy>,
    pub best: Option<Best>,
    pub log: Vec<IterationLog>,
    /// Robot time spent so far, s.
    pub robot_seconds: f64,
}

impl TrainState {
    pub fn new(config: &TrainConfig) -> TrainState {
        TrainState {
            version: VERSION,
            config: config.clone(),
            pd_reference: None,
            start_reference: None,
            search: None,
            law: None,
            base_reference: None,
            prior_reference: None,
            batches: Vec::new(),
            current: None,
            best: None,
            log: Vec::new(),
            robot_seconds: 0.0,
        }
    }
}

/// Where checkpoints go.
#[derive(Debug, Clone)]
pub struct Checkpoints {
    pub path: PathBuf,
}

impl Checkpoints {
    pub fn write(&self, state: &TrainState) -> Result<(), TrainError> {
        let fail = |detail: String| TrainError::Config {
            path: self.path.display().to_string(),
            detail,
        };
        let text = serde_json::to_string(state).map_err(|e| fail(e.to_string()))?;
        let tmp = self.path.with_extension("partial");
        std::fs::write(&tmp, text).map_err(|e| fail(format!("writing {}: {e}", tmp.display())))?;
        std::fs::rename(&tmp, &self.path).map_err(|e| fail(format!("renaming: {e}")))
    }

    /// The checkpoint at `path` for a run of `config`.
    pub fn read(path: &Path, config: &TrainConfig) -> Result<TrainState, TrainError> {
        let fail = |detail: String| TrainError::Config {
            path: path.display().to_string(),
            detail,
        };
        let text = std::fs::read_to_string(path).map_err(|e| fail(e.to_string()))?;
        let mut state: TrainState = serde_json::from_str(&text)
            .map_err(|e| fail(format!("line {}, column {}: {e}", e.line(), e.column())))?;
        if state.version != VERSION {
            return Err(fail(format!(
                "a checkpoint of format {}, this build reads {VERSION}",
                state.version
            )));
        }
        if &state.config != config {
            return Err(fail(
                "the checkpoint was written by a run of another configuration".into(),
            ));
        }
        for (i, b) in state.batches.iter().enumerate() {
            b.samples().map_err(|e| fail(format!("batch {i}: {e}")))?;
        }
        // A policy's factors are not written (as in policy files): rebuilt, as fitted.
        let policies = state
            .current
            .iter_mut()
            .map(|p| ("current", p))
            .chain(state.best.iter_mut().map(|b| ("best", &mut b.policy)));
        for (which, policy) in policies {
            for (a, gp) in policy.gps.iter_mut().enumerate() {
                gp.restore_factor()
                    .map_err(|e| fail(format!("the {which} policy's GP {a}: {e}")))?;
            }
            policy
                .check()
                .map_err(|e| fail(format!("the {which} policy: {e}")))?;
        }
        Ok(state)
    }
}
