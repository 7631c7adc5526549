//! The team loop with a fake skill and role set (as a plugin crate would bring): role sets are
//! all or nothing, a retargeted skill keeps running, a role sequences on its skill's status,
//! and skill requests override and release.

use crate::support;

use std::sync::Arc;

use crate::support::{marker, waiter, Counts, FakeCommand, FakeMove, FakeSpec, Go};
use engine::geometry::{to_field_frame, Pose, Vec2};
use engine::team::{Team, TeamConfig};
use engine::world::TeamColor;
use msgs::stp::{Pose2d, SkillRequest, Twist2d, VisionFrame, VisionRobot};

/// Robots that do exactly what they are told (robot-frame velocity, 10 ms steps).
struct Field {
    time: f64,
    frame: i64,
    robots: Vec<(u32, Pose)>,
}

impl Field {
    fn new(robots: &[(u32, f64, f64)]) -> Field {
        Field {
            time: 0.0,
            frame: 0,
            robots: robots
                .iter()
                .map(|&(id, x, y)| (id, Pose { x, y, theta: 0.0 }))
                .collect(),
        }
    }

    fn vision(&self) -> VisionFrame {
        let robots: Vec<VisionRobot> = self
            .robots
            .iter()
            .map(|(id, p)| VisionRobot {
                team: 0,
                id: *id as i32,
                visible: true,
                pose: Pose2d {
                    x: p.x,
                    y: p.y,
                    theta: p.theta,
                },
                velocity: Twist2d::default(),
            })
            .collect();
        VisionFrame {
            frame_number: self.frame,
            sim_time: self.time,
            send_time: self.time,
            num_robots: robots.len() as i32,
            robots,
            ..Default::default()
        }
    }

    /// One frame of `team`; returns the telemetry's (id, role, skill) per robot.
    fn step(&mut self, team: &mut Team<FakeCommand, FakeSpec>) -> Vec<(i32, String, String)> {
        let out = team.on_vision(&self.vision()).expect("a good frame");
        for c in &out.commands.commands {
            if let Some((_, pose)) = self.robots.iter_mut().find(|(id, _)| *id as i32 == c.id) {
                let v = to_field_frame(Vec2::new(c.velocity.vx, c.velocity.vy), pose.theta);
                pose.x += v.x * 0.01;
                pose.y += v.y * 0.01;
            }
        }
        self.time += 0.01;
        self.frame += 1;
        out.telemetry
            .robots
            .iter()
            .map(|r| (r.id, r.role.clone(), r.skill.clone()))
            .collect()
    }

    fn at(&self, id: u32) -> Vec2 {
        self.robots
            .iter()
            .find(|(i, _)| *i == id)
            .map(|(_, p)| p.position())
            .unwrap_or_else(|| Vec2::new(f64::NAN, f64::NAN))
    }
}

fn team(counts: &Arc<Counts>) -> Team<FakeCommand, FakeSpec> {
    let config = TeamConfig::new(TeamColor::Yellow, FakeCommand::Hold {}, FakeMove);
    Team::new(config, support::skills(counts.clone()), support::roles()).expect("team")
}

#[test]
fn a_role_set_with_one_bad_role_changes_nothing() {
    let counts = Arc::new(Counts::default());
    let mut team = team(&counts);
    let mut field = Field::new(&[(1, 0.0, 0.0), (2, 1.0, 0.0)]);
    team.set_roles("two", &[waiter(0.5, 0.5), waiter(1.5, 0.5)])
        .expect("play");
    field.step(&mut team);
    // The second role refuses its parameters: the whole set is refused, the old one goes on.
    let bad = [waiter(-0.5, 0.0), waiter(500.0, 0.0)];
    let error = team.set_roles("bad", &bad).expect_err("refused");
    assert!(error.to_string().contains("off the field"), "{error}");
    for _ in 0..200 {
        field.step(&mut team);
    }
    assert!(
        (field.at(1) - Vec2::new(0.5, 0.5)).norm() < 0.06,
        "{:?}",
        field.at(1)
    );
    assert!(
        (field.at(2) - Vec2::new(1.5, 0.5)).norm() < 0.06,
        "{:?}",
        field.at(2)
    );
}

#[test]
fn a_moving_target_updates_the_running_skill_instead_of_restarting_it() {
    let counts = Arc::new(Counts::default());
    let mut team = team(&counts);
    let mut field = Field::new(&[(1, 0.0, 0.0)]);
    for k in 0..50 {
        team.set_roles("chase", &[waiter(1.0 + 0.01 * k as f64, 0.0)])
            .expect("play");
        let robots = field.step(&mut team);
        assert_eq!(robots[0].2, "go");
    }
    assert_eq!(counts.made(), 1, "the skill was restarted");
    assert_eq!(counts.updated(), 49);
}

#[test]
fn a_role_sees_its_skills_status_and_sequences_on_it() {
    let counts = Arc::new(Counts::default());
    let mut team = team(&counts);
    let mut field = Field::new(&[(1, 0.0, 0.0)]);
    let visitor = FakeSpec::Visitor(support::AtParams {
        at: Pose {
            x: 0.5,
            y: 0.0,
            theta: 0.0,
        },
        tags: None,
    });
    team.set_roles("visit", &[visitor]).expect("play");
    let mut skills = Vec::new();
    for _ in 0..150 {
        skills.push(field.step(&mut team)[0].2.clone());
    }
    let first_hold = skills.iter().position(|s| s == "hold").expect("it held");
    assert!(first_hold > 40, "held before arriving: frame {first_hold}");
    assert!(skills[first_hold..].iter().all(|s| s == "hold"));
    assert!((field.at(1) - Vec2::new(0.5, 0.0)).norm() < 0.06);
}

