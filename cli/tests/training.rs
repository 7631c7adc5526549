//! Training over LCM: `scripts/train_move.lua` collects samples from a team whose robots run the
//! `policy_trainer` role (SAMPLES), learns a policy with REPS, announces it (POLICY) and the
//! team explores with it in the next iteration; `stp train` writes a policy and its log; a bad
//! training config is one line naming the file and the field.

mod support;

use support::{read_json, stp_in_repo as stp, succeeds};

/// `configs/train.ron` with text replacements, written into `dir` as `name`.
fn train_config(dir: &std::path::Path, name: &str, edits: &[(&str, &str)]) -> std::path::PathBuf {
    let mut text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../configs/train.ron"))
            .expect("config");
    for (from, to) in edits {
        assert!(text.contains(from), "{from} not in configs/train.ron");
        text = text.replace(from, to);
    }
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    path
}

/// With the advantage weights, which need the mean action every sample was explored around:
/// the trainers send it on SAMPLES.
#[test]
fn the_lcm_training_loop_collects_learns_and_announces() {
    let dir = tempfile::tempdir().expect("dir");
    let policy = dir.path().join("move.ron");
    succeeds(
        stp()
            .args(["run", "scripts/train_move.lua", "2", "400"])
            .arg(&policy)
            .args(["5", "advantage"]),
    );
    let log = read_json(&dir.path().join("move-log.json"));
    let iterations = log["iterations"].as_array().expect("iterations");
    assert_eq!(iterations.len(), 2);
    for it in iterations {
        assert!(it["samples"].as_u64().unwrap_or(0) >= 400, "{it}");
        assert_eq!(it["dropped_batches"].as_u64(), Some(0), "{it}");
        assert!(
            it["kl"].as_f64().is_some_and(|kl| (kl - 0.5).abs() < 0.05),
            "{it}"
        );
    }
    // The policy file is whole and for this state layout.
    let text = std::fs::read_to_string(&policy).expect("policy");
    assert!(text.contains("stp-gp-policy") && text.contains("\"dx\""));
}

#[test]
fn stp_train_writes_a_policy_and_its_log() {
    let dir = tempfile::tempdir().expect("dir");
    let config = train_config(
        dir.path(),
        "train.ron",
        &[
            ("samples_per_iteration: 2000", "samples_per_iteration: 300"),
            ("value_centres: 300", "value_centres: 100"),
            ("rollouts: 100", "rollouts: 5"),
            ("iterations: 15,", "iterations: 2,"),
            ("candidates: 16,", "candidates: 4,"),
            ("moves: 10,", "moves: 2,"),
        ],
    );
    let policy = dir.path().join("p.ron");
    succeeds(
        stp()
            .args(["train", "--iterations", "2", "--config"])
            .arg(&config)
            .arg("--out")
            .arg(&policy),
    );
    let csv = std::fs::read_to_string(policy.with_extension("csv")).expect("csv");
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.starts_with("iteration,samples"));
    assert!(policy.exists());
    // The braking law's search ran first and is logged with the law it started from.
    let log = read_json(&policy.with_extension("json"));
    let search = &log["law_search"];
    assert_eq!(
        search["iterations"].as_array().map(Vec::len),
        Some(2),
        "{search}"
    );
    assert!(
        search["starting_law_reference"]["eval_return"].is_f64(),
        "{search}"
    );
    assert!(log["base_law_reference"]["eval_return"].is_f64(), "{log}");
}

#[test]
fn a_bad_training_config_names_the_file_and_the_field() {
    let dir = tempfile::tempdir().expect("dir");
    let config = train_config(dir.path(), "bad.ron", &[("keep_batches:", "keep_batchez:")]);
    let out = stp()
        .args(["train", "--config"])
        .arg(&config)
        .output()
        .expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.ron") && err.contains("keep_batchez"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

#[test]
fn stp_compare_reports_every_profile_and_skill_on_the_shipped_policy() {
    let dir = tempfile::tempdir().expect("dir");
    let json = dir.path().join("compare.json");
    succeeds(
        stp()
            .args(["compare", "--moves", "4", "--matches", "0", "--json"])
            .arg(&json),
    );
    let report = read_json(&json);
    let results = report["results"].as_array().expect("results");
    // Two profiles, each with the three skills and gp_move's base law alone.
    assert_eq!(results.len(), 8);
    assert_eq!(
        results.iter().filter(|r| r["skill"] == "base_law").count(),
        2
    );
    for r in results {
        for key in [
            "median_time_s",
            "p95_time_s",
            "median_time_ratio_to_bound",
            "median_offset_m",
            "median_overshoot_m",
            "failures",
        ] {
            assert!(r.get(key).is_some(), "{key} missing in {r}");
        }
    }
    let gp = results
        .iter()
        .find(|r| r["skill"] == "gp_move" && r["profile"] == "wheels_realistic")
        .expect("gp_move");
    assert!(
        gp["median_offset_m"].as_f64().is_some_and(|m| m < 0.02),
        "{gp}"
    );
}

#[test]
fn a_team_on_gp_move_plays_a_match() {
    let dir = tempfile::tempdir().expect("dir");
    let json = dir.path().join("m.json");
    let out = succeeds(
        stp()
            .args([
                "match",
                "--yellow",
                "configs/team_gp.ron",
                "--minutes",
                "0.5",
                "--json",
            ])
            .arg(&json),
    );
    // No fallback warning: the shipped policy was used.
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("falling back"), "{err}");
    let report = read_json(&json);
    assert!(
        report["yellow"]["time_to_position"]["moves_completed"]
            .as_u64()
            .unwrap_or(0)
            > 10
    );
}

