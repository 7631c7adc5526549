//! HALT stops every robot of ours, a robot driven by a skill request included, within the
//! rules' time; the request goes on when the game resumes.

use crate::support;

use engine::world::TeamColor;
use msgs::stp::{RefereeState, SkillRequest};
use sim::{ModelKind, SimConfig, Simulator};

fn config() -> SimConfig {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    config.referee.enabled = false;
    config
}

/// Below this a robot stands, m/s: the wheels' velocity loops ring for a moment after a stop
/// (about 4 cm/s, 5 mm of travel) before the robot is at rest.
const STANDING: f64 = 0.1;

fn referee(command: i8) -> RefereeState {
    RefereeState {
        command,
        ..RefereeState::default()
    }
}

#[test]
fn halt_stops_a_robot_driven_by_a_skill_request_within_the_rules_time() {
    let mut sim = Simulator::new(config());
    let mut team = support::team_with(TeamColor::Yellow, None);
    team.on_referee(&referee(RefereeState::FORCE_START));
    team.on_skill_request(&SkillRequest {
        request_id: 1,
        team: 0,
        robot_id: 0,
        release: false,
        skill: "pd_move".into(),
        parameters: "(target: (x: 4.0, y: 2.5, theta: 1.0))".into(),
    })
    .expect("request");
    let speed = |sim: &Simulator| {
        let r = sim
            .world
            .robots
            .iter()
            .find(|r| r.team == TeamColor::Yellow && r.id == 0)
            .expect("robot 0");
        r.velocity.norm()
    };
    let step = |sim: &mut Simulator, team: &mut roles::Team| {
        let out = team.on_vision(&sim.vision_frame()).expect("a good frame");
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
    };
    // Under way at speed...
    for _ in 0..100 {
        step(&mut sim, &mut team);
    }
    assert!(speed(&sim) > 1.0, "moving: {} m/s", speed(&sim));
    // ...then HALT: standing within the rules' time, and always after.
    team.on_referee(&referee(RefereeState::HALT));
    let halted_at = sim.time();
    let mut standing_at = None;
    while sim.time() < halted_at + 4.0 {
        step(&mut sim, &mut team);

        let v = speed(&sim);
        match (v < STANDING, standing_at) {
            (true, None) => standing_at = Some(sim.time()),
            (false, Some(_)) => panic!("{v:.3} m/s under HALT at {:.2} s", sim.time()),
            _ => {}
        }
    }
    assert!(speed(&sim) < 0.005, "at rest: {} m/s", speed(&sim));
    let stood = standing_at.expect("stood under HALT") - halted_at;
    assert!(
        stood <= vocab::rules::HALT_STOP_TIME_S,
        "stood {stood:.2} s after HALT"
    );
    // The request goes on when the game does.
    team.on_referee(&referee(RefereeState::FORCE_START));
    for _ in 0..100 {
        step(&mut sim, &mut team);
    }
    assert!(speed(&sim) > 0.5, "moving again: {} m/s", speed(&sim));
}
