//! `stp run SCRIPT.lua [ARGS...]`: experiment scripts in Lua. The script gets a global `stp`:
//!
//! - `stp.args`: the arguments after the script, as strings;
//! - `stp.match{ yellow=, blue=, minutes=, seed=, model=, realism= }`: plays a match (the fields
//!   are optional, with `stp match`'s defaults) and returns its report as a table;
//! - `stp.write_json(path, value)`: writes a table as JSON;
//! - `stp.read_json(path)`: reads JSON into a table;
//! - the training functions of `script_train`.
//!
//! Errors in the script, or from a call, stop it with the file and line.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use mlua::{Lua, LuaSerdeExt, Table, Value};

use crate::match_cmd::{play, MatchArgs};
use crate::sim_cmd::ModelArg;

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The Lua script.
    pub script: PathBuf,
    /// Stop the script after this many seconds of wall time (its Lua code; a match or a
    /// training it started finishes first).
    #[arg(long)]
    pub timeout: Option<f64>,
    /// Passed to the script as `stp.args`.
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    pub args: Vec<String>,
}

/// Ends the script's Lua code at `deadline` or on Ctrl-C, checked every 10,000 instructions.
fn install_limits(lua: &mlua::Lua, timeout: Option<f64>) -> Result<()> {
    let deadline = match timeout {
        Some(s) if s.is_finite() && s > 0.0 => Some(
            std::time::Instant::now()
                + std::time::Duration::try_from_secs_f64(s)
                    .map_err(|e| anyhow::anyhow!("--timeout {s}: {e}"))?,
        ),
        Some(s) => anyhow::bail!("--timeout {s}: must be a positive number of seconds"),
        None => None,
    };
    lua.set_hook(
        mlua::HookTriggers::new().every_nth_instruction(10_000),
        move |_, _| {
            if crate::interrupt::requested() {
                return Err(mlua::Error::runtime("interrupted (Ctrl-C)"));
            }
            if deadline.is_some_and(|d| std::time::Instant::now() >= d) {
                return Err(mlua::Error::runtime(format!(
                    "stopped after the --timeout of {} s",
                    timeout.unwrap_or_default()
                )));
            }
            Ok(mlua::VmState::Continue)
        },
    )
    .map_err(|e| anyhow::anyhow!("{e}"))
}

fn match_args(table: Option<Table>) -> mlua::Result<MatchArgs> {
    let mut args = MatchArgs {
        yellow: "configs/team_default.ron".into(),
        blue: "configs/team_default.ron".into(),
        minutes: 2.0,
        seed: 1,
        model: ModelArg::Wheels,
        realism: "realistic".into(),
        json: None,
        url: "memq://".into(),
        retransmit_ms: 20,
        ssl: false,
        robots: None,
        speed: 1.0,
        record: None,
        view: Default::default(),
    };
    let Some(t) = table else {
        return Ok(args);
    };
    if let Some(v) = t.get::<Option<String>>("yellow")? {
        args.yellow = v.into();
    }
    if let Some(v) = t.get::<Option<String>>("blue")? {
        args.blue = v.into();
    }
    if let Some(v) = t.get::<Option<f64>>("minutes")? {
        args.minutes = v;
    }
    if let Some(v) = t.get::<Option<u64>>("seed")? {
        args.seed = v;
    }
    if let Some(v) = t.get::<Option<String>>("model")? {
        args.model = v
            .parse::<sim::ModelKind>()
            .map_err(mlua::Error::runtime)?
            .into();
    }
    if let Some(v) = t.get::<Option<String>>("realism")? {
        args.realism = v;
    }
    if let Some(v) = t.get::<Option<String>>("record")? {
        args.record = Some(v.into());
    }
    if let Some(port) = t.get::<Option<u16>>("view")? {
        args.view.view = Some(port);
    }
    if let Some(v) = t.get::<Option<f64>>("speed")? {
        args.speed = crate::sim_cmd::parse_speed(&v.to_string())
            .map_err(|e| mlua::Error::runtime(format!("speed: {e}")))?;
    }
    if let Some(v) = t.get::<Option<String>>("robots")? {
        let counts = crate::sim_cmd::parse_robot_counts(&v)
            .map_err(|e| mlua::Error::runtime(format!("robots: {e}")))?;
        args.robots = Some(counts);
    }
    Ok(args)
}

