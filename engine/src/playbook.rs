//! The Lua host of the plays. A play is a Lua file in `plays/` that returns a table:
//!
//! ```lua
//! return {
//!   name = "defense",
//!   priority = 10,                               -- higher wins among applicable plays
//!   applicable = function(world) return world.game.state == "running" end,
//!   done = function(world) return false end,     -- optional
//!   enter = function(world) phase = "pass" end,  -- optional: when the play is chosen
//!   roles = function(world)                      -- in priority order
//!     return { { role = "goalie" }, { role = "waiter", params = { at = { x = -2, y = 0, theta = 0 } } } }
//!   end,
//! }
//! ```
//!
//! Each role entry is read with serde into the team's role spec type (`{ role = name, params =
//! { ... } }`, `params` optional; `nil` is an absent option): an unknown role or parameter is
//! refused there, naming the play's file and line.
//!
//! Each frame the playbook keeps the current play while it is applicable and not done, else takes
//! the applicable play of highest priority (calling its `enter`), and asks it for its roles. A
//! play keeps state between frames in its file's locals (the file runs once), reset in `enter`;
//! it can `require` helper modules (see `lua_modules`). A Lua error (syntax, run
//! time, a bad return value, or more than the instruction limit in one frame) is reported with
//! file and line and the frame keeps the last good roles, so a team never stops on a broken play.
//! `reload_changed` picks up edited files (a broken edit keeps the old version).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::SystemTime;

use mlua::{Function, HookTriggers, Lua, Table, Value as LuaValue, VmState};
use tracing::warn;

use crate::lua_modules::{Modules, MEMORY_LIMIT};
use crate::lua_world::world_table;
use crate::role::RoleSpec;
use crate::world::World;

/// Roles one play may give (a team has at most 11 robots; more would only cost time).
pub const MAX_ROLES: usize = 32;
/// How deep a role entry's tables may nest, and how many values it may hold in all.
const MAX_DEPTH: usize = 8;
const MAX_VALUES: usize = 1000;

/// Instructions one frame may run in Lua (all plays together).
pub const DEFAULT_INSTRUCTION_LIMIT: u64 = 2_000_000;
const HOOK_EVERY: u32 = 1000;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlayError {
    #[error("{0}")]
    Lua(String),
    #[error("{path}: {detail}")]
    File { path: String, detail: String },
    #[error("no play is applicable")]
    NoneApplicable,
}

struct Play {
    name: String,
    path: PathBuf,
    priority: i64,
    table: mlua::RegistryKey,
    modified: Option<SystemTime>,
}

/// The plays of a team whose roles are specs of type `R`.
pub struct Playbook<R> {
    lua: Lua,
    plays: Vec<Play>,
    current: Option<usize>,
    instructions: Arc<AtomicU64>,
    limit: u64,
    errors: u64,
    /// `world.vars`: numbers from the team's config.
    vars: std::collections::BTreeMap<String, f64>,
    /// `lua/entry_check.lua`: a role entry's keys, depth and size.
    entry_check: Function,
    /// `lua/world.lua`: builds the world table plays read.
    world_builder: Function,
    /// The folder the plays came from (for plays added while running), and the new files that
    /// failed, with the modification time they failed at (reported once per version).
    dir: Option<PathBuf>,
    failed_new: std::collections::BTreeMap<PathBuf, Option<SystemTime>>,
    /// What the plays drew with `vis` since the team last took it.
    drawing: crate::lua_vis::VisBuffer,
    roles: std::marker::PhantomData<fn() -> R>,
}

fn lua_error(e: mlua::Error) -> PlayError {
    PlayError::Lua(e.to_string())
}

