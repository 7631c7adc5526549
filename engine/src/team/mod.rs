//! The control loop of one team, one vision frame at a time: vision -> tracker -> role
//! assignment -> roles -> skills -> commands and telemetry. The play (set by the Lua host, or
//! directly) is a list of role specs in priority order. A `SKILL_REQUEST` drives one robot with
//! a skill command until it is released; robots without a role or request run the idle command.
//!
//! Generic over the command type `C` and the role spec type `R` (the skills and roles crates
//! define them), so skills and roles are plugins the engine never names.

use std::collections::BTreeMap;

use msgs::stp::{
    Pose2d, RefereeState, RobotCommand, RobotTelemetry, TeamCommands, Telemetry, Twist2d,
    VisionFrame,
};
use tracing::warn;

mod requests;
mod roles;

use crate::arrivals::{ArrivalSummary, Arrivals};
use crate::frame_check::FrameRefused;
use crate::playbook::Playbook;
use crate::role::{LastCommand, Role, RoleContext, RoleError, RoleRegistry, RoleSpec};
use crate::skill::{Command, SkillContext, SkillError, SkillOutput, SkillRegistry};
use crate::slot::Slot;
use crate::tracker::TrackerConfig;
use crate::world::{TeamColor, World, WorldModel};
use vocab::log_gate::LogGate;

#[derive(Debug, Clone, PartialEq)]
pub struct TeamConfig<C: Command> {
    pub color: TeamColor,
    pub control_period_s: f64,
    pub tracker: TrackerConfig,
    /// What a robot with nothing else to do runs.
    pub idle: C,
    /// The move skill every role moves with.
    pub move_skill: C::MoveSkill,
    pub field: crate::world::FieldConfig,
    /// Our robots' spec (`configs/robot.ron` unless the team file names another).
    pub robot: crate::world::RobotConfig,
    /// Numbers the plays read as `world.vars` (the training field's settings).
    pub vars: BTreeMap<String, f64>,
}

