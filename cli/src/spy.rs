//! `stp spy`: print every message on matching channels as it arrives.

use std::io::Write;
use std::time::{Duration, Instant};

use anyhow::Context;
use lcm_rs::Lcm;

use crate::describe::describe;

#[derive(Debug, clap::Args)]
pub struct SpyArgs {
    /// LCM provider URL.
    #[arg(long, default_value = crate::DEFAULT_URL)]
    pub url: String,
    /// Channels to show: a regular expression matched against the whole channel name.
    #[arg(default_value = ".*")]
    pub channel_regex: String,
    /// One JSON object per message instead of a readable line.
    #[arg(long)]
    pub json: bool,
    /// Stop after this many messages.
    #[arg(long)]
    pub count: Option<u64>,
    /// Stop after this many seconds.
    #[arg(long, value_parser = non_negative_seconds)]
    pub seconds: Option<f64>,
}

pub fn run(args: &SpyArgs) -> anyhow::Result<()> {
    regex::Regex::new(&args.channel_regex)
        .with_context(|| format!("channel pattern `{}`", args.channel_regex))?;
    let lcm = Lcm::new(&args.url)?;
    let sub = lcm.subscribe(&args.channel_regex)?;
    sub.set_queue_capacity(10_000);
    let _dispatcher = lcm.spawn_dispatcher()?;
    eprintln!(
        "spy: listening on {} for `{}`",
        args.url, args.channel_regex
    );
    // A time too far to add to the clock (inf) is no deadline.
    let deadline = args.seconds.and_then(|s| {
        Duration::try_from_secs_f64(s)
            .ok()
            .and_then(|d| Instant::now().checked_add(d))
    });
    let mut shown = 0u64;
    let stdout = std::io::stdout();
    while args.count.is_none_or(|c| shown < c) {
        if deadline.is_some_and(|d| Instant::now() >= d) || crate::interrupt::requested() {
            break;
        }
        let Some(msg) = sub.recv_timeout(Duration::from_millis(100)) else {
            continue;
        };
        let line = describe(&msg.channel, msg.recv_utime, &msg.data, args.json);
        let mut out = stdout.lock();
        if writeln!(out, "{line}").and_then(|_| out.flush()).is_err() {
            // The reader went away (a closed pipe): stop quietly.
            return Ok(());
        }
        shown += 1;
    }
    let stats = sub.stats();
    if stats.dropped > 0 {
        eprintln!("spy: {} messages dropped (output too slow)", stats.dropped);
    }
    Ok(())
}

/// A number of seconds: not negative, not NaN (inf: no limit).
fn non_negative_seconds(text: &str) -> Result<f64, String> {
    let s: f64 = text.parse().map_err(|e| format!("{e}"))?;
    if s.is_nan() || s < 0.0 {
        return Err(format!("{text}: must be a number of seconds, 0 or more"));
    }
    Ok(s)
}
