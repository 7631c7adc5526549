//! The bridge at work: each turn it reads what arrived on the vision and referee groups (or,
//! replaying a league log, what is due) and publishes it on `VISION` and `REFEREE`, forwards the team's `COMMANDS_<TEAM>` to the
//! simulator, and reads the simulator's answers. Bad input is refused and counted; nothing
//! stops the bridge but its sockets failing.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::time::{Duration, Instant};

use lcm_rs::{Lcm, Received, Subscription};
use msgs::channels;
use msgs::stp::TeamCommands;
use prost::Message;
use ssl_proto::referee::Referee;
use ssl_proto::vision::{SslGeometryFieldSize, SslWrapperPacket};
use vocab::log_gate::LogGate;
use vocab::{FieldConfig, RobotConfig, TeamColor};

use crate::camera_merge::{CameraMerge, Inserted};
use crate::commands_out::{grsim_packet, robot_control};
use crate::net::{drain, join_multicast, sender, MAX_DATAGRAM};
use crate::referee_in::RefereeReader;
use crate::refusals::Refusals;
use crate::replay::Replay;
use crate::serve::geometry::field_from_geometry;
use crate::vision_in::read_frame;
use crate::vision_out::{field_geometry, vision_frame};

mod answers;
mod input;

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
/// The name a field from SSL-Vision's geometry goes by.
const GEOMETRY_FIELD_NAME: &str = "ssl-vision";
/// Datagrams read from one socket in one turn at most.
const DATAGRAMS_PER_TURN: usize = 256;
/// The longest a turn waits for the rest of a capture's cameras (a packet lost on the way).
const SETTLE_MAX: Duration = Duration::from_millis(2);
/// Before the cameras' phases are known, a turn waits until the socket is quiet this long.
const SETTLE_QUIET: Duration = Duration::from_micros(50);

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

/// Where the vision and referee packets come from.
#[derive(Debug, Clone, PartialEq)]
pub enum PacketSource {
    /// The multicast groups, joined on the interface.
    Multicast,
    /// A league log file, played at `speed` times its recorded pace.
    Replay {
        path: std::path::PathBuf,
        speed: f64,
    },
}

#[derive(Debug, Clone)]
pub struct BridgeConfig {
    pub team: TeamColor,
    pub source: PacketSource,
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

enum Input {
    Sockets {
        vision: UdpSocket,
        referee: UdpSocket,
    },
    Replay(Replay),
}

pub struct Bridge {
    config: BridgeConfig,
    lcm: Lcm,
    input: Input,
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
    geometry_errors: LogGate,
}

impl Bridge {
    pub fn new(config: BridgeConfig, lcm: Lcm) -> Result<Bridge, String> {
        let input = match &config.source {
            PacketSource::Multicast => Input::Sockets {
                vision: join_multicast(config.vision, config.interface)?,
                referee: join_multicast(config.referee, config.interface)?,
            },
            PacketSource::Replay { path, speed } => Input::Replay(Replay::open(path, *speed)?),
        };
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
            input,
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
            geometry_errors: LogGate::every_few_seconds(),
        })
    }

    pub fn refusals(&self) -> &Refusals {
        &self.refusals
    }

    pub fn traffic(&self) -> Traffic {
        self.traffic
    }

    /// True when a replayed log has been played to its end (never for live input).
    pub fn replay_finished(&self) -> bool {
        matches!(&self.input, Input::Replay(replay) if replay.finished())
    }

    /// The vision and referee packets that arrived (or, replaying, are due).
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
        let mut due = self.take_input(buffer)?;
        for data in &due.vision {
            self.on_vision(data);
        }
        if let Input::Sockets { .. } = self.input {
            self.settle(buffer)?;
            // After the vision: a referee message sent just after a capture comes with it.
            due.referee = self.read_referee(buffer)?;
        }
        // The referee first: a team reading both in one go applies the state before the frame
        // either way, and one reading between them does too (the order of one LCM URL holds).
        for data in &due.referee {
            self.on_referee(data)?;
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
        // Replaying, wait no longer than until the next record is due.
        let wait = match &mut self.input {
            Input::Replay(replay) => replay
                .until_next(Instant::now(), &mut self.refusals)
                .map_or(wait, |next| next.min(wait)),
            Input::Sockets { .. } => wait,
        };
        self.lcm
            .handle_timeout(wait)
            .map_err(|e| format!("LCM: {e}"))?;
        let mut packets = Vec::new();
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
        if let Some(geometry) = &packet.geometry {
            self.traffic.geometry_packets += 1;
            self.on_geometry(&geometry.field);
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

    /// SSL-Vision's field: the bridge bounds detections by it and tells the team (`FIELD`),
    /// every time it comes (a team started later learns it too); one that is not a field is
    /// refused and counted.
    fn on_geometry(&mut self, size: &SslGeometryFieldSize) {
        match field_from_geometry(size, &self.config.field, GEOMETRY_FIELD_NAME) {
            Ok(field) => {
                if field != self.config.field {
                    tracing::info!(
                        "geometry: the field is {} x {} m (was {} x {} m)",
                        field.length,
                        field.width,
                        self.config.field.length,
                        self.config.field.width
                    );
                }
                let message = field_geometry(&field);
                self.config.field = field;
                if let Err(e) = self.lcm.publish_message(channels::FIELD, &message) {
                    tracing::warn!("publishing FIELD: {e}");
                }
            }
            Err(e) => {
                vocab::warn_limited!(self.geometry_errors, "{e}: refused");
                self.refusals.count("vision: geometry that is not a field");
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
}
