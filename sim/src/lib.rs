//! The simulated SSL field: two teams of omnidirectional robots and a ball, with an automatic
//! referee, served over LCM (`node`) or driven in-process (`Simulator`).

pub mod ball;
pub mod ball_events;
pub mod config;
pub mod contacts;
pub mod control;
pub mod geometry;
pub mod ideal;
pub mod limiter;
pub mod load;
pub mod node;
pub mod placement;
pub mod realism;
pub mod referee;
pub mod restart_spot;
pub mod robot;
pub mod simulator;
pub mod watch;
pub mod wheels;
pub mod world;

pub use config::{ModelKind, StepMode, TeamColor};
pub use load::{ConfigError, SimConfig};
pub use node::{NodeOptions, Peer, SimNode, WaitFor};
pub use simulator::{SimStats, Simulator};
