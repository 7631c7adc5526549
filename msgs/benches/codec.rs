//! Encode + decode of a full vision frame (12 robots and the ball).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use lcm_rs::{Encoder, Message};
use msgs::stp;

fn full_frame() -> stp::VisionFrame {
    let robots: Vec<stp::VisionRobot> = (0..12)
        .map(|i| stp::VisionRobot {
            team: (i / 6) as i8,
            id: i % 6,
            visible: true,
            pose: stp::Pose2d {
                x: i as f64 * 0.3 - 1.8,
                y: 0.5,
                theta: 0.1 * i as f64,
            },
            velocity: stp::Twist2d {
                vx: 0.2,
                vy: -0.1,
                omega: 0.05,
            },
        })
        .collect();
    stp::VisionFrame {
        frame_number: 123_456,
        sim_time: 1234.56,
        send_time: 1234.6,
        capture_time_us: 1_797_000_000_000_000,
        referee_frame: 0,
        ball_visible: true,
        ball_position: [0.1, -0.2, 0.0],
        ball_velocity: [1.0, 0.5, 0.0],
        num_robots: robots.len() as i32,
        robots,
    }
}

fn bench(c: &mut Criterion) {
    let frame = full_frame();
    let bytes = frame.encode().unwrap();
    let mut w = Encoder::with_capacity(bytes.len());
    c.bench_function("vision_frame_12_robots/encode+decode", |b| {
        b.iter(|| {
            w.clear();
            black_box(&frame).encode_into(&mut w).unwrap();
            black_box(stp::VisionFrame::decode(w.as_bytes()).unwrap())
        })
    });
    c.bench_function("vision_frame_12_robots/encode", |b| {
        b.iter(|| {
            w.clear();
            black_box(&frame).encode_into(&mut w).unwrap();
        })
    });
    c.bench_function("vision_frame_12_robots/decode", |b| {
        b.iter(|| black_box(stp::VisionFrame::decode(black_box(&bytes)).unwrap()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
