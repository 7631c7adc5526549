//! Generates Rust structs implementing `lcm_rs::Message` from a [`Schema`].
//!
//! Mapping: each package becomes a module; `vision_frame` becomes `VisionFrame`; fixed
//! dimensions become arrays (`[T; N]`), variable ones `Vec<T>`; size members stay ordinary
//! fields, and encoding checks that they agree with the arrays they size.

use std::fmt::Write;

use crate::model::{Dim, MemberType, Primitive, Schema, StructDef};

const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try",
];

/// `vision_frame` -> `VisionFrame`.
pub fn rust_type_name(lcm_name: &str) -> String {
    lcm_name
        .split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            match c.next() {
                Some(first) => first.to_ascii_uppercase().to_string() + c.as_str(),
                None => String::new(),
            }
        })
        .collect()
}

fn field_ident(name: &str) -> String {
    if KEYWORDS.contains(&name) {
        format!("r#{name}")
    } else {
        name.to_string()
    }
}

fn module_path(package: &str) -> String {
    package
        .split('.')
        .map(field_ident)
        .collect::<Vec<_>>()
        .join("::")
}

/// `Name { a: m_a, b: m_b }`: the struct built from the locals that random_sample and
/// decode_body fill member by member.
fn struct_from_locals(s: &StructDef) -> String {
    let fields: String = s
        .members
        .iter()
        .map(|m| format!(" {}: m_{},", field_ident(&m.name), m.name))
        .collect();
    format!("{} {{{fields} }}", rust_type_name(&s.name))
}

struct Gen<'a> {
    schema: &'a Schema,
    out: String,
}

