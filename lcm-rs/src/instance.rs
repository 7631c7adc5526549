//! The safe owner of one `lcm_t`: create, publish, subscribe, handle, destroy.
//!
//! Threads: LCM guards its data structures with a recursive mutex, but `lcm_handle` lets go of
//! it while a handler runs, and a subscribe or unsubscribe from another thread in that window
//! changes the handler list the dispatching thread is walking (seen here as a crash in
//! `lcm_dispatch_handlers` under LCM 1.3.1, with a `memq://` instance shared by threads). So
//! dispatching, subscribing and unsubscribing all take `handle_lock`, which also keeps a second
//! thread out of `lcm_handle` as LCM requires. Waiting for a message happens outside the lock
//! (`poll` on LCM's descriptor), so a subscriber never waits for another thread's timeout, only
//! for a dispatch in progress. [`Lcm`] is `Send + Sync` and cheap to clone; handlers run on
//! whichever thread calls [`Lcm::handle_timeout`] (usually a [`crate::Dispatcher`]).
//!
//! A handler that subscribes or unsubscribes runs on the dispatching thread, which already holds
//! the lock (`IN_HANDLE` tells); LCM then defers the removal itself, and we free the handler's
//! user data in `retired` once `lcm_handle` has returned.

use std::cell::Cell;
use std::collections::HashMap;
use std::ffi::{c_void, CStr, CString};
use std::os::raw::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::NonNull;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use crate::error::{LcmError, UDPM_HINT};
use crate::ffi;
use crate::handler::{HandlerResult, ReceivedRef, SubscriptionStats};

thread_local! {
    /// True while this thread is inside `lcm_handle` (and so holds `handle_lock`).
    static IN_HANDLE: Cell<bool> = const { Cell::new(false) };
}

/// LCM's largest message.
pub const MAX_MESSAGE_SIZE: usize = 1 << 28;
/// LCM's longest channel name.
pub const MAX_CHANNEL_LEN: usize = 63;

/// What one call to [`Lcm::handle_timeout`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HandleOutcome {
    /// At least one message was dispatched.
    Handled,
    /// The timeout passed with nothing to dispatch.
    TimedOut,
}

pub(crate) type HandlerFn = dyn FnMut(&ReceivedRef<'_>) -> HandlerResult + Send;

/// The user data LCM passes back to [`trampoline`].
pub(crate) struct HandlerBox {
    handler: Box<HandlerFn>,
    stats: Arc<SubscriptionStats>,
    pattern: String,
}

struct Registered {
    raw: NonNull<ffi::lcm_subscription_t>,
    userdata: *mut HandlerBox,
}

pub(crate) struct Inner {
    raw: NonNull<ffi::lcm_t>,
    url: String,
    handle_lock: Mutex<()>,
    subscriptions: Mutex<HashMap<u64, Registered>>,
    retired: Mutex<Vec<*mut HandlerBox>>,
    next_id: AtomicU64,
    handle_errors: AtomicU64,
}

// SAFETY: the `lcm_t` is only touched through LCM functions that lock LCM's internal mutex
// (publish, set_queue_capacity, get_fileno) or, for `lcm_handle`, subscribe and unsubscribe,
// additionally under `handle_lock`. The raw handler pointers are only
// dereferenced by the handling thread (inside `lcm_handle`) or freed when no thread is handling,
// and the boxed handlers are `Send`.
unsafe impl Send for Inner {}
// SAFETY: see the `Send` impl: every shared access goes through a lock (ours or LCM's).
unsafe impl Sync for Inner {}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // Every critical section here only moves pointers in and out of collections, so a panic
    // elsewhere cannot leave the data half-updated.
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// A handle to one LCM instance. Clones share the instance; it is destroyed with the last one
/// (subscriptions and dispatchers keep it alive).
#[derive(Clone)]
pub struct Lcm {
    pub(crate) inner: Arc<Inner>,
}

impl std::fmt::Debug for Lcm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Lcm").field("url", &self.inner.url).finish()
    }
}

