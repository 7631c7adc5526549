//! The training part of the script API (`scripts/README.md`):
//!
//! - `stp.training_field{ robots=, model=, realism=, seed=, plays=, policy=, url=,
//!   reset_probability=, sample_period_s=, exploration= }`: a simulated field over LCM whose team trains;
//!   `field:collect(n [, max_sim_s])` returns samples and a stats table,
//!   `field:announce(path, version)` sends a new policy file to the team on `POLICY`;
//! - `stp.config([path])`: a training config as a table with `configs/train.ron`'s field names
//!   (default: `configs/train.ron`, or the built-in copy); a script changes it and hands it back
//!   as `config=` (a file name works too), read with serde: an unknown field is refused;
//! - `stp.reps(samples, { config=, iteration= })`: one REPS iteration; returns a policy
//!   (`policy:save(path)`) and a report (`eta`, `kl`, `converged`, `lambda`, `weights`);
//! - `stp.evaluate{ policy=, config= }`: the evaluation of section 5.3 (no `policy`:
//!   `pd_move`), a table;
//! - `stp.train{ config=, out= }`: the whole fast-path training
//!   (`stp train`): the per-iteration log as a list of tables, and the evaluation of the mean
//!   the first batch explored around (where learning started), and the law search's log (nil
//!   without one); with `url=` (and `team=`,
//!   `robots={...}`, `safety={x0, y0, x1, y1}`, `checkpoint=`, `resume=`, `sim_control=`,
//!   `stop_after=`) the same on an external field (`stp train --url`);
//! - `stp.compare{ moves=, seed=, policy=, skills={...}, matches=, minutes=, robot=,
//!   realism=, models={...} }`: what `stp compare` does, the report as a table;
//! - `stp.sample{ policy=, count=, config=, exploration= }`: samples
//!   from the in-process field (no policy: the noisy PD law), with stats;
//! - `stp.plot{ kind = "lines" | "bars", path=, title=, x_label=, y_label=, series= }`:
//!   a figure as `path.png` and `path.svg` (series: `{ name=, x={...}, y={...}, err={...} }`;
//!   bars: `{ name=, y=, err= }`);
//! - `stp.plot_policy{ policy=, samples=, weights=, action=, path=, title= }`: the policy's
//!   mean action over (dx, vx), the other state entries zero, with the samples as circles
//!   sized by weight (the paper's figs. 7-8).

use std::path::PathBuf;
use std::sync::Arc;

use mlua::{Lua, LuaSerdeExt, Table, UserData, UserDataMethods};
use train::TrainConfig;

use crate::collect::{FieldSettings, TrainingField};
use crate::script_config::{config_table, default_train_config, only, train_config};

/// `stp.train`'s external-field keys as `stp train`'s flags.
fn external_args(t: &Table) -> mlua::Result<crate::train_external::ExternalArgs> {
    let team = match t.get::<Option<String>>("team")?.as_deref() {
        None | Some("yellow") => crate::ai::ColorArg::Yellow,
        Some("blue") => crate::ai::ColorArg::Blue,
        Some(other) => {
            return Err(runtime(format!(
                "stp.train: team {other:?} is not yellow or blue"
            )))
        }
    };
    let safety = match t.get::<Option<Vec<f64>>>("safety")? {
        None => None,
        Some(v) => Some(
            crate::train_external::parse_rectangle(
                &v.iter().map(f64::to_string).collect::<Vec<_>>().join(","),
            )
            .map_err(|e| runtime(format!("stp.train: safety: {e}")))?,
        ),
    };
    Ok(crate::train_external::ExternalArgs {
        url: t.get("url")?,
        team,
        robots: t
            .get::<Option<Vec<u32>>>("robots")?
            .unwrap_or_else(|| vec![0]),
        safety,
        robot: None,
        checkpoint: t.get::<Option<String>>("checkpoint")?.map(PathBuf::from),
        resume: t.get::<Option<bool>>("resume")?.unwrap_or(false),
        no_sim_control: !t.get::<Option<bool>>("sim_control")?.unwrap_or(true),
        stop_after: t.get("stop_after")?,
    })
}

fn runtime(e: impl std::fmt::Display) -> mlua::Error {
    mlua::Error::runtime(e.to_string())
}

fn model(name: Option<String>, default: sim::ModelKind) -> mlua::Result<sim::ModelKind> {
    name.map_or(Ok(default), |n| n.parse().map_err(runtime))
}

