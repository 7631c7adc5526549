//! `stp match` as separate processes: on a network URL (`stp sim` and one `stp ai` per team, in
//! lockstep), or over the league's protocols with `--ssl` (`stp sim --ssl` and, per team, `stp
//! ssl-bridge` and `stp ai` on a URL of its own, in real time, over loopback multicast). The
//! report is the embedded match's.

use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use engine::arrivals::ArrivalSummary;

use crate::match_cmd::{setup, MatchArgs};
use crate::match_report::{MatchReport, SimSummary};

/// An `stp ai` started for the match, and where it writes its time-to-position figures.
struct Ai {
    child: Child,
    report: PathBuf,
}

/// Starts `command` and waits for the line that says it is ready (it has subscribed or
/// joined); the rest of its error stream is read on, so its warnings never block it.
fn start_until(mut command: Command, what: &str, ready: impl Fn(&str) -> bool) -> Result<Child> {
    let mut child = command
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("starting {what}"))?;
    let Some(stderr) = child.stderr.take() else {
        anyhow::bail!("{what}: no error stream");
    };
    let mut lines = std::io::BufReader::new(stderr).lines();
    let mut said = Vec::new();
    loop {
        match lines.next() {
            Some(Ok(line)) if ready(&line) => break,
            Some(Ok(line)) => said.push(line),
            _ => {
                let _ = child.kill();
                let _ = child.wait();
                anyhow::bail!("{what} did not start: {}", said.join(" / "));
            }
        }
    }
    std::thread::spawn(move || for _ in lines {});
    Ok(child)
}

fn start_ai(exe: &Path, color: &str, config: &Path, url: &str) -> Result<Ai> {
    // Refused here, before any process starts, when the file is bad.
    roles::team_file::read(config).map_err(anyhow::Error::msg)?;
    let report = std::env::temp_dir().join(format!(
        "stp-match-{}-{color}-arrivals.json",
        std::process::id()
    ));
    let mut command = Command::new(exe);
    command
        .args(["ai", "--team", color, "--url", url, "--config"])
        .arg(config)
        .arg("--report")
        .arg(&report)
        .stdin(Stdio::piped());
    // `stp ai` prints its start line once it has subscribed: only then may the simulator send
    // its first frame, or that frame is lost and the game starts with a timeout.
    let child = start_until(command, &format!("stp ai ({color})"), |line| {
        line.starts_with("stp ai:") && line.contains(" team on ")
    })?;
    Ok(Ai { child, report })
}

/// Closing an AI's input ends it: it writes its time-to-position figures and exits.
fn finish(ais: Vec<Ai>) -> [Option<ArrivalSummary>; 2] {
    let mut arrivals = [None, None];
    for (i, mut ai) in ais.into_iter().enumerate() {
        drop(ai.child.stdin.take());
        if !wait_for(&mut ai.child, Duration::from_secs(5)) {
            let _ = ai.child.kill();
            let _ = ai.child.wait();
        }
        if let Ok(text) = std::fs::read_to_string(&ai.report) {
            arrivals[i] = serde_json::from_str(&text).ok();
        }
        let _ = std::fs::remove_file(&ai.report);
    }
    arrivals
}

