//! Entity for the `episode_finals` table: the observation after an episode's last step.

use sea_orm::entity::prelude::*;

#[derive(Clone, Debug, PartialEq, DeriveEntityModel)]
#[sea_orm(table_name = "episode_finals")]
pub struct Model {
    #[sea_orm(primary_key)]
    pub id: i32,
    pub dataset_id: i32,
    /// The episode's `episodes.ordinal`.
    pub ordinal: i32,
    /// Encoded as a step's observation is in the blocks: little-endian `f32`s, or the
    /// frame's bytes.
    pub obs: Vec<u8>,
}

#[derive(Copy, Clone, Debug, EnumIter, DeriveRelation)]
pub enum Relation {}

impl ActiveModelBehavior for ActiveModel {}
