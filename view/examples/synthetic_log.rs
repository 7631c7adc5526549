//! Writes a made-up game as an LCM log, for measuring the viewer (its browser test, the seek
//! benchmark): `synthetic_log OUT [FRAMES] [SHAPES]`, FRAMES at 100 a second (default 6,000),
//! SHAPES debug shapes a team and frame (default 250: 500 on the field).

#[path = "../tests/support/mod.rs"]
mod support;

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(out) = args.next() else {
        eprintln!("usage: synthetic_log OUT [FRAMES] [SHAPES]");
        std::process::exit(2);
    };
    let number = |text: Option<String>, default: usize, what: &str| match text {
        None => default,
        Some(t) => t.parse().unwrap_or_else(|e| {
            eprintln!("synthetic_log: {what} {t:?}: {e}");
            std::process::exit(2);
        }),
    };
    let frames = number(args.next(), 6000, "FRAMES");
    let shapes = number(args.next(), 250, "SHAPES");
    let game = support::Game {
        frames,
        command_every: 1000.min(frames.max(2) / 2),
        goal_at: frames / 2 + 1,
        shapes,
    };
    let events = support::write(&game, std::path::Path::new(&out));
    println!("{out}: {frames} frames, {events} events");
}
