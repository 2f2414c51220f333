//! Labels: one row each, written in a transaction; retries (same idempotency key, or the same
//! annotator and query) return the stored label instead of adding one. Also the rows exports
//! read and the JSONL import.

use super::entities::{label, project, query, user};
use super::{StoreError, StoreResult, ph, queries};
use crate::{now_ms, rfc3339};
use app::wire::{FeedbackType, LabelInfo};
use sea_orm::{
    ActiveModelTrait, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait, QueryFilter,
    QueryOrder, Set, Statement,
};

/// A validated idempotency key: 1-128 visible ASCII characters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IdempotencyKey(String);

impl IdempotencyKey {
    pub fn parse(s: &str) -> Result<Self, String> {
        if s.is_empty() || s.len() > 128 || !s.bytes().all(|b| b.is_ascii_graphic()) {
            return Err("idempotency key must be 1 to 128 visible ASCII characters".into());
        }
        Ok(IdempotencyKey(s.to_owned()))
    }
}

pub fn info(l: &label::Model, annotator: &str, created: bool) -> LabelInfo {
    LabelInfo {
        id: l.id,
        query_id: l.query_id,
        project_id: l.project_id,
        annotator: annotator.to_owned(),
        feedback_type: FeedbackType::parse(&l.feedback_type).unwrap_or(FeedbackType::Comparative),
        label: serde_json::from_str(&l.value).unwrap_or(serde_json::Value::Null),
        created_at: rfc3339(l.created_at),
        created,
    }
}

/// What [`submit`] did.
pub struct Submitted {
    pub label: label::Model,
    /// Stored now (not the answer to a retry).
    pub created: bool,
    /// The label changed its annotator's standing so that queries may be open again before a
    /// cached frontier (`AppState::reset_open_from`).
    pub reopened: bool,
}

/// Stores a normalized crowd label, under the crowd rules: only to a query handed to the
/// annotator (leased to them now, or within one more lease period after the lease ran out, so
/// slow work is not lost), never after skipping it, not from a paused annotator, and for an
/// ordinary query not from a flagged one nor past its overlap. A gold answer updates the
/// annotator's standing at once.
pub async fn submit(
    db: &super::Hot,
    p: &project::Model,
    q: &query::Model,
    user_id: i32,
    value: &serde_json::Value,
    key: Option<&IdempotencyKey>,
) -> StoreResult<Submitted> {
    let mut how = super::ProjectLock::Shared;
    loop {
        let txn = db.begin_write().await?;
        super::lock_project_and_query(&txn, p.id, q.id, how).await?;
        return match insert_in(&txn, p, q, user_id, value, key, now_ms(), Mode::Crowd).await {
            Ok(Inserted {
                label,
                created,
                gold,
            }) => {
                let reopened = if created && gold {
                    let Some(changed) = super::gold::refresh_as(&txn, p, user_id, how).await?
                    else {
                        txn.rollback().await?;
                        how = super::ProjectLock::Exclusive;
                        continue;
                    };
                    changed
                } else {
                    false
                };
                txn.commit().await?;
                Ok(Submitted {
                    label,
                    created,
                    reopened,
                })
            }
            Err(StoreError::Db(e)) if super::is_unique_violation(&e) => {
                // A concurrent retry won the race: answer with what it stored.
                txn.rollback().await?;
                let existing = label::Entity::find()
                    .filter(label::Column::QueryId.eq(q.id))
                    .filter(label::Column::UserId.eq(user_id))
                    .one(&db.reads())
                    .await?;
                match existing {
                    Some(label) => Ok(Submitted {
                        label,
                        created: false,
                        reopened: false,
                    }),
                    None => Err(StoreError::Conflict(
                        "this idempotency key was used for another query".into(),
                    )),
                }
            }
            Err(e) => Err(e),
        };
    }
}

/// Who a label comes from: the crowd (its rules apply) or an admin's import (labels given
/// elsewhere, stored as they are).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Crowd,
    Import,
}

struct Inserted {
    label: label::Model,
    created: bool,
    /// The query is gold.
    gold: bool,
}