impl<R: RoleSpec> Playbook<R> {
    /// Every `*.lua` file of `dir` as a play, in name order, and every `*.lua` of `dir/lib` as a
    /// helper module the plays can `require`.
    pub fn load_dir(dir: &Path) -> Result<Playbook<R>, PlayError> {
        let lua_files = |dir: &Path| -> Result<Vec<PathBuf>, PlayError> {
            let entries = std::fs::read_dir(dir).map_err(|e| PlayError::File {
                path: dir.display().to_string(),
                detail: e.to_string(),
            })?;
            Ok(entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "lua"))
                .collect())
        };
        let mut paths = lua_files(dir)?;
        let lib = dir.join("lib");
        if lib.is_dir() {
            paths.extend(lua_files(&lib)?);
        }
        paths.sort();
        let mut sources = Vec::new();
        for path in paths {
            let text = std::fs::read_to_string(&path).map_err(|e| PlayError::File {
                path: path.display().to_string(),
                detail: e.to_string(),
            })?;
            sources.push((path, text));
        }
        let mut book = Playbook::from_sources(&sources)?;
        book.dir = Some(dir.to_path_buf());
        Ok(book)
    }

    /// Plays from `(path, source)` pairs (the path names them in errors); a source whose path
    /// is in a folder `lib` is a helper module (`require("lib.<name>")`), not a play.
    pub fn from_sources(sources: &[(PathBuf, String)]) -> Result<Playbook<R>, PlayError> {
        let lua = crate::lua_modules::sandbox().map_err(lua_error)?;
        let mut modules = Modules::builtin();
        for (path, source) in sources.iter().filter(|(p, _)| Modules::is_lib(p)) {
            modules.add_lib(path, source.clone());
        }
        modules.install(&lua).map_err(lua_error)?;
        let check: Function = lua
            .load(include_str!("lua/entry_check.lua"))
            .set_name("@entry_check.lua (built in)")
            .call((MAX_DEPTH, MAX_VALUES))
            .map_err(lua_error)?;
        let world_builder = crate::lua_world::builder(&lua).map_err(lua_error)?;
        let drawing = crate::lua_vis::install(&lua).map_err(lua_error)?;
        let instructions = Arc::new(AtomicU64::new(0));
        let mut book = Playbook {
            lua,
            plays: Vec::new(),
            current: None,
            instructions,
            limit: DEFAULT_INSTRUCTION_LIMIT,
            errors: 0,
            vars: Default::default(),
            entry_check: check,
            world_builder,
            dir: None,
            failed_new: Default::default(),
            drawing,
            roles: std::marker::PhantomData,
        };
        book.install_hook().map_err(lua_error)?;
        for (path, source) in sources.iter().filter(|(p, _)| !Modules::is_lib(p)) {
            let play = book.compile(path, source)?;
            book.plays.push(play);
        }
        Ok(book)
    }

    /// What the plays drew (Lua's `vis`) since the last call.
    pub fn take_drawing(&mut self) -> crate::draw::Drawing {
        crate::lua_vis::take(&self.drawing)
    }

    /// What plays read as `world.vars` (a table of numbers).
    pub fn set_vars(&mut self, vars: std::collections::BTreeMap<String, f64>) {
        self.vars = vars;
    }

    /// Sets the instructions one frame may run.
    pub fn set_instruction_limit(&mut self, limit: u64) {
        self.limit = limit;
        // The hook reads the limit when installed.
        if let Err(e) = self.install_hook() {
            warn!("playbook: {e}");
        }
    }

    fn install_hook(&self) -> mlua::Result<()> {
        let counter = self.instructions.clone();
        let limit = self.limit;
        self.lua.set_hook(
            HookTriggers::new().every_nth_instruction(HOOK_EVERY),
            move |lua, _| {
                let used =
                    counter.fetch_add(HOOK_EVERY as u64, Ordering::Relaxed) + HOOK_EVERY as u64;
                if used > limit {
                    return Err(mlua::Error::runtime(format!(
                        "more than {limit} Lua instructions in one frame (an endless loop?)"
                    )));
                }
                if lua.used_memory() > MEMORY_LIMIT {
                    lua.gc_collect()?;
                    if lua.used_memory() > MEMORY_LIMIT {
                        return Err(mlua::Error::runtime(format!(
                            "the plays hold more than {} MB",
                            MEMORY_LIMIT >> 20
                        )));
                    }
                }
                Ok(VmState::Continue)
            },
        )
    }

    fn compile(&self, path: &Path, source: &str) -> Result<Play, PlayError> {
        let name_of_file = path.display().to_string();
        self.instructions.store(0, Ordering::Relaxed);
        let table: Table = self
            .lua
            .load(source)
            .set_name(format!("@{name_of_file}"))
            .set_mode(mlua::ChunkMode::Text)
            .eval()
            .map_err(|e| PlayError::File {
                path: name_of_file.clone(),
                detail: e.to_string(),
            })?;
        let missing = |what: &str| PlayError::File {
            path: name_of_file.clone(),
            detail: format!("the returned table has no {what}"),
        };
        let name: String = table.get("name").map_err(|_| missing("name (a string)"))?;
        let _: Function = table
            .get("applicable")
            .map_err(|_| missing("applicable (a function)"))?;
        let _: Function = table
            .get("roles")
            .map_err(|_| missing("roles (a function)"))?;
        // An integer, or none (0); a fraction, NaN or a string is refused, not read as 0.
        let priority: i64 = match table.get::<LuaValue>("priority").map_err(lua_error)? {
            LuaValue::Nil => 0,
            LuaValue::Integer(p) => p,
            LuaValue::Number(p) if p.fract() == 0.0 && p.abs() < 1e15 => p as i64,
            other => {
                return Err(PlayError::File {
                    path: name_of_file.clone(),
                    detail: format!(
                        "priority must be an integer, is {}",
                        match other {
                            LuaValue::Number(p) => p.to_string(),
                            v => v.type_name().to_string(),
                        }
                    ),
                })
            }
        };
        let table = self.lua.create_registry_value(table).map_err(lua_error)?;
        Ok(Play {
            name,
            path: path.to_path_buf(),
            priority,
            table,
            modified: std::fs::metadata(path).and_then(|m| m.modified()).ok(),
        })
    }

    pub fn play_names(&self) -> Vec<&str> {
        self.plays.iter().map(|p| p.name.as_str()).collect()
    }

    /// Lua errors so far.
    pub fn errors(&self) -> u64 {
        self.errors
    }

    /// Reloads every play file whose modification time changed, drops the plays whose file
    /// was deleted and loads the play files added to the folder. A file that fails keeps its
    /// old version (a new one stays out); the errors are returned, each once.
    pub fn reload_changed(&mut self) -> Vec<PlayError> {
        let mut errors = Vec::new();
        // Deleted: the play leaves the playbook (said once).
        let mut i = 0;
        while i < self.plays.len() {
            if self.plays[i].path.exists() {
                i += 1;
                continue;
            }
            let gone = self.plays.remove(i);
            errors.push(PlayError::File {
                path: gone.path.display().to_string(),
                detail: format!("deleted; play {} removed", gone.name),
            });
            self.current = match self.current {
                Some(c) if c == i => None,
                Some(c) if c > i => Some(c - 1),
                other => other,
            };
        }
        errors.extend(self.load_added());
        for i in 0..self.plays.len() {
            let path = self.plays[i].path.clone();
            let modified = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
            if modified == self.plays[i].modified {
                continue;
            }
            match vocab::read_config_file(&path) {
                Ok(source) => match self.compile(&path, &source) {
                    Ok(play) => self.plays[i] = play,
                    Err(e) => {
                        self.plays[i].modified = modified;
                        errors.push(e);
                    }
                },
                Err(e) => errors.push(PlayError::File {
                    path: path.display().to_string(),
                    detail: e.to_string(),
                }),
            }
        }
        errors
    }

    /// Plays added to the folder since it was loaded (helper modules in `lib/` are read at
    /// start only).
    fn load_added(&mut self) -> Vec<PlayError> {
        let Some(dir) = self.dir.clone() else {
            return Vec::new();
        };
        let Ok(entries) = std::fs::read_dir(&dir) else {
            return Vec::new();
        };
        let mut added: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "lua"))
            .filter(|p| !self.plays.iter().any(|play| &play.path == p))
            .collect();
        added.sort();
        let mut errors = Vec::new();
        for path in added {
            let modified = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
            if self.failed_new.get(&path) == Some(&modified) {
                continue;
            }
            let loaded = vocab::read_config_file(&path)
                .map_err(|e| PlayError::File {
                    path: path.display().to_string(),
                    detail: e.to_string(),
                })
                .and_then(|source| self.compile(&path, &source));
            match loaded {
                Ok(play) => {
                    self.failed_new.remove(&path);
                    self.plays.push(play);
                }
                Err(e) => {
                    self.failed_new.insert(path, modified);
                    errors.push(e);
                }
            }
        }
        errors
    }

    fn call_bool(&self, play: &Play, field: &str, world: &Table) -> Result<bool, PlayError> {
        let table: Table = self.lua.registry_value(&play.table).map_err(lua_error)?;
        match table.get::<Option<Function>>(field).map_err(lua_error)? {
            Some(f) => f.call::<bool>(world.clone()).map_err(lua_error),
            None => Ok(false),
        }
    }

    /// This frame's play and its roles.
    pub fn select(&mut self, world: &World) -> Result<(String, Vec<R>), PlayError> {
        self.instructions.store(0, Ordering::Relaxed);
        let result = self.select_inner(world);
        if result.is_err() {
            self.errors += 1;
        }
        result
    }

    fn select_inner(&mut self, world: &World) -> Result<(String, Vec<R>), PlayError> {
        let table = world_table(&self.lua, &self.world_builder, world).map_err(lua_error)?;
        let vars = self.lua.create_table().map_err(lua_error)?;
        for (k, v) in &self.vars {
            vars.raw_set(k.as_str(), *v).map_err(lua_error)?;
        }
        table.raw_set("vars", vars).map_err(lua_error)?;
        // The current play goes on while it applies and is not done, unless a play of higher
        // priority applies (priorities preempt: a restart interrupts whatever runs).
        let keep = match self.current {
            Some(i) => {
                let play = &self.plays[i];
                self.call_bool(play, "applicable", &table)?
                    && !self.call_bool(play, "done", &table)?
            }
            None => false,
        };
        let floor = match (keep, self.current) {
            (true, Some(i)) => Some(self.plays[i].priority),
            _ => None,
        };
        let mut best: Option<usize> = None;
        for (i, play) in self.plays.iter().enumerate() {
            if Some(i) == self.current && keep {
                continue;
            }
            let better = best.map_or(floor.is_none_or(|f| play.priority > f), |b| {
                play.priority > self.plays[b].priority
            });
            if better && self.call_bool(play, "applicable", &table)? {
                best = Some(i);
            }
        }
        if best.is_some() {
            self.current = best;
            // A play that keeps state between frames starts it afresh here.
            if let Some(i) = best {
                let play: Table = self
                    .lua
                    .registry_value(&self.plays[i].table)
                    .map_err(lua_error)?;
                if let Some(enter) = play.get::<Option<Function>>("enter").map_err(lua_error)? {
                    enter.call::<()>(table.clone()).map_err(|e| {
                        PlayError::Lua(format!("{}: enter(): {e}", self.plays[i].path.display()))
                    })?;
                }
            }
        } else if !keep {
            self.current = None;
        }
        let Some(i) = self.current else {
            return Err(PlayError::NoneApplicable);
        };
        let play = &self.plays[i];
        let lua_play: Table = self.lua.registry_value(&play.table).map_err(lua_error)?;
        let roles: Function = lua_play.get("roles").map_err(lua_error)?;
        // Errors name the file and the line where `roles` is defined.
        let at = format!(
            "{}:{}",
            play.path.display(),
            roles.info().line_defined.unwrap_or(0)
        );
        let list: Table = roles
            .call(table)
            .map_err(|e| PlayError::Lua(format!("{at}: roles(): {e}")))?;
        let count = list.raw_len();
        if count > MAX_ROLES {
            return Err(PlayError::Lua(format!(
                "{at}: roles(): {count} roles; a play gives at most {MAX_ROLES}"
            )));
        }
        let mut out = Vec::new();
        for (i, entry) in list.sequence_values::<Table>().enumerate() {
            let entry = entry.map_err(|e| PlayError::Lua(format!("{at}: roles(): {e}")))?;
            out.push(self.role_spec(&entry).map_err(|e| {
                let name = entry.get::<Option<String>>("role").ok().flatten();
                PlayError::Lua(format!(
                    "{at}: roles(): entry {} ({}): {e}",
                    i + 1,
                    name.map_or("no role name".to_string(), |n| format!("role {n:?}"))
                ))
            })?);
        }
        Ok((play.name.clone(), out))
    }

    /// One `{ role = name, params = { ... } }` entry as a spec (no `params`: an empty table).
    fn role_spec(&self, entry: &Table) -> mlua::Result<R> {
        if let Some(why) = self.entry_check.call::<Option<String>>(entry.clone())? {
            return Err(mlua::Error::runtime(why));
        }
        crate::role_entry::read(&self.lua, entry)
    }
}
