//! `stp ssl-bridge`: one team's LCM world connected to an SSL field (SSL-Vision and the game
//! controller on a real field; grSim, the ER-Force simulator or `stp sim --ssl` in simulation).

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use ssl_bridge::bridge::{
    Bridge, BridgeConfig, CommandSink, PacketSource, BLUE_CONTROL_PORT, GRSIM_PORT, REFEREE_GROUP,
    VISION_GROUP, YELLOW_CONTROL_PORT,
};
use vocab::TeamColor;

use crate::ai::ColorArg;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CommandsArg {
    /// The simulation protocol's robot control (port 10301 blue, 10302 yellow).
    Sim,
    /// grSim's legacy packet (port 20011).
    Grsim,
    /// None: a real field, where the team's own radio drives the robots.
    Off,
}

#[derive(Debug, Args)]
pub struct SslBridgeArgs {
    /// The team whose world this is.
    #[arg(long, value_enum)]
    pub team: ColorArg,
    /// The team's LCM URL (VISION and REFEREE out, COMMANDS_<TEAM> in).
    #[arg(long, default_value = crate::DEFAULT_URL)]
    pub url: String,
    /// SSL-Vision's multicast group and port (simulators usually send on port 10020).
    #[arg(long, default_value_t = VISION_GROUP)]
    pub vision: SocketAddrV4,
    /// The game controller's multicast group and port.
    #[arg(long, default_value_t = REFEREE_GROUP)]
    pub referee: SocketAddrV4,
    /// The IPv4 address of the interface facing the field (0.0.0.0: the system's choice;
    /// 127.0.0.1 for a simulator on this machine).
    #[arg(long, default_value_t = Ipv4Addr::UNSPECIFIED)]
    pub interface: Ipv4Addr,
    /// Where the team's commands go.
    #[arg(long, value_enum, default_value = "sim")]
    pub commands: CommandsArg,
    /// The simulator's address (the port follows from --commands and --team unless given).
    #[arg(long, default_value = "127.0.0.1")]
    pub simulator: String,
    /// The team file (its field and robot: the field bounds detections, the robot spec gives
    /// the chip angle and the dribbler's speed). Default: Division B and the built-in robot.
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
    /// Seconds between status lines (0: only on exit).
    #[arg(long, default_value_t = 5.0)]
    pub status_every: f64,
    /// Play this league log file (plain or gzip) into the team's world instead of listening on
    /// the groups; the bridge ends after its last record.
    #[arg(long)]
    pub replay: Option<std::path::PathBuf>,
    /// With --replay: times the recorded pace (2: twice as fast).
    #[arg(long, default_value_t = 1.0, requires = "replay")]
    pub speed: f64,
}

/// After a replay's last record, the team's last commands still come through this long.
const REPLAY_TAIL: Duration = Duration::from_millis(300);

fn simulator_address(args: &SslBridgeArgs, team: TeamColor) -> Result<SocketAddr> {
    let port = match (args.commands, team) {
        (CommandsArg::Grsim, _) => GRSIM_PORT,
        (_, TeamColor::Blue) => BLUE_CONTROL_PORT,
        (_, TeamColor::Yellow) => YELLOW_CONTROL_PORT,
    };
    if let Ok(address) = args.simulator.parse::<SocketAddr>() {
        return Ok(address);
    }
    let ip: std::net::IpAddr = args
        .simulator
        .parse()
        .with_context(|| format!("--simulator {:?}: an IP address or IP:port", args.simulator))?;
    Ok(SocketAddr::new(ip, port))
}

pub fn run(args: &SslBridgeArgs) -> Result<()> {
    let team = TeamColor::from(args.team);
    if !(args.status_every >= 0.0 && args.status_every.is_finite()) {
        anyhow::bail!(
            "--status-every must be 0 or more seconds, is {}",
            args.status_every
        );
    }
    let setup = match &args.config {
        Some(path) => roles::team_file::read(path).map_err(anyhow::Error::msg)?,
        None => roles::team_file::TeamSetup::bare(skills::MoveSkill::PdMove),
    };
    let field = setup.field.unwrap_or_else(vocab::FieldConfig::division_b);
    let robot = setup
        .robot
        .unwrap_or_else(|| vocab::robot::builtin().clone());
    let commands = match args.commands {
        CommandsArg::Sim => CommandSink::Simulation(simulator_address(args, team)?),
        CommandsArg::Grsim => CommandSink::GrSim(simulator_address(args, team)?),
        CommandsArg::Off => CommandSink::Off,
    };
    let lcm = lcm_rs::Lcm::new(&args.url)?;
    let source = match &args.replay {
        Some(path) => PacketSource::Replay {
            path: path.clone(),
            speed: args.speed,
        },
        None => PacketSource::Multicast,
    };
    let config = BridgeConfig {
        team,
        source: source.clone(),
        vision: args.vision,
        referee: args.referee,
        interface: args.interface,
        commands,
        field,
        robot,
    };
    let mut bridge = Bridge::new(config, lcm).map_err(anyhow::Error::msg)?;
    let input = match &source {
        PacketSource::Multicast => format!(
            "vision {}, referee {} on {}",
            args.vision, args.referee, args.interface
        ),
        PacketSource::Replay { path, speed } => {
            format!("replaying {} at {speed}x", path.display())
        }
    };
    eprintln!(
        "stp ssl-bridge: {} team; {input}; commands {:?}; LCM {}",
        team.name(),
        commands,
        args.url
    );
    let mut last_status = Instant::now();
    let mut replay_ended: Option<Instant> = None;
    while !crate::interrupt::requested() {
        if bridge.replay_finished() {
            let ended = *replay_ended.get_or_insert_with(Instant::now);
            if ended.elapsed() >= REPLAY_TAIL {
                break;
            }
        }
        bridge
            .turn(ssl_bridge::net::POLL)
            .map_err(anyhow::Error::msg)?;
        if args.status_every > 0.0
            && last_status.elapsed() >= Duration::from_secs_f64(args.status_every)
        {
            eprintln!("stp ssl-bridge: {}", bridge.status_line());
            last_status = Instant::now();
        }
    }
    eprintln!("stp ssl-bridge: {}", bridge.status_line());
    Ok(())
}
