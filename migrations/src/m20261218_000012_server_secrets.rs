//! Secrets the whole deployment shares (every replica reads them from the store): the key of the
//! opaque query handles annotators see (`server::crowd::handles`), drawn here from each
//! database's own CSPRNG.

use sea_orm_migration::sea_orm::DatabaseBackend;
use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.create_table(
            Table::create()
                .table("server_secrets")
                .col(string("name").primary_key())
                .col(text("value"))
                .to_owned(),
        )
        .await?;
        // 256 random bits.
        let fill = match m.get_database_backend() {
            DatabaseBackend::Postgres => {
                "INSERT INTO server_secrets (name, value) VALUES ('query_handles', \
                 replace(gen_random_uuid()::text, '-', '') || replace(gen_random_uuid()::text, '-', ''))"
            }
            _ => {
                "INSERT INTO server_secrets (name, value) VALUES ('query_handles', \
                 lower(hex(randomblob(32))))"
            }
        };
        m.get_connection().execute_unprepared(fill).await?;
        Ok(())
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.drop_table(Table::drop().table("server_secrets").to_owned())
            .await
    }
}
