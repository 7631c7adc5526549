//! `SIM_CONTROL` requests: reset, teleports, pause, realism profile, step mode and real-time
//! speed. A request is
//! checked as a whole first; one bad part refuses all of it, so nothing changes half-way.

use msgs::stp::{RobotTeleport, SimControl};

use crate::config::{StepMode, TeamColor};
use crate::geometry::Vec2;
use crate::robot::Robot;
use crate::simulator::Simulator;

/// Robot ids the simulator accepts.
pub const MAX_ROBOT_ID: i32 = 15;

const PAUSE_NO_CHANGE: i8 = 0;
const PAUSE: i8 = 1;
const RESUME: i8 = 2;
const MODE_NO_CHANGE: i8 = 0;
const MODE_LOCKSTEP: i8 = 1;
const MODE_REALTIME: i8 = 2;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("SIM_CONTROL request {request_id}: {field}: {message}")]
pub struct ControlError {
    pub request_id: i64,
    pub field: String,
    pub message: String,
}

impl Simulator {
    /// Checks and applies a control request; a refused one changes nothing and is counted.
    pub fn apply_control(&mut self, control: &SimControl) -> Result<(), ControlError> {
        match self.check_control(control) {
            Ok(profile) => {
                self.apply_checked(control, profile);
                self.count_applied_control();
                Ok(())
            }
            Err(e) => {
                vocab::warn_limited!(self.gates.controls, "{e}: refused");
                self.count_rejected_control();
                Err(e)
            }
        }
    }

    fn check_control(
        &self,
        control: &SimControl,
    ) -> Result<Option<crate::config::RealismProfile>, ControlError> {
        let fail = |field: String, message: String| ControlError {
            request_id: control.request_id,
            field,
            message,
        };
        if control.reset && control.reset_seed < 0 {
            return Err(fail(
                "reset_seed".into(),
                format!("is negative ({})", control.reset_seed),
            ));
        }
        for (i, t) in control.teleports.iter().enumerate() {
            self.check_teleport(t)
                .map_err(|message| fail(format!("teleports[{i}]"), message))?;
        }
        if control.teleport_ball {
            let [x, y, z] = control.ball_position;
            let values = control
                .ball_position
                .iter()
                .chain(control.ball_velocity.iter());
            if values.clone().any(|v| !v.is_finite()) {
                return Err(fail("ball_position".into(), "not finite".into()));
            }
            let radius = self.world.ball_config.radius;
            if !self.world.field.inside_walls(Vec2::new(x, y), radius) || !(0.0..=10.0).contains(&z)
            {
                return Err(fail(
                    "ball_position".into(),
                    format!("({x}, {y}, {z}) is outside the field"),
                ));
            }
        }
        if control.run_periods < 0 || (control.run_periods > 0 && control.pause != RESUME) {
            return Err(fail(
                "run_periods".into(),
                format!(
                    "{}: a number of periods to run after a RESUME (0: run on)",
                    control.run_periods
                ),
            ));
        }
        if !matches!(control.pause, PAUSE_NO_CHANGE | PAUSE | RESUME) {
            return Err(fail(
                "pause".into(),
                format!("unknown value {}", control.pause),
            ));
        }
        if !matches!(
            control.step_mode,
            MODE_NO_CHANGE | MODE_LOCKSTEP | MODE_REALTIME
        ) {
            return Err(fail(
                "step_mode".into(),
                format!("unknown value {}", control.step_mode),
            ));
        }
        let speed = control.realtime_speed;
        if speed != 0.0 && !crate::simulator::SPEED_RANGE.contains(&speed) {
            return Err(fail(
                "realtime_speed".into(),
                format!(
                    "{speed}: simulated seconds per wall second, in [0.01, 100] (0: no change)"
                ),
            ));
        }
        if control.realism_profile.is_empty() {
            return Ok(None);
        }
        self.config()
            .realism_source
            .load(&control.realism_profile)
            .map(Some)
            .map_err(|e| fail("realism_profile".into(), e.to_string()))
    }

    fn check_teleport(&self, t: &RobotTeleport) -> Result<(), String> {
        if TeamColor::from_wire(t.team).is_none() {
            return Err(format!("unknown team {}", t.team));
        }
        if !(0..=MAX_ROBOT_ID).contains(&t.id) {
            return Err(format!("robot id {} outside 0..={MAX_ROBOT_ID}", t.id));
        }
        if !t.present {
            return Ok(());
        }
        let values = [
            t.pose.x,
            t.pose.y,
            t.pose.theta,
            t.velocity.vx,
            t.velocity.vy,
            t.velocity.omega,
        ];
        if values.iter().any(|v| !v.is_finite()) {
            return Err("pose or velocity not finite".into());
        }
        let radius = self.world.robot_config.radius;
        if !self
            .world
            .field
            .inside_walls(Vec2::new(t.pose.x, t.pose.y), radius)
        {
            return Err(format!("({}, {}) is outside the field", t.pose.x, t.pose.y));
        }
        let speed = t.velocity.vx.hypot(t.velocity.vy);
        if speed > 10.0 * self.world.robot_config.limits.max_speed {
            return Err(format!("speed {speed} m/s is not physical"));
        }
        Ok(())
    }

    fn apply_checked(
        &mut self,
        control: &SimControl,
        profile: Option<crate::config::RealismProfile>,
    ) {
        if control.reset {
            let seed = (control.reset_seed > 0).then_some(control.reset_seed as u64);
            self.reset(seed);
        }
        for t in &control.teleports {
            let Some(team) = TeamColor::from_wire(t.team) else {
                continue;
            };
            let id = t.id as u32;
            let existing = self.world.robot_index(team, id);
            if !t.present {
                if let Some(i) = existing {
                    self.world.remove_robot(i);
                }
                continue;
            }
            let position = Vec2::new(t.pose.x, t.pose.y);
            let velocity = Vec2::new(t.velocity.vx, t.velocity.vy);
            let model = self.world.model.clone();
            let index = match existing {
                Some(i) => i,
                None => self
                    .world
                    .insert_robot(Robot::new(team, id, position, t.pose.theta)),
            };
            if matches!(self.world.held, Some((holder, _)) if holder == index) {
                self.world.held = None;
            }
            self.world.robots[index].teleport(
                position,
                t.pose.theta,
                velocity,
                t.velocity.omega,
                &model,
            );
        }
        if control.teleport_ball {
            let [x, y, z] = control.ball_position;
            let [vx, vy, vz] = control.ball_velocity;
            self.place_ball(Vec2::new(x, y), Vec2::new(vx, vy));
            let radius = self.world.ball_config.radius;
            self.world.ball.z = z.max(radius);
            self.world.ball.vz = vz;
        }
        match control.pause {
            PAUSE => self.set_paused(true),
            RESUME if control.run_periods > 0 => self.run_then_pause(control.run_periods as u32),
            RESUME => self.set_paused(false),
            _ => {}
        }
        if control.realtime_speed != 0.0 {
            self.set_speed(control.realtime_speed);
        }
        match control.step_mode {
            MODE_LOCKSTEP => self.set_mode(StepMode::Lockstep),
            MODE_REALTIME => self.set_mode(StepMode::Realtime),
            _ => {}
        }
        if let Some(profile) = profile {
            let name = control.realism_profile.clone();
            self.realism_mut().set_profile(profile, &name);
        }
    }
}