impl Gen<'_> {
    fn rust_path(&self, full_name: &str) -> String {
        let s = self.schema.get(full_name).expect("validated schema");
        if s.package.is_empty() {
            format!("crate::{}", rust_type_name(&s.name))
        } else {
            format!(
                "crate::{}::{}",
                module_path(&s.package),
                rust_type_name(&s.name)
            )
        }
    }

    fn leaf_type(&self, ty: &MemberType) -> String {
        match ty {
            MemberType::Primitive(p) => match p {
                Primitive::Int8 => "i8",
                Primitive::Int16 => "i16",
                Primitive::Int32 => "i32",
                Primitive::Int64 => "i64",
                Primitive::Byte => "u8",
                Primitive::Float => "f32",
                Primitive::Double => "f64",
                Primitive::String => "String",
                Primitive::Boolean => "bool",
            }
            .to_string(),
            MemberType::Struct(t) => self.rust_path(t),
        }
    }

    fn field_type(&self, ty: &MemberType, dims: &[Dim]) -> String {
        match dims.split_first() {
            None => self.leaf_type(ty),
            Some((Dim::Fixed { size, .. }, rest)) => {
                format!("[{}; {size}]", self.field_type(ty, rest))
            }
            Some((Dim::Variable { .. }, rest)) => format!("Vec<{}>", self.field_type(ty, rest)),
        }
    }

    /// An expression for the fewest bytes one element of `ty` with dimensions `dims` takes on
    /// the wire. Variable dimensions inside an element are sized by members decoded earlier,
    /// so their current values count: a row of `x[n][m]` takes at least `m` times the leaf.
    fn min_elem_size_expr(&self, ty: &MemberType, dims: &[Dim]) -> String {
        let fixed: usize = dims
            .iter()
            .map(|d| match d {
                Dim::Fixed { size, .. } => *size,
                Dim::Variable { .. } => 1,
            })
            .product();
        let leaf = match ty {
            MemberType::Primitive(p) => p.min_size(),
            MemberType::Struct(t) => self.schema.min_size(self.schema.get(t).expect("validated")),
        };
        let base = fixed * leaf;
        let variable: Vec<String> = dims
            .iter()
            .filter_map(|d| match d {
                Dim::Variable { member } => Some(format!("i64::from(m_{member})")),
                Dim::Fixed { .. } => None,
            })
            .collect();
        if variable.is_empty() || base == 0 {
            base.to_string()
        } else {
            format!(
                "::lcm_rs::codec::min_encoded_size({base}, &[{}])",
                variable.join(", ")
            )
        }
    }

    fn default_expr(&self, ty: &MemberType, dims: &[Dim]) -> String {
        match dims.split_first() {
            None => match ty {
                MemberType::Primitive(Primitive::String) => "String::new()".into(),
                MemberType::Primitive(Primitive::Boolean) => "false".into(),
                MemberType::Primitive(Primitive::Float | Primitive::Double) => "0.0".into(),
                MemberType::Primitive(_) => "0".into(),
                MemberType::Struct(t) => format!("<{} as Default>::default()", self.rust_path(t)),
            },
            Some((Dim::Fixed { .. }, rest)) => {
                format!("::std::array::from_fn(|_| {})", self.default_expr(ty, rest))
            }
            Some((Dim::Variable { .. }, _)) => "Vec::new()".into(),
        }
    }

    fn encode_stmts(
        &self,
        field: &str,
        expr: &str,
        ty: &MemberType,
        dims: &[Dim],
        depth: usize,
    ) -> String {
        match dims.split_first() {
            None => match ty {
                MemberType::Primitive(Primitive::String) => {
                    format!("w.put_string(&{expr}, {field:?})?;")
                }
                MemberType::Primitive(p) => {
                    let put = match p {
                        Primitive::Int8 => "put_i8",
                        Primitive::Int16 => "put_i16",
                        Primitive::Int32 => "put_i32",
                        Primitive::Int64 => "put_i64",
                        Primitive::Byte => "put_u8",
                        Primitive::Float => "put_f32",
                        Primitive::Double => "put_f64",
                        Primitive::Boolean => "put_bool",
                        Primitive::String => unreachable!("handled above"),
                    };
                    format!("w.{put}({expr});")
                }
                MemberType::Struct(_) => format!("::lcm_rs::Message::encode_body(&{expr}, w)?;"),
            },
            Some((dim, rest)) => {
                let check = match dim {
                    Dim::Variable { member } => format!(
                        "::lcm_rs::Encoder::check_len({field:?}, {member:?}, i64::from(self.{}), {expr}.len())?; ",
                        field_ident(member)
                    ),
                    Dim::Fixed { .. } => String::new(),
                };
                let v = format!("v{depth}");
                format!(
                    "{check}for {v} in {expr}.iter() {{ {} }}",
                    self.encode_stmts(field, &format!("(*{v})"), ty, rest, depth + 1)
                )
            }
        }
    }

    fn decode_expr(&self, ty: &MemberType, dims: &[Dim]) -> String {
        match dims.split_first() {
            None => match ty {
                MemberType::Primitive(p) => {
                    let get = match p {
                        Primitive::Int8 => "get_i8",
                        Primitive::Int16 => "get_i16",
                        Primitive::Int32 => "get_i32",
                        Primitive::Int64 => "get_i64",
                        Primitive::Byte => "get_u8",
                        Primitive::Float => "get_f32",
                        Primitive::Double => "get_f64",
                        Primitive::Boolean => "get_bool",
                        Primitive::String => "get_string",
                    };
                    format!("r.{get}()?")
                }
                MemberType::Struct(t) => {
                    format!("<{} as ::lcm_rs::Message>::decode_body(r)?", self.rust_path(t))
                }
            },
            Some((Dim::Fixed { size, .. }, rest)) => format!(
                "::lcm_rs::codec::collect_array::<_, {size}>(|_| -> Result<_, ::lcm_rs::DecodeError> {{ Ok({}) }})?",
                self.decode_expr(ty, rest)
            ),
            Some((Dim::Variable { member }, rest)) => format!(
                "{{ let n = r.array_len_of::<{elem}>(i64::from(m_{member}), {min})?; \
                 let mut items = Vec::with_capacity(n); \
                 for i in 0..n {{ items.push((|| -> Result<_, ::lcm_rs::DecodeError> {{ Ok({inner}) }})().map_err(|e| e.at_index(i))?); }} \
                 items }}",
                elem = self.field_type(ty, rest),
                min = self.min_elem_size_expr(ty, rest),
                inner = self.decode_expr(ty, rest)
            ),
        }
    }

    fn value_expr(&self, expr: &str, ty: &MemberType, dims: &[Dim], depth: usize) -> String {
        match dims.split_first() {
            None => match ty {
                MemberType::Primitive(p) => match p {
                    Primitive::Int8 => format!("::lcm_rs::Value::I8({expr})"),
                    Primitive::Int16 => format!("::lcm_rs::Value::I16({expr})"),
                    Primitive::Int32 => format!("::lcm_rs::Value::I32({expr})"),
                    Primitive::Int64 => format!("::lcm_rs::Value::I64({expr})"),
                    Primitive::Byte => format!("::lcm_rs::Value::Byte({expr})"),
                    Primitive::Float => format!("::lcm_rs::Value::F32({expr})"),
                    Primitive::Double => format!("::lcm_rs::Value::F64({expr})"),
                    Primitive::Boolean => format!("::lcm_rs::Value::Bool({expr})"),
                    Primitive::String => format!("::lcm_rs::Value::Str({expr}.clone())"),
                },
                MemberType::Struct(_) => format!("::lcm_rs::Message::to_value(&{expr})"),
            },
            Some((_, rest)) => {
                let v = format!("v{depth}");
                format!(
                    "::lcm_rs::Value::Array({expr}.iter().map(|{v}| {}).collect())",
                    self.value_expr(&format!("(*{v})"), ty, rest, depth + 1)
                )
            }
        }
    }

    fn sample_expr(&self, ty: &MemberType, dims: &[Dim]) -> String {
        match dims.split_first() {
            None => match ty {
                MemberType::Primitive(p) => match p {
                    Primitive::Int8 => "g.i8()",
                    Primitive::Int16 => "g.i16()",
                    Primitive::Int32 => "g.i32()",
                    Primitive::Int64 => "g.i64()",
                    Primitive::Byte => "g.u8()",
                    Primitive::Float => "g.f32()",
                    Primitive::Double => "g.f64()",
                    Primitive::Boolean => "g.bool()",
                    Primitive::String => "g.string()",
                }
                .to_string(),
                MemberType::Struct(t) => format!(
                    "<{} as ::lcm_rs::sample::RandomSample>::random_sample(g)",
                    self.rust_path(t)
                ),
            },
            Some((Dim::Fixed { .. }, rest)) => {
                format!("::std::array::from_fn(|_| {})", self.sample_expr(ty, rest))
            }
            Some((Dim::Variable { member }, rest)) => format!(
                "(0..m_{member} as usize).map(|_| {}).collect()",
                self.sample_expr(ty, rest)
            ),
        }
    }

    fn constant_literal(p: Primitive, value: &str) -> String {
        match p {
            Primitive::Float | Primitive::Double
                if !value.contains(['.', 'e', 'E']) && !value.contains("inf") =>
            {
                format!("{value}.0")
            }
            _ => value.to_string(),
        }
    }

    fn generate_struct(&mut self, s: &StructDef) {
        let name = rust_type_name(&s.name);
        let full = s.full_name();
        let fingerprint = self.schema.fingerprint(s);
        let min_size = self.schema.min_size(s);
        let sizes = s.size_members();
        let o = &mut String::new();

        let _ = writeln!(o, "/// LCM type `{full}`, from `{}`.", s.file);
        let _ = writeln!(o, "#[derive(Debug, Clone, PartialEq)]");
        let _ = writeln!(o, "pub struct {name} {{");
        for m in &s.members {
            let _ = writeln!(
                o,
                "    pub {}: {},",
                field_ident(&m.name),
                self.field_type(&m.ty, &m.dims)
            );
        }
        let _ = writeln!(o, "}}\n");

        let _ = writeln!(
            o,
            "impl Default for {name} {{\n    fn default() -> Self {{\n        {name} {{"
        );
        for m in &s.members {
            let _ = writeln!(
                o,
                "            {}: {},",
                field_ident(&m.name),
                self.default_expr(&m.ty, &m.dims)
            );
        }
        let _ = writeln!(o, "        }}\n    }}\n}}\n");

        let _ = writeln!(o, "impl {name} {{");
        for c in &s.constants {
            let ty = self.leaf_type(&MemberType::Primitive(c.ty));
            let _ = writeln!(
                o,
                "    pub const {}: {ty} = {};",
                c.name,
                Self::constant_literal(c.ty, &c.value)
            );
        }
        let _ = writeln!(o, "}}\n");
        let _ = writeln!(
            o,
            "impl ::lcm_rs::sample::RandomSample for {name} {{\n    fn random_sample(g: &mut ::lcm_rs::sample::SampleGen) -> Self {{"
        );
        for m in &s.members {
            let expr = if sizes.contains(m.name.as_str()) {
                let ty = self.leaf_type(&m.ty);
                format!("g.array_len() as {ty}")
            } else {
                self.sample_expr(&m.ty, &m.dims)
            };
            let _ = writeln!(
                o,
                "        let m_{}: {} = {expr};",
                m.name,
                self.field_type(&m.ty, &m.dims)
            );
        }
        let _ = writeln!(o, "        {}\n    }}\n}}\n", struct_from_locals(s));

        let _ = writeln!(o, "impl ::lcm_rs::Message for {name} {{");
        let _ = writeln!(o, "    const TYPE_NAME: &'static str = {full:?};");
        let _ = writeln!(o, "    const FINGERPRINT: u64 = {fingerprint:#018x};");
        let _ = writeln!(o, "    const MIN_ENCODED_SIZE: usize = {min_size};\n");
        let _ = writeln!(
            o,
            "    #[allow(unused_variables)]\n    fn encode_body(&self, w: &mut ::lcm_rs::Encoder) -> Result<(), ::lcm_rs::EncodeError> {{"
        );
        for m in &s.members {
            let expr = format!("self.{}", field_ident(&m.name));
            let _ = writeln!(
                o,
                "        {}",
                self.encode_stmts(&m.name, &expr, &m.ty, &m.dims, 0)
            );
        }
        let _ = writeln!(o, "        Ok(())\n    }}\n");
        let _ = writeln!(
            o,
            "    #[allow(unused_variables)]\n    fn decode_body(r: &mut ::lcm_rs::Decoder<'_>) -> Result<Self, ::lcm_rs::DecodeError> {{"
        );
        for m in &s.members {
            let _ = writeln!(
                o,
                "        let m_{n}: {t} = (|| -> Result<_, ::lcm_rs::DecodeError> {{ Ok({e}) }})().map_err(|e| e.within({n:?}))?;",
                n = m.name,
                t = self.field_type(&m.ty, &m.dims),
                e = self.decode_expr(&m.ty, &m.dims)
            );
        }
        let _ = writeln!(o, "        Ok({})\n    }}\n", struct_from_locals(s));
        let _ = writeln!(o, "    fn to_value(&self) -> ::lcm_rs::Value {{");
        let _ = writeln!(
            o,
            "        ::lcm_rs::Value::Struct {{ type_name: {full:?}, fields: vec!["
        );
        for m in &s.members {
            let expr = format!("self.{}", field_ident(&m.name));
            let _ = writeln!(
                o,
                "            ({:?}, {}),",
                m.name,
                self.value_expr(&expr, &m.ty, &m.dims, 0)
            );
        }
        let _ = writeln!(o, "        ] }}\n    }}\n}}\n");
        self.out.push_str(o);
    }
}

