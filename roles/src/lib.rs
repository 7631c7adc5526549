//! Role plugins. `register` adds them to a registry by name.

pub mod waiter;

use engine::role::RoleRegistry;

/// Adds every role of this crate to `registry`.
pub fn register(registry: &mut RoleRegistry) {
    registry.register("waiter", waiter::Waiter::factory);
}
