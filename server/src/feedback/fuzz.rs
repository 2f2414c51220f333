//! Property-based fuzz tests of the label decoders (#7): arbitrary JSON trees and
//! near-valid labels against random project settings. Properties: no panic; an accepted
//! label satisfies its type's encoding invariants (module docs of `feedback`), is a fixed
//! point of `normalize` and survives a round trip through JSON text; a rejected one has a
//! non-empty reason.

use super::*;
use app::wire::AttributeDef;
use proptest::prelude::*;

const KINDS: [FeedbackType; 5] = FeedbackType::ALL;

/// Keys the decoders look at, so that random objects reach the deeper checks.
const KEYS: [&str; 6] = ["t", "class", "box", "label", "", "x"];

/// Numbers near the edges the decoders check (ranges, sums, frame sizes, integer types).
fn edge_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(0.5),
        Just(1.0),
        Just(-1.0),
        Just(1.0 + 1e-7),
        Just(1e-7),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::EPSILON),
        Just(9_007_199_254_740_993.0),
        Just(84.0),
        Just(64.0),
        any::<f64>(),
        (-100.0..100.0f64),
    ]
}

/// A JSON number of any of serde_json's three kinds (u64, i64, f64). JSON has no NaN or
/// infinity: those map to null, as `serde_json` does.
pub(crate) fn json_number() -> impl Strategy<Value = Value> {
    prop_oneof![
        any::<u64>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        (-3i64..120).prop_map(Value::from),
        Just(Value::from(u64::MAX)),
        Just(Value::from(i64::MIN)),
        edge_number()
            .prop_map(|x| serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)),
    ]
}

/// Arbitrary JSON trees of small depth.
pub(crate) fn json_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        json_number(),
        any::<String>().prop_map(Value::String),
        prop::sample::select(vec!["agent", "goal", "object", "", "left"])
            .prop_map(|s| Value::String(s.to_owned())),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec(
                (
                    prop_oneof![
                        prop::sample::select(KEYS.to_vec()).prop_map(str::to_owned),
                        any::<String>()
                    ],
                    inner
                ),
                0..5
            )
            .prop_map(|kv| Value::Object(kv.into_iter().collect())),
        ]
    })
}

fn name() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec!["agent", "goal", "object", "speed", "", "é ü"])
            .prop_map(str::to_owned),
        any::<String>(),
    ]
}

/// Project settings, including ones project validation would refuse (no levels, no
/// classes): the decoders must still answer, never panic.
pub(crate) fn config() -> impl Strategy<Value = FeedbackConfig> {
    (
        prop::collection::vec(name(), 0..4),
        prop::collection::vec(name(), 0..7),
        prop::collection::vec(name(), 0..4),
    )
        .prop_map(|(attributes, rating_levels, box_classes)| FeedbackConfig {
            attributes: attributes
                .into_iter()
                .map(|name| AttributeDef {
                    name,
                    description: String::new(),
                })
                .collect(),
            rating_levels,
            box_classes,
        })
}

/// Segment length and frame size of the query a label is for. Stored lengths are
/// `i32` (projects allow 1..=100000, but the decoders must not rely on that).
fn shape() -> impl Strategy<Value = (i64, Option<(u32, u32)>)> {
    (
        prop_oneof![8 => 1i64..60, 1 => any::<i32>().prop_map(i64::from), 1 => Just(0i64)],
        prop_oneof![
            1 => Just(None),
            8 => (1u32..100, 1u32..100).prop_map(Some),
            1 => (any::<u32>(), any::<u32>()).prop_map(Some),
        ],
    )
}

