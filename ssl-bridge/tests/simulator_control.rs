//! The simulator control port: a simulator command becomes one `SIM_CONTROL` request (unset
//! fields filled from what the cameras saw), is answered once the simulator's result arrives,
//! with an error for every unsupported field; the vision port can be changed; in tournament
//! mode only the configured addresses are heard.

mod support;

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::time::Duration;

use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{Pose2d, SimControl, SimControlResult, VisionFrame, VisionRobot};
use prost::Message;
use ssl_bridge::net::join_multicast;
use ssl_bridge::serve::server::{ServerConfig, SslServer};
use ssl_bridge::serve::simulator_port::SimulatorControlFrom;
use ssl_proto::simulation::{
    RobotId, RobotSpecs, SimulatorCommand, SimulatorConfig, SimulatorControl, SimulatorResponse,
    Team, TeleportBall, TeleportRobot,
};
use ssl_proto::vision::SslWrapperPacket;
use vocab::TeamColor;

fn server(lcm: &Lcm, from: SimulatorControlFrom) -> SslServer {
    SslServer::new(
        ServerConfig {
            tournament: matches!(from, SimulatorControlFrom::Only(_)),
            simulator_control: Some((0, from)),
            ..support::loopback_server()
        },
        lcm.clone(),
    )
    .expect("the server binds on loopback")
}

fn seen_frame(capture_time_us: i64) -> VisionFrame {
    VisionFrame {
        frame_number: 10,
        capture_time_us,
        ball_visible: true,
        ball_position: [1.0, 2.0, 0.0215],
        ball_velocity: [0.5, 0.0, 0.0],
        robots: vec![VisionRobot {
            team: TeamColor::Blue.wire(),
            id: 3,
            visible: true,
            pose: Pose2d {
                x: -1.0,
                y: -2.0,
                theta: 0.7,
            },
            velocity: Default::default(),
        }],
        num_robots: 1,
        ..Default::default()
    }
}

fn client() -> UdpSocket {
    let socket = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).expect("a socket");
    socket
        .set_read_timeout(Some(Duration::from_secs(2)))
        .expect("a timeout");
    socket
}

fn response(socket: &UdpSocket) -> SimulatorResponse {
    let mut buffer = [0u8; 4096];
    let (len, _) = socket.recv_from(&mut buffer).expect("a simulator response");
    SimulatorResponse::decode(&buffer[..len]).expect("a response")
}

fn codes(response: &SimulatorResponse) -> Vec<&str> {
    response
        .errors
        .iter()
        .map(|e| e.code.as_deref().unwrap_or(""))
        .collect()
}

fn pump(server: &mut SslServer, lcm: &Lcm) {
    std::thread::sleep(Duration::from_millis(30));
    server.pump().expect("a pump");
    lcm.handle_timeout(Duration::from_millis(50)).expect("LCM");
}

#[test]
fn a_teleport_goes_to_the_simulator_and_is_answered_with_its_result_and_the_unsupported_fields() {
    let lcm = Lcm::new("memq://").expect("memq");
    let requests = lcm
        .subscribe_message::<SimControl>(channels::SIM_CONTROL)
        .expect("SIM_CONTROL");
    let mut server = server(&lcm, SimulatorControlFrom::Anyone);
    let address: SocketAddr = server.simulator_address().expect("bound");
    lcm.publish_message(channels::VISION, &seen_frame(1_000))
        .expect("VISION");
    pump(&mut server, &lcm);
    let client = client();
    let command = SimulatorCommand {
        control: Some(SimulatorControl {
            // Only x: y, height and velocity stay as the cameras saw them.
            teleport_ball: Some(TeleportBall {
                x: Some(-1.5),
                ..Default::default()
            }),
            teleport_robot: vec![TeleportRobot {
                id: RobotId {
                    id: Some(3),
                    team: Some(Team::Blue as i32),
                },
                y: Some(0.25),
                ..Default::default()
            }],
            // Faster than the simulator runs.
            simulation_speed: Some(500.0),
        }),
        config: Some(SimulatorConfig {
            robot_specs: vec![RobotSpecs::default()],
            ..Default::default()
        }),
    };
    client
        .send_to(&command.encode_to_vec(), address)
        .expect("sent");
    pump(&mut server, &lcm);
    let request = requests.try_recv().expect("a SIM_CONTROL request").message;
    assert!(request.teleport_ball);
    assert_eq!(request.ball_position, [-1.5, 2.0, 0.0215]);
    assert_eq!(request.ball_velocity, [0.5, 0.0, 0.0]);
    assert_eq!(request.teleports.len(), 1);
    let robot = &request.teleports[0];
    assert_eq!(
        (robot.team, robot.id, robot.present),
        (TeamColor::Blue.wire(), 3, true)
    );
    assert_eq!(
        (robot.pose.x, robot.pose.y, robot.pose.theta),
        (-1.0, 0.25, 0.7)
    );
    assert_eq!(request.pause, SimControl::PAUSE_NO_CHANGE);
    // Nothing is answered before the simulator has decided.
    client
        .set_read_timeout(Some(Duration::from_millis(100)))
        .expect("a timeout");
    let mut buffer = [0u8; 64];
    assert!(client.recv_from(&mut buffer).is_err(), "answered too early");
    lcm.publish_message(
        channels::SIM_CONTROL_RESULT,
        &SimControlResult {
            request_id: request.request_id,
            applied: false,
            field: "teleports[0]".into(),
            message: "(-1, 0.25) is inside a wall".into(),
        },
    )
    .expect("SIM_CONTROL_RESULT");
    lcm.handle_timeout(Duration::from_millis(50)).expect("LCM");
    pump(&mut server, &lcm);
    let answer = response(&client);
    assert_eq!(
        codes(&answer),
        [
            "UNSUPPORTED_SIMULATION_SPEED",
            "UNSUPPORTED_CONFIG_ROBOT_SPECS",
            "REFUSED"
        ]
    );
    assert!(
        answer.errors[2]
            .message
            .as_deref()
            .is_some_and(|m| m.contains("teleports[0]")),
        "{answer:?}"
    );
    // A result for somebody else's request is no answer of the server's.
    lcm.publish_message(
        channels::SIM_CONTROL_RESULT,
        &SimControlResult {
            request_id: 7,
            applied: true,
            ..Default::default()
        },
    )
    .expect("SIM_CONTROL_RESULT");
    pump(&mut server, &lcm);
    client
        .set_read_timeout(Some(Duration::from_millis(100)))
        .expect("a timeout");
    assert!(client.recv_from(&mut buffer).is_err());
    assert_eq!(server.traffic().simulator_commands, 1);
    assert_eq!(server.traffic().simulator_errors, 3);
}

