//! Safe Rust bindings over the LCM C library (`liblcm`), and the LCM wire codec that generated
//! message types build on.
//!
//! ```no_run
//! use std::time::Duration;
//! let lcm = lcm_rs::Lcm::new("memq://")?;
//! let sub = lcm.subscribe("PING")?;
//! let _dispatcher = lcm.spawn_dispatcher()?;
//! lcm.publish("PING", b"hello")?;
//! let msg = sub.recv_timeout(Duration::from_secs(1)).expect("delivered");
//! assert_eq!(msg.data, b"hello");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod codec;
mod dispatcher;
mod error;
mod ffi;
mod handler;
mod instance;
pub mod log_file;
mod message;
mod queue;
pub mod sample;
mod subscription;
mod value;

pub use codec::{DecodeError, DecodeErrorKind, DecodeLimits, Decoder, EncodeError, Encoder};
pub use dispatcher::Dispatcher;
pub use error::LcmError;
pub use instance::{HandleOutcome, Lcm, MAX_CHANNEL_LEN, MAX_MESSAGE_SIZE};
pub use message::{fingerprint_of, Message, TypeInfo};
pub use subscription::{
    HandlerResult, RawMessage, Received, ReceivedRef, StatsSnapshot, Subscription,
    SubscriptionStats, DEFAULT_QUEUE_CAPACITY, LCM_QUEUE_MIN, LCM_QUEUE_PER_KEPT,
};
pub use value::Value;
