//! `stp compare`'s matches: a team on `gp_move` against the same playbook on `pd_move`, each
//! seed once per colour assignment, and what they say: wins / draws / losses of `gp_move` with
//! the Wilson interval of its win share, the goal difference per match with a Student t
//! interval, and per side the means of what the match report counts (time to position, shots,
//! possession, collisions, fouls, placements), over all matches and over the decided ones
//! (winner against loser: what decided them).

use std::path::Path;

use anyhow::Result;
use serde_json::{json, Map, Value};

use crate::compare_stats::{mean_t_interval, wilson_interval};
use crate::match_cmd::{play, MatchArgs};
use crate::sim_cmd::ModelArg;

/// The two sides, named by their move skill.
pub const GP: &str = "gp_move";
pub const PD: &str = "pd_move";

/// What each side's figures are called here, and where they are in the match report's team
/// object. Fields a match report does not carry (an older one) are null here and "-" in the
/// table.
const FIGURES: [(&str, &str); 13] = [
    ("score", "/score"),
    ("shots", "/shots"),
    ("possession_share", "/possession_share"),
    (
        "mean_time_to_position_s",
        "/time_to_position/mean_time_to_position_s",
    ),
    (
        "median_time_to_position_s",
        "/time_to_position/median_time_to_position_s",
    ),
    ("collisions_at_fault", "/collisions_at_fault"),
    ("collision_fouls", "/collision_fouls"),
    ("defense_area_entries", "/defense_area_entries"),
    (
        "stop_distance_violation_robot_frames",
        "/stop_distance_violation_robot_frames",
    ),
    (
        "stop_speed_violation_robot_frames",
        "/stop_speed_violation_robot_frames",
    ),
    ("placements_succeeded", "/placements/succeeded"),
    ("placements_failed", "/placements/failed"),
    ("placement_median_time_s", "/placements/median_time_s"),
];

/// How the matches are set up.
pub struct MatchPlan<'a> {
    /// Per colour assignment: seeds 1..=this.
    pub seeds: u64,
    pub minutes: f64,
    pub pd_team: &'a Path,
    pub gp_team: &'a Path,
}

/// One side of a match: its skill, colour and figures.
fn side(report: &Value, colour: &str, skill: &str) -> Value {
    let mut out = Map::new();
    out.insert("skill".into(), skill.into());
    out.insert("colour".into(), colour.into());
    for (name, pointer) in FIGURES {
        let value = report[colour].pointer(pointer).cloned();
        out.insert(name.into(), value.unwrap_or(Value::Null));
    }
    Value::Object(out)
}

/// Every match, in the order seed 1 (gp yellow, then gp blue), seed 2, ...
pub fn play_matches(plan: &MatchPlan<'_>) -> Result<Vec<Value>> {
    let mut matches = Vec::new();
    for seed in 1..=plan.seeds {
        for gp_colour in ["yellow", "blue"] {
            let (yellow, blue) = if gp_colour == "yellow" {
                (plan.gp_team, plan.pd_team)
            } else {
                (plan.pd_team, plan.gp_team)
            };
            let report = serde_json::to_value(play(
                &MatchArgs {
                    yellow: yellow.to_path_buf(),
                    blue: blue.to_path_buf(),
                    minutes: plan.minutes,
                    seed,
                    model: ModelArg::Wheels,
                    realism: "realistic".into(),
                    json: None,
                    url: "memq://".into(),
                    retransmit_ms: 20,
                    ssl: false,
                    robots: None,
                    speed: 1.0,
                    record: None,
                    view: Default::default(),
                },
                false,
            )?)?;
            let pd_colour = if gp_colour == "yellow" {
                "blue"
            } else {
                "yellow"
            };
            matches.push(json!({
                "seed": seed,
                "minutes": plan.minutes,
                "yellow": side(&report, "yellow", if gp_colour == "yellow" { GP } else { PD }),
                "blue": side(&report, "blue", if gp_colour == "blue" { GP } else { PD }),
                GP: gp_colour,
                PD: pd_colour,
            }));
        }
    }
    Ok(matches)
}

