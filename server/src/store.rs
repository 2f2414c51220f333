//! The store: sea-orm entities and the queries the handlers need, on SQLite (embedded default)
//! or PostgreSQL (several replicas) with the same code.

pub mod bootstrap;
pub mod datasets;
pub mod entities;
pub mod examples;
pub mod gold;
pub mod labels;
pub mod lite;
pub mod online;
pub mod people;
pub mod policy_runs;
pub mod projects;
pub mod proposals;
pub mod queries;
pub mod reward_models;
pub mod rounds;
pub mod secrets;
pub mod timeline;
pub mod users;

use migrations::{Migrator, MigratorTrait};
use sea_orm::sqlx::sqlite::{SqliteJournalMode, SqliteSynchronous};
use sea_orm::{
    ConnectOptions, ConnectionTrait, Database, DatabaseConnection, DatabaseTransaction, DbBackend,
    DbErr, ExecResult, QueryResult, Statement,
};
use std::sync::Arc;
use std::time::Duration;

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("{0}")]
    NotFound(String),
    #[error("{0}")]
    Conflict(String),
    /// A crowd rule refuses the caller (e.g. a label to a query never handed to them).
    #[error("{0}")]
    Forbidden(String),
    #[error("{0}")]
    Invalid(String),
    #[error(transparent)]
    Db(#[from] DbErr),
}

pub type StoreResult<T> = Result<T, StoreError>;

/// Connections a process keeps to PostgreSQL by default. More than the database's cores only
/// add context switches: on 2 cores shared with the server, 8 gave more labels per second and
/// a lower p99 than 16 (`scripts/load.sh`, NOTES).
pub const DEFAULT_PG_POOL: u32 = 8;

/// Opens a pool (`pool` connections to PostgreSQL, [`DEFAULT_PG_POOL`] when `None`). SQLite
/// runs in WAL mode with `synchronous=FULL`: an acknowledged commit survives a killed process
/// and a power loss, and readers never block the writer.
pub async fn connect(url: &str, pool: Option<u32>) -> Result<DatabaseConnection, DbErr> {
    let mut opts = ConnectOptions::new(url.to_owned());
    opts.sqlx_logging(false)
        .connect_timeout(Duration::from_secs(10))
        .acquire_timeout(Duration::from_secs(30));
    if url.starts_with("sqlite:") {
        opts.max_connections(8)
            .min_connections(1)
            .map_sqlx_sqlite_opts(|o| {
                o.journal_mode(SqliteJournalMode::Wal)
                    .synchronous(SqliteSynchronous::Full)
                    .busy_timeout(Duration::from_secs(30))
                    .foreign_keys(true)
                    .create_if_missing(true)
            });
    } else {
        opts.max_connections(pool.unwrap_or(DEFAULT_PG_POOL));
    }
    Database::connect(opts).await
}

/// Begins a transaction that will write. On SQLite it takes the write lock at once
/// (`BEGIN IMMEDIATE`): a deferred transaction that reads, then writes after another connection
/// committed, fails at once with `SQLITE_BUSY` instead of waiting for the lock.
pub async fn begin_write(db: &DatabaseConnection) -> Result<sea_orm::DatabaseTransaction, DbErr> {
    use sea_orm::{SqliteTransactionMode, TransactionOptions, TransactionTrait};
    let sqlite = db.get_database_backend() == DbBackend::Sqlite;
    db.begin_with_options(TransactionOptions {
        sqlite_transaction_mode: sqlite.then_some(SqliteTransactionMode::Immediate),
        ..Default::default()
    })
    .await
}

/// The database as the annotators' hot path uses it (who is calling, the project and query, the
/// lease, the label): the sqlx pool, and beside it on a SQLite file the synchronous connections
/// of [`lite`], which run the same statements without sqlx's per-statement thread hand-offs.
#[derive(Clone, Debug)]
pub struct Hot {
    pool: DatabaseConnection,
    lite: Option<Arc<lite::Lite>>,
    /// PostgreSQL: how many leases may hold or wait for pool connections at once. The rest
    /// of the pool stays free for labels, so a label never queues behind a crowd of
    /// hand-outs: finishing work comes before starting new work, as on the lite writer.
    lease_gate: Option<Arc<tokio::sync::Semaphore>>,
}

