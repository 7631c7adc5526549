//! The automatic referee: kickoff at the start, goal -> kickoff for the team that conceded,
//! ball out -> free kick for the other team, halves.

use crate::support;

use crate::support::*;
use msgs::stp::SimControl;
use sim::referee::*;
use sim::{ModelKind, SimConfig, Simulator, TeamColor};

fn refereed(yellow: u32, blue: u32) -> Simulator {
    let mut config: SimConfig = support::config(ModelKind::Ideal, yellow, blue);
    config.referee.enabled = true;
    Simulator::new(config)
}

/// Runs until the referee's command is `command`, at most `seconds`.
fn run_until_command(sim: &mut Simulator, command: vocab::RefereeCommand, seconds: f64) -> f64 {
    let start = sim.time();
    while sim.referee.command != command {
        assert!(
            sim.time() - start < seconds,
            "command {} after {seconds} s, waiting for {command}",
            sim.referee.command
        );
        sim.advance();
    }
    sim.time()
}

fn shoot(sim: &mut Simulator, position: [f64; 2], velocity: [f64; 2]) {
    let control = SimControl {
        teleport_ball: true,
        ball_position: [position[0], position[1], 0.0215],
        ball_velocity: [velocity[0], velocity[1], 0.0],
        ..SimControl::default()
    };
    sim.apply_control(&control).expect("valid ball teleport");
}

#[test]
fn the_game_starts_with_a_kickoff_and_goes_into_play_when_the_ball_moves() {
    let mut sim = refereed(1, 0);
    assert_eq!(sim.referee.command, STOP);
    let stop = sim.config().referee.stop_s;
    let prepare = sim.config().referee.prepare_kickoff_s;
    let t = run_until_command(&mut sim, PREPARE_KICKOFF_YELLOW, 10.0);
    assert!((t - stop).abs() < 0.011);
    let t = run_until_command(&mut sim, NORMAL_START, 10.0);
    assert!((t - stop - prepare).abs() < 0.011);
    // Nobody kicks: the ball lies still, the command stays until the kick is taken.
    for _ in 0..100 {
        sim.advance();
    }
    assert_eq!(sim.referee.command, NORMAL_START);
    shoot(&mut sim, [0.0, 0.0], [1.0, 0.0]);
    run_until_command(&mut sim, FORCE_START, 0.5);
}

#[test]
fn a_goal_counts_for_the_attacker_and_the_conceding_team_kicks_off() {
    let mut sim = refereed(0, 0);
    run_until_command(&mut sim, NORMAL_START, 10.0);
    // Blue defends the positive goal: a shot into it is a goal for yellow.
    assert!(sim.referee.blue_on_positive_half);
    shoot(&mut sim, [3.5, 0.1], [4.0, 0.0]);
    run_until_command(&mut sim, STOP, 2.0);
    assert_eq!(sim.referee.score, [1, 0]);
    let events = sim.take_events();
    assert!(events.iter().any(|(_, e)| *e
        == GameEvent::Goal {
            scored_by: TeamColor::Yellow
        }));
    run_until_command(&mut sim, PREPARE_KICKOFF_BLUE, 3.0);
    // The simulator put the ball back on the centre spot.
    assert!(sim.world.ball.position.norm() < 1e-9);
    assert!(sim.world.ball.velocity.norm() < 1e-9);
}

#[test]
fn a_ball_touched_out_by_yellow_is_a_free_kick_for_blue_placed_inside() {
    let mut sim = refereed(1, 0);
    run_until_command(&mut sim, NORMAL_START, 10.0);
    // Yellow 0 kicks the ball over the touch line.
    place(
        &mut sim,
        TeamColor::Yellow,
        0,
        1.0,
        2.0,
        std::f64::consts::FRAC_PI_2,
    );
    shoot(&mut sim, [1.0, 2.0 + 0.0945 + 0.001], [0.0, 0.0]);
    sim.set_command(
        TeamColor::Yellow,
        0,
        sim::robot::Command {
            kick_speed: 3.0,
            ..Default::default()
        },
    );
    run_until_command(&mut sim, STOP, 3.0);
    assert_eq!(sim.world.events.last_team(), Some(TeamColor::Yellow));
    assert!(sim.take_events().iter().any(|(_, e)| *e
        == GameEvent::BallOut {
            free_kick_for: TeamColor::Blue
        }));
    let spot = sim.referee.designated_position;
    let half_width = sim.config().field.width / 2.0;
    assert!(
        (spot.y - (half_width - 0.2)).abs() < 1e-9,
        "placed at {spot:?}"
    );
    assert!((spot.x - 1.0).abs() < 0.05);
    run_until_command(&mut sim, DIRECT_FREE_BLUE, 3.0);
    assert!((sim.world.ball.position - spot).norm() < 1e-9);
    // Blue never takes it: after the timeout the ball is free for everyone.
    let timeout = sim.config().referee.free_kick_timeout_s;
    run_until_command(&mut sim, FORCE_START, timeout + 0.1);
}

#[test]
fn halves_end_in_halt_and_the_second_half_swaps_sides() {
    let mut config = support::config(ModelKind::Ideal, 1, 1);
    config.referee.enabled = true;
    config.referee.half_duration_s = 8.0;
    config.referee.half_time_s = 1.0;
    let mut sim = Simulator::new(config);
    let t = run_until_command(&mut sim, HALT, 10.0);
    assert!((t - 8.0).abs() < 0.011);
    assert_eq!(sim.referee.stage, STAGE_HALF_TIME);
    run_until_command(&mut sim, STOP, 2.0);
    assert_eq!(sim.referee.stage, STAGE_SECOND_HALF);
    assert!(!sim.referee.blue_on_positive_half);
    // Blue's goalie now stands in front of the negative goal; blue kicks off.
    let goalie = robot(&sim, TeamColor::Blue, 0);
    assert!(goalie.position.x < -3.0);
    run_until_command(&mut sim, PREPARE_KICKOFF_BLUE, 3.0);
    run_until_command(&mut sim, HALT, 10.0);
    assert_eq!(sim.referee.stage, STAGE_POST_GAME);
}

#[test]
fn a_ball_still_for_ten_seconds_in_open_play_is_placed_away_from_the_areas_and_play_resumes() {
    let mut sim = refereed(1, 0);
    run_until_command(&mut sim, NORMAL_START, 10.0);
    shoot(&mut sim, [0.0, 0.0], [1.0, 0.0]);
    run_until_command(&mut sim, FORCE_START, 0.5);
    // The ball comes to rest inside a defense area, where nobody fetches it.
    shoot(&mut sim, [3.8, 0.2], [0.0, 0.0]);
    let still = sim.time();
    let stopped = run_until_command(&mut sim, STOP, 12.0);
    let waited = stopped - still;
    assert!(
        (waited - vocab::rules::NO_PROGRESS_S).abs() < 0.05,
        "stopped {waited:.2} s after the ball came to rest"
    );
    assert_eq!(sim.stats().no_progress, 1);
    let stop_s = sim.config().referee.stop_s;
    run_until_command(&mut sim, FORCE_START, stop_s + PUT_DOWN_SETTLE_S + 0.1);
    let ball = sim.world.ball.position;
    for side in [1.0, -1.0] {
        assert!(
            !sim.world.field.in_penalty_area(
                ball,
                side,
                vocab::rules::PLACEMENT_AREA_DISTANCE - 0.02
            ),
            "placed at {ball:?}, within 0.7 m of a defense area"
        );
    }
}
