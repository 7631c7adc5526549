//! A team with every skill and role of the program, for the game tests and the benchmark.
#![allow(dead_code)]

use engine::world::TeamColor;
use roles::{Playbook, Team, TeamConfig};
use skills::{MoveSkill, SkillCommand};

/// A team with the shipped playbook, or with `play` (Lua source) alone.
pub fn team_with(color: TeamColor, play: Option<&str>) -> Team {
    team_moving_with(color, play, MoveSkill::PdMove)
}

/// The same with another move skill (`gp_move` reads the shipped `policies/move.ron`).
pub fn team_moving_with(color: TeamColor, play: Option<&str>, move_skill: MoveSkill) -> Team {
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
    if move_skill == MoveSkill::GpMove {
        store.preload().expect("policies/move.ron");
    }
    let config = TeamConfig::new(color, SkillCommand::halt(), move_skill);
    let playbook = match play {
        Some(source) => Playbook::from_sources(&[("test.lua".into(), source.to_string())]),
        None => Playbook::load_dir(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../plays"
        ))),
    };
    roles::build::team(
        config,
        Some(playbook.expect("plays")),
        &store,
        roles::policy_trainer::discard_samples(),
    )
    .expect("team")
}
