//! `SKILL_REQUEST`: one robot driven by a requested skill until released.

use msgs::stp::SkillRequest;

use super::{Team, TeamError};
use crate::role::RoleSpec;
use crate::skill::Command;
use crate::slot::Slot;

impl<C: Command, R: RoleSpec> Team<C, R> {
    /// Takes a skill request for one of our robots (requests for the other team are ignored):
    /// its RON is parsed here, once, and a bad one refused naming the request.
    pub fn on_skill_request(&mut self, request: &SkillRequest) -> Result<bool, TeamError> {
        if request.team != self.config.color.wire() {
            return Ok(false);
        }
        let fail = |detail: String| TeamError::Request {
            request_id: request.request_id,
            detail,
        };
        // Robots are 0-15: no request makes the team keep state for another id.
        let max = vocab::rules::MAX_ROBOT_ID;
        if !(0..=max as i32).contains(&request.robot_id) {
            return Err(fail(format!(
                "robot id {} is not a robot's (0..={max})",
                request.robot_id
            )));
        }
        let id = request.robot_id as u32;
        if request.release {
            if let Some(slot) = self.slots.get_mut(&id) {
                slot.requested = false;
            }
            return Ok(true);
        }
        let command =
            C::parse(&request.skill, &request.parameters).map_err(|e| fail(e.to_string()))?;
        match self.slots.get_mut(&id) {
            Some(slot) => slot
                .ensure(&self.registry, &command)
                .map_err(|e| fail(e.to_string()))?,
            None => {
                let slot = Slot::new(&self.registry, command).map_err(|e| fail(e.to_string()))?;
                self.slots.insert(id, slot);
            }
        }
        if let Some(slot) = self.slots.get_mut(&id) {
            slot.requested = true;
            slot.role = None;
        }
        Ok(true)
    }
}
