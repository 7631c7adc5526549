//! The rules as the match report counts them on the simulator's truth: defense-area entries,
//! crash fouls, robots too close to the ball, and ball placements that fail (the simulator
//! places the ball then) or that nobody can try.

use crate::support;

use crate::support::*;
use sim::geometry::Vec2;
use sim::referee::*;
use sim::watch::MatchWatch;
use sim::{ModelKind, Simulator, TeamColor};

const Y: usize = 0;
const B: usize = 1;

/// A refereed field with these robots (the goalies, id 0, in front of their goals).
fn refereed(yellow: u32, blue: u32) -> Simulator {
    let mut config = support::config(ModelKind::Ideal, yellow, blue);
    config.referee.enabled = true;
    Simulator::new(config)
}

/// Runs `periods` periods, renewing `command` for one robot, the watch observing every frame.
fn watched(
    sim: &mut Simulator,
    watch: &mut MatchWatch,
    robot: (TeamColor, u32),
    command: sim::robot::Command,
    periods: usize,
) {
    for _ in 0..periods {
        sim.set_command(robot.0, robot.1, command);
        sim.advance();
        watch.observe(sim);
    }
}

#[test]
fn a_robot_driven_into_a_defense_area_counts_once_per_entry_and_the_goalie_not_in_its_own() {
    let mut sim = refereed(2, 0);
    let mut watch = MatchWatch::default();
    // Yellow defends the negative goal; its goalie (0) starts in its own area.
    assert!(robot(&sim, TeamColor::Yellow, 0).position.x < -3.6);
    place(&mut sim, TeamColor::Yellow, 1, 3.0, 0.0, 0.0);
    let yellow_1 = (TeamColor::Yellow, 1);
    for _ in 0..2 {
        // In past the front line at x = 3.5, and back out.
        watched(&mut sim, &mut watch, yellow_1, drive([1.0, 0.0, 0.0]), 130);
        assert!(robot(&sim, TeamColor::Yellow, 1).position.x > 3.5);
        watched(&mut sim, &mut watch, yellow_1, drive([-1.0, 0.0, 0.0]), 180);
        assert!(robot(&sim, TeamColor::Yellow, 1).position.x < 3.3);
    }
    assert_eq!(watch.defense_area_entries, [2, 0], "{watch:?}");
    let inside = watch.defense_area_robot_frames[Y];
    assert!(inside > 100 && inside < 400, "{inside} robot-frames inside");
    // The goalie in the other team's area is an entry like any other.
    place(&mut sim, TeamColor::Yellow, 0, 4.2, 0.0, 0.0);
    watched(&mut sim, &mut watch, yellow_1, drive([0.0; 3]), 10);
    assert_eq!(watch.defense_area_entries, [3, 0]);
}

/// Robot 0 of each team driven at the other along x with these speeds (robot frame, each
/// facing the other), until they have met.
fn crash(yellow_speed: f64, blue_speed: f64) -> sim::SimStats {
    let mut sim = simulator(ModelKind::Ideal, 1, 1);
    place(&mut sim, TeamColor::Yellow, 0, -0.8, 0.0, 0.0);
    place(&mut sim, TeamColor::Blue, 0, 0.8, 0.0, std::f64::consts::PI);
    for _ in 0..400 {
        sim.set_command(TeamColor::Yellow, 0, drive([yellow_speed, 0.0, 0.0]));
        sim.set_command(TeamColor::Blue, 0, drive([blue_speed, 0.0, 0.0]));
        sim.advance();
        if sim.world.collisions > 0 {
            break;
        }
    }
    assert_eq!(sim.world.collisions, 1, "they did not meet once");
    sim.stats()
}

#[test]
fn a_crash_above_1_5_m_s_is_a_foul_of_the_faster_robot_and_a_drawn_one_of_both() {
    // Yellow at 2.5 m/s into a standing robot: yellow's collision and yellow's foul.
    let stats = crash(2.5, 0.0);
    assert_eq!(stats.collisions_at_fault, [1, 0]);
    assert_eq!(stats.collision_fouls, [1, 0]);
    // Blue the faster of two.
    let stats = crash(0.5, 2.0);
    assert_eq!(stats.collisions_at_fault, [0, 1]);
    assert_eq!(stats.collision_fouls, [0, 1]);
    // Both at 1 m/s: 2 m/s closing, speeds equal: a foul of both.
    let stats = crash(1.0, 1.0);
    assert_eq!(stats.collision_fouls, [1, 1]);
    assert_eq!(stats.collisions_at_fault.iter().sum::<u64>(), 1);
    // At 1 m/s into a standing robot: a collision as the simulator counts them, no foul.
    let stats = crash(1.0, 0.0);
    assert_eq!(stats.collisions_at_fault, [1, 0]);
    assert_eq!(stats.collision_fouls, [0, 0]);
}

#[test]
fn robots_near_the_ball_count_in_stop_after_the_grace_and_in_the_other_teams_kickoff() {
    let mut sim = refereed(2, 2);
    let mut watch = MatchWatch::default();
    // The game starts in STOP; yellow kicks off. One robot of each team 0.3 m from the ball.
    place(&mut sim, TeamColor::Yellow, 1, -0.3, 0.0, 0.0);
    place(&mut sim, TeamColor::Blue, 1, 0.3, 0.0, std::f64::consts::PI);
    while sim.time() < 4.0 {
        sim.advance();
        watch.observe(&sim);
    }
    assert_eq!(sim.referee.command, PREPARE_KICKOFF_YELLOW);
    let [yellow, blue] = watch.stop_distance_violations;
    // The STOP's last second (the first is the grace): about 100 frames each.
    assert!((95..=100).contains(&yellow), "yellow {yellow}");
    // Blue, the defending team, also in yellow's kickoff after its grace (from t = 3 s).
    assert!((190..=202).contains(&blue), "blue {blue}");
}

