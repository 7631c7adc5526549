//! Skill plugins: `pd_move` (the paper's baseline), `trajectory_move` (time-optimal), `gp_move`
//! (the learned policy), `velocity` (a given command), `stop`, `halt`, `kick`, `get_ball`,
//! `dribble`, `intercept`. Their commands are one enum, [`SkillCommand`]; `register` adds their
//! factories to a registry under the names the commands carry.

pub mod ball_skills;
pub mod basic;
pub mod command;
pub mod dribble;
pub mod gp_move;
pub mod kick;
pub mod pd_move;
pub mod policy_files;
pub mod policy_store;
pub mod settle;
pub mod trajectory_move;

use std::sync::Arc;

pub use command::{MoveSkill, NoParams, SkillCommand};

/// The registry of this crate's skills.
pub type SkillRegistry = engine::skill::SkillRegistry<SkillCommand>;

/// Every skill of this crate; `gp_move` reads its policies through a store of its own (default
/// file `policies/move.ron`).
pub fn registry() -> SkillRegistry {
    registry_with(policy_store::PolicyStore::default())
}

/// Every skill, `gp_move` sharing `store` (which the caller also tells about `POLICY`).
pub fn registry_with(store: policy_store::PolicyStore) -> SkillRegistry {
    let mut registry = engine::skill::skill_registry();
    registry.register("gp_move", Arc::new(gp_move::GpMove::factory(store)));
    registry.register("velocity", Arc::new(basic::Velocity::factory));
    registry.register("pd_move", Arc::new(pd_move::PdMove::factory));
    registry.register(
        "trajectory_move",
        Arc::new(trajectory_move::TrajectoryMove::factory),
    );
    registry.register("stop", Arc::new(basic::Stop::factory));
    registry.register("halt", Arc::new(basic::Halt::factory));
    registry.register("kick", Arc::new(kick::Kick::factory));
    registry.register("get_ball", Arc::new(ball_skills::GetBall::factory));
    registry.register("dribble", Arc::new(dribble::Dribble::factory));
    registry.register("intercept", Arc::new(ball_skills::Intercept::factory));
    registry
}
