//! The record button: every message a live viewer sees, written as an LCM log (what
//! `lcm-logger` writes, so `stp view --log` and `stp log show` read it).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use lcm_rs::log_file::LogWriter;
use lcm_rs::RawMessage;
use tracing::{info, warn};

/// An LCM log being written to a file; errors name the file. (The record button's log, and
/// `stp match --record`'s.)
pub struct LogFile {
    path: PathBuf,
    writer: LogWriter<BufWriter<File>>,
}

impl LogFile {
    pub fn create(path: &Path) -> Result<LogFile, String> {
        let file = File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(LogFile {
            path: path.to_path_buf(),
            writer: LogWriter::new(BufWriter::new(file)),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one event stamped `timestamp_us`.
    pub fn write(&mut self, timestamp_us: i64, channel: &str, data: &[u8]) -> Result<(), String> {
        self.writer
            .write(timestamp_us, channel, data)
            .map_err(|e| format!("{}: {e}", self.path.display()))
    }

    pub fn flush(&mut self) -> Result<(), String> {
        self.writer
            .flush()
            .map_err(|e| format!("{}: {e}", self.path.display()))
    }

    /// Events written so far.
    pub fn events(&self) -> i64 {
        self.writer.events()
    }
}

/// The record button's log: what a live viewer receives, stamped with its receive time.
pub struct Recorder {
    log: LogFile,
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
        let log = LogFile::create(&path)?;
        info!("stp view: recording to {}", path.display());
        Ok(Recorder { log, failed: false })
    }

    pub fn path(&self) -> &Path {
        self.log.path()
    }

    /// Writes one message; after the first failure (a full disk) the log stops, once reported.
    pub fn write(&mut self, message: &RawMessage) {
        if self.failed {
            return;
        }
        if let Err(e) = self
            .log
            .write(message.recv_utime, &message.channel, &message.data)
        {
            warn!("stp view: recording {e}; stopped");
            self.failed = true;
        }
    }

    pub fn finish(mut self) {
        if let Err(e) = self.log.flush() {
            warn!("stp view: recording {e}");
        }
        info!(
            "stp view: recorded {} events to {}",
            self.log.events(),
            self.log.path().display()
        );
    }
}
