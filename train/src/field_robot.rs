//! One robot alone on the simulated field, seen through the tracker as a team sees it: the
//! harness of sampling, evaluation and move trials. Commands are robot-frame velocities sent
//! every control period: as given (`step`, for a skill's output, which keeps its own limits), or
//! as a move skill would send a wanted command (`drive`: at the robot spec's accelerations).

use engine::geometry::{to_field_frame, Pose, Vec2};
use engine::tracker::{Estimate, TrackerConfig};
use engine::world::{TeamColor, World, WorldModel};
use msgs::stp::{RobotCommand, TeamCommands, Twist2d};
use sim::{ModelKind, Simulator};

use crate::TrainError;

pub struct FieldRobot {
    pub sim: Simulator,
    model: WorldModel,
    /// The world of the last `observe`.
    world: Option<World>,
    frame_number: i64,
    /// The robot as last seen (the frame a command is turned into and out of).
    seen: Option<Estimate>,
    /// The last command sent, field frame (None before the robot was seen, and after a
    /// teleport: a move starts from the measured velocity).
    last: Option<[f64; 3]>,
    /// Every command sent since `record_commands`, field frame.
    sent: Option<Vec<[f64; 3]>>,
}

/// The robot's world: the simulator's field, and the simulator's robot as its spec (the harness
/// knows the robot it drives).
fn world_model(config: &sim::SimConfig) -> WorldModel {
    WorldModel::new(
        TeamColor::Yellow,
        TrackerConfig::default(),
        config.field.clone(),
        config.robot.clone(),
    )
}

impl FieldRobot {
    /// A field with one yellow robot (id 0), no referee, the model and realism profile named.
    pub fn new(model: ModelKind, realism: &str, seed: u64) -> Result<FieldRobot, TrainError> {
        Self::with_robot(model, realism, seed, None)
    }

    /// As `new`, with `robot` (None: the built-in one) as the simulated robot and its spec.
    pub fn with_robot(
        model: ModelKind,
        realism: &str,
        seed: u64,
        robot: Option<&vocab::RobotConfig>,
    ) -> Result<FieldRobot, TrainError> {
        let mut config = sim::SimConfig::builtin().map_err(|e| TrainError::Sim(e.to_string()))?;
        if let Some(robot) = robot {
            config.robot = robot.clone();
        }
        config.model = model;
        config.robots.yellow = 1;
        config.robots.blue = 0;
        config.referee.enabled = false;
        config.realism = config
            .realism_source
            .load(realism)
            .map_err(|e| TrainError::Sim(e.to_string()))?;
        config.seed = seed;
        Ok(FieldRobot {
            model: world_model(&config),
            sim: Simulator::new(config),
            world: None,
            frame_number: 0,
            seen: None,
            last: None,
            sent: None,
        })
    }

    pub fn control_period(&self) -> f64 {
        self.sim.config().control_period_s
    }

    /// Puts the robot at `pose` at rest (the tracker starts again too).
    pub fn teleport(&mut self, pose: Pose) -> Result<(), TrainError> {
        self.sim
            .teleport(TeamColor::Yellow, 0, pose)
            .map_err(|e| TrainError::Sim(e.to_string()))?;
        self.model = world_model(self.sim.config());
        self.world = None;
        self.seen = None;
        self.last = None;
        Ok(())
    }

    /// Takes this frame's vision: the robot as the tracker sees it now (None until vision has
    /// shown it). Call once per frame, before `step`.
    pub fn observe(&mut self) -> Option<Estimate> {
        let frame = self.sim.vision_frame();
        self.frame_number = frame.frame_number;
        // The simulator's own frames pass the frame checks; one that did not would leave the
        // robot unseen for this frame.
        let Ok(world) = self.model.on_vision(&frame) else {
            self.world = None;
            return None;
        };
        let robot = world.our_robot(0).copied();
        self.world = Some(world);
        if robot.is_some() {
            self.seen = robot;
        }
        robot
    }

    /// The robot's spec, limits included: the one its world carries (`world_model`), which
    /// `gp_move` reads its accelerations from, and the simulator drives the robot with.
    pub fn spec(&self) -> &vocab::RobotConfig {
        &self.sim.config().robot
    }