#[allow(clippy::too_many_arguments)]
async fn insert_in(
    txn: &impl ConnectionTrait,
    p: &project::Model,
    q: &query::Model,
    user_id: i32,
    value: &serde_json::Value,
    key: Option<&IdempotencyKey>,
    created_at: i64,
    mode: Mode,
) -> StoreResult<Inserted> {
    let value_text = value.to_string();
    let backend = txn.get_database_backend();
    // One round trip: whether the query is gold, its counted labels, the caller's assignment
    // of it, the project's gold count (for their standing), and the caller's label of it and
    // the one under their idempotency key (a retry answers with what is stored).
    let sql = format!(
        "SELECT (SELECT COUNT(*) FROM gold_answers g WHERE g.query_id = {p1}) AS gold, \
         (SELECT COUNT(*) FROM labels l WHERE l.query_id = {p1} AND l.counted = 1) AS n, \
         (SELECT COUNT(*) FROM gold_answers g WHERE g.project_id = {p3}) AS project_gold, \
         a.status AS status, a.leased_at AS leased_at, a.expires_at AS expires_at, \
         m.id AS mine_id, m.value AS mine_value, k.id AS key_id, k.query_id AS key_query \
         FROM (SELECT 1 AS one) o \
         LEFT JOIN assignments a ON a.query_id = {p1} AND a.user_id = {p2} \
         LEFT JOIN labels m ON m.query_id = {p1} AND m.user_id = {p2} \
         LEFT JOIN labels k ON k.user_id = {p2} AND k.idempotency_key = {p4}",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
        p4 = ph(backend, 4)
    );
    let row = txn
        .query_one_raw(Statement::from_sql_and_values(
            backend,
            sql,
            [
                q.id.into(),
                user_id.into(),
                p.id.into(),
                key.map(|k| k.0.clone()).into(),
            ],
        ))
        .await?
        .ok_or_else(|| StoreError::Db(sea_orm::DbErr::RecordNotFound("query state".into())))?;
    let stored = async |id: i32| -> StoreResult<Inserted> {
        let label = label::Entity::find_by_id(id)
            .one(txn)
            .await?
            .ok_or_else(|| StoreError::Db(sea_orm::DbErr::RecordNotFound("label".into())))?;
        Ok(Inserted {
            label,
            created: false,
            gold: false,
        })
    };
    if let Some(id) = row.try_get::<Option<i32>>("", "key_id")? {
        if row.try_get::<Option<i32>>("", "key_query")? != Some(q.id) {
            return Err(StoreError::Conflict(
                "this idempotency key was used for another query".into(),
            ));
        }
        return stored(id).await;
    }
    if let Some(id) = row.try_get::<Option<i32>>("", "mine_id")? {
        let mine = row.try_get::<Option<String>>("", "mine_value")?;
        let same = mine
            .and_then(|m| serde_json::from_str::<serde_json::Value>(&m).ok())
            .as_ref()
            == Some(value);
        if same {
            return stored(id).await;
        }
        return Err(StoreError::Conflict(
            "you have already labelled this query".into(),
        ));
    }
    let gold = row.try_get::<i64>("", "gold")? > 0;
    let n = row.try_get::<i64>("", "n")?;
    let project_gold = usize::try_from(row.try_get::<i64>("", "project_gold")?).unwrap_or(0);
    let handed = match row.try_get::<Option<String>>("", "status")? {
        Some(status) => Some(Handed {
            status,
            leased_at: row.try_get::<i64>("", "leased_at")?,
            expires_at: row.try_get::<i64>("", "expires_at")?,
        }),
        None => None,
    };
    let counted = match mode {
        // Imported labels count as they come; the import judges everyone at its end.
        Mode::Import => true,
        Mode::Crowd => {
            check_handed_out(handed.as_ref(), created_at)?;
            let standing = super::gold::standing_given(txn, p, user_id, project_gold).await?;
            if standing.paused {
                return Err(StoreError::Forbidden(
                    "you are paused in this project: your accuracy on checked answers is below \
                     the project's threshold"
                        .into(),
                ));
            }
            if !gold {
                if standing.flagged {
                    return Err(StoreError::Forbidden(
                        "your accuracy on checked answers is below this project's threshold: \
                         your labels no longer count here"
                            .into(),
                    ));
                }
                // Gold queries are answered by everyone: no overlap limit.
                if n >= i64::from(p.overlap) {
                    return Err(StoreError::Conflict(
                        "this query already has all the labels it needs".into(),
                    ));
                }
            }
            standing.counts()
        }
    };
    let l = label::ActiveModel {
        query_id: Set(q.id),
        project_id: Set(p.id),
        user_id: Set(user_id),
        feedback_type: Set(p.feedback_type.clone()),
        value: Set(value_text),
        idempotency_key: Set(key.map(|k| k.0.clone())),
        created_at: Set(created_at),
        counted: Set(i32::from(counted)),
        ..Default::default()
    };
    let l = if backend == sea_orm::DbBackend::Postgres {
        // The query's row is locked, so `n` is its count of counted labels until commit.
        let completes = counted && n + 1 == i64::from(p.overlap);
        store_counted(txn, l, user_id, completes).await?
    } else {
        let l = l.insert(txn).await?;
        count_label(txn, p, q.id, user_id, 1, counted).await?;
        queries::set_assignment(
            txn,
            q.id,
            user_id,
            queries::LABELLED,
            created_at,
            created_at,
        )
        .await?;
        l
    };
    Ok(Inserted {
        label: l,
        created: true,
        gold,
    })
}

