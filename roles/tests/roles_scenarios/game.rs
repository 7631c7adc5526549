//! Scenario checks in a refereed six-against-six game on the simulated field: STOP is obeyed,
//! kickoff positions are legal, and the goalie stops a straight shot.

use crate::support;

use engine::world::TeamColor;
use roles::Team;
use sim::geometry::Vec2;
use sim::referee::{NORMAL_START, PREPARE_KICKOFF_BLUE, PREPARE_KICKOFF_YELLOW, STOP};
use sim::{ModelKind, SimConfig, Simulator};

use crate::support::{team_with, teleport};

fn team(color: TeamColor) -> Team {
    team_with(color, None)
}

/// Plays `seconds` of a game, calling `check(sim, command_age)` after every period.
fn play(sim: &mut Simulator, seconds: f64, mut check: impl FnMut(&Simulator, f64)) {
    let (mut yellow, mut blue) = (team(TeamColor::Yellow), team(TeamColor::Blue));
    let (mut command, mut since) = (sim.referee.command, sim.time());
    let end = sim.time() + seconds;
    while sim.time() < end {
        support::game_step(sim, &mut yellow, &mut blue);
        if sim.referee.command != command {
            command = sim.referee.command;
            since = sim.time();
        }
        check(sim, sim.time() - since);
    }
}

fn game_config() -> SimConfig {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    config.referee.half_duration_s = 45.0;
    config
}

#[test]
fn in_stop_every_robot_keeps_to_1_5_m_s_and_away_from_the_ball() {
    let mut sim = Simulator::new(game_config());
    let mut stops = 0;
    let mut checked = 0;
    play(&mut sim, 60.0, |sim, age| {
        if sim.referee.command != STOP {
            return;
        }
        if age < 0.02 {
            stops += 1;
        }
        // A second to brake (the wheeled robot at 3 m/s brakes at about 2.5-3.4 m/s^2, and the
        // game controller allows a grace period too; the match report uses the same second),
        // two to clear the ball's circle.
        for r in &sim.world.robots {
            if age > 1.0 {
                let speed = r.velocity.norm();
                assert!(
                    speed <= 1.55,
                    "{:?} {} at {speed:.2} m/s in STOP (t = {:.2})",
                    r.team,
                    r.id,
                    sim.time()
                );
                checked += 1;
            }
            if age > 2.0 && age < sim.config().referee.stop_s {
                let gap = (r.position - sim.world.ball.position).norm();
                assert!(
                    gap >= 0.45,
                    "{:?} {} {gap:.2} m from the ball in STOP",
                    r.team,
                    r.id
                );
            }
        }
    });
    assert!(stops >= 1 && checked > 0, "no STOP seen");
}

#[test]
fn kickoff_positions_are_legal_when_play_starts() {
    let mut sim = Simulator::new(game_config());
    let mut kickoffs = 0;
    let mut previous = sim.referee.command;
    play(&mut sim, 30.0, |sim, _| {
        let command = sim.referee.command;
        if command == NORMAL_START
            && matches!(previous, PREPARE_KICKOFF_YELLOW | PREPARE_KICKOFF_BLUE)
        {
            kickoffs += 1;
            let kicking = if previous == PREPARE_KICKOFF_YELLOW {
                TeamColor::Yellow
            } else {
                TeamColor::Blue
            };
            for r in &sim.world.robots {
                let side = sim.referee.own_side(r.team);
                // In the own half (a robot's radius of tolerance on the line).
                assert!(
                    r.position.x * side >= -0.1,
                    "{:?} {} in the other half at kickoff: {:?}",
                    r.team,
                    r.id,
                    r.position
                );
                if r.team != kicking {
                    assert!(
                        r.position.norm() >= 0.5,
                        "{:?} {} in the centre circle",
                        r.team,
                        r.id
                    );
                }
            }
        }
        previous = command;
    });
    assert!(kickoffs >= 1, "no kickoff happened");
}

const GOALIE_ONLY: &str = r#"
return {
  name = "goalie_only",
  applicable = function(world) return true end,
  roles = function(world) return { { role = "goalie" } } end,
}
"#;

/// Yellow's goalie alone on a field without a referee.
fn lone_goalie() -> (Simulator, Team) {
    let mut config = game_config();
    config.referee.enabled = false;
    config.robots.yellow = 1;
    config.robots.blue = 0;
    (
        Simulator::new(config),
        team_with(TeamColor::Yellow, Some(GOALIE_ONLY)),
    )
}

