//! Reading a config file from outside and checking its numbers: one reader every loader uses
//! (only regular files, at most `MAX_CONFIG_BYTES`), the range checks whose errors name the
//! field and the value, and the list of a RON text's numbers with their fields (what the tests
//! that try every field with a senseless value walk).

use std::io::Read;
use std::path::Path;

/// The largest config file read: the shipped ones are a few kB.
pub const MAX_CONFIG_BYTES: u64 = 4 * 1024 * 1024;

/// The text of the config file at `path`: a regular file (not a FIFO, a device or a folder,
/// which could block the reader or never end) of at most `MAX_CONFIG_BYTES`. The error keeps
/// the I/O error's kind (`NotFound` for a missing file) and, like any `std::fs` error, does
/// not repeat the path: the caller names it.
pub fn read_config_file(path: &Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind};
    let refuse_kind = |meta: &std::fs::Metadata| -> std::io::Result<()> {
        if !meta.is_file() {
            let what = if meta.is_dir() {
                "a folder"
            } else {
                "a FIFO, device or socket"
            };
            return Err(Error::new(
                ErrorKind::InvalidInput,
                format!("not a regular file ({what}); a config must be a file"),
            ));
        }
        if meta.len() > MAX_CONFIG_BYTES {
            return Err(too_large(meta.len()));
        }
        Ok(())
    };
    // Looked at before opening: opening a FIFO for reading blocks until a writer comes.
    refuse_kind(&std::fs::metadata(path)?)?;
    let file = std::fs::File::open(path)?;
    // And again on what was opened, should the path have been replaced in between.
    refuse_kind(&file.metadata()?)?;
    let mut bytes = Vec::new();
    file.take(MAX_CONFIG_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_CONFIG_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::new(
            ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

fn too_large(bytes: u64) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!("{bytes} bytes or more; a config file may have at most {MAX_CONFIG_BYTES}"),
    )
}

/// A config value out of its range: the field (its path in the file, `limits.max_speed`) and
/// what is wrong, the value included.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

impl FieldError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> FieldError {
        FieldError {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The same error seen from the file that holds this one's under `prefix`:
    /// `prefix.field`.
    pub fn under(self, prefix: &str) -> FieldError {
        FieldError {
            field: format!("{prefix}.{}", self.field),
            message: self.message,
        }
    }
}

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for FieldError {}

/// `value` finite and in `[min, max]`.
pub fn within(field: &str, value: f64, min: f64, max: f64) -> Result<(), FieldError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must lie in [{min}, {max}], is {value:?}"),
        ))
    }
}

/// `value` finite and in `(0, max]`.
pub fn positive(field: &str, value: f64, max: f64) -> Result<(), FieldError> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must be positive and at most {max}, is {value:?}"),
        ))
    }
}

/// `value` in `[0, 1]`.
pub fn probability(field: &str, value: f64) -> Result<(), FieldError> {
    within(field, value, 0.0, 1.0)
}

/// A whole number in `[min, max]`.
pub fn count(field: &str, value: u64, min: u64, max: u64) -> Result<(), FieldError> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must lie in [{min}, {max}], is {value:?}"),
        ))
    }
}

/// One number literal of a RON text: where it is and the field it is the value of, a path of
/// struct field names and, inside tuples and lists, positions (`learner.scale_bounds.1`;
/// `Some(..)` and other enum wrappers add nothing).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RonNumber {
    pub field: String,
    /// Byte range of the literal, sign included.
    pub span: std::ops::Range<usize>,
    /// Line of the literal, from 1.
    pub line: usize,
}

/// Every number literal of a RON text with the field it belongs to, in order. Comments and
/// strings are skipped. Meant for tests and error messages; a text it does not understand
/// gives a shorter list, never a panic.
pub fn ron_numbers(text: &str) -> Vec<RonNumber> {
    walk(text).0
}

/// The field whose value is at `line` and `column` (from 1, as in RON's errors), or the last
/// one before it.
pub fn field_at(text: &str, line: usize, column: usize) -> Option<String> {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let column_bytes: usize = text
        .get(line_start..)
        .unwrap_or("")
        .chars()
        .take_while(|c| *c != '\n')
        .take(column.saturating_sub(1))
        .map(char::len_utf8)
        .sum();
    let offset = line_start + column_bytes;
    walk(text)
        .1
        .into_iter()
        .take_while(|(_, at)| *at <= offset)
        .last()
        .map(|(field, _)| field)
}

/// A RON syntax or type error as RON gives it (line and column) with the field it is in:
/// `22:14-22:15: Expected integer (field robots.yellow)`.
pub fn describe_ron_error(text: &str, error: &ron::error::SpannedError) -> String {
    let start = &error.span.start;
    match field_at(text, start.line, start.col) {
        Some(field) if !field.is_empty() => format!("{error} (field {field})"),
        _ => error.to_string(),
    }
}

/// A RON text as `T`; an error names `origin` (the file), line, column and field.
pub fn parse_ron<T: serde::de::DeserializeOwned>(text: &str, origin: &str) -> Result<T, String> {
    ron::from_str(text).map_err(|e| format!("{origin}:{}", describe_ron_error(text, &e)))
}

