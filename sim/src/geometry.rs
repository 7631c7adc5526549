//! Field geometry and the robot's shape: a circle with a flat front.

use crate::config::FieldConfig;

pub use vocab::geometry::{wrap_angle, Vec2};

/// A wall segment (goal frames); walls around the field are the axis-aligned box of `Field`.
#[derive(Debug, Clone, Copy)]
pub struct Segment {
    pub a: Vec2,
    pub b: Vec2,
}

impl Segment {
    /// The point of the segment closest to `p`.
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        let ab = self.b - self.a;
        let t = ((p - self.a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
        self.a + ab * t
    }
}

/// The field in the field frame: origin at the centre, x along the long axis.
#[derive(Debug, Clone)]
pub struct Field {
    pub config: FieldConfig,
    pub half_length: f64,
    pub half_width: f64,
    /// The walls at the outer edge of the boundary.
    pub wall_x: f64,
    pub wall_y: f64,
    /// Side walls and back walls of both goals.
    pub goal_walls: Vec<Segment>,
}

impl Field {
    pub fn new(config: &FieldConfig) -> Field {
        let half_length = config.length / 2.0;
        let half_width = config.width / 2.0;
        let mut goal_walls = Vec::new();
        for side in [1.0, -1.0] {
            let line = side * half_length;
            let back = side * (half_length + config.goal_depth);
            let post = config.goal_width / 2.0;
            for y in [post, -post] {
                goal_walls.push(Segment {
                    a: Vec2::new(line, y),
                    b: Vec2::new(back, y),
                });
            }
            goal_walls.push(Segment {
                a: Vec2::new(back, -post),
                b: Vec2::new(back, post),
            });
        }
        Field {
            config: config.clone(),
            half_length,
            half_width,
            wall_x: half_length + config.boundary_width,
            wall_y: half_width + config.boundary_width,
            goal_walls,
        }
    }

    /// Inside the playing area (the lines belong to it), shrunk by `margin`.
    pub fn in_playing_area(&self, p: Vec2, margin: f64) -> bool {
        self.config.in_playing_area(p.x, p.y, margin)
    }

    /// Inside the walls, with room for a body of `radius`.
    pub fn inside_walls(&self, p: Vec2, radius: f64) -> bool {
        p.x.abs() <= self.wall_x - radius && p.y.abs() <= self.wall_y - radius
    }

    /// Inside the goal on the side of sign `side` (+1: positive x): behind the goal line,
    /// between the posts.
    pub fn in_goal(&self, p: Vec2, side: f64) -> bool {
        self.config.in_goal(p.x, p.y, side)
    }

    /// Inside the penalty area on the side of sign `side`, grown by `margin`.
    pub fn in_penalty_area(&self, p: Vec2, side: f64, margin: f64) -> bool {
        self.config.in_penalty_area(p.x, p.y, side, margin)
    }
}

/// `(sin x, cos x)`, cheaply for the small angles a robot turns in one physics step (the Taylor
/// series to x^7 is exact to the last bit below 0.05 rad), through libm otherwise.
pub fn small_angle_sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 0.05 {
        return x.sin_cos();
    }
    let x2 = x * x;
    let sin = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0)));
    let cos = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0)));
    (sin, cos)
}

/// `v` rotated by the angle whose cosine and sine are given.
pub fn rotate(v: Vec2, cos: f64, sin: f64) -> Vec2 {
    Vec2::new(cos * v.x - sin * v.y, sin * v.x + cos * v.y)
}

/// Contact between a robot and a round body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeContact {
    /// Unit normal from the robot towards the body, field frame.
    pub normal: Vec2,
    /// How far the body reaches into the robot (positive when they overlap).
    pub depth: f64,
    /// The contact is on the flat front (kicker and dribbler).
    pub on_front: bool,
    /// Where on the robot, robot frame.
    pub local_point: Vec2,
}

/// The robot's shape: a circle of `radius` cut by a chord at `front` in front of the centre.
#[derive(Debug, Clone, Copy)]
pub struct RobotShape {
    pub radius: f64,
    pub front: f64,
    /// Half the length of the flat front.
    pub half_front_width: f64,
}

impl RobotShape {
    pub fn new(radius: f64, front: f64) -> RobotShape {
        RobotShape {
            radius,
            front,
            half_front_width: (radius * radius - front * front).sqrt(),
        }
    }

