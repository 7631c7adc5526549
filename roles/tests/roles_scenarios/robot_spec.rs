//! A team's robot spec reaches its skills: a team file naming a slower robot makes the team's
//! moves keep to that robot's limits, while the same play with the built-in robot goes faster.

use engine::geometry::Pose;
use engine::world::TeamColor;
use roles::waiter::WaiterParams;
use roles::RoleSpec;
use sim::{ModelKind, SimConfig, Simulator};
use skills::SkillCommand;

/// The fastest command speed the team sent while one waiter crossed 3 m, and where the robot
/// ended.
fn fastest_command(config: roles::TeamConfig) -> (f64, f64) {
    let mut sim_config = SimConfig::builtin().expect("config");
    sim_config.model = ModelKind::Ideal;
    sim_config.robots.yellow = 1;
    sim_config.robots.blue = 0;
    sim_config.referee.enabled = false;
    let mut sim = Simulator::new(sim_config);
    sim.teleport(
        TeamColor::Yellow,
        0,
        Pose {
            x: -1.5,
            y: 0.0,
            theta: 0.0,
        },
    )
    .expect("teleport");
    let mut team = roles::build::team(
        config,
        None,
        &skills::policy_store::PolicyStore::default(),
        roles::policy_trainer::discard_samples(),
    )
    .expect("team");
    let waiter = RoleSpec::Waiter(WaiterParams {
        at: Pose {
            x: 1.5,
            y: 0.0,
            theta: 0.0,
        },
        skill: None,
    });
    team.set_roles("cross", &[waiter]).expect("play");
    let mut fastest: f64 = 0.0;
    for _ in 0..600 {
        let out = team.on_vision(&sim.vision_frame()).expect("a good frame");
        for c in &out.commands.commands {
            fastest = fastest.max(c.velocity.vx.hypot(c.velocity.vy));
        }
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
    }
    (fastest, sim.world.robots[0].position.x)
}

#[test]
fn a_team_files_robot_sets_the_limits_its_moves_keep_to() {
    let dir = std::env::temp_dir().join(format!("stp-robot-spec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let robot = include_str!("../../../configs/robot.ron");
    assert!(robot.contains("max_speed: 3.0,"));
    std::fs::write(
        dir.join("slow.ron"),
        robot.replacen("max_speed: 3.0,", "max_speed: 1.2,", 1),
    )
    .expect("write");
    std::fs::write(
        dir.join("team.ron"),
        "(move_skill: \"trajectory_move\", robot: \"slow.ron\")",
    )
    .expect("write");
    let setup = roles::team_file::read(&dir.join("team.ron")).expect("team file");
    let builtin = vocab::robot::builtin();
    let field = vocab::FieldConfig::division_b();
    let slow = setup.team_config(TeamColor::Yellow, SkillCommand::halt(), &field, builtin);
    assert_eq!(slow.robot.limits.max_speed, 1.2);
    let (fastest, x) = fastest_command(slow);
    assert!(fastest <= 1.2 + 1e-9, "commanded {fastest:.3} m/s");
    assert!((x - 1.5).abs() < 0.05, "ended at x = {x:.3}");
    // The same file without its robot: the built-in one, and the move goes faster.
    std::fs::write(dir.join("team.ron"), "(move_skill: \"trajectory_move\")").expect("write");
    let setup = roles::team_file::read(&dir.join("team.ron")).expect("team file");
    let usual = setup.team_config(TeamColor::Yellow, SkillCommand::halt(), &field, builtin);
    let (fastest, _) = fastest_command(usual);
    assert!(fastest > 2.0, "commanded {fastest:.3} m/s");
    // A bad robot file is refused naming the robot file and the field.
    std::fs::write(
        dir.join("slow.ron"),
        robot.replacen("max_speed: 3.0,", "max_speed: 0.0,", 1),
    )
    .expect("write");
    std::fs::write(
        dir.join("team.ron"),
        "(move_skill: \"pd_move\", robot: \"slow.ron\")",
    )
    .expect("write");
    let e = roles::team_file::read(&dir.join("team.ron")).expect_err("refused");
    assert!(
        e.contains("slow.ron") && e.contains("limits.max_speed"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
