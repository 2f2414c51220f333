//! The caller's API tokens: create (optionally expiring), list, revoke. Each account manages
//! its own only; someone else's token is answered 404, for admins too (an admin cuts off
//! another account's tokens by deactivating it or setting its password, `PATCH /users/{id}`).

use super::{ApiJson, ApiPath};
use crate::auth::{CurrentUser, token};
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::{entities::api_token, users};
use app::wire::{ApiTokenInfo, CreateToken, TokenCreated};
use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;

const MS_PER_DAY: i64 = 24 * 3600 * 1000;
const MAX_EXPIRY_DAYS: u32 = 3650;

fn info(t: &api_token::Model) -> ApiTokenInfo {
    ApiTokenInfo {
        id: t.id,
        name: t.name.clone(),
        created_at: crate::rfc3339(t.created_at),
        expires_at: t.expires_at.map(crate::rfc3339),
        last_used_at: t.last_used_at.map(crate::rfc3339),
    }
}

/// `POST /api/v1/tokens`: an API token for the caller.
#[utoipa::path(
    post,
    path = "/tokens",
    tag = "auth",
    summary = "Create an API token for the caller",
    description = "Any logged-in user. The token acts as its owner (`Authorization: Bearer \
        urlhf_...`) until it expires (`expires_in_days`, else never), is revoked, the owner's \
        password changes, or the account is deactivated; it is shown only in this answer (the \
        store keeps its hash).",
    request_body = CreateToken,
    responses(
        (status = 201, description = "The new token", body = TokenCreated),
        (status = 422, description = "The name is empty or longer than 128 characters, or \
            `expires_in_days` is not 1 to 3650", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn create_token(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiJson(req): ApiJson<CreateToken>,
) -> ApiResult<(StatusCode, Json<TokenCreated>)> {
    let name = req.name.unwrap_or_else(|| "api".into());
    let name = name.trim().to_owned();
    if name.is_empty() || name.chars().count() > 128 {
        return Err(ApiError::Unprocessable(
            "token name must have 1 to 128 characters".into(),
        ));
    }
    let expires_at = match req.expires_in_days {
        None => None,
        Some(d) if (1..=MAX_EXPIRY_DAYS).contains(&d) => {
            Some(crate::now_ms() + i64::from(d) * MS_PER_DAY)
        }
        Some(_) => {
            return Err(ApiError::Unprocessable(format!(
                "expires_in_days must be 1 to {MAX_EXPIRY_DAYS}"
            )));
        }
    };
    let secret = token::generate_api_token();
    let t = users::create_api_token(&state.db, user.id, &name, token::hash(&secret), expires_at)
        .await?;
    Ok((
        StatusCode::CREATED,
        Json(TokenCreated {
            id: t.id,
            name,
            token: secret,
            expires_at: t.expires_at.map(crate::rfc3339),
        }),
    ))
}

/// `GET /api/v1/tokens`: the caller's tokens.
#[utoipa::path(
    get,
    path = "/tokens",
    tag = "auth",
    summary = "List the caller's API tokens",
    description = "Any logged-in user: their own tokens, oldest first, without the secrets. \
        `last_used_at` is kept to the minute.",
    responses((status = 200, description = "The caller's tokens", body = [ApiTokenInfo])),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn list_tokens(
    State(state): State<AppState>,
    user: CurrentUser,
) -> ApiResult<Json<Vec<ApiTokenInfo>>> {
    let tokens = users::list_api_tokens(&state.db, user.id).await?;
    Ok(Json(tokens.iter().map(info).collect()))
}

/// `DELETE /api/v1/tokens/{id}`: revokes one of the caller's tokens.
#[utoipa::path(
    delete,
    path = "/tokens/{id}",
    tag = "auth",
    summary = "Revoke one of the caller's API tokens",
    description = "Any logged-in user, for their own tokens; someone else's (admins' calls \
        included) is answered 404, as a token that does not exist.",
    params(("id" = i32, Path, description = "Token id")),
    responses(
        (status = 204, description = "Revoked: the token no longer authenticates"),
        (status = 404, description = "The caller has no such token", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn delete_token(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<StatusCode> {
    if users::delete_api_token(&state.db, user.id, id).await? {
        Ok(StatusCode::NO_CONTENT)
    } else {
        Err(ApiError::NotFound(format!("you have no token {id}")))
    }
}
