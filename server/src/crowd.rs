//! Crowd quality: agreement between annotators (percent agreement, Cohen's, Fleiss' kappa,
//! Krippendorff's alpha) and aggregation of several labels per query (majority vote, Dawid–Skene),
//! on labels reduced to categories. Pure functions over counts, so they are tested against
//! published worked examples.

pub mod aggregate;
pub mod agreement;
pub mod gold;
pub mod handles;

use std::collections::BTreeMap;

use serde_json::Value;

use app::wire::{Agreement, AnnotatorAgreement, FeedbackType, PairAgreement};

/// Comparative answers as categories: 0 left better, 1 equal, 2 right better. A fine-grained
/// label `(a, 1 − a)` counts as equal when `|a − 0.5| < 0.1`, else as the side it leans to.
pub const COMPARATIVE_CATEGORIES: [&str; 3] = ["left", "equal", "right"];

fn pair_category(v: &Value) -> Option<usize> {
    let a = v.get(0)?.as_f64()?;
    let b = v.get(1)?.as_f64()?;
    let d = a - b;
    Some(if d.abs() < 0.2 {
        1
    } else if d > 0.0 {
        0
    } else {
        2
    })
}

/// The categories of a stored label, one per rated item: a comparative label is one item, an
/// attribute label one per attribute, an evaluative label its rating. `None` for keypoint and
/// visual labels, which are not categorical.
pub fn categories(kind: FeedbackType, label: &Value) -> Option<Vec<usize>> {
    match kind {
        FeedbackType::Comparative => pair_category(label).map(|c| vec![c]),
        FeedbackType::Attribute => label.as_array()?.iter().map(pair_category).collect(),
        FeedbackType::Evaluative => usize::try_from(label.as_u64()?).ok().map(|c| vec![c]),
        FeedbackType::Keypoint | FeedbackType::Visual => None,
    }
}

