//! Building a team from its parts: the skills (their `gp_move` reading policies through the
//! team's store), the roles (the trainer's samples to a sink), the playbook, and, as an LCM
//! node, the store told about every `POLICY` announcement. [`team_node`] makes the whole node
//! from a team file's setup: `stp ai` and `stp match` both use it.

use engine::node::{NodeError, TeamNode};
use engine::playbook::PlayError;
use engine::team::TeamError;
use skills::policy_store::PolicyStore;
use skills::{MoveSkill, SkillCommand};

use crate::team_file::TeamSetup;
use crate::{Playbook, RoleSpec, SampleSink, Team, TeamConfig};

#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    #[error(transparent)]
    Plays(#[from] PlayError),
    #[error(transparent)]
    Team(#[from] TeamError),
    #[error(transparent)]
    Node(#[from] NodeError),
    #[error("{0}")]
    PolicyFolder(String),
}

/// The store a team's `gp_move` reads `policy` (None: the built-in policy) through; loaded
/// now when the team moves with `gp_move`, so its first frame does not pay for the parse.
pub fn policy_store(move_skill: MoveSkill, policy: Option<std::path::PathBuf>) -> PolicyStore {
    let store = PolicyStore::new(policy);
    if move_skill == MoveSkill::GpMove {
        // A policy that does not load is reported by the store when a move asks for it.
        let _ = store.preload();
    }
    store
}

/// The team node of `setup` with `config` (from `setup.team_config`, flags applied) on `lcm`:
/// its playbook, its policy, samples published on `SAMPLES`.
pub fn team_node(
    setup: &TeamSetup,
    config: TeamConfig,
    lcm: &lcm_rs::Lcm,
) -> Result<TeamNode<engine::team::Team<SkillCommand, RoleSpec>>, BuildError> {
    let store = policy_store(config.move_skill, setup.policy.clone());
    for dir in &setup.policy_dirs {
        store.allow_folder(dir).map_err(BuildError::PolicyFolder)?;
    }
    team_node_with_store(setup, config, &store, lcm)
}

/// [`team_node`] with a policy store of the caller's (the training field's trainers wait for
/// the first announced policy instead of taking the built-in one).
pub fn team_node_with_store(
    setup: &TeamSetup,
    config: TeamConfig,
    store: &PolicyStore,
    lcm: &lcm_rs::Lcm,
) -> Result<TeamNode<engine::team::Team<SkillCommand, RoleSpec>>, BuildError> {
    let playbook = setup.plays.as_ref().map(|p| p.load()).transpose()?;
    let samples = crate::policy_trainer::publish_samples(lcm.clone());
    let team = team(config, playbook, store, samples)?;
    Ok(node(team, store, lcm.clone())?)
}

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
) -> Result<TeamNode<engine::team::Team<SkillCommand, RoleSpec>>, NodeError> {
    let mut node = TeamNode::new(team, lcm)?;
    let store = store.clone();
    node.set_policy_listener(Box::new(move |m| store.announce_in_background(m)));
    Ok(node)
}
