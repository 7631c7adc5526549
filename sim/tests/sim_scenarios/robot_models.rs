//! The two robot models: the ideal one settles at the commanded velocity; the wheeled one
//! responds differently by direction; both keep to the robot's limits.

use crate::support::*;
use sim::{ModelKind, TeamColor};

const Y: TeamColor = TeamColor::Yellow;

#[test]
fn ideal_robot_settles_at_the_commanded_velocity() {
    for command in [
        [1.5, 0.0, 0.0],
        [0.0, -2.0, 0.0],
        [1.0, 1.0, 2.0],
        [-0.5, 0.3, -4.0],
    ] {
        let mut sim = simulator(ModelKind::Ideal, 1, 0);
        place(&mut sim, Y, 0, 0.0, 0.0, 0.3);
        run_with(&mut sim, Y, 0, drive(command), 150);
        let v = robot(&sim, Y, 0).body_velocity();
        for axis in 0..3 {
            assert!(
                (v[axis] - command[axis]).abs() < 1e-3,
                "command {command:?}: settled at {v:?}"
            );
        }
    }
}

/// Time until the robot's speed first reaches 90 % of a 2 m/s command in `direction` (robot
/// frame), and how far its heading turned meanwhile, with no rotation commanded.
fn response(model: ModelKind, direction: f64) -> (f64, f64) {
    let mut sim = simulator(model, 1, 0);
    place(&mut sim, Y, 0, -3.0, -2.0, 0.0);
    let (s, c) = direction.sin_cos();
    let command = drive([2.0 * c, 2.0 * s, 0.0]);
    for period in 1..400 {
        sim.set_command(Y, 0, command);
        sim.advance();
        let r = robot(&sim, Y, 0);
        if speed(r.velocity) >= 1.8 {
            return (period as f64 * 0.01, r.heading.abs());
        }
    }
    panic!("never reached 1.8 m/s in direction {direction}");
}

#[test]
fn wheeled_robot_responds_differently_by_direction() {
    use std::f64::consts::FRAC_PI_4;
    let (forward, forward_turn) = response(ModelKind::Wheels, 0.0);
    let (sideways, _) = response(ModelKind::Wheels, 2.0 * FRAC_PI_4);
    let (diagonal, diagonal_turn) = response(ModelKind::Wheels, FRAC_PI_4);
    // Forward has the most wheel projection: fastest.
    assert!(
        sideways > forward * 1.1,
        "forward {forward} s, sideways {sideways} s"
    );
    assert!(
        diagonal > forward * 1.1,
        "forward {forward} s, diagonal {diagonal} s"
    );
    // A diagonal move turns the robot although no rotation was commanded; forward does not.
    assert!(forward_turn < 0.01, "forward turned {forward_turn} rad");
    assert!(
        diagonal_turn > 0.1,
        "diagonal turned only {diagonal_turn} rad"
    );
    // The ideal model has no such preference.
    let (ideal_forward, _) = response(ModelKind::Ideal, 0.0);
    let (ideal_diagonal, ideal_turn) = response(ModelKind::Ideal, FRAC_PI_4);
    assert!((ideal_forward - ideal_diagonal).abs() < 0.011);
    assert!(ideal_turn < 1e-9);
}

#[test]
fn a_fast_stop_of_the_wheeled_robot_overshoots_the_ideal_stop() {
    // Braking from 3 m/s: the limiter asks for 6 m/s^2, the motors cannot give it, so the wheeled
    // robot runs further than the ideal one would.
    let stop_distance = |model| {
        let mut sim = simulator(model, 1, 0);
        place(&mut sim, Y, 0, -4.0, 0.0, 0.0);
        run_with(&mut sim, Y, 0, drive([3.0, 0.0, 0.0]), 150);
        let start = robot(&sim, Y, 0).position.x;
        run_with(&mut sim, Y, 0, drive([0.0, 0.0, 0.0]), 200);
        robot(&sim, Y, 0).position.x - start
    };
    let ideal = stop_distance(ModelKind::Ideal);
    let wheels = stop_distance(ModelKind::Wheels);
    assert!(wheels > ideal * 1.2, "wheels {wheels} m, ideal {ideal} m");
}

