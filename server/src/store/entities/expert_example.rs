//! Entity for the `expert_examples` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "expert_examples")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    pub project_id: i32,
    #[sea_orm(unique)]
    pub query_id: i32,
    pub ordinal: i32,
    /// The expert's answer in the feedback type's standardized encoding (JSON).
    #[sea_orm(column_type = "Text")]
    pub label: String,
    /// Markdown.
    #[sea_orm(column_type = "Text")]
    pub analysis: String,
    pub created_at: i64,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
