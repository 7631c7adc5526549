//! The replay of a ten-minute game (60,000 frames of twelve robots, both teams' commands,
//! telemetry and ten debug shapes each): indexing it once, a seek to anywhere, a step, and a
//! frame message for the page. Figures in docs/measurements.md.

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use view::replay::Replay;
use view::snapshot::{frame_text, Meta};
use vocab::FieldConfig;

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ten_minutes.lcm");
    let game = support::Game {
        frames: 60_000,
        command_every: 1500,
        goal_at: 30_001,
        shapes: 10,
    };
    support::write(&game, &path);
    let mut group = c.benchmark_group("replay");
    group.sample_size(10);
    group.bench_function("index_ten_minutes", |b| {
        b.iter(|| black_box(Replay::open(&path, FieldConfig::division_b()).unwrap()))
    });
    let mut replay = Replay::open(&path, FieldConfig::division_b()).unwrap();
    // The worst seek: the frame just before a stored copy, read from the one before it.
    let mut k = 0usize;
    group.bench_function("seek_anywhere", |b| {
        b.iter(|| {
            k = (k + 7919 * 31) % game.frames;
            let index = (k / view::replay::KEYFRAME_EVERY + 1) * view::replay::KEYFRAME_EVERY - 1;
            replay.seek(index.min(game.frames - 1)).unwrap();
        })
    });
    group.finish();
    replay.seek(100).unwrap();
    c.bench_function("replay/step_forward", |b| {
        b.iter(|| {
            if replay.index() + 1 >= game.frames {
                replay.seek(0).unwrap();
            }
            replay.step_forward().unwrap();
        })
    });
    let meta = Meta::default();
    c.bench_function("replay/frame_message", |b| {
        b.iter(|| black_box(frame_text(replay.state(), &meta)))
    });
    busy_frames(c, dir.path());
}

/// The browser test's game: 250 shapes a team and frame, 500 drawn at once. The viewer steps
/// 100 of these frames a second and sends 60 frame messages.
fn busy_frames(c: &mut Criterion, dir: &std::path::Path) {
    let path = dir.join("busy.lcm");
    let game = support::Game {
        frames: 1000,
        command_every: 500,
        goal_at: 501,
        shapes: 250,
    };
    support::write(&game, &path);
    let mut replay = Replay::open(&path, FieldConfig::division_b()).unwrap();
    replay.seek(10).unwrap();
    c.bench_function("replay_500_shapes/step_forward", |b| {
        b.iter(|| {
            if replay.index() + 1 >= game.frames {
                replay.seek(0).unwrap();
            }
            replay.step_forward().unwrap();
        })
    });
    let meta = Meta::default();
    c.bench_function("replay_500_shapes/frame_message", |b| {
        b.iter(|| black_box(frame_text(replay.state(), &meta)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
