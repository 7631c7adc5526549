//! `Simulator`: stp's simulated field for scripted experiments, in process (no LCM): reset,
//! teleport, commands, steps and vision frames as numpy arrays.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sim::{ModelKind, SimConfig};
use vocab::TeamColor;

use crate::env::value_error;

/// The columns of `frame()["robots"]` and of `truth()`.
pub const ROBOT_COLUMNS: [&str; 9] = [
    "team", "id", "visible", "x", "y", "theta", "vx", "vy", "omega",
];

fn team(name: &str) -> PyResult<TeamColor> {
    name.parse().map_err(value_error)
}

/// A whole simulated field: `yellow` and `blue` robots, the ball, optionally the referee.
#[pyclass(module = "stp._native")]
pub struct Simulator {
    sim: sim::Simulator,
}

#[pymethods]
impl Simulator {
    #[new]
    #[pyo3(signature = (model="wheels", realism="none", seed=1, yellow=6, blue=6, referee=false))]
    fn new(
        model: &str,
        realism: &str,
        seed: u64,
        yellow: u32,
        blue: u32,
        referee: bool,
    ) -> PyResult<Simulator> {
        let mut config = SimConfig::builtin().map_err(value_error)?;
        config.model = model.parse::<ModelKind>().map_err(value_error)?;
        config.realism = config.realism_source.load(realism).map_err(value_error)?;
        config.robots.yellow = yellow;
        config.robots.blue = blue;
        config.referee.enabled = referee;
        config.seed = seed;
        config.check("Simulator").map_err(value_error)?;
        Ok(Simulator {
            sim: sim::Simulator::new(config),
        })
    }

    /// Starts the field again (robots lined up, time 0), with a new seed when given.
    #[pyo3(signature = (seed=None))]
    fn reset(&mut self, seed: Option<u64>) {
        self.sim.reset(seed);
    }

    /// Puts robot `id` of `team` ("yellow" or "blue") at (x, y, theta), at rest.
    fn teleport(&mut self, team_name: &str, id: u32, x: f64, y: f64, theta: f64) -> PyResult<()> {
        self.sim
            .teleport(team(team_name)?, id, vocab::Pose { x, y, theta })
            .map_err(value_error)
    }

    /// Robot-frame velocity commands (rows vx, vy, omega) for robots `ids` of `team`; a robot
    /// keeps its last command until the simulator's command timeout. Returns how many were
    /// taken (a refused one is logged).
    fn command(
        &mut self,
        team_name: &str,
        ids: PyReadonlyArray1<'_, i64>,
        velocities: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<usize> {
        let color = team(team_name)?;
        let ids = ids.as_array();
        let v = velocities.as_array();
        if v.shape() != [ids.len(), 3] {
            return Err(value_error(format!(
                "velocities has shape {:?}; {} ids need ({}, 3)",
                v.shape(),
                ids.len(),
                ids.len()
            )));
        }
        let commands = ids
            .iter()
            .zip(v.outer_iter())
            .map(|(&id, row)| msgs::stp::RobotCommand {
                id: i32::try_from(id).unwrap_or(-1),
                velocity: msgs::stp::Twist2d {
                    vx: row[0],
                    vy: row[1],
                    omega: row[2],
                },
                ..Default::default()
            })
            .collect::<Vec<_>>();
        let message = msgs::stp::TeamCommands {
            frame_number: self.sim.next_frame_number() - 1,
            team: color.wire(),
            num_commands: commands.len() as i32,
            commands,
        };
        Ok(self.sim.receive_commands(color, &message))
    }

    /// Runs `periods` control periods (10 ms each).
    #[pyo3(signature = (periods=1))]
    fn step(&mut self, periods: u32) {
        for _ in 0..periods {
            self.sim.advance();
        }
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// The next vision frame (what a team would see, with the realism profile's noise, delay
    /// and losses): a dict with frame_number, sim_time, send_time, ball_visible,
    /// ball (x, y, z) and robots (n x 9, columns ROBOT_COLUMNS; team 0 yellow, 1 blue).
    fn frame<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = self.sim.vision_frame();
        let robots = Array2::from_shape_fn((f.robots.len(), ROBOT_COLUMNS.len()), |(i, j)| {
            let r = &f.robots[i];
            [
                f64::from(r.team),
                f64::from(r.id),
                f64::from(u8::from(r.visible)),
                r.pose.x,
                r.pose.y,
                r.pose.theta,
                r.velocity.vx,
                r.velocity.vy,
                r.velocity.omega,
            ][j]
        });
        let out = PyDict::new(py);
        out.set_item("frame_number", f.frame_number)?;
        out.set_item("sim_time", f.sim_time)?;
        out.set_item("send_time", f.send_time)?;
        out.set_item("ball_visible", f.ball_visible)?;
        out.set_item("ball", PyArray1::from_slice(py, &f.ball_position))?;
        out.set_item("robots", robots.into_pyarray(py))?;
        Ok(out)
    }

    /// The simulator's truth of every robot: n x 9 as `frame()["robots"]` (visible always 1).
    fn truth<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let robots = &self.sim.world.robots;
        Array2::from_shape_fn((robots.len(), ROBOT_COLUMNS.len()), |(i, j)| {
            let r = &robots[i];
            [
                f64::from(r.team.wire()),
                f64::from(r.id),
                1.0,
                r.position.x,
                r.position.y,
                r.heading,
                r.velocity.x,
                r.velocity.y,
                r.angular,
            ][j]
        })
        .into_pyarray(py)
    }
}
