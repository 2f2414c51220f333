//! Logging in and out (form and JSON), the caller's identity, API tokens, and user management.

use super::{ApiJson, ApiPath};
use crate::auth::{self, Admin, CurrentUser, password, token};
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::{projects, users};
use app::wire::{LoginRequest, PatchUser, Role, UserInfo};
use axum::Form;
use axum::Json;
use axum::extract::State;
use axum::http::header::{LOCATION, SET_COOKIE};
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};

/// Checks the password (on a blocking thread) and opens a session; returns the user and the
/// cookie token.
async fn log_in(state: &AppState, name: &str, pw: &str) -> ApiResult<(UserInfo, String)> {
    if let Some(wait) = state.login_throttle.locked(name) {
        return Err(ApiError::TooManyRequests(format!(
            "too many wrong passwords for this account: try again in {} minutes",
            wait.as_secs().div_ceil(60)
        )));
    }
    let user = users::by_name(&state.db, name.trim()).await?;
    let stored = user.as_ref().and_then(|u| u.password_hash.clone());
    let pw = pw.to_owned();
    let ok = tokio::task::spawn_blocking(move || match stored {
        Some(h) => password::verify(&pw, &h),
        None => false,
    })
    .await?;
    let user = match user {
        Some(u) if ok && u.active => u,
        _ => {
            state.login_throttle.failed(name);
            return Err(ApiError::Unauthorized);
        }
    };
    state.login_throttle.succeeded(name);
    let secret = token::generate();
    let ttl = state.settings.session_ttl.as_millis() as i64;
    users::create_session(&state.db, user.id, token::hash(&secret), ttl).await?;
    Ok((users::info(&user), secret))
}

fn cookie_headers(state: &AppState, secret: &str) -> HeaderMap {
    let mut h = HeaderMap::new();
    let cookie = auth::session_cookie(
        secret,
        state.settings.session_ttl.as_secs(),
        state.settings.secure_cookies,
    );
    if let Ok(v) = cookie.parse() {
        h.insert(SET_COOKIE, v);
    }
    h
}

/// `POST /api/v1/auth/login`: JSON login for scripts and the app; sets the session cookie.
#[utoipa::path(
    post,
    path = "/auth/login",
    tag = "auth",
    summary = "Log in with a name and password",
    description = "Public. Opens a session: the answer sets the `unirlhf_session` cookie \
        (HttpOnly, SameSite=Lax), which authenticates the requests that send it back. Scripts \
        usually exchange it for an API token at once (`POST /api/v1/tokens`).",
    request_body = app::wire::LoginRequest,
    responses(
        (status = 200, description = "Logged in", body = UserInfo,
            headers(("set-cookie" = String, description = "`unirlhf_session=...; Path=/; HttpOnly; SameSite=Lax; Max-Age=...`"))),
        (status = 401, description = "Unknown name, wrong password, or a deactivated account", body = app::wire::ErrorBody),
    ),
)]
pub async fn create_session(
    State(state): State<AppState>,
    ApiJson(req): ApiJson<LoginRequest>,
) -> ApiResult<(HeaderMap, Json<UserInfo>)> {
    let (user, secret) = log_in(&state, &req.name, &req.password).await?;
    Ok((cookie_headers(&state, &secret), Json(user)))
}

/// `POST /api/v1/auth/logout`.
#[utoipa::path(
    post,
    path = "/auth/logout",
    tag = "auth",
    summary = "Log out",
    description = "Public. Ends the session named by the `unirlhf_session` cookie, if any, and \
        clears the cookie. API tokens stay valid.",
    responses(
        (status = 204, description = "Logged out (also when there was no session)",
            headers(("set-cookie" = String, description = "Clears `unirlhf_session`"))),
    ),
)]
pub async fn delete_session(
    State(state): State<AppState>,
    headers: HeaderMap,
) -> ApiResult<(StatusCode, HeaderMap)> {
    if let Some(t) = auth::session_token(&headers) {
        users::delete_session(&state.db, &token::hash(t)).await?;
    }
    let mut h = HeaderMap::new();
    if let Ok(v) = auth::clear_session_cookie(state.settings.secure_cookies).parse() {
        h.insert(SET_COOKIE, v);
    }
    Ok((StatusCode::NO_CONTENT, h))
}

#[derive(Deserialize)]
pub struct LoginForm {
    name: String,
    password: String,
    #[serde(default)]
    next: String,
}

/// Only same-site paths: never redirect to another host (`//host` or `https://...`).
fn safe_next(next: &str) -> &str {
    if next.starts_with('/') && !next.starts_with("//") && !next.contains('\\') {
        next
    } else {
        "/"
    }
}

fn see_other(location: &str, mut headers: HeaderMap) -> Response {
    if let Ok(v) = location.parse() {
        headers.insert(LOCATION, v);
    }
    (StatusCode::SEE_OTHER, headers).into_response()
}

