//! Queries and their assignment: which query an annotator gets next, leases that expire so
//! abandoned work goes back, and skips.

use super::entities::{assignment, dataset, project, query};
use super::users::{SessionAccount, SessionCheck};
use super::{StoreError, StoreResult, ph};
use crate::crowd::gold::{self, Standing};
use crate::now_ms;
use app::wire::{FeedbackType, QueryInfo, SegmentRef};
use sea_orm::{
    ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait, QueryFilter, QuerySelect, Set,
    Statement,
};

pub const LEASED: &str = "leased";
pub const LABELLED: &str = "labelled";
pub const SKIPPED: &str = "skipped";

pub async fn by_id(db: &impl ConnectionTrait, id: i32) -> StoreResult<query::Model> {
    find(db, id)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("no query {id}")))
}

/// The query, if there is one (for callers that word their own "not found").
pub async fn find(db: &impl ConnectionTrait, id: i32) -> StoreResult<Option<query::Model>> {
    Ok(query::Entity::find_by_id(id).one(db).await?)
}

/// A query with what an annotator's request on it needs, read in one statement ([`in_context`]).
pub struct InContext {
    pub query: query::Model,
    pub project: project::Model,
    pub dataset: dataset::Model,
    /// The caller is a member of the project.
    pub member: bool,
    /// The query was handed to the caller (an assignment of any status).
    pub handed: bool,
}

