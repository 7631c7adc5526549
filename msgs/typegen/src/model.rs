//! The parsed type definitions, their validation, and LCM's fingerprint.

use std::collections::{HashMap, HashSet};

use crate::TypegenError;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Primitive {
    Int8,
    Int16,
    Int32,
    Int64,
    Byte,
    Float,
    Double,
    String,
    Boolean,
}

impl Primitive {
    pub fn from_name(name: &str) -> Option<Primitive> {
        Some(match name {
            "int8_t" => Primitive::Int8,
            "int16_t" => Primitive::Int16,
            "int32_t" => Primitive::Int32,
            "int64_t" => Primitive::Int64,
            "byte" => Primitive::Byte,
            "float" => Primitive::Float,
            "double" => Primitive::Double,
            "string" => Primitive::String,
            "boolean" => Primitive::Boolean,
            _ => return None,
        })
    }

    pub fn lcm_name(self) -> &'static str {
        match self {
            Primitive::Int8 => "int8_t",
            Primitive::Int16 => "int16_t",
            Primitive::Int32 => "int32_t",
            Primitive::Int64 => "int64_t",
            Primitive::Byte => "byte",
            Primitive::Float => "float",
            Primitive::Double => "double",
            Primitive::String => "string",
            Primitive::Boolean => "boolean",
        }
    }

    /// Fewest bytes one value takes on the wire.
    pub fn min_size(self) -> usize {
        match self {
            Primitive::Int8 | Primitive::Byte | Primitive::Boolean => 1,
            Primitive::Int16 => 2,
            Primitive::Int32 | Primitive::Float => 4,
            Primitive::Int64 | Primitive::Double => 8,
            Primitive::String => 5,
        }
    }

    /// The value range of integer types; None for the others.
    pub fn int_range(self) -> Option<(i128, i128)> {
        Some(match self {
            Primitive::Int8 => (i8::MIN.into(), i8::MAX.into()),
            Primitive::Int16 => (i16::MIN.into(), i16::MAX.into()),
            Primitive::Int32 => (i32::MIN.into(), i32::MAX.into()),
            Primitive::Int64 => (i64::MIN.into(), i64::MAX.into()),
            Primitive::Byte => (0, 255),
            _ => return None,
        })
    }
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MemberType {
    Primitive(Primitive),
    /// A struct, by package-qualified name.
    Struct(String),
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Dim {
    Fixed { size: usize, written: String },
    Variable { member: String },
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Member {
    pub name: String,
    /// The type as written in the source (hashed for primitives).
    pub type_name: String,
    pub ty: MemberType,
    pub dims: Vec<Dim>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Constant {
    pub name: String,
    pub ty: Primitive,
    /// The literal as written.
    pub value: String,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StructDef {
    pub package: String,
    pub name: String,
    pub members: Vec<Member>,
    pub constants: Vec<Constant>,
    pub file: String,
    pub line: usize,
}

impl StructDef {
    pub fn full_name(&self) -> String {
        if self.package.is_empty() {
            self.name.clone()
        } else {
            format!("{}.{}", self.package, self.name)
        }
    }

    /// Members whose value sizes a later array.
    pub fn size_members(&self) -> HashSet<&str> {
        self.members
            .iter()
            .flat_map(|m| m.dims.iter())
            .filter_map(|d| match d {
                Dim::Variable { member } => Some(member.as_str()),
                Dim::Fixed { .. } => None,
            })
            .collect()
    }
}

/// All types of a set of `.lcm` files, validated.
#[derive(Debug, Clone)]
pub struct Schema {
    pub structs: Vec<StructDef>,
    index: HashMap<String, usize>,
}

impl Schema {
    /// Checks names, references and sizes, and builds the index.
    pub fn new(structs: Vec<StructDef>) -> Result<Schema, TypegenError> {
        let mut index = HashMap::new();
        for (i, s) in structs.iter().enumerate() {
            if let Some(&prev) = index.get(&s.full_name()) {
                let p: &StructDef = &structs[prev];
                return Err(s.error(
                    s.line,
                    format!(
                        "type `{}` is also defined at {}:{}",
                        s.full_name(),
                        p.file,
                        p.line
                    ),
                ));
            }
            index.insert(s.full_name(), i);
        }
        let schema = Schema { structs, index };
        for s in &schema.structs {
            schema.validate(s)?;
        }
        for s in &schema.structs {
            schema.check_finite(s, &mut Vec::new())?;
        }
        Ok(schema)
    }

    pub fn get(&self, full_name: &str) -> Option<&StructDef> {
        self.index.get(full_name).map(|&i| &self.structs[i])
    }

    fn validate(&self, s: &StructDef) -> Result<(), TypegenError> {
        let mut seen: HashMap<&str, &Member> = HashMap::new();
        for c in &s.constants {
            if s.members.iter().any(|m| m.name == c.name)
                || s.constants.iter().filter(|o| o.name == c.name).count() > 1
            {
                return Err(s.error(c.line, format!("`{}` is declared twice", c.name)));
            }
        }
        for m in &s.members {
            if seen.contains_key(m.name.as_str()) {
                return Err(s.error(m.line, format!("member `{}` is declared twice", m.name)));
            }
            if let MemberType::Struct(t) = &m.ty {
                if self.get(t).is_none() {
                    return Err(
                        s.error(m.line, format!("unknown type `{t}` of member `{}`", m.name))
                    );
                }
            }
            for d in &m.dims {
                if let Dim::Variable { member } = d {
                    let ok = seen.get(member.as_str()).is_some_and(|size| {
                        size.dims.is_empty()
                            && matches!(size.ty, MemberType::Primitive(p) if p.int_range().is_some())
                    });
                    if !ok {
                        return Err(s.error(
                            m.line,
                            format!(
                                "array `{}` is sized by `{member}`, which is not an earlier integer member",
                                m.name
                            ),
                        ));
                    }
                }
            }
            seen.insert(&m.name, m);
        }
        Ok(())
    }

    /// Rejects a struct that contains itself other than through a variable-size array: it
    /// could never be encoded.
    fn check_finite(&self, s: &StructDef, path: &mut Vec<String>) -> Result<(), TypegenError> {
        let name = s.full_name();
        if path.contains(&name) {
            return Err(s.error(
                s.line,
                format!("type `{name}` contains itself: {}", path.join(" -> ")),
            ));
        }
        path.push(name);
        for m in &s.members {
            let variable = m.dims.iter().any(|d| matches!(d, Dim::Variable { .. }));
            if let (MemberType::Struct(t), false) = (&m.ty, variable) {
                if let Some(inner) = self.get(t) {
                    self.check_finite(inner, path)?;
                }
            }
        }
        path.pop();
        Ok(())
    }

    /// Fewest bytes a body of the type takes (variable arrays empty).
    pub fn min_size(&self, s: &StructDef) -> usize {
        s.members
            .iter()
            .map(|m| {
                let count: usize = m
                    .dims
                    .iter()
                    .map(|d| match d {
                        Dim::Fixed { size, .. } => *size,
                        Dim::Variable { .. } => 0,
                    })
                    .product();
                if count == 0 {
                    return 0;
                }
                count
                    * match &m.ty {
                        MemberType::Primitive(p) => p.min_size(),
                        MemberType::Struct(t) => {
                            self.get(t).map_or(0, |inner| self.min_size(inner))
                        }
                    }
            })
            .sum()
    }

    /// LCM's fingerprint of a type: its base hash plus its struct members' fingerprints,
    /// rotated left by one, with recursion cut at types already on the path.
    pub fn fingerprint(&self, s: &StructDef) -> u64 {
        self.fingerprint_rec(s, &mut Vec::new())
    }

    fn fingerprint_rec(&self, s: &StructDef, parents: &mut Vec<String>) -> u64 {
        let name = s.full_name();
        if parents.contains(&name) {
            return 0;
        }
        parents.push(name);
        let mut hash = base_hash(s);
        for m in &s.members {
            if let MemberType::Struct(t) = &m.ty {
                if let Some(inner) = self.get(t) {
                    hash = hash.wrapping_add(self.fingerprint_rec(inner, parents));
                }
            }
        }
        parents.pop();
        hash.rotate_left(1)
    }
}

impl StructDef {
    fn error(&self, line: usize, message: String) -> TypegenError {
        TypegenError::Invalid {
            file: self.file.clone(),
            line,
            message,
        }
    }
}

fn hash_update(v: i64, c: i8) -> i64 {
    (v.wrapping_shl(8) ^ (v >> 55)).wrapping_add(i64::from(c))
}

fn hash_string(mut v: i64, s: &str) -> i64 {
    // LCM hashes the length as a (signed) char, then every byte as a signed char.
    v = hash_update(v, s.len() as u8 as i8);
    for b in s.bytes() {
        v = hash_update(v, b as i8);
    }
    v
}

/// The hash of a struct's own members, before the members' types are folded in.
pub fn base_hash(s: &StructDef) -> u64 {
    let mut v: i64 = 0x1234_5678;
    for m in &s.members {
        v = hash_string(v, &m.name);
        if matches!(m.ty, MemberType::Primitive(_)) {
            v = hash_string(v, &m.type_name);
        }
        v = hash_update(v, m.dims.len() as i8);
        for d in &m.dims {
            let (mode, written) = match d {
                Dim::Fixed { written, .. } => (0, written.as_str()),
                Dim::Variable { member } => (1, member.as_str()),
            };
            v = hash_update(v, mode);
            v = hash_string(v, written);
        }
    }
    v as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_source;

    fn schema(src: &str) -> Schema {
        Schema::new(parse_source("t.lcm", src).unwrap()).unwrap()
    }

    #[test]
    fn base_hash_matches_lcm_gen() {
        // `lcm-gen -c` (1.3.1) writes 0x0eeeb88948028ff4 as the base hash of this struct.
        let s = schema(
            "package stp; struct pose2d { double x; double y; double theta; }
             struct foo { int32_t n; stp.pose2d p[n][2]; string s; const int8_t A = 1, B=-2;
                          const double D = 1e3; boolean b[3]; }",
        );
        assert_eq!(base_hash(s.get("stp.foo").unwrap()), 0x0eeeb88948028ff4);
    }

    #[test]
    fn validation_errors() {
        let bad = |src: &str| {
            Schema::new(parse_source("t.lcm", src).unwrap())
                .unwrap_err()
                .to_string()
        };
        assert!(bad("struct a { b x; }").contains("unknown type"));
        assert!(bad("struct a { double v[n]; int32_t n; }").contains("not an earlier integer"));
        assert!(bad("struct a { double n; double v[n]; }").contains("not an earlier integer"));
        assert!(bad("struct a { int8_t x; int8_t x; }").contains("twice"));
        assert!(bad("struct a { a inner; }").contains("contains itself"));
        // A recursive type through a variable array is legal.
        schema("struct tree { int32_t n; tree children[n]; }");
    }

    #[test]
    fn min_size_counts_fixed_parts_only() {
        let s = schema("struct a { int32_t n; double v[n]; double f[2][3]; string s; }");
        assert_eq!(s.min_size(s.get("a").unwrap()), 4 + 48 + 5);
    }
}
