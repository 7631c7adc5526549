//! The bridge at work: each turn it reads what arrived on the vision and referee groups and
//! publishes it on `VISION` and `REFEREE`, forwards the team's `COMMANDS_<TEAM>` to the
//! simulator, and reads the simulator's answers. Bad input is refused and counted; nothing
//! stops the bridge but its sockets failing.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::time::Duration;

use lcm_rs::{Lcm, Received, Subscription};
use msgs::channels;
use msgs::stp::TeamCommands;
use prost::Message;
use ssl_proto::referee::Referee;
use ssl_proto::simulation::RobotControlResponse;
use ssl_proto::vision::SslWrapperPacket;
use vocab::log_gate::LogGate;
use vocab::{FieldConfig, RobotConfig, TeamColor};

use crate::camera_merge::{CameraMerge, Inserted};
use crate::commands_out::{grsim_packet, robot_control};
use crate::net::{drain, join_multicast, sender, MAX_DATAGRAM};
use crate::referee_in::RefereeReader;
use crate::refusals::Refusals;
use crate::vision_in::read_frame;
use crate::vision_out::vision_frame;

/// SSL-Vision's group; simulators send on port 10020 of it.
pub const VISION_GROUP: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), 10006);
/// The game controller's group.
pub const REFEREE_GROUP: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 1), 10003);
/// The simulation protocol's robot control ports.
pub const BLUE_CONTROL_PORT: u16 = 10301;
pub const YELLOW_CONTROL_PORT: u16 = 10302;
/// The simulation protocol's simulator control port.
pub const SIMULATOR_CONTROL_PORT: u16 = 10300;
/// grSim's command port.
pub const GRSIM_PORT: u16 = 20011;
/// Datagrams read from one socket in one turn at most.
const DATAGRAMS_PER_TURN: usize = 256;

/// Where the team's commands go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandSink {
    /// The simulation protocol's robot control, answered with robot control responses.
    Simulation(SocketAddr),
    /// grSim's legacy packet.
    GrSim(SocketAddr),
    /// Nowhere (a real field, where the team's own radio drives the robots).
    Off,
}

#[derive(Debug, Clone)]
pub struct BridgeConfig {
    pub team: TeamColor,
    pub vision: SocketAddrV4,
    pub referee: SocketAddrV4,
    /// The interface the groups are joined on and commands sent from.
    pub interface: Ipv4Addr,
    pub commands: CommandSink,
    pub field: FieldConfig,
    pub robot: RobotConfig,
}

/// What went through, for the status line.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Traffic {
    pub vision_packets: u64,
    pub geometry_packets: u64,
    pub frames_published: u64,
    pub referee_published: u64,
    pub commands_sent: u64,
    pub simulator_errors: u64,
    pub ball_contacts: u64,
}

pub struct Bridge {
    config: BridgeConfig,
    lcm: Lcm,
    vision: UdpSocket,
    referee: UdpSocket,
    out: Option<UdpSocket>,
    commands: Subscription<Received<TeamCommands>>,
    merge: CameraMerge,
    reader: RefereeReader,
    refusals: Refusals,
    traffic: Traffic,
    last_capture: f64,
    /// The vision time the team's clock counts from, s.
    clock_origin: Option<f64>,
    buffer: Vec<u8>,
    simulator_errors: LogGate,
}

impl Bridge {
    pub fn new(config: BridgeConfig, lcm: Lcm) -> Result<Bridge, String> {
        let vision = join_multicast(config.vision, config.interface)?;
        let referee = join_multicast(config.referee, config.interface)?;
        let out = match config.commands {
            CommandSink::Off => None,
            _ => Some(sender(config.interface)?),
        };
        let channel = crate::commands_channel(config.team);
        let commands = lcm
            .subscribe_message::<TeamCommands>(channel)
            .map_err(|e| format!("subscribing to {channel}: {e}"))?;
        commands.keep_newest(64);
        Ok(Bridge {
            config,
            lcm,
            vision,
            referee,
            out,
            commands,
            merge: CameraMerge::default(),
            reader: RefereeReader::default(),
            refusals: Refusals::default(),
            traffic: Traffic::default(),
            last_capture: 0.0,
            clock_origin: None,
            buffer: vec![0; MAX_DATAGRAM],
            simulator_errors: LogGate::every_few_seconds(),
        })
    }

    pub fn refusals(&self) -> &Refusals {
        &self.refusals
    }

    pub fn traffic(&self) -> Traffic {
        self.traffic
    }

    /// One line for people: what went through and what was refused.
    pub fn status_line(&self) -> String {
        let t = self.traffic;
        format!(
            "vision {} packets ({} geometry) -> {} frames; referee {}; commands {} sent, {} \
             simulator errors, {} ball contacts; {}",
            t.vision_packets,
            t.geometry_packets,
            t.frames_published,
            t.referee_published,
            t.commands_sent,
            t.simulator_errors,
            t.ball_contacts,
            self.refusals
        )
    }

    /// One turn: the sockets drained, LCM handled for up to `wait`, commands forwarded.
    pub fn turn(&mut self, wait: Duration) -> Result<(), String> {
        let mut buffer = std::mem::take(&mut self.buffer);
        let result = self.turn_with(&mut buffer, wait);
        self.buffer = buffer;
        result
    }