    /// Sends what a move skill may send this frame when it wants `wanted` (robot frame), and
    /// advances one control period: the change from the last command limited by the spec's
    /// accelerations in the field frame (`skills::settle::limited_command`, as `gp_move`), from
    /// the measured velocity when there is no last command. Not seen yet: it stands.
    pub fn drive(&mut self, wanted: [f64; 3]) {
        let Some(robot) = self.seen else {
            self.step([0.0; 3]);
            return;
        };
        let spec = self.spec();
        let command = skills::settle::limited_command(
            &robot,
            self.last,
            wanted,
            spec,
            spec.limits.max_speed,
            self.control_period(),
        );
        self.send(command.robot_frame, Some(command.field_frame));
    }

    /// Keeps every command sent from now on (field frame, turned with the heading last seen,
    /// the one `drive` turns with), for `sent`.
    pub fn record_commands(&mut self) {
        self.sent = Some(Vec::new());
    }

    /// The commands sent since `record_commands` (field frame, `vx vy omega`).
    pub fn sent(&self) -> &[[f64; 3]] {
        self.sent.as_deref().unwrap_or(&[])
    }

    /// The world of the last `observe` (for skills that want a `SkillContext`).
    pub fn world(&self) -> Option<&World> {
        self.world.as_ref()
    }

    /// Sends `command` (robot frame) for this frame and advances one control period.
    pub fn step(&mut self, command: [f64; 3]) {
        self.send(command, None);
    }

    /// `step`, with the command in the field frame as `drive` limited it (kept as the last
    /// command as it is, not turned back from the robot frame: as `gp_move` and the
    /// `policy_trainer` role keep it, to the last bit).
    fn send(&mut self, command: [f64; 3], field_frame: Option<[f64; 3]>) {
        let commands = TeamCommands {
            frame_number: self.frame_number,
            team: 0,
            num_commands: 1,
            commands: vec![RobotCommand {
                id: 0,
                velocity: Twist2d {
                    vx: command[0],
                    vy: command[1],
                    omega: command[2],
                },
                ..RobotCommand::default()
            }],
        };
        self.sim.receive_commands(TeamColor::Yellow, &commands);
        self.model.record_command(self.sim.time(), 0, command);
        self.sim.advance();
        self.last = field_frame.or_else(|| {
            self.seen.map(|robot| {
                let v = to_field_frame(Vec2::new(command[0], command[1]), robot.pose.theta);
                [v.x, v.y, command[2]]
            })
        });
        if let (Some(sent), Some(last)) = (self.sent.as_mut(), self.last) {
            sent.push(last);
        }
    }

    /// The simulator's truth: position, heading.
    pub fn truth(&self) -> Pose {
        let r = &self.sim.world.robots[0];
        Pose {
            x: r.position.x,
            y: r.position.y,
            theta: r.heading,
        }
    }

    pub fn truth_speed(&self) -> f64 {
        self.sim.world.robots[0].velocity.norm()
    }
}

impl crate::harness::RobotHarness for FieldRobot {
    fn control_period(&self) -> f64 {
        FieldRobot::control_period(self)
    }
    fn spec(&self) -> &vocab::RobotConfig {
        FieldRobot::spec(self)
    }
    /// The whole field, centred on the origin.
    fn area(&self) -> crate::harness::Area {
        let f = &self.sim.config().field;
        crate::harness::Area {
            centre: Vec2::zeros(),
            half: (f.length / 2.0, f.width / 2.0),
        }
    }
    fn time(&self) -> f64 {
        self.sim.time()
    }
    fn observe(&mut self) -> Option<Estimate> {
        FieldRobot::observe(self)
    }
    fn world(&self) -> Option<&World> {
        FieldRobot::world(self)
    }
    fn drive(&mut self, wanted: [f64; 3]) {
        FieldRobot::drive(self, wanted)
    }
    fn step(&mut self, command: [f64; 3]) {
        FieldRobot::step(self, command)
    }
    fn place(&mut self, pose: Pose) -> Result<(), TrainError> {
        self.teleport(pose)
    }
    /// The simulator's truth.
    fn measured(&self) -> Option<(Pose, [f64; 3])> {
        let r = &self.sim.world.robots[0];
        Some((self.truth(), [r.velocity.x, r.velocity.y, r.angular]))
    }
}