impl Lcm {
    /// Creates an instance for a provider URL: `udpm://239.255.76.67:7667?ttl=0`, `memq://`,
    /// `file:///path/log?mode=w`. An empty URL means LCM's default (the `LCM_DEFAULT_URL`
    /// environment variable, else udpm on 239.255.76.67:7667).
    pub fn new(url: &str) -> Result<Lcm, LcmError> {
        let c_url = CString::new(url).map_err(|_| LcmError::UrlNul(url.to_string()))?;
        // SAFETY: `c_url` is a valid NUL-terminated string for the duration of the call; LCM
        // copies what it keeps. A NULL provider string selects LCM's default.
        let raw = unsafe {
            ffi::lcm_create(if url.is_empty() {
                std::ptr::null()
            } else {
                c_url.as_ptr()
            })
        };
        let raw = NonNull::new(raw).ok_or_else(|| LcmError::Create {
            url: url.to_string(),
            hint: if url.is_empty() || url.starts_with("udpm") {
                UDPM_HINT
            } else {
                ""
            },
        })?;
        Ok(Lcm {
            inner: Arc::new(Inner {
                raw,
                url: url.to_string(),
                handle_lock: Mutex::new(()),
                subscriptions: Mutex::new(HashMap::new()),
                retired: Mutex::new(Vec::new()),
                next_id: AtomicU64::new(1),
                handle_errors: AtomicU64::new(0),
            }),
        })
    }

    /// The provider URL this instance was created with.
    pub fn url(&self) -> &str {
        &self.inner.url
    }

    /// Publishes raw bytes on a channel.
    pub fn publish(&self, channel: &str, data: &[u8]) -> Result<(), LcmError> {
        let c_channel = check_channel(channel)?;
        if data.len() > MAX_MESSAGE_SIZE {
            return Err(LcmError::TooLarge {
                channel: channel.to_string(),
                len: data.len(),
                max: MAX_MESSAGE_SIZE,
            });
        }
        // SAFETY: the instance is alive (we hold an Arc), the channel is NUL-terminated, and
        // `data` is valid for `data.len()` bytes, which fits c_uint after the size check above.
        // LCM copies the bytes before returning.
        let rc = unsafe {
            ffi::lcm_publish(
                self.inner.raw.as_ptr(),
                c_channel.as_ptr(),
                data.as_ptr().cast::<c_void>(),
                data.len() as std::os::raw::c_uint,
            )
        };
        if rc == 0 {
            Ok(())
        } else {
            Err(LcmError::Publish {
                channel: channel.to_string(),
                url: self.inner.url.clone(),
            })
        }
    }

    /// Encodes and publishes a typed message.
    pub fn publish_message<M: crate::Message>(
        &self,
        channel: &str,
        message: &M,
    ) -> Result<(), LcmError> {
        let bytes = message.encode().map_err(|source| LcmError::Encode {
            channel: channel.to_string(),
            source,
        })?;
        self.publish(channel, &bytes)
    }

    /// Registers a handler for every channel matching `pattern` (a regular expression anchored
    /// at both ends, so a plain name matches only itself). Returns the subscription's id.
    pub(crate) fn register(
        &self,
        pattern: &str,
        handler: Box<HandlerFn>,
        stats: Arc<SubscriptionStats>,
    ) -> Result<u64, LcmError> {
        let c_pattern = CString::new(pattern).map_err(|_| LcmError::BadChannel {
            channel: pattern.to_string(),
            reason: "contains a NUL byte",
        })?;
        let userdata = Box::into_raw(Box::new(HandlerBox {
            handler,
            stats,
            pattern: pattern.to_string(),
        }));
        let _dispatch = self.dispatch_guard();
        // SAFETY: the instance is alive, the pattern is NUL-terminated, and `userdata` stays
        // valid until `unregister` (or drop of the instance) frees it after LCM stops using it.
        // No other thread is dispatching (`_dispatch`), so the handler lists are not being walked.
        let raw = unsafe {
            ffi::lcm_subscribe(
                self.inner.raw.as_ptr(),
                c_pattern.as_ptr(),
                trampoline,
                userdata.cast::<c_void>(),
            )
        };
        let Some(raw) = NonNull::new(raw) else {
            // SAFETY: LCM refused the subscription, so it never saw `userdata`; we still own it.
            drop(unsafe { Box::from_raw(userdata) });
            return Err(LcmError::Subscribe {
                channel: pattern.to_string(),
            });
        };
        let id = self.inner.next_id.fetch_add(1, Ordering::Relaxed);
        lock(&self.inner.subscriptions).insert(id, Registered { raw, userdata });
        Ok(id)
    }

