//! Links the system LCM library. pkg-config is asked first (it knows non-standard prefixes);
//! a plain `-llcm` is the fallback, which works for Debian's liblcm-dev without glib's .pc files.
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-env-changed=LCM_LIB_DIR");
    if let Ok(dir) = std::env::var("LCM_LIB_DIR") {
        println!("cargo:rustc-link-search=native={dir}");
        println!("cargo:rustc-link-lib=dylib=lcm");
        return;
    }
    let output = Command::new("pkg-config").args(["--libs", "lcm"]).output();
    if let Ok(out) = output {
        if out.status.success() {
            for flag in String::from_utf8_lossy(&out.stdout).split_whitespace() {
                if let Some(dir) = flag.strip_prefix("-L") {
                    println!("cargo:rustc-link-search=native={dir}");
                } else if let Some(lib) = flag.strip_prefix("-l") {
                    if lib == "lcm" {
                        println!("cargo:rustc-link-lib=dylib=lcm");
                    }
                }
            }
            return;
        }
    }
    println!("cargo:rustc-link-lib=dylib=lcm");
}
