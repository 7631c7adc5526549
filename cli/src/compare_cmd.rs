//! `stp compare`: the move skills side by side. Every skill drives the same held-out set of
//! start/target pairs in each profile (`ideal` without noise, `wheels` with realistic vision),
//! and the figures per profile and skill go to a table and JSON; then six-a-side matches, one
//! team on `pd_move` and the other on `gp_move` (the same playbook), the colours swapped, over
//! several seeds.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;
use sim::ModelKind;
use train::trials::{run_trials, TrialSettings};

use crate::match_cmd::{play, MatchArgs};
use crate::sim_cmd::ModelArg;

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
    /// Matches per colour assignment (seeds 1..=N); 0: no matches.
    #[arg(long, default_value_t = 2)]
    pub matches: u64,
    /// Length of each match, simulated minutes.
    #[arg(long, default_value_t = 4.0)]
    pub minutes: f64,
    /// Team configs of the two sides.
    #[arg(long, default_value = "configs/team_default.ron")]
    pub pd_team: PathBuf,
    #[arg(long, default_value = "configs/team_gp.ron")]
    pub gp_team: PathBuf,
    /// Write everything here as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// The profiles of the comparison: name, model, realism profile.
pub const PROFILES: [(&str, ModelKind, &str); 2] = [
    ("ideal", ModelKind::Ideal, "none"),
    ("wheels_realistic", ModelKind::Wheels, "realistic"),
];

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
    let mut results = Vec::new();
    for (profile, model, realism) in PROFILES {
        for skill in &args.skills {
            let command = skill.to(engine::geometry::Pose::default());
            let mut settings = TrialSettings::new(command, model, realism, args.moves, args.seed);
            settings.limit_s = 8.0;
            let mut s = run_trials(&settings, &registry).with_context(|| skill.to_string())?;
            let overshoots: Vec<f64> = s.moves.iter().map(|m| m.overshoot_m).collect();
            let bound = train::trials::median(s.moves.iter().map(|m| m.bound_s).collect());
            s.moves.clear();
            results.push(json!({
                "profile": profile,
                "skill": skill,
                "moves": args.moves,
                "median_time_s": s.median_time_s,
                "p95_time_s": s.p95_time_s,
                "median_bound_s": bound,
                "median_time_ratio_to_bound": s.median_time_ratio_to_bound,
                "p95_time_ratio_to_bound": s.p95_time_ratio_to_bound,
                "median_offset_m": s.median_offset_m,
                "mean_offset_m": s.mean_offset_m,
                "offset_ci95_m": s.offset_ci95_m,
                "median_overshoot_m": s.median_overshoot_m,
                "max_overshoot_m": overshoots.iter().copied().fold(0.0, f64::max),
                "failures": s.failures,
            }));
        }
    }
    let mut matches = Vec::new();
    for seed in 1..=args.matches {
        for (yellow, blue) in [
            (&args.gp_team, &args.pd_team),
            (&args.pd_team, &args.gp_team),
        ] {
            let report = serde_json::to_value(play(
                &MatchArgs {
                    yellow: yellow.clone(),
                    blue: blue.clone(),
                    minutes: args.minutes,
                    seed,
                    model: ModelArg::Wheels,
                    realism: "realistic".into(),
                    json: None,
                    url: "memq://".into(),
                    retransmit_ms: 20,
                },
                false,
            )?)?;
            let side = |team: &str, config: &PathBuf| {
                let skill = if config == &args.gp_team {
                    "gp_move"
                } else {
                    "pd_move"
                };
                json!({
                    "skill": skill,
                    "score": report[team]["score"],
                    "shots": report[team]["shots"],
                    "mean_time_to_position_s": report[team]["time_to_position"]["mean_time_to_position_s"],
                    "median_time_to_position_s": report[team]["time_to_position"]["median_time_to_position_s"],
                })
            };
            matches.push(json!({
                "seed": seed,
                "minutes": args.minutes,
                "yellow": side("yellow", yellow),
                "blue": side("blue", blue),
            }));
        }
    }
    Ok(json!({
        "moves_seed": args.seed,
        "policy": args.policy.display().to_string(),
        "results": results,
        "matches": matches,
        "version": env!("CARGO_PKG_VERSION"),
    }))
}

fn cell(v: &serde_json::Value, digits: usize) -> String {
    v.as_f64()
        .map_or_else(|| "-".to_string(), |x| format!("{x:.digits$}"))
}

/// The comparison as tables.
pub fn table(report: &serde_json::Value) -> String {
    let mut out = format!(
        "{:<18}{:<17}{:>9}{:>9}{:>9}{:>9}{:>11}{:>11}{:>7}\n",
        "profile",
        "skill",
        "median s",
        "p95 s",
        "x bound",
        "p95 x",
        "offset mm",
        "oversh mm",
        "fails"
    );
    for r in report["results"].as_array().into_iter().flatten() {
        out += &format!(
            "{:<18}{:<17}{:>9}{:>9}{:>9}{:>9}{:>11}{:>11}{:>7}\n",
            r["profile"].as_str().unwrap_or("?"),
            r["skill"].as_str().unwrap_or("?"),
            cell(&r["median_time_s"], 2),
            cell(&r["p95_time_s"], 2),
            cell(&r["median_time_ratio_to_bound"], 2),
            cell(&r["p95_time_ratio_to_bound"], 2),
            r["median_offset_m"]
                .as_f64()
                .map_or("-".into(), |m| format!("{:.2}", m * 1000.0)),
            r["median_overshoot_m"]
                .as_f64()
                .map_or("-".into(), |m| format!("{:.1}", m * 1000.0)),
            r["failures"].as_u64().map_or("-".into(), |f| f.to_string()),
        );
    }
    let matches = report["matches"].as_array().cloned().unwrap_or_default();
    if !matches.is_empty() {
        out += &format!(
            "\n{:<6}{:<22}{:<22}{:>18}{:>18}\n",
            "seed", "yellow", "blue", "yellow to pos s", "blue to pos s"
        );
        for m in &matches {
            let name = |t: &str| {
                format!(
                    "{} {}",
                    m[t]["skill"].as_str().unwrap_or("?"),
                    m[t]["score"]
                )
            };
            out += &format!(
                "{:<6}{:<22}{:<22}{:>18}{:>18}\n",
                m["seed"].to_string(),
                name("yellow"),
                name("blue"),
                cell(&m["yellow"]["mean_time_to_position_s"], 2),
                cell(&m["blue"]["mean_time_to_position_s"], 2),
            );
        }
    }
    out
}

pub fn run(args: &CompareArgs) -> Result<()> {
    let report = compare(args)?;
    print!("{}", table(&report));
    if let Some(path) = &args.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)
            .with_context(|| format!("{}", path.display()))?;
        println!("report: {}", path.display());
    }
    Ok(())
}
