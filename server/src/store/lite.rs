//! The SQLite fast path: the same sea-orm statements, run synchronously on rusqlite connections
//! to the same database file. sqlx runs every SQLite statement on its connection's own worker
//! thread, so each one costs two thread hand-offs; on 2 cores under load those, not SQLite, were
//! the server's time (≈30 statements per label cycle, NOTES.md #7). Here a statement takes a
//! few microseconds on the calling thread, short enough for the async executor. Commits are
//! the exception: WAL with `synchronous=FULL` makes each COMMIT wait for an fsync of the WAL, so
//! an acknowledged label survives a power loss, not only a killed process (`NORMAL` would lose
//! the last commits before a checkpoint); the group commit below shares that one fsync among
//! every transaction queued for the writer.
//!
//! [`Conn`] implements sea-orm's [`ConnectionTrait`], so the store's functions are one code for
//! the pool, for these connections, and for PostgreSQL. Rows come back as sea-orm proxy rows
//! (see [`value`]).
//!
//! Writes are group-committed. One connection writes, one transaction at a time, and a
//! transaction's COMMIT (its WAL frames, the auto-checkpoints) was half its cost; under load
//! most of it was spent rewriting the same index pages. So each [`LiteTxn`] is a savepoint in a
//! transaction that stays open while others are queued for the writer: a committed savepoint
//! waits until a committer, queued behind them, commits them all at once. A caller hears of its
//! commit only after the COMMIT, so nothing acknowledged is ever lost; with no one queued a
//! transaction commits on its own at once, as before.
//!
//! The one writer is the server's bottleneck under load, and every annotator's cycle writes
//! twice (the lease of `next`, the label). Leases take [`Lite::begin_yielding_write`]: only one
//! of them queues for the writer at a time, so a submitted answer, the work a crowd worker must
//! never lose or wait on, is behind at most one lease. Without think time, 100 annotators on 2
//! cores: label p99 58 → 23–25 ms, `next` takes the wait (NOTES.md #7).

use sea_orm::sea_query::Value;
use sea_orm::{
    ConnectionTrait, DbBackend, DbErr, ExecResult, ProxyExecResult, ProxyRow, QueryResult,
    RuntimeErr, Statement,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;
use tokio::sync::watch;

/// How many reading connections: enough that the executor's threads rarely wait for one.
const READERS: usize = 4;

/// How long to wait for SQLite's write lock, as the sqlx pool does (`store::connect`).
const BUSY_TIMEOUT: Duration = Duration::from_secs(30);

/// The message prefix of a unique-constraint error from these connections, which
/// [`super::is_unique_violation`] recognizes (sea-orm only knows sqlx's errors).
pub(super) const UNIQUE: &str = "UNIQUE constraint failed";

/// The connections of one SQLite database file: one writer, taken for a whole transaction, and
/// a few readers shared statement by statement.
pub struct Lite {
    /// Fair (FIFO), which the group commit relies on: a committer queued behind the waiting
    /// transactions commits them all.
    writer: tokio::sync::Mutex<Writer>,
    /// How many callers are queued for `writer` (committers not counted).
    waiting: AtomicUsize,
    readers: Box<[Conn]>,
    turn: AtomicUsize,
    /// Held by a [`Lite::begin_yielding_write`] until it holds the writer.
    yielding: tokio::sync::Mutex<()>,
}

/// The writer connection and its open group transaction.
struct Writer {
    conn: Conn,
    /// `BEGIN IMMEDIATE` ran and no COMMIT or ROLLBACK yet.
    open: bool,
    /// A savepoint was released into the open transaction, so it must be committed.
    dirty: bool,
    /// A committer task is queued for the open transaction.
    committer: bool,
    /// Numbers the transactions, so a late committer leaves a newer one alone.
    group: u64,
    /// Tells the members of the open transaction how its COMMIT went.
    done: watch::Sender<Option<Result<(), String>>>,
}

impl Writer {
    /// Ends the open transaction with COMMIT and tells its members.
    fn finish(&mut self) -> Result<(), DbErr> {
        let r = self.conn.batch("COMMIT");
        if r.is_err() {
            // A failed COMMIT can leave the transaction open; the next one must start clean.
            let _ = self.conn.batch("ROLLBACK");
        }
        self.close();
        let told = r.as_ref().map(|_| ()).map_err(ToString::to_string);
        std::mem::replace(&mut self.done, watch::Sender::new(None)).send_replace(Some(told));
        r
    }

    fn close(&mut self) {
        self.open = false;
        self.dirty = false;
        self.committer = false;
    }

    /// Undoes the current savepoint; a transaction nobody else wrote into ends with it, so
    /// no idle transaction keeps SQLite's write lock from the pool.
    fn undo(&mut self) -> Result<(), DbErr> {
        let r = self.conn.batch("ROLLBACK TO w; RELEASE w");
        if !self.dirty || r.is_err() {
            let whole = self.conn.batch("ROLLBACK");
            if self.dirty {
                // Released savepoints of others went with it: their COMMIT failed.
                self.done
                    .send_replace(Some(Err("the transaction was rolled back".into())));
                self.done = watch::Sender::new(None);
            }
            self.close();
            return r.and(whole);
        }
        r
    }
}

/// Counts a caller as queued for the writer until it has it (or gave up waiting).
struct Queued<'a>(&'a AtomicUsize);

