//! `stp match`: a short embedded game runs from kickoff to full time, with the same report for
//! the same seed; a team may field fewer robots; a broken play or team config fails with one
//! clear line.

mod support;

use support::stp_in_repo as stp;

/// The report of a half-minute match with `seed` (and `extra` arguments), without the wall time.
fn report_with(seed: &str, dir: &std::path::Path, name: &str, extra: &[&str]) -> serde_json::Value {
    let path = dir.join(format!("{name}-{seed}.json"));
    let out = stp()
        .args(["match", "--minutes", "0.5", "--seed", seed, "--json"])
        .arg(&path)
        .args(extra)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("report")).expect("json");
    value
        .as_object_mut()
        .expect("object")
        .remove("wall_seconds");
    value
}

fn report(seed: &str, dir: &std::path::Path) -> serde_json::Value {
    report_with(seed, dir, "report", &[])
}

#[test]
fn a_short_match_plays_to_full_time_and_repeats_exactly() {
    let dir = tempfile::tempdir().expect("tempdir");
    let first = report("3", dir.path());
    assert!(first["sim_seconds"].as_f64().expect("time") >= 32.0);
    assert_eq!(first["lockstep_timeouts"], 0);
    assert_eq!(first["commands_rejected"], 0);
    assert!(
        first["kicks"].as_u64().expect("kicks") > 0,
        "nobody kicked: {first}"
    );
    assert_eq!(first, report("3", dir.path()));
}

#[test]
fn a_team_short_of_robots_plays_with_what_it_has_and_a_count_the_field_forbids_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let short = report_with("2", dir.path(), "short", &["--robots", "6,2"]);
    assert_eq!(
        (
            short["yellow"]["robots"].as_u64(),
            short["blue"]["robots"].as_u64()
        ),
        (Some(6), Some(2))
    );
    // Two robots still make 8 commands a frame: the simulator has no more to apply.
    let per_frame = short["commands_applied"].as_f64().expect("commands")
        / short["frames"].as_f64().expect("frames");
    assert!(
        per_frame > 7.0 && per_frame <= 8.0,
        "{per_frame} commands a frame"
    );
    for (bad, names) in [
        ("6,7", "robots.blue"),
        ("6", "yellow,blue"),
        ("x,2", "yellow"),
    ] {
        let out = stp()
            .args(["match", "--minutes", "0.5", "--robots", bad])
            .output()
            .expect("runs");
        assert!(!out.status.success(), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(names), "{bad}: {err}");
    }
}

#[test]
fn a_broken_play_or_config_is_one_clear_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::create_dir(dir.path().join("plays")).expect("mkdir");
    std::fs::write(dir.path().join("plays/bad.lua"), "return {\n name = 'bad',\n applicable = function(w) return true end,\n roles = function(w) return { { role = 'waiter' } end,\n}\n").expect("write");
    let team = dir.path().join("team.ron");
    std::fs::write(&team, "(plays: \"plays\", move_skill: \"pd_move\")").expect("write");
    let out = stp()
        .arg("match")
        .arg("--yellow")
        .arg(&team)
        .output()
        .expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("error: yellow team:") && err.contains("bad.lua:4"),
        "{err}"
    );

    std::fs::write(&team, "(plays: \"plays\", move_skil: \"pd_move\")").expect("write");
    let out = stp()
        .arg("match")
        .arg("--blue")
        .arg(&team)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("team.ron:1:") && err.contains("move_skil"),
        "{err}"
    );
}

#[test]
fn an_unknown_move_skill_stops_match_and_ai_before_the_game_with_status_1() {
    let dir = tempfile::tempdir().expect("tempdir");
    let team = dir.path().join("team.ron");
    std::fs::write(
        &team,
        format!(
            "(plays: {:?}, move_skill: \"pd_mov\")",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../plays")
        ),
    )
    .expect("write");
    let started = std::time::Instant::now();
    let out = stp()
        .args(["match", "--minutes", "0.5", "--yellow"])
        .arg(&team)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("team.ron") && err.contains("pd_mov") && err.contains("gp_move"),
        "{err}"
    );
    // Refused before the game: no half-minute match was played.
    assert!(started.elapsed() < std::time::Duration::from_secs(20));
    let out = stp()
        .args([
            "ai",
            "--team",
            "blue",
            "--url",
            "memq://",
            "--move-skill",
            "pd_mov",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("pd_mov") && err.contains("trajectory_move"),
        "{err}"
    );
    // A misspelt skill or parameter for `stp skill` is refused where it is typed.
    for (skill, params, wanted) in [
        ("pd_mov", "", "pd_mov"),
        ("pd_move", "(targett: (x: 1, y: 0, theta: 0))", "targett"),
    ] {
        let out = stp()
            .args([
                "skill", "--team", "yellow", "--robot", "0", "--url", "memq://",
            ])
            .args(["--skill", skill, "--params", params])
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(wanted), "{err}");
    }
}

