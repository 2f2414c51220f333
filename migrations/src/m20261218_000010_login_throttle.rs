//! Login throttling kept with the account, so that every replica and the CLI (`unirlhf user
//! unlock`) see the same state: `users.failed_logins` (attempts since the last success, each
//! counted before its password is checked) and `users.login_blocked_until` (Unix ms; the time
//! of the last attempt while below the free failures, so that old failures can be forgiven).
//! API tokens get an optional expiry, `api_tokens.expires_at` (Unix ms).

use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        // One column per statement: SQLite's ALTER TABLE adds one at a time.
        m.alter_table(
            Table::alter()
                .table("users")
                .add_column(integer("failed_logins").default(0))
                .to_owned(),
        )
        .await?;
        m.alter_table(
            Table::alter()
                .table("users")
                .add_column(big_integer("login_blocked_until").default(0))
                .to_owned(),
        )
        .await?;
        m.alter_table(
            Table::alter()
                .table("api_tokens")
                .add_column(big_integer_null("expires_at"))
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.alter_table(
            Table::alter()
                .table("api_tokens")
                .drop_column("expires_at")
                .to_owned(),
        )
        .await?;
        for col in ["login_blocked_until", "failed_logins"] {
            m.alter_table(Table::alter().table("users").drop_column(col).to_owned())
                .await?;
        }
        Ok(())
    }
}
