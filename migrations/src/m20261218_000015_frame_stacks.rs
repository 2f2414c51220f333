//! Frame stacks stored once (`datasets.frame_stack`, `datasets.stack_breaks`): a dataset whose
//! observations were stacks of K frames (D4RL-Atari's `[N, 4, 84, 84]`) keeps each step's
//! newest frame in its blocks, K here (0: no stacks), and the older frames of every step whose
//! stack is not the previous step's shifted by one (little-endian `u64` step, then those
//! frames), from which training rebuilds the stacks exactly.

use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("datasets")
                .add_column(integer("frame_stack").default(0))
                .to_owned(),
        )
        .await?;
        m.alter_table(
            Table::alter()
                .table("datasets")
                .add_column(blob_null("stack_breaks"))
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        for col in ["stack_breaks", "frame_stack"] {
            m.alter_table(Table::alter().table("datasets").drop_column(col).to_owned())
                .await?;
        }
        Ok(())
    }
}
