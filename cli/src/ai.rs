//! `stp ai`: one team as an LCM node; `stp skill`: drive one robot of a running team.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use engine::skill::Command;
use engine::world::TeamColor;
use msgs::stp::SkillRequest;
use skills::{MoveSkill, SkillCommand};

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

/// A skill command without parameters, by name (`--idle-skill`).
fn idle_command(name: &str) -> Result<SkillCommand, String> {
    SkillCommand::parse(name, "").map_err(|e| e.to_string())
}

#[derive(Debug, Args)]
pub struct AiArgs {
    /// The team this node plays.
    #[arg(long, value_enum)]
    pub team: ColorArg,
    /// LCM URL.
    #[arg(long, default_value = crate::DEFAULT_URL)]
    pub url: String,
    /// What a robot with nothing to do runs (a skill without parameters: halt, intercept).
    #[arg(long, default_value = "halt", value_parser = idle_command)]
    pub idle_skill: SkillCommand,
    /// A team file (`configs/team_default.ron`: playbook, move skill, policy, field, robot); the
    /// flags below override what it says.
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
    /// The move skill the roles use: pd_move (default), trajectory_move or gp_move.
    #[arg(long)]
    pub move_skill: Option<MoveSkill>,
    /// A folder of Lua plays; without it (and without --config) the robots only follow skill
    /// requests.
    #[arg(long)]
    pub plays: Option<std::path::PathBuf>,
    /// Reload a play file when it changes.
    #[arg(long)]
    pub watch: bool,
    /// When the standard input closes, stop and write the team's time-to-position figures here
    /// as JSON (how `stp match --url udpm://...` ends its teams).
    #[arg(long)]
    pub report: Option<std::path::PathBuf>,
    /// gp_move's policy file (default: the shipped policy, built in); a `POLICY` announcement
    /// replaces it while running.
    #[arg(long)]
    pub policy: Option<std::path::PathBuf>,
    /// A folder `POLICY` announcements may name files in (repeatable); the policy file's own
    /// folder always is one. Announced files elsewhere are refused.
    #[arg(long = "policy-dir")]
    pub policy_dirs: Vec<std::path::PathBuf>,
}

pub fn run_ai(args: &AiArgs) -> Result<()> {
    let mut setup = match &args.config {
        Some(path) => roles::team_file::read(path).map_err(anyhow::Error::msg)?,
        None => roles::team_file::TeamSetup::bare(MoveSkill::PdMove),
    };
    // The flags override the file.
    if let Some(move_skill) = args.move_skill {
        setup.move_skill = move_skill;
    }
    if let Some(policy) = &args.policy {
        setup.policy = Some(policy.clone());
    }
    setup.policy_dirs.extend(args.policy_dirs.iter().cloned());
    if let Some(dir) = &args.plays {
        setup.plays = Some(roles::team_file::Plays::Folder(dir.clone()));
    }
    // Without a file, or a file naming none: Division B and the built-in robot.
    let config = setup.team_config(
        args.team.into(),
        args.idle_skill.clone(),
        &vocab::FieldConfig::division_b(),
        vocab::robot::builtin(),
    );
    let lcm = lcm_rs::Lcm::new(&args.url)?;
    let mut node = roles::build::team_node(&setup, config, &lcm).context("starting the team")?;
    if let Some(book) = node.team().playbook() {
        eprintln!("stp ai: plays {}", book.play_names().join(", "));
    }
    eprintln!(
        "stp ai: {} team on {} (skills: {})",
        TeamColor::from(args.team).name(),
        args.url,
        SkillCommand::skill_names().join(", ")
    );
    let stop = Arc::new(AtomicBool::new(false));
    crate::interrupt::forward_to(stop.clone());
    if args.watch {
        node.set_watch(std::time::Duration::from_millis(500));
    }
    if args.report.is_some() {
        let stop = stop.clone();
        std::thread::spawn(move || {
            // Whatever arrives on the input is ignored; its end is the signal.
            let _ = std::io::copy(&mut std::io::stdin().lock(), &mut std::io::sink());
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
        });
    }
    node.run(&stop)?;
    if let Some(path) = &args.report {
        let text = serde_json::to_string_pretty(&node.team().arrivals())?;
        std::fs::write(path, text).with_context(|| format!("{}", path.display()))?;
    }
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
        SkillCommand::parse(&skill, &args.params)?;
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
