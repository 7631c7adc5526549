//! The role specs of this crate: one serde-tagged enum, each variant carrying its role's
//! parameters, read from a play's entries (`{ role = "waiter", params = { at = { ... } } }`)
//! with mlua's serde, so an unknown role or parameter is refused where the play gives it.

use serde::{Deserialize, Serialize};
use skills::NoParams;

use crate::field_player::DefenderParams;
use crate::passing::{KickerParams, ReceiverParams};
use crate::policy_trainer::PolicyTrainerParams;
use crate::waiter::WaiterParams;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "role",
    content = "params",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum RoleSpec {
    Goalie(NoParams),
    Defender(DefenderParams),
    Attacker(NoParams),
    Supporter(NoParams),
    Waiter(WaiterParams),
    BallPlacer(NoParams),
    PolicyTrainer(PolicyTrainerParams),
    Kicker(KickerParams),
    Receiver(ReceiverParams),
}

const NAMES: &[&str] = &[
    "goalie",
    "defender",
    "attacker",
    "supporter",
    "waiter",
    "ball_placer",
    "policy_trainer",
    "kicker",
    "receiver",
];

impl engine::role::RoleSpec for RoleSpec {
    fn role_name(&self) -> &'static str {
        match self {
            RoleSpec::Goalie(_) => "goalie",
            RoleSpec::Defender(_) => "defender",
            RoleSpec::Attacker(_) => "attacker",
            RoleSpec::Supporter(_) => "supporter",
            RoleSpec::Waiter(_) => "waiter",
            RoleSpec::BallPlacer(_) => "ball_placer",
            RoleSpec::PolicyTrainer(_) => "policy_trainer",
            RoleSpec::Kicker(_) => "kicker",
            RoleSpec::Receiver(_) => "receiver",
        }
    }

    fn role_names() -> &'static [&'static str] {
        NAMES
    }
}

/// The error of a role handed another role's spec.
pub(crate) fn wrong(role: &'static str, spec: &RoleSpec) -> engine::role::RoleError {
    use engine::role::RoleSpec as _;
    engine::role::RoleError::WrongSpec {
        role,
        given: spec.role_name(),
    }
}
