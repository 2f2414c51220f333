//! Property-based fuzz tests of the JSONL label parser (#7): arbitrary text and near-valid
//! lines. Properties: no panic; an error starts with `line N: ` where N is the first line
//! that does not parse on its own, and its column lies inside that line; a success returns
//! every non-blank line, numbered.

use super::*;
use crate::feedback::fuzz::{json_number, json_value};
use proptest::prelude::*;
use serde_json::Value;

const FIELDS: [&str; 9] = [
    "feedback",
    "query",
    "annotator",
    "start_0",
    "start_1",
    "length",
    "label",
    "global_steps",
    "created_at",
];

/// A line of the export format with plausible values.
pub(crate) fn plausible_line() -> impl Strategy<Value = serde_json::Map<String, Value>> {
    (
        prop::sample::select(vec![
            "comparative",
            "attribute",
            "evaluative",
            "visual",
            "keypoint",
            "Comparative",
            "",
        ]),
        prop::option::of(any::<i32>()),
        prop::option::of(prop_oneof![
            prop::sample::select(vec!["alice", "bob", "teacher-1", " carol ", "", "a b", "ü"])
                .prop_map(str::to_owned),
            "[a-z]{1,70}",
        ]),
        prop_oneof![4 => 0i64..300, 1 => any::<i64>()],
        prop::option::of(prop_oneof![4 => 0i64..300, 1 => any::<i64>()]),
        prop_oneof![4 => 1i32..60, 1 => any::<i32>()],
        prop_oneof![
            Just(serde_json::json!([1, 0])),
            Just(serde_json::json!([0.5, 0.5])),
            Just(serde_json::json!([[1, 0], [0, 1]])),
            Just(serde_json::json!(2)),
            Just(serde_json::json!([3, 17, 3])),
            Just(serde_json::json!([{"t": 1, "class": "object", "box": [0, 0, 5, 5]}])),
            json_value(),
        ],
        prop::option::of(prop::collection::vec(any::<i64>(), 0..3)),
        prop::option::of(prop_oneof![
            Just("2026-12-16T10:00:00Z".to_owned()),
            Just("2026-13-40T99:00:00Z".to_owned()),
            any::<String>(),
        ]),
    )
        .prop_map(
            |(feedback, query, annotator, s0, s1, length, label, steps, created)| {
                let mut m = serde_json::Map::new();
                m.insert("feedback".into(), Value::from(feedback));
                if let Some(q) = query {
                    m.insert("query".into(), Value::from(q));
                }
                if let Some(a) = annotator {
                    m.insert("annotator".into(), Value::from(a));
                }
                m.insert("start_0".into(), Value::from(s0));
                if let Some(s) = s1 {
                    m.insert("start_1".into(), Value::from(s));
                }
                m.insert("length".into(), Value::from(length));
                m.insert("label".into(), label);
                if let Some(s) = steps {
                    m.insert("global_steps".into(), Value::from(s));
                }
                if let Some(c) = created {
                    m.insert("created_at".into(), Value::from(c));
                }
                m
            },
        )
}

