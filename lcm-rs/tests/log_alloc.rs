//! Reading a log never allocates by the lengths its events claim, only by the bytes it holds:
//! a payload length is checked against LCM's message ceiling and read in pieces.

mod support {
    pub mod counting_alloc;
}

use lcm_rs::log_file::{LogError, LogReader};
use support::counting_alloc::{peak_during, Counting};

#[global_allocator]
static ALLOC: Counting = Counting;

const MB: usize = 1 << 20;

/// One event header as lcm-logger writes it, with the lengths it claims, then `body`.
fn event(channel: &str, claimed_len: i32, body: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(&0xEDA1_DA01u32.to_be_bytes());
    out.extend_from_slice(&0i64.to_be_bytes());
    out.extend_from_slice(&1_000i64.to_be_bytes());
    out.extend_from_slice(&(channel.len() as i32).to_be_bytes());
    out.extend_from_slice(&claimed_len.to_be_bytes());
    out.extend_from_slice(channel.as_bytes());
    out.extend_from_slice(body);
    out
}

#[test]
fn a_lying_payload_length_costs_at_most_a_megabyte() {
    // 2^28 bytes claimed (LCM's ceiling, so the length itself is accepted), 100 present.
    let log = event("SAMPLES", 1 << 28, &[7; 100]);
    let (results, peak) = peak_during(|| LogReader::new(&log[..]).collect::<Vec<_>>());
    eprintln!("log event claiming 2^28 bytes, 100 present: peak {peak} bytes");
    assert!(
        matches!(results[..], [Err(LogError::Truncated { .. })]),
        "{results:?}"
    );
    assert!(peak <= MB + 64 * 1024, "peak {peak} bytes");

    // Beyond the ceiling, or negative: refused from the header alone.
    for claimed in [(1 << 28) + 1, i32::MAX, -1] {
        let log = event("SAMPLES", claimed, &[]);
        let (results, peak) = peak_during(|| LogReader::new(&log[..]).collect::<Vec<_>>());
        assert!(
            matches!(
                results[..],
                [Err(LogError::BadLength {
                    what: "payload",
                    ..
                })]
            ),
            "{claimed}: {results:?}"
        );
        assert!(peak < 64 * 1024, "peak {peak} bytes");
    }
    let log = event(&"C".repeat(300), 0, &[]);
    let results: Vec<_> = LogReader::new(&log[..]).collect();
    assert!(matches!(
        results[..],
        [Err(LogError::BadLength {
            what: "channel",
            ..
        })]
    ));
}

#[test]
fn an_honest_large_event_costs_what_it_holds() {
    let payload = vec![3u8; 3 * MB];
    let log = event("BIG", payload.len() as i32, &payload);
    let (results, peak) = peak_during(|| LogReader::new(&log[..]).collect::<Vec<_>>());
    eprintln!("log event of 3 MB: peak {peak} bytes");
    match &results[..] {
        [Ok(e)] => assert_eq!(e.data, payload),
        other => panic!("{other:?}"),
    }
    assert!(peak <= 3 * payload.len() + MB, "peak {peak} bytes");
}