/// Connections of a PostgreSQL pool that leases leave to the other hot-path work.
pub fn lease_reserve(pool_size: u32) -> u32 {
    (pool_size / 4).max(1)
}

impl Hot {
    /// `url` is the one `pool` was opened with, `pool_size` its connections (PostgreSQL);
    /// open it after migrating.
    pub fn new(pool: DatabaseConnection, url: &str, pool_size: u32) -> Result<Hot, DbErr> {
        let lite = match lite::file_of(url) {
            Some(file) if pool.get_database_backend() == DbBackend::Sqlite => {
                Some(Arc::new(lite::Lite::open(&file)?))
            }
            _ => None,
        };
        let lease_gate = (lite.is_none() && locks_rows(&pool) && pool_size > 1).then(|| {
            let leases = pool_size - lease_reserve(pool_size);
            Arc::new(tokio::sync::Semaphore::new(leases as usize))
        });
        Ok(Hot {
            pool,
            lite,
            lease_gate,
        })
    }

    /// True when this process's hot-path writes already run one at a time (the SQLite
    /// writer connection), so they need no `AppState::assign_lock`; holding that lock while a
    /// write waits for its group commit would keep the others from joining it.
    pub fn serializes_writes(&self) -> bool {
        self.lite.is_some()
    }

    /// True when the hot path's writes need `AppState::assign_lock` to run one at a time: a
    /// SQLite database through the pool only (in memory). The lite writer serializes them
    /// itself, and PostgreSQL runs them side by side under row locks ([`ProjectLock`]).
    pub fn needs_process_lock(&self) -> bool {
        !self.serializes_writes() && !locks_rows(&self.pool)
    }

    /// A connection for reads outside a transaction.
    pub fn reads(&self) -> Reads<'_> {
        match &self.lite {
            Some(l) => Reads::Lite(l.reader()),
            None => Reads::Pool(&self.pool),
        }
    }

    /// [`Hot::begin_write`] that lets the other writes of this process go first
    /// ([`lite::Lite::begin_yielding_write`]); the same on a pool.
    pub async fn begin_yielding_write(&self) -> Result<Txn<'_>, DbErr> {
        if let Some(l) = &self.lite {
            return Ok(Txn::Lite(l.begin_yielding_write().await?));
        }
        let Some(gate) = &self.lease_gate else {
            return Ok(Txn::Pool(begin_write(&self.pool).await?));
        };
        let permit = gate
            .clone()
            .acquire_owned()
            .await
            .map_err(|e| DbErr::Custom(format!("lease gate: {e}")))?;
        Ok(Txn::Gated(GatedTxn {
            txn: begin_write(&self.pool).await?,
            _permit: permit,
        }))
    }

    /// [`begin_write`] on whichever connections this uses.
    pub async fn begin_write(&self) -> Result<Txn<'_>, DbErr> {
        Ok(match &self.lite {
            Some(l) => Txn::Lite(l.begin_write().await?),
            None => Txn::Pool(begin_write(&self.pool).await?),
        })
    }
}

/// See [`Hot::reads`].
pub enum Reads<'a> {
    Pool(&'a DatabaseConnection),
    Lite(&'a lite::Conn),
}

/// See [`Hot::begin_write`]; rolls back when dropped uncommitted.
pub enum Txn<'a> {
    Pool(DatabaseTransaction),
    /// A lease's transaction, holding its place in [`Hot`]'s lease gate until it ends.
    Gated(GatedTxn),
    Lite(lite::LiteTxn<'a>),
}

/// See [`Txn::Gated`].
pub struct GatedTxn {
    txn: DatabaseTransaction,
    _permit: tokio::sync::OwnedSemaphorePermit,
}

impl std::ops::Deref for GatedTxn {
    type Target = DatabaseTransaction;
    fn deref(&self) -> &DatabaseTransaction {
        &self.txn
    }
}

impl Txn<'_> {
    pub async fn commit(self) -> Result<(), DbErr> {
        match self {
            Txn::Pool(t) => t.commit().await,
            Txn::Gated(t) => t.txn.commit().await,
            Txn::Lite(t) => t.commit().await,
        }
    }

    pub async fn rollback(self) -> Result<(), DbErr> {
        match self {
            Txn::Pool(t) => t.rollback().await,
            Txn::Gated(t) => t.txn.rollback().await,
            Txn::Lite(t) => t.rollback(),
        }
    }
}

