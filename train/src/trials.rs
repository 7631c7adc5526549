//! Move trials: a skill drives one robot from rest to each of a seeded set of start/target
//! pairs on the simulated field (through the tracker, as a team would), and what each move took
//! is measured on the simulator's truth: the time to reach the target (within 2 cm and 2
//! degrees, and staying 0.5 s), the time-optimal bound for the same move, the final offset,
//! the overshoot, the return (the move reward summed every sample period over the run), and the
//! path's quality (`path_quality`: lateral deviation, heading excursion, first command).

use engine::geometry::{wrap_angle, Pose, Vec2};
use engine::skill::{Command, SkillContext};
use engine::trajectory::time_to_reach;
use learn::presets::{robot_frame_state, MoveReward};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};
use sim::ModelKind;
use skills::{SkillCommand, SkillRegistry};

use crate::field_robot::FieldRobot;
use crate::harness::{Area, RobotHarness};
use crate::path_quality::{PathMeasures, PathSummary, PathTracker};
use crate::TrainError;

#[derive(Debug, Clone)]
pub struct TrialSettings {
    /// The move every trial runs, its target replaced by each trial's (other options, such as
    /// `gains` for pd_move, as given).
    pub command: SkillCommand,
    pub model: ModelKind,
    pub realism: String,
    pub count: usize,
    /// Draws the start/target pairs (the same seed, the same moves for every skill).
    pub seed: u64,
    pub limit_s: f64,
    /// Run every move for the whole `limit_s` (for the return and the settled offset) instead
    /// of ending it once the target is reached.
    pub full_length: bool,
    pub reward: MoveReward,
    pub sample_period_s: f64,
    /// The robot driven (None: the built-in one).
    pub robot: Option<std::sync::Arc<vocab::RobotConfig>>,
    /// With `full_length`: the return sums the rewards of this first part of each move only,
    /// s (None: all of `limit_s`); after it the move goes on until the robot has come to rest
    /// (for the final offset) or `limit_s` is up.
    pub return_s: Option<f64>,
}

