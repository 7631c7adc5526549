//! `stp train --url`: the training on an external field (`train::external`): the flags that
//! say which field, team, robots and safety rectangle, the checkpoint after every iteration
//! and `--resume` from it, and the progress with an estimate of the time left.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use clap::Args;
use engine::geometry::Vec2;
use train::checkpoint::{Checkpoints, TrainState};
use train::external::{ExternalField, ExternalSettings};
use train::harness::Area;
use train::TrainConfig;

use crate::ai::ColorArg;

#[derive(Debug, Clone, Args)]
pub struct ExternalArgs {
    /// Train on the field at this LCM URL (`stp sim` in another process, a bridge, a real
    /// field) instead of in process.
    #[arg(long)]
    pub url: Option<String>,
    /// The team the trainer plays on that field.
    #[arg(long, value_enum, default_value = "yellow")]
    pub team: ColorArg,
    /// The robots it trains with, by id (each gets a lane of the safety rectangle).
    #[arg(long, value_delimiter = ',', default_value = "0")]
    pub robots: Vec<u32>,
    /// Where the robots may drive, `X0,Y0,X1,Y1` in m (default: the field inside 0.3 m of its
    /// lines). Leaving it stops a robot and ends its episode.
    #[arg(long, value_name = "X0,Y0,X1,Y1", value_parser = parse_rectangle)]
    pub safety: Option<Area>,
    /// The robot's spec (RON, `configs/robot.ron`'s form; default: the built-in robot).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// The checkpoint written after every iteration (default: beside --out).
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Go on from the checkpoint instead of starting again.
    #[arg(long)]
    pub resume: bool,
    /// Never send SIM_CONTROL (no teleports, no resets): robots drive to their starts.
    #[arg(long)]
    pub no_sim_control: bool,
    /// Stop after this many iterations of the correction stage in this run (the checkpoint
    /// keeps the rest for --resume).
    #[arg(long)]
    pub stop_after: Option<u32>,
}

/// `X0,Y0,X1,Y1` as a rectangle.
pub fn parse_rectangle(text: &str) -> Result<Area, String> {
    let v: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|e| format!("{p:?}: {e}")))
        .collect::<Result<_, _>>()?;
    let [x0, y0, x1, y1] = v[..] else {
        return Err(format!("{text:?}: four numbers X0,Y0,X1,Y1"));
    };
    if !v.iter().all(|x| x.is_finite()) || x1 <= x0 || y1 <= y0 {
        return Err(format!("{text:?}: X0 < X1 and Y0 < Y1, all finite"));
    }
    Ok(Area {
        centre: Vec2::new((x0 + x1) / 2.0, (y0 + y1) / 2.0),
        half: ((x1 - x0) / 2.0, (y1 - y0) / 2.0),
    })
}

/// The field's playing area inside `margin`.
fn field_area(field: &vocab::FieldConfig, margin: f64) -> Area {
    Area {
        centre: Vec2::zeros(),
        half: (field.length / 2.0 - margin, field.width / 2.0 - margin),
    }
}

/// What the external training says as it goes: each line, and the time left.
pub struct Eta {
    started: Instant,
    units_done: u32,
    units_total: u32,
}

impl Eta {
    pub fn new(units_total: u32, units_done: u32) -> Eta {
        Eta {
            started: Instant::now(),
            units_done,
            units_total,
        }
    }

    /// One more unit done: the estimate of what is left, from this run's pace.
    pub fn tick(&mut self, first_done: u32) -> String {
        self.units_done += 1;
        let done_here = self.units_done.saturating_sub(first_done).max(1);
        let per = self.started.elapsed().as_secs_f64() / done_here as f64;
        let left = self.units_total.saturating_sub(self.units_done) as f64 * per;
        format!(
            "{}/{} done, about {} left",
            self.units_done,
            self.units_total,
            humantime(Duration::from_secs_f64(left))
        )
    }
}

