//! Rate-limited warnings: a refusal or fault that repeats every frame is logged the first time
//! in full, then as a count at most once per period (wall clock: logs are read by people, and
//! this decides only what is printed, never what the team does).

use std::time::{Duration, Instant};

/// Longest value quoted whole in a log line; longer ones are cut (a 60,000-character path
/// from outside is not worth 60 kB of log).
pub const MAX_LOGGED_CHARS: usize = 200;

/// `text` cut to [`MAX_LOGGED_CHARS`] characters, with how much was cut.
pub fn shorten(text: &str) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(MAX_LOGGED_CHARS) {
        None => std::borrow::Cow::Borrowed(text),
        Some((end, _)) => std::borrow::Cow::Owned(format!(
            "{}... ({} more characters)",
            &text[..end],
            text.chars().count() - MAX_LOGGED_CHARS
        )),
    }
}

/// One kind of repeated warning.
#[derive(Debug, Clone, Copy)]
pub struct LogGate {
    period: Duration,
    last: Option<Instant>,
    suppressed: u64,
    total: u64,
}

/// What to log now.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Logged {
    /// The first one: log it in full.
    First,
    /// A period has passed: log it with the count of those not logged since.
    Again { suppressed: u64 },
    /// Not now (counted).
    Quiet,
}

impl Default for LogGate {
    fn default() -> Self {
        LogGate::every_few_seconds()
    }
}

impl LogGate {
    pub fn new(period: Duration) -> LogGate {
        LogGate {
            period,
            last: None,
            suppressed: 0,
            total: 0,
        }
    }

    /// Every few seconds: the period the team's warnings use.
    pub fn every_few_seconds() -> LogGate {
        LogGate::new(Duration::from_secs(5))
    }

    /// Counts one occurrence and says whether to log it.
    pub fn hit(&mut self) -> Logged {
        self.hit_at(Instant::now())
    }

    fn hit_at(&mut self, now: Instant) -> Logged {
        self.total += 1;
        match self.last {
            None => {
                self.last = Some(now);
                Logged::First
            }
            Some(last) if now.duration_since(last) >= self.period => {
                self.last = Some(now);
                let suppressed = std::mem::take(&mut self.suppressed);
                Logged::Again { suppressed }
            }
            Some(_) => {
                self.suppressed += 1;
                Logged::Quiet
            }
        }
    }

    /// Every occurrence so far, logged or not.
    pub fn total(&self) -> u64 {
        self.total
    }
}

/// Logs `message` through `gate` as a warning: in full the first time, then with the count of
/// the ones not logged, at most once per period.
#[macro_export]
macro_rules! warn_limited {
    ($gate:expr, $($arg:tt)+) => {
        match $gate.hit() {
            $crate::log_gate::Logged::First => ::tracing::warn!($($arg)+),
            $crate::log_gate::Logged::Again { suppressed } => ::tracing::warn!(
                "{} (and {} more like it since the last report)",
                format_args!($($arg)+),
                suppressed
            ),
            $crate::log_gate::Logged::Quiet => {}
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_is_logged_then_a_count_once_per_period() {
        let mut gate = LogGate::new(Duration::from_secs(5));
        let t0 = Instant::now();
        assert_eq!(gate.hit_at(t0), Logged::First);
        for k in 1..100 {
            assert_eq!(
                gate.hit_at(t0 + Duration::from_millis(10 * k)),
                Logged::Quiet
            );
        }
        assert_eq!(
            gate.hit_at(t0 + Duration::from_secs(5)),
            Logged::Again { suppressed: 99 }
        );
        assert_eq!(gate.hit_at(t0 + Duration::from_secs(6)), Logged::Quiet);
        assert_eq!(gate.total(), 102);
    }

    #[test]
    fn long_values_are_shortened() {
        let long = "x".repeat(60_000);
        let short = shorten(&long);
        assert!(
            short.len() < 300 && short.ends_with("(59800 more characters)"),
            "{short}"
        );
        assert_eq!(shorten("policies/move.ron"), "policies/move.ron");
    }
}
