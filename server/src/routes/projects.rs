//! Projects: list, create (samples the queries), show, members.

use super::{ApiJson, ApiPath};
use crate::auth::{Admin, Caller, CurrentUser};
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::StoreError;
use crate::store::entities::project;
use crate::store::{datasets, people, projects, rounds, users};
use app::wire::{CandidatesAdded, CreateProject, ProjectInfo, ScoredCandidates};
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
    let (p, member) = projects::by_id_with_membership(&state.hot.reads(), id, user.id).await?;
    allow(user, p, member)
}

/// [`accessible`] with the project's gold count and the caller's progress, in the same read.
pub(super) async fn caller_for_next(
    state: &AppState,
    caller: &Caller,
    id: i32,
) -> ApiResult<(
    CurrentUser,
    project::Model,
    usize,
    app::wire::ProjectProgress,
)> {
    let claim = match caller {
        Caller::Checked(user) => {
            let (p, member, gold, progress) =
                projects::for_next(&state.hot.reads(), id, user.id).await?;
            return Ok((user.clone(), allow(user, p, member)?, gold, progress));
        }
        Caller::Claimed(claim) => claim,
    };
    match projects::for_next_checked(&state.hot.reads(), id, &claim.check()).await {
        Ok(f) => {
            let user = CurrentUser::from_account(claim, f.account.ok_or(ApiError::Unauthorized)?)?;
            let p = allow(&user, f.project, f.member)?;
            Ok((user, p, f.gold_queries, f.progress))
        }
        Err(StoreError::NotFound(e)) => {
            // A 404 only for a caller who is let in.
            caller.verify(state).await?;
            Err(StoreError::NotFound(e).into())
        }
        Err(e) => Err(e.into()),
    }
}

/// Admins reach every project, others the active ones they are members of.
fn allow(user: &CurrentUser, p: project::Model, member: bool) -> ApiResult<project::Model> {
    if user.is_admin() {
        return Ok(p);
    }
    if p.archived || !member {
        return Err(ApiError::Forbidden(
            "you are not a member of this project".into(),
        ));
    }
    Ok(p)
}

async fn info(state: &AppState, p: &project::Model, user: &CurrentUser) -> ApiResult<ProjectInfo> {
    let d = datasets::by_id(&state.db, p.dataset_id).await?;
    Ok(projects::info(&state.db, p, &d, user.id, user.is_admin()).await?)
}

