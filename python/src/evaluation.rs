//! `evaluate_agent`: a Python agent driven through `stp compare`'s held-out moves, measured as
//! `stp compare` measures its skills (`train::trials`): the same start/target pairs for a seed,
//! the same field per move, time to the target, final offset, overshoot, failures.

use engine::geometry::Pose;
use engine::tracker::Estimate;
use engine::world::World;
use learn::presets::robot_frame_state;
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use train::trials::{one_move_driven, run_trials_with, MoveDriver, TrialSettings};
use train::TrainError;

use crate::env::value_error;

/// The agent as a move driver: every sample period it is given the observation of
/// `stp.MoveEnv` and answers the action (a wanted robot-frame velocity), which is sent every
/// control frame at the robot's accelerations, as `MoveEnv.step` and `gp_move` send it.
struct AgentDriver<'py> {
    agent: Bound<'py, PyAny>,
    target: Pose,
    /// Control frames an action is held for.
    hold: u64,
    frame: u64,
    wanted: [f64; 3],
    last: Option<[f64; 3]>,
    spec: vocab::RobotConfig,
}

impl AgentDriver<'_> {
    fn ask(&self, robot: &Estimate) -> Result<[f64; 3], TrainError> {
        let state = robot_frame_state(
            [robot.pose.x, robot.pose.y, robot.pose.theta],
            [robot.velocity.x, robot.velocity.y, robot.angular],
            [self.target.x, self.target.y, self.target.theta],
        );
        let py = self.agent.py();
        let bad = |detail: String| TrainError::Skill(format!("the agent: {detail}"));
        let answer = self
            .agent
            .call1((PyArray1::from_slice(py, &state),))
            .map_err(|e| bad(e.to_string()))?;
        let values: Vec<f64> = match answer.cast::<PyArray1<f64>>() {
            Ok(array) if array.len() == 3 => array.to_vec().map_err(|e| bad(e.to_string()))?,
            _ => answer
                .extract::<Vec<f64>>()
                .map_err(|_| bad(format!("answered {answer}, not 3 numbers")))?,
        };
        let [vx, vy, w] = values.as_slice() else {
            return Err(bad(format!("answered {} numbers, not 3", values.len())));
        };
        // As `MoveEnv.step` takes an action: clipped to the robot's speeds, NaN as 0.
        let limits = &self.spec.limits;
        let high = [limits.max_speed, limits.max_speed, limits.max_angular_speed];
        let mut action = [*vx, *vy, *w];
        for (a, h) in action.iter_mut().zip(high) {
            *a = if a.is_finite() { a.clamp(-h, h) } else { 0.0 };
        }
        Ok(action)
    }
}

impl MoveDriver for AgentDriver<'_> {
    fn command(
        &mut self,
        _world: &World,
        robot: &Estimate,
        dt: f64,
    ) -> Result<[f64; 3], TrainError> {
        if self.frame % self.hold == 0 {
            self.wanted = self.ask(robot)?;
        }
        self.frame += 1;
        let sent = skills::settle::limited_command(
            robot,
            self.last,
            self.wanted,
            &self.spec,
            self.spec.limits.max_speed,
            dt,
        );
        self.last = Some(sent.field_frame);
        Ok(sent.robot_frame)
    }
}

/// The most moves one evaluation drives (`stp compare` drives 200).
const MAX_MOVES: usize = 100_000;

/// Drives `agent` (a callable: observation, 6 numbers -> action, 3 numbers) through `moves`
/// held-out moves of seed `seed` (`stp compare`'s: 200 and 7), each at most `limit_s`, on the
/// task's model, realism and robot; returns the summary `stp compare` gives a skill.
#[pyfunction]
#[pyo3(signature = (agent, moves=200, seed=7, model="wheels", realism="realistic", robot=None,
    config=None, limit_s=8.0))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate_agent<'py>(
    py: Python<'py>,
    agent: Bound<'py, PyAny>,
    moves: usize,
    seed: u64,
    model: &str,
    realism: &str,
    robot: Option<&str>,
    config: Option<&str>,
    limit_s: f64,
) -> PyResult<Bound<'py, PyDict>> {
    if !agent.is_callable() {
        return Err(value_error("agent must be callable: observation -> action"));
    }
    if moves == 0 || moves > MAX_MOVES {
        return Err(value_error(format!(
            "moves must lie in 1..={MAX_MOVES}, not {moves}"
        )));
    }
    if !(limit_s.is_finite() && limit_s > 0.0 && limit_s <= 600.0) {
        return Err(value_error(format!(
            "limit_s must be positive, not {limit_s}"
        )));
    }
    let options = PyDict::new(py);
    options.set_item("model", model)?;
    options.set_item("realism", realism)?;
    if let Some(robot) = robot {
        options.set_item("robot", robot)?;
    }
    if let Some(config) = config {
        options.set_item("config", config)?;
    }
    let task = crate::env::task(Some(&options))?;
    // The moves are the agent's to drive: the settings' command is not used.
    let mut settings = TrialSettings::new(
        skills::SkillCommand::Halt(skills::NoParams {}),
        task.model,
        &task.realism,
        moves,
        seed,
    );
    settings.limit_s = limit_s;
    settings.reward = task.reward;
    settings.sample_period_s = task.sampling.sample_period_s;
    settings.robot = task.robot.clone().map(std::sync::Arc::new);
    let summary = run_trials_with(&settings, "agent", |field, start, target| {
        let hold = (settings.sample_period_s / field.control_period())
            .round()
            .max(1.0) as u64;
        let mut driver = AgentDriver {
            agent: agent.clone(),
            target,
            hold,
            frame: 0,
            wanted: [0.0; 3],
            last: None,
            spec: field.spec().clone(),
        };
        one_move_driven(field, &settings, &mut driver, start, target)
    })
    .map_err(value_error)?;
    let out = PyDict::new(py);
    out.set_item("moves", summary.moves.len())?;
    out.set_item("failures", summary.failures)?;
    out.set_item("median_time_s", summary.median_time_s)?;
    out.set_item("p95_time_s", summary.p95_time_s)?;
    out.set_item(
        "median_time_ratio_to_bound",
        summary.median_time_ratio_to_bound,
    )?;
    out.set_item("median_offset_m", summary.median_offset_m)?;
    out.set_item("mean_offset_m", summary.mean_offset_m)?;
    out.set_item("offset_ci95_m", summary.offset_ci95_m)?;
    out.set_item("median_overshoot_m", summary.median_overshoot_m)?;
    out.set_item("mean_return", summary.mean_return)?;
    out.set_item("robot_seconds", summary.robot_seconds())?;
    Ok(out)
}
