//! The `stp` Python package's native part (`stp._native`): the move task as environments
//! (`train::gym`), policy files and their evaluation, and one REPS iteration, with numpy arrays
//! read and written in place. The Gymnasium classes are Python (`python/stp/envs.py`) around
//! these.

mod env;
mod evaluation;
mod learning;
mod policy;
mod simulator;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<env::MoveCore>()?;
    m.add_class::<env::VecMoveCore>()?;
    m.add_class::<policy::Policy>()?;
    m.add_class::<simulator::Simulator>()?;
    m.add_function(wrap_pyfunction!(learning::reps_iteration, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::evaluate_agent, m)?)?;
    m.add("ROBOT_COLUMNS", simulator::ROBOT_COLUMNS.to_vec())?;
    m.add("OBSERVATION_SIZE", train::gym::OBSERVATION_SIZE)?;
    m.add("ACTION_SIZE", train::gym::ACTION_SIZE)?;
    m.add("STATE_NAMES", learn::presets::STATE_NAMES.to_vec())?;
    m.add("EPISODE_ENDS", env::END_NAMES.to_vec())?;
    m.add("TASK_OPTIONS", train::gym::TASK_OPTIONS.to_vec())?;
    Ok(())
}
