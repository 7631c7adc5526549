//! The synchronous simulation protocol: one `SimulationSyncRequest` datagram steps the simulator
//! `sim_step` seconds (one control period when unset) with its simulator command and robot
//! control applied, and is answered with one `SimulationSyncResponse`: the cameras' detection
//! frames of the state it ran to and the robot control's errors. The simulator starts paused
//! and runs only on requests (`SIM_CONTROL` with `run_periods`, in lockstep, waiting for nobody);
//! one request runs at a time. The request's robot control drives the team named at start
//! (the message carries no colour).

use std::net::{Ipv4Addr, SocketAddr, UdpSocket};

use lcm_rs::{Lcm, Received, Subscription};
use msgs::channels;
use msgs::stp::{SimControl, SimControlResult, VisionFrame};
use prost::Message;
use ssl_proto::simulation::{
    RobotControlResponse, SimulationSyncRequest, SimulationSyncResponse, SimulatorError,
};
use vocab::{RobotConfig, TeamColor};

use crate::net::drain;
use crate::refusals::Refusals;
use crate::serve::cameras::{detection_frames, Camera};
use crate::serve::control_in::team_commands;
use crate::serve::sim_command_in::simulator_request;
use crate::serve::{bind_port, control_results, simulator_error};

/// The sync port's `SIM_CONTROL` request ids start here (apart from the control port's).
pub const SYNC_REQUEST_ID_BASE: i64 = 0x5353_4C01_0000_0000;
/// The longest step one request may ask for, s.
pub const MAX_STEP_S: f64 = 60.0;

#[derive(Debug, Clone, PartialEq)]
pub struct SyncConfig {
    pub port: u16,
    /// The team the requests' robot control drives.
    pub team: TeamColor,
    /// The simulator's control period, s: steps are whole periods.
    pub period_s: f64,
}

struct Step {
    request_id: i64,
    from: SocketAddr,
    /// The simulation time the step ends at (half a period early, against rounding).
    until: f64,
    errors: Vec<SimulatorError>,
}

pub struct SyncPort {
    socket: UdpSocket,
    config: SyncConfig,
    results: Subscription<Received<SimControlResult>>,
    step: Option<Step>,
    next_request: i64,
    pub requests: u64,
}

impl SyncPort {
    pub fn bind(interface: Ipv4Addr, config: SyncConfig, lcm: &Lcm) -> Result<SyncPort, String> {
        let socket = bind_port(interface, config.port, "sync")?;
        let results = control_results(lcm, 16)?;
        Ok(SyncPort {
            socket,
            config,
            results,
            step: None,
            next_request: SYNC_REQUEST_ID_BASE,
            requests: 0,
        })
    }

    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.socket.local_addr().ok()
    }

    /// Takes a request when none runs; a request the simulator refused is answered at once.
    pub fn pump(
        &mut self,
        lcm: &Lcm,
        seen: Option<&VisionFrame>,
        robot: &RobotConfig,
        buffer: &mut [u8],
        refusals: &mut Refusals,
    ) -> Result<(), String> {
        for received in self.results.drain() {
            let result = received.message;
            let refused = !result.applied
                && self
                    .step
                    .as_ref()
                    .is_some_and(|s| s.request_id == result.request_id);
            if refused {
                if let Some(mut step) = self.step.take() {
                    step.errors.push(simulator_error(
                        "REFUSED",
                        format!(
                            "the simulator refused the step: {}: {}",
                            result.field, result.message
                        ),
                    ));
                    self.respond(step.from, Vec::new(), step.errors);
                }
            }
        }
        let mut datagrams = Vec::new();
        drain(&self.socket, buffer, 16, |data, from| {
            datagrams.push((data.to_vec(), from))
        })
        .map_err(|e| format!("reading the sync port: {e}"))?;
        for (data, from) in datagrams {
            if self.step.is_some() {
                refusals.count("sync: a request while the last one runs");
                continue;
            }
            let Ok(request) = SimulationSyncRequest::decode(data.as_slice()) else {
                refusals.count("sync: malformed packet");
                continue;
            };
            self.requests += 1;
            self.start(&request, from, lcm, seen, robot)?;
        }
        Ok(())
    }

    fn start(
        &mut self,
        request: &SimulationSyncRequest,
        from: SocketAddr,
        lcm: &Lcm,
        seen: Option<&VisionFrame>,
        robot: &RobotConfig,
    ) -> Result<(), String> {
        let mut errors = Vec::new();
        let period = self.config.period_s;
        let step = f64::from(request.sim_step.unwrap_or(period as f32));
        if !(step > 0.0 && step <= MAX_STEP_S) {
            errors.push(simulator_error(
                "INVALID_VALUE",
                format!("sim_step {step}: a step is above 0 and at most {MAX_STEP_S} s"),
            ));
            self.respond(from, Vec::new(), errors);
            return Ok(());
        }
        let periods = ((step / period).round() as i32).max(1);
        let request_id = self.next_request;
        self.next_request += 1;
        let mut control = SimControl {
            request_id,
            ..Default::default()
        };
        if let Some(command) = &request.simulator_command {
            let asked = simulator_request(command, seen, request_id);
            errors.extend(asked.errors);
            if asked.vision_port.is_some() {
                errors.push(simulator_error(
                    "UNSUPPORTED_IN_SYNC",
                    "config.vision_port: the detections come in the response",
                ));
            }
            if let Some(c) = asked.control {
                control = c;
            }
        }
        control.pause = SimControl::RESUME;
        control.run_periods = periods;
        if let Some(robot_control) = &request.robot_control {
            let frame = seen.map_or(0, |f| f.frame_number);
            let (commands, response) = team_commands(robot_control, self.config.team, frame, robot);
            errors.extend(response.errors);
            let channel = crate::commands_channel(self.config.team);
            lcm.publish_message(channel, &commands)
                .map_err(|e| format!("publishing {channel}: {e}"))?;
        }
        lcm.publish_message(channels::SIM_CONTROL, &control)
            .map_err(|e| format!("publishing SIM_CONTROL: {e}"))?;
        let now = seen.map_or(0.0, |f| f.send_time);
        self.step = Some(Step {
            request_id,
            from,
            until: now + f64::from(periods) * period - period / 2.0,
            errors,
        });
        Ok(())
    }

    /// A frame the simulator sent: the answer when it is the state the step ran to.
    pub fn on_frame(&mut self, frame: &VisionFrame, cameras: &[Camera], camera_frame: u32) {
        if !self
            .step
            .as_ref()
            .is_some_and(|s| frame.send_time >= s.until)
        {
            return;
        }
        if let Some(step) = self.step.take() {
            // The simulation set compiles the vision messages into its own module: the same
            // wire, another type.
            let detection = detection_frames(frame, cameras, camera_frame)
                .iter()
                .filter_map(|d| {
                    ssl_proto::simulation::SslDetectionFrame::decode(d.encode_to_vec().as_slice())
                        .ok()
                })
                .collect();
            self.respond(step.from, detection, step.errors);
        }
    }

    fn respond(
        &mut self,
        to: SocketAddr,
        detection: Vec<ssl_proto::simulation::SslDetectionFrame>,
        errors: Vec<SimulatorError>,
    ) {
        let response = SimulationSyncResponse {
            detection,
            robot_control_response: Some(RobotControlResponse {
                errors,
                feedback: Vec::new(),
            }),
        };
        // Best effort: a client gone is no reason to stop.
        let _ = self.socket.send_to(&response.encode_to_vec(), to);
    }
}
