//! `stp sim --ssl --ssl-simulator-control` as an SSL AI drives it, over real UDP on loopback:
//! a teleport is answered without errors and the cameras then see the ball where it was put;
//! a pause stops the cameras, a resume starts them again, a speed of 3 runs the capture clock at
//! three times the wall clock's; an unsupported field is answered with its error code.

mod support;

use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::process::Stdio;
use std::time::{Duration, Instant};

use prost::Message;
use ssl_bridge::net::join_multicast;
use ssl_proto::simulation::{SimulatorCommand, SimulatorControl, SimulatorResponse, TeleportBall};
use ssl_proto::vision::SslWrapperPacket;
use support::{free_udp_port, stp_in_repo as stp, Killed};

fn ask(client: &UdpSocket, to: SocketAddrV4, command: &SimulatorCommand) -> SimulatorResponse {
    client.send_to(&command.encode_to_vec(), to).expect("sent");
    let mut buffer = [0u8; 4096];
    let (len, _) = client.recv_from(&mut buffer).expect("a simulator response");
    SimulatorResponse::decode(&buffer[..len]).expect("a response")
}

fn speed(speed: f32) -> SimulatorCommand {
    SimulatorCommand {
        control: Some(SimulatorControl {
            simulation_speed: Some(speed),
            ..Default::default()
        }),
        config: None,
    }
}

/// What `read` takes from each detection packet that arrives within `window`.
fn seen<T>(
    vision: &UdpSocket,
    window: Duration,
    read: impl Fn(&ssl_proto::vision::SslDetectionFrame) -> Vec<T>,
) -> Vec<T> {
    let mut buffer = vec![0u8; 65_536];
    let until = Instant::now() + window;
    let mut seen = Vec::new();
    while Instant::now() < until {
        let Ok(len) = vision.recv(&mut buffer) else {
            continue;
        };
        if let Ok(packet) = SslWrapperPacket::decode(&buffer[..len]) {
            seen.extend(packet.detection.iter().flat_map(&read));
        }
    }
    seen
}

/// The ball positions (mm) of the detection packets that arrive within `window`.
fn balls_seen(vision: &UdpSocket, window: Duration) -> Vec<(f32, f32)> {
    seen(vision, window, |d| {
        d.balls.iter().map(|b| (b.x, b.y)).collect()
    })
}

/// The capture times (s) of the detection packets that arrive within `window`.
fn captures_seen(vision: &UdpSocket, window: Duration) -> Vec<f64> {
    seen(vision, window, |d| vec![d.t_capture])
}

#[test]
fn an_ssl_ai_teleports_the_ball_pauses_and_resumes_the_simulator() {
    let vision_group = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), free_udp_port());
    let control = SocketAddrV4::new(Ipv4Addr::LOCALHOST, free_udp_port());
    let _sim = Killed(vec![stp()
        .args(["sim", "--ssl", "--url", "memq://", "--seconds", "30"])
        .args(["--no-referee", "--realism", "none"])
        .args(["--ssl-vision", &vision_group.to_string()])
        .args(["--ssl-referee", &format!("224.5.23.1:{}", free_udp_port())])
        .args([
            "--ssl-control-ports",
            &format!("{},{}", free_udp_port(), free_udp_port()),
        ])
        .args(["--ssl-simulator-control", &control.port().to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("stp sim starts")]);
    let vision = join_multicast(vision_group, Ipv4Addr::LOCALHOST).expect("joined on loopback");
    vision.set_nonblocking(false).expect("blocking");
    vision
        .set_read_timeout(Some(Duration::from_millis(50)))
        .expect("a timeout");
    let started = Instant::now();
    while balls_seen(&vision, Duration::from_millis(100)).is_empty() {
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "the simulator never sent vision"
        );
    }
    let client = UdpSocket::bind("127.0.0.1:0").expect("a socket");
    client
        .set_read_timeout(Some(Duration::from_secs(2)))
        .expect("a timeout");
    let teleport = SimulatorCommand {
        control: Some(SimulatorControl {
            teleport_ball: Some(TeleportBall {
                x: Some(2.0),
                y: Some(-1.0),
                vx: Some(0.0),
                vy: Some(0.0),
                ..Default::default()
            }),
            ..Default::default()
        }),
        config: None,
    };
    let answer = ask(&client, control, &teleport);
    assert!(answer.errors.is_empty(), "{answer:?}");
    let seen = balls_seen(&vision, Duration::from_millis(300));
    let last = *seen.last().expect("the ball is seen after the teleport");
    assert!(
        (last.0 - 2000.0).abs() < 20.0 && (last.1 + 1000.0).abs() < 20.0,
        "the ball is at {last:?} mm"
    );

    assert!(ask(&client, control, &speed(0.0)).errors.is_empty());
    // What was on its way when the pause came may still arrive; then nothing.
    let _ = balls_seen(&vision, Duration::from_millis(100));
    assert!(
        balls_seen(&vision, Duration::from_millis(400)).is_empty(),
        "the cameras go on while paused"
    );
    assert!(ask(&client, control, &speed(1.0)).errors.is_empty());
    assert!(
        !balls_seen(&vision, Duration::from_millis(400)).is_empty(),
        "the cameras do not start again after a resume"
    );

    // Three times real time: the capture clock runs at the simulation's pace, three times the
    // wall clock's (within a wide band: the machine may be busy).
    assert!(ask(&client, control, &speed(3.0)).errors.is_empty());
    let _ = captures_seen(&vision, Duration::from_millis(100));
    let window = Duration::from_millis(600);
    let captures = captures_seen(&vision, window);
    let (first, last) = (captures[0], captures[captures.len() - 1]);
    let pace = (last - first) / window.as_secs_f64();
    assert!(
        (2.0..=3.3).contains(&pace),
        "captures run at {pace} times the wall clock"
    );
    assert!(
        captures.windows(2).all(|w| w[1] >= w[0]),
        "capture times went back"
    );

    let answer = ask(&client, control, &speed(1000.0));
    let codes: Vec<_> = answer
        .errors
        .iter()
        .filter_map(|e| e.code.clone())
        .collect();
    assert_eq!(codes, ["UNSUPPORTED_SIMULATION_SPEED"]);
}
