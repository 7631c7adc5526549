//! A goal through the full circle: with both teams behind their bridges, an SSL client rolls
//! the ball into blue's goal through the simulator control port once the game is on; the
//! simulator's referee counts it, the score reaches the yellow team's world as an SSL referee
//! message read by its bridge, and the kickoff that follows is taken through the bridges.

mod support;

use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::process::Stdio;
use std::time::{Duration, Instant};

use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{RefereeState, VisionFrame};
use prost::Message;
use ssl_proto::simulation::{SimulatorCommand, SimulatorControl, SimulatorResponse, TeleportBall};
use support::{free_udp_port, stp_in_repo as stp, Killed};
use vocab::{RefereeCommand, TeamColor};

/// What the test waits for, in order.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// The first kickoff's normal start.
    GameOn,
    /// The ball was sent; yellow's score is awaited.
    Shot,
    /// Scored: blue's kickoff and its normal start are awaited.
    Scored,
    /// Blue's kickoff started: the ball must leave the centre.
    Kickoff,
    Done,
}

fn roll_into_goal(client: &UdpSocket, to: SocketAddrV4, towards: f32) {
    let command = SimulatorCommand {
        control: Some(SimulatorControl {
            teleport_ball: Some(TeleportBall {
                x: Some(towards * 4.2),
                y: Some(0.3),
                z: Some(0.0),
                vx: Some(towards * 4.0),
                vy: Some(0.0),
                vz: Some(0.0),
                ..Default::default()
            }),
            ..Default::default()
        }),
        config: None,
    };
    client.send_to(&command.encode_to_vec(), to).expect("sent");
    let mut buffer = [0u8; 4096];
    let (len, _) = client.recv_from(&mut buffer).expect("a simulator response");
    let response = SimulatorResponse::decode(&buffer[..len]).expect("a response");
    assert!(response.errors.is_empty(), "{response:?}");
}

#[test]
fn a_goal_is_counted_reaches_the_team_and_the_kickoff_after_it_is_taken() {
    let vision = format!("224.5.23.2:{}", free_udp_port());
    let referee = format!("224.5.23.1:{}", free_udp_port());
    let (blue_port, yellow_port) = (free_udp_port(), free_udp_port());
    let control = SocketAddrV4::new(Ipv4Addr::LOCALHOST, free_udp_port());
    let mut processes = Killed::default();
    let mut yellow_url = String::new();
    for (team, port) in [("yellow", yellow_port), ("blue", blue_port)] {
        let url = format!("udpm://239.255.76.67:{}?ttl=0", free_udp_port());
        processes.0.push(
            stp()
                .args(["ssl-bridge", "--team", team, "--interface", "127.0.0.1"])
                .args(["--vision", &vision, "--referee", &referee, "--url", &url])
                .args(["--simulator", &format!("127.0.0.1:{port}")])
                .stderr(Stdio::null())
                .spawn()
                .expect("stp ssl-bridge starts"),
        );
        processes.0.push(
            stp()
                .args(["ai", "--team", team, "--config", "configs/team_default.ron"])
                .args(["--url", &url])
                .stderr(Stdio::null())
                .spawn()
                .expect("stp ai starts"),
        );
        if team == "yellow" {
            yellow_url = url;
        }
    }
    let lcm = Lcm::new(&yellow_url).expect("the test's LCM");
    let states = lcm
        .subscribe_message::<RefereeState>(channels::REFEREE)
        .expect("REFEREE");
    let frames = lcm
        .subscribe_message::<VisionFrame>(channels::VISION)
        .expect("VISION");
    std::thread::sleep(Duration::from_secs(1));
    processes.0.push(
        stp()
            .args(["sim", "--ssl", "--url", "memq://", "--seconds", "60"])
            .args(["--ssl-vision", &vision, "--ssl-referee", &referee])
            .args(["--ssl-control-ports", &format!("{blue_port},{yellow_port}")])
            .args(["--ssl-simulator-control", &control.port().to_string()])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("stp sim starts"),
    );
    let client = UdpSocket::bind("127.0.0.1:0").expect("a socket");
    client
        .set_read_timeout(Some(Duration::from_secs(2)))
        .expect("a timeout");
    let start = Instant::now();
    let mut phase = Phase::GameOn;
    let mut since = Instant::now();
    let mut last: Option<RefereeState> = None;
    let mut kickoff_prepared = false;
    while phase != Phase::Done {
        assert!(
            start.elapsed() < Duration::from_secs(45),
            "stuck at {phase:?}; the referee last said {last:?}"
        );
        lcm.handle_timeout(Duration::from_millis(10)).expect("LCM");
        for state in states.drain() {
            last = Some(state.message);
        }
        let ball_off_centre = frames.drain().iter().any(|f| {
            f.message.ball_visible
                && f.message.ball_position[0].hypot(f.message.ball_position[1]) > 0.2
        });
        let Some(state) = &last else {
            continue;
        };
        let command = RefereeCommand::from_wire(state.command);
        match phase {
            Phase::GameOn if command == Some(RefereeCommand::NormalStart) => {
                // Yellow scores in the goal blue defends.
                let towards = if state.blue_on_positive_half {
                    1.0
                } else {
                    -1.0
                };
                std::thread::sleep(Duration::from_millis(300));
                roll_into_goal(&client, control, towards);
                phase = Phase::Shot;
                since = Instant::now();
            }
            Phase::Shot => {
                if state.score[TeamColor::Yellow.index()] == 1 {
                    phase = Phase::Scored;
                    since = Instant::now();
                } else {
                    assert!(
                        since.elapsed() < Duration::from_secs(5),
                        "no goal counted: {state:?}"
                    );
                }
            }
            Phase::Scored => {
                if command == Some(RefereeCommand::PrepareKickoff(TeamColor::Blue)) {
                    kickoff_prepared = true;
                }
                if kickoff_prepared && command == Some(RefereeCommand::NormalStart) {
                    phase = Phase::Kickoff;
                    since = Instant::now();
                }
            }
            Phase::Kickoff => {
                if ball_off_centre {
                    phase = Phase::Done;
                } else {
                    assert!(
                        since.elapsed() < Duration::from_secs(10),
                        "blue's kickoff after the goal was not taken"
                    );
                }
            }
            _ => {}
        }
    }
}
