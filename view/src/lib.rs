//! `stp view`: a field viewer in the browser, live from LCM or from a log, with the debug
//! shapes of teams and scripts (docs/viewer.md).

pub mod control;
pub mod driver;
pub mod protocol;
pub mod record;
pub mod replay;
pub mod server;
pub mod shapes;
pub mod snapshot;
pub mod state;

pub use driver::{ViewError, ViewOptions, Viewer};