/// The side object of `skill` in a match.
fn of<'a>(m: &'a Value, skill: &str) -> &'a Value {
    // A match names the colour each skill played; a missing key reads as null.
    &m[m[skill].as_str().unwrap_or_default()]
}

/// The mean of each figure over `sides` (null where no side has it).
fn means<'a>(sides: impl Iterator<Item = &'a Value> + Clone) -> Value {
    let mut out = Map::new();
    for (name, _) in FIGURES {
        let values: Vec<f64> = sides.clone().filter_map(|s| s[name].as_f64()).collect();
        let mean = (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64);
        out.insert(name.into(), json!(mean));
    }
    Value::Object(out)
}

/// The summary of the matches from `gp_move`'s side (null without matches).
pub fn summary(matches: &[Value]) -> Value {
    if matches.is_empty() {
        return Value::Null;
    }
    let goals = |m: &Value, skill| of(m, skill)["score"].as_f64().unwrap_or(0.0);
    let differences: Vec<f64> = matches
        .iter()
        .map(|m| goals(m, GP) - goals(m, PD))
        .collect();
    let wins = differences.iter().filter(|&&d| d > 0.0).count() as u64;
    let losses = differences.iter().filter(|&&d| d < 0.0).count() as u64;
    let n = matches.len() as u64;
    let interval = |i: Option<(f64, f64)>| i.map(|(low, high)| json!([low, high]));
    let difference = mean_t_interval(&differences);
    // The decided matches: winner and loser, whichever skill each was.
    let decided: Vec<(&Value, &Value)> = matches
        .iter()
        .zip(&differences)
        .filter(|(_, &d)| d != 0.0)
        .map(|(m, &d)| {
            if d > 0.0 {
                (of(m, GP), of(m, PD))
            } else {
                (of(m, PD), of(m, GP))
            }
        })
        .collect();
    json!({
        "matches": n,
        "gp_move_wins": wins,
        "draws": n - wins - losses,
        "gp_move_losses": losses,
        "gp_move_win_share": wins as f64 / n as f64,
        "gp_move_win_share_ci95_wilson": interval(wilson_interval(wins, n)),
        "gp_move_win_share_of_decided": (wins + losses > 0)
            .then(|| wins as f64 / (wins + losses) as f64),
        "gp_move_win_share_of_decided_ci95_wilson": interval(wilson_interval(wins, wins + losses)),
        "goal_difference_per_match": {
            "definition": "gp_move's goals minus pd_move's, per match",
            "mean": difference.map(|d| d.mean),
            "ci95": interval(difference.and_then(|d| d.ci95)),
            "method": "Student t over matches, n - 1 degrees of freedom",
            "t_quantile": difference.and_then(|d| d.t_quantile),
        },
        "means": {
            GP: means(matches.iter().map(|m| of(m, GP))),
            PD: means(matches.iter().map(|m| of(m, PD))),
        },
        "decided": {
            "matches": decided.len(),
            "lost_by": { GP: losses, PD: wins },
            "winner_means": means(decided.iter().map(|(winner, _)| *winner)),
            "loser_means": means(decided.iter().map(|(_, loser)| *loser)),
        },
    })
}

fn cell(v: &Value, digits: usize) -> String {
    v.as_f64()
        .map_or_else(|| "-".to_string(), |x| format!("{x:.digits$}"))
}

fn range(v: &Value, digits: usize) -> String {
    format!("{} to {}", cell(&v[0], digits), cell(&v[1], digits))
}

