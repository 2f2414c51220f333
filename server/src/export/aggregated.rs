//! Aggregated JSONL: one line per query instead of one per label, the answers of several
//! annotators combined by majority vote or by Dawid–Skene (`crowd::aggregate`). Categorical
//! feedback only (comparative, attribute, evaluative).

use std::collections::BTreeMap;

use app::wire::FeedbackType;
use serde_json::{Value, json};

use crate::crowd::{self, aggregate};
use crate::store::labels::LabelRow;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Majority,
    DawidSkene,
}

impl Method {
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "majority" => Ok(Method::Majority),
            "dawid-skene" => Ok(Method::DawidSkene),
            other => Err(format!(
                "aggregate: `{other}` is not one of majority, dawid-skene"
            )),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Method::Majority => "majority",
            Method::DawidSkene => "dawid-skene",
        }
    }
}

/// A comparative category back in the standardized encoding.
fn pair(c: usize) -> Value {
    match c {
        0 => json!([1.0, 0.0]),
        2 => json!([0.0, 1.0]),
        _ => json!([0.5, 0.5]),
    }
}

/// The combined answer of one unit, and the share of its votes that agree with it.
fn combine(method: Method, counts: &[usize], posterior: Option<&[f64]>) -> (usize, f64) {
    let n: usize = counts.iter().sum::<usize>().max(1);
    let chosen = match (method, posterior) {
        (Method::DawidSkene, Some(p)) => p
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |(c, _)| c),
        // A tie in a head count has no majority: the middle category (equal, or the median
        // rating) is the honest summary of a split vote.
        _ => aggregate::majority(counts).unwrap_or_else(|| {
            let mut seen = 0;
            let half = n.div_ceil(2);
            counts
                .iter()
                .position(|&c| {
                    seen += c;
                    seen >= half
                })
                .unwrap_or(0)
        }),
    };
    (
        chosen,
        counts.get(chosen).copied().unwrap_or(0) as f64 / n as f64,
    )
}

/// The aggregated lines, in query order; `categories` is the number of categories (3 for
/// pairs, the rating levels for evaluative feedback).
pub fn write(
    kind: FeedbackType,
    categories: usize,
    method: Method,
    rows: &[LabelRow],
) -> Result<String, String> {
    if !matches!(
        kind,
        FeedbackType::Comparative | FeedbackType::Attribute | FeedbackType::Evaluative
    ) {
        return Err(format!(
            "{kind:?} labels cannot be aggregated; export them raw"
        ));
    }
    // (query, sub-item) -> counts; plus what each line needs to describe its query.
    let mut units: BTreeMap<(i32, usize), Vec<usize>> = BTreeMap::new();
    let mut queries: BTreeMap<i32, (&LabelRow, usize)> = BTreeMap::new();
    let mut workers: BTreeMap<i32, usize> = BTreeMap::new();
    let mut votes = Vec::new();
    let mut unit_index: BTreeMap<(i32, usize), usize> = BTreeMap::new();
    for r in rows {
        let v: Value = serde_json::from_str(&r.label.value).unwrap_or(Value::Null);
        let Some(cats) = crowd::categories(kind, &v) else {
            continue;
        };
        let next_worker = workers.len();
        let w = *workers.entry(r.label.user_id).or_insert(next_worker);
        let e = queries.entry(r.query.id).or_insert((r, 0));
        e.1 += 1;
        for (j, c) in cats
            .into_iter()
            .enumerate()
            .filter(|(_, c)| *c < categories)
        {
            units
                .entry((r.query.id, j))
                .or_insert_with(|| vec![0; categories])[c] += 1;
            let next_unit = unit_index.len();
            let item = *unit_index.entry((r.query.id, j)).or_insert(next_unit);
            votes.push(aggregate::Vote {
                item,
                worker: w,
                category: c,
            });
        }
    }
    let fit = (method == Method::DawidSkene)
        .then(|| aggregate::dawid_skene(&votes, unit_index.len(), workers.len(), categories, 50));
    let mut out = String::new();
    for (qid, (row, n_votes)) in &queries {
        let mut chosen = Vec::new();
        let mut support = f64::INFINITY;
        for ((_, _), counts) in units.range((*qid, 0)..(*qid, usize::MAX)) {
            let j = chosen.len();
            let post = fit
                .as_ref()
                .and_then(|f| f.posteriors.get(unit_index[&(*qid, j)]))
                .map(Vec::as_slice);
            let (c, share) = combine(method, counts, post);
            chosen.push(c);
            support = support.min(share);
        }
        let label = match kind {
            FeedbackType::Comparative => chosen.first().map_or(Value::Null, |&c| pair(c)),
            FeedbackType::Attribute => Value::Array(chosen.iter().map(|&c| pair(c)).collect()),
            _ => chosen.first().map_or(Value::Null, |&c| json!(c)),
        };
        let mut line = json!({
            "feedback": kind.as_str(),
            "query": qid,
            "start_0": row.query.start_0,
            "length": row.query.length,
            "label": label,
            "votes": n_votes,
            "agreement": (support * 1000.0).round() / 1000.0,
            "aggregate": method.name(),
        });
        if row.query.arity != 1 {
            line["start_1"] = json!(row.query.start_1);
        }
        out.push_str(&line.to_string());
        out.push('\n');
    }
    Ok(out)
}
