//! The trainer as a team on an external field: a [`NodeTeam`] behind the engine's team node
//! (which handles lockstep copies, late frames and referee waits). Every frame it hands each
//! robot's worker thread the world and takes its command back; a robot without a worker stands
//! still. A robot outside the safety rectangle, every robot during a referee's HALT, and every
//! robot after a gap in the field's frames are cut off from the learning (see `guard`).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, Sender, SyncSender, TryRecvError};
use std::sync::Arc;
use std::time::{Duration, Instant};

use engine::frame_check::FrameRefused;
use engine::node::NodeTeam;
use engine::team::FrameOutput;
use engine::tracker::{Estimate, TrackerConfig};
use engine::world::{TeamColor, World, WorldModel};
use lcm_rs::Lcm;
use msgs::stp::{
    DebugShapes, Pose2d, RefereeState, RobotCommand, RobotFeedback, RobotTelemetry, RobotTeleport,
    SimControl, SkillRequest, TeamCommands, Telemetry, Twist2d, VisionFrame,
};
use tracing::{info, warn};

use super::guard::{Guard, Verdict};
use crate::harness::Area;

/// Frames a reset may take to show before the field is taken to refuse them.
const RESET_WAIT_FRAMES: u32 = 100;
/// A reset is asked for only once the field's clock is past this, s: a reset shows as the clock
/// going back by more than `RESET_BACK_S`, which a reset of a field that has just started (at
/// 0.03 s, say) would not do, and the job would start without it. Twice the step, so that the
/// first frames after a reset (at 0 and one period) are far enough back.
const RESET_AFTER_S: f64 = 2.0 * engine::frame_check::RESET_BACK_S;

/// What a robot's worker is handed every frame.
pub struct FrameFor {
    pub world: World,
    /// The robot as the learning may see it: None when unseen or cut off.
    pub robot: Option<Estimate>,
    /// The times the learning was cut off so far.
    pub interruptions: u64,
}

/// A worker's answer to a frame.
pub enum Answer {
    /// Robot-frame velocity.
    Command([f64; 3]),
    /// Stand this frame and ask the field to put the robot at this pose, at rest.
    Teleport(engine::geometry::Pose),
}

/// What the field thread is told between frames.
pub enum Join {
    /// A job's workers, all at once, after resetting the field (`SIM_CONTROL`) with `reset`'s
    /// seed when there is one; no worker gets a frame before the reset is seen. One message,
    /// so that every worker gets its first frame at the same point of a repeatable field
    /// however the threads are scheduled (joined one by one, a worker the field thread had not
    /// yet taken when the reset came back missed frames the others drove on: a loaded machine
    /// made a resumed run differ from an uninterrupted one).
    Job {
        reset: Option<i64>,
        workers: Vec<Attach>,
    },
}

/// A worker joining: its robot and its two ends.
pub struct Attach {
    pub id: u32,
    pub label: &'static str,
    pub frames: SyncSender<FrameFor>,
    pub answers: Receiver<Answer>,
}

struct Slot {
    id: u32,
    worker: Option<(SyncSender<FrameFor>, Receiver<Answer>, &'static str)>,
    guard: Guard,
    interruptions: u64,
    last: [f64; 3],
}

/// Counts the trainer keeps about the field, shared with whoever watches.
#[derive(Debug, Default)]
pub struct FieldCounts {
    pub frames: AtomicU64,
    /// Times a clock restart was seen (the field reset or restarted).
    pub restarts: AtomicU64,
    pub safety_stops: AtomicU64,
    pub gaps: AtomicU64,
    pub teleports_sent: AtomicU64,
}

pub struct TrainerTeam {
    color: TeamColor,
    model: WorldModel,
    /// The robots' spec (for a fresh tracker after a reset).
    robot: vocab::RobotConfig,
    lcm: Lcm,
    safety: Area,
    slots: Vec<Slot>,
    joining: Receiver<Join>,
    /// A job that came before the field's clock passed `RESET_AFTER_S`, held until it does.
    held: Option<Join>,
    /// A reset sent: frames seen since (workers get none until the clock restarts).
    awaiting_reset: Option<u32>,
    /// Whether the field takes `SIM_CONTROL` resets (see `robot::TELEPORT_*` for the values).
    pub resets: Arc<std::sync::atomic::AtomicU8>,
    counts: Arc<FieldCounts>,
    /// When the last frame was taken (wall clock), and its capture time.
    last_frame: Option<(Instant, f64)>,
    gap_after: Duration,
    halted: bool,
    teleport_request: i64,
}

impl TrainerTeam {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        color: TeamColor,
        field: vocab::FieldConfig,
        robot: vocab::RobotConfig,
        robots: &[u32],
        safety: Area,
        lcm: Lcm,
        joining: Receiver<Join>,
        counts: Arc<FieldCounts>,
        gap_after: Duration,
        resets: Arc<std::sync::atomic::AtomicU8>,
    ) -> TrainerTeam {
        TrainerTeam {
            color,
            model: WorldModel::new(color, TrackerConfig::default(), field, robot.clone()),
            robot,
            lcm,
            safety,
            slots: robots
                .iter()
                .map(|&id| Slot {
                    id,
                    worker: None,
                    guard: Guard::Free,
                    interruptions: 0,
                    last: [0.0; 3],
                })
                .collect(),
            joining,
            held: None,
            awaiting_reset: None,
            resets,
            counts,
            last_frame: None,
            gap_after,
            halted: false,
            teleport_request: 0,
        }
    }

