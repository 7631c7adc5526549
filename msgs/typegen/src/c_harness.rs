//! Generates a C test program over the code that `lcm-gen -c` writes for the same schema. It
//! prints each type's fingerprint, decodes bytes and dumps every field, and fills a message with
//! pseudo-random contents, encodes it and dumps it. The dump format is that of
//! `lcm_rs::Value::canonical_dump`, so Rust and C can be compared line for line.

use std::fmt::Write;

use crate::model::{Dim, MemberType, Primitive, Schema, StructDef};

fn c_name(full_name: &str) -> String {
    full_name.replace('.', "_")
}

fn c_leaf_type(ty: &MemberType) -> String {
    match ty {
        MemberType::Primitive(p) => match p {
            Primitive::Int8 => "int8_t",
            Primitive::Int16 => "int16_t",
            Primitive::Int32 => "int32_t",
            Primitive::Int64 => "int64_t",
            Primitive::Byte => "uint8_t",
            Primitive::Float => "float",
            Primitive::Double => "double",
            Primitive::String => "char*",
            Primitive::Boolean => "int8_t",
        }
        .to_string(),
        MemberType::Struct(t) => c_name(t),
    }
}

/// C expression for the element count of a dimension, given the struct pointer `p`.
fn c_dim_len(dim: &Dim) -> String {
    match dim {
        Dim::Fixed { size, .. } => size.to_string(),
        Dim::Variable { member } => format!("p->{member}"),
    }
}

fn dump_member(o: &mut String, expr: &str, ty: &MemberType, dims: &[Dim], depth: usize) {
    match dims.split_first() {
        None => {
            let path = "path";
            let line = match ty {
                MemberType::Primitive(Primitive::Float) => format!(
                    "{{ uint32_t bits; memcpy(&bits, &{expr}, 4); printf(\"%s=f:%08x\\n\", {path}, bits); }}"
                ),
                MemberType::Primitive(Primitive::Double) => format!(
                    "{{ uint64_t bits; memcpy(&bits, &{expr}, 8); printf(\"%s=d:%016llx\\n\", {path}, (unsigned long long)bits); }}"
                ),
                MemberType::Primitive(Primitive::Boolean) => {
                    format!("printf(\"%s=b:%d\\n\", {path}, (int){expr});")
                }
                MemberType::Primitive(Primitive::String) => {
                    format!("dump_string({path}, {expr});")
                }
                MemberType::Primitive(Primitive::Byte) => {
                    format!("printf(\"%s=i:%u\\n\", {path}, (unsigned){expr});")
                }
                MemberType::Primitive(_) => {
                    format!("printf(\"%s=i:%lld\\n\", {path}, (long long){expr});")
                }
                MemberType::Struct(t) => format!("dump_{}({path}, &{expr});", c_name(t)),
            };
            let _ = writeln!(o, "{}{line}", "    ".repeat(depth + 1));
        }
        Some((dim, rest)) => {
            let i = format!("i{depth}");
            let indent = "    ".repeat(depth + 1);
            let _ = writeln!(
                o,
                "{indent}for (int {i} = 0; {i} < {}; {i}++) {{",
                c_dim_len(dim)
            );
            let _ = writeln!(o, "{indent}    char path[512]; snprintf(path, sizeof path, \"%s[%d]\", path{depth}, {i});");
            let _ = writeln!(
                o,
                "{indent}    const char* path{} = path; (void)path{};",
                depth + 1,
                depth + 1
            );
            dump_member(o, &format!("{expr}[{i}]"), ty, rest, depth + 1);
            let _ = writeln!(o, "{indent}}}");
        }
    }
}

