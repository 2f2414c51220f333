//! Accounts (admins only): list, create, deactivate, set a password.

use super::{ApiJson, ApiPath};
use crate::auth::{Admin, login};
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::{self, projects, users};
use app::wire::{PatchUser, Role, UserInfo};
use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::Deserialize;

/// `GET /api/v1/users` (admin).
#[utoipa::path(
    get,
    path = "/users",
    tag = "users",
    summary = "List the accounts",
    description = "Admin only.",
    responses(
        (status = 200, description = "Every account", body = [UserInfo]),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn list_users(
    State(state): State<AppState>,
    _admin: Admin,
) -> ApiResult<Json<Vec<UserInfo>>> {
    Ok(Json(
        users::list(&state.db)
            .await?
            .iter()
            .map(users::info)
            .collect(),
    ))
}

#[derive(Deserialize, utoipa::ToSchema)]
pub struct CreateUser {
    name: String,
    password: String,
    #[serde(default = "annotator")]
    role: Role,
    /// Projects the new user joins.
    #[serde(default)]
    projects: Vec<i32>,
}

fn annotator() -> Role {
    Role::Annotator
}

/// `POST /api/v1/users` (admin).
#[utoipa::path(
    post,
    path = "/users",
    tag = "users",
    summary = "Create an account",
    description = "Admin only. The new user (an annotator unless `role` says otherwise) joins \
        the projects listed.",
    request_body = CreateUser,
    responses(
        (status = 201, description = "The new account", body = UserInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "A listed project does not exist", body = app::wire::ErrorBody),
        (status = 409, description = "A user of this name exists", body = app::wire::ErrorBody),
        (status = 422, description = "Invalid name or a too weak password", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn create_user(
    State(state): State<AppState>,
    _admin: Admin,
    ApiJson(req): ApiJson<CreateUser>,
) -> ApiResult<(StatusCode, Json<UserInfo>)> {
    let name = users::UserName::parse(&req.name).map_err(ApiError::Unprocessable)?;
    users::check_password(&req.password).map_err(ApiError::Unprocessable)?;
    for &p in &req.projects {
        projects::by_id(&state.db, p).await?;
    }
    let hash = login::hash_password(&state, &req.password).await?;
    let user = users::create(&state.db, &name, Some(hash), req.role).await?;
    for p in req.projects {
        projects::add_member(&state.db, p, user.id).await?;
    }
    Ok((StatusCode::CREATED, Json(users::info(&user))))
}

/// `PATCH /api/v1/users/{id}` (admin): deactivates (or reactivates) an account, or sets its
/// password; either logs it out everywhere.
#[utoipa::path(
    patch,
    path = "/users/{id}",
    tag = "users",
    summary = "Deactivate or reactivate an account, or set its password",
    description = "Admin only. A deactivated account is logged out everywhere and can neither \
        log in nor use its tokens; its labels stay. A new `password` revokes all the account's \
        sessions and API tokens and forgets its failed logins.",
    params(("id" = i32, Path, description = "User id")),
    request_body = PatchUser,
    responses(
        (status = 200, description = "The account as it is now", body = UserInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such user", body = app::wire::ErrorBody),
        (status = 422, description = "Admins cannot deactivate themselves; a too weak password", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn patch_user(
    State(state): State<AppState>,
    admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(req): ApiJson<PatchUser>,
) -> ApiResult<Json<UserInfo>> {
    let mut u = users::by_id(&state.db, id)
        .await?
        .ok_or_else(|| ApiError::NotFound(format!("no user {id}")))?;
    if req.active == Some(false) && id == admin.0.id {
        return Err(ApiError::Unprocessable(
            "you cannot deactivate yourself".into(),
        ));
    }
    if let Some(pw) = &req.password {
        users::check_password(pw).map_err(ApiError::Unprocessable)?;
        let hash = login::hash_password(&state, pw).await?;
        let txn = store::begin_write(&state.db).await?;
        users::replace_password(&txn, id, hash, None).await?;
        txn.commit().await?;
    }
    if let Some(active) = req.active {
        u = users::set_active(&state.db, id, active).await?;
    }
    Ok(Json(users::info(&u)))
}
