//! The record button: every message a live viewer sees, written as an LCM log (what
//! `lcm-logger` writes, so `stp view --log` and `stp log show` read it).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use lcm_rs::log_file::LogWriter;
use lcm_rs::RawMessage;
use tracing::{info, warn};

pub struct Recorder {
    path: PathBuf,
    writer: LogWriter<BufWriter<File>>,
    failed: bool,
}

impl Recorder {
    /// A new log in `dir`, named by the wall clock (`stp-view-<seconds since the epoch>.lcm`).
    pub fn start(dir: &Path) -> Result<Recorder, String> {
        let seconds = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let mut path = dir.join(format!("stp-view-{seconds}.lcm"));
        let mut n = 1;
        while path.exists() {
            path = dir.join(format!("stp-view-{seconds}-{n}.lcm"));
            n += 1;
        }
        let file = File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        info!("stp view: recording to {}", path.display());
        Ok(Recorder {
            path,
            writer: LogWriter::new(BufWriter::new(file)),
            failed: false,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes one message; after the first failure (a full disk) the log stops, once reported.
    pub fn write(&mut self, message: &RawMessage) {
        if self.failed {
            return;
        }
        if let Err(e) = self
            .writer
            .write(message.recv_utime, &message.channel, &message.data)
        {
            warn!("stp view: recording {}: {e}; stopped", self.path.display());
            self.failed = true;
        }
    }

    pub fn finish(mut self) {
        if let Err(e) = self.writer.flush() {
            warn!("stp view: recording {}: {e}", self.path.display());
        }
        info!(
            "stp view: recorded {} events to {}",
            self.writer.events(),
            self.path.display()
        );
    }
}
