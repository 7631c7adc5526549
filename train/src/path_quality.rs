//! How a move got there, besides how long it took: the lateral deviation from the straight line
//! start -> target, the heading excursion beyond the shortest turn, and what the skill's first
//! command asked of a robot at rest. Measured on the simulator's truth every control frame, with
//! a fixed-size state (no allocation per frame), by the move trials (`trials`).

use engine::geometry::{to_robot_frame, wrap_angle, Pose, Vec2};
use serde::{Deserialize, Serialize};

use crate::trials::median;

/// The skill's first command of a move and what it changes from the velocity the skill was
/// shown at that frame (the tracker's estimate, robot frame): what the first frame asks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FirstCommand {
    /// |(vx, vy)| of the command, m/s.
    pub speed_mps: f64,
    /// |omega| of the command, rad/s.
    pub angular_radps: f64,
    /// |command (vx, vy) - measured (vx, vy)|, m/s.
    pub speed_change_mps: f64,
    /// |command omega - measured omega|, rad/s.
    pub angular_change_radps: f64,
}

impl FirstCommand {
    /// `command`: robot frame (vx, vy, omega); `velocity`, `angular`: the estimate's (field
    /// frame), `heading` the estimate's heading.
    pub fn new(command: [f64; 3], velocity: Vec2, angular: f64, heading: f64) -> FirstCommand {
        let asked = Vec2::new(command[0], command[1]);
        let measured = to_robot_frame(velocity, heading);
        FirstCommand {
            speed_mps: asked.norm(),
            angular_radps: command[2].abs(),
            speed_change_mps: (asked - measured).norm(),
            angular_change_radps: (command[2] - angular).abs(),
        }
    }
}

/// One move's path measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathMeasures {
    /// The largest distance of the robot across the line start -> target (perpendicular to it;
    /// the distance along it past the target is the overshoot), m.
    pub lateral_deviation_m: f64,
    /// How far the heading went outside the interval swept by the shortest turn from the start
    /// heading to the target heading, degrees (0: it stayed within).
    pub heading_excursion_deg: f64,
    /// The shortest turn the move needed (signed, degrees): where large excursions come from.
    pub shortest_turn_deg: f64,
    /// `None`: the skill never ran (the robot was never seen).
    pub first_command: Option<FirstCommand>,
}

/// Follows one move frame by frame.
#[derive(Debug, Clone)]
pub struct PathTracker {
    from: Vec2,
    /// Unit vector start -> target; `None` for a move that does not change position (then the
    /// lateral deviation is the distance from the start).
    direction: Option<Vec2>,
    /// The shortest turn, radians in (-pi, pi].
    turn: f64,
    /// The heading turned so far, unwrapped (a full extra turn counts as one, not as zero).
    turned: f64,
    last_heading: f64,
    lateral: f64,
    excursion: f64,
    first_command: Option<FirstCommand>,
}

impl PathTracker {
    pub fn new(start: Pose, target: Pose) -> PathTracker {
        let from = Vec2::new(start.x, start.y);
        PathTracker {
            from,
            direction: (Vec2::new(target.x, target.y) - from).try_normalize(1e-9),
            turn: wrap_angle(target.theta - start.theta),
            turned: 0.0,
            last_heading: start.theta,
            lateral: 0.0,
            excursion: 0.0,
            first_command: None,
        }
    }

    /// The skill's command of this frame and the estimate it was given (only the first is kept,
    /// and only the first costs a rotation).
    pub fn command(&mut self, command: [f64; 3], velocity: Vec2, angular: f64, heading: f64) {
        if self.first_command.is_none() {
            self.first_command = Some(FirstCommand::new(command, velocity, angular, heading));
        }
    }

    /// The robot's true pose after a frame.
    pub fn observe(&mut self, truth: Pose) {
        let offset = Vec2::new(truth.x, truth.y) - self.from;
        let across = match self.direction {
            Some(d) => (d.x * offset.y - d.y * offset.x).abs(),
            None => offset.norm(),
        };
        self.lateral = self.lateral.max(across);
        // One frame turns far less than half a turn, so the wrapped difference is the turn.
        self.turned += wrap_angle(truth.theta - self.last_heading);
        self.last_heading = truth.theta;
        let (low, high) = (self.turn.min(0.0), self.turn.max(0.0));
        let outside = (low - self.turned).max(self.turned - high).max(0.0);
        self.excursion = self.excursion.max(outside);
    }

    pub fn measures(&self) -> PathMeasures {
        PathMeasures {
            lateral_deviation_m: self.lateral,
            heading_excursion_deg: self.excursion.to_degrees(),
            shortest_turn_deg: self.turn.to_degrees(),
            first_command: self.first_command,
        }
    }
}

/// The path measures of a skill's moves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathSummary {
    pub median_lateral_deviation_m: f64,
    pub max_lateral_deviation_m: f64,
    pub median_heading_excursion_deg: f64,
    pub max_heading_excursion_deg: f64,
    /// Over the moves whose skill ran (all, unless the robot was never seen); 0 without any.
    pub median_first_speed_mps: f64,
    pub max_first_speed_mps: f64,
    pub max_first_speed_change_mps: f64,
    pub median_first_angular_radps: f64,
    pub max_first_angular_radps: f64,
    pub max_first_angular_change_radps: f64,
}

fn max(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, f64::max)
}