impl<'a> Queued<'a> {
    fn new(n: &'a AtomicUsize) -> Self {
        n.fetch_add(1, Ordering::AcqRel);
        Queued(n)
    }
}

impl Drop for Queued<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

impl std::fmt::Debug for Lite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Lite").finish_non_exhaustive()
    }
}

/// The file of a `sqlite:` URL, or `None` when there is no file to share (in-memory databases,
/// other backends).
pub fn file_of(url: &str) -> Option<PathBuf> {
    let rest = url
        .strip_prefix("sqlite://")
        .or_else(|| url.strip_prefix("sqlite:"))?;
    let (path, params) = rest.split_once('?').unwrap_or((rest, ""));
    let memory =
        path.is_empty() || path == ":memory:" || params.split('&').any(|kv| kv == "mode=memory");
    (!memory).then(|| PathBuf::from(path))
}

impl Lite {
    /// Opens the connections on a database that sqlx created and migrated.
    pub fn open(file: &Path) -> Result<Lite, DbErr> {
        let writer = Conn::open(file, false)?;
        let readers = (0..READERS)
            .map(|_| Conn::open(file, true))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Lite {
            writer: tokio::sync::Mutex::new(Writer {
                conn: writer,
                open: false,
                dirty: false,
                committer: false,
                group: 0,
                done: watch::Sender::new(None),
            }),
            waiting: AtomicUsize::new(0),
            readers: readers.into_boxed_slice(),
            turn: AtomicUsize::new(0),
            yielding: tokio::sync::Mutex::new(()),
        })
    }

    /// A connection to read from, outside any transaction: a free one if there is one.
    pub fn reader(&self) -> &Conn {
        let start = self.turn.fetch_add(1, Ordering::Relaxed);
        let n = self.readers.len();
        (0..n)
            .map(|i| &self.readers[(start + i) % n])
            .find(|c| c.is_free())
            .unwrap_or(&self.readers[start % n])
    }

    /// [`Lite::begin_write`] for writes that may wait (handing out the next query): at most
    /// one of them queues for the writer at a time, so under load a label submission waits
    /// behind one lease, not behind every annotator asking for more work.
    pub async fn begin_yielding_write(self: &Arc<Self>) -> Result<LiteTxn<'_>, DbErr> {
        let _turn = self.yielding.lock().await;
        self.begin_write().await
    }

    /// Begins a write transaction. It holds the writer, inside SQLite's write lock, until it
    /// ends, so what it reads stays true and the transactions run one after another. Dropped
    /// without [`LiteTxn::commit`], it rolls back, also when a cancelled request drops it
    /// half-way.
    pub async fn begin_write(self: &Arc<Self>) -> Result<LiteTxn<'_>, DbErr> {
        let mut w = {
            let _queued = Queued::new(&self.waiting);
            self.writer.lock().await
        };
        if !w.open {
            // The sqlx pool writes to the same file. The writer has no busy timeout, which
            // would block an executor thread while that write runs: it waits here,
            // asynchronously.
            let deadline = tokio::time::Instant::now() + BUSY_TIMEOUT;
            loop {
                match w.conn.raw(|c| c.execute_batch("BEGIN IMMEDIATE")) {
                    Ok(()) => break,
                    Err(e)
                        if e.sqlite_error_code() == Some(rusqlite::ErrorCode::DatabaseBusy)
                            && tokio::time::Instant::now() < deadline =>
                    {
                        tokio::time::sleep(Duration::from_millis(1)).await;
                    }
                    Err(e) => return Err(exec_err(e)),
                }
            }
            w.open = true;
            w.group += 1;
        }
        if let Err(e) = w.conn.batch("SAVEPOINT w") {
            if !w.dirty {
                let _ = w.conn.batch("ROLLBACK");
                w.close();
            }
            return Err(e);
        }
        Ok(LiteTxn {
            lite: self,
            w,
            open: true,
        })
    }
}

