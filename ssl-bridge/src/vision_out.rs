//! A merged view as the project's `vision_frame` for `VISION`: the capture and send times of the
//! camera frame that made it (the vision clock, s, counted from `origin`; the capture's wall
//! clock in `capture_time_us`), every robot a fresh camera sees (not seen at
//! this moment: listed where it was last, `visible` false, for the tracker to predict), the ball
//! when a camera saw it. Velocities stay zero: the team's tracker estimates them.

use msgs::stp::{Pose2d, VisionFrame, VisionRobot};

use crate::camera_merge::Merged;

pub fn vision_frame(view: &Merged, frame_number: i64, origin: f64) -> VisionFrame {
    let robots: Vec<VisionRobot> = view
        .robots
        .iter()
        .map(|r| VisionRobot {
            team: r.team.wire(),
            id: r.id as i32,
            visible: r.seen,
            pose: Pose2d {
                x: r.pose.x,
                y: r.pose.y,
                theta: r.pose.theta,
            },
            velocity: Default::default(),
        })
        .collect();
    VisionFrame {
        frame_number,
        sim_time: view.capture - origin,
        send_time: view.sent - origin,
        capture_time_us: (view.capture * 1e6) as i64,
        referee_frame: 0,
        ball_visible: view.ball.is_some(),
        ball_position: view.ball.unwrap_or([0.0; 3]),
        ball_velocity: [0.0; 3],
        num_robots: robots.len() as i32,
        robots,
    }
}

/// `field` as a `FIELD` message.
pub fn field_geometry(field: &vocab::FieldConfig) -> msgs::stp::FieldGeometry {
    msgs::stp::FieldGeometry {
        name: field.name.clone(),
        length: field.length,
        width: field.width,
        boundary_width: field.boundary_width,
        goal_width: field.goal_width,
        goal_depth: field.goal_depth,
        goal_height: field.goal_height,
        penalty_area_depth: field.penalty_area_depth,
        penalty_area_width: field.penalty_area_width,
        center_circle_radius: field.center_circle_radius,
    }
}
