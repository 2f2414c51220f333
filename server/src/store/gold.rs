//! Gold queries and the ex-ante filter (the paper's expert validation set): expert answers on
//! some queries, each annotator's accuracy on them, and who falls under the project's threshold
//! (flagged; optionally paused; their labels kept but left out of exports and training).

use std::collections::{HashMap, HashSet};

use app::wire::{AnnotatorQuality, FeedbackType, GoldItem, QualityReport};
use sea_orm::{
    ActiveValue::Set, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait, QueryFilter,
    QueryOrder,
};
use serde_json::Value;

use super::entities::{gold_answer, project};
use super::{StoreError, StoreResult, datasets, labels, projects, queries};
use crate::{crowd, feedback, now_ms};

/// Stores or replaces the expert answers named (a `null` label removes a query from the gold
/// set), validated like any label of the project. All or nothing.
pub async fn put(
    db: &DatabaseConnection,
    p: &project::Model,
    items: Vec<GoldItem>,
    by: i32,
) -> StoreResult<usize> {
    let kind = projects::feedback_type(p);
    let config = projects::feedback_config(p);
    let d = datasets::by_id(db, p.dataset_id).await?;
    let txn = super::begin_write(db).await?;
    super::lock_project(&txn, p.id).await?;
    let mut stored = 0;
    for (i, item) in items.into_iter().enumerate() {
        let q = queries::in_project(&txn, p, item.query_id, &format!("gold[{i}]")).await?;
        gold_answer::Entity::delete_many()
            .filter(gold_answer::Column::QueryId.eq(q.id))
            .exec(&txn)
            .await?;
        if item.label.is_null() {
            continue;
        }
        let ctx = feedback::LabelContext::for_query(&config, &q, &d);
        let value = feedback::normalize(kind, &ctx, &item.label)
            .map_err(|e| StoreError::Invalid(format!("gold[{i}].label: {e}")))?;
        gold_answer::Entity::insert(gold_answer::ActiveModel {
            project_id: Set(p.id),
            query_id: Set(q.id),
            label: Set(value.to_string()),
            created_by: Set(by),
            created_at: Set(now_ms()),
            ..Default::default()
        })
        .exec(&txn)
        .await?;
        stored += 1;
    }
    txn.commit().await?;
    Ok(stored)
}

/// The project's gold answers by query.
pub async fn answers(
    db: &impl ConnectionTrait,
    project_id: i32,
) -> StoreResult<HashMap<i32, Value>> {
    let rows = gold_answer::Entity::find()
        .filter(gold_answer::Column::ProjectId.eq(project_id))
        .order_by_asc(gold_answer::Column::QueryId)
        .all(db)
        .await?;
    Ok(rows
        .into_iter()
        .filter_map(|r| Some((r.query_id, serde_json::from_str(&r.label).ok()?)))
        .collect())
}

pub async fn is_gold(db: &impl ConnectionTrait, query_id: i32) -> StoreResult<bool> {
    Ok(gold_answer::Entity::find()
        .filter(gold_answer::Column::QueryId.eq(query_id))
        .one(db)
        .await?
        .is_some())
}

/// How right `answer` is against `gold`, in `0..=1`: categorical types compare categories
/// (ties are a category of their own, so "equal" is right only where the expert said equal;
/// attribute labels score the share of attributes right); key points and boxes score the F1 of
/// matches (a key step within 2 steps; a box of the same frame and class with IoU ≥ 0.5).
pub fn score(kind: FeedbackType, answer: &Value, gold: &Value) -> Option<f64> {
    match kind {
        FeedbackType::Comparative | FeedbackType::Attribute | FeedbackType::Evaluative => {
            let (a, g) = (
                crowd::categories(kind, answer)?,
                crowd::categories(kind, gold)?,
            );
            if a.len() != g.len() || g.is_empty() {
                return None;
            }
            Some(a.iter().zip(&g).filter(|(x, y)| x == y).count() as f64 / g.len() as f64)
        }
        FeedbackType::Keypoint => {
            let steps = |v: &Value| -> Option<Vec<i64>> {
                v.as_array()?.iter().map(Value::as_i64).collect()
            };
            let (a, g) = (steps(answer)?, steps(gold)?);
            Some(f1(a.len(), g.len(), |used| {
                let mut used_g = vec![false; g.len()];
                let mut hits = 0;
                for x in &a {
                    if let Some(j) = (0..g.len()).find(|&j| !used_g[j] && (g[j] - x).abs() <= 2) {
                        used_g[j] = true;
                        hits += 1;
                    }
                }
                *used = hits;
            }))
        }
        FeedbackType::Visual => {
            let boxes = |v: &Value| -> Option<Vec<(i64, String, [f64; 4])>> {
                v.as_array()?
                    .iter()
                    .map(|b| {
                        let r = b.get("box")?.as_array()?;
                        let c = |i: usize| r.get(i).and_then(Value::as_f64);
                        Some((
                            b.get("t")?.as_i64()?,
                            b.get("class")?.as_str()?.to_owned(),
                            [c(0)?, c(1)?, c(2)?, c(3)?],
                        ))
                    })
                    .collect()
            };
            let (a, g) = (boxes(answer)?, boxes(gold)?);
            Some(f1(a.len(), g.len(), |used| {
                let mut used_g = vec![false; g.len()];
                let mut hits = 0;
                for (t, c, b) in &a {
                    if let Some(j) = (0..g.len()).find(|&j| {
                        !used_g[j] && g[j].0 == *t && g[j].1 == *c && iou(b, &g[j].2) >= 0.5
                    }) {
                        used_g[j] = true;
                        hits += 1;
                    }
                }
                *used = hits;
            }))
        }
    }
}

