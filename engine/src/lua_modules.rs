//! `require` for plays: the helper modules of the play folder's `lib/` (`require("lib.name")`)
//! and the engine's own (`stp.team`, the team's frame). Nothing else is found: the file and C
//! searchers are removed, so a play loads no code from the machine it runs on.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use mlua::{Lua, Table, Value};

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

    /// Makes `require` find these modules and nothing else.
    pub fn install(self, lua: &Lua) -> mlua::Result<()> {
        let package: Table = lua.globals().get("package")?;
        let searchers: Table = package.get("searchers")?;
        // Keep the preload searcher (package.preload), replace the rest with ours.
        let preload: Value = searchers.get(1)?;
        let ours = lua.create_table()?;
        ours.set(1, preload)?;
        let modules = Arc::new(self.by_name);
        let search = lua.create_function(move |lua, name: String| match modules.get(&name) {
            Some((chunk, source)) => {
                let loader = lua.load(source.as_str()).set_name(format!("@{chunk}"));
                Ok((
                    Value::Function(loader.into_function()?),
                    Value::String(lua.create_string(chunk)?),
                ))
            }
            None => {
                let known: Vec<&str> = modules.keys().map(String::as_str).collect();
                let why = format!(
                    "\n\tno module '{name}' in the playbook (lib/*.lua) or the engine (known: {})",
                    known.join(", ")
                );
                Ok((Value::String(lua.create_string(why)?), Value::Nil))
            }
        })?;
        ours.set(2, search)?;
        package.set("searchers", ours)?;
        package.set("path", "")?;
        package.set("cpath", "")?;
        Ok(())
    }
}
