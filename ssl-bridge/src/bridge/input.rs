//! Where a turn's packets come from: the sockets (vision read, and polled again while a
//! capture lacks a camera triggered with it; then the referee) or a replayed log.

use std::time::Instant;

use super::{Bridge, Input, DATAGRAMS_PER_TURN, SETTLE_MAX, SETTLE_QUIET};
use crate::camera_merge::MomentWait;
use crate::net::drain;
use crate::replay::Due;

impl Bridge {
    /// Replaying: the packets due. Live: the vision packets that arrived.
    pub(super) fn take_input(&mut self, buffer: &mut [u8]) -> Result<Due, String> {
        match &mut self.input {
            Input::Sockets { .. } => Ok(Due {
                vision: self.read_vision(buffer)?,
                referee: Vec::new(),
            }),
            Input::Replay(replay) => Ok(replay.due(Instant::now(), &mut self.refusals)),
        }
    }

    fn read_vision(&mut self, buffer: &mut [u8]) -> Result<Vec<Vec<u8>>, String> {
        let mut packets = Vec::new();
        if let Input::Sockets { vision, .. } = &self.input {
            drain(vision, buffer, DATAGRAMS_PER_TURN, |data, _| {
                packets.push(data.to_vec())
            })
            .map_err(|e| format!("reading vision on {}: {e}", self.config.vision))?;
        }
        Ok(packets)
    }

    pub(super) fn read_referee(&mut self, buffer: &mut [u8]) -> Result<Vec<Vec<u8>>, String> {
        let mut packets = Vec::new();
        if let Input::Sockets { referee, .. } = &self.input {
            drain(referee, buffer, DATAGRAMS_PER_TURN, |data, _| {
                packets.push(data.to_vec())
            })
            .map_err(|e| format!("reading the referee on {}: {e}", self.config.referee))?;
        }
        Ok(packets)
    }

    /// Live: while the newest capture still lacks a camera that was triggered with its
    /// cameras last time, the socket is polled for it (`SETTLE_MAX` at most), so that a turn
    /// does not cut a capture in two (the late cameras' robots would be reported unseen). A
    /// camera at its own phase is not waited for. Before the phases are known (a camera's
    /// first frame), the socket is polled until it has been quiet for `SETTLE_QUIET`. Polled,
    /// not slept: a sleep takes 60 us or more on Linux.
    pub(super) fn settle(&mut self, buffer: &mut [u8]) -> Result<(), String> {
        let started = Instant::now();
        let mut last_packet = started;
        while started.elapsed() < SETTLE_MAX {
            match self.merge.moment_wait() {
                MomentWait::Complete => break,
                MomentWait::Unknown if last_packet.elapsed() >= SETTLE_QUIET => break,
                _ => {}
            }
            let more = self.read_vision(buffer)?;
            if more.is_empty() {
                std::hint::spin_loop();
            } else {
                last_packet = Instant::now();
            }
            for data in &more {
                self.on_vision(data);
            }
        }
        Ok(())
    }
}