fn f1(answered: usize, expected: usize, count_hits: impl FnOnce(&mut usize)) -> f64 {
    if answered == 0 && expected == 0 {
        return 1.0;
    }
    let mut hits = 0;
    count_hits(&mut hits);
    2.0 * hits as f64 / (answered + expected) as f64
}

fn iou(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
    let inter = w * h;
    let union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter;
    if union > 0.0 { inter / union } else { 0.0 }
}

/// Every annotator of the project against the gold set.
pub async fn report(db: &impl ConnectionTrait, p: &project::Model) -> StoreResult<QualityReport> {
    let rows = labels::rows(db, p.id, None).await?;
    report_on(db, p, &rows).await
}

/// The report over `rows` (all of the project's labels, or one annotator's).
pub(super) async fn report_on(
    db: &impl ConnectionTrait,
    p: &project::Model,
    rows: &[labels::LabelRow],
) -> StoreResult<QualityReport> {
    let settings = projects::quality(p);
    let kind = projects::feedback_type(p);
    let gold = answers(db, p.id).await?;
    // user -> (name, labels, gold answered, correct)
    let mut per: HashMap<i32, (String, usize, usize, f64)> = HashMap::new();
    for r in rows {
        let e = per
            .entry(r.label.user_id)
            .or_insert_with(|| (r.annotator.clone(), 0, 0, 0.0));
        e.1 += 1;
        if let Some(g) = gold.get(&r.query.id) {
            let answer: Value = serde_json::from_str(&r.label.value).unwrap_or(Value::Null);
            if let Some(s) = score(kind, &answer, g) {
                e.2 += 1;
                e.3 += s;
            }
        }
    }
    let mut annotators: Vec<AnnotatorQuality> = per
        .into_iter()
        .map(|(user_id, (name, labels, answered, correct))| {
            let accuracy = (answered > 0).then(|| correct / answered as f64);
            let flagged = answered >= settings.min_gold as usize
                && accuracy.is_some_and(|a| a < settings.accuracy_threshold);
            AnnotatorQuality {
                user_id,
                name,
                labels,
                gold_answered: answered,
                gold_correct: correct,
                accuracy,
                flagged,
                paused: flagged && settings.pause_below,
            }
        })
        .collect();
    annotators.sort_by(|a, b| a.name.cmp(&b.name));
    let share = |keep: &dyn Fn(&AnnotatorQuality) -> bool| {
        let (c, n) = annotators
            .iter()
            .filter(|a| keep(a))
            .fold((0.0, 0usize), |(c, n), a| {
                (c + a.gold_correct, n + a.gold_answered)
            });
        (n > 0).then(|| c / n as f64)
    };
    let (accuracy_all, accuracy_kept) = (share(&|_| true), share(&|a| !a.flagged));
    Ok(QualityReport {
        settings,
        gold_queries: gold.len(),
        annotators,
        accuracy_all,
        accuracy_kept,
    })
}

/// The labels that count (exports, training): those of unflagged annotators.
pub async fn usable_rows(
    db: &impl ConnectionTrait,
    p: &project::Model,
) -> StoreResult<Vec<labels::LabelRow>> {
    let mut rows = labels::rows(db, p.id, None).await?;
    let flagged: HashSet<i32> = report_on(db, p, &rows)
        .await?
        .annotators
        .into_iter()
        .filter(|a| a.flagged)
        .map(|a| a.user_id)
        .collect();
    rows.retain(|r| !flagged.contains(&r.label.user_id));
    Ok(rows)
}

/// Whether `user_id` is paused in `p`; on every `next`, so only their own labels are read.
pub async fn is_paused(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
) -> StoreResult<bool> {
    if !projects::quality(p).pause_below {
        return Ok(false);
    }
    let mine = labels::rows(db, p.id, Some(user_id)).await?;
    Ok(report_on(db, p, &mine)
        .await?
        .annotators
        .iter()
        .any(|a| a.user_id == user_id && a.paused))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn scores_handle_ties_attributes_keys_and_boxes() {
        let c = FeedbackType::Comparative;
        assert_eq!(score(c, &json!([1, 0]), &json!([1, 0])), Some(1.0));
        assert_eq!(
            score(c, &json!([0.5, 0.5]), &json!([1, 0])),
            Some(0.0),
            "a tie is not a side"
        );
        assert_eq!(score(c, &json!([0.5, 0.5]), &json!([0.5, 0.5])), Some(1.0));
        let a = FeedbackType::Attribute;
        assert_eq!(
            score(a, &json!([[1, 0], [0, 1]]), &json!([[1, 0], [1, 0]])),
            Some(0.5)
        );
        assert_eq!(
            score(FeedbackType::Evaluative, &json!(2), &json!(1)),
            Some(0.0)
        );
        let k = FeedbackType::Keypoint;
        assert_eq!(score(k, &json!([3, 20]), &json!([4, 40])), Some(0.5));
        assert_eq!(score(k, &json!([]), &json!([])), Some(1.0));
        let v = FeedbackType::Visual;
        let b =
            |x0: f64, class: &str| json!({"t": 1, "class": class, "box": [x0, 0.0, x0 + 4.0, 4.0]});
        assert_eq!(
            score(v, &json!([b(0.0, "a")]), &json!([b(0.5, "a")])),
            Some(1.0)
        );
        assert_eq!(
            score(v, &json!([b(0.0, "a")]), &json!([b(3.0, "a")])),
            Some(0.0)
        );
        assert_eq!(
            score(v, &json!([b(0.0, "b")]), &json!([b(0.0, "a")])),
            Some(0.0)
        );
    }
}
