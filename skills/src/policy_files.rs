//! Where policy files may come from and how they are read: a policy named by a `POLICY`
//! announcement (outside input) must lie in one of the team's policy folders, be a regular file
//! and be at most [`MAX_POLICY_BYTES`]; every policy file is read through a reader that stops at
//! that size (a FIFO, `/dev/zero` or a file growing while it is read cannot block or flood the
//! team); and an error about a refused file quotes nothing of its contents.

use std::io::Read;
use std::path::{Path, PathBuf};

use learn::policy_file::{self, Expected, PolicyFileError};
use learn::MultiGpPolicy;

/// The largest policy file read, bytes (the shipped policy is 0.3 MB, the largest ever written
/// 9 MB).
pub const MAX_POLICY_BYTES: u64 = 64 << 20;
/// The longest announced path considered, bytes.
const MAX_PATH_BYTES: usize = 4096;

/// The folders announced policies may come from, canonical.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PolicyFolders(Vec<PathBuf>);

impl PolicyFolders {
    /// Adds `dir` (made canonical; a folder that does not exist is refused).
    pub fn allow(&mut self, dir: &Path) -> Result<(), String> {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        let canonical = dir
            .canonicalize()
            .map_err(|e| format!("policy folder {}: {e}", dir.display()))?;
        if !self.0.contains(&canonical) {
            self.0.push(canonical);
        }
        Ok(())
    }

    /// The canonical path of an announced file, if it may be read: inside one of the folders,
    /// a regular file, within the size limit.
    pub fn admit(&self, announced: &str) -> Result<PathBuf, String> {
        if announced.len() > MAX_PATH_BYTES {
            return Err(format!(
                "a path of {} bytes (at most {MAX_PATH_BYTES})",
                announced.len()
            ));
        }
        if self.0.is_empty() {
            return Err(format!(
                "{announced}: this team has no policy folder (give it a policy file or \
                 --policy-dir)"
            ));
        }
        let path = Path::new(announced)
            .canonicalize()
            .map_err(|e| format!("{announced}: {e}"))?;
        if !self.0.iter().any(|dir| path.starts_with(dir)) {
            return Err(format!(
                "{announced}: not in a policy folder of this team ({})",
                self.0
                    .iter()
                    .map(|d| d.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        regular_and_small(&path)?;
        Ok(path)
    }
}

fn regular_and_small(path: &Path) -> Result<(), String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !meta.is_file() {
        return Err(format!("{}: not a regular file", path.display()));
    }
    if meta.len() > MAX_POLICY_BYTES {
        return Err(format!(
            "{}: {} bytes (a policy file has at most {MAX_POLICY_BYTES})",
            path.display(),
            meta.len()
        ));
    }
    Ok(())
}

/// Reads and checks the policy file at `path` for the state layout `expected`, with its
/// checksum. Errors name the file and quote nothing of it.
pub fn read(path: &Path, expected: &Expected<'_>) -> Result<(MultiGpPolicy, String), String> {
    regular_and_small(path)?;
    let name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|e| format!("{name}: {e}"))?;
    let mut text = String::new();
    file.take(MAX_POLICY_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| format!("{name}: {e}"))?;
    if text.len() as u64 > MAX_POLICY_BYTES {
        return Err(format!(
            "{name}: grew beyond {MAX_POLICY_BYTES} bytes while read"
        ));
    }
    policy_file::parse_with_checksum(&text, &name, expected).map_err(|e| quiet(e, &name))
}

/// The error without the parts that quote the file (a token found, a format's name).
fn quiet(e: PolicyFileError, name: &str) -> String {
    match e {
        PolicyFileError::Parse { detail, .. } => {
            // RON errors start with the position, "line:column: ...".
            let at: String = detail
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == ':')
                .collect();
            format!(
                "{name}: not a policy file (unreadable at {})",
                at.trim_matches(':')
            )
        }
        PolicyFileError::Format { .. } => format!("{name}: not a policy file"),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn announced_files_come_only_from_the_policy_folders_as_small_regular_files() {
        let dir = tempfile::tempdir().expect("dir");
        let inside = dir.path().join("policies");
        std::fs::create_dir(&inside).expect("dir");
        std::fs::write(inside.join("move.ron"), "(format: \"x\")").expect("write");
        std::fs::write(dir.path().join("secret"), "root:x:0:0").expect("write");
        let mut folders = PolicyFolders::default();
        assert!(folders.admit("anything").is_err(), "no folder: nothing");
        folders.allow(&inside).expect("allow");
        let ok = inside.join("move.ron");
        assert!(folders.admit(&ok.display().to_string()).is_ok());
        for bad in [
            dir.path().join("secret").display().to_string(),
            format!("{}/../secret", inside.display()),
            "/dev/zero".to_string(),
            "/etc/shadow".to_string(),
            inside.display().to_string(),
            "x".repeat(60_000),
        ] {
            let e = folders.admit(&bad).expect_err("refused");
            assert!(!e.contains("root:x") && e.len() < 600, "{e}");
        }
    }

    #[test]
    fn a_refused_file_is_not_quoted() {
        let dir = tempfile::tempdir().expect("dir");
        let path = dir.path().join("move.ron");
        std::fs::write(&path, "rootpassword:x:0:0:hidden").expect("write");
        let e = read(&path, &Expected::default()).expect_err("not a policy");
        assert!(!e.contains("rootpassword") && !e.contains("hidden"), "{e}");
        std::fs::write(&path, "(format: \"rootpassword\", version: 1)").expect("write");
        let e = read(&path, &Expected::default()).expect_err("not a policy");
        assert!(!e.contains("rootpassword"), "{e}");
    }
}
