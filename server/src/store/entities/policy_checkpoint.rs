//! Entity for the `policy_checkpoints` table: a run's latest checkpoint.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "policy_checkpoints")]
pub struct Model {
    #[sea_orm(primary_key, auto_increment = false)]
    pub run_id: i32,
    pub step: i32,
    /// JSON `CheckpointMeta`.
    #[sea_orm(column_type = "Text")]
    pub meta: String,
    /// safetensors of every state variable.
    pub tensors: Vec<u8>,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
