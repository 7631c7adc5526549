//! Training on an external field over LCM: `stp sim` in another process, another simulator
//! behind a bridge, or a real field behind the SSL bridge. The trainer is a team on that field
//! (`team`: behind the engine's team node, so lockstep, lost frames and referee waits are
//! handled as for any team); each robot is driven by a worker thread of its own (`robot`)
//! running the same sampler and move trials as the in-process field. Robots keep to a
//! safety rectangle (`guard`), split into one lane per robot so that they do not meet.
//!
//! Repeatable where the field allows: when it takes `SIM_CONTROL` resets, every job (a batch
//! of samples, an evaluation) starts from the field reset with a seed of its own, so a run
//! resumed from a checkpoint repeats an uninterrupted one on a field in lockstep.

pub mod guard;
pub mod robot;
pub mod team;

use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use engine::geometry::Vec2;
use engine::node::TeamNode;
use engine::world::TeamColor;
use lcm_rs::{HandleOutcome, Lcm};
use learn::{MultiGpPolicy, Samples};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

use engine::skill::Command as _;

use crate::arena::{Arena, Explore, Explorer, Stage};
use crate::evaluation::trial_setup;
use crate::harness::{Area, RobotHarness};
use crate::sampler::{collect, SampleStats};
use crate::trials::{move_set_in, one_move, summarise, TrialSummary};
use crate::{TrainConfig, TrainError};
use robot::{ExternalRobot, TELEPORT_REFUSED, TELEPORT_UNKNOWN};
use team::{worker_link, FieldCounts, Join, TrainerTeam};

/// How an external field is reached and kept to.
#[derive(Debug, Clone)]
pub struct ExternalSettings {
    pub url: String,
    pub team: TeamColor,
    pub robots: Vec<u32>,
    /// Where the robots may drive; leaving it stops a robot and ends its episode.
    pub safety: Area,
    pub field: vocab::FieldConfig,
    pub robot: vocab::RobotConfig,
    pub control_period_s: f64,
    /// No frame for this long is a gap: every robot's episode ends.
    pub gap_after: Duration,
    /// How long to wait for the field's first frame.
    pub connect_timeout: Duration,
    /// Whether to try teleports and resets at all (a real field takes neither).
    pub use_sim_control: bool,
}

impl ExternalSettings {
    /// Checks what a user gives: robots, the rectangle, the times.
    pub fn check(&self) -> Result<(), String> {
        if self.robots.is_empty() {
            return Err("no robots to train with".into());
        }
        let mut ids = self.robots.clone();
        ids.sort_unstable();
        ids.dedup();
        if ids.len() != self.robots.len() {
            return Err(format!("robot ids given twice: {:?}", self.robots));
        }
        let (hx, hy) = self.safety.half;
        if !(hx.is_finite() && hy.is_finite() && hx > 0.5 && hy > 0.5) {
            return Err(format!(
                "the safety rectangle must be at least 1 m on each side, not {} x {} m",
                2.0 * hx,
                2.0 * hy
            ));
        }
        if !(self.control_period_s > 0.0 && self.control_period_s <= 0.1) {
            return Err(format!(
                "control period {} s is outside (0, 0.1]",
                self.control_period_s
            ));
        }
        Ok(())
    }

    /// Robot `k`'s lane: the safety rectangle cut along its longer side into one lane per
    /// robot.
    pub fn lane(&self, k: usize) -> Area {
        let n = self.robots.len().max(1) as f64;
        let Area { centre, half } = self.safety;
        if half.0 >= half.1 {
            let w = half.0 / n;
            Area {
                centre: Vec2::new(centre.x - half.0 + w * (2 * k + 1) as f64, centre.y),
                half: (w, half.1),
            }
        } else {
            let w = half.1 / n;
            Area {
                centre: Vec2::new(centre.x, centre.y - half.1 + w * (2 * k + 1) as f64),
                half: (half.0, w),
            }
        }
    }
}

/// The field thread's loop: dispatch, answer frames, notice silence.
fn pump_loop(lcm: &Lcm, node: &mut TeamNode<TrainerTeam>, stop: &AtomicBool) -> Result<(), String> {
    while !stop.load(Ordering::Relaxed) {
        let handled = lcm
            .handle_timeout(Duration::from_millis(20))
            .map_err(|e| e.to_string())?;
        if handled == HandleOutcome::Handled {
            for _ in 0..1000 {
                if lcm
                    .handle_timeout(Duration::ZERO)
                    .map_err(|e| e.to_string())?
                    != HandleOutcome::Handled
                {
                    break;
                }
            }
        }
        node.pump().map_err(|e| e.to_string())?;
        node.team_mut().on_silence();
    }
    Ok(())
}

pub struct ExternalField {
    settings: ExternalSettings,
    joining: Mutex<Sender<Join>>,
    counts: Arc<FieldCounts>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<Result<(), String>>>,
    teleports: Arc<AtomicU8>,
    resets: Arc<AtomicU8>,
    /// The config's seed, and the stage, iteration and job count the next reset seed is made
    /// from.
    seed: u64,
    stage: (Stage, u32),
    job: u32,
    robot_seconds: f64,
}