#[test]
fn stp_run_plays_matches_from_lua_and_writes_their_reports() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("results.json");
    let run = stp()
        .args(["run", "scripts/match.lua", "0.3", "2"])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        stdout.contains("seed") && stdout.contains("results:"),
        "{stdout}"
    );
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("results")).expect("json");
    let list = results.as_array().expect("a list");
    assert_eq!(list.len(), 2);
    assert_eq!(list[1]["seed"], 2);
    // A script error names the script and line.
    let bad = dir.path().join("bad.lua");
    std::fs::write(
        &bad,
        "local x = 1\nlocal r = stp.match{ model = 'hovercraft' }\n",
    )
    .expect("write");
    let run = stp().arg("run").arg(&bad).output().expect("runs");
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("hovercraft") && err.contains("bad.lua:2"),
        "{err}"
    );
}

#[test]
fn the_same_match_as_separate_processes_over_udpm_plays_the_same_game() {
    let dir = tempfile::tempdir().expect("tempdir");
    let embedded = report("5", dir.path());
    let url = format!(
        "udpm://239.255.76.67:{}?ttl=0",
        36000 + (std::process::id() % 4000) as u16
    );
    let nodes = report_with("5", dir.path(), "udpm", &["--url", &url]);
    assert_eq!(nodes["lockstep_timeouts"], 0);
    for key in ["frames", "kicks", "balls_out", "robot_collisions"] {
        assert_eq!(
            nodes[key], embedded[key],
            "{key} differs between memq and udpm"
        );
    }
    assert_eq!(nodes["goals"], embedded["goals"]);
    for team in ["yellow", "blue"] {
        assert_eq!(nodes[team]["score"], embedded[team]["score"]);
        assert_eq!(nodes[team]["kicks"], embedded[team]["kicks"]);
        // One report for both: possession, STOP speed and the teams' time to position too.
        for key in [
            "possession_share",
            "stop_speed_violation_robot_frames",
            "time_to_position",
        ] {
            assert!(!nodes[team][key].is_null(), "{team} {key} missing: {nodes}");
            assert_eq!(nodes[team][key], embedded[team][key], "{team} {key}");
        }
    }
}

#[test]
fn move_trials_from_lua_measure_every_move() {
    let dir = tempfile::tempdir().expect("tempdir");
    let script = dir.path().join("trials.lua");
    let out = dir.path().join("trials.json");
    std::fs::write(
        &script,
        format!(
            "local r = stp.move_trials{{ skill = 'pd_move', model = 'ideal', count = 4, seed = 2 }}\n\
             local t = stp.move_trials{{ skill = 'trajectory_move', model = 'ideal', count = 4, seed = 2 }}\n\
             stp.write_json('{}', {{ pd = r, trajectory = t }})\n",
            out.display()
        ),
    )
    .expect("write");
    let run = stp().arg("run").arg(&script).output().expect("runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("json")).expect("json");
    for skill in ["pd", "trajectory"] {
        let moves = v[skill]["moves"].as_array().expect("moves");
        assert_eq!(moves.len(), 4);
        assert_eq!(v[skill]["failures"], 0, "{skill}: {}", v[skill]);
        for m in moves {
            let (time, bound) = (
                m["time_s"].as_f64().expect("reached"),
                m["bound_s"].as_f64().expect("bound"),
            );
            assert!(
                time > 0.9 * bound,
                "{skill} beat the time-optimal bound: {m}"
            );
            assert!(m["final_offset_m"].as_f64().expect("offset") < 0.02);
        }
    }
}

#[test]
fn match_and_compare_run_from_any_directory_with_the_built_in_teams_plays_and_policy() {
    let dir = tempfile::tempdir().expect("tempdir");
    let stp_elsewhere = || {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_stp"));
        c.current_dir(dir.path());
        c
    };
    support::succeeds(
        stp_elsewhere()
            .args([
                "match",
                "--minutes",
                "0.2",
                "--yellow",
                "configs/team_gp.ron",
            ])
            .args(["--json", "m.json"]),
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("m.json")).expect("report"))
            .expect("json");
    assert!(report["frames"].as_u64().expect("frames") > 1000);
    let compare = [
        "compare",
        "--moves",
        "2",
        "--matches",
        "0",
        "--skills",
        "gp_move",
    ];
    let out = support::succeeds(stp_elsewhere().args(compare));
    assert!(String::from_utf8_lossy(&out.stdout).contains("gp_move"));
}

#[test]
fn no_robot_but_a_goalie_enters_a_defense_area_during_a_match_and_the_report_counts_the_rules() {
    let dir = tempfile::tempdir().expect("tempdir");
    let report = report("2", dir.path());
    let collisions = report["robot_collisions"].as_u64().expect("collisions");
    let mut at_fault = 0;
    for team in ["yellow", "blue"] {
        let t = &report[team];
        // The test of issue 16: the hull of no robot but a goalie in its own area ever
        // crosses a defense area's lines.
        assert_eq!(t["defense_area_entries"], 0, "{team}: {t}");
        assert_eq!(t["defense_area_robot_frames"], 0, "{team}: {t}");
        for key in [
            "collision_fouls",
            "stop_distance_violation_robot_frames",
            "placement_interference_robot_frames",
        ] {
            assert!(t[key].is_u64(), "{team} {key} missing: {t}");
        }
        at_fault += t["collisions_at_fault"].as_u64().expect("at fault");
        let p = &t["placements"];
        assert!(p["succeeded"].is_u64() && p["failed"].is_u64(), "{p}");
        assert!(p["median_time_s"].is_null() == (p["succeeded"] == 0), "{p}");
    }
    // Every collision has one team at fault.
    assert_eq!(at_fault, collisions);
}
