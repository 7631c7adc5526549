//! `stp compare`'s moves: every skill drives the same held-out start/target pairs in each
//! profile; per profile and skill the times, offsets and overshoots, and the path's quality
//! (lateral deviation, heading excursion beyond the shortest turn, the first frame's command),
//! as JSON rows and two tables.

use anyhow::{Context, Result};
use serde_json::{json, Value};
use sim::ModelKind;
use skills::{MoveSkill, SkillCommand, SkillRegistry};
use train::trials::{run_trials, MoveResult, TrialSettings};

/// The policy name `gp_move` finds the compared policy's base law alone under.
pub const BASE_LAW_POLICY: &str = "<base law>";

/// What the moves of a comparison are.
pub struct MovePlan<'a> {
    pub skills: &'a [MoveSkill],
    /// A `base_law` row after `gp_move`: `gp_move` with [`BASE_LAW_POLICY`].
    pub base_law: bool,
    pub moves: usize,
    pub seed: u64,
    /// The robot driven (None: the built-in one).
    pub robot: Option<std::sync::Arc<vocab::RobotConfig>>,
    /// The realism profile of the `wheels` moves (`ideal` runs without).
    pub realism: &'a str,
    pub models: Vec<ModelKind>,
}

impl MovePlan<'_> {
    /// The profiles: name, model, realism profile.
    fn profiles(&self) -> Vec<(String, ModelKind, String)> {
        self.models
            .iter()
            .map(|&model| match model {
                ModelKind::Ideal => ("ideal".to_string(), model, "none".to_string()),
                ModelKind::Wheels => (
                    format!("wheels_{}", self.realism),
                    model,
                    self.realism.to_string(),
                ),
            })
            .collect()
    }

    /// The rows' skills: each skill's name and its command.
    fn commands(&self) -> Vec<(String, SkillCommand)> {
        let mut out = Vec::new();
        for skill in self.skills {
            out.push((
                skill.to_string(),
                skill.to(engine::geometry::Pose::default()),
            ));
            if *skill == MoveSkill::GpMove && self.base_law {
                out.push((
                    "base_law".to_string(),
                    SkillCommand::GpMove(skills::gp_move::GpMoveParams {
                        policy: Some(BASE_LAW_POLICY.into()),
                        ..Default::default()
                    }),
                ));
            }
        }
        out
    }
}

/// The seconds a move may take before it counts as failed.
const LIMIT_S: f64 = 8.0;

/// Where a move began and what it needed: to see where the worst paths come from.
fn move_json(m: &MoveResult) -> Value {
    json!({
        "start": m.start,
        "target": m.target,
        "distance_m": m.distance_m,
        "shortest_turn_deg": m.path.shortest_turn_deg,
        "heading_excursion_deg": m.path.heading_excursion_deg,
        "lateral_deviation_m": m.path.lateral_deviation_m,
        "time_s": m.time_s,
    })
}

/// The move with the largest `key` (None without moves).
fn largest(moves: &[MoveResult], key: impl Fn(&MoveResult) -> f64) -> Value {
    moves
        .iter()
        .max_by(|a, b| key(a).total_cmp(&key(b)))
        .map_or(Value::Null, move_json)
}

/// One row per profile and skill, in the order of the plan's models and skills.
pub fn run_moves(plan: &MovePlan<'_>, registry: &SkillRegistry) -> Result<Vec<Value>> {
    let mut rows = Vec::new();
    for (profile, model, realism) in plan.profiles() {
        for (skill, command) in plan.commands() {
            let mut settings = TrialSettings::new(command, model, &realism, plan.moves, plan.seed);
            settings.robot = plan.robot.clone();
            settings.limit_s = LIMIT_S;
            let s = run_trials(&settings, registry).with_context(|| skill.clone())?;
            let bound = train::trials::median(s.moves.iter().map(|m| m.bound_s).collect());
            let mut row = json!({
                "profile": profile,
                "skill": skill,
                "moves": plan.moves,
                "median_time_s": s.median_time_s,
                "p95_time_s": s.p95_time_s,
                "median_bound_s": bound,
                "median_time_ratio_to_bound": s.median_time_ratio_to_bound,
                "p95_time_ratio_to_bound": s.p95_time_ratio_to_bound,
                "median_offset_m": s.median_offset_m,
                "mean_offset_m": s.mean_offset_m,
                "offset_ci95_m": s.offset_ci95_m,
                "median_overshoot_m": s.median_overshoot_m,
                "max_overshoot_m": s.moves.iter().map(|m| m.overshoot_m).fold(0.0, f64::max),
                "failures": s.failures,
                "largest_heading_excursion_move":
                    largest(&s.moves, |m| m.path.heading_excursion_deg),
                "largest_lateral_deviation_move":
                    largest(&s.moves, |m| m.path.lateral_deviation_m),
            });
            // The path summary's own field names, so the JSON and the type cannot drift apart.
            if let (Some(row), Value::Object(path)) =
                (row.as_object_mut(), serde_json::to_value(s.path)?)
            {
                row.extend(path);
            }
            rows.push(row);
        }
    }
    Ok(rows)
}

