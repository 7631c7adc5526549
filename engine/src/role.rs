//! Roles (tactics): one robot's behaviour over time. Each frame a role says where it wants its
//! robot (for the assignment) and which skill command the robot runs; the team keeps the skill
//! running across frames and only hands it the new command, so a moving target does not restart
//! it. The role sees how its last command went (running, succeeded, failed and why), so a tactic
//! can sequence on "the kick succeeded". A role is made from a typed spec (the roles crate's
//! `RoleSpec`, parsed from a play's Lua table once, where it enters).

use std::fmt::Debug;

use serde::de::DeserializeOwned;

use crate::geometry::Vec2;
use crate::registry::{Registry, UnknownName};
use crate::skill::{Command, SkillError, SkillStatus};
use crate::tracker::Estimate;
use crate::world::World;

/// The command a robot ran last frame for this role, and how it went.
#[derive(Debug)]
pub struct LastCommand<'a, C> {
    pub command: &'a C,
    pub status: &'a SkillStatus,
}

impl<C> Clone for LastCommand<'_, C> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<C> Copy for LastCommand<'_, C> {}

/// What a role sees.
pub struct RoleContext<'a, C: Command> {
    pub world: &'a World,
    pub robot: &'a Estimate,
    /// The team's move skill: roles move with it.
    pub move_skill: C::MoveSkill,
    /// This robot's command and status of last frame, when it held this role then.
    pub last: Option<LastCommand<'a, C>>,
    /// The control period, s (what a role that sends velocities limits their change over).
    pub dt: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoleError {
    #[error(transparent)]
    Unknown(#[from] UnknownName),
    #[error("role {role}: parameters: {detail}")]
    Params { role: String, detail: String },
    #[error("role {role} cannot take a {given} spec")]
    WrongSpec {
        role: &'static str,
        given: &'static str,
    },
    #[error(transparent)]
    Skill(#[from] SkillError),
}

/// The type of role specs a team's plays give: one enum of every role's parameters, read from
/// Lua with serde (so an unknown role or parameter is refused where the play gives it).
pub trait RoleSpec: Clone + PartialEq + Debug + Send + Sync + DeserializeOwned + 'static {
    /// The registered name of the role (stickiness of the assignment, telemetry).
    fn role_name(&self) -> &'static str;
    /// Every name `role_name` can give: a team checks its registry has them all.
    fn role_names() -> &'static [&'static str];
    /// Whether the parameters can be played (finite numbers, say); a play giving a spec that
    /// is not is refused as a whole, naming the role.
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
}

pub trait Role<C: Command, R>: Send {
    fn name(&self) -> &'static str;
    /// New parameters while running; a refused spec leaves the old ones.
    fn update(&mut self, spec: &R) -> Result<(), RoleError>;
    /// Where the role wants its robot now (`None`: anywhere).
    fn position(&self, world: &World) -> Option<Vec2>;
    /// This frame's command for the robot holding the role.
    fn decide(&mut self, ctx: &RoleContext<'_, C>) -> C;
    /// Whether this is the goalie's role (fixed to the goalie's robot).
    fn is_goalie(&self) -> bool {
        false
    }
    /// Debug shapes of this frame's decision for `stp view` (by default none).
    fn draw(&self, _ctx: &RoleContext<'_, C>, _out: &mut crate::draw::Drawing) {}
}

/// Makes a role from its spec.
pub type RoleFactory<C, R> = dyn Fn(&R) -> Result<Box<dyn Role<C, R>>, RoleError> + Send + Sync;

/// Roles by name.
pub type RoleRegistry<C, R> = Registry<RoleFactory<C, R>>;

/// A role registry with nothing in it yet.
pub fn role_registry<C: Command, R>() -> RoleRegistry<C, R> {
    Registry::new("role")
}

/// Makes the role `spec` names.
pub fn create<C: Command, R: RoleSpec>(
    registry: &RoleRegistry<C, R>,
    spec: &R,
) -> Result<Box<dyn Role<C, R>>, RoleError> {
    registry.get(spec.role_name())?(spec)
}
