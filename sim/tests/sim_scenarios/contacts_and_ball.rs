//! Contacts never leave bodies overlapping and never add energy; the ball decelerates as
//! configured; kicker and dribbler work on the flat front.

use crate::support::*;
use msgs::stp::SimControl;
use sim::geometry::Vec2;
use sim::robot::Command;
use sim::{ModelKind, Simulator, TeamColor};

fn assert_no_overlap(sim: &Simulator, context: &str) {
    let world = &sim.world;
    let radius = world.robot_config.radius;
    for (i, a) in world.robots.iter().enumerate() {
        assert!(
            world.field.inside_walls(a.position, radius - 1e-9),
            "{context}: robot {i} at {:?} is in a wall",
            a.position
        );
        for (j, b) in world.robots.iter().enumerate().skip(i + 1) {
            let gap = (a.position - b.position).norm() - 2.0 * radius;
            assert!(
                gap > -1e-6,
                "{context}: robots {i} and {j} overlap by {}",
                -gap
            );
        }
        let (s, c) = a.heading.sin_cos();
        let ball_radius = world.ball_config.radius;
        if let Some(contact) =
            world
                .shape
                .contact(a.position, c, s, world.ball.position, ball_radius, 0.0)
        {
            assert!(
                contact.depth < 1e-6,
                "{context}: ball {} m inside robot {i}",
                contact.depth
            );
        }
    }
}

#[test]
fn robots_driven_into_each_other_and_the_walls_never_overlap() {
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        let mut sim = simulator(model, 6, 6);
        // Everyone drives at full speed towards the same corner, turning.
        for step in 0..600 {
            for team in TeamColor::BOTH {
                for id in 0..6 {
                    let r = robot(&sim, team, id);
                    let to_corner = Vec2::new(4.0, 2.8) - r.position;
                    let (s, c) = r.heading.sin_cos();
                    let local = Vec2::new(
                        c * to_corner.x + s * to_corner.y,
                        -s * to_corner.x + c * to_corner.y,
                    );
                    let v = local.normalize() * 3.0;
                    sim.set_command(team, id, drive([v.x, v.y, 2.0]));
                }
            }
            sim.advance();
            assert_no_overlap(&sim, &format!("{model:?} period {step}"));
        }
        // They all ended in a heap in the corner.
        let in_corner = sim
            .world
            .robots
            .iter()
            .filter(|r| (r.position - Vec2::new(4.0, 2.8)).norm() < 1.0)
            .count();
        assert!(
            in_corner >= 8,
            "{model:?}: only {in_corner} robots reached the corner"
        );
    }
}

#[test]
fn a_ball_shot_among_resting_robots_only_loses_energy() {
    // Ideal robots told to stand still, a fast ball bouncing between them and the walls.
    let mut sim = simulator(ModelKind::Ideal, 6, 6);
    for team in TeamColor::BOTH {
        for id in 0..6 {
            sim.set_command(team, id, Command::default());
        }
    }
    let control = SimControl {
        teleport_ball: true,
        // Straight at yellow 5 of the kickoff formation, at (-2.03, 0.56).
        ball_position: [-3.5, 0.6, 0.0215],
        ball_velocity: [6.5, -0.2, 0.0],
        ..SimControl::default()
    };
    sim.apply_control(&control).expect("valid control");
    let mut energy = sim.world.kinetic_energy();
    let initial = energy;
    let mut touched_robot = false;
    for step in 0..5000 {
        sim.step_physics();
        let now = sim.world.kinetic_energy();
        assert!(
            now <= energy + 1e-12,
            "step {step}: energy rose from {energy} to {now}"
        );
        energy = now;
        touched_robot |= sim.world.events.last_team().is_some();
        for team in TeamColor::BOTH {
            for id in 0..6 {
                sim.set_command(team, id, Command::default());
            }
        }
    }
    assert!(touched_robot, "the ball never met a robot");
    assert!(energy < initial * 0.5);
}

proptest::proptest! {
    #[test]
    fn resolving_robot_contacts_never_adds_energy(
        bodies in proptest::collection::vec(
            (-4.7f64..4.7, -3.2f64..3.2, -3.0f64..3.0, -3.0f64..3.0), 2..12)
    ) {
        let sim = simulator(ModelKind::Ideal, 0, 0);
        let field = sim.world.field.clone();
        let config = sim.config().robot.clone();
        let mut robots: Vec<sim::robot::Robot> = bodies
            .iter()
            .enumerate()
            .map(|(i, &(x, y, vx, vy))| {
                let mut r = sim::robot::Robot::new(TeamColor::Yellow, i as u32, Vec2::new(x, y), 0.0);
                r.velocity = Vec2::new(vx, vy);
                r
            })
            .collect();
        let before: f64 = robots.iter().map(|r| r.kinetic_energy(&config)).sum();
        sim::contacts::resolve_robots(&mut robots, &field, config.radius);
        let after: f64 = robots.iter().map(|r| r.kinetic_energy(&config)).sum();
        proptest::prop_assert!(after <= before + 1e-9, "energy {} -> {}", before, after);
    }
}

