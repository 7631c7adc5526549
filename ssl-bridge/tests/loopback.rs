//! The bridge on real sockets over loopback: SSL packets sent to multicast groups on 127.0.0.1
//! come out on `VISION` and `REFEREE` in the project's units; the team's commands come out as
//! the simulation protocol's robot control at the simulator's address; garbage is counted.

mod support;

use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::time::{Duration, Instant};

use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{RefereeState, RobotCommand, TeamCommands, Twist2d, VisionFrame};
use prost::Message;
use ssl_bridge::bridge::{Bridge, BridgeConfig, CommandSink};
use ssl_proto::referee::{referee, Referee};
use ssl_proto::simulation::{
    robot_move_command, RobotControl, RobotControlResponse, RobotFeedback,
};
use ssl_proto::vision::{SslDetectionFrame, SslDetectionRobot, SslWrapperPacket};
use vocab::{FieldConfig, RefereeCommand, RobotConfig, TeamColor};

const LOOPBACK: Ipv4Addr = Ipv4Addr::LOCALHOST;

/// A port nothing on this machine uses now.
fn multicast_sender() -> UdpSocket {
    let socket = UdpSocket::bind((LOOPBACK, 0)).expect("a socket");
    socket.set_multicast_loop_v4(true).expect("multicast loop");
    // Bound to 127.0.0.1, its multicast leaves on loopback.
    socket
}

fn vision_packet() -> Vec<u8> {
    SslWrapperPacket {
        detection: Some(SslDetectionFrame {
            frame_number: 1,
            t_capture: 100.0,
            t_sent: 100.004,
            camera_id: 0,
            robots_yellow: vec![SslDetectionRobot {
                confidence: 0.9,
                robot_id: Some(4),
                x: 1200.0,
                y: -300.0,
                orientation: Some(0.25),
                ..Default::default()
            }],
            ..Default::default()
        }),
        geometry: None,
        ..Default::default()
    }
    .encode_to_vec()
}

fn referee_packet() -> Vec<u8> {
    Referee {
        packet_timestamp: 5_000_000,
        stage: referee::Stage::NormalFirstHalf as i32,
        command: referee::Command::BallPlacementBlue as i32,
        command_counter: 3,
        designated_position: Some(referee::Point {
            x: -2000.0,
            y: 1000.0,
        }),
        yellow: referee::TeamInfo {
            goalkeeper: 2,
            ..Default::default()
        },
        blue: Default::default(),
        ..Default::default()
    }
    .encode_to_vec()
}

/// Turns the bridge until `done` or two seconds pass.
fn turn_until(bridge: &mut Bridge, mut done: impl FnMut(&Bridge) -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(2) {
        bridge.turn(Duration::from_millis(5)).expect("a turn");
        if done(bridge) {
            return true;
        }
    }
    false
}