impl ExternalField {
    /// Joins the field at `settings.url` as `settings.team` and waits for its first frame.
    pub fn connect(settings: ExternalSettings, seed: u64) -> Result<ExternalField, TrainError> {
        settings.check().map_err(|detail| TrainError::Config {
            path: "external field".into(),
            detail,
        })?;
        let lcm = Lcm::new(&settings.url)
            .map_err(|e| TrainError::Sim(format!("{}: {e}", settings.url)))?;
        let (joining, joined) = std::sync::mpsc::channel();
        let counts = Arc::new(FieldCounts::default());
        let initial = if settings.use_sim_control {
            TELEPORT_UNKNOWN
        } else {
            TELEPORT_REFUSED
        };
        let teleports = Arc::new(AtomicU8::new(initial));
        let resets = Arc::new(AtomicU8::new(initial));
        let team = TrainerTeam::new(
            settings.team,
            settings.field.clone(),
            settings.robot.clone(),
            &settings.robots,
            settings.safety,
            lcm.clone(),
            joined,
            counts.clone(),
            settings.gap_after,
            resets.clone(),
        );
        let mut node =
            TeamNode::new(team, lcm.clone()).map_err(|e| TrainError::Sim(e.to_string()))?;
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let stop = stop.clone();
            std::thread::Builder::new()
                .name("train-field".into())
                .spawn(move || pump_loop(&lcm, &mut node, &stop))
                .map_err(|e| TrainError::Sim(e.to_string()))?
        };
        let field = ExternalField {
            settings,
            joining: Mutex::new(joining),
            counts,
            stop,
            thread: Some(thread),
            teleports,
            resets,
            seed,
            stage: (Stage::References, 0),
            job: 0,
            robot_seconds: 0.0,
        };
        let started = Instant::now();
        while field.counts.frames.load(Ordering::Relaxed) == 0 {
            if started.elapsed() > field.settings.connect_timeout {
                return Err(TrainError::Sim(format!(
                    "no VISION frame from {} in {:.0} s (is the field running, on this URL?)",
                    field.settings.url,
                    field.settings.connect_timeout.as_secs_f64()
                )));
            }
            field.check_thread()?;
            std::thread::sleep(Duration::from_millis(10));
        }
        Ok(field)
    }

    pub fn counts(&self) -> &FieldCounts {
        &self.counts
    }

    pub fn settings(&self) -> &ExternalSettings {
        &self.settings
    }

    fn check_thread(&self) -> Result<(), TrainError> {
        if self.thread.as_ref().is_some_and(|t| t.is_finished()) {
            return Err(TrainError::Sim("the field connection ended".into()));
        }
        Ok(())
    }

    fn send(&self, join: Join) -> Result<(), TrainError> {
        self.joining
            .lock()
            .map_err(|_| TrainError::Sim("the field thread failed".into()))?
            .send(join)
            .map_err(|_| TrainError::Sim("the field connection ended".into()))
    }

    /// Runs `job` on every robot at once, each on a worker thread with its lane; the results
    /// in robot order.
    pub fn run_on_robots<T: Send>(
        &mut self,
        label: &'static str,
        job: impl Fn(&mut ExternalRobot, usize) -> Result<T, TrainError> + Sync,
    ) -> Result<Vec<T>, TrainError> {
        self.check_thread()?;
        let reset = (self.resets.load(Ordering::Relaxed) != TELEPORT_REFUSED).then(|| {
            let (stage, iteration) = self.stage;
            let seed = self.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15).wrapping_add(
                ((stage as u64) << 40) ^ ((iteration as u64) << 20) ^ self.job as u64,
            );
            // SIM_CONTROL's reset seed is an int64; 0 keeps the field's seed.
            (seed >> 1).max(1) as i64
        });
        self.job += 1;
        let mut workers = Vec::new();
        let mut attached = Vec::new();
        for (k, &id) in self.settings.robots.iter().enumerate() {
            let (attach, frames, answers) = worker_link(id, label);
            attached.push(attach);
            workers.push(ExternalRobot::new(
                id,
                frames,
                answers,
                self.settings.robot.clone(),
                self.settings.lane(k),
                self.settings.control_period_s,
                self.teleports.clone(),
            ));
        }
        self.send(Join::Job {
            reset,
            workers: attached,
        })?;
        let job = &job;
        let outcomes: Vec<(Result<T, TrainError>, f64)> = std::thread::scope(|scope| {
            let handles: Vec<_> = workers
                .into_iter()
                .enumerate()
                .map(|(k, mut robot)| {
                    scope.spawn(move || {
                        let out = job(&mut robot, k);
                        (out, robot.driven_s())
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        (
                            Err(TrainError::Sim("a robot's worker panicked".into())),
                            0.0,
                        )
                    })
                })
                .collect()
        });
        let mut results = Vec::with_capacity(outcomes.len());
        for (out, driven) in outcomes {
            self.robot_seconds += driven;
            results.push(out?);
        }
        self.check_thread()?;
        Ok(results)
    }
}