fn fill_member(
    o: &mut String,
    expr: &str,
    ty: &MemberType,
    dims: &[Dim],
    pointer_dims: bool,
    depth: usize,
) {
    let indent = "    ".repeat(depth + 1);
    match dims.split_first() {
        None => {
            let value = match ty {
                MemberType::Primitive(Primitive::Float) => format!(
                    "{{ uint32_t bits = (uint32_t)next_u64(); memcpy(&{expr}, &bits, 4); }}"
                ),
                MemberType::Primitive(Primitive::Double) => {
                    format!("{{ uint64_t bits = next_u64(); memcpy(&{expr}, &bits, 8); }}")
                }
                MemberType::Primitive(Primitive::Boolean) => {
                    format!("{expr} = (int8_t)(next_u64() & 1);")
                }
                MemberType::Primitive(Primitive::String) => format!("{expr} = random_string();"),
                MemberType::Struct(t) => format!("fill_{}(&{expr});", c_name(t)),
                MemberType::Primitive(_) => format!("{expr} = ({})next_u64();", c_leaf_type(ty)),
            };
            let _ = writeln!(o, "{indent}{value}");
        }
        Some((dim, rest)) => {
            let i = format!("i{depth}");
            let len = c_dim_len(dim);
            if pointer_dims {
                // lcm-gen makes every level a pointer once any dimension is variable.
                let stars = "*".repeat(rest.len());
                let _ = writeln!(
                    o,
                    "{indent}{expr} = ({leaf}{stars}*)calloc({len} > 0 ? {len} : 1, sizeof({leaf}{stars}));",
                    leaf = c_leaf_type(ty)
                );
            }
            let _ = writeln!(o, "{indent}for (int {i} = 0; {i} < {len}; {i}++) {{");
            fill_member(
                o,
                &format!("{expr}[{i}]"),
                ty,
                rest,
                pointer_dims,
                depth + 1,
            );
            let _ = writeln!(o, "{indent}}}");
        }
    }
}

fn generate_struct(o: &mut String, s: &StructDef) {
    let name = c_name(&s.full_name());
    let sizes = s.size_members();
    let _ = writeln!(
        o,
        "static void dump_{name}(const char* prefix, const {name}* p) {{"
    );
    for m in &s.members {
        let _ = writeln!(o, "    {{");
        let _ = writeln!(
            o,
            "    char path0[512]; if (prefix[0]) snprintf(path0, sizeof path0, \"%s.{n}\", prefix); else snprintf(path0, sizeof path0, \"{n}\");",
            n = m.name
        );
        let _ = writeln!(o, "    const char* path = path0; (void)path;");
        dump_member(o, &format!("p->{}", m.name), &m.ty, &m.dims, 0);
        let _ = writeln!(o, "    }}");
    }
    let _ = writeln!(o, "}}\n");

    let _ = writeln!(o, "static void fill_{name}({name}* p) {{");
    for m in &s.members {
        if sizes.contains(m.name.as_str()) {
            let _ = writeln!(
                o,
                "    p->{} = ({})(next_u64() % (max_len + 1));",
                m.name,
                c_leaf_type(&m.ty)
            );
        } else {
            let pointer_dims = m.dims.iter().any(|d| matches!(d, Dim::Variable { .. }));
            fill_member(
                o,
                &format!("p->{}", m.name),
                &m.ty,
                &m.dims,
                pointer_dims,
                0,
            );
        }
    }
    let _ = writeln!(o, "}}\n");
}

const PRELUDE: &str = r#"#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>

static uint64_t rng_state;
static uint64_t max_len = 3;

