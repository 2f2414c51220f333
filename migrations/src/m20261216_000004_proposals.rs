//! Proposal boxes of visual datasets: boxes supplied with a dataset per frame (e.g. by an object
//! detector) that the visual widget pre-highlights and the annotator deselects where irrelevant.
//! One row per (dataset, global step), the boxes as JSON.

use crate::fk;
use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.create_table(
            Table::create()
                .table("dataset_proposals")
                .col(pk_auto("id"))
                .col(integer("dataset_id"))
                .col(big_integer("step"))
                .col(text("boxes"))
                .foreign_key(&mut fk("dataset_proposals", "dataset_id", "datasets"))
                .to_owned(),
        )
        .await?;
        m.create_index(
            Index::create()
                .name("idx_dataset_proposals_step")
                .table("dataset_proposals")
                .col("dataset_id")
                .col("step")
                .unique()
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.drop_table(Table::drop().table("dataset_proposals").to_owned())
            .await
    }
}
