//! The simulator control port (10300): simulator commands in, each passed on as a `SIM_CONTROL`
//! request and answered with a simulator response once the simulator's `SIM_CONTROL_RESULT`
//! for it arrives (the errors of the unsupported fields, and the simulator's refusal if any).
//!
//! Who may send: anyone who reaches the interface, except in tournament mode, where only the
//! addresses configured (by default this machine's loopback) may; the protocol asks that teams
//! cannot move the ball in a tournament.

use std::collections::VecDeque;
use std::net::{Ipv4Addr, SocketAddr, UdpSocket};

use lcm_rs::{Lcm, Received, Subscription};
use msgs::channels;
use msgs::stp::{SimControlResult, VisionFrame};
use prost::Message;
use ssl_proto::simulation::{SimulatorCommand, SimulatorError, SimulatorResponse};

use crate::net::drain;
use crate::refusals::Refusals;
use crate::serve::sim_command_in::simulator_request;
use crate::serve::{bind_port, control_results, simulator_error};

/// The server's `SIM_CONTROL` request ids start here, far from the small ids of other
/// requesters, so that it answers only its own requests ("SSL" in ASCII, shifted up).
pub const REQUEST_ID_BASE: i64 = 0x5353_4C00_0000_0000;
/// Requests waiting for the simulator's result at most; an older one is answered as lost.
const MAX_PENDING: usize = 64;
/// Datagrams read in one pump at most.
const DATAGRAMS_PER_PUMP: usize = 64;

/// Whose simulator commands are taken.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SimulatorControlFrom {
    Anyone,
    /// Only these addresses (tournament mode).
    Only(Vec<Ipv4Addr>),
}

impl SimulatorControlFrom {
    fn allows(&self, from: SocketAddr) -> bool {
        match (self, from) {
            (SimulatorControlFrom::Anyone, _) => true,
            (SimulatorControlFrom::Only(list), SocketAddr::V4(v4)) => list.contains(v4.ip()),
            (SimulatorControlFrom::Only(_), SocketAddr::V6(_)) => false,
        }
    }
}

struct Pending {
    request_id: i64,
    from: SocketAddr,
    errors: Vec<SimulatorError>,
}

pub struct SimulatorPort {
    socket: UdpSocket,
    results: Subscription<Received<SimControlResult>>,
    allowed: SimulatorControlFrom,
    pending: VecDeque<Pending>,
    next_request: i64,
    /// Simulator commands taken, and errors answered.
    pub commands: u64,
    pub errors: u64,
}

impl SimulatorPort {
    pub fn bind(
        interface: Ipv4Addr,
        port: u16,
        allowed: SimulatorControlFrom,
        lcm: &Lcm,
    ) -> Result<SimulatorPort, String> {
        let socket = bind_port(interface, port, "simulator control")?;
        let results = control_results(lcm, MAX_PENDING)?;
        Ok(SimulatorPort {
            socket,
            results,
            allowed,
            pending: VecDeque::new(),
            next_request: REQUEST_ID_BASE,
            commands: 0,
            errors: 0,
        })
    }

    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.socket.local_addr().ok()
    }

    /// Answers the requests the simulator has decided on, then takes new commands. Returns
    /// the vision port a command asked for, if any.
    pub fn pump(
        &mut self,
        lcm: &Lcm,
        seen: Option<&VisionFrame>,
        buffer: &mut [u8],
        refusals: &mut Refusals,
    ) -> Result<Option<u16>, String> {
        for received in self.results.drain() {
            self.answer(&received.message);
        }
        let mut datagrams = Vec::new();
        drain(&self.socket, buffer, DATAGRAMS_PER_PUMP, |data, from| {
            datagrams.push((data.to_vec(), from))
        })
        .map_err(|e| format!("reading simulator control: {e}"))?;
        let mut vision_port = None;
        for (data, from) in datagrams {
            if !self.allowed.allows(from) {
                refusals.count("simulator control: a sender not allowed (tournament mode)");
                continue;
            }
            let Ok(command) = SimulatorCommand::decode(data.as_slice()) else {
                refusals.count("simulator control: malformed packet");
                continue;
            };
            self.commands += 1;
            let request_id = self.next_request;
            self.next_request += 1;
            let request = simulator_request(&command, seen, request_id);
            vision_port = request.vision_port.or(vision_port);
            match request.control {
                Some(control) => {
                    lcm.publish_message(channels::SIM_CONTROL, &control)
                        .map_err(|e| format!("publishing SIM_CONTROL: {e}"))?;
                    if self.pending.len() == MAX_PENDING {
                        if let Some(mut lost) = self.pending.pop_front() {
                            lost.errors.push(simulator_error(
                                "NO_ANSWER",
                                "the simulator did not answer this request",
                            ));
                            self.respond(lost.from, lost.errors);
                        }
                    }
                    self.pending.push_back(Pending {
                        request_id,
                        from,
                        errors: request.errors,
                    });
                }
                None => self.respond(from, request.errors),
            }
        }
        Ok(vision_port)
    }

    fn answer(&mut self, result: &SimControlResult) {
        let Some(k) = self
            .pending
            .iter()
            .position(|p| p.request_id == result.request_id)
        else {
            return;
        };
        let Some(mut pending) = self.pending.remove(k) else {
            return;
        };
        if !result.applied {
            pending.errors.push(simulator_error(
                "REFUSED",
                format!(
                    "the simulator refused the command, nothing of it applied: {}: {}",
                    result.field, result.message
                ),
            ));
        }
        self.respond(pending.from, pending.errors);
    }

    fn respond(&mut self, to: SocketAddr, errors: Vec<SimulatorError>) {
        self.errors += errors.len() as u64;
        let response = SimulatorResponse { errors };
        // The answer is best effort: a sender gone is no reason to stop.
        let _ = self.socket.send_to(&response.encode_to_vec(), to);
    }
}
