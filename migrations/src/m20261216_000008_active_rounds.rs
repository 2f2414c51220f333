//! Active query selection: a project's round settings (JSON, none for samplers that pick
//! everything up front) and, on a training run, the round it was started for.

use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("projects")
                .add_column(text_null("active"))
                .to_owned(),
        )
        .await?;
        m.alter_table(
            Table::alter()
                .table("reward_models")
                .add_column(integer_null("round"))
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("reward_models")
                .drop_column("round")
                .to_owned(),
        )
        .await?;
        m.alter_table(
            Table::alter()
                .table("projects")
                .drop_column("active")
                .to_owned(),
        )
        .await
    }
}
