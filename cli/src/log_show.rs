//! `stp log show`: print the messages of an LCM log file (as `lcm-logger` writes it), or the
//! records of a league log file (`SSL_LOG_FILE`, plain or gzip).

use std::io::Write;

use anyhow::Context;
use lcm_rs::log_file::LogReader;

use crate::describe::describe;

#[derive(Debug, clap::Args)]
pub struct LogShowArgs {
    /// The log file: an LCM log, or a league log (recognised by its header).
    pub file: std::path::PathBuf,
    /// Only channels matching this regular expression (whole name; LCM logs).
    #[arg(long)]
    pub channel: Option<String>,
    /// One JSON object per message instead of a readable line.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &LogShowArgs) -> anyhow::Result<()> {
    if crate::ssl_log_show::is_ssl_log(&args.file) {
        if args.channel.is_some() {
            anyhow::bail!(
                "--channel filters LCM logs; {} is a league log",
                args.file.display()
            );
        }
        return crate::ssl_log_show::run(&args.file, args.json);
    }
    let filter = args
        .channel
        .as_deref()
        .map(|p| {
            regex::Regex::new(&format!("^(?:{p})$"))
                .with_context(|| format!("channel pattern `{p}`"))
        })
        .transpose()?;
    let file = std::fs::File::open(&args.file)
        .with_context(|| format!("opening {}", args.file.display()))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for event in LogReader::new(std::io::BufReader::new(file)) {
        let event = event.with_context(|| format!("{}", args.file.display()))?;
        if filter.as_ref().is_some_and(|f| !f.is_match(&event.channel)) {
            continue;
        }
        let line = describe(&event.channel, event.timestamp_us, &event.data, args.json);
        if writeln!(out, "{line}").is_err() {
            return Ok(());
        }
    }
    Ok(())
}
