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
use sim::watch::MatchWatch;
use sim::{NodeOptions, SimNode, Simulator, WaitFor};
use skills::SkillCommand;

use crate::match_report::{MatchReport, Setup, SimSummary};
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
    /// With a network URL: the simulator sends a frame again when a team has not answered it
    /// within this many milliseconds (a lost packet); 0: never.
    #[arg(long, default_value_t = 20)]
    pub retransmit_ms: u64,
}

/// A team node for `color` from its team file, on the simulator's field with the simulator's
/// robot unless the file names its own.
fn team_node(
    path: &Path,
    color: TeamColor,
    lcm: &lcm_rs::Lcm,
    sim: &sim::SimConfig,
) -> Result<TeamNode> {
    let setup = roles::team_file::read(path).map_err(anyhow::Error::msg)?;
    let config = setup.team_config(color, SkillCommand::halt(), &sim.field, &sim.robot);
    Ok(roles::build::team_node(&setup, config, lcm)?)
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
    print!("{}", report.table());
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&report)?;
        std::fs::write(path, text).with_context(|| format!("{}", path.display()))?;
        println!("report: {}", path.display());
    }
    Ok(())
}

/// The same match as separate processes on `args.url`: `stp sim` and one `stp ai` per team.
fn play_as_nodes(args: &MatchArgs) -> Result<MatchReport> {
    let exe = std::env::current_exe().context("finding the stp program")?;
    let mut ais = Vec::new();
    for (color, path) in [("yellow", &args.yellow), ("blue", &args.blue)] {
        // Refused here, before any process starts, when the file is bad.
        roles::team_file::read(path).map_err(anyhow::Error::msg)?;
        let mut command = std::process::Command::new(&exe);
        let report = std::env::temp_dir().join(format!(
            "stp-match-{}-{color}-arrivals.json",
            std::process::id()
        ));
        command
            .args(["ai", "--team", color, "--url", &args.url, "--config"])
            .arg(path)
            .arg("--report")
            .arg(&report)
            .stdin(std::process::Stdio::piped());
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
        ais.push((child, report));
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
        .args(["--retransmit-ms", &args.retransmit_ms.to_string()])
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
    // Closing an AI's input ends it: it writes its time-to-position figures and exits.
    let mut arrivals = [None, None];
    for (i, (mut ai, report)) in ais.into_iter().enumerate() {
        drop(ai.stdin.take());
        let ended = wait_for(&mut ai, std::time::Duration::from_secs(5));
        if !ended {
            let _ = ai.kill();
            let _ = ai.wait();
        }
        if let Ok(text) = std::fs::read_to_string(&report) {
            arrivals[i] = serde_json::from_str(&text).ok();
        }
        let _ = std::fs::remove_file(&report);
    }
    if !status?.success() {
        anyhow::bail!("stp sim failed");
    }
    let wall = started.elapsed().as_secs_f64();
    let text = std::fs::read_to_string(&summary_file)
        .with_context(|| format!("{}", summary_file.display()))?;
    let _ = std::fs::remove_file(&summary_file);
    let summary: SimSummary = serde_json::from_str(&text)
        .with_context(|| format!("{}: the simulator's summary", summary_file.display()))?;
    Ok(MatchReport::new(&setup(args), &summary, arrivals, wall))
}

/// Waits up to `limit` for `child` to exit; whether it did.
fn wait_for(child: &mut std::process::Child, limit: std::time::Duration) -> bool {
    let started = Instant::now();
    while started.elapsed() < limit {
        if let Ok(Some(_)) = child.try_wait() {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    false
}

fn setup(args: &MatchArgs) -> Setup<'_> {
    Setup {
        configs: [&args.yellow, &args.blue],
        minutes: args.minutes,
        seed: args.seed,
        model: format!("{:?}", args.model).to_lowercase(),
        realism: args.realism.clone(),
        url: args.url.clone(),
    }
}

/// Plays one match and returns its report; `progress` shows a bar on a terminal.
pub fn play(args: &MatchArgs, progress: bool) -> Result<MatchReport> {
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
        retransmit_ms: 20,
        ssl: Default::default(),
    };
    let mut config = crate::sim_cmd::load_config(&sim_args)?;
    let half = args.minutes * 30.0;
    config.referee.half_duration_s = half;
    config.referee.half_time_s = 2.0;
    let lcm = lcm_rs::Lcm::new("memq://")?;
    let yellow =
        team_node(&args.yellow, TeamColor::Yellow, &lcm, &config).context("yellow team")?;
    let blue = team_node(&args.blue, TeamColor::Blue, &lcm, &config).context("blue team")?;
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
    // Watched on the truth every frame: STOP speed and possession.
    let mut watch = MatchWatch::default();
    let started = Instant::now();
    // Ctrl-C ends the match after the current frame; the report covers what was played.
    crate::interrupt::forward_to(node.stop_flag());
    let stats = node.run_with(|sim| {
        watch.observe(sim);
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
    let summary = SimSummary::of(&mut sim, &stats, &watch);
    let arrivals = [0, 1].map(|i| arrivals[i].lock().ok().and_then(|a| a.clone()));
    Ok(MatchReport::new(&setup(args), &summary, arrivals, wall))
}
