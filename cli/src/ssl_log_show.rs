//! `stp log show` for the league's log files: one line (or JSON object) per record, with what
//! the vision and referee messages say.

use std::io::Write;

use prost::Message;
use ssl_bridge::log_file::{LogReader, MessageType, Record};
use ssl_proto::referee::referee::{Command, Stage};
use ssl_proto::referee::Referee;
use ssl_proto::vision::SslWrapperPacket;

/// True when `path` starts as a league log does (or as a gzip file, which the reader checks).
pub fn is_ssl_log(path: &std::path::Path) -> bool {
    let mut head = [0u8; 12];
    let Ok(mut file) = std::fs::File::open(path) else {
        return false;
    };
    let n = std::io::Read::read(&mut file, &mut head).unwrap_or(0);
    (n == 12 && &head == ssl_bridge::log_file::HEADER) || (n >= 2 && head[..2] == [0x1f, 0x8b])
}

fn vision_summary(packet: &SslWrapperPacket) -> serde_json::Value {
    let mut value = serde_json::json!({});
    if let Some(d) = &packet.detection {
        value["camera_id"] = d.camera_id.into();
        value["frame_number"] = d.frame_number.into();
        value["t_capture"] = d.t_capture.into();
        value["balls"] = d
            .balls
            .iter()
            .map(|b| serde_json::json!([b.x, b.y]))
            .collect::<Vec<_>>()
            .into();
        value["robots_yellow"] = d.robots_yellow.len().into();
        value["robots_blue"] = d.robots_blue.len().into();
    }
    if let Some(g) = &packet.geometry {
        value["geometry"] = serde_json::json!({
            "field_length_mm": g.field.field_length,
            "field_width_mm": g.field.field_width,
            "cameras": g.calib.len(),
        });
    }
    value
}

fn referee_summary(msg: &Referee) -> serde_json::Value {
    let command = Command::try_from(msg.command).map_or_else(
        |_| format!("unknown {}", msg.command),
        |c| c.as_str_name().to_string(),
    );
    let stage = Stage::try_from(msg.stage).map_or_else(
        |_| format!("unknown {}", msg.stage),
        |s| s.as_str_name().to_string(),
    );
    serde_json::json!({
        "command": command,
        "command_counter": msg.command_counter,
        "stage": stage,
        "score": [msg.yellow.score, msg.blue.score],
        "packet_timestamp": msg.packet_timestamp,
    })
}

fn record_value(record: &Record) -> serde_json::Value {
    let mut value = serde_json::json!({
        "receive_time_ns": record.receive_time_ns,
        "type": record.message_type.name(),
        "bytes": record.payload.len(),
    });
    let decoded = match record.message_type {
        MessageType::Vision2014 => Some(
            SslWrapperPacket::decode(record.payload.as_slice())
                .map(|p| vision_summary(&p))
                .map_err(|e| e.to_string()),
        ),
        MessageType::Referee2013 => Some(
            Referee::decode(record.payload.as_slice())
                .map(|m| referee_summary(&m))
                .map_err(|e| e.to_string()),
        ),
        _ => None,
    };
    match decoded {
        Some(Ok(message)) => value["message"] = message,
        Some(Err(e)) => value["error"] = e.into(),
        None => {}
    }
    value
}

fn line(value: &serde_json::Value) -> String {
    let time = value["receive_time_ns"].as_i64().unwrap_or(0) as f64 / 1e9;
    let head = format!(
        "{time:.6} {:<8} {:>5} B",
        value["type"].as_str().unwrap_or(""),
        value["bytes"]
    );
    match (&value["message"], &value["error"]) {
        (serde_json::Value::Null, serde_json::Value::Null) => head,
        (serde_json::Value::Null, error) => format!("{head}  undecodable: {error}"),
        (message, _) => format!("{head}  {message}"),
    }
}

/// Prints the records of `path`; a broken record ends the listing with an error.
pub fn run(path: &std::path::Path, json: bool) -> anyhow::Result<()> {
    let reader = LogReader::open(path).map_err(anyhow::Error::msg)?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for record in reader {
        let record = record.map_err(anyhow::Error::msg)?;
        let value = record_value(&record);
        let text = if json {
            value.to_string()
        } else {
            line(&value)
        };
        if writeln!(out, "{text}").is_err() {
            return Ok(());
        }
    }
    Ok(())
}
