//! `SIM_CONTROL` requests taken by the node, each answered on `SIM_CONTROL_RESULT`.

use msgs::channels;
use msgs::stp::SimControlResult;
use tracing::info;

use super::{NodeError, SimNode};

impl SimNode {
    /// Applies the waiting `SIM_CONTROL` requests in order and answers each on
    /// `SIM_CONTROL_RESULT`.
    pub(super) fn take_controls(&mut self) -> Result<(), NodeError> {
        for request in self.control.drain() {
            let request_id = request.message.request_id;
            let result = match self.sim.apply_control(&request.message) {
                Ok(()) => {
                    info!("SIM_CONTROL request {request_id} applied");
                    SimControlResult {
                        request_id,
                        applied: true,
                        field: String::new(),
                        message: String::new(),
                    }
                }
                Err(e) => SimControlResult {
                    request_id,
                    applied: false,
                    field: e.field,
                    message: e.message,
                },
            };
            self.lcm
                .publish_message(channels::SIM_CONTROL_RESULT, &result)
                .map_err(|source| NodeError::Publish {
                    channel: channels::SIM_CONTROL_RESULT,
                    source,
                })?;
        }
        Ok(())
    }
}
