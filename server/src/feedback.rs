//! The feedback translator: every label is validated and stored in one standardized encoding
//! per feedback type (the paper's table of encodings).
//!
//! - comparative: `[a, b]` with `a, b` in `[0, 1]` and `a + b = 1`; `[1,0]` left better,
//!   `[0,1]` right better, `[0.5,0.5]` equal, anything else a fine-grained preference.
//! - attribute: `[[a1,b1], …, [ak,bk]]`, one comparative pair per project attribute, in the
//!   project's order.
//! - evaluative: an integer rating `0..n-1` (n = the project's rating levels, worst first).
//! - keypoint: the key time steps as sorted, unique step offsets within the segment
//!   (`0..length-1`); at least one.
//! - visual: boxes `[{"t": step, "class": name, "box": [xmin, ymin, xmax, ymax]}, …]` in pixels
//!   of the original frame (`0 ≤ xmin < xmax ≤ width`, same for y), at least one, sorted by step.

use app::wire::{FeedbackConfig, FeedbackType};
use serde_json::{Value, json};

/// What a label is checked against besides its feedback type.
#[derive(Clone, Copy, Debug)]
pub struct LabelContext<'a> {
    pub config: &'a FeedbackConfig,
    /// Steps in each segment of the query.
    pub segment_length: i64,
    /// `(width, height)` of the dataset's frames, when it has any.
    pub frame_size: Option<(u32, u32)>,
}

impl<'a> LabelContext<'a> {
    /// The context of a label on query `q` of a project with settings `config` on dataset `d`.
    pub fn for_query(
        config: &'a FeedbackConfig,
        q: &crate::store::entities::query::Model,
        d: &crate::store::entities::dataset::Model,
    ) -> Self {
        Self {
            config,
            segment_length: i64::from(q.length),
            frame_size: crate::store::datasets::frame_size(d),
        }
    }
}

/// Validates `value` for `feedback` and returns its standardized form, or a reason for a 422.
pub fn normalize(
    feedback: FeedbackType,
    ctx: &LabelContext,
    value: &Value,
) -> Result<Value, String> {
    match feedback {
        FeedbackType::Comparative => comparative(value).map(|[a, b]| json!([a, b])),
        FeedbackType::Attribute => attribute(value, ctx.config.attributes.len())
            .map(|pairs| json!(pairs.iter().map(|[a, b]| json!([a, b])).collect::<Vec<_>>())),
        FeedbackType::Evaluative => {
            evaluative(value, ctx.config.rating_levels.len()).map(|r| json!(r))
        }
        FeedbackType::Keypoint => keypoints(value, ctx.segment_length).map(|k| json!(k)),
        FeedbackType::Visual => {
            let boxes = visual(value, ctx)?;
            Ok(json!(
                boxes.iter().map(VisualBox::to_json).collect::<Vec<_>>()
            ))
        }
    }
}

/// A comparative label as `[a, b]`.
pub fn comparative(value: &Value) -> Result<[f64; 2], String> {
    let arr = value
        .as_array()
        .ok_or("a comparative label is a pair [a, b], e.g. [1,0], [0,1] or [0.5,0.5]")?;
    if arr.len() != 2 {
        return Err(format!(
            "a comparative label has 2 entries, not {}",
            arr.len()
        ));
    }
    let mut out = [0.0; 2];
    for (i, v) in arr.iter().enumerate() {
        let x = v
            .as_f64()
            .ok_or_else(|| format!("entry {i} of the label is not a number"))?;
        if !x.is_finite() || !(0.0..=1.0).contains(&x) {
            return Err(format!("entry {i} of the label must lie in [0, 1]"));
        }
        // `+ 0.0` turns -0 into 0: one encoding per label.
        out[i] = x + 0.0;
    }
    if (out[0] + out[1] - 1.0).abs() > 1e-6 {
        return Err("the two entries of a comparative label must sum to 1".into());
    }
    Ok(out)
}

/// An attribute label: one comparative pair per attribute.
pub fn attribute(value: &Value, k: usize) -> Result<Vec<[f64; 2]>, String> {
    let arr = value.as_array().ok_or(
        "an attribute label is a list with one pair [a, b] per attribute, e.g. [[1,0],[0.5,0.5]]",
    )?;
    if arr.len() != k {
        return Err(format!(
            "the project has {k} attributes, the label gives {}",
            arr.len()
        ));
    }
    arr.iter()
        .enumerate()
        .map(|(i, v)| comparative(v).map_err(|e| format!("attribute {}: {e}", i + 1)))
        .collect()
}