/// The role each robot holds in the telemetry of one frame.
fn role_of(robots: &[(i32, String, String)], id: i32) -> &str {
    robots
        .iter()
        .find(|r| r.0 == id)
        .map(|r| r.1.as_str())
        .unwrap_or("none")
}

#[test]
fn after_a_play_change_the_stickiness_bonus_follows_the_role_name_not_its_place() {
    let counts = Arc::new(Counts::default());
    let mut team = self::team(&counts);
    let mut field = Field::new(&[(1, 0.5, 0.0), (2, -0.5, 0.0)]);
    team.set_roles("one", &[waiter(1.0, 0.0), marker(-1.0, 0.0)])
        .expect("play");
    let robots = field.step(&mut team);
    assert_eq!(
        (role_of(&robots, 1), role_of(&robots, 2)),
        ("waiter", "marker")
    );
    // The same two roles in the other order, at spots where robot 2 is a little nearer the
    // waiter's (a near tie, well within the 0.3 s bonus). Robot 1 held "waiter", so it keeps
    // it; keyed by place, robot 1 would get the bonus for the marker, now first in the list.
    team.set_roles("two", &[marker(0.0, 1.0), waiter(-0.1, -1.0)])
        .expect("play");
    for _ in 0..200 {
        let robots = field.step(&mut team);
        assert_eq!(
            (role_of(&robots, 1), role_of(&robots, 2)),
            ("waiter", "marker")
        );
    }
    assert!((field.at(1) - Vec2::new(-0.1, -1.0)).norm() < 0.06);
    assert!((field.at(2) - Vec2::new(0.0, 1.0)).norm() < 0.06);
    // With nobody's history (a fresh team), the nearer robot takes the waiter: the tie was
    // real, and only the bonus decided it.
    let mut fresh = self::team(&counts);
    let mut field = Field::new(&[(1, 0.51, 0.0), (2, -0.51, 0.0)]);
    fresh
        .set_roles("two", &[marker(0.0, 1.0), waiter(-0.1, -1.0)])
        .expect("play");
    let robots = field.step(&mut fresh);
    assert_eq!(
        (role_of(&robots, 1), role_of(&robots, 2)),
        ("marker", "waiter")
    );
}

fn request(id: i64, robot: i32, skill: &str, params: &str, release: bool) -> SkillRequest {
    SkillRequest {
        request_id: id,
        team: 0,
        robot_id: robot,
        release,
        skill: skill.into(),
        parameters: params.into(),
    }
}

#[test]
fn a_skill_request_overrides_the_role_until_released_and_bad_ones_are_refused() {
    let counts = Arc::new(Counts::default());
    let mut team = team(&counts);
    let mut field = Field::new(&[(1, 0.0, 0.0)]);
    team.set_roles("wait", &[waiter(1.0, 0.0)]).expect("play");
    field.step(&mut team);
    let go = "(target: (x: -1.0, y: 0.0, theta: 0.0))";
    assert!(team
        .on_skill_request(&request(7, 1, "go", go, false))
        .expect("taken"));
    for _ in 0..150 {
        let robots = field.step(&mut team);
        assert_eq!(robots[0].1, "requested");
    }
    assert!((field.at(1) - Vec2::new(-1.0, 0.0)).norm() < 0.06);
    // Refused, naming the request: an unknown skill, a bad parameter.
    let e = team
        .on_skill_request(&request(8, 1, "teleport", "", false))
        .expect_err("unknown");
    assert!(e.to_string().contains("SKILL_REQUEST 8") && e.to_string().contains("teleport"));
    let e = team
        .on_skill_request(&request(9, 1, "go", "(targett: 1)", false))
        .expect_err("bad parameter");
    assert!(e.to_string().contains("SKILL_REQUEST 9") && e.to_string().contains("targett"));
    // Another team's request is not ours.
    let mut theirs = request(10, 1, "hold", "", false);
    theirs.team = 1;
    assert!(!team.on_skill_request(&theirs).expect("ignored"));
    // Released: back to the play's role.
    team.on_skill_request(&request(11, 1, "", "", true))
        .expect("released");
    for _ in 0..250 {
        field.step(&mut team);
    }
    assert_eq!(field.step(&mut team)[0].1, "waiter");
    assert!((field.at(1) - Vec2::new(1.0, 0.0)).norm() < 0.06);
    let _ = Go {
        target: Pose::default(),
    };
}

#[test]
fn a_team_refuses_a_registry_without_a_skill_its_commands_can_name() {
    let config = TeamConfig::new(TeamColor::Yellow, FakeCommand::Hold {}, FakeMove);
    let mut skills: engine::skill::SkillRegistry<FakeCommand> =
        engine::registry::Registry::new("skill");
    let full = support::skills(Arc::new(Counts::default()));
    skills.register(
        "hold",
        Arc::new(move |c: &FakeCommand| engine::skill::create(&full, c)),
    );
    let e = Team::new(config, skills, support::roles())
        .err()
        .expect("go is missing");
    assert!(e.to_string().contains("\"go\""), "{e}");
}
