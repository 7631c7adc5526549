//! Reader of LCM log files as `lcm-logger` (or the `file://` provider) writes them.

use std::io::{Read, Write};

const SYNC_WORD: u32 = 0xEDA1_DA01;

/// One event of a log.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogEvent {
    pub event_number: i64,
    /// Microseconds since the epoch.
    pub timestamp_us: i64,
    pub channel: String,
    pub data: Vec<u8>,
}

#[derive(Debug, thiserror::Error)]
pub enum LogError {
    #[error("reading the log: {0}")]
    Io(#[from] std::io::Error),
    #[error("byte {offset}: expected the sync word 0xEDA1DA01, found {found:#010x}")]
    BadSync { offset: u64, found: u32 },
    #[error("byte {offset}: event {event} declares a {what} of {len} bytes, more than the {max} allowed")]
    BadLength {
        offset: u64,
        event: i64,
        what: &'static str,
        len: i64,
        max: i64,
    },
    #[error("byte {offset}: the log ends inside an event")]
    Truncated { offset: u64 },
}

/// Iterates over the events of a log. Stops at the first damaged event with an error that
/// names its byte offset.
pub struct LogReader<R> {
    input: R,
    offset: u64,
    failed: bool,
}

impl<R: Read> LogReader<R> {
    pub fn new(input: R) -> Self {
        LogReader {
            input,
            offset: 0,
            failed: false,
        }
    }

    /// Reads exactly `buf.len()` bytes; Ok(false) on a clean end of input before the first byte.
    fn fill(&mut self, buf: &mut [u8], at_event_start: bool) -> Result<bool, LogError> {
        let mut got = 0;
        while got < buf.len() {
            match self.input.read(&mut buf[got..]) {
                Ok(0) if got == 0 && at_event_start => return Ok(false),
                Ok(0) => {
                    return Err(LogError::Truncated {
                        offset: self.offset,
                    })
                }
                Ok(n) => got += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e.into()),
            }
        }
        self.offset += buf.len() as u64;
        Ok(true)
    }

    /// The byte offset of the next event (after the events read so far).
    pub fn offset(&self) -> u64 {
        self.offset
    }

    /// A reader that starts at byte `offset` of a log (`input` already positioned there), so
    /// errors name offsets in the whole file.
    pub fn starting_at(input: R, offset: u64) -> Self {
        LogReader {
            input,
            offset,
            failed: false,
        }
    }

    fn next_event(&mut self) -> Result<Option<LogEvent>, LogError> {
        let start = self.offset;
        let mut header = [0u8; 28];
        if !self.fill(&mut header, true)? {
            return Ok(None);
        }
        let word =
            |i: usize| u32::from_be_bytes([header[i], header[i + 1], header[i + 2], header[i + 3]]);
        let long = |i: usize| ((word(i) as u64) << 32 | word(i + 4) as u64) as i64;
        let sync = word(0);
        if sync != SYNC_WORD {
            return Err(LogError::BadSync {
                offset: start,
                found: sync,
            });
        }
        let event_number = long(4);
        let timestamp_us = long(12);
        let channel_len = i64::from(word(20) as i32);
        let data_len = i64::from(word(24) as i32);
        let check = |what, len: i64, max: i64| {
            if (0..=max).contains(&len) {
                Ok(len as usize)
            } else {
                Err(LogError::BadLength {
                    offset: start,
                    event: event_number,
                    what,
                    len,
                    max,
                })
            }
        };
        let channel_len = check("channel", channel_len, 256)?;
        let data_len = check("payload", data_len, crate::MAX_MESSAGE_SIZE as i64)?;
        let mut channel = vec![0u8; channel_len];
        self.fill(&mut channel, false)?;
        // Read the payload in pieces so a lying length cannot allocate more than the file holds.
        let mut data = Vec::with_capacity(data_len.min(1 << 20));
        let mut chunk = [0u8; 8192];
        while data.len() < data_len {
            let n = chunk.len().min(data_len - data.len());
            self.fill(&mut chunk[..n], false)?;
            data.extend_from_slice(&chunk[..n]);
        }
        Ok(Some(LogEvent {
            event_number,
            timestamp_us,
            channel: String::from_utf8_lossy(&channel).into_owned(),
            data,
        }))
    }
}

