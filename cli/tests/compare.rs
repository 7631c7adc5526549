//! `stp compare` end to end, small: a few held-out moves and two short matches (one per colour
//! assignment). The report's match summary adds up and its interval holds its mean; every
//! profile and skill carries the path measures, non-negative and finite.

mod support;

use support::{read_json, stp_in_repo as stp, succeeds};

#[test]
fn compare_reports_the_path_measures_and_a_match_summary_that_adds_up() {
    let dir = tempfile::tempdir().expect("tempdir");
    let json = dir.path().join("compare.json");
    let out = succeeds(
        stp()
            .args([
                "compare",
                "--moves",
                "4",
                "--matches",
                "1",
                "--minutes",
                "0.2",
            ])
            .arg("--json")
            .arg(&json),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("lateral mm") && stdout.contains("gp_move against pd_move"),
        "{stdout}"
    );
    let report = read_json(&json);

    let results = report["results"].as_array().expect("results");
    assert_eq!(
        results.len(),
        8,
        "two profiles, three skills and the shipped policy's base law alone"
    );
    let skills: Vec<&str> = results.iter().filter_map(|r| r["skill"].as_str()).collect();
    assert_eq!(
        &skills[..4],
        ["pd_move", "trajectory_move", "gp_move", "base_law"]
    );
    // The base law is the policy without its correction: it drives its own way.
    assert_ne!(results[2]["median_offset_m"], results[3]["median_offset_m"]);
    for r in results {
        for key in [
            "median_lateral_deviation_m",
            "max_lateral_deviation_m",
            "median_heading_excursion_deg",
            "max_heading_excursion_deg",
            "median_first_speed_mps",
            "max_first_speed_mps",
            "max_first_speed_change_mps",
            "median_first_angular_radps",
            "max_first_angular_radps",
            "max_first_angular_change_radps",
        ] {
            let value = r[key]
                .as_f64()
                .unwrap_or_else(|| panic!("{key} missing in {r}"));
            assert!(value.is_finite() && value >= 0.0, "{key} = {value} in {r}");
        }
        assert!(r["median_lateral_deviation_m"].as_f64() <= r["max_lateral_deviation_m"].as_f64());
        assert!(
            r["median_heading_excursion_deg"].as_f64() <= r["max_heading_excursion_deg"].as_f64()
        );
        // The skill ran: the robot was asked to move in the first frame.
        assert!(r["max_first_speed_mps"].as_f64() > Some(0.0), "{r}");
        let worst = &r["largest_heading_excursion_move"];
        assert_eq!(
            worst["heading_excursion_deg"], r["max_heading_excursion_deg"],
            "{r}"
        );
    }

    let matches = report["matches"].as_array().expect("matches");
    assert_eq!(matches.len(), 2, "one seed, both colour assignments");
    let s = &report["match_summary"];
    let count = |key: &str| s[key].as_u64().unwrap_or_else(|| panic!("{key} in {s}"));
    assert_eq!(s["matches"], 2);
    assert_eq!(
        count("gp_move_wins") + count("draws") + count("gp_move_losses"),
        2,
        "{s}"
    );
    let share = s["gp_move_win_share"].as_f64().expect("share");
    let wilson = &s["gp_move_win_share_ci95_wilson"];
    let (low, high) = (
        wilson[0].as_f64().expect("low"),
        wilson[1].as_f64().expect("high"),
    );
    assert!(
        0.0 <= low && low <= share && share <= high && high <= 1.0,
        "{s}"
    );
    let difference = &s["goal_difference_per_match"];
    let mean = difference["mean"].as_f64().expect("mean");
    let ci = &difference["ci95"];
    let (low, high) = (ci[0].as_f64().expect("low"), ci[1].as_f64().expect("high"));
    assert!(low <= mean && mean <= high, "{difference}");
    // The goal difference is gp_move's goals less pd_move's, match by match.
    let by_skill = |m: &serde_json::Value, skill: &str| {
        let colour = m[skill].as_str().expect("colour");
        m[colour]["score"].as_f64().expect("score")
    };
    let sum: f64 = matches
        .iter()
        .map(|m| by_skill(m, "gp_move") - by_skill(m, "pd_move"))
        .sum();
    assert!((mean - sum / 2.0).abs() < 1e-12, "{difference}");
    for skill in ["gp_move", "pd_move"] {
        let means = &s["means"][skill];
        for key in ["shots", "possession_share", "mean_time_to_position_s"] {
            assert!(means[key].as_f64().is_some(), "{key} of {skill} in {s}");
        }
    }
    assert_eq!(
        s["decided"]["matches"].as_u64(),
        Some(count("gp_move_wins") + count("gp_move_losses"))
    );
}
