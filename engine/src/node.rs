//! A team as an LCM node: reads `VISION`, `REFEREE` and `SKILL_REQUEST`, answers every frame on
//! `COMMANDS_<TEAM>` and reports on `TELEMETRY_<TEAM>`. `pump` handles what has arrived (for a
//! node stepped by someone else, e.g. on the simulator's thread); `run` dispatches its own LCM
//! instance until stopped.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use lcm_rs::{Lcm, LcmError, Received, Subscription};
use msgs::channels;
use msgs::stp::{PolicyAnnouncement, RefereeState, SkillRequest, VisionFrame};
use tracing::warn;

use crate::role::RoleSpec;
use crate::skill::Command;
use crate::team::Team;
use crate::world::TeamColor;

#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    #[error(transparent)]
    Lcm(#[from] LcmError),
}

pub struct TeamNode<C: Command, R: RoleSpec> {
    lcm: Lcm,
    team: Team<C, R>,
    vision: Subscription<Received<VisionFrame>>,
    referee: Subscription<Received<RefereeState>>,
    requests: Subscription<Received<SkillRequest>>,
    commands_channel: &'static str,
    telemetry_channel: &'static str,
    frames: u64,
    /// Reload changed play files this often (wall clock: editing happens outside the game).
    watch: Option<(std::time::Duration, std::time::Instant)>,
    policies: Subscription<Received<PolicyAnnouncement>>,
    /// Told about every `POLICY` announcement (e.g. `gp_move`'s policy store).
    on_policy: Option<PolicyListener>,
}

/// What a team does with a `POLICY` announcement; an error is logged.
pub type PolicyListener = Box<dyn FnMut(&PolicyAnnouncement) -> Result<(), String> + Send>;

impl<C: Command, R: RoleSpec> TeamNode<C, R> {
    pub fn new(team: Team<C, R>, lcm: Lcm) -> Result<TeamNode<C, R>, NodeError> {
        let vision = lcm.subscribe_message::<VisionFrame>(channels::VISION)?;
        vision.set_queue_capacity(0);
        let referee = lcm.subscribe_message::<RefereeState>(channels::REFEREE)?;
        referee.set_queue_capacity(0);
        let requests = lcm.subscribe_message::<SkillRequest>(channels::SKILL_REQUEST)?;
        requests.set_queue_capacity(0);
        let policies = lcm.subscribe_message::<PolicyAnnouncement>(channels::POLICY)?;
        let (commands_channel, telemetry_channel) = match team.color() {
            TeamColor::Yellow => (channels::COMMANDS_YELLOW, channels::TELEMETRY_YELLOW),
            TeamColor::Blue => (channels::COMMANDS_BLUE, channels::TELEMETRY_BLUE),
        };
        Ok(TeamNode {
            lcm,
            team,
            vision,
            referee,
            requests,
            commands_channel,
            telemetry_channel,
            frames: 0,
            watch: None,
            policies,
            on_policy: None,
        })
    }

    /// Calls `listener` with every `POLICY` announcement.
    pub fn set_policy_listener(&mut self, listener: PolicyListener) {
        self.on_policy = Some(listener);
    }

    /// Reloads changed play files every `period` while running.
    pub fn set_watch(&mut self, period: std::time::Duration) {
        self.watch = Some((period, std::time::Instant::now()));
    }

    fn check_plays(&mut self) {
        let Some((period, last)) = self.watch else {
            return;
        };
        if last.elapsed() < period {
            return;
        }
        self.watch = Some((period, std::time::Instant::now()));
        if let Some(book) = self.team.playbook_mut() {
            for e in book.reload_changed() {
                warn!("{e}; the old version goes on");
            }
        }
    }

    pub fn team(&self) -> &Team<C, R> {
        &self.team
    }

    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Handles every queued message: referee states and requests first, then each vision frame
    /// in order, answered at once. Returns the number of frames answered.
    pub fn pump(&mut self) -> Result<usize, NodeError> {
        for referee in self.referee.drain() {
            self.team.on_referee(&referee.message);
        }
        for announcement in self.policies.drain() {
            if let Some(listener) = self.on_policy.as_mut() {
                if let Err(e) = listener(&announcement.message) {
                    warn!("POLICY: {e}");
                }
            }
        }
        for request in self.requests.drain() {
            if let Err(e) = self.team.on_skill_request(&request.message) {
                warn!("{e}");
            }
        }
        let mut answered = 0;
        while let Some(frame) = self.vision.try_recv() {
            let out = self.team.on_vision(&frame.message);
            self.lcm
                .publish_message(self.commands_channel, &out.commands)?;
            self.lcm
                .publish_message(self.telemetry_channel, &out.telemetry)?;
            answered += 1;
            self.frames += 1;
        }
        Ok(answered)
    }

    /// Dispatches the LCM instance and answers frames until `stop` is set.
    pub fn run(&mut self, stop: &Arc<AtomicBool>) -> Result<(), NodeError> {
        while !stop.load(Ordering::Relaxed) {
            self.lcm.handle_timeout(Duration::from_millis(50))?;
            self.pump()?;
            self.check_plays();
        }
        Ok(())
    }
}