#[test]
fn ball_deceleration_matches_the_config() {
    let mut sim = simulator(ModelKind::Ideal, 0, 0);
    let c = sim.config().ball.clone();
    sim.place_ball(Vec2::new(-4.0, 0.0), Vec2::new(5.0, 0.0));
    let dt = sim.config().physics_step_s;
    let mut speeds = Vec::new();
    for _ in 0..4000 {
        sim.step_physics();
        speeds.push(sim.world.ball.velocity.norm());
    }
    let deceleration = |k: usize| (speeds[k] - speeds[k + 1]) / dt;
    // Sliding at first, rolling once below the roll speed (0.64 of 5 m/s).
    assert!((deceleration(10) - c.sliding_deceleration).abs() < 1e-6);
    let rolling_from = (0..speeds.len() - 1)
        .position(|k| deceleration(k) < c.sliding_deceleration / 2.0)
        .expect("starts rolling");
    assert!((deceleration(rolling_from + 10) - c.rolling_deceleration).abs() < 1e-6);
    let expected_switch = (5.0 - 5.0 * c.roll_speed_ratio) / c.sliding_deceleration;
    let switch_time = (rolling_from + 1) as f64 * dt;
    assert!(
        (switch_time - expected_switch).abs() < 0.01,
        "rolls from {switch_time} s, expected {expected_switch} s"
    );
}

#[test]
fn the_kicker_fires_on_the_front_at_the_commanded_speed_capped_by_the_rules() {
    for (asked, expected) in [(4.0, 4.0), (12.0, 6.5)] {
        let mut sim = simulator(ModelKind::Ideal, 1, 0);
        place(&mut sim, TeamColor::Yellow, 0, 0.0, 0.0, 0.0);
        let front = sim.config().robot.front_distance + sim.config().ball.radius;
        sim.place_ball(Vec2::new(front + 0.001, 0.0), Vec2::zeros());
        let kick = Command {
            kick_speed: asked,
            ..Command::default()
        };
        sim.set_command(TeamColor::Yellow, 0, kick);
        sim.advance();
        let v = sim.world.ball.velocity;
        assert!(
            (v.x - expected).abs() < 0.05,
            "asked {asked}: ball at {v:?}"
        );
        assert!(v.y.abs() < 1e-9);
        assert_eq!(sim.world.events.last_team(), Some(TeamColor::Yellow));
    }
    // Behind the robot nothing fires.
    let mut sim = simulator(ModelKind::Ideal, 1, 0);
    place(&mut sim, TeamColor::Yellow, 0, 0.0, 0.0, 0.0);
    sim.place_ball(Vec2::new(-0.112, 0.0), Vec2::zeros());
    sim.set_command(
        TeamColor::Yellow,
        0,
        Command {
            kick_speed: 5.0,
            ..Command::default()
        },
    );
    sim.advance();
    assert!(sim.world.ball.velocity.norm() < 0.1);
}

#[test]
fn the_dribbler_holds_the_ball_while_the_robot_turns_and_moves() {
    let mut sim = simulator(ModelKind::Wheels, 1, 0);
    place(&mut sim, TeamColor::Yellow, 0, 0.0, 0.0, 0.0);
    let front = sim.config().robot.front_distance + sim.config().ball.radius;
    sim.place_ball(Vec2::new(front + 0.001, 0.0), Vec2::zeros());
    let dribble = Command {
        velocity: [0.3, 0.0, 1.0],
        dribbler: 1.0,
        ..Command::default()
    };
    for _ in 0..200 {
        sim.set_command(TeamColor::Yellow, 0, dribble);
        sim.advance();
        let r = robot(&sim, TeamColor::Yellow, 0);
        let offset = sim.world.ball.position - r.position;
        let (s, c) = r.heading.sin_cos();
        let ahead = c * offset.x + s * offset.y;
        assert!(
            (ahead - front).abs() < 0.005,
            "ball {ahead} m ahead of the centre, held {:?}, t {}",
            sim.world.held,
            sim.time()
        );
    }
    assert!(sim.world.held.is_some());
    // Dribbler off: the ball stays behind when the robot backs away.
    let back = Command {
        velocity: [-1.0, 0.0, 0.0],
        ..Command::default()
    };
    run_with(&mut sim, TeamColor::Yellow, 0, back, 50);
    assert!(sim.world.held.is_none());
    let gap = (sim.world.ball.position - robot(&sim, TeamColor::Yellow, 0).position).norm();
    assert!(gap > 0.2, "ball followed the robot: {gap} m");
}
