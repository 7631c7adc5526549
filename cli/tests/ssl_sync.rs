//! The synchronous protocol against `stp sim --ssl --ssl-sync`, over real UDP on loopback: each
//! request steps the simulator as far as it asks and is answered with the four cameras'
//! detections of the state it ran to; between requests the simulator stands still; the robot
//! control in the request drives the robot; a step that cannot be is answered with an error.

mod support;

use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::process::Stdio;
use std::time::{Duration, Instant};

use prost::Message;
use ssl_proto::simulation::{
    robot_move_command, MoveLocalVelocity, RobotCommand, RobotControl, RobotMoveCommand,
    SimulationSyncRequest, SimulationSyncResponse,
};
use support::{free_udp_port, stp_in_repo as stp, Killed};

fn drive(forward: f32) -> RobotControl {
    RobotControl {
        robot_commands: vec![RobotCommand {
            id: 1,
            move_command: Some(RobotMoveCommand {
                command: Some(robot_move_command::Command::LocalVelocity(
                    MoveLocalVelocity {
                        forward,
                        left: 0.0,
                        angular: 0.0,
                    },
                )),
            }),
            kick_speed: None,
            kick_angle: None,
            dribbler_speed: None,
        }],
    }
}

fn step(client: &UdpSocket, to: SocketAddrV4, seconds: f32) -> Option<SimulationSyncResponse> {
    let request = SimulationSyncRequest {
        sim_step: Some(seconds),
        simulator_command: None,
        robot_control: Some(drive(1.0)),
    };
    client.send_to(&request.encode_to_vec(), to).expect("sent");
    let mut buffer = vec![0u8; 65_536];
    let (len, _) = client.recv_from(&mut buffer).ok()?;
    Some(SimulationSyncResponse::decode(&buffer[..len]).expect("a sync response"))
}

/// The capture time (s) and blue robot 1's place (mm) in a response.
fn state(response: &SimulationSyncResponse) -> (f64, (f32, f32)) {
    let t = response.detection.first().expect("detections").t_capture;
    let robot = response
        .detection
        .iter()
        .flat_map(|d| &d.robots_blue)
        .find(|r| r.robot_id == Some(1))
        .expect("blue robot 1 in sight");
    (t, (robot.x, robot.y))
}

#[test]
fn each_request_steps_the_simulator_as_far_as_it_asks_and_no_further() {
    let sync = SocketAddrV4::new(Ipv4Addr::LOCALHOST, free_udp_port());
    let _sim = Killed(vec![stp()
        .args([
            "sim",
            "--ssl",
            "--url",
            "memq://",
            "--no-referee",
            "--realism",
            "none",
        ])
        .args(["--ssl-vision", &format!("224.5.23.2:{}", free_udp_port())])
        .args(["--ssl-referee", &format!("224.5.23.1:{}", free_udp_port())])
        .args([
            "--ssl-control-ports",
            &format!("{},{}", free_udp_port(), free_udp_port()),
        ])
        .args(["--ssl-sync", &sync.port().to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("stp sim starts")]);
    let client = UdpSocket::bind("127.0.0.1:0").expect("a socket");
    client
        .set_read_timeout(Some(Duration::from_millis(500)))
        .expect("a timeout");
    let started = Instant::now();
    let first = loop {
        if let Some(response) = step(&client, sync, 0.1) {
            break response;
        }
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "the sync port never answered"
        );
    };
    assert_eq!(first.detection.len(), 4, "four cameras");
    assert!(first
        .robot_control_response
        .as_ref()
        .is_some_and(|r| r.errors.is_empty()));
    let (mut t, start) = state(&first);
    let mut place = start;
    for _ in 0..5 {
        // Standing still between requests: the next one still ends 0.1 s later.
        std::thread::sleep(Duration::from_millis(50));
        let response = step(&client, sync, 0.1).expect("an answer");
        let (t_next, next) = state(&response);
        assert!(
            (t_next - t - 0.1).abs() < 1e-3,
            "stepped {} s for 0.1 s",
            t_next - t
        );
        t = t_next;
        place = next;
    }
    let moved = (place.0 - start.0).hypot(place.1 - start.1);
    assert!(
        moved > 100.0,
        "blue robot 1 moved {moved} mm in 0.5 s at 1 m/s"
    );
    let long = step(&client, sync, 1.0).expect("an answer");
    assert!((state(&long).0 - t - 1.0).abs() < 1e-3);
    let bad = step(&client, sync, -1.0).expect("an answer");
    let codes: Vec<_> = bad
        .robot_control_response
        .iter()
        .flat_map(|r| &r.errors)
        .filter_map(|e| e.code.clone())
        .collect();
    assert_eq!(codes, ["INVALID_VALUE"]);
    assert!(bad.detection.is_empty());
    // Garbage and a request cut short: refused (counted, not answered); the port goes on.
    let whole = SimulationSyncRequest {
        sim_step: Some(0.1),
        simulator_command: None,
        robot_control: Some(drive(1.0)),
    }
    .encode_to_vec();
    for junk in [&[0xff, 0xff, 0xff][..], &whole[..whole.len() - 3]] {
        client.send_to(junk, sync).expect("sent");
    }
    let mut buffer = [0u8; 64];
    assert!(
        client.recv_from(&mut buffer).is_err(),
        "garbage was answered"
    );
    let after = step(&client, sync, 0.1).expect("answered after the garbage");
    assert!((state(&after).0 - state(&long).0 - 0.1).abs() < 1e-3);
}