/// `"t.col AS \"pre_col\""` for every column of entity `E`, for reading joined rows by prefix.
fn prefixed<E: EntityTrait>(table: &str, pre: &str) -> String {
    use sea_orm::{Iden, Iterable};
    E::Column::iter()
        .map(|c| {
            let name = c.to_string();
            format!("{table}.{name} AS \"{pre}{name}\"")
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The statement of [`in_context`], built once per backend (it lists every column of three
/// tables, and runs on every label and segment request).
fn in_context_sql(backend: sea_orm::DbBackend, checked: bool) -> &'static str {
    static CELLS: [std::sync::OnceLock<String>; 4] = [const { std::sync::OnceLock::new() }; 4];
    let postgres = backend == sea_orm::DbBackend::Postgres;
    CELLS[usize::from(postgres) * 2 + usize::from(checked)].get_or_init(|| {
        let (p1, p2) = (ph(backend, 1), ph(backend, 2));
        let caller = if checked {
            super::users::caller_join(&p2, &ph(backend, 3), &ph(backend, 4))
        } else {
            String::new()
        };
        let caller_columns = if checked {
            ", caller.caller_name, caller.caller_role, caller.caller_active"
        } else {
            ""
        };
        format!(
            "SELECT {}, {}, {}, \
             EXISTS (SELECT 1 FROM project_members m WHERE m.project_id = p.id \
             AND m.user_id = {p2}) AS is_member, \
             EXISTS (SELECT 1 FROM assignments a WHERE a.query_id = q.id \
             AND a.user_id = {p2}) AS is_handed{caller_columns} \
             FROM queries q JOIN projects p ON p.id = q.project_id \
             JOIN datasets d ON d.id = p.dataset_id {caller} WHERE q.id = {p1}",
            prefixed::<query::Entity>("q", "q_"),
            prefixed::<project::Entity>("p", "p_"),
            prefixed::<dataset::Entity>("d", "d_"),
        )
    })
}

fn in_context_of(row: &sea_orm::QueryResult) -> StoreResult<InContext> {
    use sea_orm::FromQueryResult;
    Ok(InContext {
        query: query::Model::from_query_result(row, "q_")?,
        project: project::Model::from_query_result(row, "p_")?,
        dataset: dataset::Model::from_query_result(row, "d_")?,
        member: row.try_get::<bool>("", "is_member")?,
        handed: row.try_get::<bool>("", "is_handed")?,
    })
}

/// Query `id` with its project, its dataset, whether `user_id` is a member and whether it was
/// handed to them: one round trip where the label and segment requests took four.
pub async fn in_context(
    db: &impl ConnectionTrait,
    id: i32,
    user_id: i32,
) -> StoreResult<Option<InContext>> {
    let sql = in_context_sql(db.get_database_backend(), false).to_owned();
    match super::one_row(db, sql, [id.into(), user_id.into()]).await? {
        Some(row) => Ok(Some(in_context_of(&row)?)),
        None => Ok(None),
    }
}

/// [`in_context`] for the user of `session`, with the session's account when the session is
/// valid, in the same round trip.
pub async fn in_context_checked(
    db: &impl ConnectionTrait,
    id: i32,
    session: &SessionCheck<'_>,
) -> StoreResult<Option<(InContext, Option<SessionAccount>)>> {
    let sql = in_context_sql(db.get_database_backend(), true).to_owned();
    let values = [
        id.into(),
        session.user_id.into(),
        session.token_hash.into(),
        session.now.into(),
    ];
    match super::one_row(db, sql, values).await? {
        Some(row) => Ok(Some((in_context_of(&row)?, super::users::caller_of(&row)?))),
        None => Ok(None),
    }
}

/// The starts of the segments a query shows (one or two).
pub fn starts(q: &query::Model) -> Vec<i64> {
    if q.arity == 1 {
        vec![q.start_0]
    } else {
        vec![q.start_0, q.start_1]
    }
}

/// The query as a client sees it; `admin` callers also learn its position.
pub fn info(q: &query::Model, p: &project::Model, admin: bool) -> QueryInfo {
    QueryInfo {
        id: q.id,
        project_id: q.project_id,
        index: admin.then_some(q.ordinal),
        feedback_type: FeedbackType::parse(&p.feedback_type).unwrap_or(FeedbackType::Comparative),
        segments: starts(q)
            .into_iter()
            .map(|start| SegmentRef {
                start,
                length: q.length,
            })
            .collect(),
    }
}

/// The SQL condition that query `q` is an ordinary one: neither gold nor an expert example
/// (those never come up as crowd queries).
pub(crate) const ORDINARY: &str = "NOT EXISTS (SELECT 1 FROM gold_answers g WHERE g.query_id = q.id) \
     AND NOT EXISTS (SELECT 1 FROM expert_examples e WHERE e.query_id = q.id)";

/// Where `next` begins, in one read: the smallest ordinal at or after `from` of an ordinary
/// query still short of the overlap in labels (one past the last when there is none), and the
/// query the caller already holds under an unexpired lease (see [`next_for`]). Every query
/// `next` may offer lies at or after that ordinal, so callers cache it per project and pass it
/// back: the search then starts where the completed queries end instead of walking all of them
/// on every call.
async fn open_and_held(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    standing: &Standing,
    after: Option<i32>,
    from: i32,
    now: i64,
) -> StoreResult<(i32, Option<i32>)> {
    let backend = db.get_database_backend();
    // The held query: not the one `after` names (the one on screen while the browser
    // prefetches the next). From the caller's few assignments to their queries: SQLite keeps a
    // CROSS JOIN's order, where it would otherwise walk every query of the project (10 ms at
    // 100k queries). A flagged caller keeps only gold: their ordinary leases were given back.
    let gold_only = if standing.flagged {
        "AND EXISTS (SELECT 1 FROM gold_answers g WHERE g.query_id = q.id)"
    } else {
        ""
    };
    let sql = format!(
        "SELECT COALESCE((SELECT q.ordinal FROM queries q WHERE q.project_id = {p1} \
             AND q.ordinal >= {p2} AND {ORDINARY} \
             AND (SELECT COUNT(*) FROM labels l WHERE l.query_id = q.id AND l.counted = 1) < {p3} \
             ORDER BY q.ordinal LIMIT 1), \
             (SELECT COALESCE(MAX(ordinal) + 1, 0) FROM queries WHERE project_id = {p1})) AS open, \
         (SELECT q.id FROM assignments a CROSS JOIN queries q \
             WHERE q.id = a.query_id AND q.project_id = {p1} AND a.user_id = {p4} \
             AND a.status = '{LEASED}' AND a.expires_at > {p5} \
             AND q.id <> {p6} {gold_only} ORDER BY q.ordinal LIMIT 1) AS held",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
        p4 = ph(backend, 4),
        p5 = ph(backend, 5),
        p6 = ph(backend, 6)
    );
    let values = [
        p.id.into(),
        from.into(),
        p.overlap.into(),
        user_id.into(),
        now.into(),
        after.unwrap_or(-1).into(),
    ];
    let Some(r) = super::one_row(db, sql, values).await? else {
        return Ok((from, None));
    };
    let open = r.try_get::<i32>("", "open")?;
    Ok((open.max(from), r.try_get::<Option<i32>>("", "held")?))
}

/// How many queries the project has. Ordinals run 0..n without gaps (creation, rounds, imports
/// and pushes all append after the largest), so the largest one counts them from the index
/// instead of walking 100k rows on every `next`; it is also the next ordinal to use.
pub async fn count(db: &impl ConnectionTrait, project_id: i32) -> StoreResult<i32> {
    let last: Option<i32> = query::Entity::find()
        .select_only()
        .column_as(query::Column::Ordinal.max(), "m")
        .filter(query::Column::ProjectId.eq(project_id))
        .into_tuple()
        .one(db)
        .await?
        .flatten();
    Ok(last.map_or(0, |o| o + 1))
}

/// Where a project's search for a fresh query may begin, as a process caches it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Frontier {
    /// A lower bound for [`open_and_held`]: before it every ordinary query has its labels.
    pub open: i32,
    /// With overlap 1, where this process's last fresh lease ended: every query between `open`
    /// and here is labelled or leased, until the first of those leases runs out at
    /// `fresh_until` (Unix ms). Each costs four lookups to pass over, a hundred of them on
    /// every `next` with a hundred annotators at work; from here the search passes none.
    pub fresh: i32,
    pub fresh_until: i64,
}

impl Frontier {
    /// Where the next search for a fresh query starts at `now`.
    fn start(&self, now: i64) -> i32 {
        if now < self.fresh_until {
            self.fresh.max(self.open)
        } else {
            self.open
        }
    }
}

/// The caller's next query, leased to them, in one write transaction that holds the project
/// ([`super::ProjectLock::Shared`]) and the query's row; `from` is a cached [`Frontier`]. Returns the query and the
/// frontier to cache. It yields to label submissions ([`super::Hot::begin_yielding_write`]):
/// under load an answer waits behind one lease, not behind every annotator asking for more
/// work, and the browser prefetches the next query while its annotator works.
#[allow(clippy::too_many_arguments)]
pub async fn lease_next(
    db: &super::Hot,
    p: &project::Model,
    user_id: i32,
    standing: &Standing,
    lease_ms: i64,
    after: Option<i32>,
    from: Frontier,
) -> StoreResult<(Option<query::Model>, Frontier)> {
    let txn = db.begin_yielding_write().await?;
    super::lock_project(&txn, p.id, super::ProjectLock::Shared).await?;
    let now = now_ms();
    let (open, held) = open_and_held(&txn, p, user_id, standing, after, from.open, now).await?;
    let from = Frontier { open, ..from };
    let (q, from) = next_for(&txn, p, user_id, standing, lease_ms, held, now, from).await?;
    txn.commit().await?;
    Ok((q, from))
}

/// The caller's next query: `held`, the one they already hold under an unexpired lease at
/// `now`, else the first (by ordinal) they have not labelled or skipped that still lacks labels
/// once the active leases of others are counted, or a gold query on a gold turn
/// ([`gold::gold_turn`]). A flagged caller (`standing`) gets gold only. The lease is taken (or
/// renewed) here; callers serialize this (see [`lease_next`]). `from.open` is a lower bound
/// from [`open_and_held`]. Returns the query and the frontier after it.
#[allow(clippy::too_many_arguments)]
async fn next_for(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    standing: &Standing,
    lease_ms: i64,
    mut held: Option<i32>,
    now: i64,
    from: Frontier,
) -> StoreResult<(Option<query::Model>, Frontier)> {
    // Side by side (PostgreSQL), the lease may run out while this waits for the row; another
    // annotator who saw it lapse may then hold the query, and renewing it would overlap them.
    if let Some(id) = held
        && super::locks_rows(db)
    {
        super::lock_query(db, id).await?;
        if !still_held(db, id, user_id, now_ms()).await? {
            held = None;
        }
    }
    let mut frontier = from;
    let mut take_fresh = async || -> StoreResult<Option<(i32, Option<query::Model>)>> {
        let Some(found) = fresh(db, p, user_id, now, from).await? else {
            return Ok(None);
        };
        // With overlap 1 the query is now taken (with more, others may still get it; and
        // online runs search newest first).
        if p.overlap <= 1 && p.sampler != super::online::SAMPLER {
            let until = if found.from == from.open {
                // A search from the open bound passed over leases of unknown age.
                let passed = first_expiry(db, p, from.open, found.ordinal, now).await?;
                passed.unwrap_or(i64::MAX).min(now.saturating_add(lease_ms))
            } else {
                from.fresh_until
            };
            frontier.fresh = found.ordinal + 1;
            frontier.fresh_until = until;
        }
        Ok(Some((found.id, found.row)))
    };
    let gold = async || -> StoreResult<Option<(i32, Option<query::Model>)>> {
        Ok(unanswered_gold(db, p, user_id, now)
            .await?
            .map(|g| (g, None)))
    };
    let picked = match held {
        Some(id) => Some((id, None)),
        // Their labels no longer count: only gold, which may lift them back over the threshold.
        None if standing.flagged => gold().await?,
        None if gold_turn(db, p, user_id, standing).await? => match gold().await? {
            Some(g) => Some(g),
            None => take_fresh().await?,
        },
        // Gold also fills in once the ordinary queries are done, so everyone meets all of it.
        None => match take_fresh().await? {
            Some(q) => Some(q),
            None => gold().await?,
        },
    };
    let Some((id, row)) = picked else {
        return Ok((None, frontier));
    };
    set_assignment(db, id, user_id, LEASED, now, now.saturating_add(lease_ms)).await?;
    let q = match row {
        Some(q) => q,
        None => by_id(db, id).await?,
    };
    Ok((Some(q), frontier))
}

/// Whether the caller's next query should be gold: a keyed draw on how many queries they have
/// answered or skipped ([`gold::gold_turn`]), so no rule gives gold away.
async fn gold_turn(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    standing: &Standing,
) -> StoreResult<bool> {
    let settings = super::projects::quality(p);
    // Without gold queries a turn would find none: skip counting the caller's answers.
    if settings.gold_rate <= 0.0 || standing.gold_queries == 0 {
        return Ok(false);
    }
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT COUNT(*) AS n FROM assignments a CROSS JOIN queries q \
         WHERE q.id = a.query_id AND q.project_id = {p1} AND a.user_id = {p2} \
         AND a.status <> '{LEASED}'",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2)
    );
    let row = super::one_row(db, sql, [p.id.into(), user_id.into()]).await?;
    let done = row
        .map(|r| r.try_get::<i64>("", "n"))
        .transpose()?
        .unwrap_or(0);
    Ok(gold::gold_turn(
        p.gold_secret.as_deref().unwrap_or_default(),
        p.id,
        user_id,
        u64::try_from(done).unwrap_or_default(),
        &settings,
        standing.qualified,
    ))
}

/// The first gold query the caller has not answered or skipped (gold is for everyone: no
/// overlap limit).
async fn unanswered_gold(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    now: i64,
) -> StoreResult<Option<i32>> {
    let backend = db.get_database_backend();
    let sql = format!(
        // From the few gold answers to their queries (CROSS JOIN keeps that order in SQLite),
        // not through every query of the project: 20 ms at 100k queries on every gold turn.
        "SELECT q.id AS id FROM gold_answers g CROSS JOIN queries q \
         WHERE q.id = g.query_id AND g.project_id = {p1} \
         AND NOT EXISTS (SELECT 1 FROM assignments a WHERE a.query_id = q.id AND a.user_id = {p2} \
             AND (a.status <> '{LEASED}' OR a.expires_at > {p3})) \
         ORDER BY q.ordinal LIMIT 1",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3)
    );
    first_id(db, sql, [p.id.into(), user_id.into(), now.into()]).await
}

