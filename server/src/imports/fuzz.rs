//! Property-based fuzz tests of the JSONL label import (#7), without a database:
//! `jsonl::parse` then [`check_import_lines`], the two steps of `validate_jsonl`,
//! against random projects (feedback type, settings, segment length, episodes).
//! Properties: no panic; an error starts with `line N: ` where N is the first line that is
//! refused on its own; what is accepted is what the store may import (segments inside one
//! episode, the label in its stored encoding, `start_1` exactly for two-segment types,
//! annotator names the store accepts).

use super::*;
use crate::export::jsonl::fuzz::{check_parse, jsonl_text};
use crate::feedback::fuzz;
use crate::sampler::EpisodeSpan;
use app::wire::FeedbackConfig;
use proptest::prelude::*;
use serde_json::Value;

const KINDS: [FeedbackType; 5] = FeedbackType::ALL;

#[derive(Clone, Debug)]
struct Project {
    kind: FeedbackType,
    config: FeedbackConfig,
    segment_length: i32,
    frame_size: Option<(u32, u32)>,
    spans: Vec<EpisodeSpan>,
}

fn project() -> impl Strategy<Value = Project> {
    (
        prop::sample::select(KINDS.to_vec()),
        fuzz::config(),
        prop_oneof![6 => 1i32..40, 1 => Just(100_000)],
        prop_oneof![4 => (1u32..100, 1u32..100).prop_map(Some), 1 => Just(None)],
        prop::collection::vec(1i64..150, 1..5),
    )
        .prop_map(|(kind, config, segment_length, frame_size, lengths)| {
            let mut start = 0;
            let spans = lengths
                .into_iter()
                .map(|length| {
                    let span = EpisodeSpan { start, length };
                    start += length;
                    span
                })
                .collect();
            Project {
                kind,
                config,
                segment_length,
                frame_size,
                spans,
            }
        })
}

/// A segment start: mostly inside an episode with room for the segment, else near an
/// episode's edges, or anything.
fn start(p: &Project) -> impl Strategy<Value = i64> + use<> {
    let spans = p.spans.clone();
    let h = i64::from(p.segment_length);
    let total = spans.last().map_or(0, |e| e.start + e.length);
    prop_oneof![
        12 => (0..spans.len(), 0.0..1.0f64).prop_map(move |(i, f)| {
            let e = &spans[i];
            let room = (e.length - h).max(0);
            e.start + (room as f64 * f) as i64
        }),
        2 => -3..total + 3,
        1 => any::<i64>(),
        1 => prop::sample::select(vec![i64::MIN, i64::MAX, i64::MAX - 1]),
    ]
}

/// A JSONL line for project `p`, close to valid.
fn line(p: &Project) -> impl Strategy<Value = serde_json::Map<String, Value>> + use<> {
    let h = i64::from(p.segment_length);
    let arity = feedback::arity(p.kind);
    (
        prop_oneof![
            16 => Just(p.kind.as_str().to_owned()),
            1 => prop::sample::select(KINDS.to_vec()).prop_map(|k| k.as_str().to_owned()),
            1 => Just(p.kind.as_str().to_uppercase()),
        ],
        start(p),
        prop_oneof![
            12 => Just(arity == 2),
            1 => any::<bool>(),
        ],
        start(p),
        prop_oneof![
            16 => Just(p.segment_length),
            1 => any::<i32>(),
            1 => Just(p.segment_length + 1),
        ],
        fuzz::near_valid(p.kind, &p.config, h, p.frame_size),
        prop::option::of(prop_oneof![
            prop::sample::select(vec!["alice", "teacher-1", " carol ", "", "a b", "x/y"])
                .prop_map(str::to_owned),
            "[a-z]{60,70}",
        ]),
        any::<bool>(),
    )
        .prop_map(
            |(feedback, s0, with_s1, s1, length, label, annotator, same_start)| {
                let mut m = serde_json::Map::new();
                m.insert("feedback".into(), Value::from(feedback));
                m.insert("start_0".into(), Value::from(s0));
                if with_s1 {
                    // Single-segment lines may repeat start_0 as start_1 (the export's
                    // own convention for `arity = 1`).
                    let s1 = if same_start { s0 } else { s1 };
                    m.insert("start_1".into(), Value::from(s1));
                }
                m.insert("length".into(), Value::from(length));
                m.insert("label".into(), label);
                if let Some(a) = annotator {
                    m.insert("annotator".into(), Value::from(a));
                }
                m
            },
        )
}

