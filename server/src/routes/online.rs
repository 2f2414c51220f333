//! Online runs for an RL agent that asks humans while it trains: create the run, push
//! segments of its rollouts, read the labels annotators give them, and find the newest reward
//! model (then `POST /reward-models/{id}/predict` for rewards of a replay buffer).

use super::{ApiJson, ApiPath, ApiQuery};
use crate::auth::Admin;
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::entities::project;
use crate::store::{online, projects};
use app::wire::{CreateOnlineRun, OnlineLabel, OnlineRunInfo, PushSegments, PushedInfo};
use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::Deserialize;

/// The run's project, or 404 for projects that are not online runs.
async fn run_of(state: &AppState, id: i32) -> ApiResult<project::Model> {
    let p = projects::by_id(&state.db, id).await?;
    if online::settings(&p).is_none() {
        return Err(ApiError::NotFound(format!(
            "project {id} is not an online run"
        )));
    }
    Ok(p)
}

/// `POST /api/v1/online-runs` (admin).
#[utoipa::path(
    post,
    path = "/online-runs",
    tag = "online",
    summary = "Create an online run",
    description = "Admin only (an RL training process holds an admin API token). Makes an empty \
        dataset and a comparative project over it; annotators who are members see its queries, \
        newest first. Every `online.retrain_every` labels a reward model is retrained.",
    request_body = CreateOnlineRun,
    responses(
        (status = 201, description = "Created", body = OnlineRunInfo),
        (status = 403, description = "Not an admin", body = app::wire::ErrorBody),
        (status = 409, description = "The name is taken", body = app::wire::ErrorBody),
        (status = 422, description = "A setting out of range", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn create_online_run(
    State(state): State<AppState>,
    _admin: Admin,
    ApiJson(req): ApiJson<CreateOnlineRun>,
) -> ApiResult<(StatusCode, Json<OnlineRunInfo>)> {
    let p = online::create(&state.db, req, state.settings.gold_key.as_deref()).await?;
    Ok((
        StatusCode::CREATED,
        Json(online::info(&state.db, &p).await?),
    ))
}

/// `GET /api/v1/online-runs/{id}` (admin).
#[utoipa::path(
    get,
    path = "/online-runs/{id}",
    tag = "online",
    summary = "An online run's state",
    description = "Admin only. Segment, query and label counts, and the newest retrained model.",
    params(("id" = i32, Path, description = "The run's project id")),
    responses(
        (status = 200, description = "The run", body = OnlineRunInfo),
        (status = 403, description = "Not an admin", body = app::wire::ErrorBody),
        (status = 404, description = "No such online run", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_online_run(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<OnlineRunInfo>> {
    let p = run_of(&state, id).await?;
    Ok(Json(online::info(&state.db, &p).await?))
}

/// `POST /api/v1/online-runs/{id}/segments` (admin).
#[utoipa::path(
    post,
    path = "/online-runs/{id}/segments",
    tag = "online",
    summary = "Push segments into the feedback buffer",
    description = "Admin only. Each segment has exactly the run's `segment_length` steps. They \
        are numbered in push order from 0 and paired into queries in that order. All or nothing.",
    params(("id" = i32, Path, description = "The run's project id")),
    request_body = PushSegments,
    responses(
        (status = 201, description = "Stored", body = PushedInfo),
        (status = 403, description = "Not an admin", body = app::wire::ErrorBody),
        (status = 404, description = "No such online run", body = app::wire::ErrorBody),
        (status = 422, description = "A segment of the wrong shape, named by its index", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn push_segments(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(req): ApiJson<PushSegments>,
) -> ApiResult<(StatusCode, Json<PushedInfo>)> {
    let p = run_of(&state, id).await?;
    let pushed = {
        // Appends rewrite the dataset's last block: one writer at a time.
        let _guard = state.assign_lock.lock().await;
        online::push(&state.db, &p, &req.segments).await?
    };
    Ok((StatusCode::CREATED, Json(pushed)))
}

#[derive(Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct LabelsParams {
    /// Only labels with a larger id (the last id the client has seen).
    #[serde(default)]
    after: i32,
    /// At most this many (default 1000).
    #[serde(default = "thousand")]
    limit: u64,
}

fn thousand() -> u64 {
    1000
}

/// `GET /api/v1/online-runs/{id}/labels?after=ID` (admin).
#[utoipa::path(
    get,
    path = "/online-runs/{id}/labels",
    tag = "online",
    summary = "New labels of an online run",
    description = "Admin only. Labels after `after`, oldest first, with the segments they \
        compare in the run's numbering; poll with the last id seen.",
    params(("id" = i32, Path, description = "The run's project id"), LabelsParams),
    responses(
        (status = 200, description = "The labels", body = [OnlineLabel]),
        (status = 403, description = "Not an admin", body = app::wire::ErrorBody),
        (status = 404, description = "No such online run", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn list_online_labels(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<LabelsParams>,
) -> ApiResult<Json<Vec<OnlineLabel>>> {
    let p = run_of(&state, id).await?;
    let limit = params.limit.clamp(1, 10_000);
    Ok(Json(
        online::labels_after(&state.db, &p, params.after, limit).await?,
    ))
}