    /// Called while no frame comes: after `gap_after` every robot's learning is cut off once
    /// (said once per gap).
    pub fn on_silence(&mut self) {
        let Some((at, _)) = self.last_frame else {
            return;
        };
        if at.elapsed() >= self.gap_after {
            warn!(
                "no VISION for {:.1} s: waiting for the field (the learning resumes with its next frame)",
                at.elapsed().as_secs_f64()
            );
            self.cut_off_all();
            self.counts.gaps.fetch_add(1, Ordering::Relaxed);
            // A field that comes back starts afresh: a reset asked for before means nothing.
            self.awaiting_reset = None;
            // Said once: the next frame starts the clock again.
            self.last_frame = None;
        }
    }

    fn cut_off_all(&mut self) {
        for slot in &mut self.slots {
            slot.interruptions += 1;
        }
    }

    /// Takes the jobs sent since the last frame (`now`: this frame's time on the field's clock).
    fn take_joining(&mut self, now: f64) {
        loop {
            let job = match self.held.take() {
                Some(job) => job,
                None => match self.joining.try_recv() {
                    Ok(job) => job,
                    Err(TryRecvError::Empty | TryRecvError::Disconnected) => return,
                },
            };
            let Join::Job { reset, workers } = job;
            if let Some(seed) = reset {
                if now < RESET_AFTER_S {
                    self.held = Some(Join::Job { reset, workers });
                    return;
                }
                self.reset(seed);
            }
            for a in workers {
                if let Some(slot) = self.slots.iter_mut().find(|s| s.id == a.id) {
                    slot.worker = Some((a.frames, a.answers, a.label));
                }
            }
        }
    }

    fn reset(&mut self, seed: i64) {
        self.teleport_request += 1;
        let message = SimControl {
            request_id: self.teleport_request,
            reset: true,
            reset_seed: seed,
            ..SimControl::default()
        };
        match self
            .lcm
            .publish_message(msgs::channels::SIM_CONTROL, &message)
        {
            Ok(()) => self.awaiting_reset = Some(0),
            Err(e) => warn!("SIM_CONTROL: {e}"),
        }
    }

    fn teleport(&mut self, id: u32, pose: engine::geometry::Pose) {
        self.teleport_request += 1;
        let message = SimControl {
            request_id: self.teleport_request,
            num_teleports: 1,
            teleports: vec![RobotTeleport {
                team: self.color.wire(),
                id: id as i32,
                present: true,
                pose: Pose2d {
                    x: pose.x,
                    y: pose.y,
                    theta: pose.theta,
                },
                velocity: Twist2d::default(),
            }],
            ..SimControl::default()
        };
        if let Err(e) = self
            .lcm
            .publish_message(msgs::channels::SIM_CONTROL, &message)
        {
            warn!("SIM_CONTROL: {e}");
        }
        self.counts.teleports_sent.fetch_add(1, Ordering::Relaxed);
    }
}

impl NodeTeam for TrainerTeam {
    fn color(&self) -> TeamColor {
        self.color
    }

