//! Role plugins: `goalie`, `defender`, `attacker`, `supporter`, `waiter`, `ball_placer`, `policy_trainer`. `register` adds them to a registry by name.

pub mod ball_placer;
pub mod field_player;
pub mod goalie;
pub mod policy_trainer;
pub mod waiter;

use engine::role::RoleRegistry;

/// Adds every role of this crate to `registry`; `policy_trainer` reads policies through a
/// store of its own.
pub fn register(registry: &mut RoleRegistry) {
    register_with(registry, skills::policy_store::PolicyStore::default());
}

/// Adds every role, `policy_trainer` sharing `store` with the team's `gp_move`.
pub fn register_with(registry: &mut RoleRegistry, store: skills::policy_store::PolicyStore) {
    registry.register(
        "policy_trainer",
        policy_trainer::PolicyTrainer::factory(store),
    );
    registry.register("waiter", waiter::Waiter::factory);
    registry.register("goalie", goalie::Goalie::factory);
    registry.register("defender", field_player::Defender::factory);
    registry.register("attacker", field_player::Attacker::factory);
    registry.register("supporter", field_player::Supporter::factory);
    registry.register("ball_placer", ball_placer::BallPlacer::factory);
}
