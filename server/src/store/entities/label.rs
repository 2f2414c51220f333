//! Entity for the `labels` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "labels")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    pub query_id: i32,
    pub project_id: i32,
    pub user_id: i32,
    pub feedback_type: String,
    /// The standardized encoding (JSON) of the feedback type; one row per label.
    #[sea_orm(column_type = "Text")]
    pub value: String,
    pub idempotency_key: Option<String>,
    pub created_at: i64,
    /// 1 when the label counts toward the query's overlap (its annotator is qualified on gold
    /// and not flagged), else 0; kept by `store::standing`.
    pub counted: i32,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