/// An evaluative rating `0..levels-1`.
pub fn evaluative(value: &Value, levels: usize) -> Result<u64, String> {
    if levels == 0 {
        // "an integer from 0 to 0" would be wrong: nothing is accepted.
        return Err("the project has no rating levels, so no rating can be stored".into());
    }
    let r = value.as_u64().ok_or_else(|| {
        format!(
            "a rating is an integer from 0 to {}",
            levels.saturating_sub(1)
        )
    })?;
    if r as usize >= levels {
        return Err(format!(
            "rating {r} is outside 0..{} (the project has {levels} levels)",
            levels.saturating_sub(1)
        ));
    }
    Ok(r)
}

/// Key time steps: offsets within the segment, returned sorted and unique.
pub fn keypoints(value: &Value, length: i64) -> Result<Vec<i64>, String> {
    let arr = value
        .as_array()
        .ok_or("a keypoint label is a list of step offsets within the segment, e.g. [3, 17]")?;
    if arr.is_empty() {
        return Err("mark at least one key point".into());
    }
    let mut out = Vec::with_capacity(arr.len());
    for v in arr {
        // An integer beyond i64 (a u64) is still an integer: out of range, not malformed.
        if !(v.is_i64() || v.is_u64()) {
            return Err(format!("key point {v} is not an integer step"));
        }
        let t = v
            .as_i64()
            .filter(|t| (0..length).contains(t))
            .ok_or_else(|| {
                format!(
                    "key point {v} is outside the segment (steps 0 to {})",
                    length - 1
                )
            })?;
        out.push(t);
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// One box of a visual label.
#[derive(Clone, Debug, PartialEq)]
pub struct VisualBox {
    pub t: i64,
    pub class: String,
    pub xmin: f64,
    pub ymin: f64,
    pub xmax: f64,
    pub ymax: f64,
}

impl VisualBox {
    pub fn to_json(&self) -> Value {
        json!({"t": self.t, "class": self.class, "box": [self.xmin, self.ymin, self.xmax, self.ymax]})
    }

    /// From a stored (already validated) box.
    pub fn from_json(v: &Value) -> Option<Self> {
        let b = v.get("box")?.as_array()?;
        let c = |i: usize| b.get(i).and_then(Value::as_f64);
        Some(Self {
            t: v.get("t")?.as_i64()?,
            class: v.get("class")?.as_str()?.to_owned(),
            xmin: c(0)?,
            ymin: c(1)?,
            xmax: c(2)?,
            ymax: c(3)?,
        })
    }
}

/// Boxes on frames of the segment, in pixels of the original frame.
pub fn visual(value: &Value, ctx: &LabelContext) -> Result<Vec<VisualBox>, String> {
    let (w, h) = ctx
        .frame_size
        .ok_or("visual feedback needs a dataset with image frames")?;
    let arr = value.as_array().ok_or(
        "a visual label is a list of boxes {\"t\": step, \"class\": name, \"box\": [xmin, ymin, xmax, ymax]}",
    )?;
    if arr.is_empty() {
        return Err("draw at least one box".into());
    }
    if arr.len() > 1000 {
        return Err("a label has at most 1000 boxes".into());
    }
    let mut out = Vec::with_capacity(arr.len());
    for (i, v) in arr.iter().enumerate() {
        let n = i + 1;
        if !v.is_object() {
            return Err(format!(
                "box {n} is not an object {{\"t\": step, \"class\": name, \"box\": [xmin, ymin, xmax, ymax]}}"
            ));
        }
        let t = match v.get("t") {
            None => {
                return Err(format!(
                    "box {n}: `t` (the frame's step in the segment) is missing"
                ));
            }
            // A u64 beyond i64 is an integer too, just out of range.
            Some(t) if !(t.is_i64() || t.is_u64()) => {
                return Err(format!(
                    "box {n}: `t` (the frame's step in the segment) must be an integer, not {t}"
                ));
            }
            Some(t) => t,
        };
        let t = t
            .as_i64()
            .filter(|t| (0..ctx.segment_length).contains(t))
            .ok_or_else(|| {
                format!(
                    "box {n}: frame {t} is outside the segment (steps 0 to {})",
                    ctx.segment_length - 1
                )
            })?;
        let class = match v.get("class") {
            None => return Err(format!("box {n}: `class` is missing")),
            Some(c) => c
                .as_str()
                .ok_or_else(|| format!("box {n}: `class` must be a string, not {c}"))?,
        };
        if !ctx.config.box_classes.iter().any(|c| c == class) {
            return Err(format!(
                "box {n}: class `{class}` is not one of the project's classes ({})",
                ctx.config.box_classes.join(", ")
            ));
        }
        let coords = v
            .get("box")
            .and_then(Value::as_array)
            .filter(|b| b.len() == 4)
            .ok_or_else(|| format!("box {n}: `box` must be [xmin, ymin, xmax, ymax]"))?;
        let mut c = [0f64; 4];
        for (j, x) in coords.iter().enumerate() {
            c[j] = x
                .as_f64()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("box {n}: coordinate {} is not a number", j + 1))?
                + 0.0;
        }
        let [xmin, ymin, xmax, ymax] = c;
        let (wf, hf) = (f64::from(w), f64::from(h));
        if xmin < 0.0 || ymin < 0.0 || xmax > wf || ymax > hf {
            return Err(format!(
                "box {n}: [{xmin}, {ymin}, {xmax}, {ymax}] leaves the {w}x{h} image"
            ));
        }
        if xmax <= xmin || ymax <= ymin {
            return Err(format!(
                "box {n}: needs xmin < xmax and ymin < ymax (a positive area)"
            ));
        }
        out.push(VisualBox {
            t,
            class: class.to_owned(),
            xmin,
            ymin,
            xmax,
            ymax,
        });
    }
    out.sort_by_key(|b| b.t);
    Ok(out)
}

/// The released label files' integer code: 0 first better, 1 second better, -1 equal.
pub fn comparative_code([a, b]: [f64; 2]) -> i64 {
    if (a - b).abs() < 1e-9 {
        -1
    } else if a > b {
        0
    } else {
        1
    }
}

/// Segments a query of this feedback type shows.
pub fn arity(feedback: FeedbackType) -> i32 {
    match feedback {
        FeedbackType::Comparative | FeedbackType::Attribute => 2,
        FeedbackType::Evaluative | FeedbackType::Visual | FeedbackType::Keypoint => 1,
    }
}

#[cfg(test)]
pub(crate) mod fuzz;

#[cfg(test)]
mod tests {
    use super::*;
    use app::wire::AttributeDef;
    use serde_json::json;

    fn config() -> FeedbackConfig {
        FeedbackConfig {
            attributes: ["speed", "stride"]
                .map(|n| AttributeDef {
                    name: n.into(),
                    description: String::new(),
                })
                .to_vec(),
            rating_levels: vec!["bad".into(), "average".into(), "good".into()],
            box_classes: vec!["agent".into(), "goal".into()],
        }
    }

    fn ctx(cfg: &FeedbackConfig) -> LabelContext<'_> {
        LabelContext {
            config: cfg,
            segment_length: 50,
            frame_size: Some((84, 64)),
        }
    }

    #[test]
    fn accepts_the_standard_encodings() {
        let cfg = config();
        let c = ctx(&cfg);
        for v in [
            json!([1, 0]),
            json!([0, 1]),
            json!([0.5, 0.5]),
            json!([0.7, 0.3]),
        ] {
            assert!(normalize(FeedbackType::Comparative, &c, &v).is_ok(), "{v}");
        }
        assert_eq!(
            normalize(FeedbackType::Comparative, &c, &json!([1, 0])).unwrap(),
            json!([1.0, 0.0])
        );
        assert_eq!(
            normalize(FeedbackType::Attribute, &c, &json!([[1, 0], [0.5, 0.5]])).unwrap(),
            json!([[1.0, 0.0], [0.5, 0.5]])
        );
        assert_eq!(
            normalize(FeedbackType::Evaluative, &c, &json!(2)).unwrap(),
            json!(2)
        );
        assert_eq!(
            normalize(FeedbackType::Keypoint, &c, &json!([17, 3, 17, 49, 0])).unwrap(),
            json!([0, 3, 17, 49])
        );
        let boxes = json!([
            {"t": 9, "class": "goal", "box": [0, 0, 84, 64]},
            {"t": 2, "class": "agent", "box": [10.5, 4, 20, 30]}
        ]);
        assert_eq!(
            normalize(FeedbackType::Visual, &c, &boxes).unwrap(),
            json!([
                {"t": 2, "class": "agent", "box": [10.5, 4.0, 20.0, 30.0]},
                {"t": 9, "class": "goal", "box": [0.0, 0.0, 84.0, 64.0]}
            ])
        );
    }

    #[test]
    fn rejects_the_rest_with_reasons() {
        let cfg = config();
        let c = ctx(&cfg);
        for v in [
            json!([1, 1]),
            json!([2, -1]),
            json!([1]),
            json!("left"),
            json!([0.5, "x"]),
            json!(null),
            json!([0.3, 0.3]),
        ] {
            assert!(normalize(FeedbackType::Comparative, &c, &v).is_err(), "{v}");
        }
        let bad = |kind, v: Value, needle: &str| {
            let e = normalize(kind, &c, &v).expect_err(&v.to_string());
            assert!(e.contains(needle), "{v}: {e}");
        };
        bad(FeedbackType::Attribute, json!([[1, 0]]), "2 attributes");
        bad(
            FeedbackType::Attribute,
            json!([[1, 0], [1, 1]]),
            "attribute 2",
        );
        bad(FeedbackType::Evaluative, json!(3), "outside 0..2");
        bad(FeedbackType::Evaluative, json!(-1), "integer");
        bad(FeedbackType::Evaluative, json!(1.5), "integer");
        bad(FeedbackType::Keypoint, json!([]), "at least one");
        bad(FeedbackType::Keypoint, json!([50]), "outside the segment");
        bad(FeedbackType::Keypoint, json!([-1]), "outside the segment");
        bad(FeedbackType::Keypoint, json!(["3"]), "not an integer");
        let b = |t: i64, class: &str, bx: Value| json!([{"t": t, "class": class, "box": bx}]);
        bad(FeedbackType::Visual, json!([]), "at least one box");
        bad(
            FeedbackType::Visual,
            b(0, "agent", json!([0, 0, 85, 10])),
            "leaves the 84x64 image",
        );
        bad(
            FeedbackType::Visual,
            b(0, "agent", json!([-1, 0, 5, 10])),
            "leaves",
        );
        bad(
            FeedbackType::Visual,
            b(0, "agent", json!([5, 0, 5, 10])),
            "positive area",
        );
        bad(
            FeedbackType::Visual,
            b(0, "agent", json!([6, 0, 5, 10])),
            "positive area",
        );
        bad(
            FeedbackType::Visual,
            b(50, "agent", json!([0, 0, 5, 5])),
            "outside the segment",
        );
        bad(
            FeedbackType::Visual,
            b(0, "tree", json!([0, 0, 5, 5])),
            "not one of",
        );
        bad(
            FeedbackType::Visual,
            b(0, "agent", json!([0, 0, 5])),
            "[xmin, ymin, xmax, ymax]",
        );
        let no_frames = LabelContext {
            frame_size: None,
            ..c
        };
        assert!(
            normalize(
                FeedbackType::Visual,
                &no_frames,
                &b(0, "agent", json!([0, 0, 5, 5]))
            )
            .unwrap_err()
            .contains("image frames")
        );
    }

    /// Messages found misleading by `feedback::fuzz`, and negative zero.
    #[test]
    fn reasons_say_what_is_wrong() {
        let cfg = config();
        let c = ctx(&cfg);
        let e = |kind, v: Value| normalize(kind, &c, &v).expect_err(&v.to_string());
        let huge = json!(u64::MAX);
        assert!(e(FeedbackType::Keypoint, json!([huge])).contains("outside the segment"));
        let b = |t: Value, class: Value| json!([{"t": t, "class": class, "box": [0, 0, 5, 5]}]);
        let msg = e(FeedbackType::Visual, b(json!("3"), json!("agent")));
        assert!(
            msg.contains("`t`") && msg.contains("must be an integer"),
            "{msg}"
        );
        let msg = e(FeedbackType::Visual, b(huge.clone(), json!("agent")));
        assert!(msg.contains("outside the segment"), "{msg}");
        let msg = e(FeedbackType::Visual, b(json!(1), json!(7)));
        assert!(msg.contains("`class` must be a string"), "{msg}");
        let msg = e(FeedbackType::Visual, json!([5]));
        assert!(msg.starts_with("box 1 is not an object"), "{msg}");
        let none = FeedbackConfig {
            rating_levels: Vec::new(),
            ..config()
        };
        let msg = evaluative(&json!(0), none.rating_levels.len()).unwrap_err();
        assert!(msg.contains("no rating levels"), "{msg}");
        // One encoding per label: -0 is stored as 0.
        let v = normalize(FeedbackType::Comparative, &c, &json!([-0.0, 1])).unwrap();
        assert_eq!(v.to_string(), "[0.0,1.0]");
        let boxes = json!([{"t": 0, "class": "agent", "box": [-0.0, -0.0, 5, 5]}]);
        let v = normalize(FeedbackType::Visual, &c, &boxes).unwrap();
        assert_eq!(v[0]["box"].to_string(), "[0.0,0.0,5.0,5.0]");
    }

    #[test]
    fn codes_and_arity() {
        assert_eq!(comparative_code([1.0, 0.0]), 0);
        assert_eq!(comparative_code([0.0, 1.0]), 1);
        assert_eq!(comparative_code([0.5, 0.5]), -1);
        assert_eq!(comparative_code([0.6, 0.4]), 0);
        assert_eq!(arity(FeedbackType::Attribute), 2);
        assert_eq!(arity(FeedbackType::Keypoint), 1);
    }
}
