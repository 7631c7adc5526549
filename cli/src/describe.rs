//! How a message on the wire is shown: one readable line, or one JSON object per line.

use lcm_rs::DecodeLimits;

/// The longest array shown in full on a readable line.
const LINE_ITEMS: usize = 6;

/// Describes one message: type found by fingerprint, then decoded.
pub fn describe(channel: &str, timestamp_us: i64, data: &[u8], json: bool) -> String {
    let found = msgs::type_of(data);
    let decoded = found.map(|info| (info, (info.decode_value)(data, DecodeLimits::default())));
    if json {
        let mut obj = serde_json::json!({
            "channel": channel,
            "timestamp_us": timestamp_us,
            "bytes": data.len(),
        });
        match decoded {
            Some((info, Ok(value))) => {
                obj["type"] = info.name.into();
                obj["message"] = value.to_json();
            }
            Some((info, Err(e))) => {
                obj["type"] = info.name.into();
                obj["error"] = e.to_string().into();
            }
            None => {
                obj["type"] = serde_json::Value::Null;
                obj["fingerprint"] = fingerprint_text(data).into();
            }
        }
        obj.to_string()
    } else {
        let head = format!("{channel} {:>7}B", data.len());
        match decoded {
            Some((info, Ok(value))) => {
                format!("{head} {} {}", info.name, value.to_line(LINE_ITEMS))
            }
            Some((info, Err(e))) => format!("{head} {} DECODE ERROR: {e}", info.name),
            None => format!(
                "{head} unknown type (fingerprint {})",
                fingerprint_text(data)
            ),
        }
    }
}

fn fingerprint_text(data: &[u8]) -> String {
    match lcm_rs::fingerprint_of(data) {
        Some(f) => format!("{f:#018x}"),
        None => "none: shorter than 8 bytes".to_string(),
    }
}
