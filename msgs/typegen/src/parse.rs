//! Parser of the LCM type language: `package`, `struct`, members with fixed, variable and
//! multi-dimensional arrays, package-qualified type names, `const` declarations, and both kinds
//! of comment. Errors carry the file and line.

use crate::model::{Constant, Dim, Member, MemberType, Primitive, StructDef};
use crate::TypegenError;

struct Lexer<'a> {
    file: &'a str,
    src: &'a [u8],
    pos: usize,
    line: usize,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Word(String),
    Punct(char),
    Eof,
}

impl<'a> Lexer<'a> {
    fn err(&self, msg: impl Into<String>) -> TypegenError {
        TypegenError::Syntax {
            file: self.file.to_string(),
            line: self.line,
            message: msg.into(),
        }
    }

    fn skip_space_and_comments(&mut self) -> Result<(), TypegenError> {
        loop {
            match self.src.get(self.pos) {
                Some(b'\n') => {
                    self.line += 1;
                    self.pos += 1;
                }
                Some(c) if c.is_ascii_whitespace() => self.pos += 1,
                Some(b'/') if self.src.get(self.pos + 1) == Some(&b'/') => {
                    while let Some(&c) = self.src.get(self.pos) {
                        if c == b'\n' {
                            break;
                        }
                        self.pos += 1;
                    }
                }
                Some(b'/') if self.src.get(self.pos + 1) == Some(&b'*') => {
                    let start_line = self.line;
                    self.pos += 2;
                    loop {
                        match self.src.get(self.pos) {
                            None => {
                                self.line = start_line;
                                return Err(self.err("comment opened here is never closed"));
                            }
                            Some(b'*') if self.src.get(self.pos + 1) == Some(&b'/') => {
                                self.pos += 2;
                                break;
                            }
                            Some(b'\n') => {
                                self.line += 1;
                                self.pos += 1;
                            }
                            Some(_) => self.pos += 1,
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    fn next(&mut self) -> Result<Tok, TypegenError> {
        self.skip_space_and_comments()?;
        let Some(&c) = self.src.get(self.pos) else {
            return Ok(Tok::Eof);
        };
        if matches!(c, b'{' | b'}' | b'[' | b']' | b';' | b',' | b'=') {
            self.pos += 1;
            return Ok(Tok::Punct(c as char));
        }
        // Words cover identifiers, dotted names and numeric literals (constant values).
        let start = self.pos;
        while let Some(&c) = self.src.get(self.pos) {
            if c.is_ascii_alphanumeric() || matches!(c, b'_' | b'.' | b'-' | b'+') {
                self.pos += 1;
            } else {
                break;
            }
        }
        if self.pos == start {
            return Err(self.err(format!("unexpected character `{}`", c as char)));
        }
        Ok(Tok::Word(
            String::from_utf8_lossy(&self.src[start..self.pos]).into_owned(),
        ))
    }

    fn peek(&mut self) -> Result<Tok, TypegenError> {
        let (pos, line) = (self.pos, self.line);
        let t = self.next();
        self.pos = pos;
        self.line = line;
        t
    }

    fn expect_punct(&mut self, p: char) -> Result<(), TypegenError> {
        match self.next()? {
            Tok::Punct(c) if c == p => Ok(()),
            other => Err(self.err(format!("expected `{p}`, found {}", describe(&other)))),
        }
    }

    fn expect_word(&mut self, what: &str) -> Result<String, TypegenError> {
        match self.next()? {
            Tok::Word(w) => Ok(w),
            other => Err(self.err(format!("expected {what}, found {}", describe(&other)))),
        }
    }

    fn expect_ident(&mut self, what: &str) -> Result<String, TypegenError> {
        let w = self.expect_word(what)?;
        if !is_identifier(&w) {
            return Err(self.err(format!("`{w}` is not a valid {what}")));
        }
        Ok(w)
    }
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Word(w) => format!("`{w}`"),
        Tok::Punct(c) => format!("`{c}`"),
        Tok::Eof => "the end of the file".to_string(),
    }
}

fn is_identifier(w: &str) -> bool {
    let mut chars = w.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn is_type_name(w: &str) -> bool {
    !w.is_empty() && w.split('.').all(is_identifier)
}

/// Parses one `.lcm` source. Unqualified struct type names are resolved against the file's
/// package here; whether they exist is checked once all files are loaded.
pub fn parse_source(file: &str, source: &str) -> Result<Vec<StructDef>, TypegenError> {
    let mut lx = Lexer {
        file,
        src: source.as_bytes(),
        pos: 0,
        line: 1,
    };
    let mut package = String::new();
    let mut structs = Vec::new();
    loop {
        match lx.next()? {
            Tok::Eof => return Ok(structs),
            Tok::Word(w) if w == "package" => {
                let name = lx.expect_word("a package name")?;
                if !is_type_name(&name) {
                    return Err(lx.err(format!("`{name}` is not a valid package name")));
                }
                package = name;
                lx.expect_punct(';')?;
            }
            Tok::Word(w) if w == "struct" => {
                structs.push(parse_struct(&mut lx, &package)?);
            }
            Tok::Word(w) if w == "enum" => {
                return Err(
                    lx.err("`enum` is deprecated in LCM and not supported; use int constants")
                );
            }
            other => {
                return Err(lx.err(format!(
                    "expected `package` or `struct`, found {}",
                    describe(&other)
                )))
            }
        }
    }
}

fn parse_struct(lx: &mut Lexer<'_>, package: &str) -> Result<StructDef, TypegenError> {
    let line = lx.line;
    let name = lx.expect_ident("struct name")?;
    lx.expect_punct('{')?;
    let mut def = StructDef {
        package: package.to_string(),
        name,
        members: Vec::new(),
        constants: Vec::new(),
        file: lx.file.to_string(),
        line,
    };
    loop {
        match lx.next()? {
            Tok::Punct('}') => break,
            Tok::Word(w) if w == "const" => parse_const(lx, &mut def)?,
            Tok::Word(type_name) if is_type_name(&type_name) => {
                parse_members(lx, &mut def, type_name)?
            }
            other => {
                return Err(lx.err(format!(
                    "expected a member, `const` or `}}`, found {}",
                    describe(&other)
                )))
            }
        }
    }
    // A trailing semicolon after the closing brace is accepted, as lcm-gen does.
    if lx.peek()? == Tok::Punct(';') {
        lx.next()?;
    }
    Ok(def)
}

fn member_type(type_name: &str, package: &str) -> MemberType {
    match Primitive::from_name(type_name) {
        Some(p) => MemberType::Primitive(p),
        None if type_name.contains('.') || package.is_empty() => {
            MemberType::Struct(type_name.to_string())
        }
        None => MemberType::Struct(format!("{package}.{type_name}")),
    }
}

fn parse_members(
    lx: &mut Lexer<'_>,
    def: &mut StructDef,
    type_name: String,
) -> Result<(), TypegenError> {
    loop {
        let line = lx.line;
        let name = lx.expect_ident("member name")?;
        let mut dims = Vec::new();
        while let Tok::Punct('[') = lx.peek()? {
            lx.next()?;
            let size = lx.expect_word("an array size")?;
            lx.expect_punct(']')?;
            if let Ok(n) = size.parse::<usize>() {
                if n == 0 {
                    return Err(lx.err(format!("array `{name}` has a zero dimension")));
                }
                dims.push(Dim::Fixed {
                    size: n,
                    written: size,
                });
            } else if is_identifier(&size) {
                dims.push(Dim::Variable { member: size });
            } else {
                return Err(lx.err(format!(
                    "array size `{size}` of `{name}` is neither a positive integer nor a member name"
                )));
            }
        }
        def.members.push(Member {
            name,
            type_name: type_name.clone(),
            ty: member_type(&type_name, &def.package),
            dims,
            line,
        });
        if !list_continues(lx, "member")? {
            return Ok(());
        }
    }
}

/// After one declarator of a `a, b;` list: true on `,`, false on the closing `;`.
fn list_continues(lx: &mut Lexer<'_>, what: &str) -> Result<bool, TypegenError> {
    match lx.next()? {
        Tok::Punct(';') => Ok(false),
        Tok::Punct(',') => Ok(true),
        other => Err(lx.err(format!(
            "expected `;` or `,` after a {what}, found {}",
            describe(&other)
        ))),
    }
}

fn parse_const(lx: &mut Lexer<'_>, def: &mut StructDef) -> Result<(), TypegenError> {
    let type_name = lx.expect_word("a constant type")?;
    let ty = match Primitive::from_name(&type_name) {
        Some(p) if p != Primitive::String && p != Primitive::Boolean => p,
        _ => return Err(lx.err(format!("constant type `{type_name}` is not a number type"))),
    };
    loop {
        let line = lx.line;
        let name = lx.expect_ident("constant name")?;
        lx.expect_punct('=')?;
        let value = lx.expect_word("a constant value")?;
        check_constant_value(ty, &value).map_err(|m| lx.err(format!("constant `{name}`: {m}")))?;
        def.constants.push(Constant {
            name,
            ty,
            value,
            line,
        });
        if !list_continues(lx, "constant")? {
            return Ok(());
        }
    }
}

fn check_constant_value(ty: Primitive, value: &str) -> Result<(), String> {
    let (negative, digits) = match value.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, value),
    };
    let ok = match ty {
        Primitive::Float | Primitive::Double => value.parse::<f64>().is_ok(),
        _ => {
            let magnitude = match digits
                .strip_prefix("0x")
                .or_else(|| digits.strip_prefix("0X"))
            {
                Some(hex) => i128::from_str_radix(hex, 16).ok(),
                None => digits.parse::<i128>().ok(),
            };
            let (min, max) = ty.int_range().unwrap_or((0, 0));
            magnitude
                .map(|m| if negative { -m } else { m })
                .is_some_and(|v| (min..=max).contains(&v))
        }
    };
    if ok {
        Ok(())
    } else {
        Err(format!("`{value}` is not a valid {}", ty.lcm_name()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_all_constructs() {
        let src = r#"
            package a.b; // comment
            /* block
               comment */
            struct s {
                const int8_t X = -1, Y = 0x7f;
                const double D = 1.5e3;
                int32_t n, m;
                double fixed[3][2];
                c.t nested[n];
                t local;
                byte grid[n][m];
            };
        "#;
        let defs = parse_source("x.lcm", src).unwrap();
        assert_eq!(defs.len(), 1);
        let s = &defs[0];
        assert_eq!(s.package, "a.b");
        assert_eq!(s.constants.len(), 3);
        assert_eq!(s.members.len(), 6);
        assert_eq!(s.members[1].name, "m");
        assert_eq!(s.members[3].ty, MemberType::Struct("c.t".into()));
        assert_eq!(s.members[4].ty, MemberType::Struct("a.b.t".into()));
        assert_eq!(s.members[5].dims.len(), 2);
    }

    #[test]
    fn errors_name_file_and_line() {
        let err = parse_source("bad.lcm", "struct s {\n int32_t x\n}").unwrap_err();
        let text = err.to_string();
        assert!(text.contains("bad.lcm:3"), "{text}");
        let err = parse_source("c.lcm", "struct s { const int8_t X = 300; }").unwrap_err();
        assert!(err.to_string().contains("300"));
        let err = parse_source("d.lcm", "/* open").unwrap_err();
        assert!(err.to_string().contains("never closed"));
    }
}
