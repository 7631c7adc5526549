//! `stp sim` as a separate process: a team in this process drives it over udpm:// in lockstep;
//! and bad arguments fail with one clear line.

use std::process::{Command, Stdio};
use std::time::Duration;

use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{RobotCommand, TeamCommands, Twist2d, VisionFrame};

fn stp() -> Command {
    Command::new(env!("CARGO_BIN_EXE_stp"))
}

/// `stp sim` on `url` in lockstep with the yellow team, no referee, for `seconds`.
fn sim_for_yellow(url: &str, seconds: &str) -> std::process::Child {
    stp()
        .args([
            "sim",
            "--url",
            url,
            "--wait-for",
            "yellow",
            "--seconds",
            seconds,
            "--no-referee",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("stp sim starts")
}

/// Dispatches until nothing arrives for `quiet` seconds; the last vision frame seen.
fn last_frame_when_quiet(
    lcm: &Lcm,
    vision: &lcm_rs::Subscription<lcm_rs::Received<VisionFrame>>,
    quiet: u64,
) -> Option<VisionFrame> {
    let mut last = None;
    while lcm
        .handle_timeout(Duration::from_secs(quiet))
        .expect("handle")
        == lcm_rs::HandleOutcome::Handled
    {
        while let Some(frame) = vision.try_recv() {
            last = Some(frame.message);
        }
    }
    last
}

fn udpm_url() -> String {
    let port = 24000 + (std::process::id() % 4000) as u16;
    format!("udpm://239.255.76.67:{port}?ttl=0")
}

#[test]
fn a_team_in_another_process_drives_the_simulator_in_lockstep_over_udpm() {
    let url = udpm_url();
    let lcm = Lcm::new(&url).expect("udpm (is there a multicast route?)");
    let vision = lcm
        .subscribe_message::<VisionFrame>(channels::VISION)
        .expect("subscribe");
    vision.set_queue_capacity(0);
    let child = stp()
        .args([
            "sim",
            "--url",
            &url,
            "--wait-for",
            "yellow",
            "--seconds",
            "2",
            "--no-referee",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("stp sim starts");
    let mut frames = 0;
    let mut last_x = None;
    let mut first_x = None;
    // Answer every frame: yellow 1 drives forward.
    loop {
        match lcm.handle_timeout(Duration::from_secs(5)).expect("handle") {
            lcm_rs::HandleOutcome::TimedOut => break,
            lcm_rs::HandleOutcome::Handled => {}
        }
        while let Some(received) = vision.try_recv() {
            let frame = received.message;
            frames += 1;
            let robot = frame
                .robots
                .iter()
                .find(|r| r.team == 0 && r.id == 1)
                .expect("yellow 1");
            first_x.get_or_insert(robot.pose.x);
            last_x = Some(robot.pose.x);
            let commands = TeamCommands {
                frame_number: frame.frame_number,
                team: 0,
                num_commands: 1,
                commands: vec![RobotCommand {
                    id: 1,
                    velocity: Twist2d {
                        vx: 1.0,
                        vy: 0.0,
                        omega: 0.0,
                    },
                    ..RobotCommand::default()
                }],
            };
            lcm.publish_message(channels::COMMANDS_YELLOW, &commands)
                .expect("publish");
        }
        if frames >= 200 {
            break;
        }
    }
    let out = child.wait_with_output().expect("stp sim ends");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(frames, 200);
    assert!(stdout.contains("2.00 s simulated, 200 frames"), "{stdout}");
    assert!(stdout.contains(" 0 lockstep timeouts"), "{stdout}");
    assert!(stdout.contains("200 applied"), "{stdout}");
    let moved = last_x.unwrap_or(0.0) - first_x.unwrap_or(0.0);
    assert!(moved > 1.0, "yellow 1 moved {moved} m");
}

#[test]
fn bad_arguments_fail_with_one_clear_line() {
    let out = stp()
        .args(["sim", "--config", "no/such/sim.ron"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("error: no/such/sim.ron: "), "{err}");

    let out = stp()
        .args(["sim", "--realism", "nonsense", "--url", "memq://"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown realism profile \"nonsense\" (known: none, realistic, "),
        "{err}"
    );

    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("sim.ron");
    std::fs::write(&bad, "(field: \"field_div_b.ron\",\n  robot: 7)").expect("write");
    let out = stp()
        .arg("sim")
        .arg("--config")
        .arg(&bad)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("sim.ron:2:"), "{err}");
}

#[test]
fn the_config_files_run_in_process() {
    let config = concat!(env!("CARGO_MANIFEST_DIR"), "/../configs/sim.ron");
    let out = stp()
        .args([
            "sim",
            "--config",
            config,
            "--url",
            "memq://",
            "--seconds",
            "0.3",
            "--model",
            "ideal",
        ])
        .args(["--realism", "realistic", "--seed", "4"])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.starts_with("0.30 s simulated, 30 frames"),
        "{stdout}"
    );
}

#[test]
fn stp_ai_and_stp_skill_drive_a_robot_of_stp_sim_over_udpm() {
    let url = format!(
        "udpm://239.255.76.67:{}?ttl=0",
        28000 + (std::process::id() % 4000) as u16
    );
    let lcm = Lcm::new(&url).expect("udpm");
    let vision = lcm
        .subscribe_message::<VisionFrame>(channels::VISION)
        .expect("subscribe");
    vision.set_queue_capacity(0);
    let telemetry = lcm
        .subscribe_message::<msgs::stp::Telemetry>(channels::TELEMETRY_YELLOW)
        .expect("subscribe");
    telemetry.set_queue_capacity(0);
    let mut ai = stp()
        .args(["ai", "--team", "yellow", "--url", &url])
        .stderr(Stdio::null())
        .spawn()
        .expect("stp ai starts");
    let sim = sim_for_yellow(&url, "5");
    // Wait until the team answers frames, then ask robot 1 to move.
    let mut answering = false;
    for _ in 0..100 {
        lcm.handle_timeout(Duration::from_millis(100))
            .expect("handle");
        if telemetry.try_recv().is_some() {
            answering = true;
            break;
        }
    }
    assert!(answering, "stp ai never answered");
    let status = stp()
        .args([
            "skill", "--team", "yellow", "--robot", "1", "--skill", "pd_move", "--url", &url,
        ])
        .args(["--params", "(target: (x: 0.5, y: -1.0, theta: 0.5))"])
        .status()
        .expect("stp skill runs");
    assert!(status.success());
    let last = last_frame_when_quiet(&lcm, &vision, 3);
    let out = sim.wait_with_output().expect("stp sim ends");
    let _ = ai.kill();
    let _ = ai.wait();
    assert!(out.status.success());
    let last = last.expect("frames");
    assert!(
        last.send_time > 4.9,
        "the simulation stopped at {}",
        last.send_time
    );
    let robot = last
        .robots
        .iter()
        .find(|r| r.team == 0 && r.id == 1)
        .expect("yellow 1");
    let offset = (robot.pose.x - 0.5).hypot(robot.pose.y + 1.0);
    assert!(
        offset < 0.03,
        "yellow 1 ended {offset} m from its target: {:?}",
        robot.pose
    );
}

#[test]
fn stp_ai_plays_the_lua_formation_on_stp_sim() {
    let url = format!(
        "udpm://239.255.76.67:{}?ttl=0",
        32000 + (std::process::id() % 4000) as u16
    );
    let lcm = Lcm::new(&url).expect("udpm");
    let vision = lcm
        .subscribe_message::<VisionFrame>(channels::VISION)
        .expect("subscribe");
    vision.set_queue_capacity(0);
    // The formation play alone (the whole playbook would play offense in a game without referee).
    let plays = tempfile::tempdir().expect("tempdir");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../plays/formation.lua"),
        plays.path().join("formation.lua"),
    )
    .expect("copy");
    // With the helper module it requires.
    std::fs::create_dir(plays.path().join("lib")).expect("mkdir");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../plays/lib/formation.lua"),
        plays.path().join("lib/formation.lua"),
    )
    .expect("copy");
    let mut ai = stp()
        .args(["ai", "--team", "yellow", "--url", &url, "--plays"])
        .arg(plays.path())
        .stderr(Stdio::null())
        .spawn()
        .expect("stp ai starts");
    let sim = sim_for_yellow(&url, "6");
    let last = last_frame_when_quiet(&lcm, &vision, 4);
    let out = sim.wait_with_output().expect("stp sim ends");
    let _ = ai.kill();
    let _ = ai.wait();
    assert!(out.status.success());
    let last = last.expect("frames");
    // Yellow defends the negative goal: the spots of plays/formation.lua mirrored.
    let spots = [
        (-4.2, 0.0),
        (-3.0, 1.0),
        (-3.0, -1.0),
        (-1.8, 0.0),
        (-1.2, 1.8),
        (-1.2, -1.8),
    ];
    for (x, y) in spots {
        let taken = last
            .robots
            .iter()
            .filter(|r| r.team == 0)
            .any(|r| (r.pose.x - x).hypot(r.pose.y - y) < 0.05 && r.pose.theta.abs() < 0.05);
        assert!(taken, "no yellow robot on ({x}, {y}): {:?}", last.robots);
    }
}
