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
    /// The full circle over the league's protocols, in real time: `stp sim --ssl` and, per
    /// team, `stp ssl-bridge` and `stp ai` on a URL of its own, over loopback multicast.
    #[arg(long, conflicts_with = "url")]
    pub ssl: bool,
    /// Robots per team, yellow,blue (at most the field's robots per team): a team short of
    /// robots, as after a red card, or a sparring side.
    #[arg(long, value_name = "YELLOW,BLUE", value_parser = crate::sim_cmd::parse_robot_counts)]
    pub robots: Option<sim::config::RobotCounts>,
    /// With --ssl or --view: simulated seconds per wall second (the full circle and a watched
    /// match run in real time at this pace; capture times follow it).
    #[arg(long, default_value_t = 1.0, value_parser = crate::sim_cmd::parse_speed)]
    pub speed: f64,
    /// Write every message of the embedded match to this LCM log, stamped with simulated time
    /// (for `stp view --log`, `stp log show`).
    #[arg(long, conflicts_with_all = ["ssl", "url"])]
    pub record: Option<PathBuf>,
    /// With --view the embedded match runs in real time (at --speed) and serves the viewer.
    #[command(flatten)]
    pub view: crate::view_cmd::EmbeddedViewArgs,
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
    let report = if args.ssl {
        crate::match_nodes::play_over_ssl(args)?
    } else if args.url.starts_with("memq") {
        play(args, true)?
    } else {
        crate::match_nodes::play_as_nodes(args)?
    };
    print!("{}", report.table());
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&report)?;
        std::fs::write(path, text).with_context(|| format!("{}", path.display()))?;
        println!("report: {}", path.display());
    }
    Ok(())
}

pub(crate) fn setup(args: &MatchArgs) -> Setup<'_> {
    Setup {
        configs: [&args.yellow, &args.blue],
        minutes: args.minutes,
        seed: args.seed,
        model: format!("{:?}", args.model).to_lowercase(),
        realism: args.realism.clone(),
        url: if args.ssl {
            "ssl: stp sim --ssl, a bridge and an AI per team, over loopback multicast".into()
        } else {
            args.url.clone()
        },
    }
}

/// Plays one match and returns its report; `progress` shows a bar on a terminal.
pub fn play(args: &MatchArgs, progress: bool) -> Result<MatchReport> {
    if !(args.minutes > 0.0 && args.minutes <= 60.0) {
        anyhow::bail!("--minutes must lie in (0, 60], is {}", args.minutes);
    }
    if args.speed != 1.0 && args.view.view.is_none() {
        anyhow::bail!(
            "--speed needs --ssl or --view: the embedded match runs in lockstep, as fast as it can"
        );
    }
    let sim_args = SimArgs {
        config: None,
        url: "memq://".into(),
        // Watched, the match runs at the wall clock's pace (times --speed).
        mode: Some(if args.view.view.is_some() {
            ModeArg::Realtime
        } else {
            ModeArg::Lockstep
        }),
        model: Some(args.model),
        realism: Some(args.realism.clone()),
        seed: Some(args.seed),
        wait_for: vec![],
        seconds: None,
        no_referee: false,
        half_seconds: None,
        json: None,
        retransmit_ms: 20,
        robots: args.robots.clone(),
        speed: args.speed,
        ssl: Default::default(),
        view: Default::default(),
    };
    let mut config = crate::sim_cmd::load_config(&sim_args)?;
    let half = args.minutes * 30.0;
    config.referee.half_duration_s = half;
    config.referee.half_time_s = 2.0;
    let lcm = lcm_rs::Lcm::new("memq://")?;
    let _view = crate::view_cmd::EmbeddedView::start(&args.view, &lcm, config.field.clone())?;
    let recording_lcm = lcm.clone();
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
    if let Some(path) = &args.record {
        node.add_peer(Box::new(crate::match_record::MatchRecorder::start(
            &recording_lcm,
            path,
        )?));
    }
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
