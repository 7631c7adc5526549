//! `stp`: the command-line front of the STP game AI.

mod ai;
mod collect;
mod compare_cmd;
mod compare_matches;
mod compare_moves;
mod compare_stats;
mod describe;
mod interrupt;
mod log_show;
mod match_cmd;
mod match_nodes;
mod match_record;
mod match_report;
mod plots;
mod script;
mod script_config;
mod script_env;
mod script_train;
mod script_vis;
mod selfcheck;
mod sim_cmd;
mod sim_ssl_args;
mod spy;
mod ssl_bridge_cmd;
mod ssl_log_show;
mod train_cmd;
mod train_external;
mod view_cmd;

use clap::{Parser, Subcommand};

/// LCM's default provider: UDP multicast that stays on this host (ttl=0).
pub const DEFAULT_URL: &str = "udpm://239.255.76.67:7667?ttl=0";

#[derive(Debug, Parser)]
#[command(
    name = "stp",
    version,
    about = "Skills-Tactics-Plays game AI for RoboCup SSL: the simulated field and the tools for the LCM wire",
    long_about = "Skills-Tactics-Plays game AI for RoboCup SSL.\n\n\
        Logging goes to stderr and is set with RUST_LOG (e.g. RUST_LOG=debug); colours only on a \
        terminal and never with NO_COLOR set; --log-format json writes one JSON object per line."
)]
struct Cli {
    /// How log lines are written: text (for people) or json (one object per line, for machines).
    #[arg(long, global = true, value_enum, default_value = "text")]
    log_format: LogFormat,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum LogFormat {
    Text,
    Json,
}

/// Logging to stderr at RUST_LOG's level (warn by default); ANSI colours only when stderr is a
/// terminal and NO_COLOR is not set.
fn init_logging(format: LogFormat) {
    use std::io::IsTerminal;
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn"));
    let colour = std::io::stderr().is_terminal()
        && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr);
    match format {
        LogFormat::Text => builder.with_ansi(colour).init(),
        LogFormat::Json => builder.json().with_ansi(false).init(),
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print every message on matching channels, decoded (the type is found by its fingerprint).
    Spy(spy::SpyArgs),
    /// Work with LCM log files.
    Log {
        #[command(subcommand)]
        command: LogCommand,
    },
    /// Publish a sample of every message type and check it arrives intact (memq and udpm).
    Selfcheck(selfcheck::SelfcheckArgs),
    /// Run the simulated field as an LCM node (VISION, REFEREE, COMMANDS_*, SIM_CONTROL).
    Sim(sim_cmd::SimArgs),
    /// Run one team as an LCM node (answers VISION on COMMANDS_<TEAM>, takes SKILL_REQUEST).
    Ai(ai::AiArgs),
    /// Drive one robot of a running team with a named skill (or release it).
    Skill(ai::SkillArgs),
    /// Play a whole game in one process (simulator, referee and both teams over memq://).
    Match(match_cmd::MatchArgs),
    /// Run an experiment script (Lua; see scripts/README.md).
    Run(script::RunArgs),
    /// Learn the gp_move policy with REPS on the simulated field (configs/train.ron).
    Train(train_cmd::TrainArgs),
    /// Compare the move skills on held-out moves, then pd_move against gp_move in matches.
    Compare(compare_cmd::CompareArgs),
    /// Connect one team's LCM world to an SSL field: SSL-Vision and the game controller in,
    /// commands out to an SSL simulator (the simulation protocol or grSim).
    SslBridge(ssl_bridge_cmd::SslBridgeArgs),
    /// Watch a field in the browser, live from LCM or from a log (http://127.0.0.1:8080/).
    View(view_cmd::ViewArgs),
}

#[derive(Debug, Subcommand)]
enum LogCommand {
    /// Print the messages of a log, decoded: an LCM log (lcm-logger) or a league log file.
    Show(log_show::LogShowArgs),
}

fn main() {
    // A bad argument (an unknown move skill, say) exits 1 like every other error; help and
    // version exit 0.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            std::process::exit(if e.use_stderr() { 1 } else { 0 });
        }
    };
    init_logging(cli.log_format);
    interrupt::install();
    let result = match &cli.command {
        Command::Spy(args) => spy::run(args),
        Command::Log {
            command: LogCommand::Show(args),
        } => log_show::run(args),
        Command::Selfcheck(args) => selfcheck::run(args),
        Command::Sim(args) => sim_cmd::run(args),
        Command::Ai(args) => ai::run_ai(args),
        Command::Skill(args) => ai::run_skill(args),
        Command::Match(args) => match_cmd::run(args),
        Command::Run(args) => script::run(args),
        Command::Train(args) => train_cmd::run(args),
        Command::Compare(args) => compare_cmd::run(args),
        Command::SslBridge(args) => ssl_bridge_cmd::run(args),
        Command::View(args) => view_cmd::run(args),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