/// Commits the open transaction once the callers queued before this task have written into it.
async fn commit_group(lite: Arc<Lite>, group: u64) {
    let mut w = lite.writer.lock().await;
    if w.open && w.group == group {
        // The members hear of a failure through `done`.
        if let Err(e) = w.finish() {
            tracing::error!(error = %e, "group commit failed");
        }
    }
}

/// One rusqlite connection. The mutex is held for one statement at a time and never across an
/// `.await`, so sharing a reader between tasks interleaves whole statements.
pub struct Conn(std::sync::Mutex<rusqlite::Connection>);

impl Conn {
    fn open(file: &Path, read_only: bool) -> Result<Conn, DbErr> {
        let c = rusqlite::Connection::open(file).map_err(conn_err)?;
        // Readers never wait in WAL mode; the writer waits in `Lite::begin_write`, and once
        // it holds the write lock nothing else makes it wait.
        c.busy_timeout(if read_only {
            BUSY_TIMEOUT
        } else {
            Duration::ZERO
        })
        .map_err(conn_err)?;
        // The same settings as the sqlx pool (`store::connect`); they are per connection.
        // Memory-mapped reads share the OS page cache between the connections, instead of
        // copying each page (and the step blocks' overflow pages) in with `pread`.
        c.execute_batch(
            "PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON; \
             PRAGMA mmap_size = 268435456;",
        )
        .map_err(conn_err)?;
        if read_only {
            c.execute_batch("PRAGMA query_only = ON;")
                .map_err(conn_err)?;
        }
        // SQLite 3.45+ marks a bound `LIMIT ?` (every sea-orm `.one()`) as plan-relevant:
        // each new binding expires the prepared statement, so every call was parsed and
        // planned again (a third of the server's time under load). The query planner
        // stability guarantee turns that off; the plans here never depend on values.
        c.set_db_config(
            rusqlite::config::DbConfig::SQLITE_DBCONFIG_ENABLE_QPSG,
            true,
        )
        .map_err(conn_err)?;
        c.set_prepared_statement_cache_capacity(128);
        Ok(Conn(std::sync::Mutex::new(c)))
    }

    fn is_free(&self) -> bool {
        self.0.try_lock().is_ok()
    }

    fn with<T>(
        &self,
        f: impl FnOnce(&rusqlite::Connection) -> rusqlite::Result<T>,
        err: fn(rusqlite::Error) -> DbErr,
    ) -> Result<T, DbErr> {
        self.raw(f).map_err(err)
    }

    fn raw<T>(
        &self,
        f: impl FnOnce(&rusqlite::Connection) -> rusqlite::Result<T>,
    ) -> rusqlite::Result<T> {
        // A panic while holding the lock leaves the connection as it was between statements.
        let guard = self.0.lock().unwrap_or_else(|p| p.into_inner());
        f(&guard)
    }