/// Generates the Rust source for every type of the schema: one module per package and a
/// `ALL_TYPES` table (name, fingerprint, dynamic decoder) for tools that meet unknown bytes.
pub fn generate_rust(schema: &Schema) -> String {
    let mut gen = Gen {
        schema,
        out: String::new(),
    };
    gen.out
        .push_str("// Generated by lcm-typegen from the .lcm files. Do not edit.\n\n");
    let mut packages: Vec<&str> = schema.structs.iter().map(|s| s.package.as_str()).collect();
    packages.sort();
    packages.dedup();
    for package in &packages {
        let depth = if package.is_empty() {
            0
        } else {
            package.split('.').count()
        };
        for part in package.split('.').filter(|p| !p.is_empty()) {
            let _ = writeln!(gen.out, "pub mod {} {{", field_ident(part));
        }
        let mut structs: Vec<&StructDef> = schema
            .structs
            .iter()
            .filter(|s| s.package == *package)
            .collect();
        structs.sort_by(|a, b| a.name.cmp(&b.name));
        for s in structs {
            gen.generate_struct(s);
        }
        for _ in 0..depth {
            gen.out.push_str("}\n");
        }
    }
    gen.out.push_str("\n/// Every generated type, for lookup by fingerprint or name.\npub static ALL_TYPES: &[::lcm_rs::TypeInfo] = &[\n");
    let mut all: Vec<&StructDef> = schema.structs.iter().collect();
    all.sort_by_key(|s| s.full_name());
    for s in all {
        let _ = writeln!(
            gen.out,
            "    ::lcm_rs::TypeInfo::of::<{}>(),",
            gen.rust_path(&s.full_name())
        );
    }
    gen.out.push_str("];\n");
    gen.out
}
