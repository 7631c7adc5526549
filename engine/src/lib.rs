//! The STP runtime: world model, skills, roles and plays, their registries, role assignment and
//! the control loop of one team.

pub mod arrivals;
pub mod assign;
pub mod ball_path;
pub mod draw;
pub mod field_message;
pub mod frame_check;
pub mod geometry;
pub mod guard;
pub mod lua_modules;
pub mod lua_vis;
pub mod lua_world;
pub mod node;
pub mod planner;
pub mod playbook;
pub mod registry;
pub mod role;
mod role_entry;
pub mod skill;
mod slot;
pub mod team;
pub mod tracker;
pub mod trajectory;
pub mod world;

pub mod test_world;
