//! The real LCM transports, memq:// in-process and udpm:// over loopback multicast (ttl=0,
//! a unique port per test so parallel tests never hear each other).

use std::sync::atomic::{AtomicU16, Ordering};
use std::time::{Duration, Instant};

use lcm_rs::{HandleOutcome, Lcm, LcmError};

fn udpm_url() -> String {
    static NEXT: AtomicU16 = AtomicU16::new(0);
    let port =
        20000 + (std::process::id() % 2000) as u16 * 16 + NEXT.fetch_add(1, Ordering::Relaxed);
    format!("udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=4194304")
}

fn payload(i: u32, len: usize) -> Vec<u8> {
    let mut p = i.to_be_bytes().to_vec();
    p.extend((0..len - 4).map(|k| (k as u32).wrapping_mul(31).wrapping_add(i) as u8));
    p
}

/// Publishes `count` messages of `len` bytes and checks they all arrive, in order, intact.
/// `burst`: UDP has no flow control, so over udpm the publisher sends bursts of this many
/// messages 1 ms apart (about 100,000 messages per second in bursts of 100) instead of
/// overrunning the receive buffers.
fn many_in_order(url: &str, count: u32, len: usize, burst: Option<u32>) {
    let lcm = Lcm::new(url).unwrap();
    let sub = lcm.subscribe("BULK").unwrap();
    sub.set_queue_capacity(count as usize + 10);
    let _dispatcher = lcm.spawn_dispatcher().unwrap();
    for i in 0..count {
        lcm.publish("BULK", &payload(i, len)).unwrap();
        if burst.is_some_and(|b| i % b == b - 1) {
            std::thread::sleep(Duration::from_millis(1));
        }
    }
    let deadline = Instant::now() + Duration::from_secs(30);
    for i in 0..count {
        let left = deadline.saturating_duration_since(Instant::now());
        let msg = sub
            .recv_timeout(left)
            .unwrap_or_else(|| panic!("message {i} of {count} never arrived: {:?}", sub.stats()));
        assert_eq!(msg.channel, "BULK");
        assert_eq!(msg.data, payload(i, len), "message {i}");
    }
    assert_eq!(sub.stats().dropped, 0);
}

#[test]
fn memq_10000_messages_in_order() {
    many_in_order("memq://", 10_000, 1024, None);
}

#[test]
fn udpm_10000_messages_in_order() {
    many_in_order(&udpm_url(), 10_000, 1024, Some(100));
}

fn large_message_intact(url: &str) {
    let lcm = Lcm::new(url).unwrap();
    let sub = lcm.subscribe("BIG").unwrap();
    let _dispatcher = lcm.spawn_dispatcher().unwrap();
    let big = payload(7, 100 * 1024);
    lcm.publish("BIG", &big).unwrap();
    let msg = sub
        .recv_timeout(Duration::from_secs(10))
        .expect("100 KB message");
    assert_eq!(msg.data.len(), big.len());
    assert_eq!(msg.data, big);
}

#[test]
fn memq_100kb_message() {
    large_message_intact("memq://");
}

#[test]
fn udpm_100kb_fragmented_message() {
    large_message_intact(&udpm_url());
}

#[test]
fn default_capacity_bounds_the_queue() {
    let lcm = Lcm::new("memq://").unwrap();
    let sub = lcm.subscribe("X").unwrap();
    for i in 0..100u32 {
        lcm.publish("X", &i.to_be_bytes()).unwrap();
    }
    lcm.handle_pending().unwrap();
    let got = sub.drain();
    assert!(got.len() <= lcm_rs::DEFAULT_QUEUE_CAPACITY, "{}", got.len());
    assert_eq!(got[0].data, 0u32.to_be_bytes());
}

#[test]
fn handle_timeout_tells_timeout_from_message() {
    let lcm = Lcm::new("memq://").unwrap();
    let _sub = lcm.subscribe("T").unwrap();
    let start = Instant::now();
    assert_eq!(
        lcm.handle_timeout(Duration::from_millis(30)).unwrap(),
        HandleOutcome::TimedOut
    );
    assert!(start.elapsed() >= Duration::from_millis(25));
    lcm.publish("T", b"x").unwrap();
    assert_eq!(
        lcm.handle_timeout(Duration::from_millis(1000)).unwrap(),
        HandleOutcome::Handled
    );
    assert!(lcm.fileno() >= 0);
}

#[test]
fn regex_subscription_and_unsubscribe() {
    let lcm = Lcm::new("memq://").unwrap();
    let commands = lcm.subscribe("COMMANDS_.*").unwrap();
    let vision = lcm.subscribe("VISION").unwrap();
    for ch in [
        "COMMANDS_BLUE",
        "COMMANDS_YELLOW",
        "VISION",
        "VISION2",
        "XCOMMANDS_BLUE",
    ] {
        lcm.publish(ch, ch.as_bytes()).unwrap();
    }
    lcm.handle_pending().unwrap();
    let names: Vec<String> = commands.drain().into_iter().map(|m| m.channel).collect();
    assert_eq!(names, ["COMMANDS_BLUE", "COMMANDS_YELLOW"]);
    assert_eq!(vision.drain().len(), 1);

    vision.unsubscribe();
    lcm.publish("VISION", b"after").unwrap();
    lcm.publish("COMMANDS_BLUE", b"after").unwrap();
    lcm.handle_pending().unwrap();
    assert_eq!(commands.drain().len(), 1);
}

