//! The one state every handler sees.

use crate::config::Settings;
use crate::store::queries::Frontier;
use axum::extract::FromRef;
use leptos::config::LeptosOptions;
use sea_orm::DatabaseConnection;
use std::sync::Arc;

#[derive(Clone)]
pub struct AppState {
    pub db: DatabaseConnection,
    /// What the annotators' requests run on (on a SQLite file, synchronous connections).
    pub hot: crate::store::Hot,
    /// Step blocks read for the annotators' segments.
    pub blocks: crate::store::datasets::BlockCache,
    pub settings: Arc<Settings>,
    pub leptos: LeptosOptions,
    /// Serializes query assignment within this process: on SQLite a transaction cannot hold a
    /// row lock, and two annotators asking at once must never push a query past its overlap.
    /// The hot path takes it through [`AppState::lock_hot_writes`]; appends always do.
    pub assign_lock: Arc<tokio::sync::Mutex<()>>,
    /// Wakes the training worker when a run is queued.
    pub training: Arc<tokio::sync::Notify>,
    /// Per project, where its open queries begin (`queries::first_open`) and when that was
    /// read: a lower bound that only labels move forward. This process resets it when a label is
    /// withdrawn or the gold set or examples change; another replica's changes are picked up
    /// when it is older than [`OPEN_FROM_TTL`].
    pub open_from: Arc<std::sync::Mutex<OpenFrom>>,
    /// Login attempts on names no account has (real accounts keep theirs in the store).
    pub login_throttle: Arc<crate::auth::throttle::UnknownNames>,
    /// Bounds the argon2 hashes computed at once (`Settings::password_checks`), so a login
    /// flood cannot take every core and all memory.
    pub password_checks: Arc<tokio::sync::Semaphore>,
    /// Prometheus counters and histograms of this process.
    pub metrics: Arc<crate::metrics::Metrics>,
    /// Trained models loaded for prediction, by run id.
    pub models: Arc<
        std::sync::Mutex<std::collections::HashMap<i32, Arc<crate::reward::artifact::Artifact>>>,
    >,
    /// The numbers annotators see for queries ([`crate::crowd::handles`]).
    pub handles: Arc<crate::crowd::handles::QueryHandles>,
}

/// See [`AppState::open_from`].
#[derive(Default)]
pub struct OpenFrom {
    bounds: std::collections::HashMap<i32, Bounds>,
    /// Counts the resets, so a bound read before one is not stored after it (leases run
    /// concurrently with a withdrawal on SQLite, see [`AppState::lock_hot_writes`]).
    epoch: u64,
}

/// A project's cached [`Frontier`] and since when each part holds.
struct Bounds {
    from: Frontier,
    open_since: std::time::Instant,
}

/// How long a cached [`AppState::open_from`] is trusted.
pub const OPEN_FROM_TTL: std::time::Duration = std::time::Duration::from_secs(30);

impl AppState {
    /// Where a project's open queries begin, as cached (from 0 when unknown or stale), and
    /// the epoch to hand back to [`AppState::remember_open_from`].
    pub fn open_from(&self, project_id: i32) -> (Frontier, u64) {
        let Ok(m) = self.open_from.lock() else {
            return (Frontier::default(), u64::MAX);
        };
        let from = m
            .bounds
            .get(&project_id)
            .filter(|b| b.open_since.elapsed() < OPEN_FROM_TTL)
            .map_or_else(Frontier::default, |b| b.from);
        (from, m.epoch)
    }

    /// Remembers where the project's open queries begin, read at `epoch`; nothing when a
    /// reset came in between.
    pub fn remember_open_from(&self, project_id: i32, from: Frontier, epoch: u64) {
        if let Ok(mut m) = self.open_from.lock() {
            if m.epoch != epoch {
                return;
            }
            // An unchanged bound keeps its age, so a stale one (another replica's labels
            // withdrawn) is re-read in time.
            let open_since = m
                .bounds
                .get(&project_id)
                .filter(|b| b.from.open == from.open)
                .map_or_else(std::time::Instant::now, |b| b.open_since);
            m.bounds.insert(project_id, Bounds { from, open_since });
        }
    }

    /// Forgets where a project's open queries begin (a query before it may have opened
    /// again); `None` forgets it for every project.
    pub fn reset_open_from(&self, project_id: Option<i32>) {
        if let Ok(mut m) = self.open_from.lock() {
            m.epoch += 1;
            match project_id {
                Some(id) => {
                    m.bounds.remove(&id);
                }
                None => m.bounds.clear(),
            }
        }
    }

    /// Serializes query assignment, label submission, skips and withdrawals where the store
    /// does not already: on a SQLite file the writer connection runs the hot path's writes one
    /// at a time, and holding a lock across their group commit would keep them from sharing
    /// it; PostgreSQL runs them side by side under row locks (`store::ProjectLock`).
    pub async fn lock_hot_writes(&self) -> Option<tokio::sync::MutexGuard<'_, ()>> {
        if self.hot.needs_process_lock() {
            Some(self.assign_lock.lock().await)
        } else {
            None
        }
    }
}

impl FromRef<AppState> for LeptosOptions {
    fn from_ref(state: &AppState) -> Self {
        state.leptos.clone()
    }
}
