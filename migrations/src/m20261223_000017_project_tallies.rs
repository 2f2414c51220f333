//! A project's label counters move out of its row into `project_tallies`: a few rows per
//! project (`shard`), each label adding to one of them, read as their sum. On PostgreSQL
//! annotators' labels commit side by side, and one counter row would make every one of them
//! wait for the commit before it; the label's annotator picks the shard.

use sea_orm_migration::{prelude::*, schema::*};

use crate::fk;

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.create_table(
            Table::create()
                .table("project_tallies")
                .col(integer("project_id"))
                .col(integer("shard"))
                .col(big_integer("labels").default(0))
                .col(big_integer("complete").default(0))
                .primary_key(Index::create().col("project_id").col("shard"))
                .foreign_key(&mut fk("project_tallies", "project_id", "projects"))
                .to_owned(),
        )
        .await?;
        m.get_connection()
            .execute_unprepared(
                "INSERT INTO project_tallies (project_id, shard, labels, complete) \
                 SELECT id, 0, label_count, complete_count FROM projects",
            )
            .await?;
        for col in ["complete_count", "label_count"] {
            m.alter_table(Table::alter().table("projects").drop_column(col).to_owned())
                .await?;
        }
        Ok(())
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        for col in ["label_count", "complete_count"] {
            m.alter_table(
                Table::alter()
                    .table("projects")
                    .add_column(big_integer(col).default(0))
                    .to_owned(),
            )
            .await?;
        }
        m.get_connection()
            .execute_unprepared(
                "UPDATE projects SET \
                 label_count = COALESCE((SELECT SUM(t.labels) FROM project_tallies t \
                     WHERE t.project_id = projects.id), 0), \
                 complete_count = COALESCE((SELECT SUM(t.complete) FROM project_tallies t \
                     WHERE t.project_id = projects.id), 0)",
            )
            .await?;
        m.drop_table(Table::drop().table("project_tallies").to_owned())
            .await
    }
}