/// A Lua state with the `stp` table.
pub fn host(script_args: &[String]) -> mlua::Result<Lua> {
    let lua = Lua::new();
    let stp = lua.create_table()?;
    stp.set("args", script_args.to_vec())?;
    stp.set(
        "match",
        lua.create_function(|lua, settings: Option<Table>| {
            let args = match_args(settings)?;
            let report = play(&args, false).map_err(|e| mlua::Error::runtime(format!("{e:#}")))?;
            lua.to_value(&report)
        })?,
    )?;
    stp.set(
        "move_trials",
        lua.create_function(|lua, settings: Table| {
            let model = settings
                .get::<Option<String>>("model")?
                .as_deref()
                .unwrap_or("wheels")
                .parse::<sim::ModelKind>()
                .map_err(mlua::Error::runtime)?;
            // The move as a skill command: its name and parameters (a placeholder target,
            // replaced by every trial's), read with serde so a misspelt option is refused.
            let skill = settings
                .get::<Option<String>>("skill")?
                .unwrap_or_else(|| "pd_move".into());
            let params = match settings.get::<Option<Table>>("params")? {
                Some(p) => p,
                None => lua.create_table()?,
            };
            if params.get::<Value>("target")?.is_nil() {
                let origin = lua.create_table()?;
                for axis in ["x", "y", "theta"] {
                    origin.set(axis, 0.0)?;
                }
                params.set("target", origin)?;
            }
            let entry = lua.create_table()?;
            entry.set("skill", skill.as_str())?;
            entry.set("params", params)?;
            let command: skills::SkillCommand = lua
                .from_value(Value::Table(entry))
                .map_err(|e| mlua::Error::runtime(format!("move_trials: skill {skill:?}: {e}")))?;
            let mut trial = train::trials::TrialSettings::new(
                command,
                model,
                &settings
                    .get::<Option<String>>("realism")?
                    .unwrap_or_else(|| "none".into()),
                match settings.get::<Option<usize>>("count")?.unwrap_or(20) {
                    n @ 1..=100_000 => n,
                    n => {
                        return Err(mlua::Error::runtime(format!(
                            "move_trials: count must lie in [1, 100000], is {n}"
                        )))
                    }
                },
                settings.get::<Option<u64>>("seed")?.unwrap_or(1),
            );
            trial.limit_s = settings.get::<Option<f64>>("limit_s")?.unwrap_or(8.0);
            let summary = train::trials::run_trials(&trial, &skills::registry())
                .map_err(|e| mlua::Error::runtime(e.to_string()))?;
            lua.to_value(&summary)
        })?,
    )?;
    stp.set(
        "write_json",
        lua.create_function(|lua, (path, value): (String, Value)| {
            let json: serde_json::Value = lua.from_value(value)?;
            let text = serde_json::to_string_pretty(&json).map_err(mlua::Error::external)?;
            crate::script::parent_dir(&path)?;
            std::fs::write(&path, text).map_err(|e| mlua::Error::runtime(format!("{path}: {e}")))
        })?,
    )?;
    stp.set(
        "read_json",
        lua.create_function(|lua, path: String| {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| mlua::Error::runtime(format!("{path}: {e}")))?;
            let json: serde_json::Value = serde_json::from_str(&text)
                .map_err(|e| mlua::Error::runtime(format!("{path}: {e}")))?;
            lua.to_value(&json)
        })?,
    )?;
    crate::script_train::install(&lua, &stp)?;
    crate::script_env::install(&lua, &stp)?;
    crate::script_vis::install(&lua)?;
    lua.globals().set("stp", stp)?;
    Ok(lua)
}

pub fn run(args: &RunArgs) -> Result<()> {
    let source = std::fs::read_to_string(&args.script)
        .with_context(|| format!("{}", args.script.display()))?;
    let lua = host(&args.args).map_err(|e| anyhow::anyhow!("{e}"))?;
    install_limits(&lua, args.timeout)?;
    let name = display(&args.script);
    lua.load(&source)
        .set_name(format!("@{name}"))
        .exec()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}

fn display(path: &Path) -> String {
    path.display().to_string()
}

/// Makes the folder a script writes `path` into (a script cannot make folders itself).
pub fn parent_dir(path: &str) -> mlua::Result<()> {
    match std::path::Path::new(path).parent() {
        Some(dir) if !dir.as_os_str().is_empty() => std::fs::create_dir_all(dir)
            .map_err(|e| mlua::Error::runtime(format!("{}: {e}", dir.display()))),
        _ => Ok(()),
    }
}