#[test]
fn figures_come_out_as_png_and_svg_and_a_bad_series_is_an_error() {
    let dir = tempfile::tempdir().expect("dir");
    let script = dir.path().join("plot.lua");
    let stem = dir.path().join("fig");
    std::fs::write(
        &script,
        format!(
            r#"stp.plot{{ path = {stem:?}, title = "t", x_label = "x", y_label = "y",
  series = {{ {{ name = "a", x = {{0, 1, 2}}, y = {{1, 2, 1.5}}, err = {{0.1, 0.2, 0.1}} }} }} }}
stp.plot{{ kind = "bars", path = {bars:?}, y_label = "m", series = {{ {{ name = "a", y = 1, err = 0.2 }} }} }}"#,
            stem = stem.display().to_string(),
            bars = dir.path().join("bars").display().to_string()
        ),
    )
    .expect("script");
    succeeds(stp().arg("run").arg(&script));
    for name in ["fig.png", "fig.svg", "bars.png", "bars.svg"] {
        let len = std::fs::metadata(dir.path().join(name)).expect(name).len();
        assert!(len > 1000, "{name}: {len} bytes");
    }
    let bad = dir.path().join("bad.lua");
    std::fs::write(
        &bad,
        format!(
            "stp.plot{{ path = {:?}, series = {{ {{ x = {{1, 2}}, y = {{1}} }} }} }}",
            dir.path().join("b").display().to_string()
        ),
    )
    .expect("script");
    let out = stp().arg("run").arg(&bad).output().expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.lua:1") && err.contains("2 x and 1 y"),
        "{err}"
    );
}

#[test]
fn lua_training_from_scratch_runs_on_the_shipped_config() {
    // The paper's setting (base "none") on configs/train.ron read as a table with its own
    // field names; its law search belongs to its braking base, so the script drops it.
    let dir = tempfile::tempdir().expect("dir");
    let script = dir.path().join("scratch.lua");
    std::fs::write(
        &script,
        r#"local c = stp.config()
c.model, c.realism, c.iterations, c.samples_per_iteration = "ideal", "none", 1, 200
c.learner.base, c.law_search, c.learner.scale_bounds = "none", nil, nil
c.evaluation.rollouts, c.first_batch, c.initial_noise = 2, "prior", { 1.0, 1.0, 2.0 }
c.exploration.start, c.exploration.decay = 1.0, 1.0
c.learner.value_centres = 50
local log = stp.train{ config = c }
assert(#log == 1 and log[1].eval_return < 0)"#,
    )
    .expect("script");
    succeeds(stp().arg("run").arg(&script));
}

#[test]
fn a_misspelt_training_setting_from_lua_is_refused_naming_it() {
    let dir = tempfile::tempdir().expect("dir");
    for (body, wanted) in [
        (
            "local c = stp.config()\nc.learner.bse = 'none'\nstp.train{ config = c }\n",
            "bse",
        ),
        ("stp.train{ iterations = 1 }\n", "iterations"),
        (
            "local c = stp.config()\nc.sampling.sample_period_s = -1\nstp.evaluate{ config = c }\n",
            "sample_period_s",
        ),
        // The move task: a misspelt option, a value out of its range, a short action, a
        // policy file that is not one.
        ("stp.move_env{ modle = 'ideal' }\n", "modle"),
        ("stp.move_env{ max_episode_s = -1 }\n", "max_episode_s"),
        ("stp.move_env{ model = 'tracked' }\n", "tracked"),
        (
            "local env = stp.move_env{ model = 'ideal' }\nenv:reset(1)\nenv:step({ 1, 2 })\n",
            "3 numbers",
        ),
        ("stp.load_policy('configs/train.ron')\n", "train.ron"),
    ] {
        let script = dir.path().join("bad.lua");
        std::fs::write(&script, body).expect("script");
        let out = stp().arg("run").arg(&script).output().expect("runs");
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(wanted) && err.contains("bad.lua"), "{err}");
    }
}
