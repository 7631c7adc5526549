//! The world as plays see it: a Lua table built each frame from the team's `World`.

use mlua::{Lua, Table};

use crate::world::World;

fn robot_table(lua: &Lua, r: &crate::tracker::Estimate) -> mlua::Result<Table> {
    let t = lua.create_table()?;
    t.set("id", r.id)?;
    t.set("x", r.pose.x)?;
    t.set("y", r.pose.y)?;
    t.set("theta", r.pose.theta)?;
    t.set("vx", r.velocity.x)?;
    t.set("vy", r.velocity.y)?;
    t.set("omega", r.angular)?;
    t.set("visible", r.visible)?;
    Ok(t)
}

/// The world as a Lua table: `time`, `color`, `our_side`, `ours`, `theirs` (lists of robots with
/// `id x y theta vx vy omega visible`), `ball` (`x y vx vy`, or nil), `game` (`state` from our
/// side, `command` as sent, `our_score`, `their_score`, `our_goalie`, `designated = {x, y}`,
/// `time_left`), `field` (`length width goal_width penalty_area_depth penalty_area_width
/// center_circle_radius`, m).
pub fn world_table(lua: &Lua, world: &World) -> mlua::Result<Table> {
    let t = lua.create_table()?;
    t.set("time", world.time)?;
    t.set("frame", world.frame_number)?;
    t.set("color", world.color.name())?;
    t.set("our_side", world.our_side)?;
    let ours = lua.create_table()?;
    for (i, r) in world.ours.iter().enumerate() {
        ours.set(i + 1, robot_table(lua, r)?)?;
    }
    t.set("ours", ours)?;
    let theirs = lua.create_table()?;
    for (i, r) in world.theirs.iter().enumerate() {
        theirs.set(i + 1, robot_table(lua, r)?)?;
    }
    t.set("theirs", theirs)?;
    if let Some(b) = &world.ball {
        let ball = lua.create_table()?;
        ball.set("x", b.position.x)?;
        ball.set("y", b.position.y)?;
        ball.set("vx", b.velocity.x)?;
        ball.set("vy", b.velocity.y)?;
        t.set("ball", ball)?;
    }
    let g = &world.game;
    let game = lua.create_table()?;
    game.set("state", g.command.game_state(world.color).name())?;
    game.set("command", g.command.wire())?;
    game.set("our_score", g.our_score)?;
    game.set("their_score", g.their_score)?;
    game.set("our_goalie", g.our_goalie)?;
    let designated = lua.create_table()?;
    designated.set("x", g.designated_position.x)?;
    designated.set("y", g.designated_position.y)?;
    game.set("designated", designated)?;
    game.set("time_left", g.stage_time_left)?;
    t.set("game", game)?;
    let f = &world.field;
    let field = lua.create_table()?;
    field.set("length", f.length)?;
    field.set("width", f.width)?;
    field.set("goal_width", f.goal_width)?;
    field.set("penalty_area_depth", f.penalty_area_depth)?;
    field.set("penalty_area_width", f.penalty_area_width)?;
    field.set("center_circle_radius", f.center_circle_radius)?;
    t.set("field", field)?;
    Ok(t)
}
