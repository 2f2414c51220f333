//! A project's label counters: labels given and queries with all the labels they need, kept up
//! to date by every label insert and withdrawal (under the project's lock), so that progress on
//! every `next` is two column reads instead of a count over all the project's labels. Also an
//! index for one annotator's labels in a project.

use sea_orm_migration::{prelude::*, schema::*};

#[derive(DeriveMigrationName)]
pub struct Migration;

#[async_trait::async_trait]
impl MigrationTrait for Migration {
    async fn up(&self, m: &SchemaManager) -> Result<(), DbErr> {
        for col in ["label_count", "complete_count"] {
            m.alter_table(
                Table::alter()
                    .table("projects")
                    .add_column(big_integer(col).default(0))
                    .to_owned(),
            )
            .await?;
        }
        m.get_connection()
            .execute_unprepared(
                "UPDATE projects SET \
                 label_count = (SELECT COUNT(*) FROM labels l WHERE l.project_id = projects.id), \
                 complete_count = (SELECT COUNT(*) FROM queries q WHERE q.project_id = projects.id \
                     AND (SELECT COUNT(*) FROM labels l WHERE l.query_id = q.id) >= projects.overlap)",
            )
            .await?;
        m.create_index(
            Index::create()
                .name("idx_labels_user_id_project_id")
                .table("labels")
                .col("user_id")
                .col("project_id")
                .to_owned(),
        )
        .await
    }

    async fn down(&self, m: &SchemaManager) -> Result<(), DbErr> {
        m.drop_index(
            Index::drop()
                .name("idx_labels_user_id_project_id")
                .table("labels")
                .to_owned(),
        )
        .await?;
        for col in ["complete_count", "label_count"] {
            m.alter_table(Table::alter().table("projects").drop_column(col).to_owned())
                .await?;
        }
        Ok(())
    }
}