    fn batch(&self, sql: &str) -> Result<(), DbErr> {
        self.with(|c| c.execute_batch(sql), exec_err)
    }

    fn rows(&self, stmt: &Statement, one: bool) -> Result<Vec<QueryResult>, DbErr> {
        self.with(
            |c| {
                let mut s = c.prepare_cached(&stmt.sql)?;
                bind(&mut s, stmt)?;
                let columns: Vec<String> = s.column_names().map(String::from).collect();
                let mut rows = s.raw_query();
                let mut out = Vec::new();
                while let Some(row) = rows.next()? {
                    let mut values = BTreeMap::new();
                    for (i, name) in columns.iter().enumerate() {
                        values.insert(name.clone(), value(row.get_ref(i)?));
                    }
                    out.push(QueryResult::from(ProxyRow::new(values)));
                    if one {
                        break;
                    }
                }
                Ok(out)
            },
            query_err,
        )
    }
}

#[async_trait::async_trait]
impl ConnectionTrait for Conn {
    fn get_database_backend(&self) -> DbBackend {
        DbBackend::Sqlite
    }

    async fn execute_raw(&self, stmt: Statement) -> Result<ExecResult, DbErr> {
        self.with(
            |c| {
                let mut s = c.prepare_cached(&stmt.sql)?;
                bind(&mut s, &stmt)?;
                let n = s.raw_execute()?;
                Ok(ProxyExecResult::new(c.last_insert_rowid() as u64, n as u64).into())
            },
            exec_err,
        )
    }

    async fn execute_unprepared(&self, sql: &str) -> Result<ExecResult, DbErr> {
        self.with(
            |c| {
                c.execute_batch(sql)?;
                Ok(ProxyExecResult::new(c.last_insert_rowid() as u64, c.changes()).into())
            },
            exec_err,
        )
    }

    async fn query_one_raw(&self, stmt: Statement) -> Result<Option<QueryResult>, DbErr> {
        Ok(self.rows(&stmt, true)?.into_iter().next())
    }

    async fn query_all_raw(&self, stmt: Statement) -> Result<Vec<QueryResult>, DbErr> {
        self.rows(&stmt, false)
    }
}

/// A write transaction on the writer connection, which it holds until it ends: a savepoint
/// in the writer's group transaction (see the module header).
pub struct LiteTxn<'a> {
    lite: &'a Arc<Lite>,
    w: tokio::sync::MutexGuard<'a, Writer>,
    open: bool,
}

impl LiteTxn<'_> {
    /// Returns once what this transaction wrote is committed to the database file.
    pub async fn commit(mut self) -> Result<(), DbErr> {
        self.open = false;
        if let Err(e) = self.w.conn.batch("RELEASE w") {
            let _ = self.w.undo();
            return Err(e);
        }
        self.w.dirty = true;
        if !self.w.committer && self.lite.waiting.load(Ordering::Acquire) == 0 {
            // Nobody to share a COMMIT with.
            return self.w.finish();
        }
        let mut done = self.w.done.subscribe();
        if !self.w.committer {
            self.w.committer = true;
            tokio::spawn(commit_group(Arc::clone(self.lite), self.w.group));
        }
        drop(self);
        let told = done
            .wait_for(Option::is_some)
            .await
            .map_err(|_| exec_msg("the writer stopped before committing".into()))?
            .clone();
        match told {
            Some(Ok(())) => Ok(()),
            Some(Err(m)) => Err(exec_msg(m)),
            None => Err(exec_msg("no commit outcome".into())),
        }
    }

    pub fn rollback(mut self) -> Result<(), DbErr> {
        self.open = false;
        self.w.undo()
    }
}

impl Drop for LiteTxn<'_> {
    fn drop(&mut self) {
        if self.open {
            let _ = self.w.undo();
        }
    }
}