#[test]
fn both_models_keep_to_the_speed_and_acceleration_limits() {
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        let mut sim = simulator(model, 1, 0);
        place(&mut sim, Y, 0, 0.0, 0.0, 0.0);
        let limits = sim.config().robot.limits.clone();
        let mut previous = robot(&sim, Y, 0).velocity;
        // A command sequence far beyond the limits, changing direction abruptly. (Turning while
        // moving swings the field-frame velocity with the robot, as commanded: that is not the
        // limiter's business, so translation and rotation are tested apart.)
        let commands = [
            [8.0, 0.0, 0.0],
            [-8.0, 3.0, 0.0],
            [0.0, 8.0, 0.0],
            [5.0, -5.0, 0.0],
        ];
        for (k, command) in commands.iter().cycle().take(40).enumerate() {
            // Keep inside the field: come back to the centre every other leg.
            if k % 4 == 0 {
                place(&mut sim, Y, 0, 0.0, 0.0, 0.0);
                previous = robot(&sim, Y, 0).velocity;
            }
            for _ in 0..25 {
                sim.set_command(Y, 0, drive(*command));
                sim.advance();
                let v = robot(&sim, Y, 0).velocity;
                assert!(
                    speed(v) <= limits.max_speed * 1.02,
                    "{model:?}: speed {} m/s",
                    speed(v)
                );
                let acceleration = speed(v - previous) / 0.01;
                assert!(
                    acceleration <= limits.max_deceleration * 1.05,
                    "{model:?}: acceleration {acceleration} m/s^2"
                );
                previous = v;
            }
        }
    }
}

#[test]
fn both_models_keep_to_the_rotation_limits() {
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        let mut sim = simulator(model, 1, 0);
        place(&mut sim, Y, 0, 0.0, 0.0, 0.0);
        let limits = sim.config().robot.limits.clone();
        let mut previous = 0.0;
        for command in [40.0, -40.0, 0.0, 15.0] {
            for _ in 0..60 {
                sim.set_command(Y, 0, drive([0.0, 0.0, command]));
                sim.advance();
                let omega = robot(&sim, Y, 0).angular;
                // The wheels follow the limited setpoint through PI controllers, which overshoot
                // it a little when the ramp ends.
                let (speed_tolerance, tolerance) = if model == ModelKind::Ideal {
                    (1.001, 1.02)
                } else {
                    (1.03, 1.1)
                };
                assert!(
                    omega.abs() <= limits.max_angular_speed * speed_tolerance,
                    "{model:?}: {omega} rad/s"
                );
                let alpha = (omega - previous).abs() / 0.01;
                assert!(
                    alpha <= limits.max_angular_acceleration * tolerance,
                    "{model:?}: {alpha} rad/s^2"
                );
                previous = omega;
            }
        }
    }
}

/// Seconds from the last command of a robot at 1.3 m/s until it is at rest (below 2 cm/s).
fn stop_after_commands_end(model: ModelKind) -> f64 {
    let mut sim = simulator(model, 1, 0);
    place(&mut sim, Y, 0, -3.0, 0.0, 0.0);
    run_with(&mut sim, Y, 0, drive([1.3, 0.0, 0.0]), 200);
    assert!((speed(robot(&sim, Y, 0).velocity) - 1.3).abs() < 0.05);
    let quiet_from = sim.time();
    while speed(robot(&sim, Y, 0).velocity) > 0.02 {
        sim.advance();
        assert!(sim.time() - quiet_from < 3.0, "still moving");
    }
    sim.time() - quiet_from
}

#[test]
fn when_commands_stop_the_robot_stops_at_once_after_the_command_timeout() {
    // Real SSL firmware brakes at once when the radio goes quiet: after the 0.1 s command
    // timeout the robot brakes at the firmware's deceleration limit, and the wheeled one as
    // hard as the carpet's traction allows.
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        let t = stop_after_commands_end(model);
        assert!(
            t < 0.5,
            "{model:?}: at rest {t:.2} s after the last command"
        );
    }
}
