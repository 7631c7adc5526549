//! The league's log format: bytes written by hand from the format's definition read back,
//! the writer's files (plain and gzip) read back, broken files refused with the record and
//! byte named, and a replay that keeps the recorded pace and hands out a moment's records
//! together.

use std::io::Write;
use std::time::{Duration, Instant};

use ssl_bridge::log_file::{LogReader, LogWriter, MessageType};
use ssl_bridge::refusals::Refusals;
use ssl_bridge::replay::Replay;

/// A record as the format defines it: big-endian int64 time, int32 type, int32 size, bytes.
fn record_bytes(time_ns: i64, kind: i32, payload: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::new();
    bytes.extend_from_slice(&time_ns.to_be_bytes());
    bytes.extend_from_slice(&kind.to_be_bytes());
    bytes.extend_from_slice(&(payload.len() as i32).to_be_bytes());
    bytes.extend_from_slice(payload);
    bytes
}

fn write_file(dir: &tempfile::TempDir, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).expect("written");
    path
}

#[test]
fn a_file_written_by_hand_reads_back_record_for_record() {
    let dir = tempfile::tempdir().expect("a folder");
    let mut bytes = b"SSL_LOG_FILE".to_vec();
    bytes.extend_from_slice(&[0, 0, 0, 1]);
    // Time 0x0102030405060708 ns, type 3 (referee), two bytes.
    bytes.extend_from_slice(&[1, 2, 3, 4, 5, 6, 7, 8, 0, 0, 0, 3, 0, 0, 0, 2, 0xaa, 0xbb]);
    bytes.extend_from_slice(&record_bytes(5, 4, &[1, 2, 3]));
    bytes.extend_from_slice(&record_bytes(6, 9, &[]));
    let path = write_file(&dir, "hand.log", &bytes);
    let records: Vec<_> = LogReader::open(&path)
        .expect("a log")
        .collect::<Result<_, _>>()
        .expect("every record");
    assert_eq!(records.len(), 3);
    assert_eq!(records[0].receive_time_ns, 0x0102_0304_0506_0708);
    assert_eq!(records[0].message_type, MessageType::Referee2013);
    assert_eq!(records[0].payload, [0xaa, 0xbb]);
    assert_eq!(records[1].message_type, MessageType::Vision2014);
    assert_eq!(records[2].message_type, MessageType::Other(9));
}

#[test]
fn the_writers_files_read_back_plain_and_gzip() {
    let dir = tempfile::tempdir().expect("a folder");
    for name in ["out.log", "out.log.gz"] {
        let path = dir.path().join(name);
        let mut writer = LogWriter::create(&path).expect("created");
        for k in 0..100 {
            writer
                .write(k * 1_000, MessageType::Vision2014, &[k as u8; 40])
                .expect("written");
        }
        writer
            .write(200_000, MessageType::Referee2013, b"referee")
            .expect("written");
        writer.finish().expect("finished");
        assert!(writer.write(1, MessageType::Blank, &[]).is_err());
        let bytes = std::fs::read(&path).expect("read");
        assert_eq!(bytes.starts_with(&[0x1f, 0x8b]), name.ends_with(".gz"));
        let records: Vec<_> = LogReader::open(&path)
            .expect("a log")
            .collect::<Result<_, _>>()
            .expect("every record");
        assert_eq!(records.len(), 101, "{name}");
        assert_eq!(records[99].payload, [99u8; 40]);
        assert_eq!(records[100].message_type, MessageType::Referee2013);
    }
}