/// `ConnectionTrait` for an enum of connections, by handing each call to the one it holds.
macro_rules! delegate_connection {
    ($ty:ident, $($variant:ident),+) => {
        #[async_trait::async_trait]
        impl ConnectionTrait for $ty<'_> {
            fn get_database_backend(&self) -> DbBackend {
                match self { $($ty::$variant(c) => c.get_database_backend()),+ }
            }

            async fn execute_raw(&self, stmt: Statement) -> Result<ExecResult, DbErr> {
                match self { $($ty::$variant(c) => c.execute_raw(stmt).await),+ }
            }

            async fn execute_unprepared(&self, sql: &str) -> Result<ExecResult, DbErr> {
                match self { $($ty::$variant(c) => c.execute_unprepared(sql).await),+ }
            }

            async fn query_one_raw(&self, stmt: Statement) -> Result<Option<QueryResult>, DbErr> {
                match self { $($ty::$variant(c) => c.query_one_raw(stmt).await),+ }
            }

            async fn query_all_raw(&self, stmt: Statement) -> Result<Vec<QueryResult>, DbErr> {
                match self { $($ty::$variant(c) => c.query_all_raw(stmt).await),+ }
            }
        }
    };
}
delegate_connection!(Reads, Pool, Lite);
delegate_connection!(Txn, Pool, Gated, Lite);

/// Advisory-lock namespace of the project locks and the startup lock ("unir").
const LOCK_NS: i32 = 0x756e_6972;

pub async fn migrate(db: &DatabaseConnection) -> Result<(), DbErr> {
    Migrator::up(db, None).await
}

/// Held while a server migrates and bootstraps the store, so PostgreSQL replicas that start
/// together take turns: the first migrates and creates the admin and the demo, the others then
/// find nothing to do. A session advisory lock on a connection of its own; a process that dies
/// holding it loses the connection, and with it the lock. Nothing on SQLite (one process).
pub struct StartupLock(Option<DatabaseConnection>);

impl StartupLock {
    pub async fn acquire(url: &str) -> Result<Self, DbErr> {
        if !url.starts_with("postgres") {
            return Ok(StartupLock(None));
        }
        let mut opts = ConnectOptions::new(url.to_owned());
        opts.sqlx_logging(false)
            .max_connections(1)
            .min_connections(1)
            .connect_timeout(Duration::from_secs(10));
        let conn = Database::connect(opts).await?;
        conn.execute_unprepared(&format!("SELECT pg_advisory_lock({LOCK_NS}, -1)"))
            .await?;
        Ok(StartupLock(Some(conn)))
    }

    pub async fn release(self) -> Result<(), DbErr> {
        if let Some(conn) = self.0 {
            conn.execute_unprepared(&format!("SELECT pg_advisory_unlock({LOCK_NS}, -1)"))
                .await?;
            conn.close().await?;
        }
        Ok(())
    }
}

/// How a transaction holds its project ([`lock_project`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProjectLock {
    /// Hand-outs, labels, skips and withdrawals: any number at once, across replicas. Each
    /// locks the query rows it changes ([`lock_query`]), and a hand-out passes over rows
    /// another transaction holds (`FOR UPDATE SKIP LOCKED`), so two annotators never take
    /// the last free place of one query and a busy project is not one queue.
    Shared,
    /// What changes which labels count or how queries are numbered (the gold set, the
    /// settings, examples, imports, appended rounds and pushes): alone in the project.
    Exclusive,
}

