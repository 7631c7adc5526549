//! The Lua host of the plays. A play is a Lua file in `plays/` that returns a table:
//!
//! ```lua
//! return {
//!   name = "defense",
//!   priority = 10,                               -- higher wins among applicable plays
//!   applicable = function(world) return world.game.state == "running" end,
//!   done = function(world) return false end,     -- optional
//!   roles = function(world)                      -- in priority order
//!     return { { role = "goalie" }, { role = "waiter", params = { at = { x = -2, y = 0, theta = 0 } } } }
//!   end,
//! }
//! ```
//!
//! Each frame the playbook keeps the current play while it is applicable and not done, else takes
//! the applicable play of highest priority, and asks it for its roles. A Lua error (syntax, run
//! time, a bad return value, or more than the instruction limit in one frame) is reported with
//! file and line and the frame keeps the last good roles, so a team never stops on a broken play.
//! `reload_changed` picks up edited files (a broken edit keeps the old version).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::SystemTime;

use mlua::{Function, HookTriggers, Lua, Table, Value as LuaValue, VmState};
use tracing::warn;

use crate::world::World;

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

/// Roles as the team takes them: name and RON parameters, in priority order.
pub type RoleList = Vec<(String, ron::Value)>;

pub struct Playbook {
    lua: Lua,
    plays: Vec<Play>,
    current: Option<usize>,
    instructions: Arc<AtomicU64>,
    limit: u64,
    errors: u64,
    /// `world.vars`: strings from the team's config.
    vars: std::collections::BTreeMap<String, String>,
}

fn lua_error(e: mlua::Error) -> PlayError {
    PlayError::Lua(e.to_string())
}

