//! Frames that went the SSL way (the simulator's frame cut into four cameras' detection frames,
//! read back and merged by the bridge into a `VISION` frame: float millimetres, no velocities)
//! drive two teams as the simulator's own frames do: the first kickoff is taken as soon. Before
//! the attacker kept its side of the goal, rounding alone turned a 0.33 s kickoff into 11 s.
//! In process and in lockstep, so it is exact and quick.

use engine::world::TeamColor;
use roles::{Playbook, TeamConfig};
use sim::referee::NORMAL_START;
use sim::{ModelKind, SimConfig, Simulator};
use skills::{MoveSkill, SkillCommand};
use ssl_bridge::camera_merge::CameraMerge;
use ssl_bridge::refusals::Refusals;
use ssl_bridge::serve::cameras::{detection_frames, Camera};

fn team(color: TeamColor) -> roles::Team {
    let store = skills::policy_store::PolicyStore::new(None);
    let config = TeamConfig::new(color, SkillCommand::halt(), MoveSkill::PdMove);
    let plays = concat!(env!("CARGO_MANIFEST_DIR"), "/../plays");
    let book = Playbook::load_dir(std::path::Path::new(plays)).expect("the shipped plays");
    roles::build::team(
        config,
        Some(book),
        &store,
        roles::policy_trainer::discard_samples(),
    )
    .expect("a team")
}

/// Seconds from the first normal start until the ball has left the centre by 0.2 m.
fn kickoff_taken_after(through_ssl: bool) -> Option<f64> {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("none").expect("profile");
    let field = config.field.clone();
    let mut sim = Simulator::new(config);
    let (mut yellow, mut blue) = (team(TeamColor::Yellow), team(TeamColor::Blue));
    let cameras = Camera::for_field(&field);
    let mut merge = CameraMerge::default();
    let mut refusals = Refusals::default();
    let mut started = None;
    let mut origin = None;
    let mut number = 0;
    while sim.time() < 20.0 {
        let mut frame = sim.vision_frame();
        // SSL-Vision's clock: seconds since 1970.
        frame.capture_time_us = 1_797_000_000_000_000 + (frame.sim_time * 1e6) as i64;
        if through_ssl {
            number += 1;
            for detection in detection_frames(&frame, &cameras, number) {
                let camera = ssl_bridge::vision_in::read_frame(&detection, &field, &mut refusals)
                    .expect("a good camera frame");
                merge.insert(camera);
            }
            let views = merge.take_views();
            let view = views.last().expect("one view per capture");
            let origin = *origin.get_or_insert(view.capture.floor());
            frame = ssl_bridge::vision_out::vision_frame(view, i64::from(number), origin);
        }
        let referee = sim.referee_state();
        yellow.on_referee(&referee);
        blue.on_referee(&referee);
        let y = yellow.on_vision(&frame).expect("a good frame");
        let b = blue.on_vision(&frame).expect("a good frame");
        sim.receive_commands(TeamColor::Yellow, &y.commands);
        sim.receive_commands(TeamColor::Blue, &b.commands);
        sim.advance();
        if sim.referee.command == NORMAL_START && started.is_none() {
            started = Some(sim.time());
        }
        if let Some(t0) = started {
            if sim.world.ball.position.norm() > 0.2 {
                return Some(sim.time() - t0);
            }
        }
    }
    assert_eq!(refusals.total(), 0, "{refusals}");
    None
}

#[test]
fn frames_the_ssl_way_take_the_kickoff_as_the_simulators_own() {
    let own = kickoff_taken_after(false).expect("the kickoff on the simulator's frames");
    let ssl = kickoff_taken_after(true);
    assert!(
        ssl.is_some_and(|t| t < own + 0.2),
        "kickoff {own:.2} s after normal start on the simulator's frames, {ssl:?} the SSL way"
    );
}
