//! The control loop of one team, one vision frame at a time: vision -> tracker -> (plays and
//! roles, to come) -> skills -> commands and telemetry. A `SKILL_REQUEST` drives one robot with
//! a named skill until it is released; robots without one run the idle skill.

use std::collections::BTreeMap;

use msgs::stp::{
    Pose2d, RefereeState, RobotCommand, RobotTelemetry, SkillRequest, TeamCommands, Telemetry,
    Twist2d, VisionFrame,
};
use serde::{Deserialize, Serialize};
use tracing::warn;

use crate::geometry::Pose;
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
}

impl TeamConfig {
    pub fn new(color: TeamColor) -> TeamConfig {
        TeamConfig {
            color,
            control_period_s: 0.01,
            tracker: TrackerConfig::default(),
            idle_skill: "halt".into(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TeamError {
    #[error("SKILL_REQUEST {request_id}: {detail}")]
    Request { request_id: i64, detail: String },
    #[error(transparent)]
    Skill(#[from] SkillError),
}

/// What one robot runs.
struct Slot {
    skill_name: String,
    skill: Box<dyn Skill>,
    requested: bool,
    status: SkillStatus,
    target: Option<Pose>,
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
    slots: BTreeMap<u32, Slot>,
}

fn status_code(status: &SkillStatus) -> i8 {
    match status {
        SkillStatus::Running => 1,
        SkillStatus::Succeeded => 2,
        SkillStatus::Failed(_) => 3,
    }
}

impl Team {
    /// A team; fails when the idle skill is not in the registry.
    pub fn new(config: TeamConfig, registry: SkillRegistry) -> Result<Team, TeamError> {
        registry.create(&config.idle_skill, &ron::Value::Unit)?;
        Ok(Team {
            model: WorldModel::new(config.color, config.tracker),
            config,
            registry,
            slots: BTreeMap::new(),
        })
    }

    pub fn color(&self) -> TeamColor {
        self.config.color
    }

    pub fn on_referee(&mut self, referee: &RefereeState) {
        self.model.on_referee(referee);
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
            if self.slots.get(&id).is_some_and(|s| s.requested) {
                let idle = self.idle_slot()?;
                self.slots.insert(id, idle);
            }
            return Ok(true);
        }
        let params: ron::Value = if request.parameters.trim().is_empty() {
            ron::Value::Unit
        } else {
            ron::from_str(&request.parameters).map_err(|e| fail(format!("parameters: {e}")))?
        };
        let target = params
            .clone()
            .into_rust::<MoveParams>()
            .ok()
            .map(|m| m.target);
        let existing = self.slots.get_mut(&id);
        match existing {
            // The same skill keeps running with new parameters (a new target, say).
            Some(slot) if slot.skill_name == request.skill => {
                slot.skill
                    .set_params(&params)
                    .map_err(|e| fail(e.to_string()))?;
                slot.requested = true;
                slot.target = target;
            }
            _ => {
                let skill = self
                    .registry
                    .create(&request.skill, &params)
                    .map_err(|e| fail(e.to_string()))?;
                self.slots.insert(
                    id,
                    Slot {
                        skill_name: request.skill.clone(),
                        skill,
                        requested: true,
                        status: SkillStatus::Running,
                        target,
                    },
                );
            }
        }
        Ok(true)
    }

    fn idle_slot(&self) -> Result<Slot, TeamError> {
        Ok(Slot {
            skill_name: self.config.idle_skill.clone(),
            skill: self
                .registry
                .create(&self.config.idle_skill, &ron::Value::Unit)?,
            requested: false,
            status: SkillStatus::Running,
            target: None,
        })
    }

    /// Runs one frame: every robot of ours the tracker knows gets its skill ticked.
    pub fn on_vision(&mut self, frame: &VisionFrame) -> FrameOutput {
        let world = self.model.on_vision(frame);
        let mut commands = Vec::with_capacity(world.ours.len());
        let mut robots = Vec::with_capacity(world.ours.len());
        for robot in &world.ours {
            if !self.slots.contains_key(&robot.id) {
                match self.idle_slot() {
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
            let target = slot.target.unwrap_or_default();
            robots.push(RobotTelemetry {
                id: robot.id as i32,
                role: if slot.requested {
                    "requested".into()
                } else {
                    "idle".into()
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
                play: String::new(),
                num_robots: robots.len() as i32,
                robots,
            },
            world,
        }
    }
}
