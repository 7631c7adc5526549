//! The samples an iteration learns from, (s, a, r, s') and the behaviour's mean action, row by
//! row, with their checks and their concatenation.

use faer::Mat;

use crate::error::{finite_rows, finite_values, LearnError};

/// The samples of one iteration: row `i` of each matrix belongs to sample `i`.
#[derive(Debug, Clone)]
pub struct Samples {
    pub states: Mat<f64>,
    pub actions: Mat<f64>,
    pub rewards: Vec<f64>,
    pub next_states: Mat<f64>,
    /// The behaviour's mean action at each state (n x actions): the exploration noise of a
    /// sample is its action less this. Needed by `Weighting::Advantage`; None when unknown.
    pub behaviour_means: Option<Mat<f64>>,
}

impl Samples {
    pub fn len(&self) -> usize {
        self.rewards.len()
    }
    pub fn is_empty(&self) -> bool {
        self.rewards.is_empty()
    }

    /// The batches one after another (of the first batch's widths); behaviour means only when
    /// every batch has them.
    pub fn concat(batches: &[Samples]) -> Samples {
        let n: usize = batches.iter().map(Samples::len).sum();
        let width = |m: fn(&Samples) -> &Mat<f64>| batches.first().map_or(0, |b| m(b).ncols());
        // Row `i` of the whole as (batch, row in it).
        let place: Vec<(usize, usize)> = batches
            .iter()
            .enumerate()
            .flat_map(|(b, batch)| (0..batch.len()).map(move |i| (b, i)))
            .collect();
        let stack = |m: fn(&Samples) -> &Mat<f64>| {
            Mat::from_fn(n, width(m), |i, j| {
                let (b, r) = place[i];
                m(&batches[b])[(r, j)]
            })
        };
        let behaviour_means = batches
            .iter()
            .all(|b| b.behaviour_means.is_some())
            .then(|| {
                Mat::from_fn(n, width(|s| &s.actions), |i, j| {
                    let (b, r) = place[i];
                    batches[b]
                        .behaviour_means
                        .as_ref()
                        .map_or(0.0, |m| m[(r, j)])
                })
            });
        Samples {
            states: stack(|s| &s.states),
            actions: stack(|s| &s.actions),
            rewards: place.iter().map(|&(b, r)| batches[b].rewards[r]).collect(),
            next_states: stack(|s| &s.next_states),
            behaviour_means,
        }
    }
    pub(crate) fn check(&self) -> Result<(), LearnError> {
        let n = self.rewards.len();
        if self.states.nrows() != n || self.actions.nrows() != n || self.next_states.nrows() != n {
            return Err(LearnError::Shape {
                what: "samples",
                detail: format!(
                    "{n} rewards, {} states, {} actions, {} next states",
                    self.states.nrows(),
                    self.actions.nrows(),
                    self.next_states.nrows()
                ),
            });
        }
        if let Some(means) = &self.behaviour_means {
            if means.nrows() != n || means.ncols() != self.actions.ncols() {
                return Err(LearnError::Shape {
                    what: "samples",
                    detail: format!(
                        "behaviour means are {} x {}, actions {n} x {}",
                        means.nrows(),
                        means.ncols(),
                        self.actions.ncols()
                    ),
                });
            }
        }
        if self.next_states.ncols() != self.states.ncols() {
            return Err(LearnError::Shape {
                what: "samples",
                detail: "states and next states differ in width".into(),
            });
        }
        finite_rows("samples", "states", self.states.as_ref())?;
        finite_rows("samples", "actions", self.actions.as_ref())?;
        finite_values("samples", "reward", &self.rewards)?;
        finite_rows("samples", "next_states", self.next_states.as_ref())?;
        if let Some(means) = &self.behaviour_means {
            finite_rows("samples", "behaviour_means", means.as_ref())?;
        }
        Ok(())
    }
}
