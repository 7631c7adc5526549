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

    fn check(&self) -> Result<(), String> {
        let on_field = |name: &str, v: f64| {
            if v.is_finite() && v.abs() <= 100.0 {
                Ok(())
            } else {
                Err(format!("{name} must be finite and within 100 m, is {v}"))
            }
        };
        match self {
            RoleSpec::Defender(p) => on_field("offset", p.offset),
            RoleSpec::Waiter(p) => {
                on_field("at.x", p.at.x)?;
                on_field("at.y", p.at.y)?;
                on_field("at.theta", p.at.theta)
            }
            RoleSpec::Kicker(p) => {
                on_field("target.0", p.target.0)?;
                on_field("target.1", p.target.1)
            }
            RoleSpec::Receiver(p) => {
                on_field("at.0", p.at.0)?;
                on_field("at.1", p.at.1)
            }
            RoleSpec::Goalie(_)
            | RoleSpec::Attacker(_)
            | RoleSpec::Supporter(_)
            | RoleSpec::BallPlacer(_)
            | RoleSpec::PolicyTrainer(_) => Ok(()),
        }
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