fn humantime(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 3600 {
        format!("{} h {:02} min", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{} min {:02} s", s / 60, s % 60)
    } else {
        format!("{s} s")
    }
}

/// Connects to the field; the state to start from (a checkpoint's with --resume).
pub fn prepare(
    args: &ExternalArgs,
    url: &str,
    config: &TrainConfig,
    out: &std::path::Path,
) -> Result<(ExternalField, TrainState, Checkpoints)> {
    let robot = match &args.robot {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            vocab::RobotConfig::from_ron(&path.display().to_string(), &text)
                .map_err(anyhow::Error::msg)?
        }
        None => vocab::robot::builtin().clone(),
    };
    let field = vocab::FieldConfig::division_b();
    let safety = args.safety.unwrap_or_else(|| field_area(&field, 0.3));
    let checkpoints = Checkpoints {
        path: args
            .checkpoint
            .clone()
            .unwrap_or_else(|| out.with_extension("checkpoint.json")),
    };
    if let Some(dir) = checkpoints.path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
        }
    }
    let state = if args.resume {
        let state = Checkpoints::read(&checkpoints.path, config)?;
        eprintln!(
            "stp train: resuming from {} ({} correction iterations done, {:.0} robot-s spent)",
            checkpoints.path.display(),
            state.log.len(),
            state.robot_seconds
        );
        state
    } else {
        if checkpoints.path.exists() {
            eprintln!(
                "stp train: {} exists and will be replaced (--resume goes on from it)",
                checkpoints.path.display()
            );
        }
        TrainState::new(config)
    };
    let settings = ExternalSettings {
        url: url.to_string(),
        team: args.team.into(),
        robots: args.robots.clone(),
        safety,
        field,
        control_period_s: 0.01,
        robot,
        gap_after: Duration::from_millis(500),
        connect_timeout: Duration::from_secs(20),
        use_sim_control: !args.no_sim_control,
    };
    eprintln!(
        "stp train: {} robots {:?} on {url}, safety rectangle x {:.2}..{:.2}, y {:.2}..{:.2} m",
        engine::world::TeamColor::from(args.team).name(),
        args.robots,
        safety.centre.x - safety.half.0,
        safety.centre.x + safety.half.0,
        safety.centre.y - safety.half.1,
        safety.centre.y + safety.half.1,
    );
    let arena = ExternalField::connect(settings, config.seed)
        .with_context(|| format!("joining the field at {url}"))?;
    if args.stop_after == Some(0) {
        bail!("--stop-after 0 would train nothing");
    }
    Ok((arena, state, checkpoints))
}

/// The training on the field at `url`, from a checkpoint with --resume, one written after
/// every iteration; `say` gets the law search's lines and the time left after each
/// iteration, `on_iteration` every iteration's log line.
#[allow(clippy::too_many_arguments)]
pub fn train_on_field(
    args: &ExternalArgs,
    url: &str,
    config: &TrainConfig,
    created_by: &str,
    out: &std::path::Path,
    say: &dyn Fn(String),
    search_line: &dyn Fn(&train::law_search::LawSearchLog) -> String,
    mut on_iteration: impl FnMut(&train::run::IterationLog),
) -> Result<train::run::TrainOutcome> {
    let (mut arena, mut state, checkpoints) = prepare(args, url, config, out)?;
    let searches = config.law_search.as_ref().map_or(0, |s| s.iterations);
    let done = state.search.as_ref().map_or(0, |s| s.done()) + state.log.len() as u32;
    let eta = std::cell::RefCell::new(Eta::new(searches + config.iterations, done));
    let options = train::run::RunOptions {
        checkpoints: Some(checkpoints.clone()),
        stop_after: args.stop_after,
    };
    let outcome = train::run::train_on(
        &mut arena,
        &mut state,
        config,
        created_by,
        &mut |l| {
            let left = eta.borrow_mut().tick(done);
            say(format!("{} ({left})", search_line(l)));
        },
        &mut |l| {
            let left = eta.borrow_mut().tick(done);
            on_iteration(l);
            let learning = (l.seconds - l.rollout_seconds).max(0.0);
            say(format!(
                "  learning {learning:.1} s beside {:.1} s of rollouts ({:.1} %); {left}; checkpoint {}",
                l.rollout_seconds,
                100.0 * learning / l.rollout_seconds.max(1e-9),
                checkpoints.path.display()
            ));
        },
        &options,
    )?;
    let c = arena.counts();
    use std::sync::atomic::Ordering::Relaxed;
    println!(
        "the field: {} frames, {} restarts, {} safety stops, {} gaps, {} teleports sent; {:.0} robot-s of driving",
        c.frames.load(Relaxed),
        c.restarts.load(Relaxed),
        c.safety_stops.load(Relaxed),
        c.gaps.load(Relaxed),
        c.teleports_sent.load(Relaxed),
        state.robot_seconds
    );
    Ok(outcome)
}
