//! The ex-ante quality filter: gold queries with expert answers, mixed into annotators' queues,
//! and a project's quality settings (gold rate, accuracy threshold, pausing) as JSON.

use crate::fk;
use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("projects")
                .add_column(text("quality").default("{}"))
                .to_owned(),
        )
        .await?;
        m.create_table(
            Table::create()
                .table("gold_answers")
                .col(pk_auto("id"))
                .col(integer("project_id"))
                .col(integer("query_id").unique_key())
                .col(text("label"))
                .col(integer("created_by"))
                .col(big_integer("created_at"))
                .foreign_key(&mut fk("gold_answers", "project_id", "projects"))
                .foreign_key(&mut fk("gold_answers", "query_id", "queries"))
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.drop_table(Table::drop().table("gold_answers").to_owned())
            .await?;
        m.alter_table(
            Table::alter()
                .table("projects")
                .drop_column("quality")
                .to_owned(),
        )
        .await
    }
}
