//! Random and mutated packets through a live typed subscription: the process keeps running,
//! the rejects are counted, and the good messages among them still arrive.

use std::time::Duration;

use lcm_rs::sample::SampleGen;
use lcm_rs::{Lcm, Message};
use msgs::stp;

#[test]
fn garbage_on_a_typed_subscription_is_counted() {
    let lcm = Lcm::new("memq://").unwrap();
    let sub = lcm.subscribe_message::<stp::VisionFrame>("VISION").unwrap();
    sub.set_queue_capacity(0);
    let _dispatcher = lcm.spawn_dispatcher().unwrap();

    let info = msgs::type_named("stp.vision_frame").unwrap();
    let mut g = SampleGen::new(2026, 6);
    let mut good = 0u64;
    let mut sent = 0u64;
    for i in 0..4000u64 {
        let (mut bytes, _) = (info.sample)(&mut g);
        match i % 4 {
            0 => good += 1, // untouched
            1 => {
                let cut = (g.next_u64() as usize) % bytes.len();
                bytes.truncate(cut);
            }
            2 => bytes = (0..(g.next_u64() % 300) as usize).map(|_| g.u8()).collect(),
            _ => {
                // Corrupt a length or a boolean somewhere past the fingerprint.
                for _ in 0..4 {
                    let at = 8 + (g.next_u64() as usize) % (bytes.len() - 8);
                    bytes[at] = 0xff;
                }
            }
        }
        lcm.publish("VISION", &bytes).unwrap();
        sent += 1;
    }
    let mut delivered = 0u64;
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    while sub.stats().received < sent && std::time::Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    while sub.try_recv().is_some() {
        delivered += 1;
    }
    let stats = sub.stats();
    assert_eq!(stats.received, sent);
    assert_eq!(stats.panicked, 0);
    assert_eq!(stats.dropped, 0);
    assert_eq!(stats.rejected + delivered, sent);
    assert!(
        delivered >= good,
        "all {good} intact frames arrive ({delivered} did)"
    );
    assert!(stats.rejected >= 2000, "{stats:?}");

    // And the subscription still works afterwards.
    let frame = stp::VisionFrame {
        frame_number: 42,
        ..Default::default()
    };
    lcm.publish("VISION", &frame.encode().unwrap()).unwrap();
    let got = sub
        .recv_timeout(Duration::from_secs(5))
        .expect("a frame after the garbage");
    assert_eq!(got.message.frame_number, 42);
}
