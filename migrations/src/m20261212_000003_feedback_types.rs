//! All five feedback types: a project's feedback settings (attribute definitions, rating
//! levels, box classes) as JSON, and how many segments a query shows (2 for comparative and
//! attribute feedback, 1 for evaluative, visual and keypoint feedback).

use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("projects")
                .add_column(text("feedback_config").default("{}"))
                .to_owned(),
        )
        .await?;
        m.alter_table(
            Table::alter()
                .table("queries")
                .add_column(integer("arity").default(2))
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("queries")
                .drop_column("arity")
                .to_owned(),
        )
        .await?;
        m.alter_table(
            Table::alter()
                .table("projects")
                .drop_column("feedback_config")
                .to_owned(),
        )
        .await
    }
}
