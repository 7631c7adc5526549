//! Geometry for the engine, skills and roles: the shared vocabulary's (`vocab::geometry`).

pub use vocab::geometry::{to_field_frame, to_robot_frame, wrap_angle, Pose, Vec2};
