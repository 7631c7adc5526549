//! Lua's `vis` module: debug drawing from plays (and scripts) for `stp view`.
//!
//! ```lua
//! vis.line{ from = {x = 0, y = 0}, to = {1, 2}, colour = "red", layer = "play", key = "aim" }
//! vis.circle{ at = ball, radius = 0.5, filled = true, colour = "#ff000040", keep = true }
//! vis.polyline{ points = { {0, 0}, {1, 0}, {1, 1} } }      -- vis.polygon{ points = ... } too
//! vis.text{ at = {0, 0}, text = "pass", size = 0.1 }
//! vis.cells{ side = 0.25, cells = { {x = 0, y = 0, value = 0.8}, ... } }
//! vis.clear()                                              -- forget the kept shapes
//! ```
//! Every call takes `layer` (default `play`), `colour` (a name or `#rrggbb[aa]`), `key`, `keep`,
//! `width`/`size`, and `robot` (an id of ours: the page shows the shape with it). A point is
//! `{x = .., y = ..}` or `{x, y}`. A bad argument or a field the call does not take is a Lua
//! error naming the call and the field, reported with the play's file and line like any other.

use std::sync::{Arc, Mutex};

use mlua::{Lua, Table, Value};

use crate::draw::{Colour, Drawing, Shape};

/// The shapes drawn since the last [`take`].
pub type VisBuffer = Arc<Mutex<Drawing>>;

/// Defines the global `vis` in `lua`; what it draws goes into the returned buffer.
pub fn install(lua: &Lua) -> mlua::Result<VisBuffer> {
    let buffer: VisBuffer = Arc::default();
    let vis = lua.create_table()?;
    type Build = fn(&str, &Args) -> mlua::Result<Shape>;
    let kinds: [(&str, &[&str], Build); 6] = [
        ("line", &["from", "to"], |call, t| {
            Ok(Shape::line(
                &layer(t)?,
                point(call, "from", t.get("from")?)?,
                point(call, "to", t.get("to")?)?,
            ))
        }),
        ("circle", &["at", "radius"], |call, t| {
            let radius = number(call, "radius", t.get("radius")?)?;
            Ok(Shape::circle(
                &layer(t)?,
                point(call, "at", t.get("at")?)?,
                radius,
            ))
        }),
        ("polyline", &["points"], |call, t| {
            Ok(Shape::polyline(&layer(t)?, &points(call, t)?))
        }),
        ("polygon", &["points"], |call, t| {
            Ok(Shape::polygon(&layer(t)?, &points(call, t)?))
        }),
        ("text", &["at", "text"], |call, t| {
            let text: Value = t.get("text")?;
            let text = match text {
                Value::String(s) => s.to_string_lossy(),
                Value::Integer(_) | Value::Number(_) => number(call, "text", text)?.to_string(),
                other => return Err(field_error(call, "text", "a string", &other)),
            };
            Ok(Shape::text(
                &layer(t)?,
                point(call, "at", t.get("at")?)?,
                &text,
            ))
        }),
        ("cells", &["side", "cells"], |call, t| {
            let side = number(call, "side", t.get("side")?)?;
            let list: Table = match t.get("cells")? {
                Value::Table(list) => list,
                other => return Err(field_error(call, "cells", "a list of cells", &other)),
            };
            let mut cells = Vec::new();
            for (i, cell) in list.sequence_values::<Value>().enumerate() {
                let field = format!("cells[{}]", i + 1);
                let cell = match cell? {
                    Value::Table(c) => c,
                    other => return Err(field_error(call, &field, "a table", &other)),
                };
                let at = point(call, &field, Value::Table(cell.clone()))?;
                let value = number(call, &format!("{field}.value"), cell.get("value")?)?;
                cells.push((at, value));
            }
            Ok(Shape::cells(&layer(t)?, side, &cells))
        }),
    ];
    for (name, keys, build) in kinds {
        let buffer = buffer.clone();
        let call = format!("vis.{name}");
        let f = lua.create_function(move |_, args: Value| {
            let Value::Table(t) = args else {
                return Err(mlua::Error::runtime(format!(
                    "{call}: takes a table ({call}{{ ... }}), got {}",
                    args.type_name()
                )));
            };
            let t = Args::of(&call, &t, keys)?;
            let shape = styled(&call, &t, build(&call, &t)?)?;
            buffer
                .lock()
                .map_err(|_| mlua::Error::runtime("vis: poisoned"))?
                .add(shape);
            Ok(())
        })?;
        vis.raw_set(name, f)?;
    }
    let clear_buffer = buffer.clone();
    let clear = lua.create_function(move |_, ()| {
        clear_buffer
            .lock()
            .map_err(|_| mlua::Error::runtime("vis: poisoned"))?
            .clear_kept();
        Ok(())
    })?;
    vis.raw_set("clear", clear)?;
    lua.globals().raw_set("vis", vis)?;
    Ok(buffer)
}