/// A query [`fresh`] found, and where its search began.
struct Found {
    id: i32,
    ordinal: i32,
    from: i32,
    /// The query's row, when the search read it again (side by side, [`still_fresh`]).
    row: Option<query::Model>,
}

/// The first ordinary (not gold) query the caller has not seen, still short of the project's
/// overlap counting labels and others' live leases. Searched after the frontier first, then
/// from the open bound, so nothing is missed (only handed out later) when the frontier is off.
async fn fresh(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    now: i64,
    from: Frontier,
) -> StoreResult<Option<Found>> {
    let newest_first = p.sampler == super::online::SAMPLER;
    let mut starts = vec![from.open];
    let start = from.start(now);
    if !newest_first && start > from.open {
        starts.insert(0, start);
    }
    for start in starts {
        // Side by side (PostgreSQL) the search locks the row it returns and passes over rows
        // others hold, but judged it in a snapshot from before the lock: a lease committed in
        // between is seen only by a new statement. Read again under the lock; when that fails,
        // the next search (a newer snapshot still) no longer returns the row.
        for _ in 0..MAX_SEARCHES {
            let Some((id, ordinal)) = fresh_after(db, p, user_id, now, start, newest_first).await?
            else {
                break;
            };
            if !super::locks_rows(db) {
                return Ok(Some(Found {
                    id,
                    ordinal,
                    from: start,
                    row: None,
                }));
            }
            if let Some(row) = still_fresh(db, p, user_id, now, id).await? {
                return Ok(Some(Found {
                    id,
                    ordinal,
                    from: start,
                    row: Some(row),
                }));
            }
        }
    }
    Ok(None)
}

