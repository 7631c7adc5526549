//! The league's log files: the 12 bytes `SSL_LOG_FILE`, a big-endian int32 version (1), then
//! records of a big-endian int64 receive time (ns since the epoch), int32 message type, int32
//! size and the message's bytes. Files are often gzip-compressed; the reader notices that by
//! the gzip magic number, the writer compresses when asked.
//!
//! A file that ends inside a record (a recorder killed mid-write) ends the iteration with an
//! error naming the record and the byte; a size past `MAX_RECORD` is refused the same way.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::Path;

use flate2::read::GzDecoder;
use flate2::write::GzEncoder;

pub const HEADER: &[u8; 12] = b"SSL_LOG_FILE";
pub const VERSION: i32 = 1;
/// The largest record read, bytes (a geometry packet with calibrations is a few kB).
pub const MAX_RECORD: usize = 1 << 20;
const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// What a record carries, by the log format's numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MessageType {
    Blank,
    Unknown,
    /// SSL-Vision's legacy 2010 packet.
    Vision2010,
    /// The referee message (game controller).
    Referee2013,
    /// SSL-Vision's wrapper packet.
    Vision2014,
    /// A tracker's tracked wrapper packet.
    Tracker2020,
    /// An index of the file's records (written at its end by some recorders).
    Index2021,
    /// A number the format does not define.
    Other(i32),
}

impl MessageType {
    pub fn from_wire(code: i32) -> MessageType {
        match code {
            0 => MessageType::Blank,
            1 => MessageType::Unknown,
            2 => MessageType::Vision2010,
            3 => MessageType::Referee2013,
            4 => MessageType::Vision2014,
            5 => MessageType::Tracker2020,
            6 => MessageType::Index2021,
            other => MessageType::Other(other),
        }
    }

    pub fn wire(self) -> i32 {
        match self {
            MessageType::Blank => 0,
            MessageType::Unknown => 1,
            MessageType::Vision2010 => 2,
            MessageType::Referee2013 => 3,
            MessageType::Vision2014 => 4,
            MessageType::Tracker2020 => 5,
            MessageType::Index2021 => 6,
            MessageType::Other(code) => code,
        }
    }

