//! The LCM type language, read and turned into code: a parser ([`parse`]), the validated
//! [`Schema`] with LCM's fingerprint, a Rust generator for `msgs`, and a C harness generator for
//! the interop tests. It has no Rust backend counterpart in `lcm-gen`, which is why it exists.

pub mod c_harness;
pub mod model;
pub mod parse;
pub mod rust_gen;

use std::path::Path;

pub use c_harness::generate_c_harness;
pub use model::Schema;
pub use rust_gen::generate_rust;

#[derive(Debug, thiserror::Error)]
pub enum TypegenError {
    #[error("{file}:{line}: {message}")]
    Syntax {
        file: String,
        line: usize,
        message: String,
    },
    #[error("{file}:{line}: {message}")]
    Invalid {
        file: String,
        line: usize,
        message: String,
    },
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

/// Reads every `*.lcm` file of a directory (sorted by name) into one validated schema.
pub fn load_dir(dir: &Path) -> Result<Schema, TypegenError> {
    let io = |source| TypegenError::Io {
        path: dir.display().to_string(),
        source,
    };
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "lcm"))
        .collect();
    files.sort();
    let mut structs = Vec::new();
    for file in files {
        let source = std::fs::read_to_string(&file).map_err(|source| TypegenError::Io {
            path: file.display().to_string(),
            source,
        })?;
        let name = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        structs.extend(parse::parse_source(&name, &source)?);
    }
    Schema::new(structs)
}