impl<R: Read> Iterator for LogReader<R> {
    type Item = Result<LogEvent, LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        match self.next_event() {
            Ok(Some(event)) => Some(Ok(event)),
            Ok(None) => None,
            Err(e) => {
                self.failed = true;
                Some(Err(e))
            }
        }
    }
}

/// Writes an LCM log as `lcm-logger` does: events numbered from 0 in the order written.
pub struct LogWriter<W: Write> {
    output: W,
    next_event: i64,
}

impl<W: Write> LogWriter<W> {
    pub fn new(output: W) -> Self {
        LogWriter {
            output,
            next_event: 0,
        }
    }

    /// Appends one event; a channel or payload longer than a log may hold is refused.
    pub fn write(&mut self, timestamp_us: i64, channel: &str, data: &[u8]) -> std::io::Result<()> {
        if channel.len() > 256 || data.len() > crate::MAX_MESSAGE_SIZE {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!(
                    "channel {channel:?}: a {}-byte channel or {}-byte payload is too long for a log",
                    channel.len(),
                    data.len()
                ),
            ));
        }
        let mut header = [0u8; 28];
        header[..4].copy_from_slice(&SYNC_WORD.to_be_bytes());
        header[4..12].copy_from_slice(&self.next_event.to_be_bytes());
        header[12..20].copy_from_slice(&timestamp_us.to_be_bytes());
        header[20..24].copy_from_slice(&(channel.len() as u32).to_be_bytes());
        header[24..28].copy_from_slice(&(data.len() as u32).to_be_bytes());
        self.output.write_all(&header)?;
        self.output.write_all(channel.as_bytes())?;
        self.output.write_all(data)?;
        self.next_event += 1;
        Ok(())
    }

    pub fn flush(&mut self) -> std::io::Result<()> {
        self.output.flush()
    }

    /// Events written so far.
    pub fn events(&self) -> i64 {
        self.next_event
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn event(n: i64, channel: &str, data: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        out.extend_from_slice(&SYNC_WORD.to_be_bytes());
        out.extend_from_slice(&n.to_be_bytes());
        out.extend_from_slice(&(1000 + n).to_be_bytes());
        out.extend_from_slice(&(channel.len() as i32).to_be_bytes());
        out.extend_from_slice(&(data.len() as i32).to_be_bytes());
        out.extend_from_slice(channel.as_bytes());
        out.extend_from_slice(data);
        out
    }

    #[test]
    fn reads_events_and_reports_damage() {
        let mut log = event(0, "A", b"xy");
        log.extend(event(1, "BB", b""));
        let events: Vec<_> = LogReader::new(&log[..]).collect::<Result<_, _>>().unwrap();
        assert_eq!(events.len(), 2);
        assert_eq!(events[1].channel, "BB");
        assert_eq!(events[0].data, b"xy");

        let cut = &log[..log.len() - 3];
        let results: Vec<_> = LogReader::new(cut).collect();
        assert!(matches!(
            results.last(),
            Some(Err(LogError::Truncated { .. }))
        ));

        let mut written = Vec::new();
        let mut writer = LogWriter::new(&mut written);
        writer.write(1000, "A", b"xy").unwrap();
        writer.write(1001, "BB", b"").unwrap();
        assert!(writer.write(0, &"C".repeat(257), b"").is_err());
        assert_eq!(writer.events(), 2);
        assert_eq!(written, log);
        let mut reader = LogReader::new(&written[..]);
        reader.next();
        assert_eq!(reader.offset(), 28 + 1 + 2);

        let mut bad = log.clone();
        bad[0] = 0;
        let first = LogReader::new(&bad[..]).next().unwrap();
        assert!(matches!(first, Err(LogError::BadSync { offset: 0, .. })));
    }
}
