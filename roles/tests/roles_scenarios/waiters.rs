//! A play of three waiters for four robots on the simulated field: the assignment gives each
//! waiter spot its own robot, does not flip once made, leaves the fourth robot idle, and a bad
//! play is refused while the old one keeps running.

use engine::geometry::{Pose, Vec2};
use engine::world::TeamColor;
use roles::policy_trainer::PolicyTrainerParams;
use roles::waiter::WaiterParams;
use roles::{RoleSpec, TeamConfig};
use sim::{ModelKind, SimConfig, Simulator};
use skills::{MoveSkill, SkillCommand};

fn waiter(x: f64, y: f64) -> RoleSpec {
    RoleSpec::Waiter(WaiterParams {
        at: Pose { x, y, theta: 0.0 },
        skill: None,
    })
}

/// A yellow team moving with `pd_move`, no playbook.
fn pd_team() -> roles::Team {
    let config = TeamConfig::new(TeamColor::Yellow, SkillCommand::halt(), MoveSkill::PdMove);
    roles::build::team(
        config,
        None,
        &skills::policy_store::PolicyStore::default(),
        roles::policy_trainer::discard_samples(),
    )
    .expect("team")
}

#[test]
fn waiters_are_assigned_distinct_robots_that_reach_their_spots_and_stay_assigned() {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Ideal;
    config.robots.yellow = 4;
    config.robots.blue = 0;
    config.referee.enabled = false;
    let mut sim = Simulator::new(config);
    let mut team = pd_team();
    let spots = [(-1.0, 1.5), (-1.0, -1.5), (-2.5, 0.0)];
    let play: Vec<_> = spots.iter().map(|&(x, y)| waiter(x, y)).collect();
    team.set_roles("waiters", &play).expect("play");
    // A play with a role that refuses its parameters is refused and the waiters stay.
    let bad_trainer: PolicyTrainerParams =
        ron::from_str("(reset_probability: 2.0)").expect("parameters");
    let bad = vec![waiter(0.0, 0.0), RoleSpec::PolicyTrainer(bad_trainer)];
    let error = team.set_roles("bad", &bad).expect_err("bad parameters");
    assert!(
        error.to_string().contains("policy_trainer")
            && error.to_string().contains("reset_probability"),
        "{error}"
    );
    let mut holders: Vec<Vec<(i32, String)>> = Vec::new();
    for _ in 0..500 {
        let frame = sim.vision_frame();
        let out = team.on_vision(&frame).expect("a good frame");
        assert_eq!(out.telemetry.play, "waiters");
        holders.push(
            out.telemetry
                .robots
                .iter()
                .map(|r| (r.id, r.role.clone()))
                .collect(),
        );
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
    }
    // Each spot has a robot on it; the roles did not change hands after the first second.
    for &(x, y) in &spots {
        let near = sim
            .world
            .robots
            .iter()
            .filter(|r| (r.position - Vec2::new(x, y)).norm() < 0.03)
            .count();
        assert_eq!(near, 1, "spot ({x}, {y})");
    }
    let last = holders.last().expect("frames").clone();
    assert!(
        holders[100..].iter().all(|h| *h == last),
        "assignments flipped"
    );
    assert_eq!(last.iter().filter(|(_, role)| role == "waiter").count(), 3);
    assert_eq!(last.iter().filter(|(_, role)| role == "idle").count(), 1);
}

#[test]
fn a_role_with_a_number_it_cannot_play_is_refused_naming_it() {
    let mut team = pd_team();
    for bad in [waiter(f64::NAN, 0.0), waiter(0.0, 1e308)] {
        let e = team.set_roles("bad", &[bad]).expect_err("refused");
        assert!(
            e.to_string().contains("waiter") && e.to_string().contains("at."),
            "{e}"
        );
    }
}
