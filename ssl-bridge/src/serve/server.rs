//! The SSL side of `stp sim --ssl`: every new capture on the simulator's `VISION` goes out as
//! the cameras' detection frames (with the geometry every so often) on the vision group, every
//! `REFEREE` state as a referee message on the referee group, and robot control arriving on the
//! teams' ports goes in as `COMMANDS_<TEAM>`, each answered with a robot control response.
//! Simulator commands (teleports, pause) are taken on the simulator control port when it is
//! asked for ([`crate::serve::simulator_port`]). Sockets bind to the configured interface
//! (127.0.0.1 unless told otherwise). In tournament mode a team's control is taken from the
//! first address that sent it only.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};

use lcm_rs::{Lcm, Received, Subscription};
use msgs::channels;
use msgs::stp::{RefereeState, VisionFrame};
use prost::Message;
use socket2::{Domain, Protocol, Socket, Type};
use ssl_proto::simulation::{RobotControl, RobotFeedback};
use ssl_proto::vision::SslWrapperPacket;
use vocab::{FieldConfig, RobotConfig, TeamColor};

use crate::log_file::{now_ns, LogWriter, MessageType};
use crate::net::{drain, MAX_DATAGRAM};
use crate::refusals::Refusals;
use crate::serve::cameras::{detection_frames, Camera};
use crate::serve::control_in::team_commands;
use crate::serve::geometry::geometry;
use crate::serve::referee_out::referee_message;
use crate::serve::simulator_port::{SimulatorControlFrom, SimulatorPort};
use crate::serve::sync_port::{SyncConfig, SyncPort};

/// Where simulators send vision.
pub const SIM_VISION_GROUP: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), 10020);
/// Camera frames between geometry packets (SSL-Vision sends geometry a few times a second).
const GEOMETRY_EVERY: u32 = 30;
/// Datagrams read from a team's port in one pump at most.
const DATAGRAMS_PER_PUMP: usize = 64;

#[derive(Debug, Clone)]
pub struct ServerConfig {
    pub interface: Ipv4Addr,
    pub vision: SocketAddrV4,
    pub referee: SocketAddrV4,
    /// Robot control ports, blue and yellow.
    pub control_ports: [u16; 2],
    pub field: FieldConfig,
    pub robot: RobotConfig,
    pub tournament: bool,
    /// The simulator control port, when simulator commands are taken at all, and from whom.
    pub simulator_control: Option<(u16, SimulatorControlFrom)>,
    /// Write every vision and referee packet sent into this league log file.
    pub record: Option<std::path::PathBuf>,
    /// The synchronous protocol's port, when the simulator steps on request.
    pub sync: Option<SyncConfig>,
}

#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct ServerTraffic {
    pub camera_frames_sent: u64,
    pub referee_sent: u64,
    pub controls_received: u64,
    pub control_errors: u64,
    pub simulator_commands: u64,
    pub simulator_errors: u64,
}

pub struct SslServer {
    config: ServerConfig,
    lcm: Lcm,
    cameras: Vec<Camera>,
    frames: Subscription<Received<VisionFrame>>,
    states: Subscription<Received<RefereeState>>,
    out: UdpSocket,
    /// Blue's and yellow's robot control sockets.
    control: [UdpSocket; 2],
    /// In tournament mode, the address each team's control comes from.
    sources: [Option<SocketAddr>; 2],
    simulator: Option<SimulatorPort>,
    sync: Option<SyncPort>,
    /// The simulator's newest frame: what a teleport leaves unset keeps its value; the frame
    /// number commands answer; its capture (its simulation time) tells a new capture from a
    /// repeat (the capture's wall clock is recomputed every frame and wobbles by microseconds).
    seen: Option<VisionFrame>,
    recorder: Option<LogWriter>,
    /// The robot whose dribbler holds the ball, as the simulator last said.
    ball_contact: Option<(TeamColor, u32)>,
    camera_frames: u32,
    command_since: Option<(i32, u64)>,
    refusals: Refusals,
    traffic: ServerTraffic,
    buffer: Vec<u8>,
}

fn multicast_sender(interface: Ipv4Addr) -> Result<UdpSocket, String> {
    let fail = |e: std::io::Error| format!("a multicast sending socket on {interface}: {e}");
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP)).map_err(fail)?;
    socket
        .bind(&SocketAddrV4::new(interface, 0).into())
        .map_err(fail)?;
    if !interface.is_unspecified() {
        socket.set_multicast_if_v4(&interface).map_err(fail)?;
    }
    socket.set_multicast_loop_v4(true).map_err(fail)?;
    socket.set_multicast_ttl_v4(1).map_err(fail)?;
    Ok(socket.into())
}

