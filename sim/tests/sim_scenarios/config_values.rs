//! Every number of every config file the simulator reads is checked: each one in turn set to
//! NaN, inf, -1, 0 and 1e300 is refused with an error naming the file and the field, unless
//! listed here as valid; nothing panics, and a run of every config that loads starts. A config
//! path that is not a regular file is refused without blocking.

use std::path::{Path, PathBuf};

use sim::{SimConfig, Simulator};
use vocab::config_file::senseless_values_accepted;

/// The shipped configs copied into a temporary folder.
fn copy_of_configs() -> tempfile::TempDir {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs");
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::create_dir(dir.path().join("realism")).expect("mkdir");
    for name in [
        "sim.ron",
        "field_div_b.ron",
        "robot.ron",
        "ball.ron",
        "realism/none.ron",
        "realism/realistic.ron",
    ] {
        std::fs::copy(root.join(name), dir.path().join(name)).expect("copy");
    }
    dir
}

/// Loads the run, and runs a few frames of what loads.
fn load_and_run(sim_ron: &Path) -> Result<(), String> {
    let config = SimConfig::load(sim_ron).map_err(|e| e.to_string())?;
    let mut sim = Simulator::new(config);
    for _ in 0..5 {
        sim.advance();
    }
    Ok(())
}

/// `file` (in the copied folder) with each number senseless in turn, loaded through `load`.
fn wrong_values(dir: &Path, file: &str, allowed: &[(&str, &str)]) -> Vec<String> {
    let path: PathBuf = dir.join(file);
    let original = std::fs::read_to_string(&path).expect("read");
    let name = path.display().to_string();
    let wrong = senseless_values_accepted(&name, &original, allowed, |_, text| {
        std::fs::write(&path, text).map_err(|e| e.to_string())?;
        if let Some(profile) = file.strip_prefix("realism/") {
            // A profile is loaded when asked for (sim.ron names "none").
            let source = sim::load::RealismSource::Dir(dir.join("realism"));
            let profile = profile.trim_end_matches(".ron");
            source.load(profile).map_err(|e| e.to_string())?;
        }
        load_and_run(&dir.join("sim.ron"))
    });
    std::fs::write(&path, original).expect("restore");
    wrong
}

