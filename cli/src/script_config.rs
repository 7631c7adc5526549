//! Training settings from scripts: `configs/train.ron` as a Lua table with its own field names
//! and back through serde, and the check that a function's table holds only the keys it takes.

use mlua::{Lua, LuaSerdeExt, Table, Value};
use train::TrainConfig;

fn runtime(e: impl std::fmt::Display) -> mlua::Error {
    mlua::Error::runtime(e.to_string())
}

/// A training config as a script gives it: `config` is a table with `configs/train.ron`'s field
/// names (from `stp.config`, changed by the script; an unknown or misspelt field is refused), or
/// the path of a RON file; without it `configs/train.ron`, or the built-in copy when there is
/// none in the working directory.
pub fn train_config(lua: &Lua, t: &Table) -> mlua::Result<TrainConfig> {
    match t.get::<Value>("config")? {
        Value::Table(table) => {
            let c: TrainConfig = lua
                .from_value(Value::Table(table))
                .map_err(|e| runtime(format!("config: {e}")))?;
            c.check().map_err(|e| runtime(format!("config: {e}")))?;
            Ok(c)
        }
        Value::String(path) => {
            let path = path.to_str()?.to_string();
            TrainConfig::load(std::path::Path::new(&path)).map_err(runtime)
        }
        Value::Nil => default_train_config(),
        other => Err(runtime(format!(
            "config: a table (stp.config()) or a file name, not a {}",
            other.type_name()
        ))),
    }
}

/// Refuses a key of `t` not in `known` (the old overrides: the config's fields go in `config`).
pub fn only(t: &Table, function: &str, known: &[&str]) -> mlua::Result<()> {
    for pair in t.pairs::<Value, Value>() {
        let (key, _) = pair?;
        let name = key.to_string()?;
        if !known.contains(&name.as_str()) {
            return Err(runtime(format!(
                "{function}: unknown key {name:?} (known: {}; the training settings go in \
                 `config`, a table from stp.config())",
                known.join(", ")
            )));
        }
    }
    Ok(())
}

/// `configs/train.ron` in the working directory, else the built-in one.
pub fn default_train_config() -> mlua::Result<TrainConfig> {
    let path = std::path::Path::new("configs/train.ron");
    if path.exists() {
        TrainConfig::load(path).map_err(runtime)
    } else {
        TrainConfig::builtin().map_err(runtime)
    }
}

/// What `stp.config` gives: a config as a table, `None` as an absent field.
pub fn config_table(lua: &Lua, config: &TrainConfig) -> mlua::Result<Value> {
    lua.to_value_with(
        config,
        mlua::SerializeOptions::new()
            .serialize_none_to_null(false)
            .serialize_unit_to_null(false),
    )
}
