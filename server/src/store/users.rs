//! People and their credentials: users, browser sessions, API tokens.

use super::entities::{api_token, session, user};
use super::{StoreError, StoreResult};
use crate::now_ms;
use app::wire::{Role, UserInfo};
use sea_orm::sea_query::Expr;
use sea_orm::{
    ActiveModelTrait, ColumnTrait, Condition, ConnectionTrait, EntityTrait, PaginatorTrait,
    QueryFilter, QueryOrder, Set,
};

/// A validated user name: 1-64 characters of letters, digits, `_ - . @`, surrounding spaces
/// trimmed. Accounts are created only under such names, and a login checks the name this way
/// before anything else (a malformed one cannot be an account: 422 without a look-up).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UserName(String);

impl UserName {
    pub fn parse(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if s.is_empty() || s.chars().count() > 64 {
            return Err("user name must have 1 to 64 characters".into());
        }
        if !s.chars().all(|c| c.is_alphanumeric() || "_-.@".contains(c)) {
            return Err("user name may only contain letters, digits and _ - . @".into());
        }
        Ok(UserName(s.to_owned()))
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// A password meeting the minimum length.
pub fn check_password(p: &str) -> Result<(), String> {
    if p.chars().count() < 8 {
        return Err("password must have at least 8 characters".into());
    }
    if p.len() > 1024 {
        return Err("password is too long".into());
    }
    Ok(())
}

pub fn info(u: &user::Model) -> UserInfo {
    UserInfo {
        id: u.id,
        name: u.name.clone(),
        role: Role::parse(&u.role).unwrap_or(Role::Annotator),
        active: u.active,
    }
}

pub async fn create(
    db: &impl ConnectionTrait,
    name: &UserName,
    password_hash: Option<String>,
    role: Role,
) -> StoreResult<user::Model> {
    let model = user::ActiveModel {
        name: Set(name.as_str().to_owned()),
        password_hash: Set(password_hash),
        role: Set(role.as_str().to_owned()),
        active: Set(true),
        created_at: Set(now_ms()),
        // Set, not left to the column default: an insert reads back only what it set.
        failed_logins: Set(0),
        login_blocked_until: Set(0),
        ..Default::default()
    };
    model.insert(db).await.map_err(|e| {
        if super::is_unique_violation(&e) {
            StoreError::Conflict(format!("a user named `{}` already exists", name.as_str()))
        } else {
            e.into()
        }
    })
}

pub async fn count(db: &impl ConnectionTrait) -> StoreResult<u64> {
    Ok(user::Entity::find().count(db).await?)
}

pub async fn by_name(db: &impl ConnectionTrait, name: &str) -> StoreResult<Option<user::Model>> {
    Ok(user::Entity::find()
        .filter(user::Column::Name.eq(name))
        .one(db)
        .await?)
}

pub async fn by_id(db: &impl ConnectionTrait, id: i32) -> StoreResult<Option<user::Model>> {
    Ok(user::Entity::find_by_id(id).one(db).await?)
}

pub async fn list(db: &impl ConnectionTrait) -> StoreResult<Vec<user::Model>> {
    Ok(user::Entity::find()
        .order_by_asc(user::Column::Id)
        .all(db)
        .await?)
}

/// Activates or deactivates a user; a deactivated one loses their sessions at once (their API
/// tokens stop working because every request checks `active`).
pub async fn set_active(
    db: &impl ConnectionTrait,
    id: i32,
    active: bool,
) -> StoreResult<user::Model> {
    let u = by_id(db, id)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("no user {id}")))?;
    let mut m: user::ActiveModel = u.into();
    m.active = Set(active);
    let u = m.update(db).await?;
    if !active {
        session::Entity::delete_many()
            .filter(session::Column::UserId.eq(id))
            .exec(db)
            .await?;
    }
    Ok(u)
}

/// The user an unexpired session belongs to.
pub async fn user_for_session(
    db: &impl ConnectionTrait,
    token_hash: &str,
) -> StoreResult<Option<user::Model>> {
    let found = session::Entity::find_by_id(token_hash.to_owned())
        .find_also_related(user::Entity)
        .one(db)
        .await?;
    Ok(match found {
        Some((s, u)) if s.expires_at > now_ms() => u,
        _ => None,
    })
}

