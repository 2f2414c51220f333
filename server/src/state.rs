//! The one state every handler sees.

use crate::config::Settings;
use axum::extract::FromRef;
use leptos::config::LeptosOptions;
use sea_orm::DatabaseConnection;
use std::sync::Arc;

#[derive(Clone)]
pub struct AppState {
    pub db: DatabaseConnection,
    /// What the annotators' requests run on (on a SQLite file, synchronous connections).
    pub hot: crate::store::Hot,
    pub settings: Arc<Settings>,
    pub leptos: LeptosOptions,
    /// Serializes query assignment within this process: on SQLite a transaction cannot hold a
    /// row lock, and two annotators asking at once must never push a query past its overlap.
    pub assign_lock: Arc<tokio::sync::Mutex<()>>,
    /// Wakes the training worker when a run is queued.
    pub training: Arc<tokio::sync::Notify>,
    /// Per project, where its open queries begin (`queries::first_open`) and when that was
    /// read: a lower bound that only labels move forward. This process resets it when a label is
    /// withdrawn or the gold set or examples change; another replica's changes are picked up
    /// when it is older than [`OPEN_FROM_TTL`].
    pub open_from: Arc<std::sync::Mutex<std::collections::HashMap<i32, (i32, std::time::Instant)>>>,
    /// Wrong-password counts per account name.
    pub login_throttle: Arc<crate::auth::throttle::LoginThrottle>,
    /// Prometheus counters and histograms of this process.
    pub metrics: Arc<crate::metrics::Metrics>,
    /// Trained models loaded for prediction, by run id.
    pub models: Arc<
        std::sync::Mutex<std::collections::HashMap<i32, Arc<crate::reward::artifact::Artifact>>>,
    >,
}

/// How long a cached [`AppState::open_from`] is trusted.
pub const OPEN_FROM_TTL: std::time::Duration = std::time::Duration::from_secs(30);

impl AppState {
    /// The cached start of a project's open queries (0 when unknown or stale).
    pub fn open_from(&self, project_id: i32) -> i32 {
        self.open_from
            .lock()
            .ok()
            .and_then(|m| m.get(&project_id).copied())
            .filter(|(_, at)| at.elapsed() < OPEN_FROM_TTL)
            .map_or(0, |(o, _)| o)
    }

    /// Remembers where the project's open queries begin; `None` forgets it (a query before it
    /// may have opened again).
    pub fn set_open_from(&self, project_id: i32, ordinal: Option<i32>) {
        if let Ok(mut m) = self.open_from.lock() {
            match ordinal {
                Some(o) => {
                    let at = m
                        .get(&project_id)
                        .filter(|(old, _)| *old == o)
                        .map(|(_, at)| *at);
                    // Unchanged values keep their age, so a stale bound is re-read in time.
                    m.insert(project_id, (o, at.unwrap_or_else(std::time::Instant::now)));
                }
                None => {
                    m.remove(&project_id);
                }
            }
        }
    }
}

impl FromRef<AppState> for LeptosOptions {
    fn from_ref(state: &AppState) -> Self {
        state.leptos.clone()
    }
}
