//! The STP runtime: world model, skills, roles and plays, their registries, role assignment and
//! the control loop of one team.

pub mod geometry;
pub mod skill;
pub mod tracker;
pub mod trajectory;
pub mod world;