#[async_trait::async_trait]
impl ConnectionTrait for LiteTxn<'_> {
    fn get_database_backend(&self) -> DbBackend {
        DbBackend::Sqlite
    }

    async fn execute_raw(&self, stmt: Statement) -> Result<ExecResult, DbErr> {
        self.w.conn.execute_raw(stmt).await
    }

    async fn execute_unprepared(&self, sql: &str) -> Result<ExecResult, DbErr> {
        self.w.conn.execute_unprepared(sql).await
    }

    async fn query_one_raw(&self, stmt: Statement) -> Result<Option<QueryResult>, DbErr> {
        self.w.conn.query_one_raw(stmt).await
    }

    async fn query_all_raw(&self, stmt: Statement) -> Result<Vec<QueryResult>, DbErr> {
        self.w.conn.query_all_raw(stmt).await
    }
}

fn bind(s: &mut rusqlite::CachedStatement<'_>, stmt: &Statement) -> rusqlite::Result<()> {
    if let Some(values) = &stmt.values {
        for (i, v) in values.0.iter().enumerate() {
            s.raw_bind_parameter(i + 1, Param(v))?;
        }
    }
    Ok(())
}

/// A sea-query value as a rusqlite parameter.
struct Param<'a>(&'a Value);

impl rusqlite::ToSql for Param<'_> {
    fn to_sql(&self) -> rusqlite::Result<rusqlite::types::ToSqlOutput<'_>> {
        use rusqlite::types::{ToSqlOutput, Value as V, ValueRef};
        fn int<T: Into<i64> + Copy>(v: &Option<T>) -> ToSqlOutput<'static> {
            ToSqlOutput::Owned(v.map_or(V::Null, |x| V::Integer(x.into())))
        }
        Ok(match self.0 {
            Value::Bool(v) => ToSqlOutput::Owned(v.map_or(V::Null, |b| V::Integer(i64::from(b)))),
            Value::TinyInt(v) => int(v),
            Value::SmallInt(v) => int(v),
            Value::Int(v) => int(v),
            Value::BigInt(v) => int(v),
            Value::TinyUnsigned(v) => int(v),
            Value::SmallUnsigned(v) => int(v),
            Value::Unsigned(v) => int(v),
            Value::BigUnsigned(v) => match v {
                None => ToSqlOutput::Owned(V::Null),
                Some(x) => ToSqlOutput::Owned(V::Integer(
                    i64::try_from(*x)
                        .map_err(|e| rusqlite::Error::ToSqlConversionFailure(Box::new(e)))?,
                )),
            },
            Value::Float(v) => ToSqlOutput::Owned(v.map_or(V::Null, |x| V::Real(f64::from(x)))),
            Value::Double(v) => ToSqlOutput::Owned(v.map_or(V::Null, V::Real)),
            Value::String(v) => v.as_deref().map_or(ToSqlOutput::Owned(V::Null), |s| {
                ToSqlOutput::Borrowed(ValueRef::Text(s.as_bytes()))
            }),
            Value::Char(v) => ToSqlOutput::Owned(v.map_or(V::Null, |c| V::Text(c.to_string()))),
            Value::Bytes(v) => v.as_deref().map_or(ToSqlOutput::Owned(V::Null), |b| {
                ToSqlOutput::Borrowed(ValueRef::Blob(b))
            }),
            Value::Json(v) => {
                ToSqlOutput::Owned(v.as_deref().map_or(V::Null, |j| V::Text(j.to_string())))
            }
            other => {
                return Err(rusqlite::Error::ToSqlConversionFailure(
                    format!("no SQLite parameter for {other:?}").into(),
                ));
            }
        })
    }
}

/// A column value as a sea-query value of its storage class. sea-orm's proxy rows want the
/// field's exact variant (an `i32` field takes only `Value::Int`); the vendored sea-orm's
/// `ProxyRow::try_get` narrows these (vendor/README.md), and [`tests`] reads every entity back.
fn value(v: rusqlite::types::ValueRef<'_>) -> Value {
    use rusqlite::types::ValueRef as R;
    match v {
        // Any variant does: a NULL reads as `None` into any `Option` field.
        R::Null => Value::BigInt(None),
        R::Integer(i) => Value::BigInt(Some(i)),
        R::Real(f) => Value::Double(Some(f)),
        R::Text(t) => Value::String(Some(String::from_utf8_lossy(t).into_owned())),
        R::Blob(b) => Value::Bytes(Some(b.to_vec())),
    }
}

