//! The named parts of a dataset's observation (`datasets.obs_keys`, JSON `[[name, width], ...]`
//! in column order): Minari's dict observations are flattened into one vector, and the key
//! paths say which columns are which. `[]` for datasets whose file does not name them.

use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("datasets")
                .add_column(text("obs_keys").default("[]"))
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("datasets")
                .drop_column("obs_keys")
                .to_owned(),
        )
        .await
    }
}
