//! Secrets the deployment shares, one row each (`server_secrets`, made by the migrations from the
//! database's CSPRNG), so every replica uses the same.

use super::{StoreError, StoreResult, ph};
use sea_orm::{ConnectionTrait, Statement};

/// The hex key of the opaque query handles (`crowd::handles`).
pub async fn query_handles(db: &impl ConnectionTrait) -> StoreResult<String> {
    value(db, "query_handles").await
}

async fn value(db: &impl ConnectionTrait, name: &str) -> StoreResult<String> {
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT value FROM server_secrets WHERE name = {}",
        ph(backend, 1)
    );
    let row = db
        .query_one_raw(Statement::from_sql_and_values(backend, sql, [name.into()]))
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("no server secret {name}")))?;
    Ok(row.try_get::<String>("", "value")?)
}
