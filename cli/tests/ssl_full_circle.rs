//! The full circle on real sockets over loopback, started with one command: `stp match --ssl`
//! runs `stp sim --ssl` and, per team, an `stp ssl-bridge` and an `stp ai` on a URL of its own,
//! for a two-minute match in real time, and prints the embedded match's report. Nearly every
//! camera frame is answered by both teams' six commands, both teams kick, both get to their
//! positions.
//! (Goals are not asserted here: in two minutes even the embedded match scores 0 or 1; the
//! scoring path through the protocols is `ssl_goal.rs`.)

mod support;

#[test]
fn a_two_minute_match_over_the_leagues_protocols_reports_as_the_embedded_one() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("match.json");
    let out = support::succeeds(
        support::stp_in_repo()
            .args(["match", "--ssl", "--minutes", "2", "--json"])
            .arg(&path),
    );
    let table = String::from_utf8_lossy(&out.stdout);
    let report = support::read_json(&path);
    let frames = report["frames"].as_f64().expect("frames");
    let applied = report["commands_applied"].as_f64().expect("commands");
    assert!(frames >= 12_000.0, "{frames} frames\n{table}");
    // With realistic vision (the default) the cameras run at 62.5 Hz and a team answers each
    // camera frame, the simulator at 100 Hz: 12 x 0.625 = 7.5 robot commands a frame when every
    // answer arrives (3 % of commands are lost on the way by the profile).
    assert!(
        applied >= 0.9 * 7.5 * frames,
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
    assert_eq!(goals, score, "{table}");
    assert!(report["url"].as_str().is_some_and(|u| u.starts_with("ssl")));
}