/// `GET /api/v1/projects`.
#[utoipa::path(
    get,
    path = "/projects",
    tag = "projects",
    summary = "List the projects the caller may see",
    description = "Any logged-in user: admins see every project, annotators the active projects \
        they are members of. `progress.labelled_by_me` is the caller's.",
    responses((status = 200, description = "The projects", body = [ProjectInfo])),
    security(("bearer" = []), ("session" = [])),
)]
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
#[utoipa::path(
    post,
    path = "/projects",
    tag = "projects",
    summary = "Create a project",
    description = "Admin only. Samples the project's queries from the dataset at once.",
    request_body = CreateProject,
    responses(
        (status = 201, description = "The new project", body = ProjectInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such dataset", body = app::wire::ErrorBody),
        (status = 409, description = "A project of this name exists", body = app::wire::ErrorBody),
        (status = 422, description = "Invalid settings (segment length, sampler, feedback settings, ...)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn create_project(
    State(state): State<AppState>,
    Admin(user): Admin,
    ApiJson(req): ApiJson<CreateProject>,
) -> ApiResult<(StatusCode, Json<ProjectInfo>)> {
    let valid = projects::ValidProject::parse(req).map_err(ApiError::Unprocessable)?;
    let p = projects::create(&state.db, valid, state.settings.gold_key.as_deref()).await?;
    Ok((StatusCode::CREATED, Json(info(&state, &p, &user).await?)))
}

/// `GET /api/v1/projects/{id}`.
#[utoipa::path(
    get,
    path = "/projects/{id}",
    tag = "projects",
    summary = "A project",
    description = "Admins, and members of the project while it is not archived.",
    params(("id" = i32, Path, description = "Project id")),
    responses(
        (status = 200, description = "The project", body = ProjectInfo),
        (status = 403, description = "Not a member of this project", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_project(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<ProjectInfo>> {
    let p = accessible(&state, &user, id).await?;
    Ok(Json(info(&state, &p, &user).await?))
}

#[derive(Deserialize, utoipa::ToSchema)]
pub struct AddMember {
    #[serde(default)]
    user_id: Option<i32>,
    #[serde(default)]
    name: Option<String>,
}

/// `POST /api/v1/projects/{id}/members` (admin): `{"user_id": N}` or `{"name": "..."}`.
#[utoipa::path(
    post,
    path = "/projects/{id}/members",
    tag = "projects",
    summary = "Add a member",
    description = "Admin only. Name the user by `user_id` or `name`.",
    params(("id" = i32, Path, description = "Project id")),
    request_body = AddMember,
    responses(
        (status = 204, description = "The user is a member"),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project or user", body = app::wire::ErrorBody),
        (status = 422, description = "Neither `user_id` nor `name`", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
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
#[utoipa::path(
    delete,
    path = "/projects/{id}/members/{user_id}",
    tag = "projects",
    summary = "Remove a member",
    description = "Admin only. Their labels stay.",
    params(("id" = i32, Path, description = "Project id"), ("user_id" = i32, Path, description = "User id")),
    responses(
        (status = 204, description = "Removed"),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project, or the user is not a member", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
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
#[utoipa::path(
    get,
    path = "/projects/{id}/people",
    tag = "crowd",
    summary = "The project's people and their progress",
    description = "Admin only. Each member (and former member with labels): labels, skips, last \
        activity, accuracy on gold.",
    params(("id" = i32, Path, description = "Project id")),
    responses(
        (status = 200, description = "The people", body = [app::wire::PersonProgress]),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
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
#[utoipa::path(
    patch,
    path = "/projects/{id}",
    tag = "projects",
    summary = "Change a project's settings",
    description = "Admin only. Each field is optional. `archived: true` hides the project from \
        annotators (nothing is deleted); `due: \"\"` clears the due date; `feedback_config` may \
        change only while nothing is encoded against it.",
    params(("id" = i32, Path, description = "Project id")),
    request_body = app::wire::PatchProject,
    responses(
        (status = 200, description = "The project as it is now", body = ProjectInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
        (status = 409, description = "Another project has this name, or `feedback_config` cannot change any more", body = app::wire::ErrorBody),
        (status = 422, description = "An invalid value", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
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
#[utoipa::path(
    get,
    path = "/projects/{id}/timeline",
    tag = "crowd",
    summary = "Labels and completed queries over time",
    description = "Admin only. Cumulative counts at up to 200 instants.",
    params(("id" = i32, Path, description = "Project id")),
    responses(
        (status = 200, description = "The timeline", body = app::wire::Timeline),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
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
#[utoipa::path(
    post,
    path = "/markdown",
    tag = "projects",
    summary = "Preview Markdown as annotators will see it",
    description = "Admin only. Renders and sanitizes instructions or an analysis (at most 200 kB).",
    request_body = app::wire::MarkdownPreview,
    responses(
        (status = 200, description = "The sanitized HTML", body = app::wire::RenderedMarkdown),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 422, description = "Longer than 200 kB", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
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

/// `POST /api/v1/projects/{id}/candidates` (admin): custom sampler scores.
#[utoipa::path(
    post,
    path = "/projects/{id}/candidates",
    tag = "projects",
    summary = "Add the best of scored candidate pairs as queries",
    description = "Admin only; projects with the `custom` sampler. The client scores candidate \
        pairs by its own criterion; the `take` best (each segment once per post while the \
        candidates allow) that are not queries yet become queries, up to `num_queries`. A \
        candidate that is no valid pair fails the whole post.",
    params(("id" = i32, Path, description = "Project id")),
    request_body = ScoredCandidates,
    responses(
        (status = 201, description = "The pairs added, best first", body = CandidatesAdded),
        (status = 403, description = "Not an admin", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
        (status = 422, description = "Not a custom-sampler project, or a bad candidate (named by index)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn add_candidates(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(req): ApiJson<ScoredCandidates>,
) -> ApiResult<(StatusCode, Json<CandidatesAdded>)> {
    let p = projects::by_id(&state.db, id).await?;
    let added = {
        let _guard = state.assign_lock.lock().await;
        rounds::add_scored(&state.db, &p, &req).await?
    };
    Ok((StatusCode::CREATED, Json(added)))
}