/// Checks what `normalize` answered for `value`; `Ok` values must satisfy the encoding.
fn check(kind: FeedbackType, ctx: &LabelContext, value: &Value) -> Result<(), TestCaseError> {
    let out = match normalize(kind, ctx, value) {
        Err(e) => {
            prop_assert!(!e.trim().is_empty(), "empty reason for {value}");
            return Ok(());
        }
        Ok(out) => out,
    };
    let pair = |v: &Value| -> Result<[f64; 2], TestCaseError> {
        let a = v
            .as_array()
            .map(|a| a.iter().map(Value::as_f64).collect::<Vec<_>>());
        let Some(&[Some(x), Some(y)]) = a.as_deref() else {
            return Err(TestCaseError::fail(format!("not a pair of numbers: {v}")));
        };
        prop_assert!((0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y), "{v}");
        prop_assert!((x + y - 1.0).abs() <= 1e-6, "{v} does not sum to 1");
        // One encoding per label: no negative zero.
        prop_assert!(x.is_sign_positive() && y.is_sign_positive(), "{v}");
        prop_assert!([-1, 0, 1].contains(&comparative_code([x, y])));
        Ok([x, y])
    };
    match kind {
        FeedbackType::Comparative => {
            pair(&out)?;
        }
        FeedbackType::Attribute => {
            let a = out.as_array().cloned().unwrap_or_default();
            prop_assert!(out.is_array(), "{out}");
            prop_assert_eq!(a.len(), ctx.config.attributes.len());
            for p in &a {
                pair(p)?;
            }
        }
        FeedbackType::Evaluative => {
            let r = out.as_u64();
            prop_assert!(
                r.is_some_and(|r| (r as usize) < ctx.config.rating_levels.len()),
                "rating {out} with {} levels",
                ctx.config.rating_levels.len()
            );
        }
        FeedbackType::Keypoint => {
            let k: Vec<i64> = out
                .as_array()
                .map(|a| a.iter().filter_map(Value::as_i64).collect())
                .unwrap_or_default();
            prop_assert!(!k.is_empty(), "{out}");
            prop_assert_eq!(Some(k.len()), out.as_array().map(Vec::len));
            prop_assert!(
                k.windows(2).all(|w| w[0] < w[1]),
                "not sorted unique: {out}"
            );
            prop_assert!(k.iter().all(|t| (0..ctx.segment_length).contains(t)));
        }
        FeedbackType::Visual => {
            let (w, h) = ctx.frame_size.unwrap_or((0, 0));
            prop_assert!(ctx.frame_size.is_some());
            let arr = out.as_array().cloned().unwrap_or_default();
            prop_assert!(!arr.is_empty() && arr.len() <= 1000, "{out}");
            let boxes: Vec<VisualBox> = arr.iter().filter_map(VisualBox::from_json).collect();
            prop_assert_eq!(boxes.len(), arr.len(), "unreadable stored box in {}", out);
            for (b, stored) in boxes.iter().zip(&arr) {
                prop_assert_eq!(&b.to_json(), stored);
                prop_assert!((0..ctx.segment_length).contains(&b.t));
                prop_assert!(ctx.config.box_classes.contains(&b.class));
                prop_assert!(0.0 <= b.xmin && b.xmin < b.xmax && b.xmax <= f64::from(w));
                prop_assert!(0.0 <= b.ymin && b.ymin < b.ymax && b.ymax <= f64::from(h));
                for c in [b.xmin, b.ymin, b.xmax, b.ymax] {
                    prop_assert!(c.is_sign_positive(), "negative zero in {}", out);
                }
            }
            prop_assert!(
                boxes.windows(2).all(|w| w[0].t <= w[1].t),
                "not sorted: {out}"
            );
        }
    }
    // The stored encoding is itself a valid label that normalizes to itself, also after
    // the database round trip through JSON text.
    let again = normalize(kind, ctx, &out);
    prop_assert_eq!(again.as_ref(), Ok(&out));
    let text = serde_json::to_string(&out).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let back: Value =
        serde_json::from_str(&text).map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(normalize(kind, ctx, &back), Ok(out));
    Ok(())
}

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// Comparative pairs that are almost right: edges of [0, 1], sums just off 1, integers,
/// wrong lengths.
fn near_pair() -> impl Strategy<Value = Value> {
    let entry = prop_oneof![
        3 => prop::sample::select(vec![0.0, 1.0, 0.5, -0.0, 0.3, 0.7, 1.0 + 1e-9, -1e-9, 1e-7, 2.0, -1.0])
            .prop_map(num),
        1 => edge_number().prop_map(num),
        1 => json_number(),
        1 => Just(Value::from("0.5")),
    ];
    prop_oneof![
        3 => prop::sample::select(vec![[1.0, 0.0], [0.0, 1.0], [0.5, 0.5], [-0.0, 1.0]])
            .prop_map(|p| Value::Array(p.map(num).to_vec())),
        4 => (entry.clone(), entry.clone()).prop_map(|(a, b)| Value::Array(vec![a, b])),
        // b = 1 - a exactly, for a in [0, 1] and a bit outside.
        2 => (-0.1..1.1f64).prop_map(|a| Value::Array(vec![num(a), num(1.0 - a)])),
        1 => prop::collection::vec(entry, 0..4).prop_map(Value::Array),
    ]
}

