//! The play's roles: setting them all or nothing, and assigning robots to them each frame.

use std::collections::BTreeMap;

use super::{ActiveRole, Team, TeamError};
use crate::assign::{assign, previous_holders, AssignConfig, RoleSlot};
use crate::role::{self, RoleError, RoleSpec};
use crate::skill::Command;
use crate::world::World;

impl<C: Command, R: RoleSpec> Team<C, R> {
    /// Sets the play: its name and its roles in priority order. A role at the same place with
    /// the same name keeps running with the new parameters. All or nothing: a role that refuses
    /// its parameters keeps the old play.
    pub fn set_roles(&mut self, play: &str, specs: &[R]) -> Result<(), TeamError> {
        // Check everything first, so a failure changes nothing.
        for spec in specs {
            spec.check().map_err(|detail| RoleError::Params {
                role: spec.role_name().to_string(),
                detail,
            })?;
        }
        for (i, spec) in specs.iter().enumerate() {
            match self.roles.get(i) {
                Some(active) if active.spec == *spec => {}
                Some(active) if active.spec.role_name() == spec.role_name() => {
                    // A fresh instance takes the parameters or says why not.
                    role::create(&self.role_registry, spec)?;
                }
                _ => {
                    role::create(&self.role_registry, spec)?;
                }
            }
        }
        let mut old: Vec<Option<ActiveRole<C, R>>> = std::mem::take(&mut self.roles)
            .into_iter()
            .map(Some)
            .collect();
        for (i, spec) in specs.iter().enumerate() {
            let reused = old
                .get_mut(i)
                .and_then(|slot| slot.take_if(|r| r.spec.role_name() == spec.role_name()));
            let active = match reused {
                Some(mut active) => {
                    if active.spec != *spec {
                        active.role.update(spec)?;
                        active.spec = spec.clone();
                    }
                    active
                }
                None => ActiveRole {
                    spec: spec.clone(),
                    role: role::create(&self.role_registry, spec)?,
                },
            };
            self.roles.push(active);
        }
        self.play = play.to_string();
        Ok(())
    }

    /// Robots to roles for this frame (robots driven by a request take no role).
    pub(super) fn assign_roles(&mut self, world: &World) -> BTreeMap<u32, usize> {
        let available: Vec<_> = world
            .ours
            .iter()
            .filter(|r| !self.slots.get(&r.id).is_some_and(|s| s.requested))
            .copied()
            .collect();
        let wanted: Vec<RoleSlot> = self
            .roles
            .iter()
            .map(|r| RoleSlot {
                name: r.spec.role_name(),
                position: r.role.position(world),
                goalie: r.role.is_goalie(),
            })
            .collect();
        let previous = previous_holders(&self.holders, &wanted);
        let holders = assign(
            &available,
            &wanted,
            Some(world.game.our_goalie),
            &previous,
            &AssignConfig::of(&world.robot),
        );
        let by_robot = holders
            .iter()
            .enumerate()
            .filter_map(|(r, h)| h.map(|id| (id, r)))
            .collect();
        self.holders = wanted.iter().map(|r| r.name).zip(holders).collect();
        by_robot
    }
}
