//! One robot of an external field as the learning drives it ([`RobotHarness`]), on a worker
//! thread of its own: `observe` waits for the frame the field thread hands it, `step` and
//! `drive` answer that frame. Each frame is answered once: observing again answers the frame
//! with the last command, stepping without observing waits for a frame first.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::mpsc::{Receiver, Sender};
use std::sync::Arc;

use engine::geometry::{to_field_frame, wrap_angle, Pose, Vec2};
use engine::tracker::Estimate;
use engine::world::World;
use skills::gp_move::move_state;
use skills::pd_move::{pd_law, PdGains};
use tracing::{info, warn};

use super::team::{Answer, FrameFor};
use crate::harness::{Area, RobotHarness};
use crate::TrainError;

/// Whether the field takes teleports: not known until one was tried.
pub const TELEPORT_UNKNOWN: u8 = 0;
pub const TELEPORT_TAKEN: u8 = 1;
pub const TELEPORT_REFUSED: u8 = 2;

/// A teleport not seen done in this long is taken as refused, s of the field's time.
const TELEPORT_WAIT_S: f64 = 0.5;
/// Placed: this close, this still.
const PLACED_M: f64 = 0.03;
const PLACED_RAD: f64 = 0.05;
const AT_REST: f64 = 0.05;
/// Driving to a start gives up after this long (the move then starts where the robot is), s.
const DRIVE_TO_START_S: f64 = 20.0;
/// Still at the start for this long before a move begins, s.
const SETTLE_S: f64 = 0.3;

pub struct ExternalRobot {
    id: u32,
    frames: Receiver<FrameFor>,
    answers: Sender<Answer>,
    /// A frame taken and not yet answered.
    pending: bool,
    /// The field thread stopped handing frames: time runs on so that every loop ends.
    closed: bool,
    world: Option<World>,
    /// This frame's robot (None: not seen or cut off) and the last one seen.
    now: Option<Estimate>,
    seen: Option<Estimate>,
    /// The last command sent, field frame (None after an interruption: a move starts from the
    /// measured velocity), and robot frame.
    last: Option<[f64; 3]>,
    last_robot_frame: [f64; 3],
    interruptions: u64,
    time: f64,
    spec: vocab::RobotConfig,
    area: Area,
    control_period: f64,
    teleports: Arc<AtomicU8>,
    /// Frames answered (each one control period of robot time).
    answered: u64,
}

impl ExternalRobot {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        id: u32,
        frames: Receiver<FrameFor>,
        answers: Sender<Answer>,
        spec: vocab::RobotConfig,
        area: Area,
        control_period: f64,
        teleports: Arc<AtomicU8>,
    ) -> ExternalRobot {
        ExternalRobot {
            id,
            frames,
            answers,
            pending: false,
            closed: false,
            world: None,
            now: None,
            seen: None,
            last: None,
            last_robot_frame: [0.0; 3],
            interruptions: 0,
            time: 0.0,
            spec,
            area,
            control_period,
            teleports,
            answered: 0,
        }
    }

    /// The robot time this worker drove, s.
    pub fn driven_s(&self) -> f64 {
        self.answered as f64 * self.control_period
    }

    pub fn id(&self) -> u32 {
        self.id
    }

    /// Takes the next frame (answering the pending one first with the last command).
    fn next_frame(&mut self) {
        if self.pending {
            self.answer(Answer::Command(self.last_robot_frame));
        }
        if self.closed {
            self.time += self.control_period;
            self.now = None;
            return;
        }
        match self.frames.recv() {
            Ok(frame) => {
                if self.answered == 0 {
                    tracing::debug!(
                        target: "stp_train::jobs",
                        "robot {} first frame {} at {:.3} s: {:?}",
                        self.id,
                        frame.world.frame_number,
                        frame.world.time,
                        frame.robot.map(|r| r.pose)
                    );
                }
                if frame.interruptions != self.interruptions {
                    self.interruptions = frame.interruptions;
                    self.last = None;
                }
                self.time = frame.world.time;
                self.now = frame.robot;
                if frame.robot.is_some() {
                    self.seen = frame.robot;
                }
                self.world = Some(frame.world);
                self.pending = true;
            }
            Err(_) => {
                self.closed = true;
                self.now = None;
                self.time += self.control_period;
            }
        }
    }

    fn answer(&mut self, answer: Answer) {
        if !self.pending {
            self.next_frame();
        }
        if self.answers.send(answer).is_err() {
            self.closed = true;
        }
        self.answered += 1;
        self.pending = false;
    }

    fn send(&mut self, command: [f64; 3], field_frame: Option<[f64; 3]>) {
        if !self.pending {
            self.next_frame();
        }
        self.last_robot_frame = command;
        self.last = field_frame.or_else(|| {
            self.seen.map(|robot| {
                let v = to_field_frame(Vec2::new(command[0], command[1]), robot.pose.theta);
                [v.x, v.y, command[2]]
            })
        });
        self.answer(Answer::Command(command));
    }

    fn placed(&self, pose: Pose) -> bool {
        self.now.is_some_and(|r| {
            (r.pose.position() - pose.position()).norm() < PLACED_M
                && wrap_angle(r.pose.theta - pose.theta).abs() < PLACED_RAD
                && r.velocity.norm() < AT_REST
                && r.angular.abs() < 2.0 * AT_REST
        })
    }

    /// Asks the field to put the robot at `pose`; whether it was seen there in time.
    fn teleport(&mut self, pose: Pose) -> bool {
        if !self.pending {
            self.next_frame();
        }
        self.answer(Answer::Teleport(pose));
        self.last_robot_frame = [0.0; 3];
        let since = self.time;
        while self.time - since < TELEPORT_WAIT_S && !self.closed {
            self.next_frame();
            if self.placed(pose) {
                self.last = None;
                return true;
            }
        }
        false
    }

    /// Drives to `pose` with the PD law and waits there at rest.
    fn drive_to(&mut self, pose: Pose) -> bool {
        let gains = PdGains::builtin();
        let since = self.time;
        let mut still_since = None;
        while self.time - since < DRIVE_TO_START_S && !self.closed {
            let Some(robot) = RobotHarness::observe(self) else {
                self.drive([0.0; 3]);
                continue;
            };
            if self.placed(pose) {
                let t = *still_since.get_or_insert(self.time);
                if self.time - t >= SETTLE_S {
                    self.step([0.0; 3]);
                    self.last = None;
                    return true;
                }
            } else {
                still_since = None;
            }
            self.drive(pd_law(&gains, &move_state(&robot, pose)));
        }
        false
    }
}

