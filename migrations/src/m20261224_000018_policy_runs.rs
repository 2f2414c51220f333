//! Offline RL policy runs on the training worker: the run (queued → running → succeeded /
//! failed / cancelled, back to queued when its worker died so that another resumes it), its
//! latest checkpoint (one row per run, replaced; what a resumed run starts from), its curve
//! points (losses every few steps, scores at each evaluation) and the trained policy.

use crate::fk;
use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.create_table(
            Table::create()
                .table("policy_runs")
                .col(pk_auto("id"))
                .col(integer("dataset_id"))
                .col(integer_null("reward_model_id"))
                .col(string("algo"))
                .col(string("status"))
                .col(text("settings"))
                .col(text_null("error"))
                .col(text_null("report"))
                .col(boolean("cancel_requested"))
                .col(string_null("worker"))
                .col(big_integer_null("heartbeat_at"))
                .col(integer("step").default(0))
                .col(integer("resumes").default(0))
                .col(integer("created_by"))
                .col(big_integer("created_at"))
                .col(big_integer_null("started_at"))
                .col(big_integer_null("finished_at"))
                .foreign_key(&mut fk("policy_runs", "dataset_id", "datasets"))
                .foreign_key(&mut fk("policy_runs", "reward_model_id", "reward_models"))
                .to_owned(),
        )
        .await?;
        m.create_index(
            Index::create()
                .name("idx_policy_runs_status")
                .table("policy_runs")
                .col("status")
                .to_owned(),
        )
        .await?;
        m.create_table(
            Table::create()
                .table("policy_checkpoints")
                .col(integer("run_id").primary_key())
                .col(integer("step"))
                .col(text("meta"))
                .col(blob("tensors"))
                .foreign_key(&mut fk("policy_checkpoints", "run_id", "policy_runs"))
                .to_owned(),
        )
        .await?;
        m.create_table(
            Table::create()
                .table("policy_points")
                .col(pk_auto("id"))
                .col(integer("run_id"))
                .col(integer("step"))
                .col(string("kind"))
                .col(text("value"))
                .foreign_key(&mut fk("policy_points", "run_id", "policy_runs"))
                .to_owned(),
        )
        .await?;
        m.create_index(
            Index::create()
                .name("idx_policy_points_run_kind_step")
                .table("policy_points")
                .col("run_id")
                .col("kind")
                .col("step")
                .unique()
                .to_owned(),
        )
        .await?;
        m.create_table(
            Table::create()
                .table("policy_artifacts")
                .col(integer("run_id").primary_key())
                .col(text("config"))
                .col(blob("weights"))
                .foreign_key(&mut fk("policy_artifacts", "run_id", "policy_runs"))
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        for t in [
            "policy_artifacts",
            "policy_points",
            "policy_checkpoints",
            "policy_runs",
        ] {
            m.drop_table(Table::drop().table(t).if_exists().to_owned())
                .await?;
        }
        Ok(())
    }
}