/// PostgreSQL: stores label `l`, adds it to its project's tallies (`completes`: it is the
/// counted label that gives its query all it needs, see [`count_label`]) and marks the query
/// labelled for its annotator, in one statement: three round trips were a sixth of a label's.
async fn store_counted(
    txn: &impl ConnectionTrait,
    l: label::ActiveModel,
    user_id: i32,
    completes: bool,
) -> StoreResult<label::Model> {
    use sea_orm::FromQueryResult;
    let sql = format!(
        "WITH l AS (INSERT INTO labels (query_id, project_id, user_id, feedback_type, value, \
             idempotency_key, created_at, counted) VALUES ($1, $2, $3, $4, $5, $6, $7, $8) \
             RETURNING *), \
         t AS (INSERT INTO project_tallies (project_id, shard, labels, complete) \
             VALUES ($2, $9, 1, $10) ON CONFLICT (project_id, shard) DO UPDATE SET \
             labels = project_tallies.labels + 1, \
             complete = project_tallies.complete + excluded.complete), \
         a AS (INSERT INTO assignments (query_id, user_id, status, leased_at, expires_at) \
             VALUES ($1, $3, '{LABELLED}', $7, $7) ON CONFLICT (query_id, user_id) DO UPDATE \
             SET status = excluded.status, leased_at = excluded.leased_at, \
             expires_at = excluded.expires_at) \
         SELECT * FROM l",
        LABELLED = queries::LABELLED
    );
    fn value<T>(v: &sea_orm::ActiveValue<T>) -> StoreResult<sea_orm::Value>
    where
        T: Into<sea_orm::Value> + Clone,
    {
        v.clone()
            .into_value()
            .ok_or_else(|| StoreError::Db(sea_orm::DbErr::Custom("unset label column".into())))
    }
    let values = [
        value(&l.query_id)?,
        value(&l.project_id)?,
        value(&l.user_id)?,
        value(&l.feedback_type)?,
        value(&l.value)?,
        value(&l.idempotency_key)?,
        value(&l.created_at)?,
        value(&l.counted)?,
        user_id.rem_euclid(TALLY_SHARDS).into(),
        i64::from(completes).into(),
    ];
    let row = txn
        .query_one_raw(Statement::from_sql_and_values(
            sea_orm::DbBackend::Postgres,
            sql,
            values,
        ))
        .await?
        .ok_or_else(|| StoreError::Db(sea_orm::DbErr::RecordNotFound("stored label".into())))?;
    Ok(label::Model::from_query_result(&row, "")?)
}

/// The caller's assignment of a query, as the label path reads it.
struct Handed {
    status: String,
    leased_at: i64,
    expires_at: i64,
}

