//! The simulator's SSL side: the cameras' split, the referee both ways, robot control taken and
//! answered (with the ball contact as feedback), tournament mode.

mod support;

use std::net::{Ipv4Addr, UdpSocket};
use std::time::Duration;

use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{Pose2d, RefereeState, TeamCommands, VisionFrame, VisionRobot};
use prost::Message;
use ssl_bridge::referee_in::RefereeReader;
use ssl_bridge::refusals::Refusals;
use ssl_bridge::serve::cameras::{detection_frames, Camera};
use ssl_bridge::serve::geometry::{field_from_geometry, geometry};
use ssl_bridge::serve::referee_out::referee_message;
use ssl_bridge::serve::server::{ServerConfig, SslServer};
use ssl_proto::simulation::{
    robot_move_command, MoveLocalVelocity, MoveWheelVelocity, RobotCommand, RobotControl,
    RobotControlResponse, RobotMoveCommand,
};
use vocab::{FieldConfig, RefereeCommand, TeamColor};

fn robot_at(id: i32, x: f64, y: f64) -> VisionRobot {
    VisionRobot {
        team: TeamColor::Blue.wire(),
        id,
        visible: true,
        pose: Pose2d { x, y, theta: 0.0 },
        velocity: Default::default(),
    }
}

#[test]
fn four_cameras_split_the_field_with_overlaps_and_the_geometry_reads_back() {
    let field = FieldConfig::division_b();
    let cameras = Camera::for_field(&field);
    assert_eq!(cameras.len(), 4);
    let frame = VisionFrame {
        capture_time_us: 1_700_000_000_000_000,
        sim_time: 5.0,
        send_time: 5.02,
        ball_visible: true,
        ball_position: [-3.0, -2.0, 0.0215],
        robots: vec![robot_at(1, 0.0, 0.0), robot_at(2, 3.0, 2.0)],
        num_robots: 2,
        ..Default::default()
    };
    let frames = detection_frames(&frame, &cameras, 7);
    assert_eq!(frames.len(), 4);
    let seen = |id: u32| {
        frames
            .iter()
            .filter(|f| f.robots_blue.iter().any(|r| r.robot_id == Some(id)))
            .count()
    };
    assert_eq!(seen(1), 4, "the centre is in every camera's overlap");
    assert_eq!(seen(2), 1);
    assert_eq!(frames.iter().filter(|f| !f.balls.is_empty()).count(), 1);
    let f = &frames[0];
    assert_eq!(f.t_capture, 1_700_000_000.0);
    assert!((f.t_sent - f.t_capture - 0.02).abs() < 1e-6);
    let robot = frames
        .iter()
        .flat_map(|f| &f.robots_blue)
        .find(|r| r.robot_id == Some(2))
        .expect("robot 2");
    assert_eq!((robot.x, robot.y), (3000.0, 2000.0));
    let data = geometry(&field, &cameras);
    assert_eq!(data.field.field_length, 9000);
    assert_eq!(data.calib.len(), 4);
    let back = field_from_geometry(&data.field, &field, &field.name).expect("a field");
    assert_eq!(back, field);
    let mut broken = data.field.clone();
    broken.goal_width = 0;
    let e = field_from_geometry(&broken, &field, "x").expect_err("no goal");
    assert!(e.contains("goal_width"), "{e}");
}

#[test]
fn every_referee_state_goes_out_and_comes_back_the_same() {
    let mut reader = RefereeReader::default();
    let mut refusals = Refusals::default();
    for (k, command) in RefereeCommand::all().enumerate() {
        let state = RefereeState {
            command: command.wire(),
            command_counter: k as i32,
            stage: vocab::Stage::SecondHalf.wire(),
            stage_time_left: 42.5,
            score: [1, 2],
            goalie_id: [0, 3],
            blue_on_positive_half: true,
            designated_position: [1.25, -0.5],
            ..Default::default()
        };
        let msg = referee_message(&state, 1_000 + k as u64, 1_000).expect("a message");
        let back = reader.read(&msg, &mut refusals).expect("read back");
        assert_eq!(back.command, state.command, "{command:?}");
        assert_eq!(
            (back.stage, back.stage_time_left),
            (state.stage, state.stage_time_left)
        );
        assert_eq!((back.score, back.goalie_id), (state.score, state.goalie_id));
        assert!(back.blue_on_positive_half);
        if let RefereeCommand::BallPlacement(_) = command {
            assert_eq!(back.designated_position, state.designated_position);
        }
    }
    assert_eq!(refusals.total(), 0, "{refusals}");
}

