//! What the SSL tests share: free ports and a server config on loopback.
#![allow(dead_code)]

use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};

use ssl_bridge::serve::server::ServerConfig;
use vocab::FieldConfig;

/// A UDP port nothing on this machine uses now.
pub fn free_port() -> u16 {
    UdpSocket::bind((Ipv4Addr::LOCALHOST, 0))
        .and_then(|s| s.local_addr())
        .map(|a| a.port())
        .expect("an ephemeral port")
}

/// A server on loopback with groups on free ports, control ports chosen by the system, on
/// Division B, nothing optional on.
pub fn loopback_server() -> ServerConfig {
    ServerConfig {
        interface: Ipv4Addr::LOCALHOST,
        vision: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), free_port()),
        referee: SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 1), free_port()),
        control_ports: [0, 0],
        field: FieldConfig::division_b(),
        robot: vocab::robot::builtin().clone(),
        tournament: false,
        simulator_control: None,
        record: None,
        sync: None,
    }
}
