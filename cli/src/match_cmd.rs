//! `stp match`: a whole game in one process: the simulator with its referee and both teams over
//! memq://, in lockstep (the teams stepped on the simulator's thread), and a report.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use engine::arrivals::ArrivalSummary;
use engine::world::TeamColor;
use roles::TeamNode;
use sim::referee::GameEvent;
use sim::{NodeOptions, SimNode, Simulator, WaitFor};
use skills::SkillCommand;

use crate::ai::team_policy_store;
use crate::sim_cmd::{ModeArg, ModelArg, SimArgs};

#[derive(Debug, Args)]
pub struct MatchArgs {
    /// Team config of yellow (RON: plays folder and move skill).
    #[arg(long, default_value = "configs/team_default.ron")]
    pub yellow: PathBuf,
    /// Team config of blue.
    #[arg(long, default_value = "configs/team_default.ron")]
    pub blue: PathBuf,
    /// Game length (two halves), simulated minutes.
    #[arg(long, default_value_t = 2.0)]
    pub minutes: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, value_enum, default_value = "wheels")]
    pub model: ModelArg,
    #[arg(long, default_value = "realistic")]
    pub realism: String,
    /// Write the report here as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// `memq://` (default) plays in one process; any other URL (udpm://...) runs `stp sim` and
    /// two `stp ai` as separate processes on it.
    #[arg(long, default_value = "memq://")]
    pub url: String,
}

/// A team node for `color` from its team file, on `field` unless the file names its own.
fn team_node(
    path: &Path,
    color: TeamColor,
    lcm: &lcm_rs::Lcm,
    field: &vocab::FieldConfig,
) -> Result<TeamNode> {
    let setup = roles::team_file::read(path).map_err(anyhow::Error::msg)?;
    let mut config = roles::TeamConfig::new(color, SkillCommand::halt(), setup.move_skill);
    config.field = setup.field.clone().unwrap_or_else(|| field.clone());
    let store = team_policy_store(setup.move_skill, setup.policy.clone());
    let playbook = setup.plays.load()?;
    let samples = roles::policy_trainer::publish_samples(lcm.clone());
    let team = roles::build::team(config, Some(playbook), &store, samples)?;
    Ok(roles::build::node(team, &store, lcm.clone())?)
}

/// A team node stepped on the simulator's thread. The node owns its peers and drops them when
/// the run ends, so the team's time-to-position figures are handed out on drop.
struct Embedded(TeamNode, &'static str, Arc<Mutex<Option<ArrivalSummary>>>);

impl Drop for Embedded {
    fn drop(&mut self) {
        if let Ok(mut cell) = self.2.lock() {
            *cell = Some(self.0.team().arrivals());
        }
    }
}

impl sim::Peer for Embedded {
    fn pump(&mut self) -> Result<(), String> {
        self.0.pump().map(|_| ()).map_err(|e| e.to_string())
    }
    fn name(&self) -> String {
        self.1.to_string()
    }
}

pub fn run(args: &MatchArgs) -> Result<()> {
    let report = if args.url.starts_with("memq") {
        play(args, true)?
    } else {
        play_as_nodes(args)?
    };
    print!("{}", summary_table(&report));
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&report)?;
        std::fs::write(path, text).with_context(|| format!("{}", path.display()))?;
        println!("report: {}", path.display());
    }
    Ok(())
}

/// The report as a few lines for the terminal: one row per team, then the match's figures.
pub fn summary_table(report: &serde_json::Value) -> String {
    let cell = |v: &serde_json::Value| match v {
        serde_json::Value::Null => "-".to_string(),
        serde_json::Value::Number(n) if n.is_f64() => format!("{:.2}", n.as_f64().unwrap_or(0.0)),
        other => other.to_string(),
    };
    let mut out = format!(
        "{:<8}{:>7}{:>7}{:>8}{:>7}{:>12}{:>16}{:>12}\n",
        "team", "score", "shots", "passes", "kicks", "possession", "to position s", "STOP fast"
    );
    for team in ["yellow", "blue"] {
        let t = &report[team];
        out += &format!(
            "{:<8}{:>7}{:>7}{:>8}{:>7}{:>12}{:>16}{:>12}\n",
            team,
            cell(&t["score"]),
            cell(&t["shots"]),
            cell(&t["passes"]),
            cell(&t["kicks"]),
            cell(&t["possession_share"]),
            cell(&t["time_to_position"]["mean_time_to_position_s"]),
            cell(&t["stop_speed_violation_robot_frames"]),
        );
    }
    out += &format!(
        "{:.1} simulated minutes in {:.1} s wall; {} balls out, {} robot collisions, {} frames, {} lockstep timeouts\n",
        report["sim_seconds"].as_f64().unwrap_or(0.0) / 60.0,
        report["wall_seconds"].as_f64().unwrap_or(0.0),
        report["balls_out"],
        report["robot_collisions"],
        report["frames"],
        report["lockstep_timeouts"]
    );
    out
}