/// Waits up to `limit` for `child` to exit; whether it did.
fn wait_for(child: &mut Child, limit: Duration) -> bool {
    let started = Instant::now();
    while started.elapsed() < limit {
        if let Ok(Some(_)) = child.try_wait() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

/// The simulator's arguments every way of playing shares: seed, realism, model, the halves.
fn sim_args(args: &MatchArgs) -> Vec<String> {
    let half = args.minutes * 30.0;
    [
        "--seed",
        &args.seed.to_string(),
        "--realism",
        &args.realism,
        "--model",
        &format!("{:?}", args.model).to_lowercase(),
        "--half-seconds",
        &half.to_string(),
        "--seconds",
        &(2.0 * half + 2.5).to_string(),
    ]
    .map(String::from)
    .into_iter()
    .chain(
        args.robots
            .iter()
            .flat_map(|r| ["--robots".into(), format!("{},{}", r.yellow, r.blue)]),
    )
    .collect()
}

/// Runs the simulator with `extra` arguments to its end and reads its summary.
fn run_sim(exe: &Path, args: &MatchArgs, extra: &[String]) -> Result<SimSummary> {
    let summary_file = std::env::temp_dir().join(format!("stp-match-{}.json", std::process::id()));
    let status = Command::new(exe)
        .arg("sim")
        .args(extra)
        .args(sim_args(args))
        .arg("--json")
        .arg(&summary_file)
        .stdout(Stdio::null())
        .status()
        .context("running stp sim")?;
    if !status.success() {
        anyhow::bail!("stp sim failed");
    }
    let text = std::fs::read_to_string(&summary_file)
        .with_context(|| format!("{}", summary_file.display()))?;
    let _ = std::fs::remove_file(&summary_file);
    serde_json::from_str(&text)
        .with_context(|| format!("{}: the simulator's summary", summary_file.display()))
}

fn check_minutes(args: &MatchArgs) -> Result<()> {
    if !(args.minutes > 0.0 && args.minutes <= 60.0) {
        anyhow::bail!("--minutes must lie in (0, 60], is {}", args.minutes);
    }
    Ok(())
}

/// The same match as separate processes on `args.url`: `stp sim` and one `stp ai` per team.
pub fn play_as_nodes(args: &MatchArgs) -> Result<MatchReport> {
    check_minutes(args)?;
    let exe = std::env::current_exe().context("finding the stp program")?;
    let mut ais = Vec::new();
    for (color, path) in [("yellow", &args.yellow), ("blue", &args.blue)] {
        ais.push(start_ai(&exe, color, path, &args.url)?);
    }
    let started = Instant::now();
    let extra = [
        "--url",
        &args.url,
        "--wait-for",
        "yellow,blue",
        "--mode",
        "lockstep",
        "--retransmit-ms",
        &args.retransmit_ms.to_string(),
    ]
    .map(String::from);
    let summary = run_sim(&exe, args, &extra);
    let arrivals = finish(ais);
    let wall = started.elapsed().as_secs_f64();
    Ok(MatchReport::new(&setup(args), &summary?, arrivals, wall))
}

/// A UDP port nothing on this machine uses now (the match's groups and ports are its own, so
/// two matches, or a match and a simulator on the standard ports, do not hear each other).
fn free_udp_port() -> Result<u16> {
    let socket = std::net::UdpSocket::bind("127.0.0.1:0").context("finding a free UDP port")?;
    Ok(socket.local_addr().context("a free UDP port")?.port())
}

/// Bridges killed when the match ends, however it ends.
struct Bridges(Vec<Child>);

impl Drop for Bridges {
    fn drop(&mut self) {
        for child in &mut self.0 {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// The full circle: `stp sim --ssl` on its own groups and ports on 127.0.0.1; per team an `stp
/// ssl-bridge` and an `stp ai` on a multicast URL of their own. Real time: a two-minute match
/// takes two minutes, or one at `--speed 2`.
pub fn play_over_ssl(args: &MatchArgs) -> Result<MatchReport> {
    check_minutes(args)?;
    let exe = std::env::current_exe().context("finding the stp program")?;
    let vision = format!("224.5.23.2:{}", free_udp_port()?);
    let referee = format!("224.5.23.1:{}", free_udp_port()?);
    let ports = [free_udp_port()?, free_udp_port()?];
    let mut bridges = Bridges(Vec::new());
    let mut ais = Vec::new();
    for (k, (color, path)) in [("yellow", &args.yellow), ("blue", &args.blue)]
        .into_iter()
        .enumerate()
    {
        let url = format!("udpm://239.255.76.67:{}?ttl=0", free_udp_port()?);
        ais.push(start_ai(&exe, color, path, &url)?);
        let mut bridge = Command::new(&exe);
        bridge
            .args(["ssl-bridge", "--team", color, "--interface", "127.0.0.1"])
            .args(["--vision", &vision, "--referee", &referee, "--url", &url])
            .args(["--simulator", &format!("127.0.0.1:{}", ports[k])])
            .args(["--config"])
            .arg(path)
            .args(["--status-every", "0"]);
        bridges.0.push(start_until(
            bridge,
            &format!("stp ssl-bridge ({color})"),
            |line| line.starts_with("stp ssl-bridge:") && line.contains(" team; "),
        )?);
    }
    let started = Instant::now();
    let extra = [
        "--ssl",
        "--url",
        "memq://",
        "--ssl-interface",
        "127.0.0.1",
        "--ssl-vision",
        &vision,
        "--ssl-referee",
        &referee,
        "--ssl-control-ports",
        // Blue's port first, as the simulator takes them.
        &format!("{},{}", ports[1], ports[0]),
        "--speed",
        &args.speed.to_string(),
    ]
    .map(String::from);
    let summary = run_sim(&exe, args, &extra);
    drop(bridges);
    let arrivals = finish(ais);
    let wall = started.elapsed().as_secs_f64();
    Ok(MatchReport::new(&setup(args), &summary?, arrivals, wall))
}
