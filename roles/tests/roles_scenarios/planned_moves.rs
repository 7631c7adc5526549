//! Moves round obstacles (the planner every move skill follows), on the simulated field with
//! the wheeled robot: through standing robots, two robots swapping places, six crossing the
//! centre at once. Always: no two robots touch, and every moving robot's telemetry carries the
//! way it planned, from where it is to its target. Eventually: every robot at its target.

use crate::support;

use engine::world::TeamColor;
use msgs::stp::{RefereeState, SkillRequest};
use sim::{ModelKind, SimConfig, Simulator};
use skills::MoveSkill;

const IDLE: &str = r#"
return {
  name = "idle",
  applicable = function(world) return true end,
  roles = function(world) return {} end,
}
"#;

fn config(yellow: u32, blue: u32) -> SimConfig {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    config.referee.enabled = false;
    config.robots.yellow = yellow;
    config.robots.blue = blue;
    config
}

/// Puts robots `(team, id, x, y)` at rest where given, facing +x, and the ball out of the
/// way in a corner.
fn place(sim: &mut Simulator, robots: &[(i8, i32, f64, f64)]) {
    let poses: Vec<_> = robots
        .iter()
        .map(|&(team, id, x, y)| (team, id, x, y, 0.0))
        .collect();
    support::teleport(sim, &poses);
    sim.place_ball(
        sim::geometry::Vec2::new(4.0, -2.8),
        sim::geometry::Vec2::zeros(),
    );
}

/// Sends yellow robots `(id, x, y)` with `skill` and plays until all are there (within 5 cm)
/// or `seconds` pass; panics when two robots touch. Returns the time it took.
fn drive(sim: &mut Simulator, skill: MoveSkill, moves: &[(i32, f64, f64)], seconds: f64) -> f64 {
    let mut team = support::team_moving_with(TeamColor::Yellow, Some(IDLE), skill);
    team.on_referee(&RefereeState {
        command: RefereeState::FORCE_START,
        goalie_id: [15, 15],
        ..RefereeState::default()
    });
    for (n, &(id, x, y)) in moves.iter().enumerate() {
        team.on_skill_request(&SkillRequest {
            request_id: n as i64,
            team: 0,
            robot_id: id,
            release: false,
            skill: skill.name().into(),
            parameters: format!("(target: (x: {x}, y: {y}, theta: 0.0))"),
        })
        .expect("request");
    }
    let touching = 2.0 * sim.world.robot_config.radius;
    let start = sim.time();
    loop {
        let out = team.on_vision(&sim.vision_frame()).expect("a good frame");
        for shown in &out.telemetry.robots {
            let path: Vec<(f32, f32)> = shown
                .path_x
                .iter()
                .copied()
                .zip(shown.path_y.iter().copied())
                .collect();
            let (Some(first), Some(last)) = (path.first(), path.last()) else {
                panic!("robot {}: no planned path in telemetry", shown.id);
            };
            assert_eq!(shown.num_path as usize, path.len());
            let at = out
                .world
                .our_robot(shown.id as u32)
                .expect("a robot shown is seen")
                .pose;
            let (fx, fy) = (f64::from(first.0), f64::from(first.1));
            let (lx, ly) = (f64::from(last.0), f64::from(last.1));
            assert!(
                (fx - at.x).hypot(fy - at.y) < 1e-3,
                "robot {}: its path starts away from it",
                shown.id
            );
            assert!(
                (lx - shown.target.x).hypot(ly - shown.target.y) < 0.02,
                "robot {}: its path ends at ({lx:.2}, {ly:.2}), not at its target",
                shown.id
            );
        }
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
        let robots = &sim.world.robots;
        for (i, a) in robots.iter().enumerate() {
            for b in &robots[i + 1..] {
                let gap = (a.position - b.position).norm();
                assert!(
                    gap > touching,
                    "{}: {:?} {} and {:?} {} touch ({gap:.3} m apart) at {:.2} s",
                    skill.name(),
                    a.team,
                    a.id,
                    b.team,
                    b.id,
                    sim.time() - start
                );
            }
        }
        let there = moves.iter().all(|&(id, x, y)| {
            robots
                .iter()
                .find(|r| r.team == TeamColor::Yellow && r.id == id as u32)
                .is_some_and(|r| {
                    (r.position - sim::geometry::Vec2::new(x, y)).norm() < 0.05
                        && r.velocity.norm() < 0.1
                })
        });
        if there {
            return sim.time() - start;
        }
        assert!(
            sim.time() - start < seconds,
            "{}: not there after {seconds} s: {:?}",
            skill.name(),
            robots
                .iter()
                .map(|r| (r.team, r.id, r.position))
                .collect::<Vec<_>>()
        );
    }
}

#[test]
fn a_robot_whose_straight_path_crosses_three_standing_robots_gets_there_untouched() {
    for skill in MoveSkill::ALL {
        let mut sim = Simulator::new(config(1, 3));
        place(
            &mut sim,
            &[
                (0, 0, -3.0, 0.0),
                (1, 0, -1.5, 0.0),
                (1, 1, 0.0, 0.05),
                (1, 2, 1.5, -0.05),
            ],
        );
        let took = drive(&mut sim, skill, &[(0, 3.0, 0.0)], 8.0);
        eprintln!("{}: 6 m past three robots in {took:.2} s", skill.name());
    }
}

#[test]
fn two_robots_swapping_places_do_not_touch() {
    for skill in MoveSkill::ALL {
        let mut sim = Simulator::new(config(2, 0));
        place(&mut sim, &[(0, 0, -2.0, 0.0), (0, 1, 2.0, 0.0)]);
        let took = drive(&mut sim, skill, &[(0, 2.0, 0.0), (1, -2.0, 0.0)], 8.0);
        eprintln!("{}: swapped in {took:.2} s", skill.name());
    }
}

#[test]
fn six_robots_crossing_the_centre_circle_at_once_do_not_touch() {
    for skill in MoveSkill::ALL {
        let mut sim = Simulator::new(config(6, 0));
        // On a 1.5 m circle, each to the opposite point.
        let spots: Vec<(f64, f64)> = (0..6)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 6.0;
                (1.5 * a.cos(), 1.5 * a.sin())
            })
            .collect();
        let starts: Vec<_> = spots
            .iter()
            .enumerate()
            .map(|(id, &(x, y))| (0i8, id as i32, x, y))
            .collect();
        place(&mut sim, &starts);
        let moves: Vec<_> = spots
            .iter()
            .enumerate()
            .map(|(id, &(x, y))| (id as i32, -x, -y))
            .collect();
        let took = drive(&mut sim, skill, &moves, 10.0);
        eprintln!("{}: six crossed in {took:.2} s", skill.name());
    }
}
