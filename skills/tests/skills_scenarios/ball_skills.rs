//! `get_ball` ends with the ball on the dribbler; `intercept` meets a rolling ball.

use crate::support;

use engine::geometry::{Pose, Vec2};
use engine::skill::SkillStatus;
use sim::ModelKind;

#[test]
fn get_ball_holds_the_ball_on_the_front_facing_the_target() {
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        for (start, ball) in [
            (
                Pose {
                    x: -1.0,
                    y: 0.0,
                    theta: 0.0,
                },
                Vec2::new(0.5, 0.5),
            ),
            (
                Pose {
                    x: 1.5,
                    y: 1.0,
                    theta: 2.0,
                },
                Vec2::new(0.5, 0.0),
            ),
        ] {
            let mut sim = support::field(model, "none", start);
            sim.place_ball(ball, Vec2::zeros());
            let params = "(facing: (4.5, 0.0))";
            let mut done = false;
            support::drive(&mut sim, "get_ball", params, 8.0, |_, status| {
                done = *status == SkillStatus::Succeeded;
                done
            });
            assert!(done, "{model:?} from {start:?}: never got the ball");
            assert!(
                sim.world.held.is_some(),
                "{model:?}: the dribbler does not hold the ball"
            );
            let r = &sim.world.robots[0];
            let to_goal = Vec2::new(4.5, 0.0) - r.position;
            let error = engine::geometry::wrap_angle(to_goal.y.atan2(to_goal.x) - r.heading);
            assert!(
                error.abs() < 0.15,
                "{model:?}: facing {error} rad off the target"
            );
        }
    }
}

#[test]
fn intercept_meets_a_rolling_ball() {
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        let mut sim = support::field(
            model,
            "none",
            Pose {
                x: 0.0,
                y: -1.5,
                theta: 1.57,
            },
        );
        sim.place_ball(Vec2::new(-3.0, 1.0), Vec2::new(2.5, -0.4));
        let mut met = false;
        support::drive(&mut sim, "intercept", "", 5.0, |sim, _| {
            let gap = (sim.world.ball.position - sim.world.robots[0].position).norm();
            met |= gap < 0.09 + 0.0215 + 0.01;
            met
        });
        assert!(met, "{model:?}: the ball rolled past");
    }
}

#[test]
fn dribble_carries_the_ball_to_the_spot_and_lets_go() {
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        let start = Pose {
            x: -1.0,
            y: -1.0,
            theta: 0.5,
        };
        let mut sim = support::field(model, "none", start);
        sim.place_ball(Vec2::new(0.0, 0.0), Vec2::zeros());
        let spot = Vec2::new(1.5, 1.0);
        let params = "(to: (1.5, 1.0))";
        let mut done = false;
        support::drive(&mut sim, "dribble", params, 12.0, |_, status| {
            done = *status == SkillStatus::Succeeded;
            done
        });
        assert!(done, "{model:?}: never finished placing");
        let off = (sim.world.ball.position - spot).norm();
        assert!(off < 0.08, "{model:?}: the ball lies {off} m from the spot");
        assert!(
            sim.world.held.is_none(),
            "{model:?}: still holding the ball"
        );
        let clear = (sim.world.ball.position - sim.world.robots[0].position).norm();
        assert!(
            clear > 0.15,
            "{model:?}: the robot stays on the ball ({clear} m)"
        );
    }
}