/// `POST /auth/login`: the login page's form; works before the WASM has loaded.
pub async fn post_login_form(
    State(state): State<AppState>,
    Form(form): Form<LoginForm>,
) -> Response {
    let next = safe_next(&form.next).to_owned();
    match log_in(&state, &form.name, &form.password).await {
        Ok((_, secret)) => see_other(&next, cookie_headers(&state, &secret)),
        Err(ApiError::Unauthorized) => {
            let q: String = url_encode(&next);
            see_other(&format!("/login?error=1&next={q}"), HeaderMap::new())
        }
        Err(ApiError::TooManyRequests(_)) => {
            let q: String = url_encode(&next);
            see_other(&format!("/login?error=locked&next={q}"), HeaderMap::new())
        }
        Err(e) => e.into_response(),
    }
}

/// `POST /auth/logout`: the header's logout button.
pub async fn post_logout_form(State(state): State<AppState>, headers: HeaderMap) -> Response {
    match delete_session(State(state), headers).await {
        Ok((_, headers)) => see_other("/login", headers),
        Err(e) => e.into_response(),
    }
}

fn url_encode(s: &str) -> String {
    s.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'~' | b'/' => {
                (b as char).to_string()
            }
            _ => format!("%{b:02X}"),
        })
        .collect()
}

/// `GET /api/v1/me`.
#[utoipa::path(
    get,
    path = "/me",
    tag = "auth",
    summary = "The caller",
    description = "Any logged-in user.",
    responses((status = 200, description = "Who is calling", body = UserInfo)),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_me(user: CurrentUser) -> Json<UserInfo> {
    Json(UserInfo {
        id: user.id,
        name: user.name,
        role: user.role,
        active: true,
    })
}

#[derive(Deserialize, utoipa::ToSchema)]
pub struct CreateToken {
    #[serde(default)]
    name: Option<String>,
}

#[derive(Serialize, Deserialize, utoipa::ToSchema)]
pub struct TokenCreated {
    pub id: i32,
    pub name: String,
    /// Shown once; the store keeps only its hash.
    pub token: String,
}

/// `POST /api/v1/tokens`: an API token for the caller.
#[utoipa::path(
    post,
    path = "/tokens",
    tag = "auth",
    summary = "Create an API token for the caller",
    description = "Any logged-in user. The token acts as its owner (`Authorization: Bearer \
        urlhf_...`) until the account is deactivated; it is shown only in this answer (the \
        store keeps its hash).",
    request_body = CreateToken,
    responses(
        (status = 201, description = "The new token", body = TokenCreated),
        (status = 422, description = "The name is empty or longer than 128 characters", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn create_token(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiJson(req): ApiJson<CreateToken>,
) -> ApiResult<(StatusCode, Json<TokenCreated>)> {
    let name = req.name.unwrap_or_else(|| "api".into());
    if name.is_empty() || name.len() > 128 {
        return Err(ApiError::Unprocessable(
            "token name must have 1 to 128 characters".into(),
        ));
    }
    let secret = token::generate_api_token();
    let t = users::create_api_token(&state.db, user.id, &name, token::hash(&secret)).await?;
    Ok((
        StatusCode::CREATED,
        Json(TokenCreated {
            id: t.id,
            name,
            token: secret,
        }),
    ))
}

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
    let pw = req.password;
    let hash = tokio::task::spawn_blocking(move || password::hash(&pw))
        .await?
        .map_err(ApiError::Internal)?;
    let user = users::create(&state.db, &name, Some(hash), req.role).await?;
    for p in req.projects {
        projects::add_member(&state.db, p, user.id).await?;
    }
    Ok((StatusCode::CREATED, Json(users::info(&user))))
}

/// `PATCH /api/v1/users/{id}` (admin) `{"active": false}`: deactivates (or reactivates) an
/// account; a deactivated one is logged out everywhere and cannot log in or use its tokens.
#[utoipa::path(
    patch,
    path = "/users/{id}",
    tag = "users",
    summary = "Deactivate or reactivate an account",
    description = "Admin only. A deactivated account is logged out everywhere and can neither \
        log in nor use its tokens; its labels stay.",
    params(("id" = i32, Path, description = "User id")),
    request_body = PatchUser,
    responses(
        (status = 200, description = "The account as it is now", body = UserInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such user", body = app::wire::ErrorBody),
        (status = 422, description = "Admins cannot deactivate themselves", body = app::wire::ErrorBody),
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
    if let Some(active) = req.active {
        if !active && id == admin.0.id {
            return Err(ApiError::Unprocessable(
                "you cannot deactivate yourself".into(),
            ));
        }
        u = users::set_active(&state.db, id, active).await?;
    }
    Ok(Json(users::info(&u)))
}

#[cfg(test)]
mod tests {
    #[test]
    fn next_is_same_site_only() {
        assert_eq!(
            super::safe_next("/projects/1/annotate"),
            "/projects/1/annotate"
        );
        assert_eq!(super::safe_next("//evil.example"), "/");
        assert_eq!(super::safe_next("https://evil.example"), "/");
        assert_eq!(super::safe_next("/\\evil"), "/");
        assert_eq!(super::safe_next(""), "/");
    }
}
