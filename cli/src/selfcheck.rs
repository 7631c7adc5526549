//! `stp selfcheck`: publish a sample of every message type and receive it back, over each
//! provider, checking that what arrives decodes to exactly what was sent.

use std::collections::HashMap;
use std::time::{Duration, Instant};

use lcm_rs::sample::SampleGen;
use lcm_rs::{DecodeLimits, Lcm};

#[derive(Debug, clap::Args)]
pub struct SelfcheckArgs {
    /// Provider URLs to check (repeatable).
    #[arg(long = "url", default_values_t = [String::from("memq://"), String::from(crate::DEFAULT_URL)])]
    pub urls: Vec<String>,
    /// Seed of the sample contents.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Samples per type.
    #[arg(long, default_value_t = 3)]
    pub rounds: u32,
}

/// One line of the report.
struct Row {
    url: String,
    type_name: &'static str,
    sent: u32,
    intact: u32,
    bytes: usize,
}

pub fn run(args: &SelfcheckArgs) -> anyhow::Result<()> {
    let mut rows = Vec::new();
    for url in &args.urls {
        rows.extend(check_url(url, args.seed, args.rounds)?);
    }
    println!(
        "{:<36} {:<26} {:>5} {:>7} {:>8}",
        "provider", "type", "sent", "intact", "bytes"
    );
    for r in &rows {
        println!(
            "{:<36} {:<26} {:>5} {:>7} {:>8}",
            r.url, r.type_name, r.sent, r.intact, r.bytes
        );
    }
    let bad: Vec<&Row> = rows.iter().filter(|r| r.intact != r.sent).collect();
    if bad.is_empty() {
        println!(
            "selfcheck: all {} message types published and received intact over {}",
            msgs::ALL_TYPES.len(),
            args.urls.join(" and ")
        );
        Ok(())
    } else {
        anyhow::bail!(
            "selfcheck: {} of {} checks failed (first: {} over {})",
            bad.len(),
            rows.len(),
            bad[0].type_name,
            bad[0].url
        )
    }
}

/// The pause between two messages published over a network URL.
const PUBLISH_GAP: std::time::Duration = std::time::Duration::from_millis(1);

fn channel_for(type_name: &str) -> String {
    format!("SELFCHECK_{}", type_name.replace('.', "_").to_uppercase())
}

fn check_url(url: &str, seed: u64, rounds: u32) -> anyhow::Result<Vec<Row>> {
    let lcm = Lcm::new(url)?;
    let sub = lcm.subscribe("SELFCHECK_.*")?;
    sub.set_queue_capacity(0);
    let _dispatcher = lcm.spawn_dispatcher()?;
    let mut g = SampleGen::new(seed, 3);
    // What each channel should carry, in order.
    let mut expected: HashMap<String, Vec<String>> = HashMap::new();
    let mut rows = Vec::new();
    for info in msgs::ALL_TYPES {
        let channel = channel_for(info.name);
        let mut bytes_total = 0;
        for _ in 0..rounds {
            let (bytes, value) = (info.sample)(&mut g);
            bytes_total += bytes.len();
            expected
                .entry(channel.clone())
                .or_default()
                .push(value.canonical_dump());
            lcm.publish(&channel, &bytes)?;
            // A check, not a flood: a listener slower than this one (Python printing every
            // message) lost one of 32 messages sent back to back.
            if !url.starts_with("memq") {
                std::thread::sleep(PUBLISH_GAP);
            }
        }
        rows.push(Row {
            url: url.to_string(),
            type_name: info.name,
            sent: rounds,
            intact: 0,
            bytes: bytes_total,
        });
    }
    let total = rows.len() * rounds as usize;
    let mut next: HashMap<String, usize> = HashMap::new();
    let deadline = Instant::now() + Duration::from_secs(5);
    let mut received = 0;
    while received < total && Instant::now() < deadline {
        let Some(msg) = sub.recv_timeout(Duration::from_millis(50)) else {
            continue;
        };
        received += 1;
        let Some(info) = msgs::type_of(&msg.data) else {
            continue;
        };
        let Ok(value) = (info.decode_value)(&msg.data, DecodeLimits::default()) else {
            continue;
        };
        let index = next.entry(msg.channel.clone()).or_default();
        let wanted = expected.get(&msg.channel).and_then(|v| v.get(*index));
        *index += 1;
        if wanted == Some(&value.canonical_dump()) && msg.channel == channel_for(info.name) {
            if let Some(row) = rows.iter_mut().find(|r| r.type_name == info.name) {
                row.intact += 1;
            }
        }
    }
    Ok(rows)
}
