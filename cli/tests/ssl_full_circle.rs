//! The full circle on real sockets over loopback, started with one command: `stp match --ssl`
//! runs `stp sim --ssl` and, per team, an `stp ssl-bridge` and an `stp ai` on a URL of its own,
//! and prints the embedded match's report. One minute of wall time: an eight-minute match at
//! eight times real time (capture times run at the simulation's pace), six robots against two,
//! so that goals come (the embedded match with these settings scores 3 to 11 over 24 seeds;
//! six against six scores about 0.4 a minute, none at all in some two-minute matches). Nearly
//! every camera frame is answered by every robot's command, both teams kick, both get to their
//! positions, goals are scored and counted.

mod support;

#[test]
fn a_match_over_the_leagues_protocols_scores_and_reports_as_the_embedded_one() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("match.json");
    let out = support::succeeds(
        support::stp_in_repo()
            .args(["match", "--ssl", "--minutes", "8", "--speed", "8"])
            .args(["--robots", "6,2", "--json"])
            .arg(&path),
    );
    let table = String::from_utf8_lossy(&out.stdout);
    let report = support::read_json(&path);
    let frames = report["frames"].as_f64().expect("frames");
    let applied = report["commands_applied"].as_f64().expect("commands");
    assert!(frames >= 48_000.0, "{frames} frames\n{table}");
    // With realistic vision (the default) the cameras run at 62.5 Hz and a team answers each
    // camera frame, the simulator at 100 Hz: 8 x 0.625 = 5 robot commands a frame when every
    // answer arrives (3 % of commands are lost on the way by the profile).
    assert!(
        applied >= 0.9 * 5.0 * frames,
        "{applied} commands in {frames} frames\n{table}"
    );
    assert_eq!(report["lockstep_timeouts"].as_f64(), Some(0.0), "{table}");
    assert_eq!(report["commands_rejected"].as_f64(), Some(0.0), "{table}");
    for team in ["yellow", "blue"] {
        assert!(
            report[team]["kicks"].as_f64().is_some_and(|k| k >= 1.0),
            "{team} never kicked\n{table}"
        );
        assert!(
            report[team]["time_to_position"]["mean_time_to_position_s"].is_number(),
            "{team} has no time-to-position figure\n{table}"
        );
    }
    let goals = report["goals"].as_array().expect("goals").len() as f64;
    let score = report["yellow"]["score"].as_f64().unwrap_or(-1.0)
        + report["blue"]["score"].as_f64().unwrap_or(-1.0);
    assert!(goals >= 1.0, "no goal in eight minutes\n{table}");
    assert_eq!(goals, score, "{table}");
    assert_eq!(report["blue"]["robots"].as_u64(), Some(2), "{table}");
    assert!(report["url"].as_str().is_some_and(|u| u.starts_with("ssl")));
}
