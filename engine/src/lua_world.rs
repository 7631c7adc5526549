//! The world as plays see it: a Lua table built each frame from the team's `World`.

use mlua::{Lua, Table};

use crate::world::World;

// Every table here is new and has no metatable: `raw_set` is `set` without the metamethod
// lookup, which costs as much again.

fn robot_table(lua: &Lua, r: &crate::tracker::Estimate) -> mlua::Result<Table> {
    let t = lua.create_table_with_capacity(0, 8)?;
    t.raw_set("id", r.id)?;
    t.raw_set("x", r.pose.x)?;
    t.raw_set("y", r.pose.y)?;
    t.raw_set("theta", r.pose.theta)?;
    t.raw_set("vx", r.velocity.x)?;
    t.raw_set("vy", r.velocity.y)?;
    t.raw_set("omega", r.angular)?;
    t.raw_set("visible", r.visible)?;
    Ok(t)
}

/// The world as a Lua table: `time`, `color`, `our_side`, `ours`, `theirs` (lists of robots with
/// `id x y theta vx vy omega visible`), `ball` (`x y vx vy`, or nil), `game` (`state` from our
/// side, `command` as sent, `our_score`, `their_score`, `our_goalie`, `designated = {x, y}`,
/// `time_left`), `field` (`length width goal_width penalty_area_depth penalty_area_width
/// center_circle_radius`, m).
pub fn world_table(lua: &Lua, world: &World) -> mlua::Result<Table> {
    let t = lua.create_table_with_capacity(0, 10)?;
    t.raw_set("time", world.time)?;
    t.raw_set("frame", world.frame_number)?;
    t.raw_set("color", world.color.name())?;
    t.raw_set("our_side", world.our_side)?;
    let ours = lua.create_table_with_capacity(world.ours.len(), 0)?;
    for (i, r) in world.ours.iter().enumerate() {
        ours.raw_set(i + 1, robot_table(lua, r)?)?;
    }
    t.raw_set("ours", ours)?;
    let theirs = lua.create_table_with_capacity(world.theirs.len(), 0)?;
    for (i, r) in world.theirs.iter().enumerate() {
        theirs.raw_set(i + 1, robot_table(lua, r)?)?;
    }
    t.raw_set("theirs", theirs)?;
    if let Some(b) = &world.ball {
        let ball = lua.create_table_with_capacity(0, 4)?;
        ball.raw_set("x", b.position.x)?;
        ball.raw_set("y", b.position.y)?;
        ball.raw_set("vx", b.velocity.x)?;
        ball.raw_set("vy", b.velocity.y)?;
        t.raw_set("ball", ball)?;
    }
    let g = &world.game;
    let game = lua.create_table_with_capacity(0, 7)?;
    game.raw_set("state", g.command.game_state(world.color).name())?;
    game.raw_set("command", g.command.wire())?;
    game.raw_set("our_score", g.our_score)?;
    game.raw_set("their_score", g.their_score)?;
    game.raw_set("our_goalie", g.our_goalie)?;
    let designated = lua.create_table_with_capacity(0, 2)?;
    designated.raw_set("x", g.designated_position.x)?;
    designated.raw_set("y", g.designated_position.y)?;
    game.raw_set("designated", designated)?;
    game.raw_set("time_left", g.stage_time_left)?;
    t.raw_set("game", game)?;
    let f = &world.field;
    let field = lua.create_table_with_capacity(0, 6)?;
    field.raw_set("length", f.length)?;
    field.raw_set("width", f.width)?;
    field.raw_set("goal_width", f.goal_width)?;
    field.raw_set("penalty_area_depth", f.penalty_area_depth)?;
    field.raw_set("penalty_area_width", f.penalty_area_width)?;
    field.raw_set("center_circle_radius", f.center_circle_radius)?;
    t.raw_set("field", field)?;
    Ok(t)
}