/// A free kick for yellow: the ball, untouched, lies out over the touch line at `ball`.
fn ball_out_for_yellow(sim: &mut Simulator, ball: Vec2) {
    while sim.referee.command != NORMAL_START {
        sim.advance();
    }
    sim.place_ball(ball, Vec2::zeros());
    sim.advance();
    assert_eq!(sim.referee.command, STOP);
}

/// Runs until the command is `command` (at most `seconds`); the time it took.
fn until(sim: &mut Simulator, command: vocab::RefereeCommand, seconds: f64) -> f64 {
    let start = sim.time();
    while sim.referee.command != command {
        assert!(
            sim.time() - start < seconds,
            "{} after {seconds} s, not {command}",
            sim.referee.command
        );
        sim.advance();
    }
    sim.time() - start
}

#[test]
fn a_placement_nobody_does_fails_after_30_s_and_the_simulator_places_the_ball() {
    let mut sim = refereed(2, 1);
    ball_out_for_yellow(&mut sim, Vec2::new(1.0, 3.15));
    let spot = sim.referee.designated_position;
    assert!((spot - Vec2::new(1.0, 2.8)).norm() < 1e-9, "{spot:?}");
    until(&mut sim, BALL_PLACEMENT_YELLOW, 2.1);
    // Yellow's robots stand still: after the rules' 30 s the placement has failed.
    let taken = until(&mut sim, STOP, 31.0);
    assert!(
        (taken - vocab::rules::PLACEMENT_TIME_S).abs() < 0.02,
        "{taken}"
    );
    let counts = &sim.referee.placements[Y];
    assert_eq!((counts.succeeded, counts.failed), (0, 1));
    assert_eq!(sim.referee.placements[B].failed, 0);
    assert_eq!(counts.report().median_time_s, None);
    // The simulator put the ball on the spot; after a STOP the free kick goes on.
    assert!((sim.world.ball.position - spot).norm() < 1e-9);
    until(&mut sim, DIRECT_FREE_YELLOW, 2.1);
    assert!((sim.world.ball.position - spot).norm() < 1e-9);
    assert!(sim.take_events().iter().any(|(_, e)| *e
        == GameEvent::PlacementFailed {
            team: TeamColor::Yellow
        }));
}

#[test]
fn a_team_without_robots_or_a_ball_behind_a_goal_is_placed_by_the_simulator_at_once() {
    // Yellow has no robots: the STOP ends with the ball on the spot, nobody asked.
    let mut sim = refereed(0, 1);
    ball_out_for_yellow(&mut sim, Vec2::new(1.0, 3.15));
    until(&mut sim, DIRECT_FREE_YELLOW, 2.1 + PUT_DOWN_SETTLE_S);
    assert_eq!(sim.referee.placements[Y].failed, 0);
    // Behind a goal the rules leave the ball to the referee.
    let mut sim = refereed(2, 1);
    ball_out_for_yellow(&mut sim, Vec2::new(4.7, 0.1));
    until(&mut sim, DIRECT_FREE_YELLOW, 2.1 + PUT_DOWN_SETTLE_S);
    let spot = sim.referee.designated_position;
    assert!((sim.world.ball.position - spot).norm() < 1e-9);
    // With team placement off the simulator places every ball.
    let mut config = support::config(ModelKind::Ideal, 2, 1);
    config.referee.enabled = true;
    config.referee.team_placement = false;
    let mut sim = Simulator::new(config);
    ball_out_for_yellow(&mut sim, Vec2::new(1.0, 3.15));
    until(&mut sim, DIRECT_FREE_YELLOW, 2.1 + PUT_DOWN_SETTLE_S);
    assert_eq!(sim.referee.placements[Y], Default::default());
}

#[test]
fn a_ball_the_simulator_puts_down_beside_a_robot_counts_only_after_the_grace() {
    // Team placement off: the simulator puts the ball on the free kick's spot at the end of
    // the STOP, 0.36 m from a blue robot standing there (0.63 m from where the ball went out);
    // the free kick follows half a second on.
    let mut config = support::config(ModelKind::Ideal, 1, 1);
    config.referee.enabled = true;
    config.referee.team_placement = false;
    let mut sim = Simulator::new(config);
    ball_out_for_yellow(&mut sim, Vec2::new(1.0, 3.15));
    let spot = sim.referee.designated_position;
    place(
        &mut sim,
        TeamColor::Blue,
        0,
        spot.x + 0.3,
        spot.y - 0.2,
        0.0,
    );
    let mut watch = MatchWatch::default();
    while sim.referee.command != DIRECT_FREE_YELLOW {
        sim.advance();
        watch.observe(&sim);
    }
    assert!((sim.world.ball.position - spot).norm() < 1e-9);
    // The STOP was over a second old when the ball came: the put-down's own grace holds.
    assert_eq!(watch.stop_distance_violations[B], 0);
    // Standing on in yellow's free kick: counted once the command's grace is over.
    let start = sim.time();
    while sim.time() - start < 1.5 {
        sim.advance();
        watch.observe(&sim);
    }
    let blue = watch.stop_distance_violations[B];
    assert!((45..=52).contains(&blue), "blue {blue}");
}
