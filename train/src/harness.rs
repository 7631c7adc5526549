//! What the learning drives: one robot, frame by frame, seen through a tracker as a team sees
//! it. The in-process field (`FieldRobot`, one robot on its own simulator) and a robot on an
//! external field over LCM (`external::ExternalRobot`) are both one, so the sampler, the move
//! trials and the law search run unchanged on either.

use engine::geometry::{Pose, Vec2};
use engine::tracker::Estimate;
use engine::world::World;

use crate::TrainError;

/// Where a robot may be driven: a rectangle of the field (the whole field in process, the
/// configured safety rectangle on an external one). Targets and moves are drawn inside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Area {
    pub centre: Vec2,
    /// Half its length (x) and width (y), m.
    pub half: (f64, f64),
}

impl Area {
    pub fn contains(&self, p: Vec2, margin: f64) -> bool {
        (p.x - self.centre.x).abs() <= self.half.0 - margin
            && (p.y - self.centre.y).abs() <= self.half.1 - margin
    }
}

pub trait RobotHarness {
    fn control_period(&self) -> f64;
    /// The robot's spec, limits included (what `gp_move` reads its accelerations from).
    fn spec(&self) -> &vocab::RobotConfig;
    fn area(&self) -> Area;
    /// The time of the last frame observed (simulated or the field's clock), s.
    fn time(&self) -> f64;
    /// Waits for the next frame: the robot as the tracker sees it (None when it is not seen,
    /// or while it is kept from the learning: outside its area, or after a gap in the field's
    /// frames). Call once per frame, before `step` or `drive`.
    fn observe(&mut self) -> Option<Estimate>;
    /// The world of the last `observe` (for skills that want a `SkillContext`).
    fn world(&self) -> Option<&World>;
    /// Sends what a move skill may send this frame when it wants `wanted` (robot frame): the
    /// change from the last command limited by the spec's accelerations.
    fn drive(&mut self, wanted: [f64; 3]);
    /// Sends `command` (robot frame) for this frame as it is.
    fn step(&mut self, command: [f64; 3]);
    /// Puts the robot at `pose`, at rest: a teleport where the field takes one, else driven
    /// there.
    fn place(&mut self, pose: Pose) -> Result<(), TrainError>;
    /// The robot's pose and field-frame velocity (`vx, vy, omega`) to measure a move on: the
    /// simulator's truth in process, the tracker's estimate on an external field.
    fn measured(&self) -> Option<(Pose, [f64; 3])>;
    /// How many times the learning was cut off so far (the robot left its area, the field
    /// went silent): a move that spans one is not a measurement.
    fn interruptions(&self) -> u64 {
        0
    }
}
