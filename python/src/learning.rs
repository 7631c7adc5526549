//! One REPS iteration on samples given as numpy arrays, with a training config's learner (the
//! shipped `configs/train.ron` unless a file is named): what `stp train` does with a batch.

use faer::Mat;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::env::value_error;
use crate::policy::Policy;

fn matrix(
    name: &str,
    a: &PyReadonlyArray2<'_, f64>,
    rows: usize,
    cols: usize,
) -> PyResult<Mat<f64>> {
    let a = a.as_array();
    if a.shape() != [rows, cols] {
        return Err(value_error(format!(
            "{name} has shape {:?}, not ({rows}, {cols})",
            a.shape()
        )));
    }
    Ok(Mat::from_fn(rows, cols, |i, j| a[(i, j)]))
}

/// One iteration on n samples: states and next_states n x 6, actions n x 3, rewards n, and
/// (for the advantage weights) the behaviour's mean actions n x 3. Returns the new policy and
/// a report (eta, kl, converged, newton_iterations, constraint_violation, lambda, weights).
#[pyfunction]
#[pyo3(signature = (states, actions, rewards, next_states, behaviour_means=None, config=None,
    iteration=1, seed=None))]
#[allow(clippy::too_many_arguments)]
pub fn reps_iteration<'py>(
    py: Python<'py>,
    states: PyReadonlyArray2<'py, f64>,
    actions: PyReadonlyArray2<'py, f64>,
    rewards: PyReadonlyArray1<'py, f64>,
    next_states: PyReadonlyArray2<'py, f64>,
    behaviour_means: Option<PyReadonlyArray2<'py, f64>>,
    config: Option<&str>,
    iteration: u32,
    seed: Option<u64>,
) -> PyResult<(Policy, Bound<'py, PyDict>)> {
    let train = crate::env::train_config(config)?;
    let rewards = rewards.as_slice().map_err(value_error)?.to_vec();
    let n = rewards.len();
    let (ds, da) = (
        learn::presets::STATE_NAMES.len(),
        learn::presets::ACTION_NAMES.len(),
    );
    let samples = learn::Samples {
        states: matrix("states", &states, n, ds)?,
        actions: matrix("actions", &actions, n, da)?,
        rewards,
        next_states: matrix("next_states", &next_states, n, ds)?,
        behaviour_means: behaviour_means
            .map(|m| matrix("behaviour_means", &m, n, da))
            .transpose()?,
    };
    let out = learn::reps_iteration(
        &samples,
        &train::run::iteration_config(&train),
        iteration,
        seed.unwrap_or(train.seed),
        "stp.reps_iteration (Python)",
    )
    .map_err(value_error)?;
    let report = PyDict::new(py);
    report.set_item("eta", out.fit_weights.eta)?;
    report.set_item("kl", out.fit_weights.kl)?;
    report.set_item("converged", out.reps.converged)?;
    report.set_item("newton_iterations", out.reps.iterations)?;
    report.set_item("constraint_violation", out.reps.constraint_violation)?;
    report.set_item("lambda", out.lambdas.clone())?;
    report.set_item("weights", out.fit_weights.relative.clone())?;
    Ok((Policy::new(out.policy), report))
}
