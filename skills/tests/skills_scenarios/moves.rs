//! Scenario tests of the move skills on the simulated field (in-process): the skill sees the
//! world through the tracker, its commands go to the simulator as team commands, and the checks
//! are "eventually within 2 cm and 2 degrees, and stays there".

use crate::support;

use engine::geometry::{Pose, Vec2};
use engine::skill::Command;
use sim::ModelKind;

struct Outcome {
    /// First time within tolerance for good (s from the start), if it happened.
    reached: Option<f64>,
    final_offset: f64,
    final_angle: f64,
}

/// Drives yellow 0 from `start` to `target` with the named skill for at most `seconds`.
fn run(
    skill: &str,
    model: ModelKind,
    realism: &str,
    start: Pose,
    target: Pose,
    seconds: f64,
) -> Outcome {
    let mut sim = support::field(model, realism, start);
    let command = skill
        .parse::<skills::MoveSkill>()
        .expect("a move skill")
        .to(target);
    let (mut reached, mut inside_since) = (None, None::<f64>);
    support::drive_command(&mut sim, &command, seconds, |sim, _status| {
        // Judge on the truth, not the estimate.
        let truth = &sim.world.robots[0];
        let offset = (truth.position - Vec2::new(target.x, target.y)).norm();
        let angle = engine::geometry::wrap_angle(truth.heading - target.theta).abs();
        if offset < 0.02 && angle < 2f64.to_radians() {
            let since = *inside_since.get_or_insert(sim.time());
            if reached.is_none() && sim.time() - since >= 0.5 {
                reached = Some(since);
            }
        } else {
            inside_since = None;
            reached = None;
        }
        false
    });
    let truth = &sim.world.robots[0];
    Outcome {
        reached,
        final_offset: (truth.position - Vec2::new(target.x, target.y)).norm(),
        final_angle: engine::geometry::wrap_angle(truth.heading - target.theta).abs(),
    }
}

fn moves() -> Vec<(Pose, Pose)> {
    let p = |x, y, theta| Pose { x, y, theta };
    vec![
        (p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0)),
        (p(-3.0, -2.0, 0.0), p(1.0, 1.0, 1.5)),
        (p(2.0, 1.0, 3.0), p(-0.5, -1.5, -2.0)),
        (p(0.0, 0.0, 1.0), p(0.0, 2.5, 1.0)),
        (p(-1.0, 1.0, -1.0), p(-1.3, 0.6, 2.5)),
        (p(3.0, -2.0, 0.5), p(-3.5, 2.0, 0.5)),
    ]
}

fn check_all(skill: &str, model: ModelKind, realism: &str, limit: f64, tolerance: f64) {
    for (start, target) in moves() {
        let distance = (Vec2::new(target.x, target.y) - Vec2::new(start.x, start.y)).norm();
        let out = run(skill, model, realism, start, target, limit);
        if tolerance <= 0.02 {
            assert!(
                out.reached.is_some(),
                "{skill} {model:?} {realism}: {start:?} -> {target:?} ({distance:.2} m) not settled within {limit} s: \
                 ended {:.3} m / {:.1} deg off",
                out.final_offset,
                out.final_angle.to_degrees()
            );
        }
        assert!(
            out.final_offset < tolerance && out.final_angle < 3f64.to_radians(),
            "{skill} {model:?} {realism}: {start:?} -> {target:?} ended {:.3} m / {:.1} deg off",
            out.final_offset,
            out.final_angle.to_degrees()
        );
    }
}

#[test]
fn pd_move_reaches_every_target_in_both_models() {
    check_all("pd_move", ModelKind::Ideal, "none", 8.0, 0.02);
    check_all("pd_move", ModelKind::Wheels, "none", 8.0, 0.02);
}

#[test]
fn trajectory_move_reaches_every_target_in_both_models() {
    check_all("trajectory_move", ModelKind::Ideal, "none", 8.0, 0.02);
    check_all("trajectory_move", ModelKind::Wheels, "none", 8.0, 0.02);
}

#[test]
fn both_move_skills_cope_with_realistic_vision() {
    check_all("pd_move", ModelKind::Wheels, "realistic", 8.0, 0.03);
    check_all("trajectory_move", ModelKind::Wheels, "realistic", 8.0, 0.03);
}

#[test]
fn trajectory_move_is_near_the_time_optimal_bound() {
    // 4 m straight ahead: the bound is 2.33 s; the replanned move arrives within 30 % of it.
    let start = Pose {
        x: -2.0,
        y: 0.0,
        theta: 0.0,
    };
    let target = Pose {
        x: 2.0,
        y: 0.0,
        theta: 0.0,
    };
    let bound = engine::trajectory::time_to_reach(
        Vec2::new(-2.0, 0.0),
        Vec2::zeros(),
        Vec2::new(2.0, 0.0),
        3.0,
        3.0,
    );
    let out = run(
        "trajectory_move",
        ModelKind::Ideal,
        "none",
        start,
        target,
        6.0,
    );
    let reached = out.reached.expect("reached");
    assert!(
        reached < 1.3 * bound,
        "reached after {reached} s, bound {bound} s"
    );
    assert!(
        reached > 0.95 * bound,
        "faster than the bound? {reached} s vs {bound} s"
    );
}

#[test]
fn unknown_skills_and_bad_parameters_are_refused_naming_them() {
    let error = skills::SkillCommand::parse("teleport", "").expect_err("unknown");
    assert!(
        error.to_string().contains(
            "known: dribble, get_ball, gp_move, halt, intercept, kick, pd_move, stop, trajectory_move, velocity"
        ),
        "{error}"
    );
    let error = skills::SkillCommand::parse("pd_move", "(target: (x: 1.0, y: 2.0))")
        .expect_err("missing theta");
    assert!(
        error.to_string().contains("pd_move") && error.to_string().contains("theta"),
        "{error}"
    );
    // Every name a command can give has a skill in the registry.
    let registry = skills::registry();
    assert_eq!(
        {
            let mut names = skills::SkillCommand::skill_names().to_vec();
            names.sort_unstable();
            names
        },
        registry.names()
    );
}

#[test]
fn trajectory_move_keeps_to_limits_given_in_its_parameters() {
    let start = Pose::default();
    let target = Pose {
        x: 3.0,
        y: 0.0,
        theta: 0.0,
    };
    let mut sim = support::field(ModelKind::Ideal, "none", start);
    let params =
        "(target: (x: 3.0, y: 0.0, theta: 0.0), limits: (max_speed: 1.0, max_acceleration: 2.0, \
         max_angular_speed: 8.0, max_angular_acceleration: 40.0, position_tolerance: 0.02, \
         angle_tolerance: 0.035, settle_speed: 0.1))";
    let mut peak = 0.0f64;
    support::drive(&mut sim, "trajectory_move", params, 6.0, |sim, _| {
        peak = peak.max(sim.world.robots[0].velocity.norm());
        false
    });
    let offset = (sim.world.robots[0].position - Vec2::new(target.x, target.y)).norm();
    assert!(offset < 0.02, "did not arrive: {offset} m off");
    assert!(
        peak < 1.1 && peak > 0.9,
        "peak speed {peak} m/s with a 1 m/s limit"
    );
}
