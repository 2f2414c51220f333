//! Entity for the `users` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "users")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    #[sea_orm(unique)]
    pub name: String,
    pub password_hash: Option<String>,
    pub role: String,
    pub active: bool,
    pub created_at: i64,
    /// Login attempts since the last success, each counted before its password is checked
    /// (`auth::throttle`).
    pub failed_logins: i32,
    /// Unix ms: no login attempt before it (the time of the last attempt while below the free
    /// failures).
    pub login_blocked_until: i64,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
