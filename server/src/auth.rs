//! Who is calling: session cookies for the browser, bearer API tokens for REST clients, and the
//! extractors handlers use to require a caller ([`CurrentUser`]) or an admin ([`Admin`]).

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
            let user = store::users::user_for_api_token(&state.hot.reads(), &token::hash(token))
                .await?
                .ok_or(ApiError::Unauthorized)?;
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