impl RobotHarness for ExternalRobot {
    fn control_period(&self) -> f64 {
        self.control_period
    }
    fn spec(&self) -> &vocab::RobotConfig {
        &self.spec
    }
    fn area(&self) -> Area {
        self.area
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn observe(&mut self) -> Option<Estimate> {
        self.next_frame();
        self.now
    }
    fn world(&self) -> Option<&World> {
        self.world.as_ref()
    }
    fn drive(&mut self, wanted: [f64; 3]) {
        let Some(robot) = self.seen else {
            self.step([0.0; 3]);
            return;
        };
        let command = skills::settle::limited_command(
            &robot,
            self.last,
            wanted,
            &self.spec,
            self.spec.limits.max_speed,
            self.control_period,
        );
        self.send(command.robot_frame, Some(command.field_frame));
    }
    fn step(&mut self, command: [f64; 3]) {
        self.send(command, None);
    }
    fn place(&mut self, pose: Pose) -> Result<(), TrainError> {
        if self.teleports.load(Ordering::Relaxed) != TELEPORT_REFUSED {
            if self.teleport(pose) {
                self.teleports.store(TELEPORT_TAKEN, Ordering::Relaxed);
                return Ok(());
            }
            if self
                .teleports
                .compare_exchange(
                    TELEPORT_UNKNOWN,
                    TELEPORT_REFUSED,
                    Ordering::Relaxed,
                    Ordering::Relaxed,
                )
                .is_ok()
            {
                info!("the field does not take teleports: robots drive to their starts");
            }
        }
        let since = self.time;
        if !self.drive_to(pose) && !self.closed {
            tracing::debug!("drive_to from field time {since} to {}", self.time);
            warn!(
                "robot {} did not settle at ({:.2}, {:.2}) in {DRIVE_TO_START_S} s: the move starts where it is",
                self.id, pose.x, pose.y
            );
        }
        Ok(())
    }
    fn measured(&self) -> Option<(Pose, [f64; 3])> {
        self.now
            .map(|r| (r.pose, [r.velocity.x, r.velocity.y, r.angular]))
    }
    fn interruptions(&self) -> u64 {
        self.interruptions
    }
}

impl Drop for ExternalRobot {
    /// A pending frame is answered with a stop.
    fn drop(&mut self) {
        if self.pending {
            let _ = self.answers.send(Answer::Command([0.0; 3]));
        }
    }
}