    fn turn_with(&mut self, buffer: &mut [u8], wait: Duration) -> Result<(), String> {
        let mut packets = Vec::new();
        drain(&self.vision, buffer, DATAGRAMS_PER_TURN, |data, _| {
            packets.push(data.to_vec())
        })
        .map_err(|e| format!("reading vision on {}: {e}", self.config.vision))?;
        for data in packets.drain(..) {
            self.on_vision(&data);
        }
        // After every frame that arrived: cameras triggered together make one view.
        for view in self.merge.take_views() {
            self.last_capture = view.capture;
            self.traffic.frames_published += 1;
            // The team's clock starts at the bridge's first frame: SSL-Vision stamps captures in
            // seconds since 1970, and a team playing at 1.8e9 s did not take its kickoff.
            let origin = *self.clock_origin.get_or_insert(view.capture.floor());
            let frame = vision_frame(&view, self.traffic.frames_published as i64, origin);
            self.lcm
                .publish_message(channels::VISION, &frame)
                .map_err(|e| format!("publishing VISION: {e}"))?;
        }
        drain(&self.referee, buffer, DATAGRAMS_PER_TURN, |data, _| {
            packets.push(data.to_vec())
        })
        .map_err(|e| format!("reading the referee on {}: {e}", self.config.referee))?;
        for data in packets.drain(..) {
            self.on_referee(&data)?;
        }
        self.lcm
            .handle_timeout(wait)
            .map_err(|e| format!("LCM: {e}"))?;
        for received in self.commands.drain() {
            self.on_commands(&received.message)?;
        }
        if let Some(out) = &self.out {
            drain(out, buffer, DATAGRAMS_PER_TURN, |data, _| {
                packets.push(data.to_vec())
            })
            .map_err(|e| format!("reading the simulator's answers: {e}"))?;
        }
        for data in packets.drain(..) {
            self.on_answer(&data);
        }
        Ok(())
    }

    fn on_vision(&mut self, data: &[u8]) {
        let Ok(packet) = SslWrapperPacket::decode(data) else {
            self.refusals.count("vision: malformed packet");
            return;
        };
        self.traffic.vision_packets += 1;
        if packet.geometry.is_some() {
            self.traffic.geometry_packets += 1;
        }
        let Some(detection) = packet.detection else {
            return;
        };
        let Some(frame) = read_frame(&detection, &self.config.field, &mut self.refusals) else {
            return;
        };
        match self.merge.insert(frame) {
            Inserted::Kept => {}
            Inserted::Older => self
                .refusals
                .count("vision: frame older than its camera's last"),
            Inserted::Ahead => self
                .refusals
                .count("vision: capture far ahead, not confirmed"),
            Inserted::NotFinite => self.refusals.count("vision: non-finite time"),
            Inserted::Restarted => {
                tracing::info!("vision: the cameras' clock started again");
                self.clock_origin = None;
            }
        }
    }

    fn on_referee(&mut self, data: &[u8]) -> Result<(), String> {
        let Ok(msg) = Referee::decode(data) else {
            self.refusals.count("referee: malformed packet");
            return Ok(());
        };
        let Some(state) = self.reader.read(&msg, &mut self.refusals) else {
            return Ok(());
        };
        self.traffic.referee_published += 1;
        self.lcm
            .publish_message(channels::REFEREE, &state)
            .map_err(|e| format!("publishing REFEREE: {e}"))
    }

    fn on_commands(&mut self, commands: &TeamCommands) -> Result<(), String> {
        if commands.team != self.config.team.wire() {
            self.refusals.count("commands: the other team's");
            return Ok(());
        }
        let Some(out) = &self.out else {
            return Ok(());
        };
        let (bytes, to) = match self.config.commands {
            CommandSink::Simulation(to) => (
                robot_control(commands, &self.config.robot, &mut self.refusals).encode_to_vec(),
                to,
            ),
            CommandSink::GrSim(to) => (
                grsim_packet(
                    commands,
                    self.config.team == TeamColor::Yellow,
                    self.last_capture,
                    &self.config.robot,
                    &mut self.refusals,
                )
                .encode_to_vec(),
                to,
            ),
            CommandSink::Off => return Ok(()),
        };
        match out.send_to(&bytes, to) {
            Ok(_) => self.traffic.commands_sent += 1,
            // Nobody listening yet (a simulator not started): counted, not fatal.
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {
                self.refusals.count("commands: simulator not listening")
            }
            Err(e) => return Err(format!("sending commands to {to}: {e}")),
        }
        Ok(())
    }

    fn on_answer(&mut self, data: &[u8]) {
        if matches!(self.config.commands, CommandSink::GrSim(_)) {
            return;
        }
        let Ok(response) = RobotControlResponse::decode(data) else {
            self.refusals.count("simulator: malformed answer");
            return;
        };
        for error in &response.errors {
            self.traffic.simulator_errors += 1;
            vocab::warn_limited!(
                self.simulator_errors,
                "simulator error {}: {}",
                error.code.as_deref().unwrap_or("(no code)"),
                error.message.as_deref().unwrap_or("")
            );
        }
        self.traffic.ball_contacts += response
            .feedback
            .iter()
            .filter(|f| f.dribbler_ball_contact == Some(true))
            .count() as u64;
    }
}