impl Drop for ExternalField {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// A digest of numbers, for the job trace (a run repeated with the same seed repeats it).
fn digest<'a>(values: impl Iterator<Item = &'a f64>) -> u64 {
    values.fold(0xcbf2_9ce4_8422_2325, |h, v| {
        (h ^ v.to_bits()).wrapping_mul(0x100_0000_01b3)
    })
}

/// A seed of its own for robot `k`'s share of a job.
fn robot_seed(seed: u64, iteration: u32, k: usize) -> u64 {
    seed.wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add((iteration as u64) << 16)
        .wrapping_add(k as u64 + 1)
}

/// Robot `k`'s share of `total` among `n`.
fn share(total: usize, n: usize, k: usize) -> usize {
    total / n + usize::from(k < total % n)
}

/// How often an interrupted move is tried again before it counts as a failure.
const MOVE_TRIES: usize = 3;

impl Arena for ExternalField {
    fn evaluate_on(
        &mut self,
        config: &TrainConfig,
        policy: Option<Arc<MultiGpPolicy>>,
        count: usize,
        seed: u64,
    ) -> Result<TrialSummary, TrainError> {
        let n = self.settings.robots.len();
        let per_robot = self.run_on_robots("evaluate", |robot, k| {
            let (settings, registry) = trial_setup(config, policy.clone(), count, seed);
            let lane = robot.area();
            let moves = move_set_in(&lane, share(count, n, k), robot_seed(seed, 0, k));
            let mut results = Vec::with_capacity(moves.len());
            for (start, target) in moves {
                let mut result = None;
                for _ in 0..MOVE_TRIES {
                    robot.place(start)?;
                    result = one_move(robot, &settings, &registry, start, target)?;
                    if result.is_some() {
                        break;
                    }
                }
                results.push(result);
            }
            Ok((settings.command.skill_name().to_string(), results))
        })?;
        for (k, (_, m)) in per_robot.iter().enumerate() {
            tracing::debug!(
                target: "stp_train::jobs",
                "evaluate {:?} job {} robot {k}: digest {:016x}",
                self.stage,
                self.job,
                digest(m.iter().flatten().map(|r| &r.final_offset_m))
            );
        }
        let skill = per_robot
            .first()
            .map(|(s, _)| s.clone())
            .unwrap_or_default();
        // Interleaved back into one list: move j of robot k is move k + n j.
        let mut moves = Vec::with_capacity(count);
        let longest = per_robot.iter().map(|(_, m)| m.len()).max().unwrap_or(0);
        let mut interrupted = 0;
        for j in 0..longest {
            for (_, m) in &per_robot {
                match m.get(j) {
                    Some(Some(result)) => moves.push(result.clone()),
                    Some(None) => interrupted += 1,
                    None => {}
                }
            }
        }
        if interrupted > 0 {
            tracing::warn!(
                "{interrupted} evaluation moves were interrupted {MOVE_TRIES} times and are left out"
            );
        }
        Ok(summarise(&skill, moves))
    }

    fn collect(
        &mut self,
        config: &TrainConfig,
        explore: &Explore,
        iteration: u32,
    ) -> Result<(Samples, SampleStats), TrainError> {
        let n = self.settings.robots.len();
        let seed = config.seed;
        let batches = self.run_on_robots("sample", |robot, k| {
            let mut rng = Pcg64Mcg::seed_from_u64(robot_seed(seed, iteration + 1, k));
            let mut explorer = Explorer::new(explore);
            let mut behaviour = explorer.behaviour();
            collect(
                robot,
                &mut behaviour,
                &config.sampling,
                &config.reward,
                share(config.samples_per_iteration, n, k),
                &mut rng,
            )
        })?;
        let mut stats = SampleStats::default();
        let mut samples = Vec::with_capacity(batches.len());
        for (k, (s, st)) in batches.into_iter().enumerate() {
            tracing::debug!(
                target: "stp_train::jobs",
                "collect {:?} job {} robot {k}: {} samples digest {:016x}",
                self.stage,
                self.job,
                s.len(),
                digest(s.rewards.iter())
            );
            stats.rollouts += st.rollouts;
            stats.border_returns += st.border_returns;
            stats.dropped_non_finite += st.dropped_non_finite;
            samples.push(s);
        }
        let all = Samples::concat(&samples);
        stats.samples = all.len();
        stats.mean_reward = all.rewards.iter().sum::<f64>() / all.len().max(1) as f64;
        Ok((all, stats))
    }

    fn begin(&mut self, stage: Stage, iteration: u32) -> Result<(), TrainError> {
        self.stage = (stage, iteration);
        self.job = 0;
        Ok(())
    }

    fn robot_seconds(&self) -> f64 {
        self.robot_seconds
    }
}
