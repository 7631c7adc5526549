//! The STP runtime: world model, skills, roles and plays, their registries, role assignment and
//! the control loop of one team.

pub mod arrivals;
pub mod assign;
pub mod geometry;
pub mod node;
pub mod playbook;
pub mod role;
pub mod skill;
pub mod team;
pub mod tracker;
pub mod trajectory;
pub mod world;
