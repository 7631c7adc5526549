//! A team whose clock reads seconds since 1970 (as SSL-Vision stamps its captures) plays as
//! one whose clock starts at zero: the kickoff is taken and goes the same way.

use crate::support;

use engine::world::TeamColor;
use sim::referee::NORMAL_START;
use sim::{ModelKind, SimConfig, Simulator};

/// A capture time of SSL-Vision in December 2026.
const EPOCH_S: f64 = 1.797e9;

/// Plays `seconds` from the start with every time the teams see shifted by `offset`; returns
/// the time from normal start until the ball has left the centre by 0.2 m.
fn kickoff_taken_after(offset: f64, seconds: f64, bridged: bool) -> Option<f64> {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("none").expect("profile");
    let mut sim = Simulator::new(config);
    let mut yellow = support::team_with(TeamColor::Yellow, None);
    let mut blue = support::team_with(TeamColor::Blue, None);
    let mut started = None;
    while sim.time() < seconds {
        support::game_step_seen(&mut sim, &mut yellow, &mut blue, |frame, referee| {
            frame.sim_time += offset;
            frame.send_time += offset;
            referee.sim_time += offset;
            if bridged {
                // As the SSL bridge sends them: no velocities (the tracker estimates them).
                frame.ball_velocity = [0.0; 3];
                for r in &mut frame.robots {
                    r.velocity = Default::default();
                }
            }
        });
        if sim.referee.command == NORMAL_START && started.is_none() {
            started = Some(sim.time());
        }
        if let Some(t0) = started {
            if sim.world.ball.position.norm() > 0.2 {
                return Some(sim.time() - t0);
            }
        }
    }
    None
}

#[test]
fn a_clock_in_seconds_since_1970_takes_the_kickoff_as_one_from_zero() {
    let from_zero = kickoff_taken_after(0.0, 20.0, false).expect("the kickoff from a zero clock");
    let from_1970 = kickoff_taken_after(EPOCH_S, 20.0, false);
    assert!(
        from_1970.is_some_and(|t| (t - from_zero).abs() < 0.5),
        "kickoff taken {from_zero:.2} s after normal start from zero, {from_1970:?} from 1970"
    );
}

#[test]
fn frames_without_velocities_as_the_bridge_sends_them_take_the_kickoff() {
    for offset in [0.0, EPOCH_S] {
        let t = kickoff_taken_after(offset, 20.0, true);
        assert!(t.is_some_and(|t| t < 3.0), "clock from {offset} s: {t:?}");
    }
}