/// How many times [`fresh`] searches from one start before it gives up (each failed try is a
/// lease that committed between a search's snapshot and its lock: rare, never a loop).
const MAX_SEARCHES: usize = 32;

/// Whether the caller's lease on query `id` is still live at `now` (see [`next_for`]).
async fn still_held(
    db: &impl ConnectionTrait,
    id: i32,
    user_id: i32,
    now: i64,
) -> StoreResult<bool> {
    Ok(assignment_of(db, id, user_id)
        .await?
        .is_some_and(|a| a.status == LEASED && a.expires_at > now))
}

/// Whether query `id` still passes [`fresh_after`]'s test, read in a new statement.
async fn still_fresh(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    now: i64,
    id: i32,
) -> StoreResult<Option<query::Model>> {
    use sea_orm::FromQueryResult;
    let backend = db.get_database_backend();
    // The whole row: the hand-out answers with it, so it need not be read a third time.
    let sql = format!(
        "SELECT q.* FROM queries q WHERE q.id = {p5} AND {cond}",
        p5 = ph(backend, 5),
        cond = fresh_condition(backend),
    );
    fresh_row(db, sql, p, user_id, now, id)
        .await?
        .map(|r| query::Model::from_query_result(&r, ""))
        .transpose()
        .map_err(Into::into)
}

