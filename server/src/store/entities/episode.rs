//! Entity for the `episodes` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "episodes")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    pub dataset_id: i32,
    pub ordinal: i32,
    pub start: i64,
    pub length: i32,
    pub terminal: bool,
    /// The last step's `timeouts` flag (`dataset::qlearning` drops such steps).
    pub timeout: bool,
    pub total_reward: f64,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