fn near_rating(levels: usize) -> impl Strategy<Value = Value> {
    let l = levels as i64;
    prop_oneof![
        4 => (0..l.max(1)).prop_map(Value::from),
        4 => (-2..l + 3).prop_map(Value::from),
        1 => Just(Value::from(u64::MAX)),
        1 => Just(Value::from(i64::MIN)),
        1 => (0..l + 1).prop_map(|r| num(r as f64)),
        1 => edge_number().prop_map(num),
        1 => Just(Value::from("1")),
    ]
}

/// Step offsets around the segment: in range, duplicates, just outside, huge, not integers.
fn near_steps(length: i64) -> impl Strategy<Value = Value> {
    let len = length.clamp(-5, 200);
    let step = prop_oneof![
        24 => (0..len.max(1)).prop_map(Value::from),
        6 => (-2..len.max(0) + 3).prop_map(Value::from),
        1 => Just(Value::from(u64::MAX)),
        1 => Just(Value::from(i64::MIN)),
        1 => Just(Value::from(length)),
        1 => (0..len.max(1)).prop_map(|t| num(t as f64)),
        1 => Just(Value::from("3")),
    ];
    prop::collection::vec(step, 0..6).prop_map(Value::Array)
}

/// Boxes that are almost right: coordinates at and just past the frame's edges, swapped,
/// empty, negative zero; steps around the segment; classes of the project or not.
fn near_boxes(
    length: i64,
    frame: Option<(u32, u32)>,
    classes: Vec<String>,
) -> impl Strategy<Value = Value> {
    let (w, h) = frame.unwrap_or((10, 10));
    let coord = move |edge: u32| {
        let e = f64::from(edge);
        prop_oneof![
            40 => (0.0..=e).prop_map(num),
            2 => prop::sample::select(vec![0.0, -0.0, e, e + 1e-9, -1e-9, e / 2.0, e + 1.0]).prop_map(num),
            1 => (0..=edge).prop_map(Value::from),
            1 => json_number(),
            1 => Just(Value::from("1")),
        ]
    };
    // An edge pair in order (mostly a valid extent), or two coordinates as they come.
    let extent = move |edge: u32| {
        prop_oneof![
            6 => (coord(edge), coord(edge)).prop_map(|(a, b)| {
                match (a.as_f64(), b.as_f64()) {
                    (Some(x), Some(y)) if x > y => vec![b, a],
                    _ => vec![a, b],
                }
            }),
            1 => prop::collection::vec(coord(edge), 2),
        ]
    };
    let wrong = [Value::from("not a class"), Value::from(""), Value::from(3)];
    let class = if classes.is_empty() {
        prop::sample::select(wrong.to_vec()).boxed()
    } else {
        let ours: Vec<Value> = classes.into_iter().map(Value::from).collect();
        prop_oneof![6 => prop::sample::select(ours), 1 => prop::sample::select(wrong.to_vec())]
            .boxed()
    };
    let len = length.clamp(-5, 200);
    let one = (
        prop_oneof![
            18 => (0..len.max(1)).prop_map(Value::from),
            6 => (-1..len.max(0) + 2).prop_map(Value::from),
            1 => Just(Value::from(u64::MAX)),
            1 => Just(Value::from(1.5)),
            1 => Just(Value::Null),
        ],
        class,
        extent(w),
        extent(h),
        // Which fields to drop (10..=12), a short `box` (13), a box that is not an
        // object (14); as it is (all other values).
        0u8..48,
    )
        .prop_map(|(t, class, xs, ys, drop)| {
            let mut coords = vec![xs[0].clone(), ys[0].clone(), xs[1].clone(), ys[1].clone()];
            if drop == 13 {
                coords.pop();
            }
            let mut m = serde_json::Map::new();
            if drop != 10 {
                m.insert("t".into(), t);
            }
            if drop != 11 {
                m.insert("class".into(), class);
            }
            if drop != 12 {
                m.insert("box".into(), Value::Array(coords));
            }
            if drop == 14 {
                Value::Array(vec![Value::Object(m)])
            } else {
                Value::Object(m)
            }
        });
    prop_oneof![
        1 => Just(Value::Array(Vec::new())),
        8 => prop::collection::vec(one, 1..4).prop_map(Value::Array),
    ]
}

