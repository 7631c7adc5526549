//! The plays' Lua: a sandbox with the base, string, table, math and utf8 libraries only (no
//! `io`, `os`, `package` or `debug`; no `load`, `loadfile`, `dofile` or `string.dump`, so no
//! file, command or bytecode is reachable), and a `require` of its own that
//! finds the helper modules of the play folder's `lib/` (`require("lib.name")`) and the engine's
//! (`stp.team`, the team's frame), nothing else, and refuses a module that requires itself.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::{Arc, Mutex};

use mlua::{Lua, LuaOptions, StdLib, Table, Value};

/// The memory all plays of a team may hold, bytes.
pub const MEMORY_LIMIT: usize = 64 << 20;

/// A Lua state for plays: the safe libraries, the unsafe globals removed. (The memory limit
/// is checked by the playbook's instruction hook: mlua's own limit costs a third of a match's
/// instructions.)
pub fn sandbox() -> mlua::Result<Lua> {
    let libs = StdLib::STRING | StdLib::TABLE | StdLib::MATH | StdLib::UTF8;
    let lua = Lua::new_with(libs, LuaOptions::default())?;
    let globals = lua.globals();
    for name in ["load", "loadfile", "dofile", "loadstring", "collectgarbage"] {
        globals.raw_set(name, Value::Nil)?;
    }
    let string: Table = globals.get("string")?;
    string.raw_set("dump", Value::Nil)?;
    lua.load(include_str!("lua/string_guard.lua"))
        .set_name("@string_guard.lua (built in)")
        .call::<()>((MAX_PATTERN_STEPS, MAX_REP_BYTES))?;
    Ok(lua)
}

/// The most backtracking steps a string pattern may promise (subject length to the power of
/// its repetition items): about a second of the worst case.
const MAX_PATTERN_STEPS: f64 = 1e8;
/// The longest string `string.rep` makes, bytes.
const MAX_REP_BYTES: i64 = 1 << 20;

/// The engine's modules: name and source.
const BUILTIN: [(&str, &str); 1] = [("stp.team", include_str!("lua/team.lua"))];

/// Modules by name: chunk name (for errors) and source.
#[derive(Debug, Clone, Default)]
pub struct Modules {
    by_name: BTreeMap<String, (String, String)>,
}

impl Modules {
    /// The engine's modules.
    pub fn builtin() -> Modules {
        let mut m = Modules::default();
        for (name, source) in BUILTIN {
            m.by_name.insert(
                name.to_string(),
                (format!("{name} (built in)"), source.to_string()),
            );
        }
        m
    }

    /// Adds `lib/<stem>.lua` as `lib.<stem>`; `path` names it in errors.
    pub fn add_lib(&mut self, path: &Path, source: String) {
        if let Some(stem) = path.file_stem().and_then(|s| s.to_str()) {
            self.by_name
                .insert(format!("lib.{stem}"), (path.display().to_string(), source));
        }
    }

    /// Whether `path` is a helper module (a `.lua` file in a folder named `lib`).
    pub fn is_lib(path: &Path) -> bool {
        path.parent()
            .and_then(|p| p.file_name())
            .is_some_and(|n| n == "lib")
    }

    /// Defines `require`: these modules and nothing else, each run once (its value kept), a
    /// module that requires itself (directly or not) refused naming the chain.
    pub fn install(self, lua: &Lua) -> mlua::Result<()> {
        let modules = Arc::new(self.by_name);
        let loaded = lua.create_table()?;
        let loading: Arc<Mutex<Vec<String>>> = Arc::new(Mutex::new(Vec::new()));
        let loaded_key = lua.create_registry_value(loaded)?;
        let require = lua.create_function(move |lua, name: String| {
            let loaded: Table = lua.registry_value(&loaded_key)?;
            let done: Value = loaded.raw_get(name.as_str())?;
            if !done.is_nil() {
                return Ok(done);
            }
            let Some((chunk, source)) = modules.get(&name) else {
                let known: Vec<&str> = modules.keys().map(String::as_str).collect();
                return Err(mlua::Error::runtime(format!(
                    "no module '{name}' in the playbook (lib/*.lua) or the engine (known: {})",
                    known.join(", ")
                )));
            };
            {
                let mut chain = loading
                    .lock()
                    .map_err(|_| mlua::Error::runtime("require: poisoned"))?;
                if chain.contains(&name) {
                    return Err(mlua::Error::runtime(format!(
                        "require loop: {} -> {name}",
                        chain.join(" -> ")
                    )));
                }
                chain.push(name.clone());
            }
            let result = lua
                .load(source.as_str())
                .set_name(format!("@{chunk}"))
                .set_mode(mlua::ChunkMode::Text)
                .call::<Value>(name.as_str());
            if let Ok(mut chain) = loading.lock() {
                chain.retain(|n| n != &name);
            }
            let value = match result? {
                Value::Nil => Value::Boolean(true),
                v => v,
            };
            loaded.raw_set(name.as_str(), value.clone())?;
            Ok(value)
        })?;
        lua.globals().raw_set("require", require)?;
        Ok(())
    }
}
