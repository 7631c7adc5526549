//! Subscriptions: a handler registered with LCM feeds a bounded queue that any thread can read.

use std::sync::Arc;
use std::time::Duration;

use crate::codec::DecodeLimits;
use crate::error::LcmError;
pub use crate::handler::{HandlerResult, ReceivedRef, StatsSnapshot, SubscriptionStats};
use crate::instance::Lcm;
use crate::queue::Queue;
use crate::Message;

/// LCM's default per-subscription queue capacity.
pub const DEFAULT_QUEUE_CAPACITY: usize = 30;
/// Under `keep_newest`, LCM's own queue holds this many times the messages kept...
pub const LCM_QUEUE_PER_KEPT: usize = 16;
/// ...and at least this many (a team's vision: 64 kept, 1024 in LCM, about 1.3 MB of frames).
pub const LCM_QUEUE_MIN: usize = 256;

/// A raw message taken off a subscription.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawMessage {
    pub channel: String,
    pub recv_utime: i64,
    pub data: Vec<u8>,
}

/// A decoded message taken off a typed subscription.
#[derive(Debug, Clone, PartialEq)]
pub struct Received<M> {
    pub channel: String,
    pub recv_utime: i64,
    pub message: M,
}

/// A live subscription. Messages arrive while some thread handles the instance (see
/// [`crate::Dispatcher`]); dropping the subscription unsubscribes.
pub struct Subscription<T> {
    lcm: Lcm,
    id: u64,
    pattern: String,
    queue: Arc<Queue<T>>,
    stats: Arc<SubscriptionStats>,
}

impl<T> std::fmt::Debug for Subscription<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Subscription")
            .field("pattern", &self.pattern)
            .field("stats", &self.stats.snapshot())
            .finish()
    }
}

impl<T: Send + 'static> Subscription<T> {
    fn create(
        lcm: &Lcm,
        pattern: &str,
        mut convert: impl FnMut(&crate::ReceivedRef<'_>) -> Result<T, String> + Send + 'static,
    ) -> Result<Self, LcmError> {
        let queue = Arc::new(Queue::new(DEFAULT_QUEUE_CAPACITY));
        let stats = Arc::new(SubscriptionStats::default());
        let sink = queue.clone();
        let handler = Box::new(move |msg: &ReceivedRef<'_>| match convert(msg) {
            Ok(item) => {
                if sink.push(item) {
                    HandlerResult::Delivered
                } else {
                    HandlerResult::QueueFull
                }
            }
            Err(reason) => HandlerResult::Rejected(reason),
        });
        let id = lcm.register(pattern, handler, stats.clone())?;
        Ok(Subscription {
            lcm: lcm.clone(),
            id,
            pattern: pattern.to_string(),
            queue,
            stats,
        })
    }

    /// The next message, waiting up to `timeout`.
    pub fn recv_timeout(&self, timeout: Duration) -> Option<T> {
        self.queue.pop_timeout(timeout)
    }

    /// The next message if one is waiting.
    pub fn try_recv(&self) -> Option<T> {
        self.queue.try_pop()
    }

    /// Everything waiting now.
    pub fn drain(&self) -> Vec<T> {
        std::iter::from_fn(|| self.queue.try_pop()).collect()
    }

    /// Messages waiting to be read.
    pub fn pending(&self) -> usize {
        self.queue.len()
    }

    /// Sets how many messages may wait, both in LCM and in our queue; 0 is unbounded.
    /// LCM's default is 30, which drops messages at a few thousand per second.
    pub fn set_queue_capacity(&self, capacity: usize) {
        self.queue.set_capacity(capacity);
        self.lcm.set_lcm_queue_capacity(self.id, capacity);
    }

    /// Keeps at most `capacity` messages waiting, the newest: when full, the oldest is dropped
    /// (counted as dropped). For readers that act on the present only, such as a team's vision.
    /// LCM's own queue for the subscription (messages received but not yet dispatched) holds
    /// `LCM_QUEUE_PER_KEPT` times as many, at least `LCM_QUEUE_MIN`: enough that a reader
    /// dispatching often loses nothing new to it, and a bound on what a flood can pile up
    /// while the reader is busy (LCM drops the newest beyond it, until the reader catches up).
    pub fn keep_newest(&self, capacity: usize) {
        self.queue.keep_newest(capacity);
        let lcm_capacity = capacity
            .saturating_mul(LCM_QUEUE_PER_KEPT)
            .max(LCM_QUEUE_MIN);
        self.lcm.set_lcm_queue_capacity(self.id, lcm_capacity);
    }

    pub fn stats(&self) -> StatsSnapshot {
        self.stats.snapshot()
    }

    /// The channel name or regular expression this subscription listens to.
    pub fn pattern(&self) -> &str {
        &self.pattern
    }

    /// Stops the subscription now (dropping it does the same).
    pub fn unsubscribe(self) {}
}

impl<T> Drop for Subscription<T> {
    fn drop(&mut self) {
        self.lcm.unregister(self.id);
    }
}

impl Lcm {
    /// Subscribes to raw messages on channels matching `pattern` (a channel name, or a regular
    /// expression anchored at both ends such as `COMMANDS_.*`).
    pub fn subscribe(&self, pattern: &str) -> Result<Subscription<RawMessage>, LcmError> {
        Subscription::create(self, pattern, |msg| {
            Ok(RawMessage {
                channel: msg.channel.to_string(),
                recv_utime: msg.recv_utime,
                data: msg.data.to_vec(),
            })
        })
    }

    /// Subscribes to messages of type `M`, decoded on the dispatching thread with the default
    /// limits. Messages that do not decode are counted in [`StatsSnapshot::rejected`] and logged.
    pub fn subscribe_message<M: Message + Send + 'static>(
        &self,
        pattern: &str,
    ) -> Result<Subscription<Received<M>>, LcmError> {
        self.subscribe_message_with_limits(pattern, DecodeLimits::default())
    }

    /// As [`Lcm::subscribe_message`] with explicit decode limits.
    pub fn subscribe_message_with_limits<M: Message + Send + 'static>(
        &self,
        pattern: &str,
        limits: DecodeLimits,
    ) -> Result<Subscription<Received<M>>, LcmError> {
        Subscription::create(self, pattern, move |msg| {
            M::decode_with_limits(msg.data, limits)
                .map(|message| Received {
                    channel: msg.channel.to_string(),
                    recv_utime: msg.recv_utime,
                    message,
                })
                .map_err(|e| format!("{} on `{}`: {e}", M::TYPE_NAME, msg.channel))
        })
    }

    /// Subscribes with a handler of your own that turns each message into a queue item (or
    /// refuses it with a reason). The handler runs on the dispatching thread; a panic in it is
    /// caught and counted.
    pub fn subscribe_map<T: Send + 'static>(
        &self,
        pattern: &str,
        convert: impl FnMut(&ReceivedRef<'_>) -> Result<T, String> + Send + 'static,
    ) -> Result<Subscription<T>, LcmError> {
        Subscription::create(self, pattern, convert)
    }
}
