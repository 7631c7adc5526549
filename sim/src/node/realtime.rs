//! The real-time period: the frame follows the wall clock, and peers are pumped while it runs.

use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use super::{NodeError, SimNode, PEER_POLL};

/// A wall instant, the simulation time it stands for, and the pace from there.
#[derive(Debug, Clone, Copy)]
pub(super) struct RealtimeClock {
    pub(super) origin: Instant,
    pub(super) sim_origin: f64,
    /// Simulated seconds per wall second.
    pub(super) speed: f64,
    /// Away from real time, the capture clock's epoch, kept for the clock's life.
    epoch_us: i64,
    /// The simulator's resets when the clock started: after another, the clock starts again
    /// (a reset inside a period ends at the period's time, which a comparison of times may
    /// not see, and the field would then race to catch up with the old clock).
    pub(super) resets: u64,
}

fn now_us() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_micros() as i64)
        .unwrap_or(0)
}

impl RealtimeClock {
    /// A clock from now at the simulator's time and speed. Capture times (the epoch plus
    /// simulation time) never go back: a clock after a faster one keeps the epoch it had.
    pub(super) fn start(sim: &crate::Simulator) -> RealtimeClock {
        let sim_us = (sim.time() * 1e6) as i64;
        RealtimeClock {
            origin: Instant::now(),
            sim_origin: sim.time(),
            speed: sim.speed(),
            epoch_us: sim.wall_epoch_us.max(now_us() - sim_us),
            resets: sim.resets(),
        }
    }
}

impl SimNode {
    /// One control period on the wall clock, at the clock's speed.
    pub(super) fn realtime_frame(&mut self, clock: RealtimeClock) -> Result<(), NodeError> {
        let RealtimeClock {
            origin,
            sim_origin,
            speed,
            ..
        } = clock;
        let elapsed = origin.elapsed().as_secs_f64() * speed;
        // Capture times are the epoch plus simulation time. In real time they follow the wall
        // clock; at another speed the epoch stays, so they run at the simulation's pace (twice
        // the wall clock's at speed 2) and a tracker sees the simulated motion, not a doubled one.
        self.sim.wall_epoch_us = if speed == 1.0 {
            let wall = now_us() - ((sim_origin + elapsed) * 1e6) as i64;
            wall.max(clock.epoch_us)
        } else {
            clock.epoch_us
        };
        let period = self.sim.config().control_period_s;
        let next = sim_origin + ((self.sim.time() - sim_origin) / period).round() * period + period;
        let due = origin
            .checked_add(
                Duration::try_from_secs_f64((next - sim_origin) / speed).unwrap_or(Duration::ZERO),
            )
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