#[test]
fn every_number_of_every_sim_config_file_is_checked() {
    let dir = copy_of_configs();
    load_and_run(&dir.path().join("sim.ron")).expect("the shipped configs load");
    let zero = |fields: &[&'static str]| -> Vec<(&'static str, &'static str)> {
        fields.iter().map(|f| (*f, "0")).collect()
    };
    // Valid zeros: any seed, an empty team, a referee that does not pause.
    let sim_ron = zero(&[
        "seed",
        "robots.yellow",
        "robots.blue",
        "referee.half_time_s",
        "referee.stop_s",
        "referee.prepare_kickoff_s",
        "referee.free_kick_timeout_s",
    ]);
    let field = zero(&["boundary_width"]);
    // Frictionless, never stopping by itself, dead bounces: physics.
    let ball = zero(&[
        "sliding_deceleration",
        "rolling_deceleration",
        "roll_speed_ratio",
        "stop_speed",
        "restitution_robot",
        "restitution_wall",
        "restitution_ground",
    ]);
    let mut robot = zero(&[
        "wheels.velocity_gain",
        "wheels.integral_gain",
        "wheels.feedforward_inertia",
        "wheels.friction",
        "wheels.viscous",
        "wheels.roller_viscous",
        "wheels.center_of_mass_height",
        "kicker.recharge_s",
        "dribbler.max_grip_acceleration",
        // A robot that answers at once.
        "command_latency_s",
    ]);
    for angle in [
        "wheels.angles_deg.0",
        "wheels.angles_deg.1",
        "wheels.angles_deg.2",
        "wheels.angles_deg.3",
    ] {
        robot.extend([(angle, "0"), (angle, "-1")]);
    }
    // A profile may leave out any effect (camera rate 0: a capture in every frame).
    let realism = zero(&[
        "camera_rate_hz",
        "vision_delay_s",
        "command_delay_s",
        "command_loss_probability",
        "position_noise_m",
        "angle_noise_rad",
        "velocity_noise_mps",
        "ball_noise_m",
        "robot_miss_probability",
        "ball_miss_probability",
    ]);
    let mut wrong = Vec::new();
    for (file, allowed) in [
        ("sim.ron", &sim_ron),
        ("field_div_b.ron", &field),
        ("robot.ron", &robot),
        ("ball.ron", &ball),
        ("realism/none.ron", &realism),
        ("realism/realistic.ron", &realism),
    ] {
        wrong.extend(wrong_values(dir.path(), file, allowed));
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_measured_bad_values_are_refused_naming_file_and_field() {
    let dir = copy_of_configs();
    let sim_ron = dir.path().join("sim.ron");
    let text = std::fs::read_to_string(&sim_ron).expect("read");
    for (from, to, field) in [
        // Panicked in Duration::from_secs_f64 once the node waited for a team.
        (
            "lockstep_timeout_s: 1.0",
            "lockstep_timeout_s: 1e300",
            "lockstep_timeout_s",
        ),
        (
            "half_duration_s: 300.0",
            "half_duration_s: NaN",
            "referee.half_duration_s",
        ),
        (
            "half_duration_s: 300.0",
            "half_duration_s: -300.0",
            "referee.half_duration_s",
        ),
        // So fine that a control period took billions of steps.
        (
            "physics_step_s: 0.001",
            "physics_step_s: 1e-300",
            "physics_step_s",
        ),
        ("yellow: 6", "yellow: 7", "robots.yellow"),
    ] {
        assert!(text.contains(from), "{from}");
        std::fs::write(&sim_ron, text.replace(from, to)).expect("write");
        let e = SimConfig::load(&sim_ron).expect_err(to).to_string();
        assert!(
            e.starts_with(&sim_ron.display().to_string()) && e.contains(field),
            "{to}: {e}"
        );
    }
    std::fs::write(&sim_ron, &text).expect("write");
    let realistic = dir.path().join("realism/realistic.ron");
    let profile = std::fs::read_to_string(&realistic).expect("read");
    std::fs::write(
        &realistic,
        profile.replace("camera_rate_hz: 62.5", "camera_rate_hz: 0.001"),
    )
    .expect("write");
    let e = sim::load::RealismSource::Dir(dir.path().join("realism"))
        .load("realistic")
        .expect_err("a camera every 1000 s")
        .to_string();
    assert!(
        e.contains("realistic.ron") && e.contains("camera_rate_hz"),
        "{e}"
    );
}

#[test]
fn a_config_path_that_is_no_regular_file_is_refused_without_blocking() {
    let dir = copy_of_configs();
    let started = std::time::Instant::now();
    let mut paths = vec![PathBuf::from("/dev/zero"), dir.path().to_path_buf()];
    let fifo = dir.path().join("fifo.ron");
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        paths.push(fifo.clone());
    }
    for path in &paths {
        let e = SimConfig::load(path).expect_err("not a file").to_string();
        assert!(
            e.contains(&path.display().to_string()) && e.contains("not a regular file"),
            "{e}"
        );
    }
    // Named by sim.ron: the field file.
    let sim_ron = dir.path().join("sim.ron");
    let text = std::fs::read_to_string(&sim_ron).expect("read");
    for target in ["/dev/zero", "fifo.ron"] {
        let named = text.replace("\"field_div_b.ron\"", &format!("{target:?}"));
        std::fs::write(&sim_ron, named).expect("write");
        let e = SimConfig::load(&sim_ron).expect_err(target).to_string();
        assert!(
            e.contains(target) && e.contains("not a regular file"),
            "{e}"
        );
    }
    // Too large.
    let big = dir.path().join("big.ron");
    std::fs::File::create(&big)
        .and_then(|f| f.set_len(vocab::config_file::MAX_CONFIG_BYTES + 1))
        .expect("sparse file");
    let e = SimConfig::load(&big).expect_err("too large").to_string();
    assert!(e.contains("big.ron") && e.contains("at most"), "{e}");
    assert!(started.elapsed() < std::time::Duration::from_secs(5));
}

#[test]
fn a_robot_teleported_faster_than_its_motors_drive_is_no_panic() {
    // 25 m/s is within the teleport check (10 times the robot's top speed) but beyond the
    // wheels' no-load speed: the motor's torque range was empty and `f64::clamp` panicked.
    use msgs::stp::{Pose2d, RobotTeleport, SimControl, Twist2d};
    let mut config = SimConfig::builtin().expect("valid");
    config.model = sim::ModelKind::Wheels;
    config.referee.enabled = false;
    let mut sim = Simulator::new(config);
    let control = SimControl {
        num_teleports: 1,
        teleports: vec![RobotTeleport {
            team: 0,
            id: 0,
            present: true,
            pose: Pose2d {
                x: -4.0,
                y: 0.0,
                theta: 0.0,
            },
            velocity: Twist2d {
                vx: 25.0,
                vy: 0.0,
                omega: 50.0,
            },
        }],
        ..SimControl::default()
    };
    sim.apply_control(&control).expect("applied");
    for _ in 0..50 {
        sim.advance();
    }
    assert!(sim.world.robots[0].velocity.norm() < 25.0);
}

/// The shipped robot variants and every realism profile load and run: each profile file is
/// built in under its name (a run anywhere finds it), and each robot file is a robot.
#[test]
fn the_shipped_robot_variants_and_realism_profiles_load_and_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs");
    let builtin = SimConfig::builtin().expect("the built-in config");
    let mut profiles = 0;
    for entry in std::fs::read_dir(root.join("realism")).expect("configs/realism") {
        let path = entry.expect("an entry").path();
        let name = path.file_stem().and_then(|s| s.to_str()).expect("a name");
        let built_in = builtin
            .realism_source
            .load(name)
            .unwrap_or_else(|e| panic!("{name} is not built in: {e}"));
        let from_file: sim::config::RealismProfile = vocab::config_file::parse_ron(
            &std::fs::read_to_string(&path).expect("read"),
            &path.display().to_string(),
        )
        .expect("parses");
        assert_eq!(built_in, from_file, "{name}: the built-in copy is the file");
        profiles += 1;
    }
    assert!(profiles >= 3);
    for entry in std::fs::read_dir(root.join("robots")).expect("configs/robots") {
        let path = entry.expect("an entry").path();
        let text = std::fs::read_to_string(&path).expect("read");
        let robot = vocab::RobotConfig::from_ron(&path.display().to_string(), &text)
            .unwrap_or_else(|e| panic!("{e}"));
        let mut config = builtin.clone();
        config.robot = robot;
        let mut sim = Simulator::new(config);
        for _ in 0..10 {
            sim.advance();
        }
    }
}
