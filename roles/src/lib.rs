//! Role plugins: `goalie`, `defender`, `attacker`, `supporter`, `waiter`, `ball_placer`. `register` adds them to a registry by name.

pub mod ball_placer;
pub mod field_player;
pub mod goalie;
pub mod waiter;

use engine::role::RoleRegistry;

/// Adds every role of this crate to `registry`.
pub fn register(registry: &mut RoleRegistry) {
    registry.register("waiter", waiter::Waiter::factory);
    registry.register("goalie", goalie::Goalie::factory);
    registry.register("defender", field_player::Defender::factory);
    registry.register("attacker", field_player::Attacker::factory);
    registry.register("supporter", field_player::Supporter::factory);
    registry.register("ball_placer", ball_placer::BallPlacer::factory);
}
