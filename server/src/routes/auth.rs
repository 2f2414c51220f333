//! Logging in and out (form and JSON), the caller's identity and their password. Logins are
//! checked by `auth::login` (throttle, bounded argon2 work); tokens are in `tokens`, accounts
//! in `users`.

use super::ApiJson;
use crate::auth::{self, CurrentUser, login, token};
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::{self, users};
use app::wire::{ChangePassword, LoginRequest, UserInfo};
use axum::Form;
use axum::Json;
use axum::extract::State;
use axum::http::header::{LOCATION, SET_COOKIE};
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;

/// Checks the name and password and opens a session; returns the user and the cookie token.
async fn log_in(state: &AppState, name: &str, pw: &str) -> ApiResult<(UserInfo, String)> {
    let user = login::log_in(state, name, pw).await?;
    let secret = token::session_token(user.id);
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
        usually exchange it for an API token at once (`POST /api/v1/tokens`). Every attempt \
        on a name counts before its password is checked; after a few failures in a row each \
        further attempt must wait twice as long as the one before (429 with `Retry-After`, \
        even with the right password) until a login succeeds or an admin runs \
        `unirlhf user unlock NAME`.",
    request_body = app::wire::LoginRequest,
    responses(
        (status = 200, description = "Logged in", body = UserInfo,
            headers(("set-cookie" = String, description = "`unirlhf_session=...; Path=/; HttpOnly; SameSite=Lax; Max-Age=...`"))),
        (status = 401, description = "Unknown name, wrong password, or a deactivated account", body = app::wire::ErrorBody),
        (status = 422, description = "A malformed name (no account can have it) or a password over 1024 bytes", body = app::wire::ErrorBody),
        (status = 429, description = "Too many failures for this name, or the server is busy checking passwords",
            body = app::wire::ErrorBody,
            headers(("retry-after" = u64, description = "Seconds to wait"))),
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

fn see_other(location: &str, mut headers: HeaderMap) -> Response {
    if let Ok(v) = location.parse() {
        headers.insert(LOCATION, v);
    }
    (StatusCode::SEE_OTHER, headers).into_response()
}

/// `POST /auth/login`: the login page's form; works before the WASM has loaded. Goes on to
/// `next` when it is a path of this site (`app::redirect`), else to `/`.
pub async fn post_login_form(
    State(state): State<AppState>,
    Form(form): Form<LoginForm>,
) -> Response {
    let next = app::redirect::safe_next(&form.next);
    let back = |error: &str| {
        let q = url_encode(&next);
        see_other(&format!("/login?{error}&next={q}"), HeaderMap::new())
    };
    match log_in(&state, &form.name, &form.password).await {
        Ok((_, secret)) => see_other(&next, cookie_headers(&state, &secret)),
        // A malformed name is a wrong name to a person at the form.
        Err(ApiError::Unauthorized | ApiError::Unprocessable(_)) => back("error=1"),
        Err(ApiError::RetryAfter { message, .. }) if message == login::BUSY => back("error=busy"),
        Err(ApiError::RetryAfter { secs, .. }) => back(&format!("error=locked&wait={secs}")),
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

/// `POST /api/v1/me/password`: the caller changes their own password.
#[utoipa::path(
    post,
    path = "/me/password",
    tag = "auth",
    summary = "Change the caller's password",
    description = "Any logged-in user, with their current password (a wrong one counts as a \
        failed login). Revokes all the caller's API tokens and every session but the one this \
        request was made with (none, when made with a token).",
    request_body = ChangePassword,
    responses(
        (status = 204, description = "Changed; other sessions and all tokens revoked"),
        (status = 403, description = "The current password is wrong", body = app::wire::ErrorBody),
        (status = 422, description = "The new password is too short or too long", body = app::wire::ErrorBody),
        (status = 429, description = "Too many failures for this account, or the server is busy",
            body = app::wire::ErrorBody,
            headers(("retry-after" = u64, description = "Seconds to wait"))),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn change_password(
    State(state): State<AppState>,
    user: CurrentUser,
    headers: HeaderMap,
    ApiJson(req): ApiJson<ChangePassword>,
) -> ApiResult<StatusCode> {
    users::check_password(&req.new_password).map_err(ApiError::Unprocessable)?;
    if req.current_password.len() > login::MAX_PASSWORD_BYTES {
        return Err(ApiError::Forbidden("the current password is wrong".into()));
    }
    let u = users::by_id(&state.db, user.id)
        .await?
        .ok_or(ApiError::Unauthorized)?;
    if !login::verify_account(&state, &u, &req.current_password).await? {
        return Err(ApiError::Forbidden("the current password is wrong".into()));
    }
    let hash = login::hash_password(&state, &req.new_password).await?;
    let keep = auth::session_in_use(&headers).map(token::hash);
    let txn = store::begin_write(&state.db).await?;
    users::replace_password(&txn, u.id, hash, keep.as_deref()).await?;
    txn.commit().await?;
    Ok(StatusCode::NO_CONTENT)
}
