//! A team with every skill and role of the program, for the game tests and the benchmark.
#![allow(dead_code)]

use engine::playbook::Playbook;
use engine::role::RoleRegistry;
use engine::skill::SkillRegistry;
use engine::team::{Team, TeamConfig};
use engine::world::TeamColor;

/// A team with the shipped playbook, or with `play` (Lua source) alone.
pub fn team_with(color: TeamColor, play: Option<&str>) -> Team {
    team_moving_with(color, play, "pd_move")
}

/// The same with another move skill (`gp_move` reads the shipped `policies/move.ron`).
pub fn team_moving_with(color: TeamColor, play: Option<&str>, move_skill: &str) -> Team {
    // One store for every team made here, so the policy file is parsed once per process.
    static STORE: std::sync::OnceLock<skills::policy_store::PolicyStore> =
        std::sync::OnceLock::new();
    let store = STORE
        .get_or_init(|| {
            skills::policy_store::PolicyStore::new(Some(
                concat!(env!("CARGO_MANIFEST_DIR"), "/../policies/move.ron").into(),
            ))
        })
        .clone();
    if move_skill == "gp_move" {
        store.preload().expect("policies/move.ron");
    }
    let mut skills = SkillRegistry::default();
    skills::register_with(&mut skills, store.clone());
    let mut roles = RoleRegistry::default();
    roles::register_with(&mut roles, store);
    let mut config = TeamConfig::new(color);
    config.move_skill = move_skill.into();
    let mut team = Team::new(config, skills, roles).expect("team");
    let playbook = match play {
        Some(source) => Playbook::from_sources(&[("test.lua".into(), source.to_string())]),
        None => Playbook::load_dir(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../plays"
        ))),
    };
    team.set_playbook(playbook.expect("plays"));
    team
}