#[test]
fn pause_resume_and_a_ball_nobody_sees() {
    let lcm = Lcm::new("memq://").expect("memq");
    let requests = lcm
        .subscribe_message::<SimControl>(channels::SIM_CONTROL)
        .expect("SIM_CONTROL");
    let mut server = server(&lcm, SimulatorControlFrom::Anyone);
    let address = server.simulator_address().expect("bound");
    let client = client();
    let speed = |speed: f32| SimulatorCommand {
        control: Some(SimulatorControl {
            simulation_speed: Some(speed),
            ..Default::default()
        }),
        config: None,
    };
    // A speed resumes at that pace; 0 pauses and keeps the pace.
    for (value, pause, pace) in [
        (0.0, SimControl::PAUSE, 0.0),
        (1.0, SimControl::RESUME, 1.0),
        (2.5, SimControl::RESUME, 2.5),
    ] {
        client
            .send_to(&speed(value).encode_to_vec(), address)
            .expect("sent");
        pump(&mut server, &lcm);
        let request = requests.try_recv().expect("a request").message;
        assert_eq!(request.pause, pause);
        assert_eq!(request.realtime_speed, pace);
        assert!(!request.teleport_ball);
        lcm.publish_message(
            channels::SIM_CONTROL_RESULT,
            &SimControlResult {
                request_id: request.request_id,
                applied: true,
                ..Default::default()
            },
        )
        .expect("result");
        lcm.handle_timeout(Duration::from_millis(50)).expect("LCM");
        pump(&mut server, &lcm);
        assert!(response(&client).errors.is_empty());
    }
    // No frame seen yet: a ball teleport without x and y cannot be done; answered at once.
    let partial = SimulatorCommand {
        control: Some(SimulatorControl {
            teleport_ball: Some(TeleportBall {
                z: Some(0.1),
                ..Default::default()
            }),
            ..Default::default()
        }),
        config: None,
    };
    client
        .send_to(&partial.encode_to_vec(), address)
        .expect("sent");
    pump(&mut server, &lcm);
    assert_eq!(codes(&response(&client)), ["BALL_NOT_SEEN"]);
    assert!(
        requests.try_recv().is_none(),
        "nothing to ask the simulator"
    );
    // Not a simulator command at all: refused and counted, the port goes on.
    client.send_to(&[0xff, 0xff, 0xff], address).expect("sent");
    pump(&mut server, &lcm);
    assert_eq!(
        server.refusals().get("simulator control: malformed packet"),
        1
    );
}

#[test]
fn the_vision_port_moves_and_tournament_mode_hears_only_whom_it_is_told() {
    let lcm = Lcm::new("memq://").expect("memq");
    let mut server = server(&lcm, SimulatorControlFrom::Anyone);
    let address = server.simulator_address().expect("bound");
    let client = client();
    let new_port = support::free_port();
    let move_vision = SimulatorCommand {
        control: None,
        config: Some(SimulatorConfig {
            vision_port: Some(u32::from(new_port)),
            ..Default::default()
        }),
    };
    client
        .send_to(&move_vision.encode_to_vec(), address)
        .expect("sent");
    pump(&mut server, &lcm);
    assert!(response(&client).errors.is_empty());
    let vision = join_multicast(
        SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), new_port),
        Ipv4Addr::LOCALHOST,
    )
    .expect("joined on loopback");
    lcm.publish_message(channels::VISION, &seen_frame(2_000))
        .expect("VISION");
    lcm.handle_timeout(Duration::from_millis(50)).expect("LCM");
    pump(&mut server, &lcm);
    vision.set_nonblocking(false).expect("blocking");
    vision
        .set_read_timeout(Some(Duration::from_secs(2)))
        .expect("a timeout");
    let mut buffer = vec![0u8; 65_536];
    let len = vision.recv(&mut buffer).expect("vision on the new port");
    let packet = SslWrapperPacket::decode(&buffer[..len]).expect("a wrapper packet");
    assert!(packet.detection.is_some());

    let mut strict = self::server(
        &lcm,
        SimulatorControlFrom::Only(vec![Ipv4Addr::new(127, 0, 0, 2)]),
    );
    let address = strict.simulator_address().expect("bound");
    client
        .send_to(&move_vision.encode_to_vec(), address)
        .expect("sent");
    pump(&mut strict, &lcm);
    assert_eq!(
        strict
            .refusals()
            .get("simulator control: a sender not allowed (tournament mode)"),
        1
    );
    client
        .set_read_timeout(Some(Duration::from_millis(100)))
        .expect("a timeout");
    assert!(
        client.recv_from(&mut buffer).is_err(),
        "no answer to a stranger"
    );
    assert_eq!(strict.traffic().simulator_commands, 0);
}
