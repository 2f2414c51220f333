//! The one state every handler sees.

use crate::config::Settings;
use axum::extract::FromRef;
use leptos::config::LeptosOptions;
use sea_orm::DatabaseConnection;
use std::sync::Arc;

#[derive(Clone)]
pub struct AppState {
    pub db: DatabaseConnection,
    pub settings: Arc<Settings>,
    pub leptos: LeptosOptions,
    /// Serializes query assignment within this process: on SQLite a transaction cannot hold a
    /// row lock, and two annotators asking at once must never push a query past its overlap.
    pub assign_lock: Arc<tokio::sync::Mutex<()>>,
    /// Wakes the training worker when a run is queued.
    pub training: Arc<tokio::sync::Notify>,
    /// Prometheus counters and histograms of this process.
    pub metrics: Arc<crate::metrics::Metrics>,
    /// Trained models loaded for prediction, by run id.
    pub models: Arc<
        std::sync::Mutex<std::collections::HashMap<i32, Arc<crate::reward::artifact::Artifact>>>,
    >,
}

impl FromRef<AppState> for LeptosOptions {
    fn from_ref(state: &AppState) -> Self {
        state.leptos.clone()
    }
}
