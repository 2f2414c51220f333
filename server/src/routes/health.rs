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

/// `GET /metrics` (admins; Prometheus scrapes with an admin's bearer token).
pub async fn get_metrics(
    State(state): State<AppState>,
    _admin: crate::auth::Admin,
) -> ApiResult<([(axum::http::HeaderName, &'static str); 1], String)> {
    use crate::store::entities::{label, reward_model};
    use sea_orm::{ColumnTrait, EntityTrait, PaginatorTrait, QuerySelect};
    let m = &state.metrics;
    m.labels_in_store
        .set(label::Entity::find().count(&state.db).await? as i64);
    let by_status: Vec<(String, i64)> = reward_model::Entity::find()
        .select_only()
        .column(reward_model::Column::Status)
        .column_as(reward_model::Column::Id.count(), "n")
        .group_by(reward_model::Column::Status)
        .into_tuple()
        .all(&state.db)
        .await?;
    for status in ["queued", "running", "succeeded", "failed", "cancelled"] {
        let n = by_status
            .iter()
            .find(|(s, _)| s == status)
            .map_or(0, |r| r.1);
        m.training_runs.with_label_values(&[status]).set(n);
    }
    let body = m.render().map_err(crate::error::ApiError::internal)?;
    Ok((
        [(
            axum::http::header::CONTENT_TYPE,
            "text/plain; version=0.0.4; charset=utf-8",
        )],
        body,
    ))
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