impl ProjectLock {
    /// PostgreSQL's transaction-scoped advisory lock function for this mode.
    fn advisory_function(self) -> &'static str {
        match self {
            ProjectLock::Shared => "pg_advisory_xact_lock_shared",
            ProjectLock::Exclusive => "pg_advisory_xact_lock",
        }
    }
}

/// Holds project `project_id` for the rest of `txn`: on PostgreSQL a transaction-scoped
/// advisory lock on it, shared or exclusive ([`ProjectLock`]); PostgreSQL queues a new shared
/// request behind a waiting exclusive one, so an admin's change is not starved by annotators.
/// SQLite has one server process, whose write transactions (`BEGIN IMMEDIATE`, or the lite
/// writer) already run one at a time.
pub async fn lock_project(
    txn: &impl ConnectionTrait,
    project_id: i32,
    how: ProjectLock,
) -> Result<(), DbErr> {
    if txn.get_database_backend() == DbBackend::Postgres {
        let f = how.advisory_function();
        txn.execute_raw(Statement::from_sql_and_values(
            DbBackend::Postgres,
            format!("SELECT {f}($1, $2)"),
            [LOCK_NS.into(), project_id.into()],
        ))
        .await?;
    }
    Ok(())
}

/// Locks query `query_id`'s row for the rest of `txn` (PostgreSQL; SQLite writes one at a
/// time): whatever changes how many labels or leases a query has takes it first, so the counts
/// a transaction reads after it stay true until it commits.
pub async fn lock_query(txn: &impl ConnectionTrait, query_id: i32) -> Result<(), DbErr> {
    if txn.get_database_backend() == DbBackend::Postgres {
        txn.execute_raw(Statement::from_sql_and_values(
            DbBackend::Postgres,
            "SELECT id FROM queries WHERE id = $1 FOR UPDATE",
            [query_id.into()],
        ))
        .await?;
    }
    Ok(())
}

/// [`lock_project`] and then [`lock_query`], in one round trip on PostgreSQL: the advisory lock
/// is taken as the row is read, before the row lock, the order the two calls take them in.
pub async fn lock_project_and_query(
    txn: &impl ConnectionTrait,
    project_id: i32,
    query_id: i32,
    how: ProjectLock,
) -> Result<(), DbErr> {
    if txn.get_database_backend() == DbBackend::Postgres {
        let f = how.advisory_function();
        txn.execute_raw(Statement::from_sql_and_values(
            DbBackend::Postgres,
            format!("SELECT {f}($1, $2), id FROM queries WHERE id = $3 FOR UPDATE"),
            [LOCK_NS.into(), project_id.into(), query_id.into()],
        ))
        .await?;
    }
    Ok(())
}

/// Whether hot-path transactions on `db` run side by side and lock rows ([`ProjectLock`]):
/// PostgreSQL. Else they run one at a time.
pub fn locks_rows(db: &impl ConnectionTrait) -> bool {
    db.get_database_backend() == DbBackend::Postgres
}

/// The `n`-th (1-based) bind placeholder in raw SQL for this backend.
/// The first row of a raw statement (`sql` written with [`ph`] placeholders).
pub(crate) async fn one_row<const N: usize>(
    db: &impl ConnectionTrait,
    sql: String,
    values: [sea_orm::Value; N],
) -> StoreResult<Option<sea_orm::QueryResult>> {
    let backend = db.get_database_backend();
    Ok(db
        .query_one_raw(Statement::from_sql_and_values(backend, sql, values))
        .await?)
}

pub(crate) fn ph(backend: DbBackend, n: usize) -> String {
    match backend {
        DbBackend::Postgres => format!("${n}"),
        _ => format!("?{n}"),
    }
}

/// True when a database error is a unique-constraint violation (a concurrent duplicate).
pub(crate) fn is_unique_violation(e: &DbErr) -> bool {
    use sea_orm::RuntimeErr::Internal;
    matches!(
        e.sql_err(),
        Some(sea_orm::SqlErr::UniqueConstraintViolation(_))
    ) || matches!(e, DbErr::Exec(Internal(m)) | DbErr::Query(Internal(m)) if m.starts_with(lite::UNIQUE))
}
