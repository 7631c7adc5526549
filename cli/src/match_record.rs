//! `stp match --record FILE`: every message of the embedded match written as an LCM log, stamped
//! with simulated time (so a replay plays at the game's pace however fast the match ran, and the
//! same seed writes the same file).

use std::path::Path;

use anyhow::{Context, Result};
use lcm_rs::{Lcm, Message, RawMessage, Subscription};
use msgs::channels;
use msgs::stp::VisionFrame;
use view::record::LogFile;

/// A peer of the simulator node that writes what it receives.
pub struct MatchRecorder {
    subscription: Subscription<RawMessage>,
    log: LogFile,
    /// The simulated time of the newest vision frame, µs.
    now_us: i64,
}

impl MatchRecorder {
    pub fn start(lcm: &Lcm, path: &Path) -> Result<MatchRecorder> {
        let log = LogFile::create(path)
            .map_err(anyhow::Error::msg)
            .context("--record")?;
        let subscription = lcm.subscribe(".*")?;
        subscription.set_queue_capacity(4096);
        Ok(MatchRecorder {
            subscription,
            log,
            now_us: 0,
        })
    }
}

impl sim::Peer for MatchRecorder {
    fn pump(&mut self) -> Result<(), String> {
        for message in self.subscription.drain() {
            if message.channel == channels::VISION {
                if let Ok(frame) = VisionFrame::decode(&message.data) {
                    self.now_us = (frame.send_time * 1e6).round() as i64;
                }
            }
            self.log
                .write(self.now_us, &message.channel, &message.data)?;
        }
        Ok(())
    }

    fn name(&self) -> String {
        format!("recording {}", self.log.path().display())
    }
}

impl Drop for MatchRecorder {
    fn drop(&mut self) {
        if let Err(e) = self.log.flush() {
            tracing::warn!("{e}");
        }
    }
}
