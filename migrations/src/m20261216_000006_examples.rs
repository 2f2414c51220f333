//! Expert examples: queries an admin answered and explained, shown to annotators with the
//! instructions (the paper's "five expert examples with analysis").

use crate::fk;
use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.create_table(
            Table::create()
                .table("expert_examples")
                .col(pk_auto("id"))
                .col(integer("project_id"))
                .col(integer("query_id").unique_key())
                .col(integer("ordinal"))
                .col(text("label"))
                .col(text("analysis"))
                .col(big_integer("created_at"))
                .foreign_key(&mut fk("expert_examples", "project_id", "projects"))
                .foreign_key(&mut fk("expert_examples", "query_id", "queries"))
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.drop_table(Table::drop().table("expert_examples").to_owned())
            .await
    }
}
