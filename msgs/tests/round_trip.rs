//! Round-trip property tests for every type: decode(encode(m)) == m, field for field.

use lcm_rs::sample::{RandomSample, SampleGen};
use lcm_rs::{DecodeLimits, Message};
use msgs::stp;
use proptest::prelude::*;

fn round_trips<M: Message + RandomSample + std::fmt::Debug>(seed: u64, max_len: usize) {
    let m = M::random_sample(&mut SampleGen::new(seed, max_len));
    let bytes = m.encode().expect("samples are consistent");
    let back = M::decode(&bytes).expect("decodes");
    // Compare through the exact dump: NaN != NaN would defeat PartialEq.
    assert_eq!(
        back.to_value().canonical_dump(),
        m.to_value().canonical_dump()
    );
    assert_eq!(back.encode().unwrap(), bytes);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn every_type_round_trips(seed in any::<u64>(), max_len in 0usize..6) {
        round_trips::<stp::Pose2d>(seed, max_len);
        round_trips::<stp::Twist2d>(seed, max_len);
        round_trips::<stp::VisionRobot>(seed, max_len);
        round_trips::<stp::VisionFrame>(seed, max_len);
        round_trips::<stp::RobotCommand>(seed, max_len);
        round_trips::<stp::TeamCommands>(seed, max_len);
        round_trips::<stp::RefereeState>(seed, max_len);
        round_trips::<stp::RobotTeleport>(seed, max_len);
        round_trips::<stp::SimControl>(seed, max_len);
        round_trips::<stp::LearningSamples>(seed, max_len);
        round_trips::<stp::PolicyAnnouncement>(seed, max_len);
        round_trips::<stp::SkillRequest>(seed, max_len);
        round_trips::<stp::RobotTelemetry>(seed, max_len);
        round_trips::<stp::Telemetry>(seed, max_len);
    }

    #[test]
    fn finite_messages_are_equal_after_round_trip(
        frame in any::<i64>(),
        xs in proptest::collection::vec((-10.0f64..10.0, -10.0f64..10.0, -3.2f64..3.2), 0..16),
    ) {
        let robots: Vec<stp::VisionRobot> = xs.iter().enumerate().map(|(i, &(x, y, theta))| stp::VisionRobot {
            team: (i % 2) as i8,
            id: i as i32,
            visible: i % 3 != 0,
            pose: stp::Pose2d { x, y, theta },
            velocity: stp::Twist2d { vx: y, vy: x, omega: theta },
        }).collect();
        let m = stp::VisionFrame {
            frame_number: frame,
            num_robots: robots.len() as i32,
            robots,
            ..Default::default()
        };
        prop_assert_eq!(stp::VisionFrame::decode(&m.encode().unwrap()).unwrap(), m);
    }
}

#[test]
fn every_listed_type_round_trips_dynamically() {
    assert_eq!(msgs::ALL_TYPES.len(), 19);
    for info in msgs::ALL_TYPES {
        for seed in 0..50 {
            let (bytes, value) = (info.sample)(&mut SampleGen::new(seed, 4));
            let back = (info.decode_value)(&bytes, DecodeLimits::default()).unwrap();
            assert_eq!(
                back.canonical_dump(),
                value.canonical_dump(),
                "{}",
                info.name
            );
            assert_eq!(msgs::type_of(&bytes).map(|t| t.name), Some(info.name));
        }
    }
}

#[test]
fn inconsistent_size_member_is_an_encode_error() {
    let m = stp::TeamCommands {
        num_commands: 2,
        commands: vec![stp::RobotCommand::default()],
        ..Default::default()
    };
    let err = m.encode().unwrap_err();
    assert!(err.to_string().contains("num_commands"), "{err}");
}

#[test]
fn constants_are_generated() {
    assert_eq!(stp::VisionFrame::TEAM_BLUE, 1);
    assert_eq!(stp::RefereeState::BALL_PLACEMENT_BLUE, 13);
    assert_eq!(stp::SimControl::MODE_REALTIME, 2);
}
