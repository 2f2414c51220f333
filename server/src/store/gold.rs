//! Gold queries and the ex-ante filter (the paper's expert validation set): expert answers on
//! some queries, each annotator's record on them, and `labels.counted` kept in line with the
//! standing that record gives ([`crate::crowd::gold`] has the rules): labels of annotators who
//! have not qualified yet, or are flagged, are kept but count toward no overlap, export or
//! training set.

use std::collections::{HashMap, HashSet};

use app::wire::{AnnotatorQuality, GoldItem, QualityReport, QualitySettings};
use sea_orm::{
    ActiveValue::Set, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait,
    PaginatorTrait, QueryFilter, QueryOrder, QuerySelect, Statement,
};
use serde_json::Value;

use super::entities::{gold_answer, label, project, user};
use super::{StoreError, StoreResult, datasets, labels, ph, projects, queries};
use crate::crowd::gold::{self, Record, Standing};
use crate::{feedback, now_ms};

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
    super::lock_project(&txn, p.id, super::ProjectLock::Exclusive).await?;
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
    // A new gold set judges everyone anew.
    refresh_counted(&txn, p, None).await?;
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

/// Every annotator of the project against the gold set.
pub async fn report(db: &impl ConnectionTrait, p: &project::Model) -> StoreResult<QualityReport> {
    let rows = labels::rows(db, p.id, None).await?;
    report_on(db, p, &rows).await
}