/// The same match as separate processes on `args.url`: `stp sim` and one `stp ai` per team.
fn play_as_nodes(args: &MatchArgs) -> Result<serde_json::Value> {
    let exe = std::env::current_exe().context("finding the stp program")?;
    let mut ais = Vec::new();
    for (color, path) in [("yellow", &args.yellow), ("blue", &args.blue)] {
        // Refused here, before any process starts, when the file is bad.
        roles::team_file::read(path).map_err(anyhow::Error::msg)?;
        let mut command = std::process::Command::new(&exe);
        command
            .args(["ai", "--team", color, "--url", &args.url, "--config"])
            .arg(path);
        let mut child = command
            .stderr(std::process::Stdio::piped())
            .spawn()
            .context("starting stp ai")?;
        // `stp ai` prints its start line once it has subscribed: only then may the simulator
        // send its first frame, or that frame is lost and the game starts with a timeout.
        let Some(stderr) = child.stderr.take() else {
            anyhow::bail!("stp ai: no error stream");
        };
        let mut lines = std::io::BufRead::lines(std::io::BufReader::new(stderr));
        let mut said = Vec::new();
        loop {
            match lines.next() {
                Some(Ok(line)) if line.starts_with("stp ai:") && line.contains(" team on ") => {
                    break
                }
                Some(Ok(line)) => said.push(line),
                _ => {
                    let _ = child.kill();
                    anyhow::bail!("stp ai ({color}) did not start: {}", said.join(" / "));
                }
            }
        }
        // Keep reading, so its warnings never block it on a full pipe.
        std::thread::spawn(move || for _ in lines {});
        ais.push(child);
    }
    let half = args.minutes * 30.0;
    let summary_file = std::env::temp_dir().join(format!("stp-match-{}.json", std::process::id()));
    let started = Instant::now();
    let status = std::process::Command::new(&exe)
        .args([
            "sim",
            "--url",
            &args.url,
            "--wait-for",
            "yellow,blue",
            "--mode",
            "lockstep",
        ])
        .args(["--seed", &args.seed.to_string(), "--realism", &args.realism])
        .args(["--model", &format!("{:?}", args.model).to_lowercase()])
        .args([
            "--half-seconds",
            &half.to_string(),
            "--seconds",
            &(2.0 * half + 2.5).to_string(),
        ])
        .arg("--json")
        .arg(&summary_file)
        .stdout(std::process::Stdio::null())
        .status()
        .context("running stp sim");
    for mut ai in ais {
        let _ = ai.kill();
        let _ = ai.wait();
    }
    if !status?.success() {
        anyhow::bail!("stp sim failed");
    }
    let wall = started.elapsed().as_secs_f64();
    let text = std::fs::read_to_string(&summary_file)
        .with_context(|| format!("{}", summary_file.display()))?;
    let _ = std::fs::remove_file(&summary_file);
    let s: serde_json::Value = serde_json::from_str(&text)?;
    Ok(serde_json::json!({
        "yellow": {"score": s["score"]["yellow"], "kicks": s["kicks"]["yellow"], "shots": s["shots"]["yellow"], "passes": s["passes"]["yellow"], "config": args.yellow.display().to_string()},
        "blue": {"score": s["score"]["blue"], "kicks": s["kicks"]["blue"], "shots": s["shots"]["blue"], "passes": s["passes"]["blue"], "config": args.blue.display().to_string()},
        "goals": s["goals"],
        "balls_out": s["balls_out"],
        "kicks": s["kicks"]["yellow"].as_u64().unwrap_or(0) + s["kicks"]["blue"].as_u64().unwrap_or(0),
        "robot_collisions": s["robot_collisions"],
        "minutes": args.minutes,
        "seed": args.seed,
        "model": format!("{:?}", args.model).to_lowercase(),
        "realism": args.realism,
        "url": args.url,
        "sim_seconds": s["sim_seconds"],
        "wall_seconds": wall,
        "frames": s["frames"],
        "lockstep_timeouts": s["lockstep_timeouts"],
        "commands_rejected": s["commands_rejected"],
        "version": env!("CARGO_PKG_VERSION"),
    }))
}

