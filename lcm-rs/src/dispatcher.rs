//! A background thread that keeps an instance's handlers running.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use crate::instance::Lcm;

/// How long one `lcm_handle` waits before the thread checks whether it should stop.
const POLL: Duration = Duration::from_millis(20);

/// Calls [`Lcm::handle_timeout`] in a loop on its own thread until dropped, so that
/// subscriptions fill while the owner does other work.
pub struct Dispatcher {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Dispatcher {
    pub fn spawn(lcm: &Lcm) -> std::io::Result<Dispatcher> {
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        let lcm = lcm.clone();
        let thread = std::thread::Builder::new()
            .name(format!("lcm-dispatch {}", lcm.url()))
            .spawn(move || {
                while !flag.load(Ordering::Relaxed) {
                    if let Err(e) = lcm.handle_timeout(POLL) {
                        tracing::error!("{e}");
                        // An error usually repeats (a closed socket); do not spin on it.
                        std::thread::sleep(POLL);
                    }
                }
            })?;
        Ok(Dispatcher {
            stop,
            thread: Some(thread),
        })
    }
}

impl Drop for Dispatcher {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl Lcm {
    /// Starts a [`Dispatcher`] for this instance.
    pub fn spawn_dispatcher(&self) -> std::io::Result<Dispatcher> {
        Dispatcher::spawn(self)
    }
}