/// Runs `sql`, a test of [`fresh_condition`] whose 5th parameter is `last`.
async fn fresh_row(
    db: &impl ConnectionTrait,
    sql: String,
    p: &project::Model,
    user_id: i32,
    now: i64,
    last: i32,
) -> StoreResult<Option<sea_orm::QueryResult>> {
    let values = [
        p.id.into(),
        user_id.into(),
        now.into(),
        p.overlap.into(),
        last.into(),
    ];
    Ok(db
        .query_one_raw(Statement::from_sql_and_values(
            db.get_database_backend(),
            sql,
            values,
        ))
        .await?)
}

/// What makes a query of project `?1` fresh for user `?2` at `?3` with overlap `?4`: ordinary,
/// not seen by them, and short of the overlap counting labels and others' live leases.
fn fresh_condition(backend: sea_orm::DbBackend) -> String {
    format!(
        "q.project_id = {p1} AND {ORDINARY} \
         AND NOT EXISTS (SELECT 1 FROM assignments a WHERE a.query_id = q.id AND a.user_id = {p2} \
             AND (a.status <> '{LEASED}' OR a.expires_at > {p3})) \
         AND (SELECT COUNT(*) FROM labels l WHERE l.query_id = q.id AND l.counted = 1) \
           + (SELECT COUNT(*) FROM assignments a WHERE a.query_id = q.id AND a.status = '{LEASED}' \
              AND a.expires_at > {p3} AND a.user_id <> {p2}) < {p4}",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
        p4 = ph(backend, 4),
    )
}

