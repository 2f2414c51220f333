//! The JSONL label format: one JSON object per label.
//! `{"feedback":"comparative","query":ID,"annotator":NAME,"start_0":S0,"start_1":S1,"length":H,"label":[a,b],"created_at":...}`
//! Starts are global step indices in the dataset's flat order; single-segment feedback
//! (evaluative, visual, keypoint) has no `start_1`. Keypoint lines also carry `global_steps`,
//! the key points as global step indices (`start_0 + offset`). On import only `feedback`, the
//! starts, `length` and `label` are required.

use crate::store::labels::LabelRow;
use serde::{Deserialize, Serialize};

#[cfg(test)]
pub(crate) mod fuzz;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct JsonlLabel {
    pub feedback: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub query: Option<i32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub annotator: Option<String>,
    pub start_0: i64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_1: Option<i64>,
    pub length: i32,
    pub label: serde_json::Value,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub global_steps: Option<Vec<i64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub created_at: Option<String>,
}

pub fn to_line(row: &LabelRow) -> JsonlLabel {
    let label: serde_json::Value =
        serde_json::from_str(&row.label.value).unwrap_or(serde_json::Value::Null);
    let global_steps = (row.label.feedback_type == "keypoint").then(|| {
        label
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(serde_json::Value::as_i64)
                    .map(|t| row.query.start_0 + t)
                    .collect()
            })
            .unwrap_or_default()
    });
    JsonlLabel {
        feedback: row.label.feedback_type.clone(),
        query: Some(row.query.id),
        annotator: Some(row.annotator.clone()),
        start_0: row.query.start_0,
        start_1: (row.query.arity != 1).then_some(row.query.start_1),
        length: row.query.length,
        label,
        global_steps,
        created_at: Some(crate::rfc3339(row.label.created_at)),
    }
}

pub fn write(rows: &[LabelRow]) -> String {
    let mut out = String::new();
    for row in rows {
        if let Ok(line) = serde_json::to_string(&to_line(row)) {
            out.push_str(&line);
            out.push('\n');
        }
    }
    out
}

/// Parses JSONL text; errors start with `line N: ` (1-based), the column in that line at the
/// end.
pub fn parse(text: &str) -> Result<Vec<(usize, JsonlLabel)>, String> {
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        let parsed: JsonlLabel = serde_json::from_str(line)
            .map_err(|e| line_error(i + 1, raw.len() - raw.trim_start().len(), &e))?;
        out.push((i + 1, parsed));
    }
    Ok(out)
}

/// `line N: reason (column C)`. serde_json saw only the one line and would say "at line 1
/// column C" of it, which contradicts line N; its column is in bytes of the trimmed line,
/// so the `indent` bytes trimmed off are added back.
fn line_error(n: usize, indent: usize, e: &serde_json::Error) -> String {
    let text = e.to_string();
    if e.line() == 0 {
        return format!("line {n}: {text}");
    }
    let position = format!(" at line {} column {}", e.line(), e.column());
    let reason = text.strip_suffix(&position).unwrap_or(&text);
    format!("line {n}: {reason} (column {})", e.column() + indent)
}

/// Parses an RFC 3339 `created_at` into store milliseconds.
pub fn parse_time(s: &str) -> Option<i64> {
    let t = time::OffsetDateTime::parse(s, &time::format_description::well_known::Rfc3339).ok()?;
    i64::try_from(t.unix_timestamp_nanos() / 1_000_000).ok()
}
