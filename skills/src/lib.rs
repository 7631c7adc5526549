//! Skill plugins: `pd_move` (the paper's baseline), `trajectory_move` (time-optimal), `gp_move`
//! (the learned policy), `velocity` (a given command), `stop`, `halt`, `kick`, `get_ball`,
//! `dribble`, `intercept`. `register` adds them to a registry by name.

pub mod ball_skills;
pub mod basic;
pub mod dribble;
pub mod gp_move;
pub mod kick;
pub mod pd_move;
pub mod policy_store;
pub mod trajectory_move;

use engine::skill::SkillRegistry;

/// Adds every skill of this crate to `registry`; `gp_move` reads its policies through a store
/// of its own (default file `policies/move.ron`).
pub fn register(registry: &mut SkillRegistry) {
    register_with(registry, policy_store::PolicyStore::default());
}

/// Adds every skill, `gp_move` sharing `store` (which the caller also tells about `POLICY`).
pub fn register_with(registry: &mut SkillRegistry, store: policy_store::PolicyStore) {
    registry.register("gp_move", gp_move::GpMove::factory(store));
    registry.register("velocity", basic::Velocity::factory);
    registry.register("pd_move", pd_move::PdMove::factory);
    registry.register("trajectory_move", trajectory_move::TrajectoryMove::factory);
    registry.register("stop", basic::Stop::factory);
    registry.register("halt", basic::Halt::factory);
    registry.register("kick", kick::Kick::factory);
    registry.register("get_ball", ball_skills::GetBall::factory);
    registry.register("dribble", dribble::Dribble::factory);
    registry.register("intercept", ball_skills::Intercept::factory);
}