/// A session to check inside another statement, by the account id its cookie names (see
/// `auth::Caller`): saves the round trip of a session look-up of its own.
pub struct SessionCheck<'a> {
    pub user_id: i32,
    pub token_hash: &'a str,
    pub now: i64,
}

/// The account of a session checked by [`caller_join`].
pub struct SessionAccount {
    pub name: String,
    pub role: String,
    pub active: bool,
}

/// A `LEFT JOIN` that adds the columns of [`caller_of`] to a one-row select: the account of the
/// unexpired session `hash` of user `user` (placeholders), or nulls.
pub(crate) fn caller_join(user: &str, hash: &str, now: &str) -> String {
    format!(
        "LEFT JOIN (SELECT u.name AS caller_name, u.role AS caller_role, \
         u.active AS caller_active FROM sessions s JOIN users u ON u.id = s.user_id \
         WHERE s.id = {hash} AND s.user_id = {user} AND s.expires_at > {now}) caller ON 1 = 1"
    )
}

/// The session account of a row selected with [`caller_join`]; `None` when the session is
/// not valid.
pub(crate) fn caller_of(row: &sea_orm::QueryResult) -> StoreResult<Option<SessionAccount>> {
    let Some(name) = row.try_get::<Option<String>>("", "caller_name")? else {
        return Ok(None);
    };
    Ok(Some(SessionAccount {
        name,
        role: row.try_get("", "caller_role")?,
        active: row.try_get("", "caller_active")?,
    }))
}

pub async fn create_session(
    db: &impl ConnectionTrait,
    user_id: i32,
    token_hash: String,
    ttl_ms: i64,
) -> StoreResult<()> {
    let now = now_ms();
    session::ActiveModel {
        id: Set(token_hash),
        user_id: Set(user_id),
        created_at: Set(now),
        expires_at: Set(now.saturating_add(ttl_ms)),
    }
    .insert(db)
    .await?;
    // Expired sessions are garbage: drop them while we are here.
    session::Entity::delete_many()
        .filter(session::Column::ExpiresAt.lt(now))
        .exec(db)
        .await?;
    Ok(())
}

pub async fn delete_session(db: &impl ConnectionTrait, token_hash: &str) -> StoreResult<()> {
    session::Entity::delete_by_id(token_hash.to_owned())
        .exec(db)
        .await?;
    Ok(())
}

/// A new API token of `user_id`, valid until `expires_at` (Unix ms) if given.
pub async fn create_api_token(
    db: &impl ConnectionTrait,
    user_id: i32,
    name: &str,
    token_hash: String,
    expires_at: Option<i64>,
) -> StoreResult<api_token::Model> {
    Ok(api_token::ActiveModel {
        user_id: Set(user_id),
        name: Set(name.to_owned()),
        token_hash: Set(token_hash),
        created_at: Set(now_ms()),
        last_used_at: Set(None),
        expires_at: Set(expires_at),
        ..Default::default()
    }
    .insert(db)
    .await?)
}

/// An unexpired API token and the user it belongs to.
pub async fn user_for_api_token(
    db: &impl ConnectionTrait,
    token_hash: &str,
) -> StoreResult<Option<(api_token::Model, user::Model)>> {
    let found = api_token::Entity::find()
        .filter(api_token::Column::TokenHash.eq(token_hash))
        .find_also_related(user::Entity)
        .one(db)
        .await?;
    let now = now_ms();
    Ok(match found {
        Some((t, Some(u))) if t.expires_at.is_none_or(|e| e > now) => Some((t, u)),
        _ => None,
    })
}

/// How stale `last_used_at` may get: the hot path writes it at most this often per token.
pub const TOKEN_USE_RESOLUTION_MS: i64 = 60_000;

/// Records that token `id` was used at `now`, unless that was already recorded less than
/// [`TOKEN_USE_RESOLUTION_MS`] ago (a conditional UPDATE: replicas racing write once).
pub async fn touch_api_token(db: &impl ConnectionTrait, id: i32, now: i64) -> StoreResult<()> {
    api_token::Entity::update_many()
        .col_expr(api_token::Column::LastUsedAt, Expr::value(now))
        .filter(api_token::Column::Id.eq(id))
        .filter(
            Condition::any()
                .add(api_token::Column::LastUsedAt.is_null())
                .add(api_token::Column::LastUsedAt.lt(now - TOKEN_USE_RESOLUTION_MS)),
        )
        .exec(db)
        .await?;
    Ok(())
}

