//! `stp sim`'s SSL options: what the simulator serves to SSL AIs, on which addresses, and who
//! may control it.

use std::net::{Ipv4Addr, SocketAddrV4};

use anyhow::{bail, Result};
use clap::Args;
use ssl_bridge::bridge::{BLUE_CONTROL_PORT, REFEREE_GROUP, YELLOW_CONTROL_PORT};
use ssl_bridge::serve::server::{ServerConfig, SIM_VISION_GROUP};
use ssl_bridge::serve::simulator_port::SimulatorControlFrom;
use ssl_bridge::serve::sync_port::SyncConfig;
use vocab::{FieldConfig, RobotConfig, TeamColor};

#[derive(Debug, Clone, Args)]
pub struct SslServeArgs {
    /// Serve the SSL world too: camera detection frames and geometry on 224.5.23.2:10020, the
    /// referee on 224.5.23.1:10003, robot control taken on UDP 10301 (blue) and 10302 (yellow)
    /// and answered. Runs in real time unless --mode says otherwise.
    #[arg(long)]
    pub ssl: bool,
    /// The interface the SSL side binds and sends on (its IPv4 address); 127.0.0.1 keeps it on
    /// this machine.
    #[arg(long, default_value_t = Ipv4Addr::LOCALHOST)]
    pub ssl_interface: Ipv4Addr,
    /// Tournament mode: each team's robot control is taken from the first address that sends
    /// it only, and simulator commands only from --ssl-simulator-control-from.
    #[arg(long)]
    pub ssl_tournament: bool,
    /// The SSL vision group and port.
    #[arg(long, default_value_t = SIM_VISION_GROUP)]
    pub ssl_vision: SocketAddrV4,
    /// The SSL referee group and port.
    #[arg(long, default_value_t = REFEREE_GROUP)]
    pub ssl_referee: SocketAddrV4,
    /// The robot control ports: blue,yellow.
    #[arg(long, value_delimiter = ',', default_values_t = [BLUE_CONTROL_PORT, YELLOW_CONTROL_PORT])]
    pub ssl_control_ports: Vec<u16>,
    /// Take simulator commands (teleport the ball and robots, pause and resume, the vision
    /// port) on this UDP port (the protocol's is 10300). Off unless given.
    #[arg(long, num_args = 0..=1, default_missing_value = "10300")]
    pub ssl_simulator_control: Option<u16>,
    /// Tournament mode: the addresses simulator commands are taken from (comma-separated).
    #[arg(long, value_delimiter = ',', default_values_t = [Ipv4Addr::LOCALHOST])]
    pub ssl_simulator_control_from: Vec<Ipv4Addr>,
    /// Write every SSL vision and referee packet sent into this league log file (gzip when
    /// the name ends in .gz); `stp log show` reads it, `stp ssl-bridge --replay` plays it.
    #[arg(long)]
    pub record: Option<std::path::PathBuf>,
    /// The synchronous protocol on this UDP port: the simulator starts paused and steps only
    /// when a SimulationSyncRequest asks, answering with the cameras' detections (lockstep,
    /// waiting for no team). Off unless given.
    #[arg(long)]
    pub ssl_sync: Option<u16>,
    /// With --ssl-sync: the team whose robots the requests' robot control drives.
    #[arg(long, default_value = "blue")]
    pub ssl_sync_team: TeamColor,
}

impl Default for SslServeArgs {
    fn default() -> Self {
        SslServeArgs {
            ssl: false,
            ssl_interface: Ipv4Addr::LOCALHOST,
            ssl_tournament: false,
            ssl_vision: SIM_VISION_GROUP,
            ssl_referee: REFEREE_GROUP,
            ssl_control_ports: vec![BLUE_CONTROL_PORT, YELLOW_CONTROL_PORT],
            ssl_simulator_control: None,
            ssl_simulator_control_from: vec![Ipv4Addr::LOCALHOST],
            record: None,
            ssl_sync: None,
            ssl_sync_team: TeamColor::Blue,
        }
    }
}

impl SslServeArgs {
    /// The SSL server's config, when `--ssl` asks for one.
    pub fn server_config(
        &self,
        field: &FieldConfig,
        robot: &RobotConfig,
        control_period_s: f64,
    ) -> Result<Option<ServerConfig>> {
        if !self.ssl {
            if self.ssl_simulator_control.is_some() {
                bail!("--ssl-simulator-control needs --ssl");
            }
            if self.record.is_some() {
                bail!("--record writes the SSL side's packets: it needs --ssl");
            }
            if self.ssl_sync.is_some() {
                bail!("--ssl-sync needs --ssl");
            }
            return Ok(None);
        }
        let control_ports = match self.ssl_control_ports.as_slice() {
            [blue, yellow] => [*blue, *yellow],
            _ => bail!("--ssl-control-ports takes two ports: blue,yellow"),
        };
        let from = if self.ssl_tournament {
            SimulatorControlFrom::Only(self.ssl_simulator_control_from.clone())
        } else {
            SimulatorControlFrom::Anyone
        };
        Ok(Some(ServerConfig {
            interface: self.ssl_interface,
            vision: self.ssl_vision,
            referee: self.ssl_referee,
            control_ports,
            field: field.clone(),
            robot: robot.clone(),
            tournament: self.ssl_tournament,
            simulator_control: self.ssl_simulator_control.map(|port| (port, from)),
            record: self.record.clone(),
            sync: self.ssl_sync.map(|port| SyncConfig {
                port,
                team: self.ssl_sync_team,
                period_s: control_period_s,
            }),
        }))
    }

    /// One line on what is served where.
    pub fn describe(&self) -> String {
        let simulator = match self.ssl_simulator_control {
            Some(port) if self.ssl_tournament => format!(
                ", simulator control {port} from {:?}",
                self.ssl_simulator_control_from
            ),
            Some(port) => format!(", simulator control {port}"),
            None => String::new(),
        };
        let sync = match self.ssl_sync {
            Some(port) => format!(
                ", synchronous on {port} ({} robots)",
                self.ssl_sync_team.name()
            ),
            None => String::new(),
        };
        let record = match &self.record {
            Some(path) => format!(", recording to {}", path.display()),
            None => String::new(),
        };
        format!(
            "SSL on {}: vision {}, referee {}, robot control (blue, yellow) {:?}{simulator}{sync}{record}{}",
            self.ssl_interface,
            self.ssl_vision,
            self.ssl_referee,
            self.ssl_control_ports,
            if self.ssl_tournament {
                ", tournament mode"
            } else {
                ""
            }
        )
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    #[derive(Parser)]
    struct Wrapper {
        #[command(flatten)]
        ssl: super::SslServeArgs,
    }

    #[test]
    fn the_bare_simulator_control_flag_means_the_protocols_port() {
        let args = Wrapper::parse_from(["x", "--ssl", "--ssl-simulator-control"]);
        assert_eq!(
            args.ssl.ssl_simulator_control,
            Some(ssl_bridge::bridge::SIMULATOR_CONTROL_PORT)
        );
        let args = Wrapper::parse_from(["x", "--ssl"]);
        assert_eq!(args.ssl.ssl_simulator_control, None);
        let defaults = super::SslServeArgs::default();
        assert_eq!(args.ssl.ssl_control_ports, defaults.ssl_control_ports);
        assert_eq!(args.ssl.ssl_vision, defaults.ssl_vision);
    }
}