/// Plays one match and returns its report; `progress` shows a bar on a terminal.
pub fn play(args: &MatchArgs, progress: bool) -> Result<serde_json::Value> {
    if !(args.minutes > 0.0 && args.minutes <= 60.0) {
        anyhow::bail!("--minutes must lie in (0, 60], is {}", args.minutes);
    }
    let sim_args = SimArgs {
        config: None,
        url: "memq://".into(),
        mode: Some(ModeArg::Lockstep),
        model: Some(args.model),
        realism: Some(args.realism.clone()),
        seed: Some(args.seed),
        wait_for: vec![],
        seconds: None,
        no_referee: false,
        half_seconds: None,
        json: None,
    };
    let mut config = crate::sim_cmd::load_config(&sim_args)?;
    let half = args.minutes * 30.0;
    config.referee.half_duration_s = half;
    config.referee.half_time_s = 2.0;
    let lcm = lcm_rs::Lcm::new("memq://")?;
    let field = config.field.clone();
    let yellow = team_node(&args.yellow, TeamColor::Yellow, &lcm, &field).context("yellow team")?;
    let blue = team_node(&args.blue, TeamColor::Blue, &lcm, &field).context("blue team")?;
    let options = NodeOptions {
        wait_for: WaitFor::Teams(vec![TeamColor::Yellow, TeamColor::Blue]),
        max_sim_time: Some(2.0 * half + config.referee.half_time_s + 0.5),
        max_frames: None,
    };
    let mut node = SimNode::new(Simulator::new(config), lcm, options)?;
    let arrivals = [Arc::new(Mutex::new(None)), Arc::new(Mutex::new(None))];
    node.add_peer(Box::new(Embedded(
        yellow,
        "yellow team",
        arrivals[0].clone(),
    )));
    node.add_peer(Box::new(Embedded(blue, "blue team", arrivals[1].clone())));
    let total = 2.0 * half + 2.0;
    let bar = if progress {
        indicatif::ProgressBar::new(total.ceil() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} simulated s  {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    // Watched on the truth every frame: STOP speed (after a second to brake, as the rules allow
    // some grace) and possession
    // (the team that touched the ball last).
    let mut stop_since: Option<f64> = None;
    let mut stop_violations = [0u64; 2];
    let mut possession = [0u64; 2];
    let started = Instant::now();
    let stats = node.run_with(|sim| {
        if sim.referee.command == sim::referee::STOP {
            let since = *stop_since.get_or_insert(sim.time());
            if sim.time() - since > vocab::rules::STOP_BRAKING_GRACE_S {
                for r in &sim.world.robots {
                    if r.velocity.norm() > vocab::rules::STOP_MAX_SPEED {
                        stop_violations[r.team.index()] += 1;
                    }
                }
            }
        } else {
            stop_since = None;
        }
        if let Some(team) = sim.world.events.last_team() {
            possession[team.index()] += 1;
        }
        if sim.stats().frames % 100 == 0 {
            bar.set_position(sim.time() as u64);
            bar.set_message(format!(
                "yellow {} : {} blue",
                sim.referee.score[0], sim.referee.score[1]
            ));
        }
    })?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let mut sim = node.into_simulator();
    let goals: Vec<serde_json::Value> = sim
        .take_events()
        .into_iter()
        .filter_map(|(t, e)| match e {
            GameEvent::Goal { scored_by } => {
                Some(serde_json::json!({"time_s": t, "team": scored_by.name()}))
            }
            _ => None,
        })
        .collect();
    let score = sim.referee.score;
    let touched = (possession[0] + possession[1]).max(1) as f64;
    let events = &sim.world.events;
    let team_report = |i: usize, config: &Path| {
        let arrivals = arrivals[i].lock().ok().and_then(|a| a.clone());
        serde_json::json!({
            "score": score[i],
            "kicks": events.kicks_by_team[i],
            "shots": events.shots_by_team[i],
            "passes": events.passes_by_team[i],
            "time_to_position": arrivals,
            "possession_share": possession[i] as f64 / touched,
            "stop_speed_violation_robot_frames": stop_violations[i],
            "config": config.display().to_string(),
        })
    };
    let report = serde_json::json!({
        "yellow": team_report(0, &args.yellow),
        "blue": team_report(1, &args.blue),
        "robot_collisions": sim.world.collisions,
        "goals": goals,
        "balls_out": stats.balls_out,
        "kicks": sim.world.kicks,
        "minutes": args.minutes,
        "seed": args.seed,
        "model": format!("{:?}", args.model).to_lowercase(),
        "realism": args.realism,
        "sim_seconds": sim.time(),
        "wall_seconds": wall,
        "frames": stats.frames,
        "lockstep_timeouts": stats.lockstep_timeouts,
        "commands_rejected": stats.commands_rejected,
        "version": env!("CARGO_PKG_VERSION"),
    });
    Ok(report)
}
