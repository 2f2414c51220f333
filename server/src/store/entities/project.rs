//! Entity for the `projects` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "projects")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    #[sea_orm(unique)]
    pub name: String,
    pub dataset_id: i32,
    pub feedback_type: String,
    pub sampler: String,
    pub segment_length: i32,
    pub num_queries: i32,
    pub fps: i32,
    pub overlap: i32,
    pub seed: i64,
    #[sea_orm(column_type = "Text")]
    pub instructions: String,
    pub archived: bool,
    pub created_at: i64,
    /// JSON [`app::wire::FeedbackConfig`].
    #[sea_orm(column_type = "Text")]
    pub feedback_config: String,
    /// JSON [`app::wire::QualitySettings`].
    #[sea_orm(column_type = "Text")]
    pub quality: String,
    pub due_at: Option<i64>,
    /// JSON [`app::wire::ActiveSettings`]; set for the active samplers only.
    #[sea_orm(column_type = "Text", nullable)]
    pub active: Option<String>,
    /// Hex secret from which each annotator's gold positions are drawn (`store::standing`);
    /// never sent to clients.
    #[sea_orm(column_type = "Text", nullable)]
    pub gold_secret: Option<String>,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