fn conn_err(e: rusqlite::Error) -> DbErr {
    DbErr::Conn(RuntimeErr::Internal(e.to_string()))
}

fn exec_err(e: rusqlite::Error) -> DbErr {
    DbErr::Exec(RuntimeErr::Internal(e.to_string()))
}

fn exec_msg(m: String) -> DbErr {
    DbErr::Exec(RuntimeErr::Internal(m))
}

fn query_err(e: rusqlite::Error) -> DbErr {
    DbErr::Query(RuntimeErr::Internal(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::super::entities::*;
    use super::super::{Hot, bootstrap, connect, is_unique_violation, labels, migrate, queries};
    use super::*;
    use sea_orm::{ActiveModelTrait, DatabaseConnection, EntityTrait, Set};

    async fn store() -> (tempfile::TempDir, DatabaseConnection, Hot) {
        let dir = tempfile::tempdir().unwrap();
        let url = format!("sqlite://{}?mode=rwc", dir.path().join("t.db").display());
        let db = connect(&url, None).await.unwrap();
        migrate(&db).await.unwrap();
        bootstrap::ensure_demo(&db, None).await.unwrap();
        let hot = Hot::new(db.clone(), &url, 8).unwrap();
        assert!(hot.lite.is_some(), "a SQLite file gets the fast path");
        (dir, db, hot)
    }

    async fn annotator(db: &DatabaseConnection) -> user::Model {
        let name = super::super::users::UserName::parse("ann").unwrap();
        super::super::users::create(db, &name, None, app::wire::Role::Annotator)
            .await
            .unwrap()
    }

    /// Acknowledged commits must survive a power loss: every connection that can commit, the
    /// lite writer and the pool's, runs `synchronous=FULL` (2); the readers match.
    #[tokio::test]
    async fn every_connection_syncs_commits_fully() {
        use sea_orm::TransactionTrait;
        let (_dir, db, hot) = store().await;
        let lite = hot.lite.as_ref().unwrap();
        let sync = |c: &Conn| -> i64 {
            c.raw(|c| c.query_row("PRAGMA synchronous", [], |r| r.get(0)))
                .unwrap()
        };
        assert_eq!(sync(&lite.writer.lock().await.conn), 2, "writer");
        for r in lite.readers.iter() {
            assert_eq!(sync(r), 2, "reader");
        }
        // Open transactions each hold their own pool connection.
        let mut txns = Vec::new();
        for _ in 0..3 {
            txns.push(db.begin().await.unwrap());
        }
        for t in &txns {
            let row = t
                .query_one_raw(Statement::from_string(
                    DbBackend::Sqlite,
                    "PRAGMA synchronous",
                ))
                .await
                .unwrap()
                .unwrap();
            assert_eq!(row.try_get::<i64>("", "synchronous").unwrap(), 2, "pool");
        }
    }

    /// Every entity reads back through these connections exactly as through sqlx, rows written
    /// by either: the narrowing in the vendored `ProxyRow::try_get` has to give each field its
    /// own type.
    #[tokio::test]
    async fn rows_read_back_as_through_sqlx() {
        let (_dir, db, hot) = store().await;
        let ann = annotator(&db).await;
        super::super::users::create_session(&db, ann.id, "s".repeat(64), 60_000)
            .await
            .unwrap();
        super::super::users::create_api_token(&db, ann.id, "t", "t".repeat(64), Some(i64::MAX))
            .await
            .unwrap();
        project_member::ActiveModel {
            project_id: Set(1),
            user_id: Set(ann.id),
        }
        .insert(&db)
        .await
        .unwrap();
        let p = super::super::projects::by_id(&db, 1).await.unwrap();
        // A lease and a label through the fast path's writer.
        let standing = super::super::gold::standing(&db, &p, ann.id).await.unwrap();
        let (q, _) = queries::lease_next(
            &hot,
            &p,
            ann.id,
            &standing,
            60_000,
            None,
            Default::default(),
        )
        .await
        .unwrap();
        let q = q.expect("the demo has queries");
        let submitted = labels::submit(&hot, &p, &q, ann.id, &serde_json::json!([1, 0]), None)
            .await
            .unwrap();
        assert!(submitted.created);
        let l = submitted.label;
        let reader = hot.reads();
        macro_rules! same {
            ($($entity:ident),+) => {$(
                let pool = $entity::Entity::find().all(&db).await.unwrap();
                let fast = $entity::Entity::find().all(&reader).await.unwrap();
                assert_eq!(pool, fast, stringify!($entity));
            )+};
        }
        same!(
            user,
            session,
            api_token,
            project,
            project_member,
            dataset,
            dataset_block,
            query,
            assignment,
            label,
            episode,
            gold_answer,
            expert_example,
            reward_model
        );
        assert_eq!(label::Entity::find().all(&db).await.unwrap(), vec![l]);
        // The counters the label moved, and an expression column (`MAX`, narrowed to i32).
        assert_eq!(
            super::super::labels::tallies(&reader, 1).await.unwrap(),
            (1, 1)
        );
        assert_eq!(queries::count(&reader, 1).await.unwrap(), 100);
        assert_eq!(
            super::super::users::user_for_api_token(&reader, &"t".repeat(64))
                .await
                .unwrap()
                .map(|(_, u)| u.id),
            Some(ann.id)
        );
    }

    /// A transaction dropped half-way (a cancelled request) rolls back and leaves the writer
    /// ready for the next; constraint errors are the store's unique violations.
    #[tokio::test]
    async fn dropped_transactions_roll_back() {
        let (_dir, db, hot) = store().await;
        let ann = annotator(&db).await;
        {
            let txn = hot.begin_write().await.unwrap();
            txn.execute_unprepared("UPDATE projects SET name = 'gone' WHERE id = 1")
                .await
                .unwrap();
        }
        let txn = hot.begin_write().await.unwrap();
        let dup = txn
            .execute_unprepared(&format!(
                "INSERT INTO project_members (project_id, user_id) VALUES (1, {0}); \
                 INSERT INTO project_members (project_id, user_id) VALUES (1, {0});",
                ann.id
            ))
            .await
            .unwrap_err();
        assert!(is_unique_violation(&dup), "{dup}");
        txn.rollback().await.unwrap();
        let p = super::super::projects::by_id(&db, 1).await.unwrap();
        assert_ne!(p.name, "gone");
        assert!(
            project_member::Entity::find()
                .all(&db)
                .await
                .unwrap()
                .is_empty()
        );
    }

    /// Concurrent transactions share COMMITs; each caller hears of its commit only once the
    /// database file has it (another connection sees the row), and one that fails half-way
    /// takes nothing of the others with it.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn concurrent_writes_share_commits() {
        let (_dir, db, hot) = store().await;
        db.execute_unprepared("CREATE TABLE scratch (v INTEGER NOT NULL UNIQUE)")
            .await
            .unwrap();
        let lite = hot.lite.clone().unwrap();
        let before = lite.writer.lock().await.group;
        let n = 200;
        let tasks: Vec<_> = (0..n)
            .map(|i| {
                let (hot, db) = (hot.clone(), db.clone());
                tokio::spawn(async move {
                    let txn = hot.begin_write().await.unwrap();
                    let insert = format!("INSERT INTO scratch (v) VALUES ({i})");
                    txn.execute_unprepared(&insert).await.unwrap();
                    // Lets the others queue up for the writer meanwhile.
                    tokio::task::yield_now().await;
                    if i % 5 == 0 {
                        let dup = txn.execute_unprepared(&insert).await.unwrap_err();
                        assert!(is_unique_violation(&dup), "{dup}");
                        drop(txn);
                        return;
                    }
                    txn.commit().await.unwrap();
                    let seen = db
                        .query_one_raw(Statement::from_string(
                            DbBackend::Sqlite,
                            format!("SELECT COUNT(*) AS n FROM scratch WHERE v = {i}"),
                        ))
                        .await
                        .unwrap()
                        .unwrap()
                        .try_get::<i64>("", "n")
                        .unwrap();
                    assert_eq!(seen, 1, "row {i} acknowledged but not committed");
                })
            })
            .collect();
        for t in tasks {
            t.await.unwrap();
        }
        let rows: Vec<i64> = db
            .query_all_raw(Statement::from_string(
                DbBackend::Sqlite,
                "SELECT v FROM scratch ORDER BY v",
            ))
            .await
            .unwrap()
            .iter()
            .map(|r| r.try_get::<i64>("", "v").unwrap())
            .collect();
        let want: Vec<i64> = (0..n).filter(|i| i % 5 != 0).collect();
        assert_eq!(rows, want);
        let w = lite.writer.lock().await;
        let commits = w.group - before;
        assert!(!w.open, "the last transaction was committed");
        assert!(
            commits < n as u64 / 4,
            "{commits} transactions for {n} writers: they did not share commits"
        );
    }

    /// A yielding write (handing out a query) lets the writes that ask after it pass: with
    /// the writer busy, three yielding writers and then two ordinary ones ask; the ordinary
    /// ones get the writer after the first yielding one and before the other two.
    #[tokio::test]
    async fn yielding_writes_let_submissions_pass() {
        let (_dir, _db, hot) = store().await;
        let lite = hot.lite.clone().unwrap();
        let order = Arc::new(std::sync::Mutex::new(Vec::new()));
        let busy = lite.begin_write().await.unwrap();
        let mut tasks = Vec::new();
        for (name, yielding) in [
            ("lease 1", true),
            ("lease 2", true),
            ("lease 3", true),
            ("label 1", false),
            ("label 2", false),
        ] {
            let (lite, order) = (lite.clone(), order.clone());
            tasks.push(tokio::spawn(async move {
                let txn = if yielding {
                    lite.begin_yielding_write().await
                } else {
                    lite.begin_write().await
                }
                .unwrap();
                order.lock().unwrap().push(name);
                txn.commit().await.unwrap();
            }));
            // One runtime thread: each task queues before the next one is spawned.
            for _ in 0..3 {
                tokio::task::yield_now().await;
            }
        }
        busy.commit().await.unwrap();
        for t in tasks {
            t.await.unwrap();
        }
        assert_eq!(
            *order.lock().unwrap(),
            ["lease 1", "label 1", "label 2", "lease 2", "lease 3"]
        );
    }

    /// Without the query planner stability guarantee, SQLite re-parses a statement whose
    /// `LIMIT ?` was bound anew, every time (`Conn::open`).
    #[test]
    fn bound_limits_keep_the_prepared_statement() {
        let dir = tempfile::tempdir().unwrap();
        let conn = Conn::open(&dir.path().join("t.db"), false).unwrap();
        let sql = "SELECT 1 AS one LIMIT ?";
        for n in 1..5i64 {
            let stmt = Statement::from_sql_and_values(DbBackend::Sqlite, sql, [n.into()]);
            assert_eq!(conn.rows(&stmt, false).unwrap().len(), 1);
        }
        let reprepared = conn
            .raw(|c| {
                Ok(c.prepare_cached(sql)?
                    .get_status(rusqlite::StatementStatus::RePrepare))
            })
            .unwrap();
        assert_eq!(reprepared, 0);
    }

    #[test]
    fn urls_name_their_file() {
        assert_eq!(
            file_of("sqlite:///tmp/a.db?mode=rwc"),
            Some(PathBuf::from("/tmp/a.db"))
        );
        assert_eq!(file_of("sqlite://unirlhf.db"), Some("unirlhf.db".into()));
        assert_eq!(file_of("sqlite::memory:"), None);
        assert_eq!(file_of("sqlite://x.db?mode=memory"), None);
        assert_eq!(file_of("postgres://h/db"), None);
    }
}