    fn on_vision(&mut self, frame: &VisionFrame) -> Result<FrameOutput, FrameRefused> {
        // The field's clock went back: it was reset or started again. The tracker starts
        // afresh too (nothing from before the reset may shape what follows it, or a resumed run
        // would not repeat an uninterrupted one).
        let restarted = matches!(self.last_frame,
            Some((_, time)) if frame.send_time < time - engine::frame_check::RESET_BACK_S);
        let started_again =
            self.last_frame.is_none() && self.counts.frames.load(Ordering::Relaxed) > 0;
        if restarted || started_again {
            self.model = WorldModel::new(
                self.color,
                TrackerConfig::default(),
                self.model.field().clone(),
                self.robot.clone(),
            );
        }
        let world = self.model.on_vision(frame)?;
        self.counts.frames.fetch_add(1, Ordering::Relaxed);
        if restarted {
            self.counts.restarts.fetch_add(1, Ordering::Relaxed);
            if self.awaiting_reset.take().is_some() {
                self.resets
                    .store(super::robot::TELEPORT_TAKEN, Ordering::Relaxed);
            } else {
                self.cut_off_all();
            }
        }
        if started_again {
            info!("VISION again: the learning goes on");
        }
        self.last_frame = Some((Instant::now(), frame.send_time));
        let halted = world.game.referee_halts();
        if halted && !self.halted {
            warn!("HALT from the referee: every robot stands");
            self.cut_off_all();
        }
        self.halted = halted;
        self.take_joining(frame.send_time);
        if let Some(frames) = self.awaiting_reset.as_mut() {
            *frames += 1;
            if *frames > RESET_WAIT_FRAMES {
                self.awaiting_reset = None;
                // A field that never reset does not take resets; one that did lost this one.
                if self.resets.load(Ordering::Relaxed) == super::robot::TELEPORT_UNKNOWN {
                    warn!(
                        "the field did not reset in {RESET_WAIT_FRAMES} frames: runs are not repeatable on it"
                    );
                    self.resets
                        .store(super::robot::TELEPORT_REFUSED, Ordering::Relaxed);
                } else {
                    warn!("a reset did not show in {RESET_WAIT_FRAMES} frames: this job starts without it");
                }
            }
        }
        let withhold = self.awaiting_reset.is_some();
        let mut commands = Vec::with_capacity(self.slots.len());
        let mut telemetry = Vec::with_capacity(self.slots.len());
        let mut teleports = Vec::new();
        for slot in &mut self.slots {
            let seen = world.our_robot(slot.id).copied();
            let verdict = if halted {
                Verdict::Override([0.0; 3])
            } else {
                slot.guard.check(&self.safety, seen.as_ref(), world.time)
            };
            if verdict == Verdict::Left {
                slot.interruptions += 1;
                self.counts.safety_stops.fetch_add(1, Ordering::Relaxed);
                warn!(
                    "robot {} left the safety rectangle: stopped, its episode ends",
                    slot.id
                );
            }
            let for_learning = matches!(verdict, Verdict::Free).then_some(seen).flatten();
            let mut wanted = [0.0; 3];
            let mut label = "idle";
            if let Some((frames, answers, name)) = slot.worker.as_ref().filter(|_| !withhold) {
                label = name;
                let handed = frames.send(FrameFor {
                    world: world.clone(),
                    robot: for_learning,
                    interruptions: slot.interruptions,
                });
                match handed.ok().and_then(|()| answers.recv().ok()) {
                    Some(Answer::Command(c)) => wanted = c,
                    Some(Answer::Teleport(pose)) => teleports.push((slot.id, pose)),
                    // The worker is done.
                    None => slot.worker = None,
                }
            }
            let command = match verdict {
                Verdict::Free => wanted,
                Verdict::Override(c) => c,
                Verdict::Left => [0.0; 3],
            };
            slot.last = command;
            self.model.record_command(world.time, slot.id, command);
            commands.push(RobotCommand {
                id: slot.id as i32,
                velocity: Twist2d {
                    vx: command[0],
                    vy: command[1],
                    omega: command[2],
                },
                ..RobotCommand::default()
            });
            let role = if slot.guard.is_free() {
                label
            } else {
                "safety stop"
            };
            telemetry.push(RobotTelemetry {
                id: slot.id as i32,
                role: role.into(),
                skill: String::new(),
                pose: seen.map_or_else(Pose2d::default, |r| Pose2d {
                    x: r.pose.x,
                    y: r.pose.y,
                    theta: r.pose.theta,
                }),
                velocity: seen.map_or_else(Twist2d::default, |r| Twist2d {
                    vx: r.velocity.x,
                    vy: r.velocity.y,
                    omega: r.angular,
                }),
                ..RobotTelemetry::default()
            });
        }
        for (id, pose) in teleports {
            self.teleport(id, pose);
        }
        Ok(FrameOutput {
            commands: TeamCommands {
                frame_number: world.frame_number,
                team: self.color.wire(),
                num_commands: commands.len() as i32,
                commands,
            },
            telemetry: Telemetry {
                frame_number: world.frame_number,
                sim_time: world.time,
                team: self.color.wire(),
                play: "train".into(),
                num_robots: telemetry.len() as i32,
                robots: telemetry,
            },
            drawing: DebugShapes {
                source: self.color.name().into(),
                ..DebugShapes::default()
            },
            world,
        })
    }

    fn on_referee(&mut self, referee: &RefereeState) {
        self.model.on_referee(referee);
    }

    fn vouch_away(&mut self, seconds: f64) {
        self.model.vouch_away(seconds);
    }

    fn on_skill_request(&mut self, _request: &SkillRequest) -> Result<bool, String> {
        Err("a trainer takes no skill requests".into())
    }

    fn on_feedback(&mut self, feedback: &RobotFeedback) -> Result<(), String> {
        self.model.on_feedback(feedback)
    }

    fn field(&self) -> &vocab::FieldConfig {
        self.model.field()
    }

    fn set_field(&mut self, field: vocab::FieldConfig) {
        self.model.set_field(field);
    }
}

/// A worker's ends, made for `id`: the team's half goes to the field thread.
pub fn worker_link(id: u32, label: &'static str) -> (Attach, Receiver<FrameFor>, Sender<Answer>) {
    let (frames_tx, frames_rx) = std::sync::mpsc::sync_channel(1);
    let (answers_tx, answers_rx) = std::sync::mpsc::channel();
    (
        Attach {
            id,
            label,
            frames: frames_tx,
            answers: answers_rx,
        },
        frames_rx,
        answers_tx,
    )
}