#[test]
fn handler_panic_is_counted_not_fatal() {
    let lcm = Lcm::new("memq://").unwrap();
    let sub = lcm
        .subscribe_map("P", |m| {
            if m.data == b"boom" {
                panic!("handler failure under test");
            }
            if m.data == b"bad" {
                return Err("refused".to_string());
            }
            Ok(m.data.to_vec())
        })
        .unwrap();
    for data in [&b"ok1"[..], b"boom", b"bad", b"ok2"] {
        lcm.publish("P", data).unwrap();
    }
    lcm.handle_pending().unwrap();
    assert_eq!(sub.drain(), vec![b"ok1".to_vec(), b"ok2".to_vec()]);
    let stats = sub.stats();
    assert_eq!((stats.received, stats.panicked, stats.rejected), (4, 1, 1));
}

#[test]
fn publishers_on_many_threads() {
    let lcm = Lcm::new("memq://").unwrap();
    let sub = lcm.subscribe("MT").unwrap();
    sub.set_queue_capacity(0);
    let _dispatcher = lcm.spawn_dispatcher().unwrap();
    let threads: Vec<_> = (0..4u8)
        .map(|t| {
            let lcm = lcm.clone();
            std::thread::spawn(move || {
                for i in 0..250u8 {
                    lcm.publish("MT", &[t, i]).unwrap();
                }
            })
        })
        .collect();
    for t in threads {
        t.join().unwrap();
    }
    let mut got = Vec::new();
    while got.len() < 1000 {
        got.push(
            sub.recv_timeout(Duration::from_secs(10))
                .expect("all arrive")
                .data,
        );
    }
    // Per publisher, order is kept.
    for t in 0..4u8 {
        let seq: Vec<u8> = got.iter().filter(|d| d[0] == t).map(|d| d[1]).collect();
        assert_eq!(seq, (0..250u8).collect::<Vec<_>>());
    }
}

#[test]
fn errors_name_their_subject() {
    let err = Lcm::new("bogus://nowhere").unwrap_err();
    assert!(matches!(err, LcmError::Create { .. }));
    assert!(err.to_string().contains("bogus://nowhere"), "{err}");

    let err = Lcm::new("udpm://300.1.1.1:7667").unwrap_err();
    assert!(err.to_string().contains("multicast route"), "{err}");

    let lcm = Lcm::new("memq://").unwrap();
    let long = "C".repeat(64);
    let err = lcm.publish(&long, b"x").unwrap_err();
    assert!(err.to_string().contains("63"), "{err}");
    assert!(lcm.publish("", b"x").is_err());
}

#[test]
fn file_provider_writes_a_log_that_the_reader_reads() {
    let dir = std::env::temp_dir().join(format!("lcm-rs-log-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("test.lcmlog");
    {
        let lcm = Lcm::new(&format!("file://{}?mode=w", path.display())).unwrap();
        for i in 0..5u32 {
            lcm.publish(&format!("CH{i}"), &payload(i, 64)).unwrap();
        }
    }
    let file = std::fs::File::open(&path).unwrap();
    let events: Vec<_> = lcm_rs::log_file::LogReader::new(std::io::BufReader::new(file))
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(events.len(), 5);
    assert_eq!(events[3].channel, "CH3");
    assert_eq!(events[3].data, payload(3, 64));
    let _ = std::fs::remove_dir_all(&dir);
}

/// LCM lets go of its mutex while a handler runs; a subscription made or dropped by another
/// thread in that window must not corrupt the handler list being dispatched (it crashed LCM
/// 1.3.1 before `handle_lock` covered subscribe and unsubscribe).
#[test]
fn subscriptions_churn_while_another_thread_dispatches() {
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;
    let lcm = Lcm::new("memq://").expect("memq");
    let kept = lcm.subscribe("CHURN").expect("subscribe");
    kept.set_queue_capacity(0);
    let stop = Arc::new(AtomicBool::new(false));
    let dispatcher = {
        let (lcm, stop) = (lcm.clone(), stop.clone());
        std::thread::spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                lcm.handle_timeout(Duration::from_millis(1))
                    .expect("handle");
            }
        })
    };
    let publisher = {
        let (lcm, stop) = (lcm.clone(), stop.clone());
        std::thread::spawn(move || {
            let mut sent = 0u32;
            while !stop.load(Ordering::Relaxed) {
                lcm.publish("CHURN", &sent.to_le_bytes()).expect("publish");
                sent += 1;
                if sent % 64 == 0 {
                    std::thread::yield_now();
                }
            }
            sent
        })
    };
    let churners: Vec<_> = (0..2)
        .map(|_| {
            let lcm = lcm.clone();
            std::thread::spawn(move || {
                for _ in 0..3000 {
                    let sub = lcm.subscribe("CHURN").expect("subscribe");
                    drop(sub);
                }
            })
        })
        .collect();
    for c in churners {
        c.join().expect("churner");
    }
    stop.store(true, Ordering::Relaxed);
    let sent = publisher.join().expect("publisher");
    dispatcher.join().expect("dispatcher");
    assert!(sent > 0);
    assert!(kept.pending() > 0, "the kept subscription received nothing");
}