/// What `buffer` holds, leaving it empty.
pub fn take(buffer: &VisBuffer) -> Drawing {
    buffer
        .lock()
        .map(|mut d| std::mem::take(&mut *d))
        .unwrap_or_default()
}

/// The options every call takes.
const COMMON: [&str; 8] = [
    "layer", "colour", "key", "keep", "filled", "width", "size", "robot",
];

/// A call's table, read in one pass (one crossing into Lua rather than one a field); a key the
/// call does not take is refused, so a typo (`color`, `center`) is an error, not a silent
/// default.
struct Args {
    fields: Vec<(String, Value)>,
}

impl Args {
    fn of(call: &str, t: &Table, own: &[&str]) -> mlua::Result<Args> {
        let mut known: Vec<&str> = own.to_vec();
        known.extend(COMMON);
        Ok(Args {
            fields: named_fields(call, t, &known)?,
        })
    }

    fn get(&self, key: &str) -> mlua::Result<Value> {
        Ok(self
            .fields
            .iter()
            .find(|(k, _)| k == key)
            .map_or(Value::Nil, |(_, v)| v.clone()))
    }
}

/// A call's table as (name, value) pairs, read in one pass; a key that is not a name, or a
/// name not in `known`, is refused naming the call (scripts' `vis.send` reads its options so).
pub fn named_fields(call: &str, t: &Table, known: &[&str]) -> mlua::Result<Vec<(String, Value)>> {
    let mut fields = Vec::new();
    for pair in t.pairs::<Value, Value>() {
        let (k, v) = pair?;
        let Value::String(name) = &k else {
            return Err(mlua::Error::runtime(format!(
                "{call}: takes named fields only, got a {} key",
                k.type_name()
            )));
        };
        let name = name.to_string_lossy();
        if !known.contains(&name.as_str()) {
            return Err(mlua::Error::runtime(format!(
                "{call}: no field {name:?} (known: {})",
                known.join(", ")
            )));
        }
        fields.push((name, v));
    }
    Ok(fields)
}

fn field_error(call: &str, field: &str, wanted: &str, got: &Value) -> mlua::Error {
    mlua::Error::runtime(format!(
        "{call}: {field} must be {wanted}, got {}",
        got.type_name()
    ))
}

fn number(call: &str, field: &str, value: Value) -> mlua::Result<f64> {
    let v = match value {
        Value::Integer(i) => i as f64,
        Value::Number(n) => n,
        other => return Err(field_error(call, field, "a number", &other)),
    };
    if v.is_finite() {
        Ok(v)
    } else {
        Err(mlua::Error::runtime(format!(
            "{call}: {field} must be finite, got {v}"
        )))
    }
}

fn point(call: &str, field: &str, value: Value) -> mlua::Result<[f64; 2]> {
    let Value::Table(t) = value else {
        return Err(field_error(call, field, "a point {x = .., y = ..}", &value));
    };
    let (x, y): (Value, Value) = match t.get("x")? {
        Value::Nil => (t.get(1)?, t.get(2)?),
        x => (x, t.get("y")?),
    };
    Ok([
        number(call, &format!("{field}.x"), x)?,
        number(call, &format!("{field}.y"), y)?,
    ])
}

fn points(call: &str, t: &Args) -> mlua::Result<Vec<[f64; 2]>> {
    let list: Table = match t.get("points")? {
        Value::Table(list) => list,
        other => return Err(field_error(call, "points", "a list of points", &other)),
    };
    list.sequence_values::<Value>()
        .enumerate()
        .map(|(i, p)| point(call, &format!("points[{}]", i + 1), p?))
        .collect()
}

fn layer(t: &Args) -> mlua::Result<String> {
    Ok(match t.get("layer")? {
        Value::String(s) => s.to_string_lossy(),
        _ => "play".to_string(),
    })
}

