//! The real-time period: the frame follows the wall clock, and peers are pumped while it runs.

use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use super::{NodeError, SimNode, PEER_POLL};

impl SimNode {
    /// One control period on the wall clock: `clock` pairs a wall instant with the simulation
    /// time it stands for.
    pub(super) fn realtime_frame(&mut self, clock: (Instant, f64)) -> Result<(), NodeError> {
        let (origin, sim_origin) = clock;
        let now_us = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| d.as_micros() as i64)
            .unwrap_or(0);
        let elapsed = origin.elapsed().as_secs_f64();
        self.sim.wall_epoch_us = now_us - ((sim_origin + elapsed) * 1e6) as i64;
        let period = self.sim.config().control_period_s;
        let next = sim_origin + ((self.sim.time() - sim_origin) / period).round() * period + period;
        let due = origin
            .checked_add(Duration::try_from_secs_f64(next - sim_origin).unwrap_or(Duration::ZERO))
            .unwrap_or(origin);
        loop {
            // A peer with sockets of its own (the SSL server) hears its commands only when
            // pumped: pumped while the period runs, what arrives in it is applied with it, not
            // one period later.
            self.pump_peers()?;
            self.take_commands();
            let now = Instant::now();
            if now >= due {
                break;
            }
            let wait = if self.peers.is_empty() {
                due - now
            } else {
                (due - now).min(PEER_POLL)
            };
            self.lcm.handle_timeout(wait)?;
        }
        self.take_controls()?;
        self.sim.advance();
        self.publish_frame()?;
        self.pump_peers()
    }
}
