//! `kick` on the simulated field: from behind, beside and in front of the ball, the robot gets
//! behind it and kicks it into the goal.

use crate::support;

use engine::geometry::{Pose, Vec2};
use engine::skill::SkillStatus;
use sim::ModelKind;

fn kick_into_goal(model: ModelKind, start: Pose, ball: Vec2) -> (bool, bool) {
    let mut sim = support::field(model, "none", start);
    sim.place_ball(ball, Vec2::zeros());
    let params = "(target: (4.6, 0.0), speed: 5.0)";
    let (mut scored, mut succeeded) = (false, false);
    support::drive(&mut sim, "kick", params, 8.0, |sim, status| {
        succeeded |= *status == SkillStatus::Succeeded;
        let b = sim.world.ball.position;
        scored |= b.x > 4.5 && b.y.abs() < 0.5;
        scored
    });
    (scored, succeeded)
}

#[test]
fn the_robot_gets_behind_the_ball_and_kicks_it_into_the_goal() {
    let p = |x, y, theta| Pose { x, y, theta };
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        for (start, ball) in [
            (p(0.0, 0.0, 0.0), Vec2::new(1.0, 0.3)),   // behind the ball
            (p(2.0, 1.0, 3.0), Vec2::new(1.0, -0.5)),  // in front of it, facing away
            (p(1.0, -1.5, 1.5), Vec2::new(1.2, -0.2)), // beside it
        ] {
            let (scored, succeeded) = kick_into_goal(model, start, ball);
            assert!(
                scored,
                "{model:?}: from {start:?} with the ball at {ball:?}: no goal"
            );
            assert!(succeeded, "{model:?}: the skill did not report success");
        }
    }
}
