//! Decoding never allocates more than the bytes present justify: a size member may claim any
//! length, but an array is only built when the rest of the message can back it. Measured with
//! a counting allocator (per thread, so the tests of this binary can run in parallel).

#[path = "../../lcm-rs/tests/support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::{peak_during, Counting};
use lcm_rs::sample::SampleGen;
use lcm_rs::{DecodeErrorKind, DecodeLimits, Message};
use msgs::stp;
use proptest::prelude::*;

#[global_allocator]
static ALLOC: Counting = Counting;

const MB: usize = 1 << 20;

/// What any decode may allocate for `len` bytes of input: a multiple of the input, plus twice
/// the fixed allowance for elements that take no bytes on the wire (the decoded rows, then
/// their dynamic values).
fn bound(len: usize) -> usize {
    64 * len + 2 * DecodeLimits::default().max_unbacked_bytes
}

/// The message of issue 19: 45 bytes claiming 2^24 samples of dimension 0.
fn samples_bomb(state_dim: i32, action_dim: i32, num_samples: i32) -> Vec<u8> {
    let mut w = lcm_rs::Encoder::new();
    w.put_u64(stp::LearningSamples::FINGERPRINT);
    w.put_i64(1); // policy_version
    w.put_string("bomb", "source").unwrap();
    w.put_f64(0.01); // dt
    w.put_i32(state_dim);
    w.put_i32(action_dim);
    w.put_i32(num_samples);
    w.into_bytes()
}

#[test]
fn samples_bomb_is_refused_within_a_few_mb() {
    let bytes = samples_bomb(0, 0, 1 << 24);
    assert_eq!(bytes.len(), 45);
    let (result, peak) = peak_during(|| stp::LearningSamples::decode(&bytes));
    eprintln!("decode of the 45-byte SAMPLES bomb: peak {peak} bytes, {result:?}");
    let err = result.unwrap_err();
    assert!(peak < 8 * MB, "peak {peak} bytes");
    assert_eq!(err.field, "states");
    let text = err.to_string();
    assert!(text.contains("16777216"), "{text}");

    // The same through the dynamic decoder `stp log show` uses.
    let info = msgs::type_of(&bytes).unwrap();
    let (result, peak) = peak_during(|| (info.decode_value)(&bytes, DecodeLimits::default()));
    eprintln!("decode_value of the bomb: peak {peak} bytes");
    assert!(result.is_err());
    assert!(peak < 8 * MB, "peak {peak} bytes");
}

#[test]
fn backed_arrays_need_their_bytes() {
    // Rows of `states` are empty, so they pass; `actions` rows of one double each are not there.
    let bytes = samples_bomb(0, 1, 1000);
    let (result, peak) = peak_during(|| stp::LearningSamples::decode(&bytes));
    let err = result.unwrap_err();
    assert_eq!(err.field, "actions");
    assert_eq!(
        err.kind,
        DecodeErrorKind::LengthOverData {
            value: 1000,
            min_element_size: 8,
            available: 0
        }
    );
    assert!(err
        .to_string()
        .contains("array length 1000 needs at least 8000 bytes"));
    assert!(peak < MB, "peak {peak} bytes");

    // A vision frame claiming i32::MAX robots with no limit on the length: refused by the
    // bytes present, before any allocation.
    let mut frame = stp::VisionFrame::default().encode().unwrap();
    let at = frame.len() - 4;
    frame[at..].copy_from_slice(&i32::MAX.to_be_bytes());
    let limits = DecodeLimits {
        max_array_len: usize::MAX,
        ..Default::default()
    };
    let (result, peak) = peak_during(|| stp::VisionFrame::decode_with_limits(&frame, limits));
    let err = result.unwrap_err();
    assert_eq!(err.field, "robots");
    assert!(matches!(
        err.kind,
        DecodeErrorKind::LengthOverData { value, min_element_size: 54, available: 0 } if value == i64::from(i32::MAX)
    ));
    assert!(peak < 1024, "peak {peak} bytes");
}

#[test]
fn honest_empty_rows_still_decode() {
    // Dimension 0 is legal: every sample has an empty state and action, but its reward, id
    // and flag are present, and those bytes pay for the empty rows.
    let n = 100_000;
    let m = stp::LearningSamples {
        num_samples: n as i32,
        states: vec![Vec::new(); n],
        actions: vec![Vec::new(); n],
        mean_actions: vec![Vec::new(); n],
        rewards: vec![0.5; n],
        next_states: vec![Vec::new(); n],
        rollout_id: vec![3; n],
        rollout_start: vec![false; n],
        ..Default::default()
    };
    let bytes = m.encode().unwrap();
    let (back, peak) = peak_during(|| stp::LearningSamples::decode(&bytes));
    assert_eq!(back.unwrap(), m);
    assert!(peak <= bound(bytes.len()), "peak {peak} bytes");
}

