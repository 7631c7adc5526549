//! Move trials: one skill drives one robot from rest to a series of seeded random targets on the
//! simulated field (through the tracker, as a team would), and what each move took is measured:
//! time to reach the target (within 2 cm and 2 degrees, and staying 0.5 s), the time-optimal
//! bound for the same move, the final offset, the overshoot. Used by `scripts/tune_pd.lua`, and
//! the base of the move comparisons.

use engine::geometry::{wrap_angle, Pose, Vec2};
use engine::skill::{MoveParams, SkillContext};
use engine::tracker::TrackerConfig;
use engine::trajectory::time_to_reach;
use engine::world::{TeamColor, WorldModel};
use msgs::stp::{RobotCommand, RobotTeleport, SimControl, TeamCommands, Twist2d};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::Serialize;
use sim::{ModelKind, Simulator, Team};

use crate::ai::registry;

#[derive(Debug, Clone)]
pub struct TrialSettings {
    pub skill: String,
    pub model: ModelKind,
    pub realism: String,
    pub count: usize,
    pub seed: u64,
    pub limit_s: f64,
    /// Extra skill parameters merged beside `target` (e.g. `gains` for pd_move).
    pub extra: Vec<(String, ron::Value)>,
}

#[derive(Debug, Clone, Serialize)]
pub struct MoveResult {
    pub distance_m: f64,
    /// `None`: not reached within the limit.
    pub time_s: Option<f64>,
    /// Time-optimal 3 m/s, 3 m/s^2 (the robot's firmware limits), rest to rest.
    pub bound_s: f64,
    pub final_offset_m: f64,
    pub final_angle_rad: f64,
    pub overshoot_m: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct TrialSummary {
    pub skill: String,
    pub moves: Vec<MoveResult>,
    pub failures: usize,
    pub median_time_s: Option<f64>,
    pub p95_time_s: Option<f64>,
    pub median_time_ratio_to_bound: Option<f64>,
    pub median_offset_m: f64,
    pub median_overshoot_m: f64,
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

fn percentile(mut v: Vec<f64>, p: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let i = ((v.len() as f64 - 1.0) * p).round() as usize;
    Some(v[i.min(v.len() - 1)])
}

/// The skill parameters for a target: `target` plus the extra entries.
fn params(target: Pose, extra: &[(String, ron::Value)]) -> Result<ron::Value, String> {
    let base = MoveParams {
        target,
        max_speed: None,
    }
    .to_value();
    let ron::Value::Map(mut map) = base else {
        return Err("move parameters are not a map".into());
    };
    for (k, v) in extra {
        map.insert(ron::Value::String(k.clone()), v.clone());
    }
    Ok(ron::Value::Map(map))
}

pub fn run_trials(settings: &TrialSettings) -> Result<TrialSummary, String> {
    let registry = registry();
    let mut rng = Pcg64Mcg::seed_from_u64(settings.seed);
    let mut moves = Vec::with_capacity(settings.count);
    for _ in 0..settings.count {
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
        let start = Pose {
            x: u(-3.5, 3.5),
            y: u(-2.3, 2.3),
            theta: u(-3.1, 3.1),
        };
        let target = Pose {
            x: u(-3.5, 3.5),
            y: u(-2.3, 2.3),
            theta: u(-3.1, 3.1),
        };
        let mut config = sim::SimConfig::builtin().map_err(|e| e.to_string())?;
        config.model = settings.model;
        config.robots.yellow = 1;
        config.robots.blue = 0;
        config.referee.enabled = false;
        config.realism = config
            .realism_source
            .load(&settings.realism)
            .map_err(|e| e.to_string())?;
        config.seed = settings.seed;
        let mut sim = Simulator::new(config);
        let teleport = SimControl {
            num_teleports: 1,
            teleports: vec![RobotTeleport {
                team: 0,
                id: 0,
                present: true,
                pose: msgs::stp::Pose2d {
                    x: start.x,
                    y: start.y,
                    theta: start.theta,
                },
                velocity: Twist2d::default(),
            }],
            ..SimControl::default()
        };
        sim.apply_control(&teleport).map_err(|e| e.to_string())?;
        let mut skill = registry
            .create(&settings.skill, &params(target, &settings.extra)?)
            .map_err(|e| e.to_string())?;
        let mut world_model = WorldModel::new(
            TeamColor::Yellow,
            TrackerConfig::default(),
            sim.config().field.clone(),
        );
        let dt = sim.config().control_period_s;
        let goal = Vec2::new(target.x, target.y);
        let direction = (goal - Vec2::new(start.x, start.y)).normalize();
        let (mut inside_since, mut reached, mut overshoot) = (None::<f64>, None, 0.0f64);
        while sim.time() < settings.limit_s {
            let frame = sim.vision_frame();
            let world = world_model.on_vision(&frame);
            if let Some(robot) = world.our_robot(0).copied() {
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
                        ..RobotCommand::default()
                    }],
                };
                sim.receive_commands(Team::Yellow, &commands);
                world_model.record_command(world.time, 0, out.velocity);
            }
            sim.advance();
            let truth = &sim.world.robots[0];
            let offset = truth.position - goal;
            overshoot = overshoot.max(offset.dot(&direction));
            let angle = wrap_angle(truth.heading - target.theta).abs();
            if offset.norm() < 0.02 && angle < 2f64.to_radians() {
                let since = *inside_since.get_or_insert(sim.time());
                if sim.time() - since >= 0.5 {
                    reached = Some(since);
                    break;
                }
            } else {
                inside_since = None;
            }
        }
        let truth = &sim.world.robots[0];
        moves.push(MoveResult {
            distance_m: (goal - Vec2::new(start.x, start.y)).norm(),
            time_s: reached,
            bound_s: time_to_reach(Vec2::new(start.x, start.y), Vec2::zeros(), goal, 3.0, 3.0),
            final_offset_m: (truth.position - goal).norm(),
            final_angle_rad: wrap_angle(truth.heading - target.theta).abs(),
            overshoot_m: overshoot.max(0.0),
        });
    }
    let times: Vec<f64> = moves.iter().filter_map(|m| m.time_s).collect();
    let ratios: Vec<f64> = moves
        .iter()
        .filter_map(|m| m.time_s.map(|t| t / m.bound_s.max(1e-6)))
        .collect();
    Ok(TrialSummary {
        skill: settings.skill.clone(),
        failures: moves.len() - times.len(),
        median_time_s: median(times.clone()),
        p95_time_s: percentile(times, 0.95),
        median_time_ratio_to_bound: median(ratios),
        median_offset_m: median(moves.iter().map(|m| m.final_offset_m).collect()).unwrap_or(0.0),
        median_overshoot_m: median(moves.iter().map(|m| m.overshoot_m).collect()).unwrap_or(0.0),
        moves,
    })
}
