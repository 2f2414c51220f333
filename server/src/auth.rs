//! Who is calling: session cookies for the browser, bearer API tokens for REST clients, and the
//! extractors handlers use to require a caller ([`CurrentUser`]) or an admin ([`Admin`]).

pub mod login;
pub mod password;
pub mod throttle;
pub mod token;

use crate::error::ApiError;
use crate::state::AppState;
use crate::store;
use app::wire::Role;
use axum::extract::FromRequestParts;
use axum::http::HeaderMap;
use axum::http::header::{AUTHORIZATION, COOKIE};
use axum::http::request::Parts;

pub const SESSION_COOKIE: &str = "unirlhf_session";

#[derive(Clone, Debug)]
pub struct CurrentUser {
    pub id: i32,
    pub name: String,
    pub role: Role,
}

impl CurrentUser {
    pub fn is_admin(&self) -> bool {
        self.role == Role::Admin
    }
}

/// A caller who must be an admin; anyone else gets 403.
#[derive(Clone, Debug)]
pub struct Admin(pub CurrentUser);

fn cookie_value<'a>(headers: &'a HeaderMap, name: &str) -> Option<&'a str> {
    headers
        .get_all(COOKIE)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(';'))
        .filter_map(|kv| kv.trim().split_once('='))
        .find(|(k, _)| *k == name)
        .map(|(_, v)| v)
}

impl FromRequestParts<AppState> for CurrentUser {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, ApiError> {
        if let Some(value) = parts.headers.get(AUTHORIZATION) {
            let value = value.to_str().map_err(|_| ApiError::Unauthorized)?;
            let token = value
                .strip_prefix("Bearer ")
                .ok_or(ApiError::Unauthorized)?
                .trim();
            let (t, user) =
                store::users::user_for_api_token(&state.hot.reads(), &token::hash(token))
                    .await?
                    .ok_or(ApiError::Unauthorized)?;
            note_token_use(state, &t);
            return CurrentUser::from_model(user);
        }
        if let Some(token) = cookie_value(&parts.headers, SESSION_COOKIE)
            && let Some(user) =
                store::users::user_for_session(&state.hot.reads(), &token::hash(token)).await?
        {
            return CurrentUser::from_model(user);
        }
        Err(ApiError::Unauthorized)
    }
}

impl CurrentUser {
    fn from_model(user: store::entities::user::Model) -> Result<Self, ApiError> {
        if !user.active {
            return Err(ApiError::Forbidden("this account is deactivated".into()));
        }
        let role = Role::parse(&user.role).unwrap_or(Role::Annotator);
        Ok(CurrentUser {
            id: user.id,
            name: user.name,
            role,
        })
    }
}

impl FromRequestParts<AppState> for Admin {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, ApiError> {
        let user = CurrentUser::from_request_parts(parts, state).await?;
        if user.is_admin() {
            Ok(Admin(user))
        } else {
            Err(ApiError::Forbidden("admins only".into()))
        }
    }
}

/// Keeps `last_used_at` of a token, at most once per [`store::users::TOKEN_USE_RESOLUTION_MS`]:
/// the request goes on at once and a background task writes (on the pool, off the hot path's
/// writer); a lost write only leaves the time a little older.
fn note_token_use(state: &AppState, t: &store::entities::api_token::Model) {
    let now = crate::now_ms();
    if t.last_used_at
        .is_some_and(|at| now - at < store::users::TOKEN_USE_RESOLUTION_MS)
    {
        return;
    }
    let (db, id) = (state.db.clone(), t.id);
    tokio::spawn(async move {
        if let Err(e) = store::users::touch_api_token(&db, id, now).await {
            tracing::warn!(error = %e, token = id, "could not record the token's use");
        }
    });
}

/// The session a request is authenticated by, if it is a session (a bearer token comes first,
/// as in [`CurrentUser`]).
pub fn session_in_use(headers: &HeaderMap) -> Option<&str> {
    if headers.contains_key(AUTHORIZATION) {
        None
    } else {
        session_token(headers)
    }
}

/// The session token of a request, if any (used by logout).
pub fn session_token(headers: &HeaderMap) -> Option<&str> {
    cookie_value(headers, SESSION_COOKIE)
}

/// `Set-Cookie` value for a new session.
pub fn session_cookie(token: &str, max_age_secs: u64, secure: bool) -> String {
    let secure = if secure { "; Secure" } else { "" };
    format!(
        "{SESSION_COOKIE}={token}; Path=/; HttpOnly; SameSite=Lax; Max-Age={max_age_secs}{secure}"
    )
}

/// `Set-Cookie` value that removes the session cookie.
pub fn clear_session_cookie(secure: bool) -> String {
    session_cookie("", 0, secure)
}
