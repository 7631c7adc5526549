//! Worlds for the engine's unit tests.

use crate::tracker::Estimate;
use crate::world::{TeamColor, World, WorldModel};

/// Yellow's world on a Division B field with the built-in robot, no robot of ours seen, and
/// `theirs` as the opponents.
pub fn with_opponents(theirs: Vec<Estimate>) -> World {
    let mut world = WorldModel::new(
        TeamColor::Yellow,
        Default::default(),
        vocab::FieldConfig::division_b(),
        vocab::robot::builtin().clone(),
    )
    .on_vision(&msgs::stp::VisionFrame::default())
    .expect("an empty frame is a good frame");
    world.theirs = theirs;
    world
}