/// The user's API tokens, oldest first.
pub async fn list_api_tokens(
    db: &impl ConnectionTrait,
    user_id: i32,
) -> StoreResult<Vec<api_token::Model>> {
    Ok(api_token::Entity::find()
        .filter(api_token::Column::UserId.eq(user_id))
        .order_by_asc(api_token::Column::Id)
        .all(db)
        .await?)
}

/// Revokes token `id` if it is `user_id`'s; whether it was.
pub async fn delete_api_token(
    db: &impl ConnectionTrait,
    user_id: i32,
    id: i32,
) -> StoreResult<bool> {
    let r = api_token::Entity::delete_many()
        .filter(api_token::Column::Id.eq(id))
        .filter(api_token::Column::UserId.eq(user_id))
        .exec(db)
        .await?;
    Ok(r.rows_affected > 0)
}

/// An account's login counter (see `auth::throttle`).
pub async fn login_state(db: &impl ConnectionTrait, id: i32) -> StoreResult<Option<(i32, i64)>> {
    Ok(by_id(db, id)
        .await?
        .map(|u| (u.failed_logins, u.login_blocked_until)))
}

/// Sets the login counter to `new` if it still is `seen`; whether it was.
pub async fn swap_login_state(
    db: &impl ConnectionTrait,
    id: i32,
    seen: (i32, i64),
    new: (i32, i64),
) -> StoreResult<bool> {
    let r = user::Entity::update_many()
        .col_expr(user::Column::FailedLogins, Expr::value(new.0))
        .col_expr(user::Column::LoginBlockedUntil, Expr::value(new.1))
        .filter(user::Column::Id.eq(id))
        .filter(user::Column::FailedLogins.eq(seen.0))
        .filter(user::Column::LoginBlockedUntil.eq(seen.1))
        .exec(db)
        .await?;
    Ok(r.rows_affected > 0)
}

/// Forgets an account's failed logins (a success, an unlock, a new password); the count it had.
pub async fn clear_login_failures(db: &impl ConnectionTrait, id: i32) -> StoreResult<i32> {
    let before = login_state(db, id)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("no user {id}")))?;
    user::Entity::update_many()
        .col_expr(user::Column::FailedLogins, Expr::value(0))
        .col_expr(user::Column::LoginBlockedUntil, Expr::value(0i64))
        .filter(user::Column::Id.eq(id))
        .exec(db)
        .await?;
    Ok(before.0)
}

/// What a password change revoked.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Revoked {
    pub sessions: u64,
    pub tokens: u64,
}

/// Gives user `id` a new password hash and revokes their sessions but `keep_session` (a
/// session token hash) and all their API tokens; failed logins are forgotten (the old password
/// is what was being guessed). Run it in one write transaction.
pub async fn replace_password(
    db: &impl ConnectionTrait,
    id: i32,
    hash: String,
    keep_session: Option<&str>,
) -> StoreResult<Revoked> {
    let found = user::Entity::update_many()
        .col_expr(user::Column::PasswordHash, Expr::value(hash))
        .col_expr(user::Column::FailedLogins, Expr::value(0))
        .col_expr(user::Column::LoginBlockedUntil, Expr::value(0i64))
        .filter(user::Column::Id.eq(id))
        .exec(db)
        .await?;
    if found.rows_affected == 0 {
        return Err(StoreError::NotFound(format!("no user {id}")));
    }
    let mut sessions = session::Entity::delete_many().filter(session::Column::UserId.eq(id));
    if let Some(keep) = keep_session {
        sessions = sessions.filter(session::Column::Id.ne(keep));
    }
    let sessions = sessions.exec(db).await?.rows_affected;
    let tokens = api_token::Entity::delete_many()
        .filter(api_token::Column::UserId.eq(id))
        .exec(db)
        .await?
        .rows_affected;
    Ok(Revoked { sessions, tokens })
}
