//! What a [`super::TeamNode`] runs: something that answers vision frames with commands. The
//! game's [`Team`] (plays, roles, skills) is one; the external-field trainer (`train::external`)
//! is another, which gets the node's handling of lockstep copies, late frames and referee
//! waits without a playbook.

use msgs::stp::{RefereeState, RobotFeedback, SkillRequest, VisionFrame};

use crate::frame_check::FrameRefused;
use crate::role::RoleSpec;
use crate::skill::Command;
use crate::team::{FrameOutput, Team};
use crate::world::TeamColor;

pub trait NodeTeam {
    fn color(&self) -> TeamColor;
    /// One frame's answer; a refused frame changes nothing.
    fn on_vision(&mut self, frame: &VisionFrame) -> Result<FrameOutput, FrameRefused>;
    fn on_referee(&mut self, referee: &RefereeState);
    /// The node was away `seconds` (wall clock) since the last frame the team took.
    fn vouch_away(&mut self, seconds: f64);
    /// A request from outside to set a robot's skill; Ok(false) when it is another team's.
    fn on_skill_request(&mut self, request: &SkillRequest) -> Result<bool, String>;
    fn on_feedback(&mut self, feedback: &RobotFeedback) -> Result<(), String>;
    /// The field the team plays on.
    fn field(&self) -> &vocab::FieldConfig;
    fn set_field(&mut self, field: vocab::FieldConfig);
    /// Reloads changed play files; what failed to load (the old version goes on).
    fn reload_changed_plays(&mut self) -> Vec<String> {
        Vec::new()
    }
}

impl<C: Command, R: RoleSpec> NodeTeam for Team<C, R> {
    fn color(&self) -> TeamColor {
        Team::color(self)
    }
    fn on_vision(&mut self, frame: &VisionFrame) -> Result<FrameOutput, FrameRefused> {
        Team::on_vision(self, frame)
    }
    fn on_referee(&mut self, referee: &RefereeState) {
        Team::on_referee(self, referee)
    }
    fn vouch_away(&mut self, seconds: f64) {
        Team::vouch_away(self, seconds)
    }
    fn on_skill_request(&mut self, request: &SkillRequest) -> Result<bool, String> {
        Team::on_skill_request(self, request).map_err(|e| e.to_string())
    }
    fn on_feedback(&mut self, feedback: &RobotFeedback) -> Result<(), String> {
        Team::on_feedback(self, feedback)
    }
    fn field(&self) -> &vocab::FieldConfig {
        Team::field(self)
    }
    fn set_field(&mut self, field: vocab::FieldConfig) {
        Team::set_field(self, field)
    }
    fn reload_changed_plays(&mut self) -> Vec<String> {
        match self.playbook_mut() {
            Some(book) => book
                .reload_changed()
                .into_iter()
                .map(|e| e.to_string())
                .collect(),
            None => Vec::new(),
        }
    }
}