impl SslServer {
    pub fn new(config: ServerConfig, lcm: Lcm) -> Result<SslServer, String> {
        let frames = lcm
            .subscribe_message::<VisionFrame>(channels::VISION)
            .map_err(|e| format!("subscribing to VISION: {e}"))?;
        frames.keep_newest(16);
        let states = lcm
            .subscribe_message::<RefereeState>(channels::REFEREE)
            .map_err(|e| format!("subscribing to REFEREE: {e}"))?;
        states.keep_newest(16);
        let bind = |port: u16| crate::serve::bind_port(config.interface, port, "robot control");
        let control = [
            bind(config.control_ports[0])?,
            bind(config.control_ports[1])?,
        ];
        let simulator = match &config.simulator_control {
            Some((port, from)) => Some(SimulatorPort::bind(
                config.interface,
                *port,
                from.clone(),
                &lcm,
            )?),
            None => None,
        };
        let sync = match &config.sync {
            Some(sync) => Some(SyncPort::bind(config.interface, sync.clone(), &lcm)?),
            None => None,
        };
        let recorder = match &config.record {
            Some(path) => Some(LogWriter::create(path)?),
            None => None,
        };
        Ok(SslServer {
            cameras: Camera::for_field(&config.field),
            simulator,
            sync,
            recorder,
            ball_contact: None,
            seen: None,
            out: multicast_sender(config.interface)?,
            config,
            lcm,
            frames,
            states,
            control,
            sources: [None; 2],
            camera_frames: 0,
            command_since: None,
            refusals: Refusals::default(),
            traffic: ServerTraffic::default(),
            buffer: vec![0; MAX_DATAGRAM],
        })
    }

    pub fn traffic(&self) -> ServerTraffic {
        let mut traffic = self.traffic;
        if let Some(port) = &self.simulator {
            traffic.simulator_commands = port.commands;
            traffic.simulator_errors = port.errors;
        }
        traffic
    }

    /// The robot whose dribbler holds the ball now (the simulator's truth, for the robot
    /// control responses' feedback).
    pub fn set_ball_contact(&mut self, robot: Option<(TeamColor, u32)>) {
        self.ball_contact = robot;
    }

    /// The sync port actually bound, when there is one.
    pub fn sync_address(&self) -> Option<SocketAddr> {
        self.sync.as_ref().and_then(SyncPort::local_addr)
    }

    /// The simulator control port actually bound, when there is one.
    pub fn simulator_address(&self) -> Option<SocketAddr> {
        self.simulator.as_ref().and_then(SimulatorPort::local_addr)
    }

    pub fn refusals(&self) -> &Refusals {
        &self.refusals
    }

    /// The control ports actually bound (port 0 in the config: chosen by the system).
    pub fn control_addresses(&self) -> [Option<SocketAddr>; 2] {
        [
            self.control[0].local_addr().ok(),
            self.control[1].local_addr().ok(),
        ]
    }

    pub fn status_line(&self) -> String {
        let t = self.traffic();
        let simulator = match &self.simulator {
            Some(_) => format!(
                "{} simulator commands ({} errors answered); ",
                t.simulator_commands, t.simulator_errors
            ),
            None => String::new(),
        };
        format!(
            "ssl: {} camera frames, {} referee messages sent; {} robot controls received ({} \
             errors answered); {simulator}{}",
            t.camera_frames_sent,
            t.referee_sent,
            t.controls_received,
            t.control_errors,
            self.refusals
        )
    }

    /// Sends what the simulator published since the last pump and takes in robot control.
    pub fn pump(&mut self) -> Result<(), String> {
        for received in self.frames.drain() {
            self.on_frame(&received.message)?;
        }
        for received in self.states.drain() {
            self.on_referee(&received.message)?;
        }
        let mut buffer = std::mem::take(&mut self.buffer);
        let result = self
            .take_control(&mut buffer)
            .and_then(|()| self.take_simulator_commands(&mut buffer))
            .and_then(|()| self.take_sync_requests(&mut buffer));
        self.buffer = buffer;
        result
    }

    fn take_sync_requests(&mut self, buffer: &mut [u8]) -> Result<(), String> {
        let Some(port) = &mut self.sync else {
            return Ok(());
        };
        port.pump(
            &self.lcm,
            self.seen.as_ref(),
            &self.config.robot,
            buffer,
            &mut self.refusals,
        )
    }

