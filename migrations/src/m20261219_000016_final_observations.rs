//! Each episode's final observation (`episode_finals`): the observation after its last step,
//! which Minari files hold (T+1 observations for T steps) and D4RL files do not. Encoded as one
//! step's observation is in the blocks (little-endian `f32`s, or the frame's bytes), so a
//! Minari export gives the file's episodes back whole. A table of its own, because only
//! exports read it and the episode rows are read on every project creation and round.

use sea_orm_migration::{prelude::*, schema::*};

use crate::fk;

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.create_table(
            Table::create()
                .table("episode_finals")
                .col(pk_auto("id"))
                .col(integer("dataset_id"))
                .col(integer("ordinal"))
                .col(blob("obs"))
                .foreign_key(&mut fk("episode_finals", "dataset_id", "datasets"))
                .to_owned(),
        )
        .await?;
        m.create_index(
            Index::create()
                .name("idx_episode_finals_ordinal")
                .table("episode_finals")
                .col("dataset_id")
                .col("ordinal")
                .unique()
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.drop_table(Table::drop().table("episode_finals").to_owned())
            .await
    }
}
