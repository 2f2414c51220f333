//! Entity for the `queries` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "queries")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    pub project_id: i32,
    pub ordinal: i32,
    pub start_0: i64,
    pub start_1: i64,
    pub length: i32,
    pub created_at: i64,
    /// Segments shown: 2 (`start_0`, `start_1`) or 1 (`start_0` only; `start_1` repeats it).
    pub arity: i32,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