/// Interesting values to write over a 4-byte field: small, boundary and huge counts.
const COUNTS: [i32; 18] = [
    0,
    1,
    2,
    7,
    255,
    4096,
    40_000,
    43_690,
    65_535,
    1 << 16,
    1 << 20,
    (1 << 24) - 1,
    1 << 24,
    (1 << 24) + 1,
    i32::MAX,
    -1,
    i32::MIN,
    3,
];

#[derive(Debug, Clone)]
enum Mutation {
    /// Overwrite one byte.
    Byte { at: usize, value: u8 },
    /// Overwrite four bytes with a count, at any offset.
    Count { at: usize, count: usize },
    /// Overwrite, with a count, one of the 4-byte places that hold a small non-negative
    /// integer: where the size members of a sample message are.
    SizeMember { which: usize, count: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(at, value)| Mutation::Byte { at, value }),
        (any::<usize>(), 0..COUNTS.len()).prop_map(|(at, count)| Mutation::Count { at, count }),
        (any::<usize>(), 0..COUNTS.len())
            .prop_map(|(which, count)| Mutation::SizeMember { which, count }),
    ]
}

fn apply(bytes: &mut [u8], m: &Mutation) {
    let len = bytes.len();
    match *m {
        Mutation::Byte { at, value } if len > 0 => bytes[at % len] = value,
        Mutation::Count { at, count } if len >= 4 => {
            let at = at % (len - 3);
            bytes[at..at + 4].copy_from_slice(&COUNTS[count].to_be_bytes());
        }
        Mutation::SizeMember { which, count } if len >= 12 => {
            let places: Vec<usize> = (8..len - 3)
                .filter(|&i| {
                    let v =
                        i32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
                    (0..=16).contains(&v)
                })
                .collect();
            if !places.is_empty() {
                let at = places[which % places.len()];
                bytes[at..at + 4].copy_from_slice(&COUNTS[count].to_be_bytes());
            }
        }
        _ => {}
    }
}

fn check_bounded(info: &lcm_rs::TypeInfo, bytes: &[u8]) -> Result<(), TestCaseError> {
    let limits = DecodeLimits::default();
    let (decoded, peak) = peak_during(|| (info.decode_value)(bytes, limits));
    prop_assert!(
        peak <= bound(bytes.len()),
        "{}: decode_value of {} bytes peaked at {peak} bytes ({:?})",
        info.name,
        bytes.len(),
        decoded.as_ref().err()
    );
    let (again, peak) = peak_during(|| (info.reencode)(bytes, limits));
    prop_assert!(
        peak <= bound(bytes.len()),
        "{}: reencode of {} bytes peaked at {peak} bytes",
        info.name,
        bytes.len()
    );
    prop_assert_eq!(decoded.is_ok(), again.is_ok());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// A valid sample of any type, damaged: bytes overwritten, counts written over its size
    /// members or anywhere, then perhaps cut short.
    #[test]
    fn damaged_messages_allocate_in_proportion(
        type_index in 0..msgs::ALL_TYPES.len(),
        seed in any::<u64>(),
        max_len in 0usize..6,
        mutations in proptest::collection::vec(mutation(), 0..4),
        cut in proptest::option::of(any::<usize>()),
    ) {
        let info = &msgs::ALL_TYPES[type_index];
        let (mut bytes, _) = (info.sample)(&mut SampleGen::new(seed, max_len));
        for m in &mutations {
            apply(&mut bytes, m);
        }
        if let Some(cut) = cut {
            bytes.truncate(cut % (bytes.len() + 1));
        }
        check_bounded(info, &bytes)?;
    }

    /// Random bodies behind a correct fingerprint.
    #[test]
    fn random_bodies_allocate_in_proportion(
        type_index in 0..msgs::ALL_TYPES.len(),
        body in proptest::collection::vec(any::<u8>(), 0..256),
        mutations in proptest::collection::vec(mutation(), 0..3),
    ) {
        let info = &msgs::ALL_TYPES[type_index];
        let mut bytes = info.fingerprint.to_be_bytes().to_vec();
        bytes.extend_from_slice(&body);
        for m in &mutations {
            apply(&mut bytes, m);
        }
        check_bounded(info, &bytes)?;
    }
}
