//! The restart plays with the referee's command set by hand: their kickoff and free kick, both
//! penalties, our ball placement, and the defence play taking over when an opponent is first
//! to the ball in our half. Yellow (defending x < 0) runs the shipped playbook; blue stands.

use crate::support;

use engine::world::TeamColor;
use roles::Team;
use sim::geometry::Vec2;
use sim::referee::{
    BALL_PLACEMENT_YELLOW, DIRECT_FREE_BLUE, FORCE_START, PREPARE_KICKOFF_BLUE,
    PREPARE_PENALTY_BLUE, PREPARE_PENALTY_YELLOW,
};
use sim::{ModelKind, SimConfig, Simulator};

/// A field with the automatic referee off, the command fixed to `command`, the ball at `ball`.
fn field(command: vocab::RefereeCommand, ball: Vec2) -> (Simulator, Team) {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    config.referee.enabled = false;
    // One opponent, parked in a corner unless a test moves it.
    config.robots.blue = 1;
    let mut sim = Simulator::new(config);
    let model = sim.world.model.clone();
    if let Some(i) = sim.world.robot_index(TeamColor::Blue, 0) {
        sim.world.robots[i].teleport(Vec2::new(4.0, 2.8), 0.0, Vec2::zeros(), 0.0, &model);
    }
    sim.referee.command = command;
    sim.referee.command_counter += 1;
    sim.place_ball(ball, Vec2::zeros());
    (sim, support::team_with(TeamColor::Yellow, None))
}

/// Runs yellow for `seconds`; `check(sim, play)` after every period.
fn run(
    sim: &mut Simulator,
    team: &mut Team,
    seconds: f64,
    mut check: impl FnMut(&Simulator, &str),
) {
    let end = sim.time() + seconds;
    while sim.time() < end {
        team.on_referee(&sim.referee_state());
        let out = team.on_vision(&sim.vision_frame()).expect("a good frame");
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
        check(sim, &out.telemetry.play);
    }
}

fn yellow(sim: &Simulator) -> impl Iterator<Item = &sim::robot::Robot> {
    sim.world
        .robots
        .iter()
        .filter(|r| r.team == TeamColor::Yellow)
}

#[test]
fn their_kickoff_keeps_us_in_our_half_and_out_of_the_circle() {
    let (mut sim, mut team) = field(PREPARE_KICKOFF_BLUE, Vec2::zeros());
    run(&mut sim, &mut team, 5.0, |_, _| {});
    for r in yellow(&sim) {
        assert!(
            r.position.x <= 0.1,
            "robot {} in their half: {:?}",
            r.id,
            r.position
        );
        assert!(
            r.position.norm() >= 0.6,
            "robot {} in the centre circle",
            r.id
        );
    }
}

#[test]
fn their_free_kick_gets_a_wall_at_the_legal_distance() {
    let ball = Vec2::new(-1.5, 1.0);
    let (mut sim, mut team) = field(DIRECT_FREE_BLUE, ball);
    run(&mut sim, &mut team, 6.0, |sim, _| {
        if sim.time() > 4.0 {
            for r in yellow(sim) {
                let gap = (r.position - ball).norm();
                assert!(gap >= 0.5, "robot {} {gap:.2} m from the ball", r.id);
            }
        }
    });
    // Two robots on the line from the ball to our goal, within a metre of the ball.
    let goal = Vec2::new(-4.5, 0.0);
    let line = (goal - ball).normalize();
    let wall = yellow(&sim)
        .filter(|r| {
            let rel = r.position - ball;
            let along = rel.dot(&line);
            along > 0.5 && along < 1.0 && (rel - line * along).norm() < 0.2
        })
        .count();
    let at: Vec<_> = yellow(&sim).map(|r| r.position).collect();
    assert!(wall >= 2, "{wall} robots in the wall: {at:?}");
}

#[test]
fn their_penalty_leaves_the_goalie_on_the_line_and_the_rest_behind_the_ball() {
    let ball = Vec2::new(-2.5, 0.0);
    let (mut sim, mut team) = field(PREPARE_PENALTY_BLUE, ball);
    run(&mut sim, &mut team, 6.0, |_, _| {});
    for r in yellow(&sim) {
        if r.id == 0 {
            assert!(r.position.x < -4.0, "goalie off its line: {:?}", r.position);
        } else {
            assert!(
                r.position.x >= ball.x + 1.0,
                "robot {} not 1 m behind the ball: {:?}",
                r.id,
                r.position
            );
        }
    }
}

#[test]
fn our_penalty_is_prepared_and_then_shot() {
    let ball = Vec2::new(2.5, 0.0);
    let (mut sim, mut team) = field(PREPARE_PENALTY_YELLOW, ball);
    run(&mut sim, &mut team, 6.0, |_, _| {});
    let mut kickers = 0;
    for r in yellow(&sim).filter(|r| r.id != 0) {
        let d = (r.position - ball).norm();
        if d < 0.4 && r.position.x < ball.x {
            kickers += 1;
        } else {
            assert!(
                r.position.x <= ball.x - 1.0,
                "robot {} not 1 m behind the ball: {:?}",
                r.id,
                r.position
            );
        }
    }
    assert_eq!(kickers, 1, "one kicker behind the ball");
    // The ball is in play: the kicker shoots (blue's goal at x = 4.5 has nobody in it).
    sim.referee.command = FORCE_START;
    sim.referee.command_counter += 1;
    let mut scored = false;
    run(&mut sim, &mut team, 6.0, |sim, _| {
        let b = sim.world.ball.position;
        scored |= b.x > 4.5 && b.y.abs() < 0.5;
    });
    assert!(scored, "the penalty was not scored against an empty goal");
}

#[test]
fn our_ball_placement_puts_the_ball_on_the_spot_in_time() {
    let (mut sim, mut team) = field(BALL_PLACEMENT_YELLOW, Vec2::new(1.0, -1.0));
    let spot = Vec2::new(-0.5, 1.5);
    sim.referee.designated_position = spot;
    let mut placed_at = None;
    run(&mut sim, &mut team, 30.0, |sim, _| {
        let b = &sim.world.ball;
        let near = sim
            .world
            .robots
            .iter()
            .any(|r| (r.position - b.position).norm() < 0.15);
        if placed_at.is_none()
            && (b.position - spot).norm() < 0.15
            && !near
            && b.velocity.norm() < 0.05
        {
            placed_at = Some(sim.time());
        }
    });
    assert!(
        placed_at.is_some(),
        "ball at {:?}, not placed",
        sim.world.ball.position
    );
}

#[test]
fn an_opponent_first_to_the_ball_in_our_half_brings_the_defence() {
    let ball = Vec2::new(-2.0, 1.0);
    let (mut sim, mut team) = field(FORCE_START, ball);
    let model = sim.world.model.clone();
    let blue = sim.world.robot_index(TeamColor::Blue, 0).expect("blue 0");
    sim.world.robots[blue].teleport(
        ball + Vec2::new(-0.12, 0.0),
        0.0,
        Vec2::zeros(),
        0.0,
        &model,
    );
    let mut defending = 0;
    run(&mut sim, &mut team, 0.5, |_, play| {
        if play == "defense" {
            defending += 1;
        }
    });
    assert!(defending > 0, "the defence play never ran");
}