    /// The point of the shape's boundary nearest to `q` (robot frame), and whether it is on the
    /// flat front.
    fn nearest_boundary_point(&self, q: Vec2) -> (Vec2, bool) {
        let h = self.half_front_width;
        if q.x >= self.front && q.y.abs() <= h {
            return (Vec2::new(self.front, q.y), true);
        }
        let n = q.norm();
        let on_arc = if n > 1e-12 {
            q * (self.radius / n)
        } else {
            Vec2::new(-self.radius, 0.0)
        };
        if on_arc.x > self.front {
            // The arc point was cut away: the nearest point is a corner of the flat front.
            (Vec2::new(self.front, h.copysign(q.y)), true)
        } else {
            (on_arc, false)
        }
    }

    fn contains(&self, q: Vec2) -> bool {
        q.x <= self.front && q.norm_squared() <= self.radius * self.radius
    }

    /// Contact with a circle of `body_radius` at `point`, both in the field frame, for a robot at
    /// `position` with heading given by `cos`, `sin`. `None` when apart by more than `slack`.
    pub fn contact(
        &self,
        position: Vec2,
        cos: f64,
        sin: f64,
        point: Vec2,
        body_radius: f64,
        slack: f64,
    ) -> Option<ShapeContact> {
        let d = point - position;
        let reach = self.radius + body_radius + slack;
        if d.norm_squared() > reach * reach {
            return None;
        }
        let q = rotate(d, cos, -sin);
        let (b, on_front) = self.nearest_boundary_point(q);
        let gap = q - b;
        let dist = gap.norm();
        let inside = self.contains(q);
        let (local_normal, depth) = if inside {
            // The centre is inside the robot: push out through the nearest boundary point.
            let n = if dist > 1e-12 {
                -gap / dist
            } else {
                b.normalize()
            };
            (n, body_radius + dist)
        } else {
            (gap / dist.max(1e-12), body_radius - dist)
        };
        if depth < -slack {
            return None;
        }
        Some(ShapeContact {
            normal: rotate(local_normal, cos, sin),
            depth,
            on_front,
            local_point: b,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_stays_in_half_open_interval() {
        use std::f64::consts::PI;
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI + 0.1) - (-PI + 0.1)).abs() < 1e-9);
        assert!((wrap_angle(-0.2) + 0.2).abs() < 1e-12);
    }

    #[test]
    fn small_angle_sin_cos_matches_libm() {
        for k in -200..=200 {
            let x = k as f64 * 0.0005;
            let (s, c) = small_angle_sin_cos(x);
            assert!(
                (s - x.sin()).abs() < 1e-16 && (c - x.cos()).abs() < 1e-16,
                "{x}"
            );
        }
    }

    #[test]
    fn ball_in_front_touches_the_flat_side() {
        let shape = RobotShape::new(0.09, 0.073);
        let c = shape
            .contact(
                Vec2::zeros(),
                1.0,
                0.0,
                Vec2::new(0.073 + 0.02, 0.0),
                0.0215,
                0.0,
            )
            .expect("overlapping");
        assert!(c.on_front);
        assert!((c.depth - 0.0015).abs() < 1e-12);
        assert!((c.normal - Vec2::new(1.0, 0.0)).norm() < 1e-12);
        // The same distance behind the robot is no contact: the back is round, at 0.09.
        assert!(shape
            .contact(Vec2::zeros(), 1.0, 0.0, Vec2::new(-0.093, 0.0), 0.0215, 0.0)
            .map(|c| !c.on_front && c.depth > 0.0)
            .unwrap_or(false));
        assert!(shape
            .contact(Vec2::zeros(), 1.0, 0.0, Vec2::new(-0.12, 0.0), 0.0215, 0.0)
            .is_none());
    }

    #[test]
    fn contact_follows_the_heading() {
        let shape = RobotShape::new(0.09, 0.073);
        let (s, c) = std::f64::consts::FRAC_PI_2.sin_cos();
        // Facing +y: the front is at +y.
        let contact = shape
            .contact(Vec2::new(1.0, 1.0), c, s, Vec2::new(1.0, 1.09), 0.0215, 0.0)
            .expect("touching");
        assert!(contact.on_front);
        assert!((contact.normal - Vec2::new(0.0, 1.0)).norm() < 1e-9);
    }
}
