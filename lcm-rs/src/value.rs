//! A dynamic view of a decoded message, for tools that print any type (`stp spy`, `stp log show`)
//! and for tests that compare messages field by field across languages.

use std::fmt::Write;

/// One value of an LCM message, shaped like its type definition.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    I8(i8),
    I16(i16),
    I32(i32),
    I64(i64),
    Byte(u8),
    F32(f32),
    F64(f64),
    Bool(bool),
    Str(String),
    Array(Vec<Value>),
    Struct {
        type_name: &'static str,
        fields: Vec<(&'static str, Value)>,
    },
}

impl Value {
    /// JSON with the natural shapes: numbers, booleans, strings, arrays, objects. Non-finite
    /// floats become the strings "NaN", "inf" and "-inf", since JSON has no such numbers.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::Value as J;
        let float = |v: f64| {
            serde_json::Number::from_f64(v)
                .map(J::Number)
                .unwrap_or_else(|| J::String(format!("{v}")))
        };
        match self {
            Value::I8(v) => J::from(*v),
            Value::I16(v) => J::from(*v),
            Value::I32(v) => J::from(*v),
            Value::I64(v) => J::from(*v),
            Value::Byte(v) => J::from(*v),
            Value::F32(v) => float(f64::from(*v)),
            Value::F64(v) => float(*v),
            Value::Bool(v) => J::Bool(*v),
            Value::Str(v) => J::String(v.clone()),
            Value::Array(items) => J::Array(items.iter().map(Value::to_json).collect()),
            Value::Struct { fields, .. } => J::Object(
                fields
                    .iter()
                    .map(|(name, v)| ((*name).to_string(), v.to_json()))
                    .collect(),
            ),
        }
    }

    /// A compact one-line rendering: `{frame_number: 3, robots: [{id: 1, ...}]}`. Long arrays are
    /// cut after `max_items` elements with a count of the rest.
    pub fn to_line(&self, max_items: usize) -> String {
        let mut out = String::new();
        self.write_line(&mut out, max_items);
        out
    }

    fn write_line(&self, out: &mut String, max_items: usize) {
        match self {
            Value::I8(v) => write!(out, "{v}"),
            Value::I16(v) => write!(out, "{v}"),
            Value::I32(v) => write!(out, "{v}"),
            Value::I64(v) => write!(out, "{v}"),
            Value::Byte(v) => write!(out, "{v}"),
            // Debug switches to exponent notation for very large and small magnitudes.
            Value::F32(v) => write!(out, "{v:?}"),
            Value::F64(v) => write!(out, "{v:?}"),
            Value::Bool(v) => write!(out, "{v}"),
            Value::Str(v) => write!(out, "{v:?}"),
            Value::Array(items) => {
                out.push('[');
                for (i, item) in items.iter().take(max_items).enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    item.write_line(out, max_items);
                }
                if items.len() > max_items {
                    let _ = write!(out, ", ... {} more", items.len() - max_items);
                }
                out.push(']');
                Ok(())
            }
            Value::Struct { fields, .. } => {
                out.push('{');
                for (i, (name, v)) in fields.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    out.push_str(name);
                    out.push_str(": ");
                    v.write_line(out, max_items);
                }
                out.push('}');
                Ok(())
            }
        }
        .unwrap_or(());
    }

    /// One `path=value` line per leaf, with floats as their exact bit patterns and strings as hex,
    /// so that two implementations can be compared byte for byte. The C test harness prints the
    /// same format.
    pub fn canonical_dump(&self) -> String {
        let mut out = String::new();
        self.dump_into("", &mut out);
        out
    }

    fn dump_into(&self, path: &str, out: &mut String) {
        let r = match self {
            Value::I8(v) => writeln!(out, "{path}=i:{v}"),
            Value::I16(v) => writeln!(out, "{path}=i:{v}"),
            Value::I32(v) => writeln!(out, "{path}=i:{v}"),
            Value::I64(v) => writeln!(out, "{path}=i:{v}"),
            Value::Byte(v) => writeln!(out, "{path}=i:{v}"),
            Value::Bool(v) => writeln!(out, "{path}=b:{}", u8::from(*v)),
            Value::F32(v) => writeln!(out, "{path}=f:{:08x}", v.to_bits()),
            Value::F64(v) => writeln!(out, "{path}=d:{:016x}", v.to_bits()),
            Value::Str(v) => {
                let _ = write!(out, "{path}=s:");
                for b in v.as_bytes() {
                    let _ = write!(out, "{b:02x}");
                }
                writeln!(out)
            }
            Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    item.dump_into(&format!("{path}[{i}]"), out);
                }
                Ok(())
            }
            Value::Struct { fields, .. } => {
                for (name, v) in fields {
                    let child = if path.is_empty() {
                        (*name).to_string()
                    } else {
                        format!("{path}.{name}")
                    };
                    v.dump_into(&child, out);
                }
                Ok(())
            }
        };
        r.unwrap_or(());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Value {
        Value::Struct {
            type_name: "t",
            fields: vec![
                ("n", Value::I32(2)),
                (
                    "xs",
                    Value::Array(vec![Value::F64(1.5), Value::F64(f64::NAN)]),
                ),
                ("s", Value::Str("ab".into())),
            ],
        }
    }

    #[test]
    fn dump_is_exact() {
        let dump = sample().canonical_dump();
        assert!(dump.contains("n=i:2\n"));
        assert!(dump.contains("xs[0]=d:3ff8000000000000\n"));
        assert!(dump.contains("s=s:6162\n"));
    }

    #[test]
    fn json_and_line() {
        let j = sample().to_json();
        assert_eq!(j["n"], 2);
        assert_eq!(j["xs"][1], "NaN");
        assert_eq!(
            sample().to_line(1),
            "{n: 2, xs: [1.5, ... 1 more], s: \"ab\"}"
        );
    }
}
