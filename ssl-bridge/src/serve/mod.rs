//! The other direction: the project's simulated world served to any SSL AI (`stp sim --ssl`).
//!
//! - [`geometry`]: the field config as SSL-Vision's geometry packet (and back, for the bridge).
//! - [`cameras`]: one `VISION` frame split into the detection frames of overlapping cameras.
//! - [`referee_out`]: `referee_state` as the game controller's referee message.
//! - [`control_in`]: the simulation protocol's robot control read into `team_commands`, with
//!   the response that names what is not supported.
//! - [`sim_command_in`]: the simulator command (teleports, pause, config) read into a
//!   `SIM_CONTROL` request, with errors for what is not supported.
//! - [`simulator_port`]: the simulator control port that takes those commands and answers them.
//! - [`server`]: the sockets and the simulator node's peer that runs them.

pub mod cameras;
pub mod control_in;
pub mod geometry;
pub mod referee_out;
pub mod server;
pub mod sim_command_in;
pub mod simulator_port;
pub mod sync_port;

/// A non-blocking UDP socket on `interface:port`, `what` named in its errors.
pub(crate) fn bind_port(
    interface: std::net::Ipv4Addr,
    port: u16,
    what: &str,
) -> Result<std::net::UdpSocket, String> {
    let socket = std::net::UdpSocket::bind(std::net::SocketAddrV4::new(interface, port))
        .map_err(|e| format!("{what} port {interface}:{port}: {e}"))?;
    socket
        .set_nonblocking(true)
        .map_err(|e| format!("{what} port {port}: {e}"))?;
    Ok(socket)
}

/// The simulator's answers to `SIM_CONTROL` requests, the newest `keep` of them.
pub(crate) fn control_results(
    lcm: &lcm_rs::Lcm,
    keep: usize,
) -> Result<lcm_rs::Subscription<lcm_rs::Received<msgs::stp::SimControlResult>>, String> {
    let results = lcm
        .subscribe_message::<msgs::stp::SimControlResult>(msgs::channels::SIM_CONTROL_RESULT)
        .map_err(|e| format!("subscribing to SIM_CONTROL_RESULT: {e}"))?;
    results.keep_newest(keep);
    Ok(results)
}

/// A simulation protocol error: a code a program can act on, a message a person can.
pub(crate) fn simulator_error(
    code: &str,
    message: impl Into<String>,
) -> ssl_proto::simulation::SimulatorError {
    ssl_proto::simulation::SimulatorError {
        code: Some(code.into()),
        message: Some(message.into()),
    }
}