/// The report for the annotators of `rows` (all of the project's labels, or one annotator's)
/// and everyone with a gold record.
pub(super) async fn report_on(
    db: &impl ConnectionTrait,
    p: &project::Model,
    rows: &[labels::LabelRow],
) -> StoreResult<QualityReport> {
    let settings = projects::quality(p);
    let gold_queries = count(db, p.id).await?;
    let only = match rows {
        [first, rest @ ..] if rest.iter().all(|r| r.label.user_id == first.label.user_id) => {
            Some(first.label.user_id)
        }
        _ => None,
    };
    let records = records(db, p, only).await?;
    // user -> (name, labels)
    let mut per: HashMap<i32, (String, usize)> = HashMap::new();
    for r in rows {
        per.entry(r.label.user_id)
            .or_insert_with(|| (r.annotator.clone(), 0))
            .1 += 1;
    }
    let missing: Vec<i32> = records
        .keys()
        .filter(|u| !per.contains_key(u))
        .copied()
        .collect();
    if !missing.is_empty() {
        for u in user::Entity::find()
            .filter(user::Column::Id.is_in(missing))
            .all(db)
            .await?
        {
            per.insert(u.id, (u.name, 0));
        }
    }
    let mut annotators: Vec<AnnotatorQuality> = per
        .into_iter()
        .map(|(user_id, (name, labels))| {
            let record = records.get(&user_id).copied().unwrap_or_default();
            let st = Standing::of(record, &settings, gold_queries);
            AnnotatorQuality {
                user_id,
                name,
                labels,
                gold_answered: record.answered,
                gold_correct: record.correct,
                accuracy: record.accuracy(),
                flagged: st.flagged,
                paused: st.paused,
                qualified: st.qualified,
                counted: st.counts(),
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
        gold_queries,
        annotators,
        accuracy_all,
        accuracy_kept,
    })
}

/// How many gold queries the project has.
pub async fn count(db: &impl ConnectionTrait, project_id: i32) -> StoreResult<usize> {
    Ok(gold_answer::Entity::find()
        .filter(gold_answer::Column::ProjectId.eq(project_id))
        .count(db)
        .await? as usize)
}

/// The gold records of the project's annotators (of one, if given): each answer to a gold query
/// scored against the expert's, each gold query skipped while it was gold a miss (a skip
/// records its time in `leased_at`). Walks the gold set (small), not
/// the labels: from each gold answer to its labels and skips (CROSS JOIN keeps that order in
/// SQLite), so it is cheap enough for every label submission.
pub async fn records(
    db: &impl ConnectionTrait,
    p: &project::Model,
    only_user: Option<i32>,
) -> StoreResult<HashMap<i32, Record>> {
    let backend = db.get_database_backend();
    let (p1, p2) = (ph(backend, 1), ph(backend, 2));
    let (label_user, skip_user) = if only_user.is_some() {
        (
            format!("AND l.user_id = {p2}"),
            format!("AND a.user_id = {p2}"),
        )
    } else {
        (String::new(), String::new())
    };
    let sql = format!(
        "SELECT l.user_id AS user_id, g.label AS gold, l.value AS answer \
         FROM gold_answers g CROSS JOIN labels l \
         WHERE g.project_id = {p1} AND l.query_id = g.query_id {label_user} \
         UNION ALL \
         SELECT a.user_id AS user_id, g.label AS gold, NULL AS answer \
         FROM gold_answers g CROSS JOIN assignments a \
         WHERE g.project_id = {p1} AND a.query_id = g.query_id AND a.status = '{SKIPPED}' \
         AND a.leased_at >= g.created_at {skip_user}",
        SKIPPED = queries::SKIPPED,
    );
    let mut values: Vec<sea_orm::Value> = vec![p.id.into()];
    if let Some(u) = only_user {
        values.push(u.into());
    }
    let kind = projects::feedback_type(p);
    let mut out: HashMap<i32, Record> = HashMap::new();
    for r in db
        .query_all_raw(Statement::from_sql_and_values(backend, sql, values))
        .await?
    {
        let user_id: i32 = r.try_get("", "user_id")?;
        let answer: Option<String> = r.try_get("", "answer")?;
        let score = match answer {
            // A skipped gold query is a miss: skipping must not dodge the check.
            None => Some(0.0),
            Some(a) => {
                let gold: String = r.try_get("", "gold")?;
                let (a, g) = (
                    serde_json::from_str::<Value>(&a).unwrap_or(Value::Null),
                    serde_json::from_str::<Value>(&gold).unwrap_or(Value::Null),
                );
                gold::score(kind, &a, &g)
            }
        };
        if let Some(s) = score {
            out.entry(user_id).or_default().add(s);
        }
    }
    Ok(out)
}

/// What judges `p`'s annotators (one, if given): the settings, the size of the gold set and
/// their records (none to read without gold).
async fn judging(
    db: &impl ConnectionTrait,
    p: &project::Model,
    only_user: Option<i32>,
) -> StoreResult<(QualitySettings, usize, HashMap<i32, Record>)> {
    let gold_queries = count(db, p.id).await?;
    let records = if gold_queries == 0 {
        HashMap::new()
    } else {
        records(db, p, only_user).await?
    };
    Ok((projects::quality(p), gold_queries, records))
}

/// Where `user_id` stands on `p`'s gold set.
pub async fn standing(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
) -> StoreResult<Standing> {
    let gold_queries = count(db, p.id).await?;
    standing_given(db, p, user_id, gold_queries).await
}

/// [`standing`] when the project's gold count was read already (in the same transaction).
pub async fn standing_given(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    gold_queries: usize,
) -> StoreResult<Standing> {
    let record = if gold_queries == 0 {
        Record::default()
    } else {
        records(db, p, Some(user_id))
            .await?
            .remove(&user_id)
            .unwrap_or_default()
    };
    Ok(Standing::of(record, &projects::quality(p), gold_queries))
}

/// [`refresh_counted`] for `user_id` from a hot-path transaction that holds project `p` as
/// `how`: `Some(changed)`, or `None` when the transaction must start over holding the project
/// alone ([`super::ProjectLock::Exclusive`]) first. That is when, side by side (PostgreSQL),
/// the annotator's standing no longer matches their labels: which labels count changes the
/// overlap of every query they labelled, which other transactions are reading. A standing
/// changes rarely (once on qualifying, on a flag).
pub async fn refresh_as(
    txn: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    how: super::ProjectLock,
) -> StoreResult<Option<bool>> {
    if how == super::ProjectLock::Shared && super::locks_rows(txn) {
        // Nothing to bring in line is the common case: no second pass over their labels.
        return Ok((!refresh_needed(txn, p, user_id).await?).then_some(false));
    }
    Ok(Some(refresh_counted(txn, p, Some(user_id)).await?))
}

/// Whether [`refresh_counted`] for `user_id` would change anything now.
async fn refresh_needed(
    txn: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
) -> StoreResult<bool> {
    let standing = standing(txn, p, user_id).await?;
    let backend = txn.get_database_backend();
    let mismatched = format!(
        "SELECT 1 AS x FROM labels WHERE project_id = {p1} AND user_id = {p2} \
         AND counted <> {p3} LIMIT 1",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
    );
    let counts = i32::from(standing.counts());
    if txn
        .query_one_raw(Statement::from_sql_and_values(
            backend,
            mismatched,
            [p.id.into(), user_id.into(), counts.into()],
        ))
        .await?
        .is_some()
    {
        return Ok(true);
    }
    if !standing.flagged {
        return Ok(false);
    }
    let leased = format!(
        "SELECT 1 AS x FROM assignments a WHERE a.user_id = {p1} \
         AND a.status = '{LEASED}' AND a.expires_at > {p2} \
         AND a.query_id IN (SELECT q.id FROM queries q WHERE q.project_id = {p3} AND {ORDINARY}) \
         LIMIT 1",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
        LEASED = queries::LEASED,
        ORDINARY = queries::ORDINARY,
    );
    Ok(txn
        .query_one_raw(Statement::from_sql_and_values(
            backend,
            leased,
            [user_id.into(), now_ms().into(), p.id.into()],
        ))
        .await?
        .is_some())
}

/// Brings `labels.counted` of the annotators' labels in `p` (one annotator, if given) in line
/// with their standing, and the project's complete-query counter with it; flagged annotators'
/// ordinary leases end. Returns whether anything changed: queries may then be open again
/// before a cached frontier
/// (`AppState::reset_open_from`). Called in the writing transaction after whatever can change a
/// standing: a gold label, a skip or withdrawal, a change to the gold set or the settings.
pub async fn refresh_counted(
    txn: &impl ConnectionTrait,
    p: &project::Model,
    only_user: Option<i32>,
) -> StoreResult<bool> {
    let (settings, gold_queries, records) = judging(txn, p, only_user).await?;
    let users: Vec<i32> = match only_user {
        Some(u) => vec![u],
        None => {
            label::Entity::find()
                .select_only()
                .column(label::Column::UserId)
                .distinct()
                .filter(label::Column::ProjectId.eq(p.id))
                .into_tuple()
                .all(txn)
                .await?
        }
    };
    let backend = txn.get_database_backend();
    let sql = format!(
        "UPDATE labels SET counted = {p1} WHERE project_id = {p2} AND user_id = {p3} \
         AND counted <> {p1}",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
    );
    // A flagged annotator gets no more ordinary queries: the ones they hold go back at once.
    let release = format!(
        "UPDATE assignments SET expires_at = {p1} WHERE user_id = {p2} \
         AND status = '{LEASED}' AND expires_at > {p1} \
         AND query_id IN (SELECT q.id FROM queries q WHERE q.project_id = {p3} AND {ORDINARY})",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
        LEASED = queries::LEASED,
        ORDINARY = queries::ORDINARY,
    );
    let now = now_ms();
    let mut changed = 0;
    for u in users {
        let record = records.get(&u).copied().unwrap_or_default();
        let standing = Standing::of(record, &settings, gold_queries);
        let counts = i32::from(standing.counts());
        changed += txn
            .execute_raw(Statement::from_sql_and_values(
                backend,
                sql.clone(),
                [counts.into(), p.id.into(), u.into()],
            ))
            .await?
            .rows_affected();
        if standing.flagged {
            changed += txn
                .execute_raw(Statement::from_sql_and_values(
                    backend,
                    release.clone(),
                    [now.into(), u.into(), p.id.into()],
                ))
                .await?
                .rows_affected();
        }
    }
    if changed > 0 {
        labels::recount_complete(txn, p.id).await?;
    }
    Ok(changed > 0)
}

/// The labels that count (exports, training): those of annotators who have qualified on gold
/// and are not flagged.
pub async fn usable_rows(
    db: &impl ConnectionTrait,
    p: &project::Model,
) -> StoreResult<Vec<labels::LabelRow>> {
    let mut rows = labels::rows(db, p.id, None).await?;
    let counted: HashSet<i32> = report_on(db, p, &rows)
        .await?
        .annotators
        .into_iter()
        .filter(|a| a.counted)
        .map(|a| a.user_id)
        .collect();
    rows.retain(|r| counted.contains(&r.label.user_id));
    Ok(rows)
}
