//! The simulator's robot control responses: errors counted and logged, the robots' feedback
//! (the ball at a dribbler) passed on to the team's world on `FEEDBACK_<TEAM>`.

use msgs::stp::RobotFeedback;
use prost::Message;
use ssl_proto::simulation::RobotControlResponse;

use super::{Bridge, CommandSink};

impl Bridge {
    pub(super) fn on_answer(&mut self, data: &[u8]) {
        if matches!(self.config.commands, CommandSink::GrSim(_)) {
            return;
        }
        let Ok(response) = RobotControlResponse::decode(data) else {
            self.refusals.count("simulator: malformed answer");
            return;
        };
        for error in &response.errors {
            self.traffic.simulator_errors += 1;
            vocab::warn_limited!(
                self.simulator_errors,
                "simulator error {}: {}",
                error.code.as_deref().unwrap_or("(no code)"),
                error.message.as_deref().unwrap_or("")
            );
        }
        self.traffic.ball_contacts += response
            .feedback
            .iter()
            .filter(|f| f.dribbler_ball_contact == Some(true))
            .count() as u64;
        // Passed on to the team's world: the robots that said whether the ball is at them.
        let mut said: Vec<(i32, bool)> = Vec::new();
        for f in &response.feedback {
            if f.id > vocab::rules::MAX_ROBOT_ID {
                self.refusals
                    .count("simulator: feedback for no robot of the league");
            } else if let Some(contact) = f.dribbler_ball_contact {
                said.push((f.id as i32, contact));
            }
        }
        if said.is_empty() {
            return;
        }
        let feedback = RobotFeedback {
            team: self.config.team.wire(),
            frame_number: self.traffic.frames_published as i64,
            num_robots: said.len() as i32,
            ids: said.iter().map(|(id, _)| *id).collect(),
            dribbler_ball_contact: said.iter().map(|(_, c)| *c).collect(),
        };
        let channel = crate::feedback_channel(self.config.team);
        if let Err(e) = self.lcm.publish_message(channel, &feedback) {
            tracing::warn!("publishing {channel}: {e}");
        }
    }
}