#[test]
fn broken_files_are_refused_naming_the_record_and_byte() {
    let dir = tempfile::tempdir().expect("a folder");
    let not_a_log = write_file(&dir, "not.log", b"LCM something else entirely");
    let e = LogReader::open(&not_a_log).err().expect("refused");
    assert!(e.contains("not.log") && e.contains("not an SSL log"), "{e}");

    let mut v2 = b"SSL_LOG_FILE".to_vec();
    v2.extend_from_slice(&2i32.to_be_bytes());
    let e = LogReader::open(&write_file(&dir, "v2.log", &v2))
        .err()
        .expect("refused");
    assert!(e.contains("version 2"), "{e}");

    let mut truncated = b"SSL_LOG_FILE".to_vec();
    truncated.extend_from_slice(&1i32.to_be_bytes());
    truncated.extend_from_slice(&record_bytes(1, 4, &[7; 10]));
    let mut second = record_bytes(2, 4, &[7; 10]);
    second.truncate(20);
    truncated.extend_from_slice(&second);
    let results: Vec<_> = LogReader::open(&write_file(&dir, "cut.log", &truncated))
        .expect("the header is fine")
        .collect();
    assert_eq!(results.len(), 2);
    assert!(results[0].is_ok());
    let e = results[1].as_ref().expect_err("the cut record");
    assert!(
        e.contains("cut.log") && e.contains("record 2") && e.contains("byte 42"),
        "{e}"
    );

    for size in [-1i32, i32::MAX] {
        let mut huge = b"SSL_LOG_FILE".to_vec();
        huge.extend_from_slice(&1i32.to_be_bytes());
        huge.extend_from_slice(&1i64.to_be_bytes());
        huge.extend_from_slice(&4i32.to_be_bytes());
        huge.extend_from_slice(&size.to_be_bytes());
        let results: Vec<_> = LogReader::open(&write_file(&dir, "huge.log", &huge))
            .expect("the header is fine")
            .collect();
        let e = results[0].as_ref().expect_err("refused");
        assert!(e.contains(&format!("size {size}")), "{e}");
    }

    // A gzip file cut short: an error, not a panic.
    let path = dir.path().join("cut.log.gz");
    let mut writer = LogWriter::create(&path).expect("created");
    for k in 0..500 {
        writer
            .write(k, MessageType::Vision2014, &[k as u8; 100])
            .expect("written");
    }
    writer.finish().expect("finished");
    let bytes = std::fs::read(&path).expect("read");
    let mut file = std::fs::File::create(&path).expect("rewritten");
    file.write_all(&bytes[..bytes.len() / 2]).expect("half");
    drop(file);
    let results: Vec<_> = LogReader::open(&path)
        .expect("the header is fine")
        .collect();
    assert!(results.last().is_some_and(|r| r.is_err()));
}

#[test]
fn a_replay_keeps_the_pace_and_hands_out_a_moments_records_together() {
    let dir = tempfile::tempdir().expect("a folder");
    let path = dir.path().join("paced.log");
    let mut writer = LogWriter::create(&path).expect("created");
    let ms = 1_000_000;
    // Four cameras of one capture within half a millisecond, a referee message, then the next
    // capture 100 ms later, a tracker packet the bridge does not read.
    for k in 0..4 {
        writer
            .write(
                1_000 * ms + k * 100_000,
                MessageType::Vision2014,
                &[k as u8],
            )
            .expect("written");
    }
    writer
        .write(1_000 * ms + 500_000, MessageType::Referee2013, b"r")
        .expect("written");
    writer
        .write(1_100 * ms, MessageType::Vision2014, &[9])
        .expect("written");
    writer
        .write(1_100 * ms, MessageType::Tracker2020, &[8])
        .expect("written");
    writer.finish().expect("finished");
    drop(writer);
    assert!(Replay::open(&path, 0.0).is_err());
    // Twice the recorded pace: the second capture is due 50 ms after the first.
    let mut replay = Replay::open(&path, 2.0).expect("a replay");
    let mut refusals = Refusals::default();
    let start = Instant::now();
    let first = replay.due(start, &mut refusals);
    assert_eq!(first.vision, [[0u8], [1], [2], [3]]);
    assert_eq!(first.referee, [b"r".to_vec()]);
    let early = replay.due(start + Duration::from_millis(49), &mut refusals);
    assert!(early.vision.is_empty() && early.referee.is_empty());
    let wait = replay
        .until_next(start + Duration::from_millis(49), &mut refusals)
        .expect("one more");
    assert!(wait <= Duration::from_millis(1), "{wait:?}");
    assert!(!replay.finished());
    let second = replay.due(start + Duration::from_millis(50), &mut refusals);
    assert_eq!(second.vision, [[9u8]]);
    assert_eq!(
        refusals.get("replay: a record of a type the bridge does not read"),
        1
    );
    assert!(replay.finished());
}