/// When the first live lease on the project's queries with ordinals in `from..to` runs out.
async fn first_expiry(
    db: &impl ConnectionTrait,
    p: &project::Model,
    from: i32,
    to: i32,
    now: i64,
) -> StoreResult<Option<i64>> {
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT MIN(a.expires_at) AS t FROM queries q CROSS JOIN assignments a \
         WHERE q.project_id = {p1} AND q.ordinal >= {p2} AND q.ordinal < {p3} \
         AND a.query_id = q.id AND a.status = '{LEASED}' AND a.expires_at > {p4}",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
        p3 = ph(backend, 3),
        p4 = ph(backend, 4)
    );
    let row = db
        .query_one_raw(Statement::from_sql_and_values(
            backend,
            sql,
            [p.id.into(), from.into(), to.into(), now.into()],
        ))
        .await?;
    Ok(row
        .map(|r| r.try_get::<Option<i64>>("", "t"))
        .transpose()?
        .flatten())
}

/// [`fresh`] among the ordinals from `from` on.
async fn fresh_after(
    db: &impl ConnectionTrait,
    p: &project::Model,
    user_id: i32,
    now: i64,
    from: i32,
    newest_first: bool,
) -> StoreResult<Option<(i32, i32)>> {
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT q.id AS id, q.ordinal AS ordinal FROM queries q WHERE q.ordinal >= {p5} AND {cond} \
         ORDER BY q.ordinal {order} LIMIT 1{lock}",
        p5 = ph(backend, 5),
        cond = fresh_condition(backend),
        // Online runs (schedule sampler): the newest, most on-policy segments first.
        order = if newest_first { "DESC" } else { "ASC" },
        // Side by side, a query another hand-out is taking is passed over, not waited for.
        lock = if super::locks_rows(db) {
            " FOR UPDATE OF q SKIP LOCKED"
        } else {
            ""
        },
    );
    let row = fresh_row(db, sql, p, user_id, now, from).await?;
    Ok(row
        .map(|r| -> Result<_, sea_orm::DbErr> {
            Ok((
                r.try_get::<i32>("", "id")?,
                r.try_get::<i32>("", "ordinal")?,
            ))
        })
        .transpose()?)
}

/// For an admin choosing gold answers and expert examples: the first query after `after` (by
/// ordinal; from the start without it) that is neither gold nor an example yet. No lease is
/// taken: the admin's answers are not crowd labels.
pub async fn next_unvetted(
    db: &impl ConnectionTrait,
    p: &project::Model,
    after: Option<i32>,
) -> StoreResult<Option<query::Model>> {
    let after_ordinal = match after {
        Some(id) => in_project(db, p, id, "after").await?.ordinal,
        None => -1,
    };
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT q.id AS id FROM queries q WHERE q.project_id = {p1} AND q.ordinal > {p2} \
         AND {ORDINARY} \
         ORDER BY q.ordinal LIMIT 1",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2)
    );
    match first_id(db, sql, [p.id.into(), after_ordinal.into()]).await? {
        Some(id) => Ok(Some(by_id(db, id).await?)),
        None => Ok(None),
    }
}

/// The `id` column of the first row `sql` returns.
async fn first_id<const N: usize>(
    db: &impl ConnectionTrait,
    sql: String,
    values: [sea_orm::Value; N],
) -> StoreResult<Option<i32>> {
    let row = super::one_row(db, sql, values).await?;
    Ok(row.map(|r| r.try_get::<i32>("", "id")).transpose()?)
}