/// Agreement of a project's labels: `(query, annotator, label)`; `category_names` names the
/// categories (the rating levels for evaluative feedback).
pub fn summarize(
    kind: FeedbackType,
    category_names: Vec<String>,
    labels: &[(i32, String, Value)],
) -> Agreement {
    let k = category_names.len();
    let mut out = Agreement {
        categories: category_names,
        labels: labels.len(),
        ..Default::default()
    };
    // unit (query, sub-item) -> annotator -> category
    let mut units: BTreeMap<(i32, usize), BTreeMap<&str, usize>> = BTreeMap::new();
    for (query, who, value) in labels {
        let Some(cats) = categories(kind, value) else {
            out.note = Some(format!(
                "{kind:?} labels are not categorical: no agreement statistics"
            ));
            return out;
        };
        for (j, c) in cats.into_iter().enumerate().filter(|(_, c)| *c < k) {
            units
                .entry((*query, j))
                .or_default()
                .insert(who.as_str(), c);
        }
    }
    let counts: Vec<Vec<usize>> = units
        .values()
        .map(|answers| {
            let mut c = vec![0; k];
            answers.values().for_each(|&x| c[x] += 1);
            c
        })
        .collect();
    out.units = counts
        .iter()
        .filter(|c| c.iter().sum::<usize>() >= 2)
        .count();
    out.distribution = (0..k).map(|c| counts.iter().map(|u| u[c]).sum()).collect();
    out.percent_agreement = agreement::percent_agreement(&counts);
    out.fleiss_kappa = agreement::fleiss_kappa(&counts);
    out.krippendorff_alpha = agreement::krippendorff_alpha(&counts);

    let names: Vec<&str> = {
        let mut n: Vec<&str> = labels.iter().map(|(_, w, _)| w.as_str()).collect();
        n.sort_unstable();
        n.dedup();
        n
    };
    for (i, a) in names.iter().enumerate() {
        for b in &names[i + 1..] {
            let (mut xa, mut xb) = (Vec::new(), Vec::new());
            for answers in units.values() {
                if let (Some(&x), Some(&y)) = (answers.get(a), answers.get(b)) {
                    xa.push(x);
                    xb.push(y);
                }
            }
            if xa.is_empty() {
                continue;
            }
            let same = xa.iter().zip(&xb).filter(|(x, y)| x == y).count();
            out.pairs.push(PairAgreement {
                a: a.to_string(),
                b: b.to_string(),
                shared: xa.len(),
                agreement: Some(same as f64 / xa.len() as f64),
                cohen_kappa: agreement::cohen_kappa(&xa, &xb, k),
            });
        }
    }

    let index: BTreeMap<&str, usize> = names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    let votes: Vec<aggregate::Vote> = units
        .values()
        .enumerate()
        .flat_map(|(item, answers)| {
            let index = &index;
            answers.iter().map(move |(w, &category)| aggregate::Vote {
                item,
                worker: index[w],
                category,
            })
        })
        .collect();
    let fit = (k > 0).then(|| aggregate::dawid_skene(&votes, units.len(), names.len(), k, 50));
    for (w, name) in names.iter().enumerate() {
        let (mut answers, mut agreed, mut comparable) = (0usize, 0usize, 0usize);
        for (unit, all) in units.values().zip(&counts) {
            let Some(&mine) = unit.get(name) else {
                continue;
            };
            answers += 1;
            let mut others = all.clone();
            others[mine] -= 1;
            if let Some(m) = aggregate::majority(&others) {
                comparable += 1;
                agreed += usize::from(m == mine);
            }
        }
        out.annotators.push(AnnotatorAgreement {
            name: name.to_string(),
            answers,
            with_others_majority: (comparable > 0).then(|| agreed as f64 / comparable as f64),
            dawid_skene_accuracy: fit.as_ref().and_then(|f| f.accuracy(w)),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_project_summary_counts_pairs_and_annotators() {
        let l = |q: i32, w: &str, v: Value| (q, w.to_string(), v);
        let (left, right, equal) = (json!([1, 0]), json!([0, 1]), json!([0.5, 0.5]));
        let mut labels = Vec::new();
        for (q, ab, c) in [
            (1, &left, &right),
            (2, &right, &left),
            (3, &left, &right),
            (4, &equal, &equal),
        ] {
            labels.push(l(q, "a", ab.clone()));
            labels.push(l(q, "b", ab.clone()));
            labels.push(l(q, "c", c.clone()));
        }
        labels.push(l(5, "a", left.clone()));
        let cats = COMPARATIVE_CATEGORIES.map(String::from).to_vec();
        let s = summarize(FeedbackType::Comparative, cats, &labels);
        assert_eq!((s.labels, s.units), (13, 4));
        assert_eq!(s.distribution, vec![6, 3, 4]);
        assert_eq!(s.percent_agreement, Some(0.5));
        let ab = s.pairs.iter().find(|p| p.a == "a" && p.b == "b").unwrap();
        assert_eq!((ab.shared, ab.cohen_kappa), (4, Some(1.0)));
        let ac = s.pairs.iter().find(|p| p.a == "a" && p.b == "c").unwrap();
        assert!(ac.cohen_kappa.unwrap() < 0.0, "{ac:?}");
        let c = s.annotators.iter().find(|x| x.name == "c").unwrap();
        assert_eq!(c.with_others_majority, Some(0.25));
        let a = s.annotators.iter().find(|x| x.name == "a").unwrap();
        assert_eq!((a.answers, a.with_others_majority), (5, Some(1.0)));
        let keys = summarize(FeedbackType::Keypoint, vec![], &[l(1, "a", json!([1]))]);
        assert!(keys.note.is_some() && keys.fleiss_kappa.is_none());
    }

    #[test]
    fn labels_become_categories() {
        let c = |k, v| categories(k, &v);
        assert_eq!(
            c(FeedbackType::Comparative, json!([1.0, 0.0])),
            Some(vec![0])
        );
        assert_eq!(
            c(FeedbackType::Comparative, json!([0.5, 0.5])),
            Some(vec![1])
        );
        assert_eq!(
            c(FeedbackType::Comparative, json!([0.3, 0.7])),
            Some(vec![2])
        );
        assert_eq!(
            c(FeedbackType::Comparative, json!([0.55, 0.45])),
            Some(vec![1])
        );
        assert_eq!(
            c(FeedbackType::Attribute, json!([[1, 0], [0.5, 0.5], [0, 1]])),
            Some(vec![0, 1, 2])
        );
        assert_eq!(c(FeedbackType::Evaluative, json!(2)), Some(vec![2]));
        assert_eq!(c(FeedbackType::Keypoint, json!([3, 4])), None);
    }
}
