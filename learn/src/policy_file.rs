//! The policy file: RON, with a format name and version, a SHA-256 checksum of the policy, and
//! everything evaluation needs. A damaged, truncated, mismatched or inconsistent file is refused
//! with an error that names the file and says what is wrong.

use std::path::Path;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::policy::MultiGpPolicy;

pub const FORMAT: &str = "stp-gp-policy";
/// 2: the GPs carry each support point's noise instead of the Cholesky factor, which is
/// rebuilt on reading (a 500-point policy: 0.5 MB instead of 9 MB).
pub const VERSION: u32 = 2;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyFile {
    pub format: String,
    pub version: u32,
    /// SHA-256 (hex) of the policy written as compact RON.
    pub checksum: String,
    pub policy: MultiGpPolicy,
}

#[derive(Debug, thiserror::Error)]
pub enum PolicyFileError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}:{detail}")]
    Parse { path: String, detail: String },
    #[error("{path}: not a policy file (format {found:?}, expected {FORMAT:?})")]
    Format { path: String, found: String },
    #[error("{path}: format version {found}, this program reads version {VERSION}")]
    Version { path: String, found: u32 },
    #[error("{path}: damaged: the checksum does not match the contents")]
    Checksum { path: String },
    #[error("{path}: {detail}")]
    Mismatch { path: String, detail: String },
    #[error("{path}: inconsistent policy: {detail}")]
    Inconsistent { path: String, detail: String },
    #[error("writing {path}: {detail}")]
    Write { path: String, detail: String },
}

/// SHA-256 (hex) of the compact RON of `policy`.
pub fn checksum(policy: &MultiGpPolicy) -> Result<String, ron::Error> {
    let text = ron::to_string(policy)?;
    let digest = Sha256::digest(text.as_bytes());
    Ok(digest.iter().map(|b| format!("{b:02x}")).collect())
}

/// Writes `policy` to `path` (through a temporary file and a rename, so a reader never sees half
/// a file); returns the checksum.
pub fn save(policy: &MultiGpPolicy, path: &Path) -> Result<String, PolicyFileError> {
    let write_error = |detail: String| PolicyFileError::Write {
        path: path.display().to_string(),
        detail,
    };
    policy.check().map_err(&write_error)?;
    let sum = checksum(policy).map_err(|e| write_error(e.to_string()))?;
    let file = PolicyFile {
        format: FORMAT.to_string(),
        version: VERSION,
        checksum: sum.clone(),
        policy: policy.clone(),
    };
    let config = ron::ser::PrettyConfig::new()
        .compact_arrays(true)
        .indentor(" ".to_string());
    let text = ron::ser::to_string_pretty(&file, config).map_err(|e| write_error(e.to_string()))?;
    let temporary = path.with_extension("ron.partial");
    std::fs::write(&temporary, text).map_err(|e| write_error(e.to_string()))?;
    std::fs::rename(&temporary, path).map_err(|e| write_error(e.to_string()))?;
    Ok(sum)
}

/// What a caller expects of a policy it loads.
#[derive(Debug, Clone, Default)]
pub struct Expected<'a> {
    pub state_names: Option<&'a [&'a str]>,
    pub action_names: Option<&'a [&'a str]>,
}

/// Reads and checks a policy file.
pub fn load(path: &Path, expected: &Expected<'_>) -> Result<MultiGpPolicy, PolicyFileError> {
    load_with_checksum(path, expected).map(|(policy, _)| policy)
}

/// Reads and checks a policy file; also returns its (verified) checksum, e.g. to compare with
/// an announcement without serialising the policy again.
pub fn load_with_checksum(
    path: &Path,
    expected: &Expected<'_>,
) -> Result<(MultiGpPolicy, String), PolicyFileError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| PolicyFileError::Io {
        path: name.clone(),
        source,
    })?;
    parse_with_checksum(&text, &name, expected)
}

/// Checks a policy file's text; `name` is used in errors.
pub fn parse(
    text: &str,
    name: &str,
    expected: &Expected<'_>,
) -> Result<MultiGpPolicy, PolicyFileError> {
    parse_with_checksum(text, name, expected).map(|(policy, _)| policy)
}

/// `parse`, also returning the verified checksum.
pub fn parse_with_checksum(
    text: &str,
    name: &str,
    expected: &Expected<'_>,
) -> Result<(MultiGpPolicy, String), PolicyFileError> {
    // Only the header, other fields ignored: when the whole file does not parse, a file of
    // another format or version should say so rather than complain about some field.
    #[derive(Deserialize)]
    struct Header {
        format: String,
        version: u32,
    }
    let file: PolicyFile = match ron::from_str(text) {
        Ok(file) => file,
        Err(e) => {
            if let Ok(h) = ron::from_str::<Header>(text) {
                if h.format != FORMAT {
                    return Err(PolicyFileError::Format {
                        path: name.to_string(),
                        found: h.format,
                    });
                }
                if h.version != VERSION {
                    return Err(PolicyFileError::Version {
                        path: name.to_string(),
                        found: h.version,
                    });
                }
            }
            return Err(PolicyFileError::Parse {
                path: name.to_string(),
                detail: e.to_string(),
            });
        }
    };
    if file.format != FORMAT {
        return Err(PolicyFileError::Format {
            path: name.to_string(),
            found: file.format,
        });
    }
    if file.version != VERSION {
        return Err(PolicyFileError::Version {
            path: name.to_string(),
            found: file.version,
        });
    }
    let sum = checksum(&file.policy).map_err(|e| PolicyFileError::Parse {
        path: name.to_string(),
        detail: e.to_string(),
    })?;
    if sum != file.checksum {
        return Err(PolicyFileError::Checksum {
            path: name.to_string(),
        });
    }
    let mut policy = file.policy;
    for (what, wanted, found) in [
        ("state", expected.state_names, &policy.state_names),
        ("action", expected.action_names, &policy.action_names),
    ] {
        if let Some(wanted) = wanted {
            if wanted.len() != found.len() || wanted.iter().zip(found).any(|(a, b)| a != b) {
                return Err(PolicyFileError::Mismatch {
                    path: name.to_string(),
                    detail: format!("{what} dimensions are {found:?}, expected {wanted:?}"),
                });
            }
        }
    }
    for (a, gp) in policy.gps.iter_mut().enumerate() {
        gp.restore_factor()
            .map_err(|detail| PolicyFileError::Inconsistent {
                path: name.to_string(),
                detail: format!("GP {a}: {detail}"),
            })?;
    }
    policy
        .check()
        .map_err(|detail| PolicyFileError::Inconsistent {
            path: name.to_string(),
            detail,
        })?;
    Ok((policy, sum))
}
