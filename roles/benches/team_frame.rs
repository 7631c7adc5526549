//! One AI frame of a six-robot team (tracker, Lua play selection, role assignment, roles and
//! skills) on frames of a real game.

#[path = "../tests/roles_scenarios/support/mod.rs"]
mod support;

use criterion::{criterion_group, criterion_main, Criterion};
use engine::world::TeamColor;
use sim::{ModelKind, SimConfig, Simulator};

fn bench(c: &mut Criterion) {
    for skill in [skills::MoveSkill::PdMove, skills::MoveSkill::GpMove] {
        bench_with(c, skill);
    }
}

/// The frames of a game with both teams on pd_move; then yellow's frames timed with every role
/// moving by `move_skill`.
fn bench_with(c: &mut Criterion, move_skill: skills::MoveSkill) {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    let mut sim = Simulator::new(config);
    let make_team = |color| support::team_with(color, None);
    let mut yellow = make_team(TeamColor::Yellow);
    let mut blue = make_team(TeamColor::Blue);
    // Record 20 s of a game (kickoff and play), then time yellow's frames on them.
    let mut frames = Vec::new();
    let mut referees = Vec::new();
    for _ in 0..2000 {
        let step = support::game_step(&mut sim, &mut yellow, &mut blue);
        frames.push(step.frame);
        referees.push(step.referee);
    }
    let make_team = |color| support::team_moving_with(color, None, move_skill);
    let mut team = make_team(TeamColor::Yellow);
    let mut k = 0;
    let name = format!("team_frame_six_robots_{move_skill}");
    c.bench_function(&name, |b| {
        b.iter(|| {
            let i = k % frames.len();
            k += 1;
            if i == 0 {
                team = make_team(TeamColor::Yellow);
            }
            team.on_referee(&referees[i]);
            team.on_vision(&frames[i]).expect("a good frame")
        })
    });
    // The 99th percentile, which criterion does not print.
    let mut team = make_team(TeamColor::Yellow);
    let mut times: Vec<f64> = Vec::with_capacity(frames.len());
    for (frame, referee) in frames.iter().zip(&referees) {
        let started = std::time::Instant::now();
        team.on_referee(referee);
        criterion::black_box(team.on_vision(frame).expect("a good frame"));
        times.push(started.elapsed().as_secs_f64() * 1e6);
    }
    support::print_percentiles(&format!("{name}, game frames"), times);
}

criterion_group!(benches, bench);
criterion_main!(benches);
