//! Schema migrations for the unirlhf store, run at start-up by the server (up) and reversible
//! (down) so that a deployment can be rolled back.
//!
//! Timestamps are stored as Unix milliseconds (`BIGINT`) so that SQLite and PostgreSQL behave the
//! same; step data of a dataset lives in `dataset_blocks` as little-endian binary blocks.

pub use sea_orm_migration::prelude::*;

mod m20261212_000001_init;
mod m20261212_000002_reward_models;
mod m20261212_000003_feedback_types;
mod m20261216_000004_proposals;
mod m20261216_000005_gold;
mod m20261216_000006_examples;
mod m20261216_000007_project_due;
mod m20261216_000008_active_rounds;
mod m20261217_000009_label_counts;
mod m20261218_000010_login_throttle;
mod m20261218_000011_counted_labels;
mod m20261218_000012_server_secrets;
mod m20261218_000013_episode_timeouts;
mod m20261218_000014_obs_keys;
mod m20261218_000015_frame_stacks;
mod m20261219_000016_final_observations;
mod m20261223_000017_project_tallies;
mod m20261224_000018_policy_runs;

/// A foreign key `from_table.from_col -> to_table.id` that cascades deletes.
pub(crate) fn fk(
    from_table: &'static str,
    from_col: &'static str,
    to_table: &'static str,
) -> ForeignKeyCreateStatement {
    ForeignKey::create()
        .name(format!("fk_{from_table}_{from_col}"))
        .from(from_table, from_col)
        .to(to_table, "id")
        .on_delete(ForeignKeyAction::Cascade)
        .to_owned()
}

pub struct Migrator;

#[async_trait::async_trait]
impl MigratorTrait for Migrator {
    fn migrations() -> Vec<Box<dyn MigrationTrait>> {
        vec![
            Box::new(m20261212_000001_init::Migration),
            Box::new(m20261212_000002_reward_models::Migration),
            Box::new(m20261212_000003_feedback_types::Migration),
            Box::new(m20261216_000004_proposals::Migration),
            Box::new(m20261216_000005_gold::Migration),
            Box::new(m20261216_000006_examples::Migration),
            Box::new(m20261216_000007_project_due::Migration),
            Box::new(m20261216_000008_active_rounds::Migration),
            Box::new(m20261217_000009_label_counts::Migration),
            Box::new(m20261218_000010_login_throttle::Migration),
            Box::new(m20261218_000011_counted_labels::Migration),
            Box::new(m20261218_000012_server_secrets::Migration),
            Box::new(m20261218_000013_episode_timeouts::Migration),
            Box::new(m20261218_000014_obs_keys::Migration),
            Box::new(m20261218_000015_frame_stacks::Migration),
            Box::new(m20261219_000016_final_observations::Migration),
            Box::new(m20261223_000017_project_tallies::Migration),
            Box::new(m20261224_000018_policy_runs::Migration),
        ]
    }
}
