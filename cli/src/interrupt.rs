//! Ctrl-C: the first one asks the running command to stop cleanly (a simulator finishes its
//! frame and prints its summary, a script ends with an error at its next instructions); a second
//! one ends the process at once.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

fn flag() -> &'static Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| Arc::new(AtomicBool::new(false)))
}

/// Installs the handler (once, at start).
pub fn install() {
    let flag = flag().clone();
    let installed = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            // The second Ctrl-C: the user means it.
            std::process::exit(130);
        }
        eprintln!("stp: interrupted; stopping (Ctrl-C again to quit at once)");
    });
    if let Err(e) = installed {
        tracing::warn!("Ctrl-C will end the process at once: {e}");
    }
}

/// Whether Ctrl-C was pressed.
pub fn requested() -> bool {
    flag().load(Ordering::SeqCst)
}

/// Sets `stop` once Ctrl-C is pressed (for loops that watch a flag of their own), checking
/// every 50 ms on a thread of its own; the thread ends when `stop` is set either way.
pub fn forward_to(stop: Arc<AtomicBool>) {
    let _ = std::thread::Builder::new()
        .name("ctrl-c".into())
        .spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                if requested() {
                    stop.store(true, Ordering::Relaxed);
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(50));
            }
        });
}
