//! The control loop of one team, one vision frame at a time: vision -> tracker -> role
//! assignment -> roles -> skills -> commands and telemetry. The play (set by the Lua host, or
//! directly) is a list of roles in priority order. A `SKILL_REQUEST` drives one robot with a
//! named skill until it is released; robots without a role or request run the idle skill.

use std::collections::BTreeMap;

use msgs::stp::{
    Pose2d, RefereeState, RobotCommand, RobotTelemetry, SkillRequest, TeamCommands, Telemetry,
    Twist2d, VisionFrame,
};
use serde::{Deserialize, Serialize};
use tracing::warn;

use crate::arrivals::{ArrivalSummary, Arrivals};
use crate::assign::{assign, AssignConfig, RoleSlot};
use crate::geometry::Pose;
use crate::playbook::{Playbook, RoleList};
use crate::role::{Role, RoleContext, RoleError, RoleRegistry};
use crate::skill::{MoveParams, Skill, SkillContext, SkillError, SkillRegistry, SkillStatus};
use crate::tracker::TrackerConfig;
use crate::world::{TeamColor, World, WorldModel};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TeamConfig {
    pub color: TeamColor,
    pub control_period_s: f64,
    pub tracker: TrackerConfig,
    /// What a robot with nothing else to do runs.
    pub idle_skill: String,
    /// The move skill every role moves with.
    pub move_skill: String,
    pub field: crate::world::FieldConfig,
    /// Strings the plays read as `world.vars` (e.g. `mode = "train"` for the training play).
    #[serde(default)]
    pub vars: BTreeMap<String, String>,
}

