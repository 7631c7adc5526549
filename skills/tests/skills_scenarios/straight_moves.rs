//! A move that needs a large turn keeps to its line: the robot's firmware ramps its velocity in
//! the robot's own frame, so a command that turns too fast for it, or is turned into the robot
//! frame at a heading the robot has left by the time it acts, turns the velocity with the robot
//! and the path bows. Measured on the truth: the largest distance across the line from start to
//! target, and how far the heading goes beyond the shortest turn.

use crate::support;

use engine::geometry::{wrap_angle, Pose, Vec2};
use sim::ModelKind;

struct Path {
    lateral: f64,
    excursion: f64,
    settled: bool,
}

fn run(skill: skills::MoveSkill, model: ModelKind, start: Pose, target: Pose) -> Path {
    let mut sim = support::field(model, "none", start);
    let from = Vec2::new(start.x, start.y);
    let line = (Vec2::new(target.x, target.y) - from).normalize();
    let turn = wrap_angle(target.theta - start.theta);
    let (mut lateral, mut excursion, mut settled) = (0.0f64, 0.0f64, false);
    let mut heading = start.theta;
    support::drive_command(&mut sim, &skill.to(target), 6.0, |sim, status| {
        let truth = &sim.world.robots[0];
        let offset = truth.position - from;
        lateral = lateral.max((offset.x * line.y - offset.y * line.x).abs());
        // The heading unwrapped from the start, against the shortest turn.
        heading += wrap_angle(truth.heading - heading);
        let turned = (heading - start.theta) * turn.signum();
        excursion = excursion.max(turned - turn.abs()).max(-turned);
        settled = matches!(status, engine::skill::SkillStatus::Succeeded);
        settled
    });
    Path {
        lateral,
        excursion: excursion.to_degrees(),
        settled,
    }
}

#[test]
fn a_move_turning_half_round_keeps_near_its_line() {
    let p = |x, y, theta| Pose { x, y, theta };
    for skill in [skills::MoveSkill::PdMove, skills::MoveSkill::TrajectoryMove] {
        for model in [ModelKind::Ideal] {
            for (start, target) in [
                (p(-2.0, 0.0, 0.0), p(2.0, 0.0, 3.1)),
                (p(1.0, -2.0, 1.0), p(-1.0, 1.5, 1.0 - 3.1)),
            ] {
                let path = run(skill, model, start, target);
                println!(
                    "{skill} {model:?}: lateral {:.0} mm, heading excursion {:.1} deg",
                    path.lateral * 1000.0,
                    path.excursion
                );
                assert!(
                    path.settled,
                    "{skill} {model:?} {start:?} -> {target:?}: not settled"
                );
                // Before the turn was kept within the firmware's ramp and led: 300 mm and more (the
                // wheeled robot still leaves its line by about 0.1 m here).
                assert!(
                    path.lateral < 0.03,
                    "{skill} {model:?} {start:?} -> {target:?}: {:.0} mm off the line",
                    path.lateral * 1000.0
                );
                assert!(
                    path.excursion < 10.0,
                    "{skill} {model:?} {start:?} -> {target:?}: the heading went {:.1} deg \
                     beyond the turn",
                    path.excursion
                );
            }
        }
    }
}