/// One row per match, then the summary and the per-side means.
pub fn table(matches: &[Value], summary: &Value) -> String {
    if matches.is_empty() {
        return String::new();
    }
    let mut out = format!(
        "{:<6}{:<14}{:<14}{:>12}{:>12}{:>12}{:>12}\n",
        "seed", "yellow", "blue", "y to pos s", "b to pos s", "y collide", "b collide"
    );
    for m in matches {
        let name = |t: &str| {
            format!(
                "{} {}",
                m[t]["skill"].as_str().unwrap_or("?"),
                m[t]["score"]
            )
        };
        out += &format!(
            "{:<6}{:<14}{:<14}{:>12}{:>12}{:>12}{:>12}\n",
            m["seed"].to_string(),
            name("yellow"),
            name("blue"),
            cell(&m["yellow"]["mean_time_to_position_s"], 2),
            cell(&m["blue"]["mean_time_to_position_s"], 2),
            cell(&m["yellow"]["collisions_at_fault"], 0),
            cell(&m["blue"]["collisions_at_fault"], 0),
        );
    }
    let s = summary;
    let difference = &s["goal_difference_per_match"];
    out += &format!(
        "\ngp_move against pd_move, {} matches: {} won, {} drawn, {} lost; win share {} (95 % Wilson {}); \
         goal difference per match {} (95 % t {})\n",
        s["matches"],
        s["gp_move_wins"],
        s["draws"],
        s["gp_move_losses"],
        cell(&s["gp_move_win_share"], 2),
        range(&s["gp_move_win_share_ci95_wilson"], 2),
        cell(&difference["mean"], 2),
        range(&difference["ci95"], 2),
    );
    let decided = &s["decided"];
    out += &format!(
        "\n{:<38}{:>10}{:>10}{:>10}{:>10}\n",
        format!(
            "means per match ({} decided; gp lost {})",
            decided["matches"], decided["lost_by"][GP]
        ),
        GP,
        PD,
        "winner",
        "loser"
    );
    for (name, _) in FIGURES {
        let digits = if name.ends_with("_s") || name == "possession_share" {
            2
        } else {
            1
        };
        out += &format!(
            "{:<38}{:>10}{:>10}{:>10}{:>10}\n",
            name,
            cell(&s["means"][GP][name], digits),
            cell(&s["means"][PD][name], digits),
            cell(&decided["winner_means"][name], digits),
            cell(&decided["loser_means"][name], digits),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A match of `seed` with gp_move on `gp_colour`, the goals and time to position of each
    /// side, as `play_matches` writes it (a report without the newer fields).
    fn a_match(gp_colour: &str, gp: (i64, f64), pd: (i64, f64)) -> Value {
        let pd_colour = if gp_colour == "yellow" {
            "blue"
        } else {
            "yellow"
        };
        let team = |(score, to_position): (i64, f64)| {
            json!({ "score": score, "shots": 2 * score, "possession_share": 0.5,
                    "time_to_position": { "mean_time_to_position_s": to_position } })
        };
        let report = json!({ gp_colour: team(gp), pd_colour: team(pd) });
        json!({
            gp_colour: side(&report, gp_colour, GP),
            pd_colour: side(&report, pd_colour, PD),
            GP: gp_colour,
            PD: pd_colour,
        })
    }

    #[test]
    fn the_summary_counts_from_gp_moves_side_and_splits_winners_from_losers() {
        let matches = [
            a_match("yellow", (2, 1.0), (0, 2.0)),
            a_match("blue", (1, 1.0), (1, 1.0)),
            a_match("blue", (0, 3.0), (1, 1.0)),
        ];
        let s = summary(&matches);
        assert_eq!(
            (&s["gp_move_wins"], &s["draws"], &s["gp_move_losses"]),
            (&json!(1), &json!(1), &json!(1))
        );
        assert_eq!(s["goal_difference_per_match"]["mean"], json!(1.0 / 3.0));
        let decided = &s["decided"];
        assert_eq!(decided["matches"], 2);
        assert_eq!(decided["lost_by"], json!({ GP: 1, PD: 1 }));
        // Winners: gp (1.0 s), pd (1.0 s); losers: pd (2.0 s), gp (3.0 s).
        assert_eq!(decided["winner_means"]["mean_time_to_position_s"], 1.0);
        assert_eq!(decided["loser_means"]["mean_time_to_position_s"], 2.5);
        assert_eq!(decided["loser_means"]["score"], 0.0);
        assert_eq!(s["means"][GP]["shots"], 2.0);
        // A field the reports lack is null, and "-" in the table.
        assert!(s["means"][PD]["collisions_at_fault"].is_null());
        let table = table(&matches, &s);
        assert!(table.contains("1 won, 1 drawn, 1 lost"), "{table}");
        assert!(summary(&[]).is_null());
    }
}
