//! Entity for the `reward_models` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "reward_models")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    pub project_id: i32,
    pub dataset_id: i32,
    /// `mlp`, `cnn` or `transformer`.
    pub kind: String,
    /// `queued`, `running`, `succeeded`, `failed` or `cancelled`.
    pub status: String,
    /// JSON: the training settings as given (defaults filled in).
    #[sea_orm(column_type = "Text")]
    pub settings: String,
    #[sea_orm(column_type = "Text", nullable)]
    pub error: Option<String>,
    /// JSON report once succeeded (validation accuracy, reward correlation, scatter sample).
    #[sea_orm(column_type = "Text", nullable)]
    pub report: Option<String>,
    pub cancel_requested: bool,
    pub worker: Option<String>,
    pub heartbeat_at: Option<i64>,
    pub created_by: i32,
    pub created_at: i64,
    pub started_at: Option<i64>,
    pub finished_at: Option<i64>,
    /// The active-selection round this run scores candidates for (none: trained on request).
    pub round: Option<i32>,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