#[test]
fn packets_in_come_out_on_lcm_and_commands_go_to_the_simulator() {
    let vision = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), support::free_port());
    let referee_group = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 1), support::free_port());
    let simulator = UdpSocket::bind((LOOPBACK, 0)).expect("the simulator's socket");
    simulator
        .set_read_timeout(Some(Duration::from_secs(2)))
        .expect("a timeout");
    let lcm = Lcm::new("memq://").expect("memq");
    let frames = lcm
        .subscribe_message::<VisionFrame>(channels::VISION)
        .expect("VISION");
    let states = lcm
        .subscribe_message::<RefereeState>(channels::REFEREE)
        .expect("REFEREE");
    let mut bridge = Bridge::new(
        BridgeConfig {
            source: ssl_bridge::bridge::PacketSource::Multicast,
            team: TeamColor::Yellow,
            vision,
            referee: referee_group,
            interface: LOOPBACK,
            commands: CommandSink::Simulation(simulator.local_addr().expect("an address")),
            field: FieldConfig::division_b(),
            robot: RobotConfig::clone(vocab::robot::builtin()),
        },
        lcm.clone(),
    )
    .expect("the bridge joins on loopback");

    let out = multicast_sender();
    out.send_to(&vision_packet(), vision).expect("sent");
    out.send_to(&[0xFF, 0x01, 0x02], vision).expect("sent");
    out.send_to(&referee_packet(), referee_group).expect("sent");
    let mut frame = None;
    let mut state = None;
    assert!(turn_until(&mut bridge, |_| {
        frame = frame.take().or_else(|| frames.try_recv());
        state = state.take().or_else(|| states.try_recv());
        frame.is_some() && state.is_some()
    }));
    let frame = frame.expect("a frame").message;
    assert_eq!(frame.robots.len(), 1);
    let robot = &frame.robots[0];
    assert_eq!(
        (robot.team, robot.id, robot.visible),
        (TeamColor::Yellow.wire(), 4, true)
    );
    assert!((robot.pose.x - 1.2).abs() < 1e-6 && (robot.pose.y + 0.3).abs() < 1e-6);
    // The team's clock starts at the first frame; the capture's own time is kept beside it.
    assert_eq!((frame.sim_time, frame.capture_time_us), (0.0, 100_000_000));
    let state = state.expect("a state").message;
    assert_eq!(
        RefereeCommand::from_wire(state.command),
        Some(RefereeCommand::BallPlacement(TeamColor::Blue))
    );
    assert_eq!(state.designated_position, [-2.0, 1.0]);
    assert_eq!(state.goalie_id[TeamColor::Yellow.index()], 2);
    assert!(turn_until(&mut bridge, |b| b
        .refusals()
        .get("vision: malformed packet")
        == 1));

    let commands = TeamCommands {
        frame_number: 1,
        team: TeamColor::Yellow.wire(),
        num_commands: 2,
        commands: vec![
            RobotCommand {
                id: 4,
                velocity: Twist2d {
                    vx: 1.0,
                    vy: -0.5,
                    omega: 2.0,
                },
                kick_speed: 3.0,
                chip: true,
                dribbler: 0.5,
            },
            RobotCommand {
                id: 99,
                ..Default::default()
            },
        ],
    };
    lcm.publish_message(channels::COMMANDS_YELLOW, &commands)
        .expect("published");
    let mut buffer = [0u8; 2048];
    let mut got = None;
    let mut bridge_address = None;
    assert!(turn_until(&mut bridge, |_| {
        if let Ok((len, from)) = simulator.recv_from(&mut buffer) {
            got = Some(RobotControl::decode(&buffer[..len]).expect("robot control"));
            bridge_address = Some(from);
        }
        got.is_some()
    }));
    let control = got.expect("robot control");
    assert_eq!(control.robot_commands.len(), 1, "robot 99 refused");
    let command = &control.robot_commands[0];
    assert_eq!(command.id, 4);
    let Some(robot_move_command::Command::LocalVelocity(v)) =
        command.move_command.as_ref().and_then(|m| m.command)
    else {
        panic!("a local velocity: {command:?}")
    };
    assert_eq!((v.forward, v.left, v.angular), (1.0, -0.5, 2.0));
    assert_eq!(command.kick_speed, Some(3.0));
    let robot = vocab::robot::builtin();
    assert_eq!(command.kick_angle, Some(robot.kicker.chip_angle_deg as f32));
    assert_eq!(
        command.dribbler_speed,
        Some((0.5 * robot.dribbler.max_rpm) as f32)
    );
    assert_eq!(
        bridge.refusals().get("commands: robot id out of range"),
        1,
        "{}",
        bridge.status_line()
    );

    // The simulator's answer says the ball is at robot 4: the team's world hears it.
    let feedback = lcm
        .subscribe_message::<msgs::stp::RobotFeedback>(channels::FEEDBACK_YELLOW)
        .expect("FEEDBACK_YELLOW");
    let answer = RobotControlResponse {
        errors: Vec::new(),
        feedback: vec![
            RobotFeedback {
                id: 4,
                dribbler_ball_contact: Some(true),
                custom: None,
            },
            RobotFeedback {
                id: 99,
                dribbler_ball_contact: Some(true),
                custom: None,
            },
        ],
    };
    simulator
        .send_to(
            &answer.encode_to_vec(),
            bridge_address.expect("the bridge's address"),
        )
        .expect("answered");
    let mut heard = None;
    assert!(turn_until(&mut bridge, |_| {
        heard = heard.take().or_else(|| feedback.try_recv());
        heard.is_some()
    }));
    let heard = heard.expect("feedback").message;
    assert_eq!(
        (heard.ids, heard.dribbler_ball_contact),
        (vec![4], vec![true])
    );
    assert_eq!(
        bridge
            .refusals()
            .get("simulator: feedback for no robot of the league"),
        1
    );
}

#[test]
fn the_geometry_packet_names_the_teams_field_and_a_broken_one_is_refused() {
    let vision = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), support::free_port());
    let lcm = Lcm::new("memq://").expect("memq");
    let fields = lcm
        .subscribe_message::<msgs::stp::FieldGeometry>(channels::FIELD)
        .expect("FIELD");
    let mut bridge = Bridge::new(
        BridgeConfig {
            source: ssl_bridge::bridge::PacketSource::Multicast,
            team: TeamColor::Blue,
            vision,
            referee: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 1), support::free_port()),
            interface: LOOPBACK,
            commands: CommandSink::Off,
            field: FieldConfig::division_b(),
            robot: RobotConfig::clone(vocab::robot::builtin()),
        },
        lcm.clone(),
    )
    .expect("the bridge joins on loopback");
    let division_a = FieldConfig::division_a();
    let cameras = ssl_bridge::serve::cameras::Camera::for_field(&division_a);
    let geometry = ssl_bridge::serve::geometry::geometry(&division_a, &cameras);
    let packet = |geometry| {
        SslWrapperPacket {
            geometry: Some(geometry),
            ..Default::default()
        }
        .encode_to_vec()
    };
    let out = multicast_sender();
    out.send_to(&packet(geometry.clone()), vision)
        .expect("sent");
    let mut field = None;
    assert!(turn_until(&mut bridge, |_| {
        field = field.take().or_else(|| fields.try_recv());
        field.is_some()
    }));
    let field = field.expect("a FIELD message").message;
    assert_eq!((field.length, field.width), (12.0, 9.0));
    assert_eq!(field.goal_width, division_a.goal_width);
    assert_eq!(field.penalty_area_depth, division_a.penalty_area_depth);
    let mut broken = geometry;
    broken.field.field_width = 0;
    out.send_to(&packet(broken), vision).expect("sent");
    assert!(turn_until(&mut bridge, |b| b
        .refusals()
        .get("vision: geometry that is not a field")
        == 1));
}
