//! Skill plugins: `pd_move` (the paper's baseline), `trajectory_move` (time-optimal), `stop`,
//! `halt`, `kick`, `get_ball`, `dribble`, `intercept`. `register` adds them to a registry by name.

pub mod ball_skills;
pub mod basic;
pub mod dribble;
pub mod kick;
pub mod pd_move;
pub mod trajectory_move;

use engine::skill::SkillRegistry;

/// Adds every skill of this crate to `registry`.
pub fn register(registry: &mut SkillRegistry) {
    registry.register("pd_move", pd_move::PdMove::factory);
    registry.register("trajectory_move", trajectory_move::TrajectoryMove::factory);
    registry.register("stop", basic::Stop::factory);
    registry.register("halt", basic::Halt::factory);
    registry.register("kick", kick::Kick::factory);
    registry.register("get_ball", ball_skills::GetBall::factory);
    registry.register("dribble", dribble::Dribble::factory);
    registry.register("intercept", ball_skills::Intercept::factory);
}