fn check(p: &Project, text: &str) -> Result<(), TestCaseError> {
    let Ok(lines) = jsonl::parse(text) else {
        // Refused by the parser: its own properties apply.
        return check_parse(text);
    };
    let target = ImportTarget {
        kind: p.kind,
        ctx: feedback::LabelContext {
            config: &p.config,
            segment_length: i64::from(p.segment_length),
            frame_size: p.frame_size,
        },
        segment_length: p.segment_length,
        spans: &p.spans,
    };
    let first_bad = lines
        .iter()
        .find(|l| check_import_lines(&target, vec![(*l).clone()]).is_err())
        .map(|(n, _)| *n);
    match (check_import_lines(&target, lines.clone()), first_bad) {
        (Err(e), Some(n)) => {
            let prefix = format!("line {n}: ");
            prop_assert!(e.starts_with(&prefix), "{e:?} should start with {prefix:?}");
            prop_assert!(!e[prefix.len()..].trim().is_empty(), "no reason: {e:?}");
        }
        (Ok(items), None) => {
            prop_assert_eq!(items.len(), lines.len());
            let h = i64::from(p.segment_length);
            for (item, (_, line)) in items.iter().zip(&lines) {
                prop_assert_eq!(item.start_0, line.start_0);
                prop_assert_eq!(item.start_1.is_some(), feedback::arity(p.kind) == 2);
                for s in std::iter::once(item.start_0).chain(item.start_1) {
                    let fits = p.spans.iter().any(|e| {
                        e.start <= s
                            && s.checked_add(h)
                                .is_some_and(|end| end <= e.start + e.length)
                    });
                    prop_assert!(fits, "segment {s}+{h} is not inside one episode");
                }
                let normalized = feedback::normalize(p.kind, &target.ctx, &line.label);
                prop_assert_eq!(normalized.as_ref(), Ok(&item.value));
                if let Some(a) = &item.annotator {
                    prop_assert!(crate::store::users::UserName::parse(a).is_ok(), "{a:?}");
                }
            }
        }
        (got, want) => {
            return Err(TestCaseError::fail(format!(
                "check gave {:?}, lines on their own fail first at {want:?}",
                got.map(|items| items.len())
            )));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(crate::fuzzing::cases(256))]

    #[test]
    fn near_valid_files_are_checked_line_by_line(
        (p, text) in project().prop_flat_map(|p| {
            let text = jsonl_text(line(&p));
            (Just(p), text)
        }),
    ) {
        check(&p, &text)?;
    }

    /// Lines of the export format with arbitrary values, against any project.
    #[test]
    fn plausible_lines_against_any_project(
        p in project(),
        text in jsonl_text(crate::export::jsonl::fuzz::plausible_line()),
    ) {
        check(&p, &text)?;
    }
}

#[test]
fn a_bad_annotator_name_is_that_line_s_error() {
    let cfg = FeedbackConfig::default();
    let spans = [EpisodeSpan {
        start: 0,
        length: 100,
    }];
    let target = ImportTarget {
        kind: FeedbackType::Comparative,
        ctx: feedback::LabelContext {
            config: &cfg,
            segment_length: 10,
            frame_size: None,
        },
        segment_length: 10,
        spans: &spans,
    };
    let good = r#"{"feedback":"comparative","start_0":0,"start_1":20,"length":10,"label":[1,0]}"#;
    let bad = r#"{"feedback":"comparative","start_0":0,"start_1":20,"length":10,"label":[1,0],"annotator":"a b"}"#;
    let lines = jsonl::parse(&format!("{good}\n{bad}\n")).unwrap();
    let e = check_import_lines(&target, lines).err().unwrap();
    assert!(e.starts_with("line 2: annotator `a b`: "), "{e}");
}