/// The options every call takes.
fn styled(call: &str, t: &Args, mut shape: Shape) -> mlua::Result<Shape> {
    match t.get("colour")? {
        Value::Nil => {}
        Value::String(s) => {
            let colour = Colour::parse(&s.to_string_lossy())
                .map_err(|e| mlua::Error::runtime(format!("{call}: {e}")))?;
            shape = shape.colour(colour);
        }
        other => return Err(field_error(call, "colour", "a string", &other)),
    }
    match t.get("key")? {
        Value::Nil => {}
        Value::String(s) => shape = shape.key(&s.to_string_lossy()),
        other => return Err(field_error(call, "key", "a string", &other)),
    }
    match t.get("keep")? {
        Value::Nil | Value::Boolean(false) => {}
        Value::Boolean(true) => shape = shape.keep(),
        other => return Err(field_error(call, "keep", "a boolean", &other)),
    }
    if let Value::Boolean(true) = t.get("filled")? {
        shape = shape.filled();
    }
    for field in ["width", "size"] {
        match t.get(field)? {
            Value::Nil => {}
            v => shape = shape.size(number(call, field, v)?),
        }
    }
    match t.get("robot")? {
        Value::Nil => {}
        v => {
            let id = number(call, "robot", v)?;
            if !(0.0..=15.0).contains(&id) || id.fract() != 0.0 {
                return Err(mlua::Error::runtime(format!(
                    "{call}: robot must be an id from 0 to 15, got {id}"
                )));
            }
            shape = shape.robot(id as u32);
        }
    }
    Ok(shape)
}

#[cfg(test)]
mod tests {
    use super::*;
    use msgs::stp::DebugShape;

    fn run(code: &str) -> (mlua::Result<()>, Drawing) {
        let lua = Lua::new();
        let buffer = install(&lua).unwrap();
        let result = lua.load(code).exec();
        (result, take(&buffer))
    }

    #[test]
    fn every_call_draws_its_shape() {
        let (r, d) = run(r#"
            vis.line{from = {x = 0, y = 0}, to = {1, 2}, colour = "red", key = "a", robot = 3}
            vis.circle{at = {0.5, 0.5}, radius = 0.2, filled = true, keep = true, layer = "zones"}
            vis.polyline{points = {{0, 0}, {1, 0}, {1, 1}}, width = 0.02}
            vis.polygon{points = {{0, 0}, {1, 0}, {1, 1}}}
            vis.text{at = {0, 0}, text = "pass", size = 0.1}
            vis.cells{side = 0.25, cells = {{x = 0, y = 0, value = 0.8}, {1, 1, value = 2}}}
            vis.clear()
        "#);
        r.unwrap();
        let s = d.shapes();
        assert_eq!(s.len(), 6);
        assert_eq!(s[0].kind, DebugShape::LINE);
        assert_eq!(
            (s[0].x.clone(), s[0].y.clone()),
            (vec![0.0, 1.0], vec![0.0, 2.0])
        );
        assert_eq!((s[0].key.as_str(), s[0].robot), ("a", 3));
        assert_eq!(s[0].colour as u32, Colour::RED.0);
        assert_eq!(s[0].layer, "play");
        assert!(s[1].filled && s[1].keep && s[1].layer == "zones");
        assert_eq!(s[2].size, 0.02);
        assert_eq!(s[4].text, "pass");
        assert_eq!(s[5].values, vec![0.8, 1.0]);
        assert!(d.into_message(1, 0.0, "t").clear_kept);
    }

    #[test]
    fn a_bad_argument_names_the_call_and_the_field() {
        for (code, words) in [
            ("vis.line(3)", "vis.line: takes a table"),
            ("vis.line{from = {0, 0}}", "vis.line: to must be a point"),
            (
                "vis.circle{at = {0, 'a'}, radius = 1}",
                "vis.circle: at.y must be a number",
            ),
            (
                "vis.circle{at = {0, 0}, radius = 0/0}",
                "radius must be finite",
            ),
            (
                "vis.text{at = {0, 0}, text = {}}",
                "vis.text: text must be a string",
            ),
            (
                "vis.line{from = {0, 0}, to = {1, 1}, colour = 'mauve'}",
                "colour \"mauve\"",
            ),
            (
                "vis.polyline{points = {{0, 0}, 7}}",
                "points[2] must be a point",
            ),
            (
                "vis.cells{side = 1, cells = {{0, 0}}}",
                "cells[1].value must be a number",
            ),
            (
                "vis.line{from = {0, 0}, to = {1, 1}, robot = 99}",
                "robot must be an id",
            ),
            (
                "vis.line{from = {0, 0}, to = {1, 1}, keep = 1}",
                "keep must be a boolean",
            ),
        ] {
            let (r, d) = run(code);
            let e = r.unwrap_err().to_string();
            assert!(e.contains(words), "{code}: {e}");
            assert!(d.shapes().is_empty(), "{code}");
        }
    }
}
