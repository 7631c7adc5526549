//! A memq:// publish -> dispatch -> subscription round trip of a 700-byte message (the size of
//! a 12-robot vision frame), on one thread and through a dispatcher thread.

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use lcm_rs::Lcm;

fn bench(c: &mut Criterion) {
    let payload = vec![7u8; 700];

    let lcm = Lcm::new("memq://").unwrap();
    let sub = lcm.subscribe("RT").unwrap();
    c.bench_function("memq_round_trip/same_thread", |b| {
        b.iter(|| {
            lcm.publish("RT", black_box(&payload)).unwrap();
            lcm.handle_timeout(Duration::from_secs(1)).unwrap();
            black_box(sub.try_recv().unwrap())
        })
    });
    drop(sub);

    let lcm = Lcm::new("memq://").unwrap();
    let sub = lcm.subscribe("RT").unwrap();
    let _dispatcher = lcm.spawn_dispatcher().unwrap();
    c.bench_function("memq_round_trip/dispatcher_thread", |b| {
        b.iter(|| {
            lcm.publish("RT", black_box(&payload)).unwrap();
            black_box(sub.recv_timeout(Duration::from_secs(1)).unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