/// A crowd label needs the query handed to its annotator: leased to them now, or leased within
/// one more lease period (the lease ran out while they worked), and not skipped since. Without
/// this anyone could label any query of the project: gold they have spotted, or the same
/// easy query over and over under other accounts.
fn check_handed_out(a: Option<&Handed>, now: i64) -> StoreResult<()> {
    let Some(a) = a else {
        // The messages never name the id: an annotator knows the query by its handle.
        return Err(StoreError::Forbidden(
            "this query was not handed to you: label the queries `next` gives you".into(),
        ));
    };
    match a.status.as_str() {
        queries::SKIPPED => Err(StoreError::Conflict(
            "you skipped this query: skipped queries cannot be labelled".into(),
        )),
        queries::LEASED if now > a.expires_at.saturating_add(a.expires_at - a.leased_at) => {
            Err(StoreError::Conflict(
                "your lease on this query ran out long ago: ask for your next query".into(),
            ))
        }
        _ => Ok(()),
    }
}

/// How many rows of `project_tallies` one project's counters are spread over.
const TALLY_SHARDS: i32 = 16;

/// Keeps the project's counters (`project_tallies`: labels given, queries with at least
/// `overlap` counted labels) for a label of query `q` that is stored now: called right after
/// inserting it (`delta` 1) or right before deleting it (`delta` -1), with the query's row
/// locked ([`super::lock_query`]), so the query's count of counted labels includes it and
/// stays put. The query is complete while that count is at least `overlap`, so a counted label
/// changes completeness exactly when the count equals `overlap`; a label that does not count
/// never does. The annotator's shard keeps concurrent labels off one row.
async fn count_label(
    txn: &impl ConnectionTrait,
    p: &project::Model,
    query_id: i32,
    user_id: i32,
    delta: i64,
    counted: bool,
) -> StoreResult<()> {
    let backend = txn.get_database_backend();
    // One statement: the completeness test reads the query's counted labels in place.
    let sql = format!(
        "INSERT INTO project_tallies (project_id, shard, labels, complete) \
         VALUES ({p1}, {p2}, {p3}, CASE WHEN {p4} = 1 AND (SELECT COUNT(*) FROM labels l \
             WHERE l.query_id = {p5} AND l.counted = 1) = {p6} THEN {p3} ELSE 0 END) \
         ON CONFLICT (project_id, shard) DO UPDATE SET \
         labels = project_tallies.labels + excluded.labels, \
         complete = project_tallies.complete + excluded.complete",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
        p4 = ph(backend, 4),
        p5 = ph(backend, 5),
        p6 = ph(backend, 6),
    );
    txn.execute_raw(Statement::from_sql_and_values(
        backend,
        sql,
        [
            p.id.into(),
            user_id.rem_euclid(TALLY_SHARDS).into(),
            delta.into(),
            i32::from(counted).into(),
            query_id.into(),
            p.overlap.into(),
        ],
    ))
    .await?;
    Ok(())
}

/// Counts a project's labels and complete queries afresh into its tallies (after its
/// `overlap` or who counts changed). Runs alone in the project
/// ([`super::ProjectLock::Exclusive`], or SQLite's one writer): it replaces every shard.
pub async fn recount_complete(db: &impl ConnectionTrait, project_id: i32) -> StoreResult<()> {
    let backend = db.get_database_backend();
    db.execute_raw(Statement::from_sql_and_values(
        backend,
        format!(
            "DELETE FROM project_tallies WHERE project_id = {}",
            ph(backend, 1)
        ),
        [project_id.into()],
    ))
    .await?;
    let sql = format!(
        "INSERT INTO project_tallies (project_id, shard, labels, complete) \
         SELECT p.id, 0, \
         (SELECT COUNT(*) FROM labels l WHERE l.project_id = p.id), \
         (SELECT COUNT(*) FROM queries q WHERE q.project_id = p.id \
             AND (SELECT COUNT(*) FROM labels l WHERE l.query_id = q.id AND l.counted = 1) \
             >= p.overlap) \
         FROM projects p WHERE p.id = {}",
        ph(backend, 1)
    );
    db.execute_raw(Statement::from_sql_and_values(
        backend,
        sql,
        [project_id.into()],
    ))
    .await?;
    Ok(())
}

