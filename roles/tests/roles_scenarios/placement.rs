//! Ball placement by the teams, refereed as the rules judge it: the ball leaves the field, the
//! referee sends BALL_PLACEMENT to the team that takes the free kick, our `ball_placer` carries
//! the ball to the designated position and the referee counts it.

use crate::support;

use engine::world::TeamColor;
use sim::geometry::Vec2;
use sim::referee::{BALL_PLACEMENT_YELLOW, DIRECT_FREE_YELLOW, FORCE_START, STOP};
use sim::{ModelKind, SimConfig, Simulator};

/// A refereed six-against-six field in open play, both teams on the shipped playbook.
fn open_play() -> (Simulator, roles::Team, roles::Team) {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    let mut sim = Simulator::new(config);
    sim.referee.command = FORCE_START;
    sim.referee.command_counter += 1;
    let yellow = support::team_with(TeamColor::Yellow, None);
    let blue = support::team_with(TeamColor::Blue, None);
    (sim, yellow, blue)
}

/// Plays until `done` or `seconds` have passed; the time it took.
fn play_until(
    sim: &mut Simulator,
    yellow: &mut roles::Team,
    blue: &mut roles::Team,
    seconds: f64,
    mut done: impl FnMut(&Simulator) -> bool,
) -> Option<f64> {
    let start = sim.time();
    while sim.time() - start < seconds {
        support::game_step(sim, yellow, blue);
        if done(sim) {
            return Some(sim.time() - start);
        }
    }
    None
}

/// The ball rolls out over a line untouched (a free kick for yellow, ours), from `at` with
/// `velocity`; then the placement runs to its end. Returns the simulator after it.
fn placement_after_ball_out(at: Vec2, velocity: Vec2) -> Simulator {
    let (mut sim, mut yellow, mut blue) = open_play();
    sim.place_ball(at, velocity);
    let placing = play_until(&mut sim, &mut yellow, &mut blue, 8.0, |s| {
        s.referee.command == BALL_PLACEMENT_YELLOW
    });
    assert!(
        placing.is_some(),
        "no placement: {} with the ball at {:?}",
        sim.referee.command,
        sim.world.ball.position
    );
    let spot = sim.referee.designated_position;
    // Eventually the placement ends, and STOP leads to our free kick.
    let ended = play_until(&mut sim, &mut yellow, &mut blue, 31.0, |s| {
        s.referee.command == STOP
    });
    assert!(ended.is_some(), "the placement never ended");
    let kick = play_until(&mut sim, &mut yellow, &mut blue, 3.0, |s| {
        s.referee.command == DIRECT_FREE_YELLOW
    });
    assert!(kick.is_some(), "no free kick after the placement");
    assert!((sim.world.ball.position - spot).norm() <= 0.15);
    sim
}

#[test]
fn our_placer_carries_a_ball_that_left_the_field_back_within_the_tolerance() {
    // Over the touch line at 0.8 m/s: it rolls on towards the wall.
    let sim = placement_after_ball_out(Vec2::new(1.0, 2.9), Vec2::new(0.3, 0.8));
    let counts = &sim.referee.placements[TeamColor::Yellow.index()];
    assert_eq!(
        (counts.succeeded, counts.failed),
        (1, 0),
        "yellow's placements: {counts:?}"
    );
    let taken = counts.times_s[0];
    assert!(taken > 0.5 && taken < 15.0, "placed in {taken:.1} s");
}
