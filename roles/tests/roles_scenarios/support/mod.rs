//! A team with every skill and role of the program, for the game tests and the benchmark.
#![allow(dead_code)]

use engine::world::TeamColor;
use roles::{Playbook, Team, TeamConfig};
use skills::{MoveSkill, SkillCommand};

/// A team with the shipped playbook, or with `play` (Lua source) alone.
pub fn team_with(color: TeamColor, play: Option<&str>) -> Team {
    team_moving_with(color, play, MoveSkill::PdMove)
}

/// The same with another move skill (`gp_move` reads the shipped `policies/move.ron`).
pub fn team_moving_with(color: TeamColor, play: Option<&str>, move_skill: MoveSkill) -> Team {
    // One store for every team made here, so the policy file is parsed once per process.
    static STORE: std::sync::OnceLock<skills::policy_store::PolicyStore> =
        std::sync::OnceLock::new();
    let store = STORE
        .get_or_init(|| {
            skills::policy_store::PolicyStore::new(Some(
                concat!(env!("CARGO_MANIFEST_DIR"), "/../policies/move.ron").into(),
            ))
        })
        .clone();
    if move_skill == MoveSkill::GpMove {
        store.preload().expect("policies/move.ron");
    }
    let config = TeamConfig::new(color, SkillCommand::halt(), move_skill);
    let playbook = match play {
        Some(source) => Playbook::from_sources(&[("test.lua".into(), source.to_string())]),
        None => Playbook::load_dir(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../plays"
        ))),
    };
    roles::build::team(
        config,
        Some(playbook.expect("plays")),
        &store,
        roles::policy_trainer::discard_samples(),
    )
    .expect("team")
}

/// One period of a game between two teams: both read the referee and the frame, their
/// commands go to the simulator, which advances.
pub fn game_step(sim: &mut sim::Simulator, yellow: &mut Team, blue: &mut Team) -> GameStep {
    game_step_seen(sim, yellow, blue, |_, _| {})
}

/// `game_step` with the frame and referee state changed by `see` before the teams read them
/// (another clock, what a bridge leaves out).
pub fn game_step_seen(
    sim: &mut sim::Simulator,
    yellow: &mut Team,
    blue: &mut Team,
    see: impl FnOnce(&mut msgs::stp::VisionFrame, &mut msgs::stp::RefereeState),
) -> GameStep {
    let mut frame = sim.vision_frame();
    let mut referee = sim.referee_state();
    see(&mut frame, &mut referee);
    yellow.on_referee(&referee);
    blue.on_referee(&referee);
    let y = yellow.on_vision(&frame).expect("a good frame");
    let b = blue.on_vision(&frame).expect("a good frame");
    sim.receive_commands(TeamColor::Yellow, &y.commands);
    sim.receive_commands(TeamColor::Blue, &b.commands);
    sim.advance();
    GameStep {
        frame,
        referee,
        yellow: y,
        blue: b,
    }
}

/// What one period of a game was: what both teams saw and answered.
pub struct GameStep {
    pub frame: msgs::stp::VisionFrame,
    pub referee: msgs::stp::RefereeState,
    pub yellow: engine::team::FrameOutput,
    pub blue: engine::team::FrameOutput,
}

/// Puts robots `(team, id, x, y, theta)` (team 0 yellow, 1 blue) at rest where given.
pub fn teleport(sim: &mut sim::Simulator, robots: &[(i8, i32, f64, f64, f64)]) {
    let teleports: Vec<msgs::stp::RobotTeleport> = robots
        .iter()
        .map(|&(team, id, x, y, theta)| msgs::stp::RobotTeleport {
            team,
            id,
            present: true,
            pose: msgs::stp::Pose2d { x, y, theta },
            velocity: Default::default(),
        })
        .collect();
    sim.apply_control(&msgs::stp::SimControl {
        num_teleports: teleports.len() as i32,
        teleports,
        ..Default::default()
    })
    .expect("teleports");
}

/// A benchmark's timings (µs) as one line: median, 99th percentile and max, which criterion
/// does not print.
pub fn print_percentiles(what: &str, mut times: Vec<f64>) {
    if times.is_empty() {
        println!("{what}: nothing timed");
        return;
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{what} over {}: median {:.1} us, 99th percentile {:.1} us, max {:.1} us",
        times.len(),
        times[times.len() / 2],
        times[times.len() * 99 / 100],
        times[times.len() - 1]
    );
}
