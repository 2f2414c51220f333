//! Projects: list, create (samples the queries), show, members.

use super::{ApiJson, ApiPath};
use crate::auth::{Admin, CurrentUser};
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::entities::project;
use crate::store::{datasets, people, projects, users};
use app::wire::{CreateProject, ProjectInfo};
use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::Deserialize;

/// The project, if the caller may work on it: admins always, annotators when they are members
/// of an active project.
pub(super) async fn accessible(
    state: &AppState,
    user: &CurrentUser,
    id: i32,
) -> ApiResult<project::Model> {
    let p = projects::by_id(&state.db, id).await?;
    if user.is_admin() {
        return Ok(p);
    }
    if p.archived || !projects::is_member(&state.db, id, user.id).await? {
        return Err(ApiError::Forbidden(
            "you are not a member of this project".into(),
        ));
    }
    Ok(p)
}

async fn info(state: &AppState, p: &project::Model, user: &CurrentUser) -> ApiResult<ProjectInfo> {
    let d = datasets::by_id(&state.db, p.dataset_id).await?;
    Ok(projects::info(&state.db, p, &d, user.id).await?)
}

/// `GET /api/v1/projects`.
pub async fn list_projects(
    State(state): State<AppState>,
    user: CurrentUser,
) -> ApiResult<Json<Vec<ProjectInfo>>> {
    let mut out = Vec::new();
    for p in projects::visible_to(&state.db, user.id, user.is_admin()).await? {
        out.push(info(&state, &p, &user).await?);
    }
    Ok(Json(out))
}

/// `POST /api/v1/projects` (admin).
pub async fn create_project(
    State(state): State<AppState>,
    Admin(user): Admin,
    ApiJson(req): ApiJson<CreateProject>,
) -> ApiResult<(StatusCode, Json<ProjectInfo>)> {
    let valid = projects::ValidProject::parse(req).map_err(ApiError::Unprocessable)?;
    let p = projects::create(&state.db, valid).await?;
    Ok((StatusCode::CREATED, Json(info(&state, &p, &user).await?)))
}

/// `GET /api/v1/projects/{id}`.
pub async fn get_project(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<ProjectInfo>> {
    let p = accessible(&state, &user, id).await?;
    Ok(Json(info(&state, &p, &user).await?))
}

#[derive(Deserialize)]
pub struct AddMember {
    #[serde(default)]
    user_id: Option<i32>,
    #[serde(default)]
    name: Option<String>,
}

/// `POST /api/v1/projects/{id}/members` (admin): `{"user_id": N}` or `{"name": "..."}`.
pub async fn add_member(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(req): ApiJson<AddMember>,
) -> ApiResult<StatusCode> {
    let p = projects::by_id(&state.db, id).await?;
    let user = match (req.user_id, req.name) {
        (Some(uid), _) => users::by_id(&state.db, uid).await?,
        (None, Some(name)) => users::by_name(&state.db, &name).await?,
        (None, None) => return Err(ApiError::Unprocessable("give `user_id` or `name`".into())),
    }
    .ok_or_else(|| ApiError::NotFound("no such user".into()))?;
    projects::add_member(&state.db, p.id, user.id).await?;
    Ok(StatusCode::NO_CONTENT)
}

/// `DELETE /api/v1/projects/{id}/members/{user_id}` (admin): takes an annotator off the project;
/// their labels stay.
pub async fn delete_member(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath((id, user_id)): ApiPath<(i32, i32)>,
) -> ApiResult<StatusCode> {
    let p = projects::by_id(&state.db, id).await?;
    if people::remove_member(&state.db, p.id, user_id).await? {
        Ok(StatusCode::NO_CONTENT)
    } else {
        Err(ApiError::NotFound(format!(
            "user {user_id} is not in this project"
        )))
    }
}

/// `GET /api/v1/projects/{id}/people` (admin): each member's labels, skips, last activity and
/// standing on gold.
pub async fn list_people(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<Vec<app::wire::PersonProgress>>> {
    let p = projects::by_id(&state.db, id).await?;
    Ok(Json(people::progress(&state.db, &p).await?))
}

/// `PATCH /api/v1/projects/{id}` (admin): rename, instructions, fps, overlap, quality settings,
/// due date, archive (archived projects disappear for annotators; nothing is deleted).
pub async fn patch_project(
    State(state): State<AppState>,
    Admin(user): Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(req): ApiJson<app::wire::PatchProject>,
) -> ApiResult<Json<ProjectInfo>> {
    let p = projects::update(&state.db, id, req).await?;
    Ok(Json(info(&state, &p, &user).await?))
}

/// `GET /api/v1/projects/{id}/timeline` (admin): labels and completed queries over time.
pub async fn get_timeline(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<app::wire::Timeline>> {
    let p = projects::by_id(&state.db, id).await?;
    Ok(Json(crate::store::timeline::timeline(&state.db, &p).await?))
}

/// `POST /api/v1/markdown` (admin): instructions or an analysis rendered as annotators will see
/// them (sanitized), for the editors' preview.
pub async fn render_markdown(
    _admin: Admin,
    ApiJson(req): ApiJson<app::wire::MarkdownPreview>,
) -> ApiResult<Json<app::wire::RenderedMarkdown>> {
    if req.markdown.len() > 200_000 {
        return Err(ApiError::Unprocessable(
            "markdown is limited to 200 kB".into(),
        ));
    }
    Ok(Json(app::wire::RenderedMarkdown {
        html: app::markdown::render_markdown(&req.markdown),
    }))
}
