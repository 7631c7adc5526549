//! The world as plays see it: a Lua table built each frame from the team's `World`, by the Lua
//! function of `lua/world.lua` from one flat list of values (a crossing into Rust per field
//! cost more than the plays themselves).

use mlua::{Function, Lua, MultiValue, Table, Value};

use crate::world::World;

/// The builder of `lua/world.lua`, loaded once into `lua`.
pub fn builder(lua: &Lua) -> mlua::Result<Function> {
    lua.load(include_str!("lua/world.lua"))
        .set_name("@world.lua (built in)")
        .call(())
}

fn float(v: f64) -> Value {
    Value::Number(v)
}

fn int(v: impl Into<i64>) -> Value {
    Value::Integer(v.into())
}

fn push_robot(values: &mut Vec<Value>, r: &crate::tracker::Estimate) {
    values.extend([
        int(r.id),
        float(r.pose.x),
        float(r.pose.y),
        float(r.pose.theta),
        float(r.velocity.x),
        float(r.velocity.y),
        float(r.angular),
        Value::Boolean(r.visible),
    ]);
}

/// The world as a Lua table: `time`, `frame`, `color`, `our_side`, `ours`, `theirs` (lists of
/// robots with `id x y theta vx vy omega visible`), `ball` (`x y vx vy`, or nil), `game`
/// (`state` from our side, `command` as sent, `our_score`, `their_score`, `our_goalie`,
/// `designated = {x, y}`, `time_left`), `field` (`length width goal_width penalty_area_depth
/// penalty_area_width center_circle_radius`, m).
pub fn world_table(lua: &Lua, builder: &Function, world: &World) -> mlua::Result<Table> {
    let robots = world.ours.len() + world.theirs.len();
    let mut values: Vec<Value> = Vec::with_capacity(25 + 8 * robots);
    let g = &world.game;
    let f = &world.field;
    let (ball_seen, ball) = match &world.ball {
        Some(b) => (
            true,
            [b.position.x, b.position.y, b.velocity.x, b.velocity.y],
        ),
        None => (false, [0.0; 4]),
    };
    values.extend([
        float(world.time),
        int(world.frame_number),
        Value::String(lua.create_string(world.color.name())?),
        float(world.our_side),
        Value::Boolean(ball_seen),
    ]);
    values.extend(ball.map(float));
    values.extend([
        Value::String(lua.create_string(g.state(world.color).name())?),
        int(g.command.wire()),
        int(g.our_score),
        int(g.their_score),
        int(g.our_goalie),
        float(g.designated_position.x),
        float(g.designated_position.y),
        float(g.stage_time_left),
    ]);
    values.extend(
        [
            f.length,
            f.width,
            f.goal_width,
            f.penalty_area_depth,
            f.penalty_area_width,
            f.center_circle_radius,
        ]
        .map(float),
    );
    values.extend([int(world.ours.len() as i64), int(world.theirs.len() as i64)]);
    for r in world.ours.iter().chain(&world.theirs) {
        push_robot(&mut values, r);
    }
    builder.call(MultiValue::from_vec(values))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Pose, Vec2};
    use crate::tracker::Estimate;
    use crate::world::{Ball, GameState, RefereeCommand, TeamColor};
    use std::sync::Arc;

    fn robot(id: u32, k: f64) -> Estimate {
        Estimate {
            id,
            pose: Pose {
                x: k,
                y: k + 0.1,
                theta: k + 0.2,
            },
            velocity: Vec2::new(k + 0.3, k + 0.4),
            angular: k + 0.5,
            visible: id != 4,
        }
    }

    /// Every field of the table is the world's, in its place (the layout is positional).
    #[test]
    fn the_table_holds_every_field_of_the_world() {
        let mut world = World {
            time: 12.5,
            frame_number: 1250,
            color: TeamColor::Blue,
            our_side: -1.0,
            ours: vec![robot(1, 1.0), robot(4, 2.0)],
            theirs: vec![robot(0, -3.0)],
            ball: Some(Ball {
                position: Vec2::new(0.5, -0.25),
                velocity: Vec2::new(2.0, 1.0),
                seen_at: 12.49,
            }),
            game: GameState {
                // Code 8: a free kick for yellow.
                command: RefereeCommand::from_wire(8).expect("a command"),
                our_score: 2,
                their_score: 3,
                our_goalie: 5,
                designated_position: Vec2::new(1.5, -2.5),
                stage_time_left: 99.5,
                ..GameState::default()
            },
            field: Arc::new(vocab::FieldConfig::division_b()),
            robot: Arc::new(vocab::robot::builtin().clone()),
            planned: Vec::new(),
            ball_at_dribbler: None,
        };
        let lua = Lua::new();
        let builder = builder(&lua).expect("builder");
        let t = world_table(&lua, &builder, &world).expect("table");
        assert_eq!(t.get::<f64>("time").unwrap(), 12.5);
        assert_eq!(t.get::<i64>("frame").unwrap(), 1250);
        assert_eq!(t.get::<String>("color").unwrap(), "blue");
        assert_eq!(t.get::<f64>("our_side").unwrap(), -1.0);
        for (key, robots) in [("ours", &world.ours), ("theirs", &world.theirs)] {
            let list: Table = t.get(key).unwrap();
            assert_eq!(list.raw_len(), robots.len(), "{key}");
            for (i, r) in robots.iter().enumerate() {
                let e: Table = list.get(i + 1).unwrap();
                assert_eq!(e.get::<u32>("id").unwrap(), r.id);
                assert_eq!(e.get::<f64>("x").unwrap(), r.pose.x);
                assert_eq!(e.get::<f64>("y").unwrap(), r.pose.y);
                assert_eq!(e.get::<f64>("theta").unwrap(), r.pose.theta);
                assert_eq!(e.get::<f64>("vx").unwrap(), r.velocity.x);
                assert_eq!(e.get::<f64>("vy").unwrap(), r.velocity.y);
                assert_eq!(e.get::<f64>("omega").unwrap(), r.angular);
                assert_eq!(e.get::<bool>("visible").unwrap(), r.visible);
            }
        }
        let ball: Table = t.get("ball").unwrap();
        for (key, v) in [("x", 0.5), ("y", -0.25), ("vx", 2.0), ("vy", 1.0)] {
            assert_eq!(ball.get::<f64>(key).unwrap(), v, "ball.{key}");
        }
        let game: Table = t.get("game").unwrap();
        assert_eq!(game.get::<String>("state").unwrap(), "free_kick_theirs");
        assert_eq!(game.get::<i64>("command").unwrap(), 8);
        assert_eq!(game.get::<i64>("our_score").unwrap(), 2);
        assert_eq!(game.get::<i64>("their_score").unwrap(), 3);
        assert_eq!(game.get::<i64>("our_goalie").unwrap(), 5);
        assert_eq!(game.get::<f64>("time_left").unwrap(), 99.5);
        let designated: Table = game.get("designated").unwrap();
        assert_eq!(designated.get::<f64>("x").unwrap(), 1.5);
        assert_eq!(designated.get::<f64>("y").unwrap(), -2.5);
        let field: Table = t.get("field").unwrap();
        let f = &world.field;
        for (key, v) in [
            ("length", f.length),
            ("width", f.width),
            ("goal_width", f.goal_width),
            ("penalty_area_depth", f.penalty_area_depth),
            ("penalty_area_width", f.penalty_area_width),
            ("center_circle_radius", f.center_circle_radius),
        ] {
            assert_eq!(field.get::<f64>(key).unwrap(), v, "field.{key}");
        }
        // No ball seen: no ball table.
        world.ball = None;
        let t = world_table(&lua, &builder, &world).expect("table");
        assert!(t.get::<Value>("ball").unwrap().is_nil());
    }
}
