//! `Policy`: a policy file read and checked as `gp_move` reads it, evaluated on numpy batches.

use std::path::Path;

use learn::policy_file::{self, Expected};
use learn::{MultiGpPolicy, PolicyEvaluator};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::env::value_error;

/// A learned policy (a policy file of `stp train`).
#[pyclass(module = "stp._native")]
pub struct Policy {
    evaluator: PolicyEvaluator<MultiGpPolicy>,
    checksum: String,
}

impl Policy {
    pub fn new(policy: MultiGpPolicy) -> Policy {
        let checksum = policy_file::checksum(&policy).unwrap_or_default();
        Policy {
            evaluator: PolicyEvaluator::new(policy),
            checksum,
        }
    }

    fn rows<'py>(&self, states: &PyReadonlyArray2<'py, f64>) -> PyResult<(usize, usize, usize)> {
        let shape = states.as_array().shape().to_vec();
        let dims = self.evaluator.policy().state_names.len();
        if shape[1] != dims {
            return Err(value_error(format!(
                "states have {} columns; the policy takes {dims}",
                shape[1]
            )));
        }
        Ok((shape[0], dims, self.evaluator.policy().gps.len()))
    }
}

#[pymethods]
impl Policy {
    /// Reads a policy file (format, version and checksum checked).
    #[staticmethod]
    fn load(path: &str) -> PyResult<Policy> {
        let (policy, checksum) =
            policy_file::load_with_checksum(Path::new(path), &Expected::default())
                .map_err(value_error)?;
        Ok(Policy {
            evaluator: PolicyEvaluator::new(policy),
            checksum,
        })
    }

    /// Writes the policy file (the format `stp train` writes and `gp_move` reads).
    fn save(&self, path: &str) -> PyResult<()> {
        policy_file::save(self.evaluator.policy(), Path::new(path))
            .map(|_| ())
            .map_err(value_error)
    }

    #[getter]
    fn checksum(&self) -> &str {
        &self.checksum
    }

    #[getter]
    fn state_dims(&self) -> usize {
        self.evaluator.policy().state_names.len()
    }

    #[getter]
    fn action_dims(&self) -> usize {
        self.evaluator.policy().gps.len()
    }

    /// The mean action of every row of `states` (n x state_dims): n x action_dims.
    fn mean<'py>(
        &mut self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (n, _, a) = self.rows(&states)?;
        let states = states.as_array();
        let mut out = Array2::<f64>::zeros((n, a));
        let mut state = Vec::new();
        for (i, row) in states.outer_iter().enumerate() {
            state.clear();
            state.extend(row.iter());
            let mut action = vec![0.0; a];
            self.evaluator
                .mean(&state, &mut action)
                .map_err(|e| value_error(format!("state {i}: {e}")))?;
            out.row_mut(i)
                .assign(&numpy::ndarray::ArrayView1::from(&action));
        }
        Ok(out.into_pyarray(py))
    }

    /// The mean action and the predictive standard deviation of every row of `states`.
    #[allow(clippy::type_complexity)]
    fn mean_and_std<'py>(
        &mut self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
        let (n, _, a) = self.rows(&states)?;
        let states = states.as_array();
        let mut means = Array2::<f64>::zeros((n, a));
        let mut stds = Array2::<f64>::zeros((n, a));
        let mut state = Vec::new();
        let (mut m, mut s) = (vec![0.0; a], vec![0.0; a]);
        for (i, row) in states.outer_iter().enumerate() {
            state.clear();
            state.extend(row.iter());
            self.evaluator
                .mean_and_std(&state, &mut m, &mut s)
                .map_err(|e| value_error(format!("state {i}: {e}")))?;
            means
                .row_mut(i)
                .assign(&numpy::ndarray::ArrayView1::from(&m));
            stds.row_mut(i)
                .assign(&numpy::ndarray::ArrayView1::from(&s));
        }
        Ok((means.into_pyarray(py), stds.into_pyarray(py)))
    }
}
