//! `GET /healthz`: 200 once the store is migrated and answers. `GET /readyz`: the same for load
//! balancers, answering 503 with the reason (store unreachable, migrations pending) instead
//! of an opaque 500.

use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use axum::Json;
use axum::extract::State;
use sea_orm::ConnectionTrait;

pub async fn get_health(State(state): State<AppState>) -> ApiResult<Json<serde_json::Value>> {
    state.db.execute_unprepared("SELECT 1").await?;
    Ok(Json(serde_json::json!({ "status": "ok" })))
}

pub async fn get_ready(State(state): State<AppState>) -> ApiResult<Json<serde_json::Value>> {
    use migrations::{Migrator, MigratorTrait};
    if let Err(e) = state.db.execute_unprepared("SELECT 1").await {
        tracing::warn!(error = %e, "readiness: the store does not answer");
        return Err(ApiError::Unavailable("the store does not answer".into()));
    }
    let pending = Migrator::get_pending_migrations(&state.db)
        .await
        .map_err(|e| ApiError::Unavailable(format!("cannot read the migrations: {e}")))?;
    if !pending.is_empty() {
        return Err(ApiError::Unavailable(format!(
            "{} migrations are pending",
            pending.len()
        )));
    }
    Ok(Json(serde_json::json!({ "status": "ready" })))
}