/// A project's counters: labels given and queries with all the labels they need.
pub async fn tallies(db: &impl ConnectionTrait, project_id: i32) -> StoreResult<(i64, i64)> {
    let backend = db.get_database_backend();
    let sql = format!("SELECT {}", tally_columns(&ph(backend, 1)));
    let row = super::one_row(db, sql, [project_id.into()]).await?;
    Ok(match row {
        Some(r) => (
            r.try_get::<i64>("", "labels")?,
            r.try_get::<i64>("", "complete")?,
        ),
        None => (0, 0),
    })
}

/// Select-list columns `labels` and `complete`: the project's tallies summed over their
/// shards, for the project id in placeholder `p` (also part of [`super::projects::progress`]).
pub(super) fn tally_columns(p: &str) -> String {
    // PostgreSQL's SUM of a BIGINT is a NUMERIC.
    format!(
        "(SELECT CAST(COALESCE(SUM(labels), 0) AS BIGINT) FROM project_tallies \
          WHERE project_id = {p}) AS labels, \
         (SELECT CAST(COALESCE(SUM(complete), 0) AS BIGINT) FROM project_tallies \
          WHERE project_id = {p}) AS complete"
    )
}

/// How long after giving a label its annotator may withdraw it ("undo" of an instant answer).
pub const WITHDRAW_WINDOW_MS: i64 = 10 * 60 * 1000;

/// The project of `user_id`'s own label `label_id`.
pub async fn project_of_own(
    db: &DatabaseConnection,
    label_id: i32,
    user_id: i32,
) -> StoreResult<i32> {
    label::Entity::find_by_id(label_id)
        .one(db)
        .await?
        .filter(|l| l.user_id == user_id)
        .map(|l| l.project_id)
        .ok_or_else(|| StoreError::NotFound(format!("you have no label {label_id}")))
}

/// Withdraws `user_id`'s own label `label_id` (recent ones only) and gives the query back to
/// them under a fresh lease, so their next query is that one again.
pub async fn withdraw(
    db: &DatabaseConnection,
    label_id: i32,
    user_id: i32,
    lease_ms: i64,
) -> StoreResult<()> {
    let own = |l: Option<label::Model>| {
        l.filter(|l| l.user_id == user_id)
            .ok_or_else(|| StoreError::NotFound(format!("you have no label {label_id}")))
    };
    let mut how = super::ProjectLock::Shared;
    loop {
        let txn = super::begin_write(db).await?;
        let l = own(label::Entity::find_by_id(label_id).one(&txn).await?)?;
        super::lock_project_and_query(&txn, l.project_id, l.query_id, how).await?;
        // Read again under the locks: a second withdrawal of the same label may have won.
        let l = own(label::Entity::find_by_id(label_id).one(&txn).await?)?;
        let now = now_ms();
        if now - l.created_at > WITHDRAW_WINDOW_MS {
            return Err(StoreError::Conflict(
                "a label can be withdrawn only in the 10 minutes after it was given".into(),
            ));
        }
        let p = super::projects::by_id(&txn, l.project_id).await?;
        count_label(&txn, &p, l.query_id, user_id, -1, l.counted == 1).await?;
        label::Entity::delete_by_id(l.id).exec(&txn).await?;
        // A withdrawn gold answer leaves the annotator's record.
        if super::gold::is_gold(&txn, l.query_id).await?
            && super::gold::refresh_as(&txn, &p, user_id, how)
                .await?
                .is_none()
        {
            txn.rollback().await?;
            how = super::ProjectLock::Exclusive;
            continue;
        }
        queries::set_assignment(
            &txn,
            l.query_id,
            user_id,
            queries::LEASED,
            now,
            now.saturating_add(lease_ms),
        )
        .await?;
        txn.commit().await?;
        return Ok(());
    }
}

/// A label with what exports need to describe it.
pub struct LabelRow {
    pub label: label::Model,
    pub query: query::Model,
    pub annotator: String,
}

