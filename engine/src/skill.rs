//! Skills: the lowest level of STP, one robot's command for this frame. A skill is created by
//! name from a registry with parameters (RON values, from a config file or from Lua) and can
//! take new parameters while it runs (a new target) without starting over.

use std::collections::BTreeMap;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::geometry::Pose;
use crate::tracker::Estimate;
use crate::world::World;

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SkillStatus {
    Running,
    Succeeded,
    Failed(String),
}

/// One frame's output of a skill.
#[derive(Debug, Clone, PartialEq)]
pub struct SkillOutput {
    /// Robot frame: forward, left, counter-clockwise.
    pub velocity: [f64; 3],
    pub kick_speed: f64,
    pub chip: bool,
    pub dribbler: f64,
    pub status: SkillStatus,
}

impl SkillOutput {
    pub fn drive(velocity: [f64; 3], status: SkillStatus) -> SkillOutput {
        SkillOutput {
            velocity,
            kick_speed: 0.0,
            chip: false,
            dribbler: 0.0,
            status,
        }
    }
}

/// What a skill sees: the world, its own robot, the control period.
pub struct SkillContext<'a> {
    pub world: &'a World,
    pub robot: &'a Estimate,
    pub dt: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkillError {
    #[error("unknown skill {name:?} (known: {known})")]
    Unknown { name: String, known: String },
    #[error("skill {skill}: parameters: {detail}")]
    Params { skill: String, detail: String },
}

pub trait Skill: Send {
    fn name(&self) -> &'static str;
    /// New parameters while running; a refused set leaves the old ones.
    fn set_params(&mut self, params: &ron::Value) -> Result<(), SkillError>;
    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput;
}

/// Typed parameters from a RON value, the error naming the skill.
pub fn parse_params<T: DeserializeOwned>(
    skill: &str,
    params: &ron::Value,
) -> Result<T, SkillError> {
    params.clone().into_rust().map_err(|e| SkillError::Params {
        skill: skill.to_string(),
        detail: e.to_string(),
    })
}

/// The parameters every move skill takes, so that a role can use any of them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoveParams {
    /// Field frame.
    pub target: Pose,
    /// A lower speed limit than the skill's own (STOP: 1.5 m/s).
    #[serde(default, deserialize_with = "lenient_option")]
    pub max_speed: Option<f64>,
}

impl MoveParams {
    /// As a parameter value (through RON text: plain numbers always serialise and parse).
    pub fn to_value(&self) -> ron::Value {
        ron::to_string(self)
            .ok()
            .and_then(|text| ron::from_str(&text).ok())
            .unwrap_or(ron::Value::Unit)
    }
}

/// An optional parameter that may come as RON's `Some(x)` / `None` or, from Lua, as a bare
/// value (Lua has no option type: a missing field is the `None`).
pub fn lenient_option<'de, D, T>(deserializer: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Either<T> {
        Wrapped(Option<T>),
        Bare(T),
    }
    Ok(match Either::deserialize(deserializer)? {
        Either::Wrapped(v) => v,
        Either::Bare(v) => Some(v),
    })
}

/// Makes a skill from its parameters. A closure, so a plugin can share state between its
/// skills (e.g. `gp_move`'s loaded policies).
pub type SkillFactory =
    std::sync::Arc<dyn Fn(&ron::Value) -> Result<Box<dyn Skill>, SkillError> + Send + Sync>;

/// Skills by name.
#[derive(Default, Clone)]
pub struct SkillRegistry {
    factories: BTreeMap<&'static str, SkillFactory>,
}

impl SkillRegistry {
    pub fn register(
        &mut self,
        name: &'static str,
        factory: impl Fn(&ron::Value) -> Result<Box<dyn Skill>, SkillError> + Send + Sync + 'static,
    ) {
        self.factories.insert(name, std::sync::Arc::new(factory));
    }

    pub fn names(&self) -> Vec<&'static str> {
        self.factories.keys().copied().collect()
    }

    pub fn create(&self, name: &str, params: &ron::Value) -> Result<Box<dyn Skill>, SkillError> {
        let factory = self
            .factories
            .get(name)
            .ok_or_else(|| SkillError::Unknown {
                name: name.to_string(),
                known: self.names().join(", "),
            })?;
        factory(params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn move_params_round_trip_through_a_value() {
        let p = MoveParams {
            target: Pose {
                x: 1.0,
                y: -2.0,
                theta: 0.5,
            },
            max_speed: Some(1.5),
        };
        let back: MoveParams = parse_params("test", &p.to_value()).expect("parses");
        assert_eq!(back, p);
        let text: ron::Value = ron::from_str("(target: (x: 1, y: 2, theta: 0))").expect("ron");
        let parsed: MoveParams = parse_params("test", &text).expect("integers are numbers too");
        assert_eq!(parsed.target.y, 2.0);
        // From Lua an optional number comes bare.
        let bare: ron::Value =
            ron::from_str("{\"target\": (x: 1, y: 2, theta: 0), \"max_speed\": 1.5}").expect("ron");
        let parsed: MoveParams = parse_params("test", &bare).expect("bare option");
        assert_eq!(parsed.max_speed, Some(1.5));
        assert!(parse_params::<MoveParams>(
            "pd_move",
            &ron::from_str("(targett: 1)").expect("ron")
        )
        .expect_err("unknown field")
        .to_string()
        .contains("pd_move"));
    }
}