    /// Sets LCM's queue capacity for one subscription (0 = unbounded).
    pub(crate) fn set_lcm_queue_capacity(&self, id: u64, capacity: usize) {
        let subs = lock(&self.inner.subscriptions);
        if let Some(reg) = subs.get(&id) {
            let capacity = c_int::try_from(capacity).unwrap_or(c_int::MAX);
            // SAFETY: the subscription is registered, hence not yet unsubscribed; holding the
            // map lock keeps `unregister` from removing it during the call.
            unsafe {
                ffi::lcm_subscription_set_queue_capacity(reg.raw.as_ptr(), capacity);
            }
        }
    }

    /// `handle_lock`, unless this thread is the one dispatching (a handler subscribing or
    /// unsubscribing), which holds it already.
    fn dispatch_guard(&self) -> Option<MutexGuard<'_, ()>> {
        if IN_HANDLE.with(Cell::get) {
            None
        } else {
            Some(lock(&self.inner.handle_lock))
        }
    }

    /// Removes a subscription; its handler is never called again once this returns.
    pub(crate) fn unregister(&self, id: u64) {
        let Some(reg) = lock(&self.inner.subscriptions).remove(&id) else {
            return;
        };
        let dispatch = self.dispatch_guard();
        // SAFETY: `reg.raw` came from `lcm_subscribe` on this instance and was removed from the
        // map above, so it is unsubscribed exactly once; no other thread is dispatching.
        unsafe {
            ffi::lcm_unsubscribe(self.inner.raw.as_ptr(), reg.raw.as_ptr());
        }
        match dispatch {
            // SAFETY: we hold `handle_lock`, so no handler runs, and LCM dropped its reference
            // in lcm_unsubscribe.
            Some(_guard) => drop(unsafe { Box::from_raw(reg.userdata) }),
            // Called from a handler: the handler may be this very one; free it after lcm_handle.
            None => lock(&self.inner.retired).push(reg.userdata),
        }
    }

    /// Whether LCM's descriptor becomes readable within `millis` (0: just check).
    fn wait_readable(&self, millis: c_int) -> Result<bool, LcmError> {
        let mut fd = ffi::PollFd {
            fd: self.fileno(),
            events: ffi::POLLIN,
            revents: 0,
        };
        // SAFETY: `fd` is one valid pollfd for the duration of the call.
        let rc = unsafe { ffi::poll(&mut fd, 1, millis) };
        if rc < 0 {
            if std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted {
                return Ok(false);
            }
            self.inner.handle_errors.fetch_add(1, Ordering::Relaxed);
            return Err(LcmError::Handle {
                url: self.inner.url.clone(),
            });
        }
        Ok(rc > 0 && fd.revents & ffi::POLLIN != 0)
    }

    /// Waits up to `timeout` for a message and dispatches it to its handlers on this thread.
    pub fn handle_timeout(&self, timeout: Duration) -> Result<HandleOutcome, LcmError> {
        let deadline = Instant::now() + timeout;
        loop {
            let remaining = deadline.saturating_duration_since(Instant::now());
            // Rounded up: poll counts in milliseconds, and rounding down would spin through the
            // last one.
            let millis =
                c_int::try_from(remaining.as_micros().div_ceil(1000)).unwrap_or(c_int::MAX);
            if !self.wait_readable(millis)? {
                if Instant::now() >= deadline {
                    return Ok(HandleOutcome::TimedOut);
                }
                continue;
            }
            let _guard = lock(&self.inner.handle_lock);
            // Another thread may have dispatched the message between the wait and the lock;
            // lcm_handle would then block.
            if !self.wait_readable(0)? {
                if Instant::now() >= deadline {
                    return Ok(HandleOutcome::TimedOut);
                }
                continue;
            }
            IN_HANDLE.with(|h| h.set(true));
            // SAFETY: the instance is alive and `handle_lock` keeps every other thread out of
            // lcm_handle, subscribe and unsubscribe; the handlers it calls are our trampoline
            // with live user data. A message is waiting, so it does not block.
            let rc = unsafe { ffi::lcm_handle(self.inner.raw.as_ptr()) };
            IN_HANDLE.with(|h| h.set(false));
            self.inner.free_retired();
            if rc != 0 {
                self.inner.handle_errors.fetch_add(1, Ordering::Relaxed);
                return Err(LcmError::Handle {
                    url: self.inner.url.clone(),
                });
            }
            return Ok(HandleOutcome::Handled);
        }
    }

    /// Dispatches whatever is already waiting, without blocking.
    pub fn handle_pending(&self) -> Result<usize, LcmError> {
        let mut handled = 0;
        while self.handle_timeout(Duration::ZERO)? == HandleOutcome::Handled {
            handled += 1;
        }
        Ok(handled)
    }

    /// The file descriptor that becomes readable when a message waits, for `poll`/`select`.
    pub fn fileno(&self) -> std::os::fd::RawFd {
        // SAFETY: the instance is alive; the call only reads a field.
        unsafe { ffi::lcm_get_fileno(self.inner.raw.as_ptr()) }
    }

    /// How many times `lcm_handle` has reported an error.
    pub fn handle_errors(&self) -> u64 {
        self.inner.handle_errors.load(Ordering::Relaxed)
    }
}

