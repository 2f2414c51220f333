//! Checking and setting passwords under the throttle ([`super::throttle`]) and a bound on the
//! argon2 work done at once (`AppState::password_checks`). Logins and password changes go
//! through here; so do the admin's new passwords, which cost as much to hash.

use super::{password, throttle};
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::entities::user;
use crate::store::users::{self, UserName};
use std::sync::OnceLock;
use std::time::Duration;
use tokio::sync::OwnedSemaphorePermit;

/// The 429's message when no password check is free.
pub const BUSY: &str = "the server is busy checking passwords: try again in a moment";

/// Longer passwords are refused before any hashing (`users::check_password` creates none).
pub const MAX_PASSWORD_BYTES: usize = 1024;

/// The account `name` with this password, active; the attempt counted first. 422 for a
/// malformed name (it cannot be an account, so nothing is looked up or hashed), 401 for a
/// wrong name or password or a deactivated account, 429 with `Retry-After` while the name is
/// closed or no password check is free.
pub async fn log_in(state: &AppState, name: &str, pw: &str) -> ApiResult<user::Model> {
    let name = UserName::parse(name).map_err(ApiError::Unprocessable)?;
    if pw.len() > MAX_PASSWORD_BYTES {
        return Err(ApiError::Unprocessable("password is too long".into()));
    }
    match users::by_name(&state.db, name.as_str()).await? {
        Some(u) => {
            if verify_account(state, &u, pw).await? && u.active {
                Ok(u)
            } else {
                Err(ApiError::Unauthorized)
            }
        }
        None => {
            // The same steps as for an account, so neither the answers nor their timing tell
            // which names exist.
            let policy = state.settings.login_policy();
            let now = crate::now_ms();
            if let Some(wait) = state.login_throttle.closed(&policy, name.as_str(), now) {
                return Err(closed(wait));
            }
            let permit = permit(state).await?;
            state
                .login_throttle
                .reserve(&policy, name.as_str(), crate::now_ms())
                .map_err(closed)?;
            verify(state, None, pw, permit).await?;
            Err(ApiError::Unauthorized)
        }
    }
}

/// Whether `pw` is `u`'s password, counted as a login attempt on `u` (429 while closed).
pub async fn verify_account(state: &AppState, u: &user::Model, pw: &str) -> ApiResult<bool> {
    let policy = state.settings.login_policy();
    let seen = (u.failed_logins, u.login_blocked_until);
    // Closed: answered without a permit or a write.
    if let Err(wait) = policy.reserve(seen, crate::now_ms()) {
        return Err(closed(wait));
    }
    let permit = permit(state).await?;
    throttle::reserve_account(&state.db, &policy, u.id, seen)
        .await?
        .map_err(closed)?;
    let ok = verify(state, u.password_hash.clone(), pw, permit).await?;
    if ok {
        users::clear_login_failures(&state.db, u.id).await?;
    }
    Ok(ok)
}

/// An argon2 hash of a new password, under a permit.
pub async fn hash_password(state: &AppState, pw: &str) -> ApiResult<String> {
    let permit = permit(state).await?;
    let pw = pw.to_owned();
    tokio::task::spawn_blocking(move || {
        let _permit = permit;
        password::hash(&pw)
    })
    .await?
    .map_err(ApiError::Internal)
}

/// A hash of a password nobody has, made once: unknown names are checked against it.
fn dummy_hash() -> &'static str {
    static DUMMY: OnceLock<String> = OnceLock::new();
    DUMMY.get_or_init(|| password::hash(&super::token::generate()).unwrap_or_default())
}

/// Runs the check on a blocking thread that holds the permit until argon2 is done, even when
/// the request is dropped meanwhile.
async fn verify(
    state: &AppState,
    stored: Option<String>,
    pw: &str,
    permit: OwnedSemaphorePermit,
) -> ApiResult<bool> {
    state.metrics.password_checks.inc();
    let pw = pw.to_owned();
    Ok(tokio::task::spawn_blocking(move || {
        let _permit = permit;
        match stored {
            Some(h) => password::verify(&pw, &h),
            None => {
                password::verify(&pw, dummy_hash());
                false
            }
        }
    })
    .await?)
}

async fn permit(state: &AppState) -> ApiResult<OwnedSemaphorePermit> {
    let checks = state.password_checks.clone();
    let wait = state.settings.password_check_wait;
    let got = if wait.is_zero() {
        checks.try_acquire_owned().ok()
    } else {
        tokio::time::timeout(wait, checks.acquire_owned())
            .await
            .ok()
            .and_then(Result::ok)
    };
    got.ok_or_else(|| ApiError::RetryAfter {
        message: BUSY.into(),
        secs: 1,
    })
}

/// The 429 for a closed account (whole seconds, at least 1, rounded up).
fn closed(wait: Duration) -> ApiError {
    let secs = u64::try_from(wait.as_millis().div_ceil(1000))
        .unwrap_or(u64::MAX)
        .max(1);
    let when = match secs {
        1 => "1 second".to_owned(),
        s if s >= 120 => format!("{} minutes", s.div_ceil(60)),
        s => format!("{s} seconds"),
    };
    ApiError::RetryAfter {
        message: format!("too many wrong passwords for this account: try again in {when}"),
        secs,
    }
}