/// How a line is damaged on its way into a file.
#[derive(Clone, Debug)]
pub(crate) enum Damage {
    None,
    /// A field removed.
    Drop(&'static str),
    /// A field's value replaced by any JSON.
    Replace(&'static str, Value),
    /// A field's value replaced by a number out of its type's range.
    Number(&'static str, Value),
    /// The text cut at this fraction of its length.
    Truncate(f64),
    /// A character inserted at this fraction of the length.
    Insert(f64, char),
    /// Leading and trailing whitespace (spaces, tabs, CR, Unicode spaces).
    Pad(&'static str, &'static str),
}

fn damage() -> impl Strategy<Value = Damage> {
    let field = prop::sample::select(FIELDS.to_vec());
    prop_oneof![
        18 => Just(Damage::None),
        1 => field.clone().prop_map(Damage::Drop),
        1 => (field.clone(), json_value()).prop_map(|(f, v)| Damage::Replace(f, v)),
        1 => (field, json_number()).prop_map(|(f, v)| Damage::Number(f, v)),
        1 => (0.0..1.0f64).prop_map(Damage::Truncate),
        1 => (0.0..1.0f64, any::<char>()).prop_map(|(at, c)| Damage::Insert(at, c)),
        1 => (
            prop::sample::select(vec!["", " ", "\t", "  \u{3000}", "\u{feff}"]),
            prop::sample::select(vec!["", " ", "\r", "\t \u{a0}"]),
        )
            .prop_map(|(a, b)| Damage::Pad(a, b)),
    ]
}

/// The char boundary nearest below `fraction` of `s`'s length.
fn boundary(s: &str, fraction: f64) -> usize {
    let mut at = ((s.len() as f64) * fraction) as usize;
    while !s.is_char_boundary(at) {
        at -= 1;
    }
    at
}

pub(crate) fn render(mut m: serde_json::Map<String, Value>, d: &Damage) -> String {
    match d {
        Damage::Drop(f) => {
            m.remove(*f);
        }
        Damage::Replace(f, v) | Damage::Number(f, v) => {
            m.insert((*f).to_owned(), v.clone());
        }
        _ => {}
    }
    let text = Value::Object(m).to_string();
    match d {
        Damage::Truncate(at) => text[..boundary(&text, *at)].to_owned(),
        Damage::Insert(at, c) => {
            let mut t = text.clone();
            t.insert(boundary(&text, *at), *c);
            t
        }
        Damage::Pad(a, b) => format!("{a}{text}{b}"),
        _ => text,
    }
}

/// A file: near-valid lines, some damaged, with blank lines between.
pub(crate) fn jsonl_text(
    line: impl Strategy<Value = serde_json::Map<String, Value>>,
) -> impl Strategy<Value = String> {
    let one = prop_oneof![
        8 => (line, damage()).prop_map(|(m, d)| render(m, &d)),
        1 => Just(String::new()),
        1 => Just("  \t".to_owned()),
    ];
    (
        prop::collection::vec(one, 0..6),
        prop::sample::select(vec!["\n", "\r\n"]),
    )
        .prop_map(|(lines, sep)| lines.join(sep))
}

/// Checks `parse`'s answer for `text` against parsing each line on its own.
pub(crate) fn check_parse(text: &str) -> Result<(), TestCaseError> {
    let lines: Vec<&str> = text.lines().collect();
    let first_bad = lines.iter().enumerate().find_map(|(i, l)| {
        let l = l.trim();
        (!l.is_empty() && serde_json::from_str::<JsonlLabel>(l).is_err()).then_some(i + 1)
    });
    match (parse(text), first_bad) {
        (Ok(parsed), None) => {
            let numbers: Vec<usize> = parsed.iter().map(|(n, _)| *n).collect();
            let expected: Vec<usize> = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| !l.trim().is_empty())
                .map(|(i, _)| i + 1)
                .collect();
            prop_assert_eq!(numbers, expected);
        }
        (Err(e), Some(n)) => {
            let prefix = format!("line {n}: ");
            prop_assert!(e.starts_with(&prefix), "{e:?} should start with {prefix:?}");
            prop_assert!(
                !e.contains("at line 1 column"),
                "position of the wrong line: {e}"
            );
            prop_assert!(e.len() > prefix.len(), "no reason: {e}");
            // The column, when given, points into the line (or just past its end).
            if let Some(col) = e
                .rsplit_once("(column ")
                .and_then(|(_, c)| c.strip_suffix(')'))
                .and_then(|c| c.parse::<usize>().ok())
            {
                let len = lines.get(n - 1).map_or(0, |l| l.len());
                prop_assert!(col <= len + 1, "column {col} of a {len}-byte line: {e}");
            }
        }
        (got, want) => {
            return Err(TestCaseError::fail(format!(
                "parse gave {got:?}, lines on their own fail first at {want:?}"
            )));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(crate::fuzzing::cases(256))]

    #[test]
    fn arbitrary_text_never_panics(text in any::<String>()) {
        check_parse(&text)?;
    }

    #[test]
    fn arbitrary_json_lines(values in prop::collection::vec(json_value(), 0..5)) {
        let text: Vec<String> = values.iter().map(Value::to_string).collect();
        check_parse(&text.join("\n"))?;
    }

    #[test]
    fn near_valid_lines_are_named_by_number(text in jsonl_text(plausible_line())) {
        check_parse(&text)?;
    }
}

#[test]
fn a_syntax_error_names_the_file_line_and_its_column() {
    let good = r#"{"feedback":"comparative","start_0":0,"start_1":50,"length":50,"label":[1,0]}"#;
    let text = format!("{good}\n\n  {{\"feedback\": oops}}\n");
    let e = parse(&text).unwrap_err();
    assert_eq!(e, "line 3: expected value (column 16)");
    let e = parse(&format!("{good}\n{{\"feedback\":\"comparative\"}}")).unwrap_err();
    assert!(e.starts_with("line 2: missing field `start_0`"), "{e}");
}
