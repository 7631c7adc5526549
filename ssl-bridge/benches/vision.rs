//! One camera packet in to one `VISION` frame out, as the bridge does it per datagram: decode,
//! read into metres, merge, the view, the LCM encoding. Four cameras on Division B, twelve
//! robots and the ball, each camera sending what it sees.

use criterion::{criterion_group, criterion_main, Criterion};
use lcm_rs::Message as _;
use msgs::stp::{Pose2d, VisionFrame, VisionRobot};
use prost::Message;
use ssl_bridge::camera_merge::CameraMerge;
use ssl_bridge::refusals::Refusals;
use ssl_bridge::serve::cameras::{detection_frames, Camera};
use ssl_bridge::vision_in::read_frame;
use ssl_bridge::vision_out::vision_frame;
use ssl_proto::vision::SslWrapperPacket;
use vocab::FieldConfig;

fn packets(field: &FieldConfig, k: usize) -> Vec<Vec<u8>> {
    let robots = (0..12)
        .map(|i| VisionRobot {
            team: (i % 2) as i8,
            id: i / 2,
            visible: true,
            pose: Pose2d {
                x: -4.0 + 0.7 * i as f64 + 0.001 * k as f64,
                y: -2.5 + 0.4 * i as f64,
                theta: 0.1 * i as f64,
            },
            velocity: Default::default(),
        })
        .collect::<Vec<_>>();
    let frame = VisionFrame {
        capture_time_us: 1_700_000_000_000_000 + 10_000 * k as i64,
        sim_time: k as f64 * 0.01,
        send_time: k as f64 * 0.01,
        ball_visible: true,
        ball_position: [0.3, 0.2, 0.0215],
        num_robots: robots.len() as i32,
        robots,
        ..Default::default()
    };
    detection_frames(&frame, &Camera::for_field(field), k as u32)
        .into_iter()
        .map(|d| {
            SslWrapperPacket {
                detection: Some(d),
                ..Default::default()
            }
            .encode_to_vec()
        })
        .collect()
}

/// One moment's packets in, its frame out, as the bridge does it: the elapsed time.
fn one_moment(
    packets: &[Vec<u8>],
    field: &FieldConfig,
    merge: &mut CameraMerge,
    refusals: &mut Refusals,
    number: &mut i64,
) -> std::time::Duration {
    let start = std::time::Instant::now();
    for data in packets {
        let packet = SslWrapperPacket::decode(data.as_slice()).expect("a packet");
        let detection = packet.detection.expect("a detection");
        let frame = read_frame(&detection, field, refusals).expect("a frame");
        merge.insert(frame);
    }
    for view in merge.take_views() {
        *number += 1;
        let frame = vision_frame(&view, *number, 0.0);
        std::hint::black_box(frame.encode().expect("encodes"));
    }
    start.elapsed()
}

/// The percentiles criterion does not print, over 20,000 moments of advancing time.
fn percentiles(field: &FieldConfig) {
    let moments: Vec<Vec<Vec<u8>>> = (0..20_000).map(|k| packets(field, k)).collect();
    let mut merge = CameraMerge::default();
    let mut refusals = Refusals::default();
    let mut number = 0;
    let mut times: Vec<f64> = moments
        .iter()
        .map(|m| one_moment(m, field, &mut merge, &mut refusals, &mut number).as_secs_f64() * 1e6)
        .collect();
    times.sort_by(f64::total_cmp);
    let at = |q: f64| times[((times.len() - 1) as f64 * q) as usize];
    eprintln!(
        "four camera packets to one frame, {} moments: median {:.1} us, 99th percentile {:.1} us, max {:.1} us",
        times.len(),
        at(0.5),
        at(0.99),
        at(1.0)
    );
}

/// From the four packets of a capture on the bridge's socket (loopback multicast) to its
/// `VISION` frame published: one turn of the real bridge, settling wait included.
fn turn_percentiles(field: &FieldConfig) {
    use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
    let port = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0))
        .and_then(|s| s.local_addr())
        .map(|a| a.port())
        .expect("a port");
    let group = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), port);
    let lcm = lcm_rs::Lcm::new("memq://").expect("memq");
    let frames = lcm
        .subscribe_message::<VisionFrame>(msgs::channels::VISION)
        .expect("VISION");
    frames.keep_newest(4);
    let mut bridge = ssl_bridge::bridge::Bridge::new(
        ssl_bridge::bridge::BridgeConfig {
            team: vocab::TeamColor::Yellow,
            source: ssl_bridge::bridge::PacketSource::Multicast,
            vision: group,
            referee: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 1), port.wrapping_add(1)),
            interface: Ipv4Addr::LOCALHOST,
            commands: ssl_bridge::bridge::CommandSink::Off,
            field: field.clone(),
            robot: vocab::robot::builtin().clone(),
        },
        lcm.clone(),
    )
    .expect("the bridge joins on loopback");
    let out = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).expect("a socket");
    out.set_multicast_loop_v4(true).expect("loop");
    let mut times = Vec::new();
    for k in 0..2_000 {
        for data in packets(field, k) {
            out.send_to(&data, group).expect("sent");
        }
        let start = std::time::Instant::now();
        loop {
            bridge.turn(std::time::Duration::ZERO).expect("a turn");
            if frames.try_recv().is_some() {
                break;
            }
        }
        times.push(start.elapsed().as_secs_f64() * 1e6);
        // Cameras at 100 Hz.
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    times.sort_by(f64::total_cmp);
    let at = |q: f64| times[((times.len() - 1) as f64 * q) as usize];
    eprintln!(
        "four packets on the socket to VISION published, {} captures: median {:.0} us, 99th percentile {:.0} us, max {:.0} us",
        times.len(),
        at(0.5),
        at(0.99),
        at(1.0)
    );
}

fn bench(c: &mut Criterion) {
    let field = FieldConfig::division_b();
    percentiles(&field);
    turn_percentiles(&field);
    let moments: Vec<Vec<Vec<u8>>> = (0..1000).map(|k| packets(&field, k)).collect();
    let mut merge = CameraMerge::default();
    let mut refusals = Refusals::default();
    let mut k = 0usize;
    let mut number = 0i64;
    c.bench_function("vision_four_camera_packets_to_one_frame", |b| {
        b.iter(|| {
            let moment = &moments[k % moments.len()];
            k += 1;
            one_moment(moment, &field, &mut merge, &mut refusals, &mut number)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
