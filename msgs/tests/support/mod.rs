//! Builds the C harness once per test binary: lcm-gen's C output for `lcmtypes/` plus the
//! generated harness, compiled with gcc against the system liblcm.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

pub fn lcmtypes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("lcmtypes")
}

fn run(cmd: &mut Command) {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?} (run `make setup`): {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Path of the compiled harness (kept for the life of the test process).
pub fn harness() -> &'static Path {
    static HARNESS: OnceLock<PathBuf> = OnceLock::new();
    HARNESS.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c-harness");
        std::fs::create_dir_all(&dir).expect("harness dir");
        let mut files: Vec<PathBuf> = std::fs::read_dir(lcmtypes_dir())
            .expect("lcmtypes")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "lcm"))
            .collect();
        files.sort();
        run(Command::new("lcm-gen")
            .arg("-c")
            .arg("--c-cpath")
            .arg(&dir)
            .arg("--c-hpath")
            .arg(&dir)
            .args(&files));
        let schema = lcm_typegen::load_dir(&lcmtypes_dir()).expect("schema");
        std::fs::write(
            dir.join("harness.c"),
            lcm_typegen::generate_c_harness(&schema),
        )
        .expect("write harness");
        let sources: Vec<PathBuf> = std::fs::read_dir(&dir)
            .expect("gen dir")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "c"))
            .collect();
        let exe = dir.join("harness");
        run(Command::new("gcc")
            .arg("-O1")
            .arg("-w")
            .arg("-I")
            .arg(&dir)
            .arg("-o")
            .arg(&exe)
            .args(&sources)
            .arg("-llcm"));
        exe
    })
}

/// Runs the harness and returns its standard output.
pub fn harness_output(args: &[&str]) -> Result<String, String> {
    let out = Command::new(harness())
        .args(args)
        .output()
        .map_err(|e| e.to_string())?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    } else {
        Err(format!(
            "harness {args:?} exited with {}: {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}