#[test]
fn the_goalie_stops_a_straight_shot() {
    let (mut sim, mut goalie) = lone_goalie();
    let mut play =
        |sim: &mut Simulator, seconds: f64, mut check: Box<dyn FnMut(&Simulator) + '_>| {
            let end = sim.time() + seconds;
            while sim.time() < end {
                let frame = sim.vision_frame();
                let out = goalie.on_vision(&frame).expect("a good frame");
                sim.receive_commands(TeamColor::Yellow, &out.commands);
                sim.advance();
                check(sim);
            }
        };
    // Yellow defends the negative goal; its goalie gets a moment to take its place.
    play(&mut sim, 1.5, Box::new(|_| {}));
    let mut stopped = 0;
    // Straight shots from the centre line at the middle and at both halves of the goal.
    for y in [0.0, 0.25, -0.25] {
        sim.place_ball(Vec2::new(0.0, y), Vec2::new(-4.0, 0.0));
        let mut entered = false;
        play(
            &mut sim,
            2.5,
            Box::new(|sim: &Simulator| {
                let b = sim.world.ball.position;
                entered |= b.x < -4.5 && b.y.abs() < 0.5;
            }),
        );
        if !entered {
            stopped += 1;
        }
    }
    assert_eq!(stopped, 3, "the goalie let shots in");
}

#[test]
fn in_halt_every_robot_stands_still() {
    let mut config = game_config();
    config.referee.half_duration_s = 8.0;
    config.referee.half_time_s = 3.0;
    let mut sim = Simulator::new(config);
    let mut halted = 0;
    play(&mut sim, 10.5, |sim, age| {
        // A second and a half to brake from full speed (about 3.4 m/s^2 on the wheeled robot).
        if sim.referee.command == sim::referee::HALT && age > 1.5 {
            halted += 1;
            for r in &sim.world.robots {
                assert!(
                    r.velocity.norm() < 0.05,
                    "{:?} {} moving at {:?} in HALT",
                    r.team,
                    r.id,
                    r.velocity
                );
            }
        }
    });
    assert!(halted > 50, "HALT was not reached ({halted} periods)");
}

const DEFENDERS_ONLY: &str = r#"
return {
  name = "defenders",
  applicable = function(world) return true end,
  roles = function(world)
    return { { role = "defender", params = { offset = -0.3 } }, { role = "defender", params = { offset = 0.3 } } }
  end,
}
"#;

#[test]
fn defenders_stand_between_the_ball_and_our_goal() {
    let mut config = game_config();
    config.referee.enabled = false;
    config.robots.yellow = 2;
    config.robots.blue = 0;
    let mut sim = Simulator::new(config);
    let mut team = team_with(TeamColor::Yellow, Some(DEFENDERS_ONLY));
    // In play, as the referee says (the defense areas are a rule of the game).
    team.on_referee(&msgs::stp::RefereeState {
        command: msgs::stp::RefereeState::FORCE_START,
        blue_on_positive_half: true,
        ..Default::default()
    });
    for ball in [
        Vec2::new(0.0, 0.0),
        Vec2::new(-1.0, 2.0),
        Vec2::new(-2.0, -1.5),
    ] {
        sim.place_ball(ball, Vec2::zeros());
        let end = sim.time() + 4.0;
        while sim.time() < end {
            let frame = sim.vision_frame();
            let out = team.on_vision(&frame).expect("a good frame");
            sim.receive_commands(TeamColor::Yellow, &out.commands);
            sim.advance();
        }
        // Yellow defends x = -4.5: both defenders near the line goal-ball, 1.4 m out, 0.6 m apart,
        // unless that spot touches the defense area (1 m deep, 2 m wide: its corners are 1.41 m
        // from the goal centre): then the planner keeps the robot just outside it (its radius
        // and a 5 cm margin). Robot 0 is the goalie (no referee named another), which may enter.
        let goal = Vec2::new(-4.5, 0.0);
        let towards = (ball - goal).normalize();
        let normal = Vec2::new(-towards.y, towards.x);
        let outside = -4.5 + 1.0 + 0.09 + engine::planner::obstacles::AREA_MARGIN;
        let robots: Vec<_> = sim.world.robots.iter().map(|r| r.position).collect();
        for (id, p) in robots.iter().enumerate() {
            let side = if (p - goal).dot(&normal) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let mut spot = goal + towards * 1.4 + normal * (0.3 * side);
            if id != 0 && spot.y.abs() <= 1.0 + 0.14 && spot.x < outside {
                spot.x = outside;
            }
            assert!(
                (p - spot).norm() < 0.05,
                "ball {ball:?}: defender at {p:?}, expected {spot:?}"
            );
        }
        assert!((robots[0] - robots[1]).norm() > 0.55);
    }
}

const PASS_PLAY: &str = r#"
return {
  name = "pass",
  applicable = function(world) return true end,
  roles = function(world) return { { role = "attacker" }, { role = "supporter" } } end,
}
"#;