impl TeamConfig {
    pub fn new(color: TeamColor) -> TeamConfig {
        TeamConfig {
            color,
            control_period_s: 0.01,
            tracker: TrackerConfig::default(),
            idle_skill: "halt".into(),
            move_skill: "pd_move".into(),
            field: crate::world::FieldConfig::division_b(),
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

/// What one robot runs.
struct Slot {
    skill_name: String,
    skill: Box<dyn Skill>,
    params: ron::Value,
    requested: bool,
    status: SkillStatus,
    target: Option<Pose>,
    role: Option<String>,
}

impl Slot {
    fn new(registry: &SkillRegistry, name: &str, params: ron::Value) -> Result<Slot, SkillError> {
        let skill = registry.create(name, &params)?;
        Ok(Slot {
            skill_name: name.to_string(),
            skill,
            target: target_of(&params),
            params,
            requested: false,
            status: SkillStatus::Running,
            role: None,
        })
    }

    /// Runs `name` with `params`: the running skill takes the new parameters when it is the
    /// same one, otherwise a new one starts.
    fn ensure(
        &mut self,
        registry: &SkillRegistry,
        name: &str,
        params: ron::Value,
    ) -> Result<(), SkillError> {
        if self.skill_name == name {
            if self.params != params {
                self.skill.set_params(&params)?;
                self.target = target_of(&params);
                self.params = params;
            }
            return Ok(());
        }
        let fresh = Slot::new(registry, name, params)?;
        *self = Slot {
            requested: self.requested,
            role: self.role.take(),
            ..fresh
        };
        Ok(())
    }
}

fn target_of(params: &ron::Value) -> Option<Pose> {
    params
        .clone()
        .into_rust::<MoveParams>()
        .ok()
        .map(|m| m.target)
}

/// A role of the current play.
struct ActiveRole {
    name: String,
    params: ron::Value,
    role: Box<dyn Role>,
}

/// One frame's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameOutput {
    pub commands: TeamCommands,
    pub telemetry: Telemetry,
    pub world: World,
}

pub struct Team {
    config: TeamConfig,
    model: WorldModel,
    registry: SkillRegistry,
    role_registry: RoleRegistry,
    slots: BTreeMap<u32, Slot>,
    roles: Vec<ActiveRole>,
    /// Last frame's holder of each role.
    holders: Vec<Option<u32>>,
    play: String,
    playbook: Option<Playbook>,
    /// The roles last taken from the playbook, and its last error (logged once).
    applied: Option<(String, RoleList)>,
    last_play_error: Option<String>,
    arrivals: Arrivals,
}

/// `referee_state.command` HALT: robots stand still, nothing to time.
const HALT_COMMAND: i8 = 0;

fn status_code(status: &SkillStatus) -> i8 {
    match status {
        SkillStatus::Running => 1,
        SkillStatus::Succeeded => 2,
        SkillStatus::Failed(_) => 3,
    }
}

impl Team {
    /// A team; fails when the idle skill is not in the registry.
    pub fn new(
        config: TeamConfig,
        registry: SkillRegistry,
        role_registry: RoleRegistry,
    ) -> Result<Team, TeamError> {
        registry.create(&config.idle_skill, &ron::Value::Unit)?;
        Ok(Team {
            model: WorldModel::new(config.color, config.tracker, config.field.clone()),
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
        })
    }

    /// Lets the Lua playbook choose the play every frame.
    pub fn set_playbook(&mut self, mut playbook: Playbook) {
        playbook.set_vars(self.config.vars.clone());
        self.playbook = Some(playbook);
        self.applied = None;
    }

    pub fn playbook_mut(&mut self) -> Option<&mut Playbook> {
        self.playbook.as_mut()
    }

    /// Asks the playbook for this frame's roles; on any error the last good play goes on.
    fn run_playbook(&mut self, world: &World) {
        let Some(book) = self.playbook.as_mut() else {
            return;
        };
        let chosen = book.select(world);
        match chosen {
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

    /// The learning samples the roles have collected since the last call.
    pub fn take_samples(&mut self) -> Vec<msgs::stp::LearningSamples> {
        self.roles
            .iter_mut()
            .filter_map(|r| r.role.take_samples())
            .collect()
    }

    /// Times from a new move target to being there, over the team's life so far.
    pub fn arrivals(&self) -> ArrivalSummary {
        self.arrivals.summary()
    }

    pub fn color(&self) -> TeamColor {
        self.config.color
    }

    pub fn on_referee(&mut self, referee: &RefereeState) {
        self.model.on_referee(referee);
    }

    /// Sets the play: its name and its roles in priority order, each a registered role with
    /// parameters. A role at the same place with the same name keeps running with the new
    /// parameters. All or nothing: an unknown role or bad parameters keep the old play.
    pub fn set_roles(
        &mut self,
        play: &str,
        roles: &[(String, ron::Value)],
    ) -> Result<(), TeamError> {
        // Check everything first, so a failure changes nothing.
        for (i, (name, params)) in roles.iter().enumerate() {
            match self.roles.get(i) {
                Some(active) if &active.name == name => {
                    if &active.params != params {
                        // A fresh instance takes the parameters or says why not.
                        self.role_registry.create(name, params)?;
                    }
                }
                _ => {
                    self.role_registry.create(name, params)?;
                }
            }
        }
        let mut old: Vec<Option<ActiveRole>> = std::mem::take(&mut self.roles)
            .into_iter()
            .map(Some)
            .collect();
        for (i, (name, params)) in roles.iter().enumerate() {
            let reused = old
                .get_mut(i)
                .and_then(|slot| slot.take_if(|r| &r.name == name));
            let active = match reused {
                Some(mut active) => {
                    if &active.params != params {
                        active.role.set_params(params)?;
                        active.params = params.clone();
                    }
                    active
                }
                None => ActiveRole {
                    name: name.clone(),
                    params: params.clone(),
                    role: self.role_registry.create(name, params)?,
                },
            };
            self.roles.push(active);
        }
        self.holders.resize(self.roles.len(), None);
        self.play = play.to_string();
        Ok(())
    }

    /// Takes a skill request for one of our robots (requests for the other team are ignored).
    pub fn on_skill_request(&mut self, request: &SkillRequest) -> Result<bool, TeamError> {
        if request.team != self.config.color.wire() {
            return Ok(false);
        }
        let fail = |detail: String| TeamError::Request {
            request_id: request.request_id,
            detail,
        };
        if request.robot_id < 0 {
            return Err(fail(format!("robot id {} is negative", request.robot_id)));
        }
        let id = request.robot_id as u32;
        if request.release {
            if let Some(slot) = self.slots.get_mut(&id) {
                slot.requested = false;
            }
            return Ok(true);
        }
        let params: ron::Value = if request.parameters.trim().is_empty() {
            ron::Value::Unit
        } else {
            ron::from_str(&request.parameters).map_err(|e| fail(format!("parameters: {e}")))?
        };
        match self.slots.get_mut(&id) {
            Some(slot) => slot
                .ensure(&self.registry, &request.skill, params)
                .map_err(|e| fail(e.to_string()))?,
            None => {
                let slot = Slot::new(&self.registry, &request.skill, params)
                    .map_err(|e| fail(e.to_string()))?;
                self.slots.insert(id, slot);
            }
        }
        if let Some(slot) = self.slots.get_mut(&id) {
            slot.requested = true;
            slot.role = None;
        }
        Ok(true)
    }

    /// Robots to roles for this frame (robots driven by a request take no role).
    fn assign_roles(&mut self, world: &World) -> BTreeMap<u32, usize> {
        let available: Vec<_> = world
            .ours
            .iter()
            .filter(|r| !self.slots.get(&r.id).is_some_and(|s| s.requested))
            .copied()
            .collect();
        let wanted: Vec<RoleSlot> = self
            .roles
            .iter()
            .map(|r| RoleSlot {
                name: r.name.clone(),
                position: r.role.position(world),
                goalie: r.role.is_goalie(),
            })
            .collect();
        let holders = assign(
            &available,
            &wanted,
            Some(world.game.our_goalie),
            &self.holders,
            &AssignConfig::default(),
        );
        let by_robot = holders
            .iter()
            .enumerate()
            .filter_map(|(r, h)| h.map(|id| (id, r)))
            .collect();
        self.holders = holders;
        by_robot
    }

    /// Runs one frame: every robot of ours the tracker knows gets its skill ticked.
    pub fn on_vision(&mut self, frame: &VisionFrame) -> FrameOutput {
        let world = self.model.on_vision(frame);
        self.run_playbook(&world);
        let role_of = self.assign_roles(&world);
        let mut commands = Vec::with_capacity(world.ours.len());
        let mut robots = Vec::with_capacity(world.ours.len());
        for robot in &world.ours {
            if !self.slots.contains_key(&robot.id) {
                match Slot::new(&self.registry, &self.config.idle_skill, ron::Value::Unit) {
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
                let (name, params, role) = match role_of.get(&robot.id) {
                    Some(&r) => {
                        let active = &mut self.roles[r];
                        let decision = active.role.decide(&RoleContext {
                            world: &world,
                            robot,
                            move_skill: &self.config.move_skill,
                        });
                        (decision.skill, decision.params, Some(active.name.clone()))
                    }
                    None => (self.config.idle_skill.clone(), ron::Value::Unit, None),
                };
                if let Err(e) = slot.ensure(&self.registry, &name, params) {
                    warn!("robot {}: {e}; it idles", robot.id);
                    let _ = slot.ensure(&self.registry, &self.config.idle_skill, ron::Value::Unit);
                }
                slot.role = role;
            }
            let out = slot.skill.tick(&SkillContext {
                world: &world,
                robot,
                dt: self.config.control_period_s,
            });
            slot.status = out.status.clone();
            let finite = out.velocity.iter().all(|v| v.is_finite());
            let velocity = if finite { out.velocity } else { [0.0; 3] };
            if !finite {
                warn!(
                    "robot {}: skill {} gave a non-finite command; sent stop",
                    robot.id, slot.skill_name
                );
            }
            self.model.record_command(world.time, robot.id, velocity);
            commands.push(RobotCommand {
                id: robot.id as i32,
                velocity: Twist2d {
                    vx: velocity[0],
                    vy: velocity[1],
                    omega: velocity[2],
                },
                kick_speed: out.kick_speed as f32,
                chip: out.chip,
                dribbler: out.dribbler.clamp(0.0, 1.0) as f32,
            });
            if world.game.command != HALT_COMMAND {
                self.arrivals.observe(
                    world.time,
                    robot.id,
                    robot.pose.position(),
                    slot.target.map(|t| t.position()),
                );
            }
            let target = slot.target.unwrap_or_default();
            robots.push(RobotTelemetry {
                id: robot.id as i32,
                role: match (&slot.role, slot.requested) {
                    (_, true) => "requested".into(),
                    (Some(role), false) => role.clone(),
                    (None, false) => "idle".into(),
                },
                skill: slot.skill_name.clone(),
                status: status_code(&slot.status),
                has_target: slot.target.is_some(),
                target: Pose2d {
                    x: target.x,
                    y: target.y,
                    theta: target.theta,
                },
            });
        }
        let team = self.config.color.wire();
        FrameOutput {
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
        }
    }
}