static uint64_t next_u64(void) {
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static char* random_string(void) {
    static const char* pieces[] = {"a", "Z", "0", " ", "_", "\xc3\xa9", "\xce\xb8", "\xe2\x86\x92", "\xf0\x9f\xa4\x96"};
    int n = (int)(next_u64() % (max_len + 1));
    char* s = (char*)calloc((size_t)n * 4 + 1, 1);
    for (int i = 0; i < n; i++) strcat(s, pieces[next_u64() % 9]);
    return s;
}

static void dump_string(const char* path, const char* s) {
    printf("%s=s:", path);
    for (const unsigned char* c = (const unsigned char*)s; *c; c++) printf("%02x", *c);
    printf("\n");
}

static unsigned char* read_file(const char* file, int* len) {
    FILE* f = fopen(file, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char* buf = (unsigned char*)malloc(n > 0 ? (size_t)n : 1);
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) { fclose(f); free(buf); return NULL; }
    fclose(f);
    *len = (int)n;
    return buf;
}

static int write_file(const char* file, const void* data, int len) {
    FILE* f = fopen(file, "wb");
    if (!f) return -1;
    int ok = fwrite(data, 1, (size_t)len, f) == (size_t)len;
    fclose(f);
    return ok ? 0 : -1;
}

"#;

/// The C program. Usage, once built with the lcm-gen output and `-llcm`:
/// `harness hashes` prints `name fingerprint` lines; `harness decode TYPE FILE` decodes and
/// dumps; `harness encode TYPE SEED MAXLEN FILE` fills, encodes to FILE and dumps.
pub fn generate_c_harness(schema: &Schema) -> String {
    let mut o = String::new();
    o.push_str("// Generated by lcm-typegen: a test harness over lcm-gen's C output.\n");
    let mut all: Vec<&StructDef> = schema.structs.iter().collect();
    all.sort_by_key(|s| s.full_name());
    for s in &all {
        let _ = writeln!(o, "#include \"{}.h\"", c_name(&s.full_name()));
    }
    o.push_str(PRELUDE);
    for s in &all {
        let _ = writeln!(
            o,
            "static void dump_{0}(const char* prefix, const {0}* p);",
            c_name(&s.full_name())
        );
        let _ = writeln!(o, "static void fill_{0}({0}* p);", c_name(&s.full_name()));
    }
    for s in &all {
        generate_struct(&mut o, s);
    }
    o.push_str("int main(int argc, char** argv) {\n");
    o.push_str("    if (argc >= 2 && strcmp(argv[1], \"hashes\") == 0) {\n");
    for s in &all {
        let _ = writeln!(
            o,
            "        printf(\"{} %016llx\\n\", (unsigned long long)__{}_get_hash());",
            s.full_name(),
            c_name(&s.full_name())
        );
    }
    o.push_str("        return 0;\n    }\n");
    o.push_str("    if (argc == 4 && strcmp(argv[1], \"decode\") == 0) {\n");
    o.push_str("        int len = 0; unsigned char* buf = read_file(argv[3], &len);\n");
    o.push_str(
        "        if (!buf) { fprintf(stderr, \"cannot read %s\\n\", argv[3]); return 3; }\n",
    );
    for s in &all {
        let n = c_name(&s.full_name());
        let _ = writeln!(
            o,
            "        if (strcmp(argv[2], \"{full}\") == 0) {{ {n} msg; memset(&msg, 0, sizeof msg); \
             if ({n}_decode(buf, 0, len, &msg) < 0) {{ fprintf(stderr, \"decode failed\\n\"); return 2; }} \
             dump_{n}(\"\", &msg); {n}_decode_cleanup(&msg); return 0; }}",
            full = s.full_name()
        );
    }
    o.push_str("        fprintf(stderr, \"unknown type %s\\n\", argv[2]); return 4;\n    }\n");
    o.push_str("    if (argc == 6 && strcmp(argv[1], \"encode\") == 0) {\n");
    o.push_str(
        "        rng_state = strtoull(argv[3], NULL, 10); max_len = strtoull(argv[4], NULL, 10);\n",
    );
    for s in &all {
        let n = c_name(&s.full_name());
        let _ = writeln!(
            o,
            "        if (strcmp(argv[2], \"{full}\") == 0) {{ {n} msg; memset(&msg, 0, sizeof msg); fill_{n}(&msg); \
             int size = {n}_encoded_size(&msg); void* buf = malloc(size); \
             if ({n}_encode(buf, 0, size, &msg) != size) {{ fprintf(stderr, \"encode failed\\n\"); return 2; }} \
             if (write_file(argv[5], buf, size) != 0) return 3; dump_{n}(\"\", &msg); return 0; }}",
            full = s.full_name()
        );
    }
    o.push_str("        fprintf(stderr, \"unknown type %s\\n\", argv[2]); return 4;\n    }\n");
    o.push_str("    fprintf(stderr, \"usage: harness hashes | decode TYPE FILE | encode TYPE SEED MAXLEN FILE\\n\");\n    return 1;\n}\n");
    o
}
