//! Role plugins: `goalie`, `defender`, `attacker`, `supporter`, `waiter`, `ball_placer`,
//! `policy_trainer`, `kicker`, `receiver`. Their specs are one enum, [`RoleSpec`]; `registry_with` makes a registry of
//! their factories under the names the specs carry.

pub mod attacker;
pub mod ball_placer;
pub mod build;
pub mod field_player;
pub mod goalie;
pub mod lanes;
pub mod passing;
pub mod policy_trainer;
pub mod spec;
pub mod team_file;
pub mod waiter;

use std::sync::Arc;

use skills::SkillCommand;

pub use policy_trainer::SampleSink;
pub use spec::RoleSpec;

/// A role of this crate.
pub type Role = dyn engine::role::Role<SkillCommand, RoleSpec>;
/// The registry of this crate's roles.
pub type RoleRegistry = engine::role::RoleRegistry<SkillCommand, RoleSpec>;
/// A team with this crate's skills and roles.
pub type Team = engine::team::Team<SkillCommand, RoleSpec>;
/// Its configuration.
pub type TeamConfig = engine::team::TeamConfig<SkillCommand>;
/// It as an LCM node.
pub type TeamNode = engine::node::TeamNode<engine::team::Team<SkillCommand, RoleSpec>>;
/// Its playbook.
pub type Playbook = engine::playbook::Playbook<RoleSpec>;
/// The context a role of this crate decides in.
pub type RoleContext<'a> = engine::role::RoleContext<'a, SkillCommand>;

/// Every role; `policy_trainer` reads policies through `store` (shared with the team's
/// `gp_move`) and hands its samples to `samples`.
pub fn registry_with(
    store: skills::policy_store::PolicyStore,
    samples: SampleSink,
) -> RoleRegistry {
    let mut registry = engine::role::role_registry();
    registry.register(
        "policy_trainer",
        Arc::new(policy_trainer::PolicyTrainer::factory(store, samples)),
    );
    registry.register("waiter", Arc::new(waiter::Waiter::factory));
    registry.register("goalie", Arc::new(goalie::Goalie::factory));
    registry.register("defender", Arc::new(field_player::Defender::factory));
    registry.register("attacker", Arc::new(attacker::Attacker::factory));
    registry.register("supporter", Arc::new(field_player::Supporter::factory));
    registry.register("ball_placer", Arc::new(ball_placer::BallPlacer::factory));
    registry.register("kicker", Arc::new(passing::Kicker::factory));
    registry.register("receiver", Arc::new(passing::Receiver::factory));
    registry
}

/// Every role, the trainer's samples dropped (a game has no trainer).
pub fn registry() -> RoleRegistry {
    registry_with(
        skills::policy_store::PolicyStore::default(),
        policy_trainer::discard_samples(),
    )
}
