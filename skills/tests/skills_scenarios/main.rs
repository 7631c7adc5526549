//! The skills crate's scenario and integration tests, one binary (each test binary links the whole
//! stack: one instead of 6 saves most of their build time).

mod support;

mod ball_skills;
mod gp_move;
mod kick;
mod moves;
mod straight_moves;
mod team_over_lcm;
