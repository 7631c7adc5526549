//! Generates the message types from `lcmtypes/*.lcm`, the single source of truth of the wire format.
use std::path::Path;

fn main() {
    let dir = Path::new("lcmtypes");
    println!("cargo:rerun-if-changed=lcmtypes");
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            println!("cargo:rerun-if-changed={}", entry.path().display());
        }
    }
    let schema = match lcm_typegen::load_dir(dir) {
        Ok(schema) => schema,
        Err(e) => {
            // A build script reports errors by failing; this names the file and line.
            eprintln!("error: msgs/lcmtypes/{e}");
            std::process::exit(1);
        }
    };
    let out = Path::new(&std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("lcmtypes.rs");
    if let Err(e) = std::fs::write(&out, lcm_typegen::generate_rust(&schema)) {
        eprintln!("error: writing {}: {e}", out.display());
        std::process::exit(1);
    }
}