/// Query `id` if it belongs to project `p`; `what` names the input for the error
/// (e.g. `gold[3]`).
pub async fn in_project(
    db: &impl ConnectionTrait,
    p: &project::Model,
    id: i32,
    what: &str,
) -> StoreResult<query::Model> {
    by_id(db, id)
        .await
        .ok()
        .filter(|q| q.project_id == p.id)
        .ok_or_else(|| StoreError::Invalid(format!("{what}: query {id} is not in this project")))
}

/// Inserts or updates the (query, user) assignment row, in one statement (an upsert on the
/// unique `(query_id, user_id)` index): it runs under the project's lock on every `next` and
/// label.
pub async fn set_assignment(
    db: &impl ConnectionTrait,
    query_id: i32,
    user_id: i32,
    status: &str,
    leased_at: i64,
    expires_at: i64,
) -> StoreResult<()> {
    use assignment::Column as C;
    assignment::Entity::insert(assignment::ActiveModel {
        query_id: Set(query_id),
        user_id: Set(user_id),
        status: Set(status.to_owned()),
        leased_at: Set(leased_at),
        expires_at: Set(expires_at),
        ..Default::default()
    })
    .on_conflict(
        sea_orm::sea_query::OnConflict::columns([C::QueryId, C::UserId])
            .update_columns([C::Status, C::LeasedAt, C::ExpiresAt])
            .to_owned(),
    )
    .exec_without_returning(db)
    .await?;
    Ok(())
}

/// `user_id`'s assignment of query `query_id` (leased, answered or skipped), if it was ever
/// handed to them.
pub async fn assignment_of(
    db: &impl ConnectionTrait,
    query_id: i32,
    user_id: i32,
) -> StoreResult<Option<assignment::Model>> {
    Ok(assignment::Entity::find()
        .filter(assignment::Column::QueryId.eq(query_id))
        .filter(assignment::Column::UserId.eq(user_id))
        .one(db)
        .await?)
}

/// Whether query `query_id` was ever handed to `user_id`: what an annotator may look at.
pub async fn handed_to(
    db: &impl ConnectionTrait,
    query_id: i32,
    user_id: i32,
) -> StoreResult<bool> {
    Ok(assignment_of(db, query_id, user_id).await?.is_some())
}

/// Marks the query skipped by the user; it will not be offered to them again. Only a query
/// handed to them can be skipped, and a skipped gold query counts as a miss on their record.
/// Returns whether their standing changed labels (see [`super::gold::refresh_counted`]).
pub async fn skip(
    db: &DatabaseConnection,
    p: &project::Model,
    q: &query::Model,
    user_id: i32,
) -> StoreResult<bool> {
    let now = now_ms();
    let mut how = super::ProjectLock::Shared;
    loop {
        let txn = super::begin_write(db).await?;
        super::lock_project_and_query(&txn, q.project_id, q.id, how).await?;
        if !handed_to(&txn, q.id, user_id).await? {
            return Err(StoreError::Forbidden(
                "this query was not handed to you: skip the queries `next` gives you".into(),
            ));
        }
        // A skip must not turn an answered query into a skipped one (the label would stay, but
        // the assignment would no longer say so).
        let answered = super::entities::label::Entity::find()
            .filter(super::entities::label::Column::QueryId.eq(q.id))
            .filter(super::entities::label::Column::UserId.eq(user_id))
            .one(&txn)
            .await?;
        if answered.is_some() {
            return Err(StoreError::Conflict(
                "you have already labelled this query; withdraw the label instead".into(),
            ));
        }
        set_assignment(&txn, q.id, user_id, SKIPPED, now, now).await?;
        let changed = if super::gold::is_gold(&txn, q.id).await? {
            let Some(changed) = super::gold::refresh_as(&txn, p, user_id, how).await? else {
                txn.rollback().await?;
                how = super::ProjectLock::Exclusive;
                continue;
            };
            changed
        } else {
            false
        };
        txn.commit().await?;
        return Ok(changed);
    }
}