/// The project's labels (of one annotator, if given), oldest first.
pub async fn rows(
    db: &impl ConnectionTrait,
    project_id: i32,
    only_user: Option<i32>,
) -> StoreResult<Vec<LabelRow>> {
    let mut q = label::Entity::find()
        .filter(label::Column::ProjectId.eq(project_id))
        .order_by_asc(label::Column::Id);
    if let Some(u) = only_user {
        q = q.filter(label::Column::UserId.eq(u));
    }
    let labels = q.all(db).await?;
    let queries: std::collections::HashMap<i32, query::Model> = query::Entity::find()
        .filter(query::Column::ProjectId.eq(project_id))
        .all(db)
        .await?
        .into_iter()
        .map(|q| (q.id, q))
        .collect();
    let users: std::collections::HashMap<i32, String> = user::Entity::find()
        .all(db)
        .await?
        .into_iter()
        .map(|u| (u.id, u.name))
        .collect();
    Ok(labels
        .into_iter()
        .filter_map(|l| {
            let query = queries.get(&l.query_id)?.clone();
            let annotator = users.get(&l.user_id).cloned().unwrap_or_default();
            Some(LabelRow {
                label: l,
                query,
                annotator,
            })
        })
        .collect())
}

/// One label to import, already validated against the project.
pub struct ImportItem {
    pub start_0: i64,
    /// `None` for single-segment feedback.
    pub start_1: Option<i64>,
    pub value: serde_json::Value,
    pub annotator: Option<String>,
    pub created_at: Option<i64>,
}

pub use app::wire::ImportSummary;

/// Imports labels into a project, all or nothing: queries are matched by their starts or
/// created; unknown annotators are created as annotators who cannot log in.
pub async fn import(
    db: &DatabaseConnection,
    p: &project::Model,
    items: Vec<ImportItem>,
    default_annotator: &str,
) -> StoreResult<ImportSummary> {
    let txn = super::begin_write(db).await?;
    // It numbers new queries and judges everyone at its end.
    super::lock_project(&txn, p.id, super::ProjectLock::Exclusive).await?;
    let mut summary = ImportSummary::default();
    let mut users: std::collections::HashMap<String, i32> = std::collections::HashMap::new();
    let mut next_ordinal = query::Entity::find()
        .filter(query::Column::ProjectId.eq(p.id))
        .order_by_desc(query::Column::Ordinal)
        .one(&txn)
        .await?
        .map(|q| q.ordinal + 1)
        .unwrap_or(0);
    for item in items {
        let name = item
            .annotator
            .clone()
            .unwrap_or_else(|| default_annotator.to_owned());
        let user_id = match users.get(&name) {
            Some(&id) => id,
            None => {
                let id = match super::users::by_name(&txn, &name).await? {
                    Some(u) => u.id,
                    None => {
                        let valid =
                            super::users::UserName::parse(&name).map_err(StoreError::Invalid)?;
                        super::users::create(&txn, &valid, None, app::wire::Role::Annotator)
                            .await?
                            .id
                    }
                };
                users.insert(name.clone(), id);
                id
            }
        };
        let existing = query::Entity::find()
            .filter(query::Column::ProjectId.eq(p.id))
            .filter(query::Column::Start0.eq(item.start_0))
            .filter(query::Column::Start1.eq(item.start_1.unwrap_or(item.start_0)))
            .filter(query::Column::Arity.eq(if item.start_1.is_some() { 2 } else { 1 }))
            .one(&txn)
            .await?;
        let q = match existing {
            Some(q) => q,
            None => {
                summary.queries_created += 1;
                next_ordinal += 1;
                query::ActiveModel {
                    project_id: Set(p.id),
                    ordinal: Set(next_ordinal - 1),
                    start_0: Set(item.start_0),
                    start_1: Set(item.start_1.unwrap_or(item.start_0)),
                    length: Set(p.segment_length),
                    created_at: Set(now_ms()),
                    arity: Set(if item.start_1.is_some() { 2 } else { 1 }),
                    ..Default::default()
                }
                .insert(&txn)
                .await?
            }
        };
        let created_at = item.created_at.unwrap_or_else(now_ms);
        match insert_in(
            &txn,
            p,
            &q,
            user_id,
            &item.value,
            None,
            created_at,
            Mode::Import,
        )
        .await
        {
            Ok(Inserted { created: true, .. }) => summary.imported += 1,
            Ok(Inserted { created: false, .. }) => summary.duplicates += 1,
            Err(StoreError::Conflict(_)) => summary.duplicates += 1,
            Err(e) => return Err(e),
        }
    }
    // Imported annotators stand on the gold set like everyone else.
    super::gold::refresh_counted(&txn, p, None).await?;
    txn.commit().await?;
    Ok(summary)
}
