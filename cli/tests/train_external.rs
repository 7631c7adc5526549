//! `stp train --url` against `stp sim` in another process over `udpm://`, in lockstep: a short
//! run improves on its starting law and a run stopped after one iteration resumes from its
//! checkpoint to the uninterrupted run's policy, byte for byte; a field killed and started
//! again mid-run is waited for, reported, and the training carries on.

mod support;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use support::{free_udp_port, read_json, stp_in_repo, succeeds, Killed};

/// The shipped training config made small: a law search of one iteration over the law's three
/// parameters, two correction iterations of 200 samples, evaluations of four short moves.
fn tiny_config(dir: &Path, law_search: bool) -> std::path::PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("configs/train.ron")).expect("configs/train.ron");
    let mut text = text
        .replace("iterations: 6,", "iterations: 2,")
        .replace("samples_per_iteration: 2000", "samples_per_iteration: 200")
        .replace("iterations: 15,", "iterations: 1,")
        .replace("candidates: 16", "candidates: 4")
        .replace("moves: 10,", "moves: 2,")
        .replace("support_points: 500", "support_points: 100")
        .replace("value_centres: 300", "value_centres: 50")
        .replace("rollouts: 100, seconds: 5.0", "rollouts: 4, seconds: 2.5")
        // Three parameters: what one iteration of four candidates on two moves can move (the
        // five of the law per direction need a longer search to improve on its start).
        .replace("per_direction: true", "per_direction: false");
    if !law_search {
        let start = text.find("law_search: Some(").expect("a law search");
        let end = start + text[start..].find("    )),").expect("its end") + "    )),".len();
        text.replace_range(start..end, "law_search: None,");
    }
    let path = dir.join(if law_search {
        "tiny.ron"
    } else {
        "tiny-no-search.ron"
    });
    std::fs::write(&path, text).expect("write the config");
    path
}

fn field(url: &str, seed: u64) -> Child {
    stp_in_repo()
        .args([
            "sim",
            "--url",
            url,
            "--mode",
            "lockstep",
            "--wait-for",
            "yellow",
        ])
        .args(["--no-referee", "--seed", &seed.to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("stp sim")
}

fn train(config: &Path, out: &Path, url: &str) -> Command {
    let mut c = stp_in_repo();
    c.args(["train", "--config"])
        .arg(config)
        .arg("--out")
        .arg(out)
        .args(["--url", url, "--team", "yellow", "--robots", "0,1"]);
    c
}

/// The tests run one after the other: each drives a field and a trainer.
static ONE_FIELD_AT_A_TIME: Mutex<()> = Mutex::new(());

#[test]
fn training_on_a_field_in_another_process_improves_and_a_resumed_run_writes_the_same_policy() {
    let _alone = ONE_FIELD_AT_A_TIME
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let dir = tempfile::tempdir().expect("a temporary folder");
    let url = format!("udpm://239.255.76.67:{}?ttl=0", free_udp_port());
    let _field = Killed(vec![field(&url, 7)]);
    let config = tiny_config(dir.path(), true);
    let out = dir.path().join("move.ron");

    succeeds(&mut train(&config, &out, &url));
    let log = read_json(&out.with_extension("json"));
    let start = log["law_search"]["starting_law_reference"]["eval_return"]
        .as_f64()
        .expect("the starting law's return");
    let searched = log["base_law_reference"]["eval_return"]
        .as_f64()
        .expect("the searched law's return");
    let best = log["iterations"][log["best_iteration"].as_u64().expect("best") as usize]
        ["eval_return"]
        .as_f64()
        .expect("the best iteration's return");
    assert!(
        searched > start,
        "the law search improves: {start} -> {searched}"
    );
    assert!(
        best > start,
        "the learned policy improves on its start: {start} -> {best}"
    );
    let whole = std::fs::read(&out).expect("the policy");

    // The same run, stopped after one correction iteration, then resumed from its checkpoint.
    std::fs::remove_file(&out).expect("remove");
    let stopped = succeeds(train(&config, &out, &url).args(["--stop-after", "1"]));
    let said = String::from_utf8_lossy(&stopped.stdout);
    assert!(said.contains("go on with --resume"), "{said}");
    assert!(out.with_extension("checkpoint.json").exists());
    succeeds(train(&config, &out, &url).arg("--resume"));
    let resumed = read_json(&out.with_extension("json"));
    assert_eq!(
        resumed["iterations"].as_array().map(|a| a.len()),
        log["iterations"].as_array().map(|a| a.len()),
        "the resumed run ends with every iteration"
    );
    assert!(
        std::fs::read(&out).expect("the resumed policy") == whole,
        "a resumed run writes the uninterrupted run's policy byte for byte"
    );
}

#[test]
fn a_field_killed_and_started_again_is_waited_for_and_the_training_carries_on() {
    let _alone = ONE_FIELD_AT_A_TIME
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let dir = tempfile::tempdir().expect("a temporary folder");
    let url = format!("udpm://239.255.76.67:{}?ttl=0", free_udp_port());
    let mut fields = Killed(vec![field(&url, 3)]);
    let config = tiny_config(dir.path(), false);
    // Long enough for the field to go away in the middle.
    let text = std::fs::read_to_string(&config).expect("the config");
    std::fs::write(
        &config,
        text.replace("samples_per_iteration: 200", "samples_per_iteration: 1500"),
    )
    .expect("write the config");
    let out = dir.path().join("move.ron");
    let mut trainer = train(&config, &out, &url)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("stp train");
    // Mid-run (the first checkpoint is written once pd_move's evaluation is done): the field
    // goes away for two seconds and a new one starts on the same URL.
    let checkpoint = out.with_extension("checkpoint.json");
    let started = Instant::now();
    while !checkpoint.exists() {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no checkpoint"
        );
        if trainer.try_wait().expect("wait").is_some() {
            let output = trainer.wait_with_output().expect("its output");
            panic!(
                "the training ended early: {}{}",
                String::from_utf8_lossy(&output.stdout),
                String::from_utf8_lossy(&output.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    for f in &mut fields.0 {
        let _ = f.kill();
        let _ = f.wait();
    }
    std::thread::sleep(Duration::from_secs(2));
    fields.0.push(field(&url, 4));
    let started = Instant::now();
    while trainer.try_wait().expect("wait").is_none() {
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "the training did not end"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    let output = trainer.wait_with_output().expect("its output");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr),
    );
    assert!(output.status.success(), "{stdout}{stderr}");
    assert!(
        stderr.contains("no VISION for"),
        "the gap reported: {stderr}"
    );
    let gaps: u32 = stdout
        .split(" gaps")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("the field's counts");
    assert!(gaps >= 1, "{stdout}");
    let log = read_json(&out.with_extension("json"));
    let iterations = log["iterations"].as_array().expect("iterations");
    assert_eq!(iterations.len(), 2);
    assert!(!stdout.contains(" 0 gaps"), "{stdout}");
    assert!(iterations
        .iter()
        .all(|i| i["eval_return"].as_f64().is_some_and(f64::is_finite)));
}
