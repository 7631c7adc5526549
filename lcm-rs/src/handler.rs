//! What passes between the instance's dispatch and a subscription's handler: the message as
//! LCM lends it, what the handler did with it, and the subscription's counters. Its own module
//! so that the instance and the subscriptions each depend on it, not on one another.

use std::sync::atomic::{AtomicU64, Ordering};

/// A message as LCM hands it to a handler, borrowed for the duration of the call.
#[derive(Debug)]
pub struct ReceivedRef<'a> {
    pub channel: &'a str,
    /// Receive time, microseconds since the epoch (LCM's clock).
    pub recv_utime: i64,
    pub data: &'a [u8],
}

/// What a handler did with one message.
#[derive(Debug)]
pub enum HandlerResult {
    Delivered,
    /// The reader is behind and the queue is full; the message was dropped.
    QueueFull,
    /// The message was refused (it did not decode, say); the reason is logged.
    Rejected(String),
}

/// Counters of one subscription, updated by the dispatching thread.
#[derive(Debug, Default)]
pub struct SubscriptionStats {
    received: AtomicU64,
    dropped: AtomicU64,
    rejected: AtomicU64,
    panicked: AtomicU64,
}

/// A snapshot of [`SubscriptionStats`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StatsSnapshot {
    /// Messages LCM dispatched to this subscription.
    pub received: u64,
    /// Messages dropped because the queue was full.
    pub dropped: u64,
    /// Messages the handler refused (e.g. failed to decode).
    pub rejected: u64,
    /// Handler panics caught before they reached C.
    pub panicked: u64,
}

impl SubscriptionStats {
    pub(crate) fn note_received(&self) {
        self.received.fetch_add(1, Ordering::Relaxed);
    }
    pub(crate) fn note_dropped(&self) {
        self.dropped.fetch_add(1, Ordering::Relaxed);
    }
    pub(crate) fn note_rejected(&self) -> u64 {
        self.rejected.fetch_add(1, Ordering::Relaxed) + 1
    }
    pub(crate) fn note_panicked(&self) -> u64 {
        self.panicked.fetch_add(1, Ordering::Relaxed) + 1
    }
    pub fn snapshot(&self) -> StatsSnapshot {
        StatsSnapshot {
            received: self.received.load(Ordering::Relaxed),
            dropped: self.dropped.load(Ordering::Relaxed),
            rejected: self.rejected.load(Ordering::Relaxed),
            panicked: self.panicked.load(Ordering::Relaxed),
        }
    }
}