impl Playbook {
    /// Every `*.lua` file of `dir`, in name order.
    pub fn load_dir(dir: &Path) -> Result<Playbook, PlayError> {
        let entries = std::fs::read_dir(dir).map_err(|e| PlayError::File {
            path: dir.display().to_string(),
            detail: e.to_string(),
        })?;
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "lua"))
            .collect();
        paths.sort();
        let mut sources = Vec::new();
        for path in paths {
            let text = std::fs::read_to_string(&path).map_err(|e| PlayError::File {
                path: path.display().to_string(),
                detail: e.to_string(),
            })?;
            sources.push((path, text));
        }
        Playbook::from_sources(&sources)
    }

    /// Plays from `(path, source)` pairs (the path names them in errors).
    pub fn from_sources(sources: &[(PathBuf, String)]) -> Result<Playbook, PlayError> {
        let lua = Lua::new();
        let instructions = Arc::new(AtomicU64::new(0));
        let mut book = Playbook {
            lua,
            plays: Vec::new(),
            current: None,
            instructions,
            limit: DEFAULT_INSTRUCTION_LIMIT,
            errors: 0,
            vars: Default::default(),
        };
        book.install_hook().map_err(lua_error)?;
        for (path, source) in sources {
            let play = book.compile(path, source)?;
            book.plays.push(play);
        }
        Ok(book)
    }

    /// What plays read as `world.vars` (a table of strings).
    pub fn set_vars(&mut self, vars: std::collections::BTreeMap<String, String>) {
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
            move |_, _| {
                let used =
                    counter.fetch_add(HOOK_EVERY as u64, Ordering::Relaxed) + HOOK_EVERY as u64;
                if used > limit {
                    return Err(mlua::Error::runtime(format!(
                        "more than {limit} Lua instructions in one frame (an endless loop?)"
                    )));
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
        let priority: i64 = table
            .get::<Option<i64>>("priority")
            .ok()
            .flatten()
            .unwrap_or(0);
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

    /// Reloads every play file whose modification time changed. A file that fails keeps its old
    /// version; the errors are returned.
    pub fn reload_changed(&mut self) -> Vec<PlayError> {
        let mut errors = Vec::new();
        for i in 0..self.plays.len() {
            let path = self.plays[i].path.clone();
            let modified = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
            if modified == self.plays[i].modified {
                continue;
            }
            match std::fs::read_to_string(&path) {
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

    fn call_bool(&self, play: &Play, field: &str, world: &Table) -> Result<bool, PlayError> {
        let table: Table = self.lua.registry_value(&play.table).map_err(lua_error)?;
        match table.get::<Option<Function>>(field).map_err(lua_error)? {
            Some(f) => f.call::<bool>(world.clone()).map_err(lua_error),
            None => Ok(false),
        }
    }

    /// This frame's play and its roles.
    pub fn select(&mut self, world: &World) -> Result<(String, RoleList), PlayError> {
        self.instructions.store(0, Ordering::Relaxed);
        let result = self.select_inner(world);
        if result.is_err() {
            self.errors += 1;
        }
        result
    }

    fn select_inner(&mut self, world: &World) -> Result<(String, RoleList), PlayError> {
        let table = world_table(&self.lua, world).map_err(lua_error)?;
        let vars = self.lua.create_table().map_err(lua_error)?;
        for (k, v) in &self.vars {
            vars.set(k.as_str(), v.as_str()).map_err(lua_error)?;
        }
        table.set("vars", vars).map_err(lua_error)?;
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
        } else if !keep {
            self.current = None;
        }
        let Some(i) = self.current else {
            return Err(PlayError::NoneApplicable);
        };
        let play = &self.plays[i];
        let lua_play: Table = self.lua.registry_value(&play.table).map_err(lua_error)?;
        let roles: Function = lua_play.get("roles").map_err(lua_error)?;
        let list: Table = roles
            .call(table)
            .map_err(|e| PlayError::Lua(format!("{}: roles(): {e}", play.path.display())))?;
        let mut out = Vec::new();
        for entry in list.sequence_values::<Table>() {
            let entry = entry
                .map_err(|e| PlayError::Lua(format!("{}: roles(): {e}", play.path.display())))?;
            let role: String = entry.get("role").map_err(|_| {
                PlayError::Lua(format!(
                    "{}: roles(): an entry without a role name",
                    play.path.display()
                ))
            })?;
            let params = match entry.get::<LuaValue>("params").map_err(lua_error)? {
                LuaValue::Nil => ron::Value::Unit,
                v => lua_to_ron(&v)
                    .map_err(|e| PlayError::Lua(format!("{}: {role}: {e}", play.path.display())))?,
            };
            out.push((role, params));
        }
        Ok((play.name.clone(), out))
    }
}

/// A Lua value as a RON value (tables with keys 1..n are sequences, others maps).
pub fn lua_to_ron(value: &LuaValue) -> Result<ron::Value, String> {
    Ok(match value {
        LuaValue::Nil => ron::Value::Unit,
        LuaValue::Boolean(b) => ron::Value::Bool(*b),
        LuaValue::Integer(i) => ron::Value::Number(ron::value::Number::new(*i)),
        LuaValue::Number(n) => ron::Value::Number(ron::value::Number::new(*n)),
        LuaValue::String(s) => {
            ron::Value::String(s.to_str().map_err(|e| e.to_string())?.to_string())
        }
        LuaValue::Table(t) => {
            let len = t.raw_len();
            let pairs: Vec<(LuaValue, LuaValue)> = t
                .pairs()
                .collect::<Result<_, _>>()
                .map_err(|e| e.to_string())?;
            if len > 0 && pairs.len() == len {
                let mut seq = Vec::with_capacity(len);
                for i in 1..=len {
                    let v: LuaValue = t.raw_get(i).map_err(|e| e.to_string())?;
                    seq.push(lua_to_ron(&v)?);
                }
                ron::Value::Seq(seq)
            } else {
                let mut map = ron::Map::new();
                for (k, v) in pairs {
                    let key = match &k {
                        LuaValue::String(s) => {
                            ron::Value::String(s.to_str().map_err(|e| e.to_string())?.to_string())
                        }
                        other => lua_to_ron(other)?,
                    };
                    map.insert(key, lua_to_ron(&v)?);
                }
                ron::Value::Map(map)
            }
        }
        other => return Err(format!("a {} cannot be a parameter", other.type_name())),
    })
}

/// The game state from our side, as plays read it.
pub fn game_state_name(command: i8, ours: bool) -> &'static str {
    let side = |ours_name, theirs_name| if ours { ours_name } else { theirs_name };
    match command {
        0 => "halt",
        1 => "stop",
        2 | 3 => "running",
        4 | 5 => side("kickoff_ours", "kickoff_theirs"),
        6 | 7 => side("penalty_ours", "penalty_theirs"),
        8 | 9 => side("free_kick_ours", "free_kick_theirs"),
        10 | 11 => "timeout",
        12 | 13 => side("ball_placement_ours", "ball_placement_theirs"),
        _ => "halt",
    }
}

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
    // Which side a "_YELLOW" / "_BLUE" command favours: even codes are yellow's.
    let ours = (g.command % 2 == 0) == (world.color.wire() == 0);
    game.set("state", game_state_name(g.command, ours))?;
    game.set("command", g.command)?;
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
