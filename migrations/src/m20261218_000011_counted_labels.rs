//! Crowd integrity: whether a label counts toward its query's overlap (`labels.counted`: 0 while
//! its annotator has not yet answered enough gold, or is flagged by the ex-ante filter, so the
//! project hands the query to someone else instead of stalling on unusable labels), and a
//! per-project secret from which each annotator's gold positions are drawn (`projects.
//! gold_secret`: never sent to clients, so gold cannot be predicted from a rule).

use sea_orm_migration::sea_orm::DatabaseBackend;
use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

const INDEX: &str = "idx_labels_query_id_counted";

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("labels")
                .add_column(integer("counted").default(1))
                .to_owned(),
        )
        .await?;
        // The overlap counts of the hand-out search read only this index.
        m.create_index(
            Index::create()
                .name(INDEX)
                .table("labels")
                .col("query_id")
                .col("counted")
                .to_owned(),
        )
        .await?;
        m.alter_table(
            Table::alter()
                .table("projects")
                .add_column(text_null("gold_secret"))
                .to_owned(),
        )
        .await?;
        // 128 random bits from each database's own CSPRNG.
        let fill = match m.get_database_backend() {
            DatabaseBackend::Postgres => {
                "UPDATE projects SET gold_secret = replace(gen_random_uuid()::text, '-', '') \
                 || replace(gen_random_uuid()::text, '-', '')"
            }
            _ => "UPDATE projects SET gold_secret = lower(hex(randomblob(32)))",
        };
        m.get_connection().execute_unprepared(fill).await?;
        Ok(())
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("projects")
                .drop_column("gold_secret")
                .to_owned(),
        )
        .await?;
        // SQLite cannot drop an indexed column.
        m.drop_index(Index::drop().name(INDEX).table("labels").to_owned())
            .await?;
        m.alter_table(
            Table::alter()
                .table("labels")
                .drop_column("counted")
                .to_owned(),
        )
        .await
    }
}