struct LuaSamples(learn::Samples);
impl UserData for LuaSamples {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("count", |_, this, ()| Ok(this.0.len()));
        methods.add_method("mean_reward", |_, this, ()| {
            Ok(this.0.rewards.iter().sum::<f64>() / this.0.len().max(1) as f64)
        });
        // Sample i (1-based): state, action, reward, next state.
        methods.add_method("row", |_, this, i: usize| {
            let s = &this.0;
            if i == 0 || i > s.len() {
                return Err(runtime(format!("row {i} of {} samples", s.len())));
            }
            let k = i - 1;
            let state: Vec<f64> = (0..6).map(|j| s.states[(k, j)]).collect();
            let action: Vec<f64> = (0..3).map(|j| s.actions[(k, j)]).collect();
            let next: Vec<f64> = (0..6).map(|j| s.next_states[(k, j)]).collect();
            Ok((state, action, s.rewards[k], next))
        });
    }
}

pub struct LuaPolicy(pub learn::MultiGpPolicy);
impl UserData for LuaPolicy {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("save", |_, this, path: String| {
            crate::script::parent_dir(&path)?;
            learn::policy_file::save(&this.0, std::path::Path::new(&path)).map_err(runtime)
        });
        // The action the policy takes (its mean, limits applied) and the GP deviations at a
        // state of eq. 1 (6 numbers): what a script needs to draw or probe a policy.
        methods.add_method("action", |_, this, state: Vec<f64>| {
            let width = this.0.state_names.len();
            if state.len() != width || state.iter().any(|x| !x.is_finite()) {
                return Err(runtime(format!(
                    "policy:action needs {width} finite numbers, got {:?}",
                    state
                )));
            }
            let n = this.0.action_names.len();
            let (mut mean, mut std) = (vec![0.0; n], vec![0.0; n]);
            this.0
                .evaluator()
                .mean_and_std(&state, &mut mean, &mut std)
                .map_err(runtime)?;
            Ok((mean, std))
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
        "config",
        lua.create_function(|lua, path: Option<String>| {
            let config = match path {
                Some(p) => TrainConfig::load(std::path::Path::new(&p)).map_err(runtime)?,
                None => default_train_config()?,
            };
            config_table(lua, &config)
        })?,
    )?;
    stp.set(
        "training_field",
        lua.create_function(|_, t: Option<Table>| {
            let t = match t {
                Some(t) => t,
                None => return Err(runtime("stp.training_field needs a table")),
            };
            let mut vars = Vec::new();
            for key in ["reset_probability", "sample_period_s", "exploration"] {
                if let Some(v) = t.get::<Option<f64>>(key)? {
                    vars.push((key.to_string(), v));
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
                plays: t.get::<Option<String>>("plays")?.map(PathBuf::from),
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
            only(&t, "stp.reps", &["config", "iteration"])?;
            let config = train_config(lua, &t)?;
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
            report.set("eta", out.fit_weights.eta)?;
            report.set("kl", out.fit_weights.kl)?;
            report.set("converged", out.reps.converged)?;
            report.set("newton_iterations", out.reps.iterations)?;
            report.set("constraint_violation", out.reps.constraint_violation)?;
            report.set("dual", out.reps.dual)?;
            let alpha_norm = out.reps.alpha.iter().map(|a| a * a).sum::<f64>().sqrt();
            report.set("alpha_norm", alpha_norm)?;
            report.set("lambda", out.lambdas.clone())?;
            report.set("weights", out.fit_weights.relative.clone())?;
            Ok((LuaPolicy(out.policy), report))
        })?,
    )?;
    stp.set(
        "evaluate",
        lua.create_function(|lua, t: Option<Table>| {
            let t = t.unwrap_or(lua.create_table()?);
            only(&t, "stp.evaluate", &["config", "policy"])?;
            let config = train_config(lua, &t)?;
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
            only(
                &t,
                "stp.train",
                &[
                    "config",
                    "out",
                    "url",
                    "team",
                    "robots",
                    "safety",
                    "checkpoint",
                    "resume",
                    "sim_control",
                    "stop_after",
                ],
            )?;
            let config = train_config(lua, &t)?;
            let outcome = match t.get::<Option<String>>("url")? {
                None => train::run::train(&config, "stp.train (a script)", |_| {}, |_| {})
                    .map_err(runtime)?,
                Some(url) => {
                    let external = external_args(&t)?;
                    let out = t
                        .get::<Option<String>>("out")?
                        .unwrap_or_else(|| "target/train-move.ron".into());
                    crate::train_external::train_on_field(
                        &external,
                        &url,
                        &config,
                        "stp.train (a script, on an external field)",
                        std::path::Path::new(&out),
                        &|line| eprintln!("{line}"),
                        &|l| {
                            format!(
                                "law search {}: mean return {:.3}",
                                l.iteration, l.mean_candidate_return
                            )
                        },
                        |l| eprintln!("iteration {}: return {:.3}", l.iteration, l.eval_return),
                    )
                    .map_err(|e| runtime(format!("{e:#}")))?
                }
            };
            if let Some(out) = t.get::<Option<String>>("out")? {
                crate::script::parent_dir(&out)?;
                learn::policy_file::save(&outcome.best, std::path::Path::new(&out))
                    .map_err(runtime)?;
            }
            let mut prior = outcome.prior_reference;
            prior.moves.clear();
            let search = outcome.law_search.as_ref().map(|(log, _)| log);
            Ok((
                lua.to_value(&outcome.log)?,
                lua.to_value(&prior)?,
                lua.to_value(&search)?,
            ))
        })?,
    )?;
    stp.set(
        "compare",
        lua.create_function(|lua, t: Option<Table>| {
            let t = t.unwrap_or(lua.create_table()?);
            // `stp compare`'s defaults, what the table sets over them.
            let defaults = crate::compare_cmd::CompareArgs::defaults();
            let mut args = crate::compare_cmd::CompareArgs {
                moves: t.get::<Option<usize>>("moves")?.unwrap_or(defaults.moves),
                seed: t.get::<Option<u64>>("seed")?.unwrap_or(defaults.seed),
                policy: t
                    .get::<Option<String>>("policy")?
                    .map_or(defaults.policy, PathBuf::from),
                matches: t.get::<Option<u64>>("matches")?.unwrap_or(defaults.matches),
                minutes: t.get::<Option<f64>>("minutes")?.unwrap_or(defaults.minutes),
                robot: t.get::<Option<String>>("robot")?.map(PathBuf::from),
                realism: t
                    .get::<Option<String>>("realism")?
                    .unwrap_or(defaults.realism.clone()),
                ..defaults
            };
            if let Some(list) = t.get::<Option<Vec<String>>>("models")? {
                args.models = list
                    .iter()
                    .map(|m| {
                        m.parse::<sim::ModelKind>()
                            .map(Into::into)
                            .map_err(|e| runtime(format!("stp.compare: models: {e}")))
                    })
                    .collect::<mlua::Result<_>>()?;
            }
            if let Some(list) = t.get::<Option<Vec<String>>>("skills")? {
                args.skills = list
                    .iter()
                    .map(|s| s.parse::<skills::MoveSkill>().map_err(runtime))
                    .collect::<mlua::Result<_>>()?;
            }
            let report =
                crate::compare_cmd::compare(&args).map_err(|e| runtime(format!("{e:#}")))?;
            print!("{}", crate::compare_cmd::table(&report));
            lua.to_value(&report)
        })?,
    )?;
    stp.set(
        "sample",
        lua.create_function(|lua, t: Option<Table>| {
            let t = t.unwrap_or(lua.create_table()?);
            only(
                &t,
                "stp.sample",
                &["config", "count", "policy", "exploration"],
            )?;
            let config = train_config(lua, &t)?;
            let count: usize = t
                .get::<Option<usize>>("count")?
                .unwrap_or(config.samples_per_iteration);
            if !(1..=200_000).contains(&count) {
                return Err(runtime(format!(
                    "stp.sample: count must lie in [1, 200000], is {count}"
                )));
            }
            let mut field =
                train::field_robot::FieldRobot::new(config.model, &config.realism, config.seed)
                    .map_err(runtime)?;
            let mut rng = <rand_pcg::Pcg64Mcg as rand::SeedableRng>::seed_from_u64(config.seed);
            let policy = t.get::<Option<mlua::AnyUserData>>("policy")?;
            let shared = match &policy {
                Some(p) => Some(Arc::new(p.borrow::<LuaPolicy>()?.0.clone())),
                None => None,
            };
            let mut evaluator = shared.map(learn::SharedEvaluator::new);
            let mut behaviour = match evaluator.as_mut() {
                Some(e) => train::sampler::Behaviour::Policy {
                    evaluator: e,
                    noise_scale: t.get::<Option<f64>>("exploration")?.unwrap_or(1.0),
                },
                None => train::sampler::Behaviour::Noisy {
                    base: Some(train::config::pd_base(0.0)),
                    noise: config.initial_noise,
                },
            };
            let (samples, stats) = train::sampler::collect(
                &mut field,
                &mut behaviour,
                &config.sampling,
                &config.reward,
                count,
                &mut rng,
            )
            .map_err(runtime)?;
            Ok((LuaSamples(samples), lua.to_value(&stats)?))
        })?,
    )?;
    stp.set(
        "plot",
        lua.create_function(|_, t: Table| {
            let kind: String = t
                .get::<Option<String>>("kind")?
                .unwrap_or_else(|| "lines".into());
            let path: String = t.get("path")?;
            let title: String = t.get::<Option<String>>("title")?.unwrap_or_default();
            let x_label: String = t.get::<Option<String>>("x_label")?.unwrap_or_default();
            let y_label: String = t.get::<Option<String>>("y_label")?.unwrap_or_default();
            let series: Table = t.get("series")?;
            let stem = PathBuf::from(&path);
            let result = if kind == "bars" {
                let mut bars = Vec::new();
                for entry in series.sequence_values::<Table>() {
                    let e = entry?;
                    bars.push((
                        e.get::<String>("name")?,
                        e.get::<f64>("y")?,
                        e.get::<Option<f64>>("err")?.unwrap_or(0.0),
                    ));
                }
                crate::plots::bars(&stem, &title, &y_label, &bars)
            } else {
                let mut lines = Vec::new();
                for entry in series.sequence_values::<Table>() {
                    let e = entry?;
                    let x: Vec<f64> = e.get("x")?;
                    let y: Vec<f64> = e.get("y")?;
                    if x.len() != y.len() {
                        return Err(runtime(format!(
                            "{path}: a series has {} x and {} y",
                            x.len(),
                            y.len()
                        )));
                    }
                    lines.push(crate::plots::Series {
                        name: e.get::<Option<String>>("name")?.unwrap_or_default(),
                        x,
                        y,
                        err: e.get("err")?,
                    });
                }
                crate::plots::lines(&stem, &title, &x_label, &y_label, &lines)
            };
            result.map_err(|e| runtime(format!("{path}: {e:#}")))
        })?,
    )?;
    stp.set(
        "plot_policy",
        lua.create_function(|_, t: Table| {
            let path: String = t.get("path")?;
            let title: String = t.get::<Option<String>>("title")?.unwrap_or_default();
            let action: usize = t.get::<Option<usize>>("action")?.unwrap_or(1).clamp(1, 3) - 1;
            let policy = t.get::<mlua::AnyUserData>("policy")?;
            let policy = policy.borrow::<LuaPolicy>()?;
            let mut evaluator = policy.0.evaluator();
            let xs: Vec<f64> = (0..=40).map(|i| -2.0 + 0.1 * i as f64).collect();
            let vs: Vec<f64> = (0..=40).map(|i| -3.0 + 0.15 * i as f64).collect();
            let mut z = vec![vec![0.0; vs.len()]; xs.len()];
            let mut a = [0.0; 3];
            for (i, &x) in xs.iter().enumerate() {
                for (j, &v) in vs.iter().enumerate() {
                    evaluator
                        .mean(&[x, 0.0, 0.0, v, 0.0, 0.0], &mut a)
                        .map_err(runtime)?;
                    z[i][j] = a[action];
                }
            }
            let mut points = Vec::new();
            if let Some(samples) = t.get::<Option<mlua::AnyUserData>>("samples")? {
                let samples = samples.borrow::<LuaSamples>()?;
                let weights: Vec<f64> = t.get::<Option<Vec<f64>>>("weights")?.unwrap_or_default();
                for i in 0..samples.0.len() {
                    let (x, v) = (samples.0.states[(i, 0)], samples.0.states[(i, 3)]);
                    // Only samples near the plane drawn (other entries small).
                    let off = samples.0.states[(i, 1)].abs() + samples.0.states[(i, 4)].abs();
                    if off < 0.3 && (-2.0..=2.0).contains(&x) && (-3.0..=3.0).contains(&v) {
                        points.push((x, v, weights.get(i).copied().unwrap_or(1.0)));
                    }
                }
            }
            // The colour bar names the action drawn and its unit.
            let z_label = [
                "policy's vx (m/s)",
                "policy's vy (m/s)",
                "policy's omega (rad/s)",
            ][action];
            crate::plots::surface(
                &PathBuf::from(&path),
                &title,
                ("dx (m)", "vx (m/s)", z_label),
                (&xs, &vs, &z),
                &points,
            )
            .map_err(|e| runtime(format!("{path}: {e:#}")))
        })?,
    )?;
    Ok(())
}