impl TrialSettings {
    pub fn new(
        command: SkillCommand,
        model: ModelKind,
        realism: &str,
        count: usize,
        seed: u64,
    ) -> Self {
        TrialSettings {
            command,
            model,
            realism: realism.into(),
            count,
            seed,
            limit_s: 8.0,
            full_length: false,
            reward: MoveReward::default(),
            sample_period_s: 0.04,
            robot: None,
            return_s: None,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MoveResult {
    pub start: (f64, f64, f64),
    pub target: (f64, f64, f64),
    pub distance_m: f64,
    /// `None`: not reached within the limit.
    pub time_s: Option<f64>,
    /// Time-optimal within the robot's firmware limits (`configs/robot.ron`: 3 m/s, 3 m/s^2),
    /// rest to rest.
    pub bound_s: f64,
    pub final_offset_m: f64,
    pub final_angle_rad: f64,
    pub overshoot_m: f64,
    pub return_: f64,
    pub path: PathMeasures,
    /// How long the robot drove this move, s (the limit, or until it was reached when the
    /// trial ends there).
    #[serde(default)]
    pub driven_s: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrialSummary {
    pub skill: String,
    pub moves: Vec<MoveResult>,
    pub failures: usize,
    pub median_time_s: Option<f64>,
    pub p95_time_s: Option<f64>,
    pub median_time_ratio_to_bound: Option<f64>,
    pub p95_time_ratio_to_bound: Option<f64>,
    pub median_offset_m: f64,
    pub mean_offset_m: f64,
    /// Half width of the 95 % confidence interval of the mean offset (normal approximation).
    pub offset_ci95_m: f64,
    pub median_overshoot_m: f64,
    pub mean_return: f64,
    pub path: PathSummary,
}

pub fn median(mut v: Vec<f64>) -> Option<f64> {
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

/// Mean and the half width of its 95 % confidence interval.
pub fn mean_ci95(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (0.0, 0.0);
    }
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (mean, 0.0);
    }
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (var / n).sqrt())
}

/// The area the in-process moves are drawn in: the division B field inside 1 m of its lines.
pub const MOVE_AREA: Area = Area {
    centre: Vec2::new(0.0, 0.0),
    half: (3.5, 2.3),
};

/// `count` start/target pairs anywhere on the field (inside 1 m of the touch lines), seeded.
pub fn move_set(count: usize, seed: u64) -> Vec<(Pose, Pose)> {
    move_set_in(&MOVE_AREA, count, seed)
}

/// `count` start/target pairs inside `area`, seeded.
pub fn move_set_in(area: &Area, count: usize, seed: u64) -> Vec<(Pose, Pose)> {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let (cx, cy) = (area.centre.x, area.centre.y);
    let (hx, hy) = area.half;
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
    let pose = |u: &mut dyn FnMut(f64, f64) -> f64| Pose {
        x: u(cx - hx, cx + hx),
        y: u(cy - hy, cy + hy),
        theta: u(-3.1, 3.1),
    };
    (0..count)
        .map(|_| {
            let start = pose(&mut u);
            let target = pose(&mut u);
            (start, target)
        })
        .collect()
}

pub fn run_trials(
    settings: &TrialSettings,
    registry: &SkillRegistry,
) -> Result<TrialSummary, TrainError> {
    run_trials_with(
        settings,
        settings.command.skill_name(),
        |field, start, target| one_move(field, settings, registry, start, target),
    )
}

/// The held-out moves of `settings` (`move_set`), each on a field of its own, with the robot
/// placed at its start; `drive` runs one move there (`one_move_driven` with a driver of the
/// caller's). `name` names the mover in the summary.
pub fn run_trials_with(
    settings: &TrialSettings,
    name: &str,
    mut drive: impl FnMut(&mut FieldRobot, Pose, Pose) -> Result<Option<MoveResult>, TrainError>,
) -> Result<TrialSummary, TrainError> {
    let mut moves = Vec::with_capacity(settings.count);
    for (k, (start, target)) in move_set(settings.count, settings.seed)
        .into_iter()
        .enumerate()
    {
        let mut field = FieldRobot::with_robot(
            settings.model,
            &settings.realism,
            settings.seed.wrapping_add(k as u64),
            settings.robot.as_deref(),
        )?;
        field.teleport(start)?;
        // The in-process field is never interrupted.
        moves.extend(drive(&mut field, start, target)?);
    }
    Ok(summarise(name, moves))
}

/// What drives the robot through a move: every control frame, the robot-frame command to send
/// (as sent: a move skill's output, which keeps its own limits). A skill, or a learner from
/// outside (the Python package's agents).
pub trait MoveDriver {
    fn command(
        &mut self,
        world: &engine::world::World,
        robot: &engine::tracker::Estimate,
        dt: f64,
    ) -> Result<[f64; 3], TrainError>;
}

/// A move skill as a driver.
struct SkillDriver(Box<dyn engine::skill::Skill<SkillCommand>>);

impl MoveDriver for SkillDriver {
    fn command(
        &mut self,
        world: &engine::world::World,
        robot: &engine::tracker::Estimate,
        dt: f64,
    ) -> Result<[f64; 3], TrainError> {
        Ok(self.0.tick(&SkillContext { world, robot, dt }).velocity)
    }
}

/// One move from rest at `start` (where the robot was placed) to `target`; None when the
/// learning was interrupted during it (see `RobotHarness::interruptions`): not a measurement.
pub fn one_move<H: RobotHarness + ?Sized>(
    field: &mut H,
    settings: &TrialSettings,
    registry: &SkillRegistry,
    start: Pose,
    target: Pose,
) -> Result<Option<MoveResult>, TrainError> {
    let command = settings.command.with_target(target).ok_or_else(|| {
        TrainError::Skill(format!(
            "{} is not a move: trials need a move skill",
            settings.command.skill_name()
        ))
    })?;
    let skill =
        engine::skill::create(registry, &command).map_err(|e| TrainError::Skill(e.to_string()))?;
    one_move_driven(field, settings, &mut SkillDriver(skill), start, target)
}

/// `one_move` with any driver (the target is the driver's to know).
pub fn one_move_driven<H: RobotHarness + ?Sized, D: MoveDriver + ?Sized>(
    field: &mut H,
    settings: &TrialSettings,
    driver: &mut D,
    start: Pose,
    target: Pose,
) -> Result<Option<MoveResult>, TrainError> {
    let dt = field.control_period();
    let every = (settings.sample_period_s / dt).round().max(1.0) as u64;
    let goal = Vec2::new(target.x, target.y);
    let from = Vec2::new(start.x, start.y);
    let direction = (goal - from).try_normalize(1e-9).unwrap_or(Vec2::x());
    let (mut inside_since, mut reached, mut overshoot) = (None::<f64>, None, 0.0f64);
    let mut total = 0.0;
    let mut path = PathTracker::new(start, target);
    let interruptions = field.interruptions();
    let t0 = field.time();
    let mut frame = 0u64;
    // A frame without the robot in it (a missed detection) repeats the last command, as a
    // robot's firmware holds it: a zero would be a stop no skill asked for.
    let mut command = [0.0; 3];
    let mut last = None;
    let return_s = settings.return_s.unwrap_or(f64::INFINITY);
    let mut resting_since = None::<f64>;
    while field.time() - t0 < settings.limit_s {
        let robot = field.observe();
        if field.interruptions() != interruptions {
            return Ok(None);
        }
        if let (Some(robot), Some(world)) = (robot, field.world()) {
            command = driver.command(world, &robot, dt)?;
            path.command(command, robot.velocity, robot.angular, robot.pose.theta);
        }
        field.step(command);
        frame += 1;
        let Some((truth, velocity)) = field.measured() else {
            continue;
        };
        last = Some(truth);
        path.observe(truth);
        let offset = Vec2::new(truth.x, truth.y) - goal;
        overshoot = overshoot.max(offset.dot(&direction));
        let t = field.time() - t0;
        if frame % every == 0 && t <= return_s + 1e-9 {
            let state = robot_frame_state(
                [truth.x, truth.y, truth.theta],
                velocity,
                [target.x, target.y, target.theta],
            );
            total += settings.reward.reward(&state, &command);
        }
        let angle = wrap_angle(truth.theta - target.theta).abs();
        if offset.norm() < 0.02 && angle < 2f64.to_radians() {
            let since = *inside_since.get_or_insert(t);
            if reached.is_none() && t - since >= 0.5 {
                reached = Some(since);
                if !settings.full_length {
                    break;
                }
            }
        } else {
            inside_since = None;
        }
        // Past the return's part (and after the reach is counted), a robot at rest for 0.5 s
        // has settled where it will stay.
        if velocity[0].hypot(velocity[1]) < REST_SPEED && velocity[2].abs() < REST_TURN {
            let since = *resting_since.get_or_insert(t);
            if t > return_s && t - since >= 0.5 {
                break;
            }
        } else {
            resting_since = None;
        }
    }
    let Some(truth) = field.measured().map(|(p, _)| p).or(last) else {
        return Err(TrainError::Sampling(
            "the robot was not seen during a whole move".into(),
        ));
    };
    let l = &field.spec().limits;
    Ok(Some(MoveResult {
        start: (start.x, start.y, start.theta),
        target: (target.x, target.y, target.theta),
        distance_m: (goal - from).norm(),
        time_s: reached,
        bound_s: time_to_reach(from, Vec2::zeros(), goal, l.max_speed, l.max_acceleration),
        final_offset_m: (Vec2::new(truth.x, truth.y) - goal).norm(),
        final_angle_rad: wrap_angle(truth.theta - target.theta).abs(),
        overshoot_m: overshoot.max(0.0),
        return_: total,
        path: path.measures(),
        driven_s: field.time() - t0,
    }))
}

/// Below these speeds (m/s, rad/s) the robot counts as at rest.
const REST_SPEED: f64 = 0.001;
const REST_TURN: f64 = 0.005;

impl TrialSummary {
    /// The robot time the moves took, s (each move's time to its target, or its whole length).
    pub fn robot_seconds(&self) -> f64 {
        self.moves.iter().map(|m| m.driven_s).sum()
    }
}

pub fn summarise(skill: &str, moves: Vec<MoveResult>) -> TrialSummary {
    let times: Vec<f64> = moves.iter().filter_map(|m| m.time_s).collect();
    let ratios: Vec<f64> = moves
        .iter()
        .filter_map(|m| m.time_s.map(|t| t / m.bound_s.max(1e-6)))
        .collect();
    let offsets: Vec<f64> = moves.iter().map(|m| m.final_offset_m).collect();
    let (mean_offset, ci) = mean_ci95(&offsets);
    TrialSummary {
        skill: skill.to_string(),
        failures: moves.len() - times.len(),
        median_time_s: median(times.clone()),
        p95_time_s: percentile(times, 0.95),
        median_time_ratio_to_bound: median(ratios.clone()),
        p95_time_ratio_to_bound: percentile(ratios, 0.95),
        median_offset_m: median(offsets).unwrap_or(0.0),
        mean_offset_m: mean_offset,
        offset_ci95_m: ci,
        median_overshoot_m: median(moves.iter().map(|m| m.overshoot_m).collect()).unwrap_or(0.0),
        mean_return: moves.iter().map(|m| m.return_).sum::<f64>() / moves.len().max(1) as f64,
        path: PathSummary::of(moves.iter().map(|m| &m.path)),
        moves,
    }
}
