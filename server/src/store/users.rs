//! People and their credentials: users, browser sessions, API tokens.

use super::entities::{api_token, session, user};
use super::{StoreError, StoreResult};
use crate::now_ms;
use app::wire::{Role, UserInfo};
use sea_orm::{
    ActiveModelTrait, ColumnTrait, ConnectionTrait, EntityTrait, PaginatorTrait, QueryFilter,
    QueryOrder, Set,
};

/// A validated user name: 1-64 characters of letters, digits, `_ - . @`.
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

pub async fn set_password(db: &impl ConnectionTrait, id: i32, hash: String) -> StoreResult<()> {
    let model = user::ActiveModel {
        id: Set(id),
        password_hash: Set(Some(hash)),
        ..Default::default()
    };
    model.update(db).await?;
    Ok(())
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

pub async fn create_api_token(
    db: &impl ConnectionTrait,
    user_id: i32,
    name: &str,
    token_hash: String,
) -> StoreResult<api_token::Model> {
    Ok(api_token::ActiveModel {
        user_id: Set(user_id),
        name: Set(name.to_owned()),
        token_hash: Set(token_hash),
        created_at: Set(now_ms()),
        last_used_at: Set(None),
        ..Default::default()
    }
    .insert(db)
    .await?)
}

pub async fn user_for_api_token(
    db: &impl ConnectionTrait,
    token_hash: &str,
) -> StoreResult<Option<user::Model>> {
    let found = api_token::Entity::find()
        .filter(api_token::Column::TokenHash.eq(token_hash))
        .find_also_related(user::Entity)
        .one(db)
        .await?;
    Ok(found.and_then(|(_, u)| u))
}
