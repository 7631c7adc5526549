//! A team with every skill and role of the program, for the game tests and the benchmark.
#![allow(dead_code)]

use engine::playbook::Playbook;
use engine::role::RoleRegistry;
use engine::skill::SkillRegistry;
use engine::team::{Team, TeamConfig};
use engine::world::TeamColor;

/// A team with the shipped playbook, or with `play` (Lua source) alone.
pub fn team_with(color: TeamColor, play: Option<&str>) -> Team {
    let mut skills = SkillRegistry::default();
    skills::register(&mut skills);
    let mut roles = RoleRegistry::default();
    roles::register(&mut roles);
    let mut team = Team::new(TeamConfig::new(color), skills, roles).expect("team");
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