    fn take_simulator_commands(&mut self, buffer: &mut [u8]) -> Result<(), String> {
        let Some(port) = &mut self.simulator else {
            return Ok(());
        };
        let vision_port = port.pump(&self.lcm, self.seen.as_ref(), buffer, &mut self.refusals)?;
        if let Some(vision_port) = vision_port {
            self.config.vision = SocketAddrV4::new(*self.config.vision.ip(), vision_port);
        }
        Ok(())
    }

    /// Ends the recording, writing what is buffered; returns the records written.
    pub fn finish_recording(&mut self) -> Result<Option<u64>, String> {
        match &mut self.recorder {
            Some(recorder) => recorder.finish().map(|()| Some(recorder.records)),
            None => Ok(None),
        }
    }

    fn send(&mut self, bytes: &[u8], to: SocketAddrV4, kind: MessageType) -> Result<(), String> {
        if let Some(recorder) = &mut self.recorder {
            recorder.write(now_ns(), kind, bytes)?;
        }
        self.out
            .send_to(bytes, to)
            .map(|_| ())
            .map_err(|e| format!("sending to {to}: {e}"))
    }

    fn on_frame(&mut self, frame: &VisionFrame) -> Result<(), String> {
        if let Some(sync) = &mut self.sync {
            sync.on_frame(frame, &self.cameras, self.camera_frames);
        }
        // The simulator repeats a capture until its camera takes the next one.
        let repeated = self
            .seen
            .as_ref()
            .is_some_and(|seen| seen.sim_time == frame.sim_time);
        self.seen = Some(frame.clone());
        if repeated {
            return Ok(());
        }
        let detections = detection_frames(frame, &self.cameras, self.camera_frames);
        for (k, detection) in detections.into_iter().enumerate() {
            let with_geometry = k == 0 && self.camera_frames % GEOMETRY_EVERY == 0;
            let packet = SslWrapperPacket {
                detection: Some(detection),
                geometry: with_geometry.then(|| geometry(&self.config.field, &self.cameras)),
                ..Default::default()
            };
            self.send(
                &packet.encode_to_vec(),
                self.config.vision,
                MessageType::Vision2014,
            )?;
            self.traffic.camera_frames_sent += 1;
        }
        self.camera_frames = self.camera_frames.wrapping_add(1);
        Ok(())
    }

    fn on_referee(&mut self, state: &RefereeState) -> Result<(), String> {
        let now = self.seen.as_ref().map_or(0, |f| f.capture_time_us).max(0) as u64;
        let since = match self.command_since {
            Some((counter, since)) if counter == state.command_counter => since,
            _ => {
                self.command_since = Some((state.command_counter, now));
                now
            }
        };
        let Some(msg) = referee_message(state, now, since) else {
            self.refusals
                .count("referee: a state with an unknown command or stage");
            return Ok(());
        };
        self.send(
            &msg.encode_to_vec(),
            self.config.referee,
            MessageType::Referee2013,
        )?;
        self.traffic.referee_sent += 1;
        Ok(())
    }

    fn take_control(&mut self, buffer: &mut [u8]) -> Result<(), String> {
        let frame_number = self.seen.as_ref().map_or(0, |f| f.frame_number);
        for (k, team) in [TeamColor::Blue, TeamColor::Yellow].into_iter().enumerate() {
            let mut datagrams = Vec::new();
            drain(
                &self.control[k],
                buffer,
                DATAGRAMS_PER_PUMP,
                |data, from| datagrams.push((data.to_vec(), from)),
            )
            .map_err(|e| format!("reading {} robot control: {e}", team.name()))?;
            for (data, from) in datagrams {
                if self.config.tournament {
                    let source = *self.sources[k].get_or_insert(from);
                    if source != from {
                        self.refusals.count("control: a second source address");
                        continue;
                    }
                }
                let Ok(control) = RobotControl::decode(data.as_slice()) else {
                    self.refusals.count("control: malformed packet");
                    continue;
                };
                self.traffic.controls_received += 1;
                let (commands, mut response) =
                    team_commands(&control, team, frame_number, &self.config.robot);
                // Feedback for every robot commanded: whether the ball is at its dribbler.
                response.feedback = commands
                    .commands
                    .iter()
                    .map(|c| RobotFeedback {
                        id: c.id as u32,
                        dribbler_ball_contact: Some(self.ball_contact == Some((team, c.id as u32))),
                        custom: None,
                    })
                    .collect();
                self.traffic.control_errors += response.errors.len() as u64;
                let channel = crate::commands_channel(team);
                self.lcm
                    .publish_message(channel, &commands)
                    .map_err(|e| format!("publishing {channel}: {e}"))?;
                // The answer is best effort: a sender gone is no reason to stop.
                let _ = self.control[k].send_to(&response.encode_to_vec(), from);
            }
        }
        Ok(())
    }
}
