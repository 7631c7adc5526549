//! `stp ai`: one team as an LCM node; `stp skill`: drive one robot of a running team.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use engine::node::TeamNode;
use engine::skill::SkillRegistry;
use engine::team::{Team, TeamConfig};
use engine::world::TeamColor;
use msgs::stp::SkillRequest;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ColorArg {
    Yellow,
    Blue,
}

impl From<ColorArg> for TeamColor {
    fn from(c: ColorArg) -> TeamColor {
        match c {
            ColorArg::Yellow => TeamColor::Yellow,
            ColorArg::Blue => TeamColor::Blue,
        }
    }
}

#[derive(Debug, Args)]
pub struct AiArgs {
    /// The team this node plays.
    #[arg(long, value_enum)]
    pub team: ColorArg,
    /// LCM URL.
    #[arg(long, default_value = crate::DEFAULT_URL)]
    pub url: String,
    /// What a robot with nothing to do runs.
    #[arg(long, default_value = "halt")]
    pub idle_skill: String,
    /// The move skill the roles use.
    #[arg(long, default_value = "pd_move")]
    pub move_skill: String,
    /// A folder of Lua plays; without it the robots only follow skill requests.
    #[arg(long)]
    pub plays: Option<std::path::PathBuf>,
    /// Reload a play file when it changes.
    #[arg(long)]
    pub watch: bool,
    /// gp_move's policy file (a `POLICY` announcement replaces it while running).
    #[arg(long, default_value = skills::policy_store::DEFAULT_POLICY)]
    pub policy: std::path::PathBuf,
}

/// Every skill the program knows (`gp_move` with the default policy file).
pub fn registry() -> SkillRegistry {
    registry_with(&skills::policy_store::PolicyStore::default())
}

/// Every skill, `gp_move` reading its policies through `store`.
pub fn registry_with(store: &skills::policy_store::PolicyStore) -> SkillRegistry {
    let mut registry = SkillRegistry::default();
    skills::register_with(&mut registry, store.clone());
    registry
}

/// The policy store of a team: `policy` is gp_move's default file, parsed now when the team
/// moves with gp_move (before the game, not in its first frame; a failure is logged and
/// gp_move drives with pd_move).
pub fn team_policy_store(
    move_skill: &str,
    policy: Option<std::path::PathBuf>,
) -> skills::policy_store::PolicyStore {
    let store = skills::policy_store::PolicyStore::new(policy);
    if move_skill == "gp_move" {
        let _ = store.preload();
    }
    store
}

/// Every role, `policy_trainer` reading policies through `store`.
pub fn role_registry_with(store: &skills::policy_store::PolicyStore) -> engine::role::RoleRegistry {
    let mut registry = engine::role::RoleRegistry::default();
    roles::register_with(&mut registry, store.clone());
    registry
}

pub fn run_ai(args: &AiArgs) -> Result<()> {
    let mut config = TeamConfig::new(args.team.into());
    config.idle_skill = args.idle_skill.clone();
    config.move_skill = args.move_skill.clone();
    registry()
        .create(
            &config.move_skill,
            &engine::skill::MoveParams {
                target: engine::geometry::Pose::default(),
                max_speed: None,
            }
            .to_value(),
        )
        .context("--move-skill")?;
    let store = team_policy_store(&config.move_skill, Some(args.policy.clone()));
    let mut team = Team::new(config, registry_with(&store), role_registry_with(&store))?;
    if let Some(dir) = &args.plays {
        let playbook = engine::playbook::Playbook::load_dir(dir)?;
        eprintln!("stp ai: plays {}", playbook.play_names().join(", "));
        team.set_playbook(playbook);
    }
    let lcm = lcm_rs::Lcm::new(&args.url)?;
    let mut node = TeamNode::new(team, lcm).context("starting the team")?;
    node.set_policy_listener(Box::new(move |m| store.announce(m)));
    eprintln!(
        "stp ai: {} team on {} (skills: {})",
        TeamColor::from(args.team).name(),
        args.url,
        registry().names().join(", ")
    );
    let stop = Arc::new(AtomicBool::new(false));
    if args.watch {
        node.set_watch(std::time::Duration::from_millis(500));
    }
    node.run(&stop)?;
    Ok(())
}

#[derive(Debug, Args)]
pub struct SkillArgs {
    #[arg(long, value_enum)]
    pub team: ColorArg,
    /// Robot id.
    #[arg(long)]
    pub robot: i32,
    /// Skill name (see `stp ai`'s start line), e.g. pd_move.
    #[arg(long, required_unless_present = "release")]
    pub skill: Option<String>,
    /// The skill's parameters in RON, e.g. "(target: (x: 1.0, y: 0.5, theta: 0.0))".
    #[arg(long, default_value = "")]
    pub params: String,
    /// Hand the robot back to its play.
    #[arg(long)]
    pub release: bool,
    #[arg(long, default_value = crate::DEFAULT_URL)]
    pub url: String,
}

pub fn run_skill(args: &SkillArgs) -> Result<()> {
    let skill = args.skill.clone().unwrap_or_default();
    if !args.release {
        // Check here what the team would refuse, so the mistake is reported where it was made.
        let params: ron::Value = if args.params.trim().is_empty() {
            ron::Value::Unit
        } else {
            ron::from_str(&args.params).with_context(|| format!("--params {:?}", args.params))?
        };
        registry().create(&skill, &params)?;
    }
    let request = SkillRequest {
        request_id: std::process::id() as i64,
        team: TeamColor::from(args.team).wire(),
        robot_id: args.robot,
        release: args.release,
        skill,
        parameters: args.params.clone(),
    };
    let lcm = lcm_rs::Lcm::new(&args.url)?;
    lcm.publish_message(msgs::channels::SKILL_REQUEST, &request)?;
    Ok(())
}
