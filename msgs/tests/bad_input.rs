//! Decoding damaged data returns typed errors that name the field; it never panics and never
//! allocates more than the bytes present justify.

use lcm_rs::sample::SampleGen;
use lcm_rs::{DecodeErrorKind, DecodeLimits, Message};
use msgs::stp;

fn frame_with_robots(n: usize) -> stp::VisionFrame {
    stp::VisionFrame {
        num_robots: n as i32,
        robots: (0..n)
            .map(|i| stp::VisionRobot {
                id: i as i32,
                ..Default::default()
            })
            .collect(),
        ..Default::default()
    }
}

/// Byte offset of `ball_visible` in an encoded vision frame: fingerprint, frame_number,
/// sim_time, send_time, capture_time_us, referee_frame.
const BALL_VISIBLE_AT: usize = 8 + 8 + 8 + 8 + 8 + 8;
/// Byte offset of `num_robots`: then the ball flag and the two ball vectors.
const NUM_ROBOTS_AT: usize = BALL_VISIBLE_AT + 1 + 24 + 24;

#[test]
fn every_truncation_is_an_error() {
    let bytes = frame_with_robots(3).encode().unwrap();
    for len in 0..bytes.len() {
        let err = stp::VisionFrame::decode(&bytes[..len]).unwrap_err();
        // Cut inside the robots, the bytes left cannot hold three: the array is refused whole.
        let expected = if len >= NUM_ROBOTS_AT + 4 {
            matches!(
                err.kind,
                DecodeErrorKind::LengthOverData {
                    value: 3,
                    min_element_size: 54,
                    ..
                }
            ) && err.field == "robots"
        } else {
            matches!(err.kind, DecodeErrorKind::Truncated { .. })
        };
        assert!(expected, "len {len}: {err}");
    }

    // Elements longer than their minimum pass that check, and a cut then names the field
    // where the bytes ran out.
    let robot = |id| stp::RobotTelemetry {
        id,
        role: "keeper".into(),
        ..Default::default()
    };
    let telemetry = stp::Telemetry {
        num_robots: 3,
        robots: vec![robot(0), robot(1), robot(2)],
        ..Default::default()
    };
    let bytes = telemetry.encode().unwrap();
    let err = stp::Telemetry::decode(&bytes[..bytes.len() - 1]).unwrap_err();
    assert!(
        matches!(err.kind, DecodeErrorKind::Truncated { .. }),
        "{err}"
    );
    assert_eq!(err.field, "robots[2].num_path");
}

#[test]
fn wrong_fingerprint() {
    let bytes = stp::Pose2d::default().encode().unwrap();
    let err = stp::Twist2d::decode(&bytes).unwrap_err();
    assert!(matches!(
        err.kind,
        DecodeErrorKind::WrongFingerprint {
            type_name: "stp.twist2d",
            ..
        }
    ));
}

#[test]
fn negative_and_oversized_lengths() {
    let mut bytes = frame_with_robots(0).encode().unwrap();
    bytes[NUM_ROBOTS_AT..NUM_ROBOTS_AT + 4].copy_from_slice(&(-1i32).to_be_bytes());
    let err = stp::VisionFrame::decode(&bytes).unwrap_err();
    assert_eq!(err.kind, DecodeErrorKind::NegativeLength { value: -1 });
    assert_eq!(err.field, "robots");

    bytes[NUM_ROBOTS_AT..NUM_ROBOTS_AT + 4].copy_from_slice(&1000i32.to_be_bytes());
    let limits = DecodeLimits {
        max_array_len: 100,
        ..Default::default()
    };
    let err = stp::VisionFrame::decode_with_limits(&bytes, limits).unwrap_err();
    assert!(matches!(
        err.kind,
        DecodeErrorKind::LengthOverLimit {
            value: 1000,
            limit: 100
        }
    ));

    // Within the limit but far beyond the bytes present: refused before anything is reserved,
    // since the bytes left cannot hold that many robots.
    bytes[NUM_ROBOTS_AT..NUM_ROBOTS_AT + 4].copy_from_slice(&i32::MAX.to_be_bytes());
    let err = stp::VisionFrame::decode_with_limits(
        &bytes,
        DecodeLimits {
            max_array_len: usize::MAX,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(err.kind, DecodeErrorKind::LengthOverData { .. }),
        "{err}"
    );
    assert_eq!(err.field, "robots");
}

#[test]
fn bad_boolean_and_bad_utf8() {
    let mut bytes = frame_with_robots(0).encode().unwrap();
    bytes[BALL_VISIBLE_AT] = 7;
    let err = stp::VisionFrame::decode(&bytes).unwrap_err();
    assert_eq!(err.kind, DecodeErrorKind::BadBoolean { value: 7 });
    assert_eq!(err.field, "ball_visible");

    let ann = stp::PolicyAnnouncement {
        skill: "ab".into(),
        ..Default::default()
    };
    let mut bytes = ann.encode().unwrap();
    let at = 8 + 8 + 4; // fingerprint, version, length prefix of `skill`
    bytes[at] = 0xff;
    let err = stp::PolicyAnnouncement::decode(&bytes).unwrap_err();
    assert_eq!(err.kind, DecodeErrorKind::InvalidUtf8);
    assert_eq!(err.field, "skill");
}

#[test]
fn mutated_packets_never_panic() {
    let mut g = SampleGen::new(99, 4);
    for info in msgs::ALL_TYPES {
        for _ in 0..300 {
            let (mut bytes, _) = (info.sample)(&mut g);
            let flips = 1 + g.array_len();
            for _ in 0..flips {
                if bytes.is_empty() {
                    break;
                }
                let i = (g.next_u64() as usize) % bytes.len();
                bytes[i] = g.u8();
            }
            if g.bool() {
                let keep = (g.next_u64() as usize) % (bytes.len() + 1);
                bytes.truncate(keep);
            }
            // Either outcome is fine; a panic fails the test.
            let _ = (info.decode_value)(&bytes, DecodeLimits::default());
        }
    }
    for _ in 0..2000 {
        let len = (g.next_u64() % 200) as usize;
        let bytes: Vec<u8> = (0..len).map(|_| g.u8()).collect();
        for info in msgs::ALL_TYPES {
            assert!((info.decode_value)(&bytes, DecodeLimits::default()).is_err() || len >= 8);
        }
    }
}
