//! Keeping a robot inside the safety rectangle: a robot seen outside it is stopped at once
//! (its next command is zero, so it stops within one control period), held still a moment,
//! then driven back in slowly; the learning sees it as unseen all the while (its episode
//! ends).

use engine::geometry::{to_robot_frame, Vec2};
use engine::tracker::Estimate;

use crate::harness::Area;

/// How long a stopped robot is held still before it is driven back, s.
pub const HOLD_S: f64 = 0.5;
/// Back inside by this much before the learning has it again, m.
pub const BACK_INSIDE_M: f64 = 0.3;
/// The speed it is driven back with, m/s.
pub const RETURN_SPEED: f64 = 0.5;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Guard {
    /// Inside: the learning drives it.
    Free,
    /// Left the rectangle at this time: held still.
    Stopped { since: f64 },
    /// Being driven back in.
    Returning,
}

/// The guard's verdict for one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// The learning's command goes out.
    Free,
    /// This command goes out instead (robot frame); the learning sees nothing.
    Override([f64; 3]),
    /// It left just now: a stop goes out, and the learning's episode ends.
    Left,
}

impl Guard {
    /// The robot as seen this frame (None: not seen, which changes nothing) at `time`.
    pub fn check(&mut self, area: &Area, robot: Option<&Estimate>, time: f64) -> Verdict {
        let Some(robot) = robot else {
            return match self {
                Guard::Free => Verdict::Free,
                _ => Verdict::Override([0.0; 3]),
            };
        };
        let at = robot.pose.position();
        match *self {
            Guard::Free if area.contains(at, 0.0) => Verdict::Free,
            Guard::Free => {
                *self = Guard::Stopped { since: time };
                Verdict::Left
            }
            Guard::Stopped { since } if time - since < HOLD_S => Verdict::Override([0.0; 3]),
            Guard::Stopped { .. } | Guard::Returning => {
                if area.contains(at, BACK_INSIDE_M) {
                    *self = Guard::Free;
                    return Verdict::Override([0.0; 3]);
                }
                *self = Guard::Returning;
                let to_centre = area.centre - at;
                let v = to_centre.try_normalize(1e-9).unwrap_or(Vec2::zeros()) * RETURN_SPEED;
                let v = to_robot_frame(v, robot.pose.theta);
                Verdict::Override([v.x, v.y, 0.0])
            }
        }
    }

    pub fn is_free(&self) -> bool {
        matches!(self, Guard::Free)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use engine::geometry::Pose;

    fn at(x: f64, y: f64) -> Estimate {
        Estimate {
            id: 0,
            pose: Pose { x, y, theta: 0.0 },
            velocity: Vec2::zeros(),
            angular: 0.0,
            visible: true,
        }
    }

    #[test]
    fn a_robot_outside_is_stopped_held_driven_back_and_freed_inside() {
        let area = Area {
            centre: Vec2::new(1.0, 0.0),
            half: (1.0, 1.0),
        };
        let mut g = Guard::Free;
        assert_eq!(g.check(&area, Some(&at(1.5, 0.0)), 0.0), Verdict::Free);
        assert_eq!(g.check(&area, Some(&at(2.05, 0.0)), 0.01), Verdict::Left);
        assert_eq!(
            g.check(&area, Some(&at(2.1, 0.0)), 0.2),
            Verdict::Override([0.0; 3])
        );
        // Unseen while held: still held.
        assert_eq!(g.check(&area, None, 0.3), Verdict::Override([0.0; 3]));
        let Verdict::Override(v) = g.check(&area, Some(&at(2.1, 0.0)), 0.6) else {
            panic!("driven back");
        };
        assert!(
            v[0] < -0.4 && v[1].abs() < 1e-9,
            "towards the centre: {v:?}"
        );
        // Inside, but not by the margin yet.
        assert!(matches!(
            g.check(&area, Some(&at(1.9, 0.0)), 0.8),
            Verdict::Override(_)
        ));
        assert!(!g.is_free());
        g.check(&area, Some(&at(1.6, 0.0)), 1.0);
        assert!(g.is_free());
        assert_eq!(g.check(&area, Some(&at(1.6, 0.0)), 1.01), Verdict::Free);
    }
}
