//! The training part of the script API (`scripts/README.md`):
//!
//! - `stp.training_field{ robots=, model=, realism=, seed=, plays=, policy=, url=,
//!   reset_probability=, exploration= }`: a simulated field over LCM whose team trains;
//!   `field:collect(n [, max_sim_s])` returns samples and a stats table,
//!   `field:announce(path, version)` sends a new policy file to the team on `POLICY`;
//! - `stp.reps(samples, { config=, iteration=, seed= })`: one REPS iteration, returns a policy
//!   (`policy.eta`, `.kl`, `.lambda`, `policy:save(path)`);
//! - `stp.evaluate{ policy=, config=, model=, realism=, rollouts=, seconds=, seed= }`: the
//!   evaluation of section 5.3 (no `policy`: `pd_move`), a table;
//! - `stp.train{ config=, out=, iterations=, seed= }`: the whole fast-path training
//!   (`stp train`), the per-iteration log as a list of tables.

use std::path::PathBuf;
use std::sync::Arc;

use mlua::{Lua, LuaSerdeExt, Table, UserData, UserDataMethods};
use train::TrainConfig;

use crate::collect::{FieldSettings, TrainingField};

fn runtime(e: impl std::fmt::Display) -> mlua::Error {
    mlua::Error::runtime(e.to_string())
}

fn model(name: Option<String>, default: sim::ModelKind) -> mlua::Result<sim::ModelKind> {
    match name.as_deref() {
        None => Ok(default),
        Some("ideal") => Ok(sim::ModelKind::Ideal),
        Some("wheels") => Ok(sim::ModelKind::Wheels),
        Some(other) => Err(runtime(format!("model {other:?} (ideal or wheels)"))),
    }
}

/// `configs/train.ron` (or the file named) with a table's overrides.
fn train_config(t: &Table) -> mlua::Result<TrainConfig> {
    let path: String = t
        .get::<Option<String>>("config")?
        .unwrap_or_else(|| "configs/train.ron".into());
    let mut c = TrainConfig::load(std::path::Path::new(&path)).map_err(runtime)?;
    c.model = model(t.get("model")?, c.model)?;
    if let Some(r) = t.get::<Option<String>>("realism")? {
        c.realism = r;
    }
    if let Some(s) = t.get::<Option<u64>>("seed")? {
        c.seed = s;
    }
    if let Some(n) = t.get::<Option<u32>>("iterations")? {
        c.iterations = n;
    }
    if let Some(n) = t.get::<Option<usize>>("rollouts")? {
        c.evaluation.rollouts = n;
    }
    if let Some(s) = t.get::<Option<f64>>("seconds")? {
        c.evaluation.seconds = s;
    }
    c.check().map_err(|e| runtime(format!("{path}: {e}")))?;
    Ok(c)
}

struct LuaSamples(learn::Samples);
impl UserData for LuaSamples {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("count", |_, this, ()| Ok(this.0.len()));
        methods.add_method("mean_reward", |_, this, ()| {
            Ok(this.0.rewards.iter().sum::<f64>() / this.0.len().max(1) as f64)
        });
    }
}

struct LuaPolicy(learn::MultiGpPolicy);
impl UserData for LuaPolicy {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("save", |_, this, path: String| {
            learn::policy_file::save(&this.0, std::path::Path::new(&path)).map_err(runtime)
        });
    }
}

struct LuaField(TrainingField);
impl UserData for LuaField {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method_mut(
            "collect",
            |lua, this, (count, max_s): (usize, Option<f64>)| {
                let (samples, stats) = this
                    .0
                    .collect(count, max_s.unwrap_or(600.0))
                    .map_err(|e| runtime(format!("{e:#}")))?;
                Ok((LuaSamples(samples), lua.to_value(&stats)?))
            },
        );
        methods.add_method_mut("announce", |_, this, (path, version): (String, i64)| {
            this.0
                .announce(std::path::Path::new(&path), version)
                .map_err(|e| runtime(format!("{e:#}")))
        });
    }
}

pub fn install(lua: &Lua, stp: &Table) -> mlua::Result<()> {
    stp.set(
        "training_field",
        lua.create_function(|_, t: Option<Table>| {
            let t = match t {
                Some(t) => t,
                None => return Err(runtime("stp.training_field needs a table")),
            };
            let mut vars = Vec::new();
            for key in ["reset_probability", "exploration"] {
                if let Some(v) = t.get::<Option<f64>>(key)? {
                    vars.push((key.to_string(), v.to_string()));
                }
            }
            let settings = FieldSettings {
                url: t
                    .get::<Option<String>>("url")?
                    .unwrap_or_else(|| "memq://".into()),
                robots: t.get::<Option<u32>>("robots")?.unwrap_or(3).clamp(1, 16),
                model: model(t.get("model")?, sim::ModelKind::Wheels)?,
                realism: t
                    .get::<Option<String>>("realism")?
                    .unwrap_or_else(|| "realistic".into()),
                seed: t.get::<Option<u64>>("seed")?.unwrap_or(1),
                plays: t
                    .get::<Option<String>>("plays")?
                    .map_or_else(|| PathBuf::from("plays"), PathBuf::from),
                policy: t.get::<Option<String>>("policy")?.map(PathBuf::from),
                vars,
            };
            TrainingField::new(&settings)
                .map(LuaField)
                .map_err(|e| runtime(format!("{e:#}")))
        })?,
    )?;
    stp.set(
        "reps",
        lua.create_function(|lua, (samples, t): (mlua::AnyUserData, Option<Table>)| {
            let t = t.unwrap_or(lua.create_table()?);
            let config = train_config(&t)?;
            let iteration: u32 = t.get::<Option<u32>>("iteration")?.unwrap_or(0);
            let samples = samples.borrow::<LuaSamples>()?;
            let out = learn::reps_iteration(
                &samples.0,
                &train::run::iteration_config(&config),
                iteration,
                config.seed,
                "stp.reps (a script)",
            )
            .map_err(runtime)?;
            let report = lua.create_table()?;
            report.set("eta", out.reps.eta)?;
            report.set("kl", out.reps.kl)?;
            report.set("converged", out.reps.converged)?;
            report.set("lambda", out.lambdas.clone())?;
            Ok((LuaPolicy(out.policy), report))
        })?,
    )?;
    stp.set(
        "evaluate",
        lua.create_function(|lua, t: Option<Table>| {
            let t = t.unwrap_or(lua.create_table()?);
            let config = train_config(&t)?;
            let policy = match t.get::<Option<String>>("policy")? {
                Some(path) => Some(Arc::new(
                    learn::policy_file::load(
                        std::path::Path::new(&path),
                        &learn::policy_file::Expected::default(),
                    )
                    .map_err(runtime)?,
                )),
                None => None,
            };
            let mut summary = train::run::evaluate(&config, policy).map_err(runtime)?;
            summary.moves.clear();
            lua.to_value(&summary)
        })?,
    )?;
    stp.set(
        "train",
        lua.create_function(|lua, t: Option<Table>| {
            let t = t.unwrap_or(lua.create_table()?);
            let config = train_config(&t)?;
            let outcome =
                train::run::train(&config, "stp.train (a script)", |_| {}).map_err(runtime)?;
            if let Some(out) = t.get::<Option<String>>("out")? {
                learn::policy_file::save(&outcome.best, std::path::Path::new(&out))
                    .map_err(runtime)?;
            }
            lua.to_value(&outcome.log)
        })?,
    )?;
    Ok(())
}