#[test]
fn a_blocked_attacker_passes_to_the_open_supporter() {
    let mut config = game_config();
    config.referee.enabled = false;
    config.robots.yellow = 3;
    config.robots.blue = 3;
    let mut sim = Simulator::new(config);
    // Blue (idle) walls off the line from the ball to their goal at +4.5 (facing it); yellow 0
    // is the goalie (out of the way at home), 1 and 2 play.
    let pi = std::f64::consts::PI;
    teleport(
        &mut sim,
        &[
            (1, 0, 2.2, -0.25, pi),
            (1, 1, 2.2, 0.0, pi),
            (1, 2, 2.2, 0.25, pi),
            (0, 0, -4.2, 0.0, 0.0),
            (0, 1, 0.2, 0.0, 0.0),
            (0, 2, 2.6, 1.2, 0.0),
        ],
    );
    sim.place_ball(Vec2::new(0.8, 0.0), Vec2::zeros());
    let mut team = team_with(TeamColor::Yellow, Some(PASS_PLAY));
    let mut reached_mate = false;
    let end = sim.time() + 6.0;
    while sim.time() < end && !reached_mate {
        let frame = sim.vision_frame();
        let out = team.on_vision(&frame).expect("a good frame");
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
        let ball = sim.world.ball.position;
        // Some yellow robot other than the kicker's start took the ball beyond the wall's side.
        reached_mate = sim.world.robots.iter().any(|r| {
            r.team == TeamColor::Yellow
                && r.id != 0
                && ball.x > 1.3
                && ball.y > 0.6
                && (r.position - ball).norm() < 0.13
        });
    }
    assert!(
        reached_mate,
        "no pass reached the supporter: ball at {:?}",
        sim.world.ball.position
    );
    assert!(sim.world.events.kicks_by_team[0] >= 1);
}

const CHIP_PLAY: &str = r#"
return {
  name = "chip",
  applicable = function(world) return true end,
  roles = function(world)
    return {
      { role = "attacker" },
      { role = "waiter", params = { at = { x = 2.8, y = 1.0, theta = math.pi } } },
    }
  end,
}
"#;

#[test]
fn an_attacker_chips_over_an_opponent_in_the_passing_lane() {
    let mut config = game_config();
    config.referee.enabled = false;
    config.robots.yellow = 3;
    config.robots.blue = 4;
    let mut sim = Simulator::new(config);
    // Blue walls off their goal and stands in the lane to the receiver at (2.8, 1.0).
    teleport(
        &mut sim,
        &[
            (1, 0, 2.2, -0.25, 0.0),
            (1, 1, 2.2, 0.0, 0.0),
            (1, 2, 2.2, 0.25, 0.0),
            (1, 3, 1.7, 0.45, 0.0),
            (0, 0, -4.2, 0.0, 0.0),
            (0, 1, 0.2, 0.0, 0.0),
            (0, 2, 2.8, 1.0, 0.0),
        ],
    );
    sim.place_ball(Vec2::new(0.8, 0.0), Vec2::zeros());
    let mut team = team_with(TeamColor::Yellow, Some(CHIP_PLAY));
    let (mut airborne, mut received, mut blue_touched) = (false, false, false);
    let end = sim.time() + 6.0;
    while sim.time() < end && !received {
        let out = team.on_vision(&sim.vision_frame()).expect("a good frame");
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
        airborne |= sim.world.ball.z > 0.15;
        blue_touched |= sim.world.events.last_team() == Some(TeamColor::Blue);
        let receiver = sim
            .world
            .robots
            .iter()
            .find(|r| r.team == TeamColor::Yellow && r.id == 2);
        received = receiver.is_some_and(|r| (r.position - sim.world.ball.position).norm() < 0.3);
    }
    assert!(airborne, "no chip: the ball never left the ground");
    assert!(!blue_touched, "the opponent in the lane got the ball");
    assert!(
        received,
        "the chip did not reach the receiver: ball at {:?}",
        sim.world.ball.position
    );
}

#[test]
fn the_goalie_clears_a_ball_lying_in_our_defense_area() {
    let (mut sim, mut goalie) = lone_goalie();
    // Yellow defends x = -4.5; the ball at rest in its defense area (1 m deep, 2 m wide).
    sim.place_ball(Vec2::new(-3.8, 0.4), Vec2::zeros());
    let end = sim.time() + 6.0;
    let mut cleared = false;
    while sim.time() < end && !cleared {
        goalie.on_referee(&sim.referee_state());
        let out = goalie.on_vision(&sim.vision_frame()).expect("a good frame");
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
        let ball = sim.world.ball.position;
        cleared = !sim.world.field.in_penalty_area(ball, -1.0, 0.3);
    }
    assert!(
        cleared,
        "the ball still at {:?} after 6 s",
        sim.world.ball.position
    );
    assert!(sim.world.events.kicks_by_team[0] >= 1, "cleared by a kick");
}