impl<C: Command> TeamConfig<C> {
    pub fn new(color: TeamColor, idle: C, move_skill: C::MoveSkill) -> TeamConfig<C> {
        TeamConfig {
            color,
            control_period_s: 0.01,
            tracker: TrackerConfig::default(),
            idle,
            move_skill,
            field: crate::world::FieldConfig::division_b(),
            robot: vocab::robot::builtin().clone(),
            vars: BTreeMap::new(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TeamError {
    #[error("SKILL_REQUEST {request_id}: {detail}")]
    Request { request_id: i64, detail: String },
    #[error(transparent)]
    Skill(#[from] SkillError),
    #[error(transparent)]
    Role(#[from] RoleError),
}

/// A role of the current play.
struct ActiveRole<C: Command, R> {
    spec: R,
    role: Box<dyn Role<C, R>>,
}

/// One frame's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameOutput {
    pub commands: TeamCommands,
    pub telemetry: Telemetry,
    /// This frame's debug shapes (for `DEBUG`).
    pub drawing: msgs::stp::DebugShapes,
    pub world: World,
}

pub struct Team<C: Command, R: RoleSpec> {
    config: TeamConfig<C>,
    model: WorldModel,
    registry: SkillRegistry<C>,
    role_registry: RoleRegistry<C, R>,
    slots: BTreeMap<u32, Slot<C>>,
    roles: Vec<ActiveRole<C, R>>,
    /// Last frame's roles by name, each with its robot.
    holders: Vec<(&'static str, Option<u32>)>,
    play: String,
    playbook: Option<Playbook<R>>,
    /// The roles last taken from the playbook, and its last error (logged once).
    applied: Option<(String, Vec<R>)>,
    last_play_error: Option<String>,
    arrivals: Arrivals,
    /// Last frame's play and referee command: a move whose target jumps as they change is
    /// interrupted, not abandoned.
    last_game: (String, vocab::RefereeCommand),
    /// Last frame's plans of our robots (id, plan): this frame's planners keep clear of them.
    last_plans: Vec<(u32, crate::planner::Plan)>,
    /// Skills giving non-finite commands (rate-limited warnings).
    non_finite: LogGate,
}

impl<C: Command, R: RoleSpec> Team<C, R> {
    /// A team; fails when a skill or role its command and spec types can name is not registered
    /// (so no frame meets a missing plugin) or the idle command is refused.
    pub fn new(
        config: TeamConfig<C>,
        registry: SkillRegistry<C>,
        role_registry: RoleRegistry<C, R>,
    ) -> Result<Team<C, R>, TeamError> {
        registry
            .require(C::skill_names())
            .map_err(SkillError::from)?;
        role_registry
            .require(R::role_names())
            .map_err(RoleError::from)?;
        crate::skill::create(&registry, &config.idle)?;
        Ok(Team {
            model: WorldModel::new(
                config.color,
                config.tracker,
                config.field.clone(),
                config.robot.clone(),
            ),
            config,
            registry,
            role_registry,
            slots: BTreeMap::new(),
            roles: Vec::new(),
            holders: Vec::new(),
            play: String::new(),
            playbook: None,
            applied: None,
            last_play_error: None,
            arrivals: Arrivals::default(),
            last_game: (String::new(), vocab::RefereeCommand::Halt),
            last_plans: Vec::new(),
            non_finite: LogGate::every_few_seconds(),
        })
    }

    /// How many robots the team keeps state for (at most one per robot id, 0-15).
    pub fn robots_kept(&self) -> usize {
        self.slots.len()
    }

    /// The playbook, if the team plays one.
    pub fn playbook(&self) -> Option<&Playbook<R>> {
        self.playbook.as_ref()
    }

    /// Lets the Lua playbook choose the play every frame.
    pub fn set_playbook(&mut self, mut playbook: Playbook<R>) {
        playbook.set_vars(self.config.vars.clone());
        self.playbook = Some(playbook);
        self.applied = None;
    }

    pub fn playbook_mut(&mut self) -> Option<&mut Playbook<R>> {
        self.playbook.as_mut()
    }

    /// Asks the playbook for this frame's roles; on any error the last good play goes on.
    fn run_playbook(&mut self, world: &World) {
        let Some(book) = self.playbook.as_mut() else {
            return;
        };
        match book.select(world) {
            Ok(choice) => {
                if self.applied.as_ref() != Some(&choice) {
                    match self.set_roles(&choice.0, &choice.1) {
                        Ok(()) => {
                            self.applied = Some(choice);
                            self.last_play_error = None;
                        }
                        Err(e) => self.report_play_error(format!("play {}: {e}", choice.0)),
                    }
                }
            }
            Err(e) => self.report_play_error(e.to_string()),
        }
    }

    fn report_play_error(&mut self, message: String) {
        if self.last_play_error.as_deref() != Some(message.as_str()) {
            warn!("{message}; the last good play goes on");
            self.last_play_error = Some(message);
        }
    }

    /// The last playbook error, while it persists.
    pub fn play_error(&self) -> Option<&str> {
        self.last_play_error.as_deref()
    }

    /// Times from a new move target to being there, over the team's life so far.
    pub fn arrivals(&self) -> ArrivalSummary {
        self.arrivals.summary()
    }

    pub fn color(&self) -> TeamColor {
        self.config.color
    }

    pub fn config(&self) -> &TeamConfig<C> {
        &self.config
    }

    /// The field the team plays on.
    pub fn field(&self) -> &vocab::FieldConfig {
        self.model.field()
    }

    /// Plays on `field` from the next frame (the SSL bridge names it from SSL-Vision).
    pub fn set_field(&mut self, field: vocab::FieldConfig) {
        self.model.set_field(field);
    }

    /// What the robots report about themselves; another team's is refused.
    pub fn on_feedback(&mut self, feedback: &msgs::stp::RobotFeedback) -> Result<(), String> {
        self.model.on_feedback(feedback)
    }

    pub fn on_referee(&mut self, referee: &RefereeState) {
        self.model.on_referee(referee);
    }

    /// The node running the team was away `seconds` (wall clock) since the last frame the team
    /// took: the next frame's clock may jump ahead by that much at once (a stalled AI acts on
    /// the first frame after the stall; see [`crate::frame_check`]).
    pub fn vouch_away(&mut self, seconds: f64) {
        self.model.vouch_away(seconds);
    }

    /// Runs one frame: every robot of ours the tracker knows gets its skill ticked. A frame
    /// the world model refuses (see [`crate::frame_check`]) changes nothing and is answered
    /// with nothing.
    pub fn on_vision(&mut self, frame: &VisionFrame) -> Result<FrameOutput, FrameRefused> {
        let mut world = self.model.on_vision(frame)?;
        world.planned = self
            .last_plans
            .drain(..)
            .map(|(id, plan)| plan.ahead(id, world.time - plan.made_at))
            .collect();
        self.run_playbook(&world);
        let role_of = self.assign_roles(&world);
        let game_changed = self.last_game.0 != self.play || self.last_game.1 != world.game.command;
        if game_changed {
            self.last_game = (self.play.clone(), world.game.command);
        }
        let mut drawing = self
            .playbook
            .as_mut()
            .map(Playbook::take_drawing)
            .unwrap_or_default();
        drawing.own_robots(self.config.color);
        let mut commands = Vec::with_capacity(world.ours.len());
        let mut robots = Vec::with_capacity(world.ours.len());
        for robot in &world.ours {
            if !self.slots.contains_key(&robot.id) {
                match Slot::new(&self.registry, self.config.idle.clone()) {
                    Ok(slot) => {
                        self.slots.insert(robot.id, slot);
                    }
                    Err(e) => {
                        warn!("{e}");
                        continue;
                    }
                }
            }
            let Some(slot) = self.slots.get_mut(&robot.id) else {
                continue;
            };
            if !slot.requested {
                match role_of.get(&robot.id) {
                    Some(&r) => {
                        let active = &mut self.roles[r];
                        let name = active.spec.role_name();
                        let last = (slot.role == Some(name)).then_some(LastCommand {
                            command: &slot.command,
                            status: &slot.status,
                        });
                        let ctx = RoleContext {
                            world: &world,
                            robot,
                            move_skill: self.config.move_skill,
                            last,
                            dt: self.config.control_period_s,
                        };
                        let command = active.role.decide(&ctx);
                        active.role.draw(&ctx, &mut drawing);
                        slot.ensure_or_idle(&self.registry, &command, &self.config.idle, robot.id);
                        slot.role = Some(name);
                    }
                    None => {
                        slot.ensure_or_idle(
                            &self.registry,
                            &self.config.idle,
                            &self.config.idle,
                            robot.id,
                        );
                        slot.role = None;
                    }
                }
            }
            let skill_ctx = SkillContext {
                world: &world,
                robot,
                dt: self.config.control_period_s,
            };
            let out = slot.skill.tick(&skill_ctx);
            slot.status = out.status.clone();
            // This tick's plan (not one an earlier tick left), unless the robot is to stand.
            let plan = slot
                .skill
                .plan()
                .filter(|p| p.made_at == world.time && !world.game.referee_halts());
            let path = plan.map(|p| p.path()).unwrap_or_default();
            if let Some(plan) = plan {
                self.last_plans.push((robot.id, plan.clone()));
            }
            slot.skill.draw(&skill_ctx, plan.is_some(), &mut drawing);
            // HALT stops every robot, requested ones too, whatever its skill says: the
            // firmware brakes at its deceleration limit, well within the rules' time.
            let out = if world.game.referee_halts() {
                SkillOutput::drive([0.0; 3], out.status)
            } else {
                out
            };
            let finite = out.velocity.iter().all(|v| v.is_finite());
            let velocity = if finite {
                crate::guard::within_stop_speed(
                    &world,
                    crate::guard::limit_closing(&world, robot, out.velocity),
                )
            } else {
                [0.0; 3]
            };
            if !finite {
                vocab::warn_limited!(
                    self.non_finite,
                    "robot {}: skill {} gave a non-finite command; sent stop",
                    robot.id,
                    slot.skill.name()
                );
            }
            // In STOP and HALT the ball is nobody's: no kick, and no dribbler that would carry
            // it along as the robot leaves.
            let (kick_speed, dribbler) = if crate::guard::ball_is_off_limits(&world) {
                (0.0, 0.0)
            } else {
                (out.kick_speed, out.dribbler.clamp(0.0, 1.0))
            };
            self.model.record_command(world.time, robot.id, velocity);
            commands.push(RobotCommand {
                id: robot.id as i32,
                velocity: Twist2d {
                    vx: velocity[0],
                    vy: velocity[1],
                    omega: velocity[2],
                },
                kick_speed: kick_speed as f32,
                chip: out.chip,
                dribbler: dribbler as f32,
            });
            let target = slot.command.target();
            if !world.game.is_halted() {
                self.arrivals.observe(
                    world.time,
                    robot.id,
                    robot.pose.position(),
                    target.map(|t| t.position()),
                    game_changed,
                );
            }
            let shown = target.unwrap_or_default();
            robots.push(RobotTelemetry {
                id: robot.id as i32,
                pose: Pose2d {
                    x: robot.pose.x,
                    y: robot.pose.y,
                    theta: robot.pose.theta,
                },
                velocity: Twist2d {
                    vx: robot.velocity.x,
                    vy: robot.velocity.y,
                    omega: robot.angular,
                },
                role: match (slot.role, slot.requested) {
                    (_, true) => "requested".into(),
                    (Some(role), false) => role.into(),
                    (None, false) => "idle".into(),
                },
                skill: slot.skill.shown_name().into(),
                status: slot.status.wire(),
                has_target: target.is_some(),
                target: Pose2d {
                    x: shown.x,
                    y: shown.y,
                    theta: shown.theta,
                },
                num_path: path.len() as i32,
                path_x: path.iter().map(|p| p.x as f32).collect(),
                path_y: path.iter().map(|p| p.y as f32).collect(),
            });
        }
        let team = self.config.color.wire();
        let drawing =
            drawing.into_message(frame.frame_number, world.time, self.config.color.name());
        Ok(FrameOutput {
            drawing,
            commands: TeamCommands {
                frame_number: frame.frame_number,
                team,
                num_commands: commands.len() as i32,
                commands,
            },
            telemetry: Telemetry {
                frame_number: frame.frame_number,
                sim_time: world.time,
                team,
                play: self.play.clone(),
                num_robots: robots.len() as i32,
                robots,
            },
            world,
        })
    }
}
