//! `stp sim`: the simulated field as an LCM node.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use sim::{ModelKind, NodeOptions, SimConfig, SimNode, Simulator, StepMode, TeamColor, WaitFor};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModeArg {
    Lockstep,
    Realtime,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModelArg {
    Ideal,
    Wheels,
}

impl From<ModelArg> for ModelKind {
    fn from(m: ModelArg) -> ModelKind {
        match m {
            ModelArg::Ideal => ModelKind::Ideal,
            ModelArg::Wheels => ModelKind::Wheels,
        }
    }
}

impl From<ModelKind> for ModelArg {
    fn from(m: ModelKind) -> ModelArg {
        match m {
            ModelKind::Ideal => ModelArg::Ideal,
            ModelKind::Wheels => ModelArg::Wheels,
        }
    }
}

#[derive(Debug, Args)]
pub struct SimArgs {
    /// Simulator config (RON); the files it names are read relative to it. Without it the
    /// built-in copy of configs/sim.ron is used.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// LCM URL.
    #[arg(long, default_value = crate::DEFAULT_URL)]
    pub url: String,
    /// Step mode (overrides the config).
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Robot model (overrides the config).
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// Realism profile by name (overrides the config).
    #[arg(long)]
    pub realism: Option<String>,
    /// Seed of every random choice (overrides the config).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Lockstep: always wait for these teams (comma-separated: yellow,blue). Without it a team is
    /// waited for once it answers.
    #[arg(long, value_delimiter = ',')]
    pub wait_for: Vec<TeamColor>,
    /// Stop after this much simulation time, s.
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Turn the automatic referee off (the ball is always in play).
    #[arg(long)]
    pub no_referee: bool,
    /// Length of a half, simulated seconds (overrides the config).
    #[arg(long)]
    pub half_seconds: Option<f64>,
    /// Write the run's summary here as JSON when it stops.
    #[arg(long)]
    pub json: Option<std::path::PathBuf>,
    /// Lockstep: send a frame again when a waited-for team has not answered it within this
    /// many milliseconds (a lost packet), repeatedly until the lockstep timeout; 0: never.
    #[arg(long, default_value_t = 20)]
    pub retransmit_ms: u64,
    /// Robots on the field per team, yellow,blue (overrides the config; at most the field's
    /// robots per team): a team short of robots, as after a red card.
    #[arg(long, value_name = "YELLOW,BLUE", value_parser = parse_robot_counts)]
    pub robots: Option<sim::config::RobotCounts>,
    /// Real time: simulated seconds per wall second, in [0.01, 100] (an SSL client sets it with
    /// simulation_speed). Capture times run at the simulation's pace.
    #[arg(long, default_value_t = 1.0, value_parser = parse_speed)]
    pub speed: f64,
    #[command(flatten)]
    pub ssl: crate::sim_ssl_args::SslServeArgs,
    #[command(flatten)]
    pub view: crate::view_cmd::EmbeddedViewArgs,
}

/// `--speed 2`: a real-time speed within the simulator's range.
pub fn parse_speed(text: &str) -> Result<f64, String> {
    let speed: f64 = text.parse().map_err(|e| format!("{text:?}: {e}"))?;
    if !sim::simulator::SPEED_RANGE.contains(&speed) {
        return Err(format!(
            "{speed}: simulated seconds per wall second, in [0.01, 100]"
        ));
    }
    Ok(speed)
}

/// `--robots 6,2`: yellow's and blue's robot counts.
pub fn parse_robot_counts(text: &str) -> Result<sim::config::RobotCounts, String> {
    let counts: Vec<&str> = text.split(',').collect();
    let [yellow, blue] = counts.as_slice() else {
        return Err(format!("{text:?}: two counts, yellow,blue (6,6)"));
    };
    let count = |team: &str, n: &str| {
        n.trim()
            .parse::<u32>()
            .map_err(|e| format!("{team}'s count {n:?}: {e}"))
    };
    Ok(sim::config::RobotCounts {
        yellow: count("yellow", yellow)?,
        blue: count("blue", blue)?,
    })
}

/// The SSL server pumped on the simulator's thread, shared so the run can report on it.
struct SslPeer(std::sync::Arc<std::sync::Mutex<ssl_bridge::serve::server::SslServer>>);

impl sim::Peer for SslPeer {
    fn pump(&mut self) -> Result<(), String> {
        match self.0.lock() {
            Ok(mut server) => server.pump(),
            Err(_) => Err("the SSL server's lock was poisoned".into()),
        }
    }

    fn name(&self) -> String {
        "the SSL server".into()
    }
}

