//! `MoveCore` and `VecMoveCore`: `train::gym`'s environments for Python.

use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray1, PyReadwriteArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use train::gym::vector::{StepBuffers, VecMoveEnv};
use train::gym::{EpisodeEnd, MoveEnv, MoveEnvConfig, TaskChanges, ACTION_SIZE, TASK_OPTIONS};

/// Episode ends as the vector writes them: 0 the episode goes on, then these, from 1.
pub const END_NAMES: [&str; 3] = ["new_target", "border", "time_limit"];

fn end_code(end: Option<EpisodeEnd>) -> i8 {
    match end {
        None => 0,
        Some(EpisodeEnd::NewTarget) => 1,
        Some(EpisodeEnd::Border) => 2,
        Some(EpisodeEnd::TimeLimit) => 3,
    }
}

pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The training config a caller names (a file), else the shipped one.
pub fn train_config(path: Option<&str>) -> PyResult<train::TrainConfig> {
    match path {
        Some(path) => train::TrainConfig::load(std::path::Path::new(path)),
        None => train::TrainConfig::builtin(),
    }
    .map_err(value_error)
}

/// The task: a training config's (the shipped one unless `config` names a file), with the
/// options given (`train::gym::TASK_OPTIONS`) put in its place; an unknown option or a value
/// of the wrong type is refused, naming it.
pub fn task(options: Option<&Bound<'_, PyDict>>) -> PyResult<MoveEnvConfig> {
    let mut config = None;
    let mut changes = TaskChanges::default();
    for (key, value) in options.into_iter().flat_map(|d| d.iter()) {
        let name: String = key.extract()?;
        let wrong = |want: &str| value_error(format!("{name} must be {want}, not {value}"));
        let text = || value.extract::<String>().map_err(|_| wrong("a string"));
        let number = || value.extract::<f64>().map_err(|_| wrong("a number"));
        match name.as_str() {
            "config" => config = Some(text()?),
            "model" => changes.model = Some(text()?.parse().map_err(value_error)?),
            "realism" => changes.realism = Some(text()?),
            "robot" => changes.robot = Some(text()?.into()),
            "reset_probability" => changes.reset_probability = Some(number()?),
            "sample_period_s" => changes.sample_period_s = Some(number()?),
            "max_episode_s" => changes.max_episode_s = Some(number()?),
            _ => {
                return Err(value_error(format!(
                    "unknown option {name:?}; the task takes {}",
                    TASK_OPTIONS.join(", ")
                )))
            }
        }
    }
    let train = train_config(config.as_deref())?;
    MoveEnvConfig::from_train(&train)
        .and_then(|task| task.changed(&changes))
        .map_err(value_error)
}

fn action_of(action: &[f64]) -> PyResult<[f64; ACTION_SIZE]> {
    <[f64; ACTION_SIZE]>::try_from(action).map_err(|_| {
        value_error(format!(
            "action has {} numbers, not {ACTION_SIZE}",
            action.len()
        ))
    })
}

fn contiguous<T>(name: &str, r: Result<T, numpy::AsSliceError>) -> PyResult<T> {
    r.map_err(|_| value_error(format!("{name} must be a C-contiguous array")))
}

/// One robot going to random targets (see `train::gym`).
#[pyclass(module = "stp._native")]
pub struct MoveCore {
    env: MoveEnv,
}

#[pymethods]
impl MoveCore {
    #[new]
    #[pyo3(signature = (seed=0, **options))]
    fn new(seed: u64, options: Option<&Bound<'_, PyDict>>) -> PyResult<MoveCore> {
        Ok(MoveCore {
            env: MoveEnv::new(task(options)?, seed).map_err(value_error)?,
        })
    }

    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let obs = self.env.reset(seed).map_err(value_error)?;
        Ok(PyArray1::from_slice(py, &obs))
    }

    /// (observation, reward, terminated, truncated, end: None or one of EPISODE_ENDS)
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        f64,
        bool,
        bool,
        Option<&'static str>,
    )> {
        let action = action_of(contiguous("action", action.as_slice())?)?;
        let step = self.env.step(action);
        Ok((
            PyArray1::from_slice(py, &step.observation),
            step.reward,
            step.terminated,
            step.truncated(),
            step.end.map(EpisodeEnd::name),
        ))
    }

    /// (low, high) of the action box.
    fn action_bounds(&self) -> ([f64; ACTION_SIZE], [f64; ACTION_SIZE]) {
        self.env.action_bounds()
    }

    #[getter]
    fn step_seconds(&self) -> f64 {
        self.env.step_seconds()
    }

    #[getter]
    fn max_episode_steps(&self) -> u64 {
        self.env.max_episode_steps()
    }

    /// The episode's target: x, y, heading (field frame).
    #[getter]
    fn target(&self) -> [f64; 3] {
        self.env.target()
    }

    /// The simulator's truth: x, y, heading.
    #[getter]
    fn truth(&self) -> [f64; 3] {
        self.env.truth()
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.env.time()
    }

    /// The task as a string (model, realism, sampling, reward, time limit).
    fn describe(&self) -> String {
        format!("{:?}", self.env.config())
    }
}