/// A label of `kind` that is close to valid for this context.
pub(crate) fn near_valid(
    kind: FeedbackType,
    cfg: &FeedbackConfig,
    length: i64,
    frame: Option<(u32, u32)>,
) -> BoxedStrategy<Value> {
    match kind {
        FeedbackType::Comparative => near_pair().boxed(),
        FeedbackType::Attribute => {
            let k = cfg.attributes.len();
            prop_oneof![
                4 => prop::collection::vec(near_pair(), k..=k),
                1 => prop::collection::vec(near_pair(), 0..k + 2),
            ]
            .prop_map(Value::Array)
            .boxed()
        }
        FeedbackType::Evaluative => near_rating(cfg.rating_levels.len()).boxed(),
        FeedbackType::Keypoint => near_steps(length).boxed(),
        FeedbackType::Visual => near_boxes(length, frame, cfg.box_classes.clone()).boxed(),
    }
}

proptest! {
    #![proptest_config(crate::fuzzing::cases(256))]

    /// Any JSON at all, for every feedback type.
    #[test]
    fn arbitrary_json_never_panics(
        cfg in config(),
        (segment_length, frame_size) in shape(),
        value in json_value(),
    ) {
        let ctx = LabelContext { config: &cfg, segment_length, frame_size };
        for kind in KINDS {
            check(kind, &ctx, &value)?;
        }
    }

    /// Labels of the right shape with wrong numbers: edges, huge, negative, duplicates,
    /// boxes outside the frame.
    #[test]
    fn near_valid_labels_keep_the_encoding(
        (kind, cfg, (segment_length, frame_size), value) in (
            prop::sample::select(KINDS.to_vec()),
            config(),
            shape(),
        )
            .prop_flat_map(|(kind, cfg, (len, frame))| {
                let v = near_valid(kind, &cfg, len, frame);
                (Just(kind), Just(cfg), Just((len, frame)), v)
            }),
    ) {
        let ctx = LabelContext { config: &cfg, segment_length, frame_size };
        check(kind, &ctx, &value)?;
    }

    /// The messages point at the offending part, so a 422 can be acted on.
    #[test]
    fn visual_errors_name_the_box(
        (cfg, (segment_length, frame_size), value) in (config(), shape())
            .prop_flat_map(|(cfg, (len, frame))| {
                let v = near_boxes(len, frame, cfg.box_classes.clone());
                (Just(cfg), Just((len, frame)), v)
            }),
    ) {
        let ctx = LabelContext { config: &cfg, segment_length, frame_size };
        if let (Err(e), Some(frame)) = (visual(&value, &ctx), frame_size) {
            let boxes = value.as_array().map_or(0, Vec::len);
            if boxes > 0 {
                prop_assert!(e.starts_with("box "), "{e} (frame {frame:?})");
            }
            // A field that is present is never reported missing.
            if e.contains("is missing") {
                let n: usize = e
                    .trim_start_matches("box ")
                    .split(':')
                    .next()
                    .and_then(|n| n.parse().ok())
                    .unwrap_or(0);
                let b = n.checked_sub(1).and_then(|i| value.get(i));
                let field = if e.contains("`t`") { "t" } else { "class" };
                prop_assert!(b.is_some_and(|b| b.get(field).is_none()), "{e}: {value}");
            }
        }
    }

    /// An integer key point that is out of range is called that, not "not an integer".
    #[test]
    fn keypoint_errors_say_what_is_wrong(
        (segment_length, value) in shape()
            .prop_flat_map(|(len, _)| (Just(len), near_steps(len))),
    ) {
        if let Err(e) = keypoints(&value, segment_length) {
            let all_integers = value
                .as_array()
                .is_some_and(|a| a.iter().all(|v| v.is_i64() || v.is_u64()));
            if all_integers {
                prop_assert!(!e.contains("not an integer"), "{e}: {value}");
            }
        }
    }
}

/// Found by `near_valid_labels_keep_the_encoding`: serde_json's default float parser read
/// this 17-digit number back 1 ULP off, so a stored label was not the validated one (fixed
/// by serde_json's `float_roundtrip` feature in `server/Cargo.toml`).
#[test]
fn stored_labels_read_back_bit_for_bit() {
    let label = serde_json::json!([0.39553885622435964, 0.6044611437756404]);
    let text = serde_json::to_string(&label).unwrap();
    let back: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(back, label, "{text}");
}