/// The values `senseless_values_accepted` writes in place of each number.
pub const SENSELESS_VALUES: [&str; 5] = ["NaN", "inf", "-1", "0", "1e300"];

/// For tests of a loader: runs `load(name, text)` on `text` with each of its numbers in turn
/// replaced by each of `SENSELESS_VALUES`, and lists what went wrong: a case that loaded
/// though not in `allowed` (field, value), one in `allowed` that was refused, a panic, or an
/// error that names neither the file `name` nor the field (a tuple's element may be named by
/// its tuple). Empty: every number of the file is checked.
pub fn senseless_values_accepted(
    name: &str,
    text: &str,
    allowed: &[(&str, &str)],
    load: impl Fn(&str, &str) -> Result<(), String>,
) -> Vec<String> {
    let mut wrong = Vec::new();
    if ron_numbers(text).is_empty() {
        wrong.push(format!("{name}: no numbers found"));
    }
    for number in ron_numbers(text) {
        let field = number.field.as_str();
        // `damping.0` may be named as `damping`.
        let parent = match field.rsplit_once('.') {
            Some((parent, last)) if last.chars().all(|c| c.is_ascii_digit()) => parent,
            _ => field,
        };
        for value in SENSELESS_VALUES {
            let changed = format!(
                "{}{value}{}",
                &text[..number.span.start],
                &text[number.span.end..]
            );
            let result =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| load(name, &changed)));
            let is_allowed = allowed.contains(&(field, value));
            match result {
                Err(_) => wrong.push(format!("{name}: {field} = {value}: panicked")),
                Ok(Ok(())) if !is_allowed => {
                    wrong.push(format!("{name}: {field} = {value}: accepted"))
                }
                Ok(Err(e)) if is_allowed => wrong.push(format!(
                    "{name}: {field} = {value}: listed as allowed but refused: {e}"
                )),
                Ok(Err(e)) if !(e.contains(name) && (e.contains(field) || e.contains(parent))) => {
                    wrong.push(format!(
                        "{name}: {field} = {value}: the error does not name file and field: {e}"
                    ))
                }
                Ok(_) => {}
            }
        }
    }
    for (field, value) in allowed {
        if !ron_numbers(text).iter().any(|n| n.field == *field) {
            wrong.push(format!("{name}: allowed {field} = {value}: no such number"));
        }
    }
    wrong
}

