//! A made-up game written as an LCM log, as a team and simulator would write it: per frame one
//! VISION frame of twelve robots, both teams' commands, telemetry and debug shapes, and the
//! referee ten times a second, with a command change every `command_every` frames and a goal at
//! `goal_at`.
#![allow(dead_code)]

use std::path::Path;

use lcm_rs::log_file::LogWriter;
use lcm_rs::Message;
use msgs::channels;
use msgs::stp::{
    DebugShape, DebugShapes, Pose2d, RefereeState, RobotCommand, RobotTelemetry, TeamCommands,
    Telemetry, Twist2d, VisionFrame, VisionRobot,
};

pub struct Game {
    pub frames: usize,
    pub command_every: usize,
    pub goal_at: usize,
    /// Debug shapes per team and frame.
    pub shapes: usize,
}

/// The frame index from which the referee names the goal (the referee state is sent before the
/// vision frame, so it first shows in the frame before).
pub fn goal_index(game: &Game) -> usize {
    game.goal_at - 1
}

pub fn vision(frame: usize) -> VisionFrame {
    let t = frame as f64 * 0.01;
    let robots: Vec<VisionRobot> = (0..12i32)
        .map(|i| VisionRobot {
            team: (i / 6) as i8,
            id: i % 6,
            visible: true,
            pose: Pose2d {
                x: -4.0 + 0.7 * i as f64 + 0.1 * (t + i as f64).sin(),
                y: 2.0 * (0.3 * t + i as f64).cos(),
                theta: t,
            },
            velocity: Twist2d {
                vx: 0.1,
                vy: 0.0,
                omega: 1.0,
            },
        })
        .collect();
    VisionFrame {
        frame_number: frame as i64 + 1,
        sim_time: t,
        send_time: t,
        ball_visible: true,
        ball_position: [t.sin(), 0.5 * t.cos(), 0.0],
        ball_velocity: [1.0, 0.0, 0.0],
        num_robots: robots.len() as i32,
        robots,
        ..Default::default()
    }
}

fn shapes(team: i8, frame: usize, count: usize) -> DebugShapes {
    let shapes: Vec<DebugShape> = (0..count)
        .map(|k| DebugShape {
            kind: DebugShape::CIRCLE,
            layer: "test".into(),
            key: if k == 0 { "kept".into() } else { String::new() },
            keep: k == 0,
            colour: 0x00ff_00ff,
            team: -1,
            robot: -1,
            radius: 0.1,
            num_points: 1,
            x: vec![frame as f32 * 0.001],
            y: vec![k as f32 * 0.01],
            ..Default::default()
        })
        .collect();
    DebugShapes {
        frame_number: frame as i64 + 1,
        sim_time: frame as f64 * 0.01,
        source: if team == 0 { "yellow" } else { "blue" }.into(),
        clear_kept: false,
        num_shapes: shapes.len() as i32,
        shapes,
    }
}

fn referee(game: &Game, frame: usize) -> RefereeState {
    let blue_goals = i32::from(frame >= game.goal_at);
    RefereeState {
        frame_number: frame as i64 + 1,
        sim_time: frame as f64 * 0.01,
        command: if (frame / game.command_every) % 2 == 0 {
            3
        } else {
            1
        },
        command_counter: (frame / game.command_every) as i32,
        stage: 1,
        stage_time_left: 300.0 - frame as f64 * 0.01,
        score: [0, blue_goals],
        ..Default::default()
    }
}

/// Writes the game to `path`; returns the events written.
pub fn write(game: &Game, path: &Path) -> i64 {
    let file = std::fs::File::create(path).expect("log file");
    let mut log = LogWriter::new(std::io::BufWriter::new(file));
    let start_us = 1_700_000_000_000_000i64;
    for frame in 0..game.frames {
        let t = start_us + frame as i64 * 10_000;
        // The referee goes out before the frame it belongs to (as the simulator sends it),
        // every tenth frame and on every change.
        let changes = frame == game.goal_at || frame % game.command_every == 0;
        if frame % 10 == 0 || changes {
            log.write(
                t,
                channels::REFEREE,
                &referee(game, frame).encode().unwrap(),
            )
            .unwrap();
        }
        log.write(t, channels::VISION, &vision(frame).encode().unwrap())
            .unwrap();
        for team in 0..2i8 {
            let commands: Vec<RobotCommand> = (0..6)
                .map(|id| RobotCommand {
                    id,
                    velocity: Twist2d {
                        vx: 0.5,
                        vy: 0.0,
                        omega: 0.0,
                    },
                    ..Default::default()
                })
                .collect();
            let c = TeamCommands {
                frame_number: frame as i64 + 1,
                team,
                num_commands: 6,
                commands,
            };
            let (cmd_channel, tel_channel) = if team == 0 {
                (channels::COMMANDS_YELLOW, channels::TELEMETRY_YELLOW)
            } else {
                (channels::COMMANDS_BLUE, channels::TELEMETRY_BLUE)
            };
            log.write(t + 2000, cmd_channel, &c.encode().unwrap())
                .unwrap();
            let robots: Vec<RobotTelemetry> = (0..6)
                .map(|id| RobotTelemetry {
                    id,
                    role: "attacker".into(),
                    skill: "pd_move".into(),
                    status: 1,
                    has_target: true,
                    target: Pose2d {
                        x: 1.0,
                        y: 1.0,
                        theta: 0.0,
                    },
                    ..Default::default()
                })
                .collect();
            let tel = Telemetry {
                frame_number: frame as i64 + 1,
                sim_time: frame as f64 * 0.01,
                team,
                play: "offense".into(),
                num_robots: 6,
                robots,
            };
            log.write(t + 2000, tel_channel, &tel.encode().unwrap())
                .unwrap();
            if game.shapes > 0 {
                let d = shapes(team, frame, game.shapes);
                log.write(t + 2000, channels::DEBUG, &d.encode().unwrap())
                    .unwrap();
            }
        }
    }
    log.flush().unwrap();
    log.events()
}