fn control(id: u32, wheels: bool) -> RobotControl {
    let command = if wheels {
        robot_move_command::Command::WheelVelocity(MoveWheelVelocity {
            front_right: 1.0,
            back_right: 1.0,
            back_left: 1.0,
            front_left: 1.0,
        })
    } else {
        robot_move_command::Command::LocalVelocity(MoveLocalVelocity {
            forward: 0.5,
            left: 0.0,
            angular: 1.0,
        })
    };
    RobotControl {
        robot_commands: vec![RobotCommand {
            id,
            move_command: Some(RobotMoveCommand {
                command: Some(command),
            }),
            kick_speed: Some(2.0),
            kick_angle: Some(0.0),
            dribbler_speed: None,
        }],
    }
}

#[test]
fn robot_control_is_taken_answered_and_in_tournament_mode_from_one_address_only() {
    let lcm = Lcm::new("memq://").expect("memq");
    let commands = lcm
        .subscribe_message::<TeamCommands>(channels::COMMANDS_BLUE)
        .expect("COMMANDS_BLUE");
    let mut server = SslServer::new(
        ServerConfig {
            tournament: true,
            simulator_control: None,
            ..support::loopback_server()
        },
        lcm.clone(),
    )
    .expect("the server binds on loopback");
    let [Some(blue), Some(_)] = server.control_addresses() else {
        panic!("bound control ports")
    };
    let first = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).expect("a socket");
    let second = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).expect("a socket");
    first
        .set_read_timeout(Some(Duration::from_secs(2)))
        .expect("a timeout");
    server.set_ball_contact(Some((TeamColor::Blue, 3)));
    first
        .send_to(&control(3, false).encode_to_vec(), blue)
        .expect("sent");
    std::thread::sleep(Duration::from_millis(50));
    server.pump().expect("a pump");
    lcm.handle_timeout(Duration::from_millis(100)).expect("LCM");
    let got = commands.try_recv().expect("blue's commands").message;
    assert_eq!(got.commands.len(), 1);
    assert_eq!((got.commands[0].id, got.commands[0].velocity.vx), (3, 0.5));
    let mut buffer = [0u8; 1024];
    let (len, _) = first.recv_from(&mut buffer).expect("an answer");
    let answer = RobotControlResponse::decode(&buffer[..len]).expect("a response");
    assert!(answer.errors.is_empty(), "{answer:?}");
    // The ball is at robot 3's dribbler: the feedback says so.
    assert_eq!(answer.feedback.len(), 1);
    assert_eq!(
        (
            answer.feedback[0].id,
            answer.feedback[0].dribbler_ball_contact
        ),
        (3, Some(true))
    );
    // Wheel velocities: answered with an error that names them.
    first
        .send_to(&control(3, true).encode_to_vec(), blue)
        .expect("sent");
    // Another address in tournament mode: refused, counted, nothing published.
    second
        .send_to(&control(4, false).encode_to_vec(), blue)
        .expect("sent");
    std::thread::sleep(Duration::from_millis(50));
    server.pump().expect("a pump");
    let (len, _) = first.recv_from(&mut buffer).expect("an answer");
    let answer = RobotControlResponse::decode(&buffer[..len]).expect("a response");
    assert_eq!(answer.errors.len(), 1);
    assert_eq!(
        answer.errors[0].code.as_deref(),
        Some("UNSUPPORTED_MOVE_COMMAND")
    );
    assert_eq!(server.refusals().get("control: a second source address"), 1);
    lcm.handle_timeout(Duration::from_millis(100)).expect("LCM");
    let published: Vec<TeamCommands> = commands.drain().into_iter().map(|r| r.message).collect();
    assert!(
        published
            .iter()
            .all(|c| c.commands.iter().all(|r| r.id != 4)),
        "{published:?}"
    );
}

#[test]
fn a_capture_repeated_with_a_wobbling_wall_clock_goes_out_once() {
    let lcm = Lcm::new("memq://").expect("memq");
    let mut server = SslServer::new(
        ServerConfig {
            tournament: false,
            simulator_control: None,
            ..support::loopback_server()
        },
        lcm.clone(),
    )
    .expect("the server binds on loopback");
    // The simulator sends the newest capture every period until the camera takes the next;
    // in real time the capture's wall clock is worked out afresh each time.
    for (sim_time, wall_us) in [
        (1.0, 1_000_000),
        (1.0, 1_000_003),
        (1.0, 999_998),
        (1.016, 1_016_001),
    ] {
        let frame = VisionFrame {
            sim_time,
            capture_time_us: 1_700_000_000_000_000 + wall_us,
            ball_visible: true,
            robots: vec![robot_at(1, 0.0, 0.0)],
            num_robots: 1,
            ..Default::default()
        };
        lcm.publish_message(channels::VISION, &frame)
            .expect("VISION");
        lcm.handle_timeout(Duration::from_millis(20)).expect("LCM");
        server.pump().expect("a pump");
    }
    assert_eq!(
        server.traffic().camera_frames_sent,
        2 * 4,
        "two captures, four cameras"
    );
}