/// The numbers of a RON text, and every field name with its path and where it starts.
fn walk(text: &str) -> (Vec<RonNumber>, Vec<(String, usize)>) {
    struct Frame {
        key: Option<String>,
        index: usize,
        wrapper: bool,
    }
    let bytes = text.as_bytes();
    let mut stack: Vec<Frame> = Vec::new();
    let mut out = Vec::new();
    let mut keys = Vec::new();
    let mut line = 1;
    let mut i = 0;
    let path = |stack: &[Frame]| -> String {
        let mut parts: Vec<String> = Vec::new();
        for frame in stack.iter().filter(|f| !f.wrapper) {
            parts.push(match &frame.key {
                Some(key) => key.clone(),
                None => frame.index.to_string(),
            });
        }
        parts.join(".")
    };
    let next_non_space = |mut j: usize| {
        while j < bytes.len() && bytes[j].is_ascii_whitespace() {
            j += 1;
        }
        bytes.get(j).copied()
    };
    while i < bytes.len() {
        let c = bytes[i];
        match c {
            b'\n' => {
                line += 1;
                i += 1;
            }
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                i += 2;
                while i < bytes.len() && !(bytes[i] == b'*' && bytes.get(i + 1) == Some(&b'/')) {
                    if bytes[i] == b'\n' {
                        line += 1;
                    }
                    i += 1;
                }
                i += 2;
            }
            b'"' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    match bytes[i] {
                        b'\\' => i += 1,
                        b'\n' => line += 1,
                        _ => {}
                    }
                    i += 1;
                }
                i += 1;
            }
            b'(' | b'[' | b'{' => {
                stack.push(Frame {
                    key: None,
                    index: 0,
                    wrapper: false,
                });
                i += 1;
            }
            b')' | b']' | b'}' => {
                stack.pop();
                i += 1;
            }
            b',' => {
                if let Some(top) = stack.last_mut() {
                    top.index += 1;
                    top.key = None;
                }
                i += 1;
            }
            b'-' | b'+' | b'0'..=b'9' | b'.'
                if c.is_ascii_digit()
                    || bytes
                        .get(i + 1)
                        .is_some_and(|d| d.is_ascii_digit() || *d == b'.') =>
            {
                let start = i;
                i += 1;
                while i < bytes.len() {
                    let d = bytes[i];
                    let exponent_sign =
                        (d == b'-' || d == b'+') && matches!(bytes[i - 1], b'e' | b'E');
                    if d.is_ascii_alphanumeric() || d == b'.' || d == b'_' || exponent_sign {
                        i += 1;
                    } else {
                        break;
                    }
                }
                out.push(RonNumber {
                    field: path(&stack),
                    span: start..i,
                    line,
                });
            }
            c if c.is_ascii_alphabetic() || c == b'_' => {
                let start = i;
                while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                    i += 1;
                }
                let word = &text[start..i];
                match next_non_space(i) {
                    Some(b':') => {
                        if let Some(top) = stack.last_mut() {
                            top.key = Some(word.to_string());
                            keys.push((path(&stack), start));
                        }
                    }
                    // `Some(..)`, `braking(..)`: the wrapper's parenthesis adds no level.
                    Some(b'(') => {
                        while i < bytes.len() && bytes[i] != b'(' {
                            i += 1;
                        }
                        stack.push(Frame {
                            key: None,
                            index: 0,
                            wrapper: true,
                        });
                        i += 1;
                    }
                    _ => {}
                }
            }
            _ => i += 1,
        }
    }
    (out, keys)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_numbers_of_a_ron_text_are_found_with_their_fields() {
        let text =
            "// a: 1\n(\n  a: 1.5e-3, // b: 2\n  name: \"x: 3\",\n  b: (c: -2, d: (4, 5.0)),\n  \
                    e: Some((0.1, 1)), f: braking((g: 7)), h: wheels,\n)";
        let found: Vec<(String, &str, usize)> = ron_numbers(text)
            .into_iter()
            .map(|n| (n.field, &text[n.span], n.line))
            .collect();
        let want = [
            ("a", "1.5e-3", 3),
            ("b.c", "-2", 5),
            ("b.d.0", "4", 5),
            ("b.d.1", "5.0", 5),
            ("e.0", "0.1", 6),
            ("e.1", "1", 6),
            ("f.g", "7", 6),
        ];
        let want: Vec<(String, &str, usize)> = want
            .iter()
            .map(|(f, t, l)| (f.to_string(), *t, *l))
            .collect();
        assert_eq!(found, want);
        assert_eq!(field_at(text, 5, 12).as_deref(), Some("b.c"));
        assert_eq!(field_at(text, 5, 16).as_deref(), Some("b.d"));
        // Nonsense is no panic.
        for text in [
            "", ")))", "((((", "\"", "/*", "a: -", "-.", "Some(", "1e", "é: ü",
        ] {
            ron_numbers(text);
            field_at(text, 1, 3);
            field_at(text, 9, 99);
        }
    }

    #[test]
    fn a_parse_error_names_file_line_and_field() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Counts {
            yellow: u32,
            blue: u32,
        }
        let e =
            parse_ron::<Counts>("(\n  yellow: 1,\n  blue: NaN,\n)", "sim.ron").expect_err("NaN");
        assert!(
            e.starts_with("sim.ron:3:") && e.ends_with("(field blue)"),
            "{e}"
        );
    }

    #[test]
    fn only_regular_files_of_sane_size_are_read() {
        let dir = std::env::temp_dir().join(format!("vocab-config-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let small = dir.join("small.ron");
        std::fs::write(&small, "(a: 1)").expect("write");
        assert_eq!(read_config_file(&small).expect("read"), "(a: 1)");
        let e = read_config_file(&dir).expect_err("a folder");
        assert!(e.to_string().contains("not a regular file"), "{e}");
        let e = read_config_file(&dir.join("none.ron")).expect_err("missing");
        assert_eq!(e.kind(), std::io::ErrorKind::NotFound);
        #[cfg(unix)]
        {
            let e = read_config_file(Path::new("/dev/zero")).expect_err("a device");
            assert!(e.to_string().contains("not a regular file"), "{e}");
            let fifo = dir.join("fifo.ron");
            let made = std::process::Command::new("mkfifo").arg(&fifo).status();
            if made.is_ok_and(|s| s.success()) {
                // Refused without waiting for a writer.
                let e = read_config_file(&fifo).expect_err("a FIFO");
                assert!(e.to_string().contains("FIFO"), "{e}");
            }
        }
        let big = dir.join("big.ron");
        let file = std::fs::File::create(&big).expect("create");
        file.set_len(MAX_CONFIG_BYTES + 1).expect("sparse");
        let e = read_config_file(&big).expect_err("too large");
        assert!(e.to_string().contains("at most"), "{e}");
        std::fs::write(&big, [0xff, 0xfe]).expect("write");
        let e = read_config_file(&big).expect_err("not text");
        assert!(e.to_string().contains("UTF-8"), "{e}");
        std::fs::remove_dir_all(&dir).expect("clean up");
    }

    #[test]
    fn range_errors_name_the_field_and_the_value() {
        assert!(within("a", 0.5, 0.0, 1.0).is_ok());
        for v in [f64::NAN, f64::INFINITY, -1.0, 1e300] {
            let e = within("a.b", v, 0.0, 1.0).expect_err("out");
            assert!(e.to_string().starts_with("a.b: ") && e.message.contains(&format!("{v:?}")));
        }
        assert!(positive("p", 0.0, 1.0).is_err() && positive("p", 1.0, 1.0).is_ok());
        assert!(count("n", 17, 0, 16).is_err() && count("n", 16, 0, 16).is_ok());
        assert_eq!(
            probability("q", 2.0).expect_err("2").under("x").field,
            "x.q"
        );
    }
}