    pub fn name(self) -> String {
        match self {
            MessageType::Blank => "blank".into(),
            MessageType::Unknown => "unknown".into(),
            MessageType::Vision2010 => "vision-2010".into(),
            MessageType::Referee2013 => "referee".into(),
            MessageType::Vision2014 => "vision".into(),
            MessageType::Tracker2020 => "tracker".into(),
            MessageType::Index2021 => "index".into(),
            MessageType::Other(code) => format!("type-{code}"),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Record {
    /// When the recorder received it, ns since the epoch.
    pub receive_time_ns: i64,
    pub message_type: MessageType,
    pub payload: Vec<u8>,
}

/// A log file's records in order.
pub struct LogReader {
    input: Box<dyn Read + Send>,
    /// Named in errors.
    name: String,
    offset: u64,
    records: u64,
    done: bool,
}

fn read_full(input: &mut dyn Read, buffer: &mut [u8]) -> std::io::Result<usize> {
    let mut filled = 0;
    while filled < buffer.len() {
        match input.read(&mut buffer[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

impl LogReader {
    /// Opens `path` (plain or gzip-compressed) and checks its header and version.
    pub fn open(path: &Path) -> Result<LogReader, String> {
        let name = path.display().to_string();
        let mut file = File::open(path).map_err(|e| format!("{name}: {e}"))?;
        let mut magic = [0u8; 2];
        let n = read_full(&mut file, &mut magic).map_err(|e| format!("{name}: {e}"))?;
        let file = File::open(path).map_err(|e| format!("{name}: {e}"))?;
        let input: Box<dyn Read + Send> = if n == 2 && magic == GZIP_MAGIC {
            Box::new(BufReader::new(GzDecoder::new(BufReader::new(file))))
        } else {
            Box::new(BufReader::new(file))
        };
        LogReader::new(input, name)
    }

    /// Reads a log from `input`, named `name` in errors.
    pub fn new(mut input: Box<dyn Read + Send>, name: String) -> Result<LogReader, String> {
        let mut head = [0u8; 16];
        let n = read_full(&mut input, &mut head).map_err(|e| format!("{name}: {e}"))?;
        if n < 16 || &head[..12] != HEADER {
            return Err(format!(
                "{name}: not an SSL log file (it does not start with SSL_LOG_FILE and a version)"
            ));
        }
        let version = i32::from_be_bytes([head[12], head[13], head[14], head[15]]);
        if version != VERSION {
            return Err(format!(
                "{name}: log format version {version}; this reader knows version {VERSION}"
            ));
        }
        Ok(LogReader {
            input,
            name,
            offset: 16,
            records: 0,
            done: false,
        })
    }

    fn next_record(&mut self) -> Result<Option<Record>, String> {
        let mut head = [0u8; 16];
        let n = read_full(&mut self.input, &mut head).map_err(|e| self.fail(e.to_string()))?;
        if n == 0 {
            return Ok(None);
        }
        if n < 16 {
            return Err(self.fail(format!(
                "the file ends inside the record's header ({n} of 16 bytes)"
            )));
        }
        let time = i64::from_be_bytes(head[..8].try_into().unwrap_or_default());
        let kind = i32::from_be_bytes(head[8..12].try_into().unwrap_or_default());
        let size = i32::from_be_bytes(head[12..16].try_into().unwrap_or_default());
        let size = usize::try_from(size)
            .ok()
            .filter(|s| *s <= MAX_RECORD)
            .ok_or_else(|| self.fail(format!("size {size} (at most {MAX_RECORD} bytes)")))?;
        let mut payload = vec![0u8; size];
        let n = read_full(&mut self.input, &mut payload).map_err(|e| self.fail(e.to_string()))?;
        if n < size {
            return Err(self.fail(format!(
                "the file ends inside the record ({n} of {size} bytes)"
            )));
        }
        self.offset += 16 + size as u64;
        self.records += 1;
        Ok(Some(Record {
            receive_time_ns: time,
            message_type: MessageType::from_wire(kind),
            payload,
        }))
    }

    fn fail(&self, what: String) -> String {
        format!(
            "{}: record {} at byte {}: {what}",
            self.name,
            self.records + 1,
            self.offset
        )
    }
}

impl Iterator for LogReader {
    type Item = Result<Record, String>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.next_record() {
            Ok(Some(record)) => Some(Ok(record)),
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// Writes a log file; gzip-compressed when the name ends in `.gz`.
pub struct LogWriter {
    output: Option<Box<dyn FinishWrite>>,
    name: String,
    pub records: u64,
}

/// A writer that can be finished (a gzip stream writes its trailer).
trait FinishWrite: Write + Send {
    fn finish(self: Box<Self>) -> std::io::Result<()>;
}

impl FinishWrite for BufWriter<File> {
    fn finish(mut self: Box<Self>) -> std::io::Result<()> {
        self.flush()
    }
}

impl FinishWrite for GzEncoder<BufWriter<File>> {
    fn finish(self: Box<Self>) -> std::io::Result<()> {
        (*self).finish()?.flush()
    }
}

impl LogWriter {
    pub fn create(path: &Path) -> Result<LogWriter, String> {
        let name = path.display().to_string();
        let file = BufWriter::new(File::create(path).map_err(|e| format!("{name}: {e}"))?);
        let mut output: Box<dyn FinishWrite> = if path.extension().is_some_and(|e| e == "gz") {
            Box::new(GzEncoder::new(file, flate2::Compression::fast()))
        } else {
            Box::new(file)
        };
        output
            .write_all(HEADER)
            .and_then(|()| output.write_all(&VERSION.to_be_bytes()))
            .map_err(|e| format!("{name}: {e}"))?;
        Ok(LogWriter {
            output: Some(output),
            name,
            records: 0,
        })
    }

    pub fn write(
        &mut self,
        receive_time_ns: i64,
        message_type: MessageType,
        payload: &[u8],
    ) -> Result<(), String> {
        let Some(output) = &mut self.output else {
            return Err(format!("{}: already finished", self.name));
        };
        let size = i32::try_from(payload.len())
            .map_err(|_| format!("{}: a record of {} bytes", self.name, payload.len()))?;
        output
            .write_all(&receive_time_ns.to_be_bytes())
            .and_then(|()| output.write_all(&message_type.wire().to_be_bytes()))
            .and_then(|()| output.write_all(&size.to_be_bytes()))
            .and_then(|()| output.write_all(payload))
            .map_err(|e| format!("{}: {e}", self.name))?;
        self.records += 1;
        Ok(())
    }

    /// Writes what is buffered (and a gzip stream's end); later writes are refused.
    pub fn finish(&mut self) -> Result<(), String> {
        match self.output.take() {
            Some(output) => output.finish().map_err(|e| format!("{}: {e}", self.name)),
            None => Ok(()),
        }
    }
}

impl Drop for LogWriter {
    fn drop(&mut self) {
        if let Err(e) = self.finish() {
            tracing::warn!("{e}");
        }
    }
}

/// Nanoseconds since the epoch now (0 if the clock is before it).
pub fn now_ns() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as i64)
        .unwrap_or(0)
}