impl PathSummary {
    pub fn of<'a>(moves: impl Iterator<Item = &'a PathMeasures> + Clone) -> PathSummary {
        let firsts = moves.clone().filter_map(|m| m.first_command);
        let middle = |v: Vec<f64>| median(v).unwrap_or(0.0);
        PathSummary {
            median_lateral_deviation_m: middle(
                moves.clone().map(|m| m.lateral_deviation_m).collect(),
            ),
            max_lateral_deviation_m: max(moves.clone().map(|m| m.lateral_deviation_m)),
            median_heading_excursion_deg: middle(
                moves.clone().map(|m| m.heading_excursion_deg).collect(),
            ),
            max_heading_excursion_deg: max(moves.map(|m| m.heading_excursion_deg)),
            median_first_speed_mps: middle(firsts.clone().map(|f| f.speed_mps).collect()),
            max_first_speed_mps: max(firsts.clone().map(|f| f.speed_mps)),
            max_first_speed_change_mps: max(firsts.clone().map(|f| f.speed_change_mps)),
            median_first_angular_radps: middle(firsts.clone().map(|f| f.angular_radps).collect()),
            max_first_angular_radps: max(firsts.clone().map(|f| f.angular_radps)),
            max_first_angular_change_radps: max(firsts.map(|f| f.angular_change_radps)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(x: f64, y: f64, theta_deg: f64) -> Pose {
        Pose {
            x,
            y,
            theta: theta_deg.to_radians(),
        }
    }

    #[test]
    fn the_lateral_deviation_is_the_largest_distance_across_the_line() {
        let mut path = PathTracker::new(pose(0.0, 0.0, 0.0), pose(2.0, 0.0, 0.0));
        for p in [(0.5, 0.03), (1.0, -0.05), (1.5, 0.01), (2.2, 0.0)] {
            path.observe(pose(p.0, p.1, 0.0));
        }
        let m = path.measures();
        // Past the target along the line is overshoot, not lateral deviation.
        assert!((m.lateral_deviation_m - 0.05).abs() < 1e-12, "{m:?}");
        assert_eq!(m.heading_excursion_deg, 0.0);
    }

    #[test]
    fn the_heading_excursion_is_what_lies_outside_the_shortest_turn() {
        // From 170 to -170 degrees the shortest turn is +20 degrees, across the +-180 seam.
        let mut path = PathTracker::new(pose(0.0, 0.0, 170.0), pose(1.0, 0.0, -170.0));
        for deg in [175.0, -178.0, -165.0, -172.0, -170.0] {
            path.observe(pose(0.5, 0.0, deg));
        }
        let m = path.measures();
        assert!((m.shortest_turn_deg - 20.0).abs() < 1e-9, "{m:?}");
        // Out to -165 (= 195) is 5 degrees past the target's -170 (= 190).
        assert!((m.heading_excursion_deg - 5.0).abs() < 1e-9, "{m:?}");

        // Turning the wrong way first: 10 degrees below the start heading.
        let mut path = PathTracker::new(pose(0.0, 0.0, 0.0), pose(1.0, 0.0, 90.0));
        for deg in [-5.0, -10.0, 0.0, 45.0, 90.0] {
            path.observe(pose(0.5, 0.0, deg));
        }
        assert!((path.measures().heading_excursion_deg - 10.0).abs() < 1e-9);
    }

    #[test]
    fn a_full_extra_turn_is_not_mistaken_for_none() {
        let mut path = PathTracker::new(pose(0.0, 0.0, 0.0), pose(1.0, 0.0, 10.0));
        // The long way round: -10, -100, ..., to 10 again, 350 degrees the wrong way.
        let mut deg: f64 = 0.0;
        while deg > -350.0 {
            deg -= 10.0;
            path.observe(pose(0.5, 0.0, wrap_angle(deg.to_radians()).to_degrees()));
        }
        let e = path.measures().heading_excursion_deg;
        assert!((e - 350.0).abs() < 1e-6, "{e}");
    }

    #[test]
    fn the_first_command_is_kept_with_what_it_changes() {
        let mut path = PathTracker::new(pose(0.0, 0.0, 90.0), pose(1.0, 0.0, 90.0));
        // Heading +90: the field's +y is the robot's +x.
        path.command(
            [1.0, 0.0, 0.5],
            Vec2::new(0.0, 0.2),
            0.1,
            90f64.to_radians(),
        );
        path.command([3.0, 0.0, 0.0], Vec2::zeros(), 0.0, 0.0);
        let first = path.measures().first_command.expect("first");
        assert!((first.speed_mps - 1.0).abs() < 1e-12);
        assert!((first.speed_change_mps - 0.8).abs() < 1e-12, "{first:?}");
        assert!((first.angular_radps - 0.5).abs() < 1e-12);
        assert!((first.angular_change_radps - 0.4).abs() < 1e-12);
    }

    #[test]
    fn the_summary_takes_medians_and_maxima() {
        let measures: Vec<PathMeasures> = [0.01, 0.03, 0.02]
            .iter()
            .map(|&lateral| PathMeasures {
                lateral_deviation_m: lateral,
                heading_excursion_deg: lateral * 100.0,
                shortest_turn_deg: 0.0,
                first_command: None,
            })
            .collect();
        let s = PathSummary::of(measures.iter());
        assert_eq!(s.median_lateral_deviation_m, 0.02);
        assert_eq!(s.max_lateral_deviation_m, 0.03);
        assert_eq!(s.max_heading_excursion_deg, 3.0);
        assert_eq!(s.max_first_speed_mps, 0.0);
    }
}
