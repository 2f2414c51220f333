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
            return bearer_user(state, value).await;
        }
        if let Some(token) = cookie_value(&parts.headers, SESSION_COOKIE) {
            return session_user(state, token).await;
        }
        Err(ApiError::Unauthorized)
    }
}

async fn bearer_user(
    state: &AppState,
    value: &axum::http::HeaderValue,
) -> Result<CurrentUser, ApiError> {
    let value = value.to_str().map_err(|_| ApiError::Unauthorized)?;
    let token = value
        .strip_prefix("Bearer ")
        .ok_or(ApiError::Unauthorized)?
        .trim();
    let (t, user) = store::users::user_for_api_token(&state.hot.reads(), &token::hash(token))
        .await?
        .ok_or(ApiError::Unauthorized)?;
    note_token_use(state, &t);
    CurrentUser::from_model(user)
}

async fn session_user(state: &AppState, token: &str) -> Result<CurrentUser, ApiError> {
    let user = store::users::user_for_session(&state.hot.reads(), &token::hash(token))
        .await?
        .ok_or(ApiError::Unauthorized)?;
    CurrentUser::from_model(user)
}

impl CurrentUser {
    fn from_model(user: store::entities::user::Model) -> Result<Self, ApiError> {
        Self::from_parts(user.id, user.name, &user.role, user.active)
    }

    /// The caller of a [`SessionClaim`] whose session a statement found valid.
    pub fn from_account(
        claim: &SessionClaim,
        account: store::users::SessionAccount,
    ) -> Result<Self, ApiError> {
        Self::from_parts(claim.user_id, account.name, &account.role, account.active)
    }

    fn from_parts(id: i32, name: String, role: &str, active: bool) -> Result<Self, ApiError> {
        if !active {
            return Err(ApiError::Forbidden("this account is deactivated".into()));
        }
        let role = Role::parse(role).unwrap_or(Role::Annotator);
        Ok(CurrentUser { id, name, role })
    }
}

/// A session cookie that names its account ([`token::session_token`]), not checked yet.
pub struct SessionClaim {
    pub user_id: i32,
    token_hash: String,
}

impl SessionClaim {
    /// The check for a statement to make (see [`store::users::caller_join`]).
    pub fn check(&self) -> store::users::SessionCheck<'_> {
        store::users::SessionCheck {
            user_id: self.user_id,
            token_hash: &self.token_hash,
            now: crate::now_ms(),
        }
    }
}

/// The caller of an annotator's hot route (next, segments, label). A bearer token, or a session
/// cookie of the old form, is checked at once, as [`CurrentUser`] does. A session cookie that
/// names its account is left to the handler, whose first read checks it in the same statement:
/// on PostgreSQL each round trip costs the server more than the statement itself. Handlers must
/// learn the caller from that read (or [`Caller::verify`]) before anything else.
pub enum Caller {
    Checked(CurrentUser),
    Claimed(SessionClaim),
}

impl FromRequestParts<AppState> for Caller {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, ApiError> {
        if let Some(value) = parts.headers.get(AUTHORIZATION) {
            return Ok(Caller::Checked(bearer_user(state, value).await?));
        }
        let token = cookie_value(&parts.headers, SESSION_COOKIE).ok_or(ApiError::Unauthorized)?;
        match token::session_user_id(token) {
            Some(user_id) => Ok(Caller::Claimed(SessionClaim {
                user_id,
                token_hash: token::hash(token),
            })),
            None => Ok(Caller::Checked(session_user(state, token).await?)),
        }
    }
}

impl Caller {
    /// The caller, checked by a statement of its own.
    pub async fn verify(&self, state: &AppState) -> Result<CurrentUser, ApiError> {
        match self {
            Caller::Checked(user) => Ok(user.clone()),
            Caller::Claimed(claim) => {
                let user = store::users::user_for_session(&state.hot.reads(), &claim.token_hash)
                    .await?
                    .filter(|u| u.id == claim.user_id)
                    .ok_or(ApiError::Unauthorized)?;
                CurrentUser::from_model(user)
            }
        }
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
