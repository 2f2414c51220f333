//! The annotator's queue: the next query, a query's segments, skipping.

use super::projects::accessible;
use super::{ApiPath, ApiQuery};
use crate::auth::{Admin, CurrentUser};
use crate::dataset::segment::segment_data;
use crate::error::ApiResult;
use crate::state::AppState;
use crate::store::entities::{project, query};
use crate::store::{datasets, gold, projects, proposals, queries};
use app::wire::{NextQuery, QueryInfo, QuerySegments};
use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::Deserialize;

/// The query and its project, if the caller may work on it.
pub(super) async fn accessible_query(
    state: &AppState,
    user: &CurrentUser,
    id: i32,
) -> ApiResult<(query::Model, project::Model)> {
    let q = queries::by_id(&state.db, id).await?;
    let p = accessible(state, user, q.project_id).await?;
    Ok((q, p))
}

#[derive(Deserialize)]
pub struct NextParams {
    /// A query the caller holds and is still working on: give the one after it (prefetch).
    after: Option<i32>,
}

/// `GET /api/v1/projects/{id}/next[?after=QUERY]`: the caller's current query (leased to them),
/// or with `after`, the one to show after that one, so a browser can load it in advance.
pub async fn get_next_query(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<NextParams>,
) -> ApiResult<Json<NextQuery>> {
    let p = accessible(&state, &user, id).await?;
    let lease_ms = state.settings.lease_ttl.as_millis() as i64;
    let paused = gold::is_paused(&state.db, &p, user.id).await?;
    let next = if paused {
        None
    } else {
        let _guard = state.assign_lock.lock().await;
        queries::next_for(&state.db, &p, user.id, lease_ms, params.after).await?
    };
    let progress = projects::progress(&state.db, &p, user.id).await?;
    Ok(Json(NextQuery {
        query: next.map(|q| queries::info(&q, &p)),
        progress,
        paused,
    }))
}

#[derive(Deserialize)]
pub struct ExpertQueueParams {
    after: Option<i32>,
}

/// `GET /api/v1/projects/{id}/expert-queue[?after=QUERY]` (admin): the next query that is not
/// gold or an expert example yet, for the admin to answer as one; nothing is leased.
pub async fn get_expert_queue(
    State(state): State<AppState>,
    Admin(user): Admin,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<ExpertQueueParams>,
) -> ApiResult<Json<NextQuery>> {
    let p = projects::by_id(&state.db, id).await?;
    let next = queries::next_unvetted(&state.db, &p, params.after).await?;
    let progress = projects::progress(&state.db, &p, user.id).await?;
    Ok(Json(NextQuery {
        query: next.map(|q| queries::info(&q, &p)),
        progress,
        paused: false,
    }))
}

/// `GET /api/v1/queries/{id}`.
pub async fn get_query(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<QueryInfo>> {
    let (q, p) = accessible_query(&state, &user, id).await?;
    Ok(Json(queries::info(&q, &p)))
}

/// `GET /api/v1/queries/{id}/segments`: the segments' step data (one or two), ready for the
/// players.
pub async fn get_query_segments(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<QuerySegments>> {
    let (q, p) = accessible_query(&state, &user, id).await?;
    let d = datasets::by_id(&state.db, p.dataset_id).await?;
    let mut segments = Vec::with_capacity(2);
    for start in queries::starts(&q) {
        let steps = datasets::read_steps(&state.db, &d, start, i64::from(q.length)).await?;
        let proposals = proposals::for_segment(&state.db, &d, start, i64::from(q.length)).await?;
        segments.push(segment_data(
            &d,
            start,
            q.length,
            &steps,
            user.is_admin(),
            proposals,
        ));
    }
    Ok(Json(QuerySegments {
        query_id: q.id,
        render: datasets::render_hint(&d),
        segments,
    }))
}

/// `POST /api/v1/queries/{id}/skip`.
pub async fn skip_query(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<StatusCode> {
    let (q, _) = accessible_query(&state, &user, id).await?;
    let _guard = state.assign_lock.lock().await;
    queries::skip(&state.db, q.id, user.id).await?;
    Ok(StatusCode::NO_CONTENT)
}
