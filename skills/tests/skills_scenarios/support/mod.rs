//! The simulated field for skill tests: one skill drives yellow 0 through the tracker, its
//! commands go to the simulator as team commands.
#![allow(dead_code)]

use engine::geometry::Pose;
use engine::skill::{Command, SkillContext, SkillStatus};
use engine::tracker::TrackerConfig;
use engine::world::{TeamColor, WorldModel};
use msgs::stp::{RobotCommand, TeamCommands, Twist2d};
use sim::{ModelKind, SimConfig, Simulator};

/// A simulator with yellow 0 at `start`, the referee off.
pub fn field(model: ModelKind, realism: &str, start: Pose) -> Simulator {
    let mut config = SimConfig::builtin().expect("config");
    config.model = model;
    config.robots.yellow = 1;
    config.robots.blue = 0;
    config.referee.enabled = false;
    config.realism = config.realism_source.load(realism).expect("profile");
    let mut sim = Simulator::new(config);
    sim.teleport(TeamColor::Yellow, 0, start).expect("teleport");
    sim
}

/// Runs the named skill with its RON parameters (as a `SKILL_REQUEST` gives them) on yellow 0
/// for at most `seconds`; after every control period `after(sim, status)` may end the run by
/// returning true.
pub fn drive(
    sim: &mut Simulator,
    skill: &str,
    params: &str,
    seconds: f64,
    after: impl FnMut(&Simulator, &SkillStatus) -> bool,
) {
    let command = skills::SkillCommand::parse(skill, params).expect("command");
    drive_command(sim, &command, seconds, after);
}

/// Runs `command` on yellow 0, as `drive`.
pub fn drive_command(
    sim: &mut Simulator,
    command: &skills::SkillCommand,
    seconds: f64,
    mut after: impl FnMut(&Simulator, &SkillStatus) -> bool,
) {
    let registry = skills::registry();
    let mut skill = engine::skill::create(&registry, command).expect("skill");
    let mut world_model = WorldModel::new(
        TeamColor::Yellow,
        TrackerConfig::default(),
        sim.config().field.clone(),
        sim.config().robot.clone(),
    );
    let dt = sim.config().control_period_s;
    let end = sim.time() + seconds;
    while sim.time() < end {
        let frame = sim.vision_frame();
        let world = world_model.on_vision(&frame).expect("a good frame");
        let Some(robot) = world.our_robot(0).copied() else {
            sim.advance();
            continue;
        };
        let out = skill.tick(&SkillContext {
            world: &world,
            robot: &robot,
            dt,
        });
        let commands = TeamCommands {
            frame_number: frame.frame_number,
            team: 0,
            num_commands: 1,
            commands: vec![RobotCommand {
                id: 0,
                velocity: Twist2d {
                    vx: out.velocity[0],
                    vy: out.velocity[1],
                    omega: out.velocity[2],
                },
                kick_speed: out.kick_speed as f32,
                chip: out.chip,
                dribbler: out.dribbler as f32,
            }],
        };
        sim.receive_commands(TeamColor::Yellow, &commands);
        world_model.record_command(world.time, 0, out.velocity);
        sim.advance();
        if after(sim, &out.status) {
            return;
        }
    }
}
