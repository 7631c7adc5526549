//! The move task and policy files in scripts (`scripts/README.md`), the same environment as the
//! Python package's `stp.MoveEnv` (`train::gym`):
//!
//! - `stp.move_env{ config=, model=, realism=, robot=, reset_probability=, sample_period_s=,
//!   max_episode_s=, seed= }`: one robot going to random targets; `env:reset([seed])` returns
//!   the observation (6 numbers), `env:step({vx, vy, omega})` returns the observation, the
//!   reward and why the episode ended (nil while it goes on: "new_target", "border",
//!   "time_limit"); `env:target()`, `env:truth()`, `env:time()`;
//! - `stp.load_policy(path)`: a policy file, checked; `policy:action(state)` as for `stp.reps`.

use mlua::{Lua, Table, UserData, UserDataMethods};
use train::gym::{MoveEnv, MoveEnvConfig, TaskChanges};

use crate::script_config::{only, train_config};

fn runtime(e: impl std::fmt::Display) -> mlua::Error {
    mlua::Error::runtime(e.to_string())
}

struct LuaMoveEnv(MoveEnv);

impl UserData for LuaMoveEnv {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method_mut("reset", |_, this, seed: Option<u64>| {
            Ok(this.0.reset(seed).map_err(runtime)?.to_vec())
        });
        methods.add_method_mut("step", |_, this, action: Vec<f64>| {
            let action: [f64; 3] = action.as_slice().try_into().map_err(|_| {
                runtime(format!(
                    "env:step needs 3 numbers (vx, vy, omega), got {}",
                    action.len()
                ))
            })?;
            let step = this.0.step(action);
            Ok((
                step.observation.to_vec(),
                step.reward,
                step.end.map(|e| e.name()),
            ))
        });
        methods.add_method("target", |_, this, ()| Ok(this.0.target().to_vec()));
        methods.add_method("truth", |_, this, ()| Ok(this.0.truth().to_vec()));
        methods.add_method("time", |_, this, ()| Ok(this.0.time()));
    }
}

pub fn install(lua: &Lua, stp: &Table) -> mlua::Result<()> {
    stp.set(
        "move_env",
        lua.create_function(|lua, t: Option<Table>| {
            let t = t.unwrap_or(lua.create_table()?);
            let mut known = train::gym::TASK_OPTIONS.to_vec();
            known.push("seed");
            only(&t, "stp.move_env", &known)?;
            let config = train_config(lua, &t)?;
            let changes = TaskChanges {
                model: t
                    .get::<Option<String>>("model")?
                    .map(|m| m.parse())
                    .transpose()
                    .map_err(runtime)?,
                realism: t.get("realism")?,
                robot: t
                    .get::<Option<String>>("robot")?
                    .map(std::path::PathBuf::from),
                reset_probability: t.get("reset_probability")?,
                sample_period_s: t.get("sample_period_s")?,
                max_episode_s: t.get("max_episode_s")?,
            };
            let task = MoveEnvConfig::from_train(&config)
                .and_then(|task| task.changed(&changes))
                .map_err(runtime)?;
            let seed = t.get::<Option<u64>>("seed")?.unwrap_or(0);
            Ok(LuaMoveEnv(MoveEnv::new(task, seed).map_err(runtime)?))
        })?,
    )?;
    stp.set(
        "load_policy",
        lua.create_function(|_, path: String| {
            let policy = learn::policy_file::load(
                std::path::Path::new(&path),
                &learn::policy_file::Expected::default(),
            )
            .map_err(runtime)?;
            Ok(crate::script_train::LuaPolicy(policy))
        })?,
    )?;
    Ok(())
}
