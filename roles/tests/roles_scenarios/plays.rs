//! Plays as Lua programs: a play that `require`s helper modules (its folder's `lib/` and the
//! engine's `stp.team`), keeps a phase between frames, and passes then shoots to score on the
//! simulated field.

use engine::geometry::Vec2;
use engine::world::TeamColor;
use roles::{Playbook, TeamConfig};
use sim::{ModelKind, SimConfig, Simulator};
use skills::{MoveSkill, SkillCommand};

fn examples() -> Playbook {
    Playbook::load_dir(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../plays/examples"
    )))
    .expect("the examples load")
}

#[test]
fn a_two_phase_play_passes_then_shoots_and_scores() {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    config.referee.enabled = false;
    config.robots.yellow = 2;
    config.robots.blue = 0;
    let mut sim = Simulator::new(config);
    let model = sim.world.model.clone();
    // The receiver starts 1.2 m from its spot: the test is of the play's phases, not of a
    // receiver racing 3 m to be there in time (where trajectory_move's overshoot, issue 16, can
    // make it miss).
    for (id, x, y) in [(0, -1.0, 0.3), (1, 1.5, -0.1)] {
        if let Some(i) = sim.world.robot_index(TeamColor::Yellow, id) {
            sim.world.robots[i].teleport(Vec2::new(x, y), 0.0, Vec2::zeros(), 0.0, &model);
        }
    }
    sim.place_ball(Vec2::new(-0.5, 0.3), Vec2::zeros());
    let book = examples();
    assert_eq!(book.play_names(), vec!["pass_then_shoot"]);
    let mut team = roles::build::team(
        TeamConfig::new(
            TeamColor::Yellow,
            SkillCommand::halt(),
            MoveSkill::TrajectoryMove,
        ),
        Some(book),
        &skills::policy_store::PolicyStore::default(),
        roles::policy_trainer::discard_samples(),
    )
    .expect("team");
    // Yellow attacks +x (blue defends the positive half).
    let half = sim.config().field.length / 2.0;
    let goal_half_width = sim.config().field.goal_width / 2.0;
    let (mut scored_at, mut receiver_kicked) = (None, false);
    while sim.time() < 20.0 && scored_at.is_none() {
        team.on_referee(&sim.referee_state());
        let out = team.on_vision(&sim.vision_frame()).expect("a good frame");
        // (The first frames see no ball yet: no play applies.)
        if sim.time() > 0.2 {
            assert!(team.play_error().is_none(), "{:?}", team.play_error());
        }
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
        let ball = sim.world.ball.position;
        if ball.x > half && ball.y.abs() < goal_half_width {
            scored_at = Some(sim.time());
        }
        // The second kick is the shot, by the robot that received the pass.
        receiver_kicked |= sim.world.events.kicks_by_team[0] >= 2;
    }
    let events = &sim.world.events;
    assert!(
        scored_at.is_some(),
        "no goal in 20 s (ball at {:?})",
        sim.world.ball.position
    );
    assert!(events.passes_by_team[0] >= 1, "no pass: {events:?}");
    assert!(receiver_kicked, "one kick only: {events:?}");
}

#[test]
fn a_missing_module_is_an_error_naming_the_play_and_the_module() {
    let play = "local x = require('lib.nowhere')\nreturn { name = 'p', applicable = function(w) return true end, roles = function(w) return {} end }\n";
    let e = Playbook::from_sources(&[("plays/p.lua".into(), play.into())])
        .err()
        .expect("missing module");
    let text = e.to_string();
    assert!(
        text.contains("plays/p.lua") && text.contains("lib.nowhere"),
        "{text}"
    );
    // Only the playbook's and the engine's modules are found: not Lua's own libraries either.
    let play = "local x = require('os')\nreturn { name = 'p', applicable = function(w) return true end, roles = function(w) return {} end }\n";
    assert!(Playbook::from_sources(&[("plays/p.lua".into(), play.into())]).is_err());
    let play = "local x = require('string.nothing')\nreturn { name = 'p', applicable = function(w) return true end, roles = function(w) return {} end }\n";
    assert!(Playbook::from_sources(&[("plays/p.lua".into(), play.into())]).is_err());
}
