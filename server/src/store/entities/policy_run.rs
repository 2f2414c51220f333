//! Entity for the `policy_runs` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "policy_runs")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    pub dataset_id: i32,
    /// Rewards from this reward model applied to the dataset; none: the dataset's own (oracle).
    pub reward_model_id: Option<i32>,
    /// `td3bc`, `iql` or `bc`.
    pub algo: String,
    /// `queued`, `running`, `succeeded`, `failed` or `cancelled`.
    pub status: String,
    /// JSON: `PolicyRunSettings` as given (defaults filled in).
    #[sea_orm(column_type = "Text")]
    pub settings: String,
    #[sea_orm(column_type = "Text", nullable)]
    pub error: Option<String>,
    /// JSON `RunReport` once succeeded.
    #[sea_orm(column_type = "Text", nullable)]
    pub report: Option<String>,
    pub cancel_requested: bool,
    pub worker: Option<String>,
    pub heartbeat_at: Option<i64>,
    /// Gradient steps done (as of the last progress write).
    pub step: i32,
    /// How often a worker took the run up again from its checkpoint.
    pub resumes: i32,
    pub created_by: i32,
    pub created_at: i64,
    pub started_at: Option<i64>,
    pub finished_at: Option<i64>,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
