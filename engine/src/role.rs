//! Roles (tactics): one robot's behaviour over time. Each frame a role says where it wants its
//! robot (for the assignment) and which skill the robot runs with which parameters; the team
//! keeps the skill running across frames and only hands it new parameters, so a moving target
//! does not restart it. Roles register by name, like skills.

use std::collections::BTreeMap;

use crate::geometry::Vec2;
use crate::skill::SkillError;
use crate::tracker::Estimate;
use crate::world::World;

/// What a role sees.
pub struct RoleContext<'a> {
    pub world: &'a World,
    pub robot: &'a Estimate,
    /// The team's move skill (`pd_move`, `trajectory_move`, `gp_move`): roles move with it.
    pub move_skill: &'a str,
}

/// The skill a role wants its robot to run this frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RoleDecision {
    pub skill: String,
    pub params: ron::Value,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoleError {
    #[error("unknown role {name:?} (known: {known})")]
    Unknown { name: String, known: String },
    #[error("role {role}: parameters: {detail}")]
    Params { role: String, detail: String },
    #[error(transparent)]
    Skill(#[from] SkillError),
}

pub trait Role: Send {
    fn name(&self) -> &'static str;
    /// New parameters while running; a refused set leaves the old ones.
    fn set_params(&mut self, params: &ron::Value) -> Result<(), RoleError>;
    /// Where the role wants its robot now (`None`: anywhere).
    fn position(&self, world: &World) -> Option<Vec2>;
    /// This frame's skill for the robot holding the role.
    fn decide(&mut self, ctx: &RoleContext<'_>) -> RoleDecision;
    /// Whether this is the goalie's role (fixed to the goalie's robot).
    fn is_goalie(&self) -> bool {
        false
    }
    /// Learning samples the role has collected since last asked (the policy trainer's); the
    /// team node publishes them on `SAMPLES`.
    fn take_samples(&mut self) -> Option<msgs::stp::LearningSamples> {
        None
    }
}

/// Typed parameters from a RON value, the error naming the role.
pub fn parse_role_params<T: serde::de::DeserializeOwned>(
    role: &str,
    params: &ron::Value,
) -> Result<T, RoleError> {
    params.clone().into_rust().map_err(|e| RoleError::Params {
        role: role.to_string(),
        detail: e.to_string(),
    })
}

/// Makes a role from its parameters; a closure, so a plugin can share state between its roles.
pub type RoleFactory =
    std::sync::Arc<dyn Fn(&ron::Value) -> Result<Box<dyn Role>, RoleError> + Send + Sync>;

#[derive(Default, Clone)]
pub struct RoleRegistry {
    factories: BTreeMap<&'static str, RoleFactory>,
}

impl RoleRegistry {
    pub fn register(
        &mut self,
        name: &'static str,
        factory: impl Fn(&ron::Value) -> Result<Box<dyn Role>, RoleError> + Send + Sync + 'static,
    ) {
        self.factories.insert(name, std::sync::Arc::new(factory));
    }

    pub fn names(&self) -> Vec<&'static str> {
        self.factories.keys().copied().collect()
    }

    pub fn create(&self, name: &str, params: &ron::Value) -> Result<Box<dyn Role>, RoleError> {
        let factory = self.factories.get(name).ok_or_else(|| RoleError::Unknown {
            name: name.to_string(),
            known: self.names().join(", "),
        })?;
        factory(params)
    }
}
