//! What the team hears besides frames and the referee: the field it plays on (`FIELD`, from
//! the SSL bridge's geometry) and its robots' own reports (`FEEDBACK_<TEAM>`).

use msgs::stp::FieldGeometry;
use tracing::info;
use vocab::warn_limited;

use super::{NodeTeam, TeamNode};

impl<T: NodeTeam> TeamNode<T> {
    /// Takes the waiting `FIELD` and `FEEDBACK_<TEAM>` messages.
    pub(super) fn take_reports(&mut self) {
        for field in self.fields.drain() {
            self.on_field(&field.message);
        }
        for report in self.feedback.drain() {
            if let Err(e) = self.team.on_feedback(&report.message) {
                self.counts.feedback_refused += 1;
                warn_limited!(self.gates.feedback, "FEEDBACK: {e}: refused");
            }
        }
    }

    /// A `FIELD` message: the team plays on it from the next frame (a changed one is logged);
    /// one whose sizes are not a field is refused and counted.
    fn on_field(&mut self, message: &FieldGeometry) {
        match crate::field_message::field_of(message, self.team.field()) {
            Ok(field) if &field == self.team.field() => {}
            Ok(field) => {
                info!(
                    "FIELD: playing on {} ({} x {} m; was {}, {} x {} m)",
                    field.name,
                    field.length,
                    field.width,
                    self.team.field().name,
                    self.team.field().length,
                    self.team.field().width
                );
                self.team.set_field(field);
            }
            Err(e) => {
                self.counts.fields_refused += 1;
                warn_limited!(self.gates.fields, "FIELD: {e}: refused");
            }
        }
    }
}