pub fn load_config(args: &SimArgs) -> Result<SimConfig> {
    let mut config = match &args.config {
        Some(path) => SimConfig::load(path)?,
        None => SimConfig::builtin()?,
    };
    if args.ssl.ssl_sync.is_some() {
        if matches!(args.mode, Some(ModeArg::Realtime)) {
            anyhow::bail!("--ssl-sync steps on request: it runs in lockstep, not --mode realtime");
        }
        config.mode = StepMode::Lockstep;
    } else if args.ssl.ssl && args.mode.is_none() {
        // An SSL AI answers in its own time: lockstep would wait for it every frame.
        config.mode = StepMode::Realtime;
    }
    if let Some(mode) = args.mode {
        config.mode = match mode {
            ModeArg::Lockstep => StepMode::Lockstep,
            ModeArg::Realtime => StepMode::Realtime,
        };
    }
    if let Some(model) = args.model {
        config.model = model.into();
    }
    if let Some(name) = &args.realism {
        config.realism = config.realism_source.load(name)?;
        config.realism_name = name.clone();
    }
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    if args.no_referee {
        config.referee.enabled = false;
    }
    if let Some(half) = args.half_seconds {
        if !(half > 0.0 && half.is_finite()) {
            anyhow::bail!("--half-seconds must be positive, is {half}");
        }
        config.referee.half_duration_s = half;
        config.referee.half_time_s = 2.0;
    }
    if let Some(robots) = &args.robots {
        config.robots = robots.clone();
        config.check("--robots")?;
    }
    Ok(config)
}

pub fn run(args: &SimArgs) -> Result<()> {
    let config = load_config(args)?;
    let lcm = lcm_rs::Lcm::new(&args.url)?;
    let wait_for = if args.wait_for.is_empty() {
        WaitFor::Auto
    } else {
        WaitFor::Teams(args.wait_for.clone())
    };
    eprintln!(
        "stp sim: {} field, {:?} model, realism {:?}, {:?}{}, seed {}, on {}",
        config.field.name,
        config.model,
        config.realism_name,
        config.mode,
        match config.mode {
            sim::StepMode::Realtime if args.speed != 1.0 => format!(" at speed {}", args.speed),
            _ => String::new(),
        },
        config.seed,
        args.url
    );
    let options = NodeOptions {
        // Synchronous: the requests drive the robots; no team is waited for.
        wait_for: if args.ssl.ssl_sync.is_some() {
            WaitFor::Teams(Vec::new())
        } else {
            wait_for
        },
        max_sim_time: args.seconds,
        max_frames: None,
    };
    let ssl = match args
        .ssl
        .server_config(&config.field, &config.robot, config.control_period_s)?
    {
        Some(server_config) => {
            let server = ssl_bridge::serve::server::SslServer::new(server_config, lcm.clone())
                .map_err(anyhow::Error::msg)?;
            eprintln!("stp sim: {}", args.ssl.describe());
            Some(std::sync::Arc::new(std::sync::Mutex::new(server)))
        }
        None => None,
    };
    let _view = crate::view_cmd::EmbeddedView::start(&args.view, &lcm, config.field.clone())?;
    let mut simulator = Simulator::new(config);
    simulator.set_speed(args.speed);
    if args.ssl.ssl_sync.is_some() {
        // Steps come from the sync requests only.
        simulator.set_paused(true);
    }
    let unpaced = args.ssl.ssl_sync.is_some();
    let mut node = SimNode::new(simulator, lcm, options).context("starting the simulator")?;
    if let Some(server) = &ssl {
        node.add_peer(Box::new(SslPeer(server.clone())));
    }
    node.set_unpaced(unpaced);
    node.set_retransmit_after(Some(std::time::Duration::from_millis(args.retransmit_ms)));
    let mut watch = sim::watch::MatchWatch::default();
    // Ctrl-C ends the run after the current frame; the summary is printed as after any end.
    crate::interrupt::forward_to(node.stop_flag());
    let stats = node.run_with(|sim| {
        watch.observe(sim);
        if let Some(server) = &ssl {
            if let Ok(mut server) = server.lock() {
                let holder = sim.world.held.and_then(|(i, _)| sim.world.robots.get(i));
                server.set_ball_contact(holder.map(|r| (r.team, r.id)));
            }
        }
    })?;
    let referee = &node.simulator().referee;
    println!(
        "{:.2} s simulated, {} frames, score yellow {} : {} blue, {} lockstep timeouts, \
         commands: {} applied, {} lost, {} rejected; controls: {} applied, {} rejected",
        node.simulator().time(),
        stats.frames,
        referee.score[0],
        referee.score[1],
        stats.lockstep_timeouts,
        stats.commands_applied,
        stats.commands_lost,
        stats.commands_rejected,
        stats.controls_applied,
        stats.controls_rejected
    );
    if let Some(server) = &ssl {
        if let Ok(mut server) = server.lock() {
            println!("{}", server.status_line());
            if let Some(records) = server.finish_recording().map_err(anyhow::Error::msg)? {
                println!("recorded {records} SSL packets");
            }
        }
    }
    if let Some(path) = &args.json {
        let mut sim = node.into_simulator();
        let summary = crate::match_report::SimSummary::of(&mut sim, &stats, &watch);
        std::fs::write(path, serde_json::to_string_pretty(&summary)?)
            .with_context(|| format!("{}", path.display()))?;
    }
    Ok(())
}
