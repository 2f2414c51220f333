//! Whether an episode ended by a timeout (`episodes.timeout`: the `timeouts` flag of its last
//! step). D4RL's `qlearning_dataset` drops those steps, so the index space that the
//! Clean-Offline-RLHF label files use (`server::dataset::qlearning`) follows from this column
//! without reading the step data. Existing rows are filled from `terminal` (an episode that did
//! not end by a terminal ended by a timeout or with the data); a step with both flags set was
//! recorded as terminal only, and is re-read correctly when its dataset is imported again.

use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("episodes")
                .add_column(boolean("timeout").default(false))
                .to_owned(),
        )
        .await?;
        // Pushed segments of online runs are not episodes that time out.
        m.get_connection()
            .execute_unprepared(
                "UPDATE episodes SET timeout = NOT terminal WHERE dataset_id IN \
                 (SELECT id FROM datasets WHERE source <> 'pushed by an online run')",
            )
            .await?;
        Ok(())
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("episodes")
                .drop_column("timeout")
                .to_owned(),
        )
        .await
    }
}
