//! The full circle on real sockets over loopback: `stp sim --ssl` serves the SSL world, each team
//! (`stp ai`) sees it through its own `stp ssl-bridge` and drives through it. In 30 s of real
//! time both teams' commands reach the simulator in (nearly) every frame, and nothing on the SSL
//! side is refused or answered with an error. (Whether the kickoff is taken is not asserted:
//! through the bridges the kicker often hovers behind the ball; see docs/measurements.md.)

mod support;

use std::process::Stdio;
use std::time::{Duration, Instant};

use support::{free_udp_port, stp_in_repo as stp, Killed};

const SECONDS: f64 = 30.0;

#[test]
fn two_teams_play_through_their_bridges_against_the_ssl_simulator() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let summary = dir.path().join("sim.json");
    let vision = format!("224.5.23.2:{}", free_udp_port());
    let referee = format!("224.5.23.1:{}", free_udp_port());
    let (blue, yellow) = (free_udp_port(), free_udp_port());
    let mut sim = stp()
        .args([
            "sim",
            "--ssl",
            "--url",
            "memq://",
            "--seconds",
            &SECONDS.to_string(),
        ])
        .args([
            "--half-seconds",
            "13",
            "--ssl-vision",
            &vision,
            "--ssl-referee",
            &referee,
        ])
        .args(["--ssl-control-ports", &format!("{blue},{yellow}")])
        .arg("--json")
        .arg(&summary)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("stp sim starts");
    let mut others = Killed(Vec::new());
    for (team, port) in [("yellow", yellow), ("blue", blue)] {
        let url = format!("udpm://239.255.76.67:{}?ttl=0", free_udp_port());
        others.0.push(
            stp()
                .args(["ssl-bridge", "--team", team, "--interface", "127.0.0.1"])
                .args(["--vision", &vision, "--referee", &referee, "--url", &url])
                .args(["--simulator", &format!("127.0.0.1:{port}")])
                .stderr(Stdio::null())
                .spawn()
                .expect("stp ssl-bridge starts"),
        );
        others.0.push(
            stp()
                .args(["ai", "--team", team, "--config", "configs/team_default.ron"])
                .args(["--url", &url])
                .stderr(Stdio::null())
                .spawn()
                .expect("stp ai starts"),
        );
    }
    let start = Instant::now();
    let status = loop {
        if let Some(status) = sim.try_wait().expect("the simulator") {
            break status;
        }
        assert!(
            start.elapsed() < Duration::from_secs_f64(SECONDS + 30.0),
            "the simulator did not finish"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    let mut stdout = String::new();
    std::io::Read::read_to_string(&mut sim.stdout.take().expect("stdout"), &mut stdout)
        .expect("the simulator's output");
    assert!(status.success(), "{stdout}");
    let ssl_line = stdout
        .lines()
        .find(|l| l.starts_with("ssl:"))
        .unwrap_or_else(|| panic!("an SSL status line in {stdout}"));
    assert!(ssl_line.contains("(0 errors answered)"), "{ssl_line}");
    assert!(ssl_line.ends_with("nothing refused"), "{ssl_line}");
    let report = support::read_json(&summary);
    let frames = report["frames"].as_f64().expect("frames");
    let applied = report["commands_applied"].as_f64().expect("commands");
    // Six robots a team, two teams: nearly every frame carries both teams' commands.
    assert!(
        applied > 0.8 * 12.0 * frames,
        "{applied} commands in {frames} frames"
    );
    assert_eq!(report["lockstep_timeouts"].as_f64(), Some(0.0), "{report}");
}
