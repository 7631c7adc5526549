//! Building a team from its parts: the skills (their `gp_move` reading policies through the
//! team's store), the roles (the trainer's samples to a sink), the playbook, and, as an LCM
//! node, the store told about every `POLICY` announcement.

use engine::node::{NodeError, TeamNode};
use engine::team::TeamError;
use skills::policy_store::PolicyStore;
use skills::SkillCommand;

use crate::{Playbook, RoleSpec, SampleSink, Team, TeamConfig};

/// A team with every skill and role of this crate and of `skills`.
pub fn team(
    config: TeamConfig,
    playbook: Option<Playbook>,
    store: &PolicyStore,
    samples: SampleSink,
) -> Result<Team, TeamError> {
    let mut team = Team::new(
        config,
        skills::registry_with(store.clone()),
        crate::registry_with(store.clone(), samples),
    )?;
    if let Some(book) = playbook {
        team.set_playbook(book);
    }
    Ok(team)
}

/// `team` as an LCM node on `lcm`; `POLICY` announcements reach `store`.
pub fn node(
    team: Team,
    store: &PolicyStore,
    lcm: lcm_rs::Lcm,
) -> Result<TeamNode<SkillCommand, RoleSpec>, NodeError> {
    let mut node = TeamNode::new(team, lcm)?;
    let store = store.clone();
    node.set_policy_listener(Box::new(move |m| store.announce(m)));
    Ok(node)
}