/// `n` robots, each on a field of its own, stepped in one call into the caller's arrays
/// (same-step autoreset; environment k seeded `seed + k`).
#[pyclass(module = "stp._native")]
pub struct VecMoveCore {
    envs: VecMoveEnv,
    ends: Vec<Option<EpisodeEnd>>,
}

#[pymethods]
impl VecMoveCore {
    #[new]
    #[pyo3(signature = (count, seed=0, **options))]
    fn new(count: usize, seed: u64, options: Option<&Bound<'_, PyDict>>) -> PyResult<VecMoveCore> {
        Ok(VecMoveCore {
            envs: VecMoveEnv::new(task(options)?, count, seed).map_err(value_error)?,
            ends: vec![None; count],
        })
    }

    fn __len__(&self) -> usize {
        self.envs.len()
    }

    /// Resets every environment into `observations` (n x 6).
    #[pyo3(signature = (observations, seed=None))]
    fn reset(
        &mut self,
        mut observations: PyReadwriteArray2<'_, f64>,
        seed: Option<u64>,
    ) -> PyResult<()> {
        let obs = contiguous("observations", observations.as_slice_mut())?;
        self.envs.reset(seed, obs).map_err(value_error)
    }

    /// Steps every environment with its row of `actions` (n x 3), writing observations and
    /// final observations (n x 6), rewards, terminated, truncated and episode ends (n: 0 for
    /// none, k for EPISODE_ENDS[k - 1]).
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        actions: PyReadonlyArray2<'_, f64>,
        mut observations: PyReadwriteArray2<'_, f64>,
        mut rewards: PyReadwriteArray1<'_, f64>,
        mut terminated: PyReadwriteArray1<'_, bool>,
        mut truncated: PyReadwriteArray1<'_, bool>,
        mut final_observations: PyReadwriteArray2<'_, f64>,
        mut ends: PyReadwriteArray1<'_, i8>,
    ) -> PyResult<()> {
        let ends_out = contiguous("ends", ends.as_slice_mut())?;
        if ends_out.len() != self.ends.len() {
            return Err(value_error(format!(
                "ends has {} numbers; {} environments need {}",
                ends_out.len(),
                self.ends.len(),
                self.ends.len()
            )));
        }
        self.envs
            .step(
                contiguous("actions", actions.as_slice())?,
                StepBuffers {
                    observations: contiguous("observations", observations.as_slice_mut())?,
                    rewards: contiguous("rewards", rewards.as_slice_mut())?,
                    terminated: contiguous("terminated", terminated.as_slice_mut())?,
                    truncated: contiguous("truncated", truncated.as_slice_mut())?,
                    final_observations: contiguous(
                        "final_observations",
                        final_observations.as_slice_mut(),
                    )?,
                    ends: &mut self.ends,
                },
            )
            .map_err(value_error)?;
        for (out, end) in ends_out.iter_mut().zip(&self.ends) {
            *out = end_code(*end);
        }
        Ok(())
    }

    fn action_bounds(&self) -> ([f64; ACTION_SIZE], [f64; ACTION_SIZE]) {
        self.envs
            .env(0)
            .map_or(([0.0; 3], [0.0; 3]), MoveEnv::action_bounds)
    }

    #[getter]
    fn step_seconds(&self) -> f64 {
        self.envs.env(0).map_or(0.0, MoveEnv::step_seconds)
    }

    #[getter]
    fn max_episode_steps(&self) -> u64 {
        self.envs.env(0).map_or(0, MoveEnv::max_episode_steps)
    }
}
