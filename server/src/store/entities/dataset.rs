//! Entity for the `datasets` table.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "datasets")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    #[sea_orm(unique)]
    pub name: String,
    pub domain: String,
    pub env: String,
    pub source: String,
    pub num_steps: i64,
    pub num_episodes: i32,
    /// JSON array: the shape of one observation.
    #[sea_orm(column_type = "Text")]
    pub obs_shape: String,
    pub act_dim: i32,
    pub qpos_dim: i32,
    pub qvel_dim: i32,
    /// JSON `[H, W, C]` when observations are images.
    #[sea_orm(column_type = "Text", nullable)]
    pub frame_shape: Option<String>,
    pub block_steps: i32,
    /// JSON `RenderHint`.
    #[sea_orm(column_type = "Text")]
    pub render: String,
    pub created_at: i64,
    /// JSON `[[name, width], ...]`: the observation's named parts in column order.
    #[sea_orm(column_type = "Text")]
    pub obs_keys: String,
    /// Frames per stack when the observations were frame stacks (0: none).
    pub frame_stack: i32,
    /// The stacks' breaks (`dataset::source::FrameStack`), encoded by `store::datasets`.
    #[sea_orm(column_type = "Blob", nullable)]
    pub stack_breaks: Option<Vec<u8>>,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