/// `v` with `digits` decimals after multiplying by `scale`, or "-".
fn cell(v: &Value, scale: f64, digits: usize) -> String {
    v.as_f64()
        .map_or_else(|| "-".to_string(), |x| format!("{:.digits$}", x * scale))
}

fn name(r: &Value) -> String {
    format!(
        "{:<18}{:<17}",
        r["profile"].as_str().unwrap_or("?"),
        r["skill"].as_str().unwrap_or("?")
    )
}

/// The times and end points.
fn time_table(rows: &[Value]) -> String {
    let mut out = format!(
        "{:<35}{:>9}{:>9}{:>9}{:>9}{:>11}{:>11}{:>7}\n",
        "profile          skill",
        "median s",
        "p95 s",
        "x bound",
        "p95 x",
        "offset mm",
        "oversh mm",
        "fails"
    );
    for r in rows {
        out += &format!(
            "{}{:>9}{:>9}{:>9}{:>9}{:>11}{:>11}{:>7}\n",
            name(r),
            cell(&r["median_time_s"], 1.0, 2),
            cell(&r["p95_time_s"], 1.0, 2),
            cell(&r["median_time_ratio_to_bound"], 1.0, 2),
            cell(&r["p95_time_ratio_to_bound"], 1.0, 2),
            cell(&r["median_offset_m"], 1000.0, 2),
            cell(&r["median_overshoot_m"], 1000.0, 1),
            r["failures"].as_u64().map_or("-".into(), |f| f.to_string()),
        );
    }
    out
}

/// The path quality: lateral deviation (mm), heading excursion (degrees), the first command
/// (speed m/s, its change from the measured velocity, angular rad/s).
fn path_table(rows: &[Value]) -> String {
    let mut out = format!(
        "{:<35}{:>16}{:>16}{:>22}{:>14}\n{:<35}{:>8}{:>8}{:>8}{:>8}{:>8}{:>7}{:>7}{:>7}{:>7}\n",
        "path",
        "lateral mm",
        "heading deg",
        "first m/s",
        "first rad/s",
        "profile          skill",
        "median",
        "max",
        "median",
        "max",
        "median",
        "max",
        "chg",
        "median",
        "max",
    );
    for r in rows {
        out += &format!(
            "{}{:>8}{:>8}{:>8}{:>8}{:>8}{:>7}{:>7}{:>7}{:>7}\n",
            name(r),
            cell(&r["median_lateral_deviation_m"], 1000.0, 1),
            cell(&r["max_lateral_deviation_m"], 1000.0, 1),
            cell(&r["median_heading_excursion_deg"], 1.0, 1),
            cell(&r["max_heading_excursion_deg"], 1.0, 1),
            cell(&r["median_first_speed_mps"], 1.0, 2),
            cell(&r["max_first_speed_mps"], 1.0, 2),
            cell(&r["max_first_speed_change_mps"], 1.0, 2),
            cell(&r["median_first_angular_radps"], 1.0, 2),
            cell(&r["max_first_angular_radps"], 1.0, 2),
        );
    }
    out
}

/// Where each skill's largest heading excursion began: the turn it needed, how far it went.
fn worst_table(rows: &[Value]) -> String {
    let mut out = format!(
        "{:<35}{:>10}{:>10}{:>9}  start -> target (x m, y m, heading deg)\n",
        "largest heading excursion", "excursion", "turn deg", "dist m"
    );
    let pose = |p: &Value| {
        let at = |i: usize| p[i].as_f64().unwrap_or(f64::NAN);
        format!("({:.2}, {:.2}, {:.0})", at(0), at(1), at(2).to_degrees())
    };
    for r in rows {
        let m = &r["largest_heading_excursion_move"];
        if m.is_null() {
            continue;
        }
        out += &format!(
            "{}{:>10}{:>10}{:>9}  {} -> {}\n",
            name(r),
            cell(&m["heading_excursion_deg"], 1.0, 1),
            cell(&m["shortest_turn_deg"], 1.0, 0),
            cell(&m["distance_m"], 1.0, 2),
            pose(&m["start"]),
            pose(&m["target"]),
        );
    }
    out
}

/// The three tables of the moves.
pub fn tables(rows: &[Value]) -> String {
    format!(
        "{}\n{}\n{}",
        time_table(rows),
        path_table(rows),
        worst_table(rows)
    )
}