impl Inner {
    fn free_retired(&self) {
        let retired = std::mem::take(&mut *lock(&self.retired));
        for userdata in retired {
            // SAFETY: called with `handle_lock` held, after lcm_handle returned, so no handler
            // runs; each pointer was unsubscribed before it was retired.
            drop(unsafe { Box::from_raw(userdata) });
        }
    }
}

impl Drop for Inner {
    fn drop(&mut self) {
        // SAFETY: this is the last reference, so no other thread handles, publishes or
        // subscribes; lcm_destroy also releases the subscriptions still registered.
        unsafe { ffi::lcm_destroy(self.raw.as_ptr()) };
        for (_, reg) in lock(&self.subscriptions).drain() {
            // SAFETY: the instance is destroyed, so LCM will never call these handlers again.
            drop(unsafe { Box::from_raw(reg.userdata) });
        }
        self.free_retired();
    }
}

fn check_channel(channel: &str) -> Result<CString, LcmError> {
    let bad = |reason| LcmError::BadChannel {
        channel: channel.to_string(),
        reason,
    };
    if channel.is_empty() {
        return Err(bad("it is empty"));
    }
    if channel.len() > MAX_CHANNEL_LEN {
        return Err(bad("it is longer than LCM's 63 bytes"));
    }
    CString::new(channel).map_err(|_| bad("it contains a NUL byte"))
}

/// The C callback for every subscription. It must not unwind into C, so the Rust handler runs
/// under `catch_unwind`; failures and panics are counted on the subscription and logged.
unsafe extern "C" fn trampoline(
    rbuf: *const ffi::lcm_recv_buf_t,
    channel: *const c_char,
    user_data: *mut c_void,
) {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: LCM passes back the user data we registered, which lives until unregister or
        // destroy (see `unregister`), and only one thread dispatches at a time.
        let handler = unsafe { &mut *user_data.cast::<HandlerBox>() };
        handler.stats.note_received();
        // SAFETY: LCM passes a valid receive buffer and NUL-terminated channel for the duration
        // of the callback; a NULL or empty buffer is treated as an empty message.
        let (channel, data, recv_utime) = unsafe {
            let rbuf = &*rbuf;
            let data = if rbuf.data.is_null() || rbuf.data_size == 0 {
                &[][..]
            } else {
                std::slice::from_raw_parts(rbuf.data.cast::<u8>(), rbuf.data_size as usize)
            };
            (
                CStr::from_ptr(channel).to_string_lossy(),
                data,
                rbuf.recv_utime,
            )
        };
        let message = ReceivedRef {
            channel: &channel,
            recv_utime,
            data,
        };
        let result = catch_unwind(AssertUnwindSafe(|| (handler.handler)(&message)));
        match result {
            Ok(HandlerResult::Delivered) => {}
            Ok(HandlerResult::QueueFull) => handler.stats.note_dropped(),
            Ok(HandlerResult::Rejected(reason)) => {
                let n = handler.stats.note_rejected();
                if n.is_power_of_two() {
                    tracing::warn!(channel = %channel, subscription = %handler.pattern, rejected = n, "rejected message: {reason}");
                } else {
                    tracing::debug!(channel = %channel, "rejected message: {reason}");
                }
            }
            Err(_) => {
                let n = handler.stats.note_panicked();
                tracing::error!(channel = %channel, subscription = %handler.pattern, panics = n, "message handler panicked");
            }
        }
    }));
    if outcome.is_err() {
        // Even logging failed; there is nothing left to do but not unwind into C.
    }
}
