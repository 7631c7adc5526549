//! Log lines: no colour codes when stderr is not a terminal (or NO_COLOR is set), and one JSON
//! object per line with `--log-format json`.

use std::process::Command;

fn stderr_of(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_stp"))
        .args(args)
        .env("RUST_LOG", "info")
        .output()
        .expect("stp runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stderr).expect("utf-8")
}

#[test]
fn logs_to_a_file_have_no_colours_and_json_lines_parse() {
    let text = stderr_of(&["match", "--minutes", "0.02"]);
    assert!(text.contains("INFO"), "{text}");
    assert!(!text.contains('\u{1b}'), "colour codes in {text:?}");
    let json = stderr_of(&["--log-format", "json", "match", "--minutes", "0.02"]);
    let lines: Vec<&str> = json.lines().filter(|l| l.starts_with('{')).collect();
    assert!(!lines.is_empty(), "{json}");
    for line in lines {
        let v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
        assert!(
            v.get("level").is_some() && v.get("fields").is_some(),
            "{line}"
        );
    }
}
