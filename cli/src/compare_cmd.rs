//! `stp compare`: the move skills side by side. Every skill drives the same held-out set of
//! start/target pairs in each profile (`ideal` without noise, `wheels` with realistic vision;
//! `compare_moves`), and the figures per profile and skill go to tables and JSON; then
//! six-a-side matches, one team on `pd_move` and the other on `gp_move` (the same playbook), the
//! colours swapped, over several seeds, and what they say about who is better
//! (`compare_matches`).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;

use crate::compare_matches::{play_matches, summary, MatchPlan};
use crate::compare_moves::run_moves;

impl CompareArgs {
    /// Every argument at its command-line default (what `stp.compare{}` starts from, so the
    /// command and the script compare alike).
    pub fn defaults() -> CompareArgs {
        #[derive(clap::Parser)]
        struct Only {
            #[command(flatten)]
            args: CompareArgs,
        }
        <Only as clap::Parser>::parse_from(["compare"]).args
    }
}

#[derive(Debug, Args, Clone)]
pub struct CompareArgs {
    /// Start/target pairs per profile (the same for every skill).
    #[arg(long, default_value_t = 200)]
    pub moves: usize,
    /// Draws the pairs (keep it apart from the training and evaluation seeds).
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
    /// gp_move's policy file (default: the shipped policy, built in).
    #[arg(long, default_value = skills::policy_store::BUILTIN_POLICY, hide_default_value = true)]
    pub policy: PathBuf,
    /// The skills, comma separated.
    #[arg(
        long,
        default_value = "pd_move,trajectory_move,gp_move",
        value_delimiter = ','
    )]
    pub skills: Vec<skills::MoveSkill>,
    /// Matches per colour assignment (seeds 1..=N, so 2N matches); 0: no matches. 10: the 20
    /// matches a 95 % interval needs to say something.
    #[arg(long, default_value_t = 10)]
    pub matches: u64,
    /// Length of each match, simulated minutes.
    #[arg(long, default_value_t = 3.0)]
    pub minutes: f64,
    /// Team configs of the two sides.
    #[arg(long, default_value = "configs/team_default.ron")]
    pub pd_team: PathBuf,
    #[arg(long, default_value = "configs/team_gp.ron")]
    pub gp_team: PathBuf,
    /// Write everything here as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// The robot driven in the moves, a robot file (default: the built-in robot): a variant
    /// such as `configs/robots/heavy.ron` (`trajectory_move` and `gp_move` plan with its spec).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// The realism profile of the `wheels` moves.
    #[arg(long, default_value = "realistic")]
    pub realism: String,
    /// The robot models the moves run on, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "ideal,wheels")]
    pub models: Vec<crate::sim_cmd::ModelArg>,
}

pub fn compare(args: &CompareArgs) -> Result<serde_json::Value> {
    let builtin = args.policy == Path::new(skills::policy_store::BUILTIN_POLICY);
    if !builtin && !args.policy.exists() && args.skills.contains(&skills::MoveSkill::GpMove) {
        anyhow::bail!(
            "{}: no policy file (train one with `stp train`, or pass --policy)",
            args.policy.display()
        );
    }
    let store = skills::policy_store::PolicyStore::new(Some(args.policy.clone()));
    if let (Err(e), _) = store.get(None) {
        anyhow::bail!("{e}");
    }
    let registry = skills::registry_with(store.clone());
    let clock = Instant::now();
    // The policy's base law alone, as a row of its own beside gp_move: the ablation of what
    // the GP correction adds.
    let base_law = match (
        &store.get(None).0,
        args.skills.contains(&skills::MoveSkill::GpMove),
    ) {
        (Ok(policy), true) => train::evaluation::base_law_of(policy)?.map(|base| {
            store.insert(
                Path::new(crate::compare_moves::BASE_LAW_POLICY),
                Arc::new(base),
            );
        }),
        _ => None,
    };
    let robot = match &args.robot {
        Some(path) => {
            let text = vocab::read_config_file(path)
                .with_context(|| format!("reading {}", path.display()))?;
            Some(Arc::new(
                vocab::RobotConfig::from_ron(&path.display().to_string(), &text)
                    .map_err(anyhow::Error::msg)?,
            ))
        }
        None => None,
    };
    let plan = crate::compare_moves::MovePlan {
        skills: &args.skills,
        base_law: base_law.is_some(),
        moves: args.moves,
        seed: args.seed,
        robot,
        realism: &args.realism,
        models: args.models.iter().map(|m| (*m).into()).collect(),
    };
    let results = run_moves(&plan, &registry)?;
    let moves_wall_s = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let matches = play_matches(&MatchPlan {
        seeds: args.matches,
        minutes: args.minutes,
        pd_team: &args.pd_team,
        gp_team: &args.gp_team,
    })?;
    let matches_wall_s = clock.elapsed().as_secs_f64();
    Ok(json!({
        "moves_seed": args.seed,
        "policy": args.policy.display().to_string(),
        "robot": args.robot.as_ref().map(|p| p.display().to_string()),
        "realism": args.realism,
        "results": results,
        "match_summary": summary(&matches),
        "matches": matches,
        "wall_seconds": { "moves": moves_wall_s, "matches": matches_wall_s },
        "version": env!("CARGO_PKG_VERSION"),
    }))
}

/// The comparison as tables: the moves' times, their paths, then the matches.
pub fn table(report: &serde_json::Value) -> String {
    let rows = report["results"].as_array().map_or(&[][..], Vec::as_slice);
    let matches = report["matches"].as_array().map_or(&[][..], Vec::as_slice);
    let mut out = crate::compare_moves::tables(rows);
    if !matches.is_empty() {
        out += "\n";
        out += &crate::compare_matches::table(matches, &report["match_summary"]);
    }
    out
}

pub fn run(args: &CompareArgs) -> Result<()> {
    let report = compare(args)?;
    print!("{}", table(&report));
    println!(
        "wall time: moves {:.1} s, matches {:.1} s",
        report["wall_seconds"]["moves"].as_f64().unwrap_or(0.0),
        report["wall_seconds"]["matches"].as_f64().unwrap_or(0.0)
    );
    if let Some(path) = &args.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)
            .with_context(|| format!("{}", path.display()))?;
        println!("report: {}", path.display());
    }
    Ok(())
}
