//! Expert examples of a project: a few queries with the expert's answer and an analysis
//! (Markdown), shown to annotators beside the instructions and kept out of their queues.

use app::wire::{ExampleItem, ExpertExample};
use sea_orm::{
    ActiveValue::Set, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait, QueryFilter,
    QueryOrder,
};

use super::entities::{expert_example, project};
use super::{StoreError, StoreResult, datasets, projects, queries};
use crate::{feedback, now_ms};

/// Most examples a project shows; more is a training course, not a task description.
pub const MAX_EXAMPLES: usize = 20;

/// Whether query `query_id` is an expert example (shown to every member of its project).
pub async fn is_example(db: &impl ConnectionTrait, query_id: i32) -> StoreResult<bool> {
    Ok(expert_example::Entity::find()
        .filter(expert_example::Column::QueryId.eq(query_id))
        .one(db)
        .await?
        .is_some())
}

/// Replaces the project's examples with `items`, in order, validated like labels.
pub async fn put(
    db: &DatabaseConnection,
    p: &project::Model,
    items: Vec<ExampleItem>,
) -> StoreResult<usize> {
    if items.len() > MAX_EXAMPLES {
        return Err(StoreError::Invalid(format!(
            "at most {MAX_EXAMPLES} expert examples"
        )));
    }
    let kind = projects::feedback_type(p);
    let config = projects::feedback_config(p);
    let d = datasets::by_id(db, p.dataset_id).await?;
    let txn = super::begin_write(db).await?;
    super::lock_project(&txn, p.id, super::ProjectLock::Exclusive).await?;
    expert_example::Entity::delete_many()
        .filter(expert_example::Column::ProjectId.eq(p.id))
        .exec(&txn)
        .await?;
    for (i, item) in items.iter().enumerate() {
        let q = queries::in_project(&txn, p, item.query_id, &format!("examples[{i}]")).await?;
        let ctx = feedback::LabelContext::for_query(&config, &q, &d);
        let label = feedback::normalize(kind, &ctx, &item.label)
            .map_err(|e| StoreError::Invalid(format!("examples[{i}].label: {e}")))?;
        if item.analysis.len() > 20_000 {
            return Err(StoreError::Invalid(format!(
                "examples[{i}].analysis: at most 20 kB"
            )));
        }
        expert_example::Entity::insert(expert_example::ActiveModel {
            project_id: Set(p.id),
            query_id: Set(q.id),
            ordinal: Set(i as i32),
            label: Set(label.to_string()),
            analysis: Set(item.analysis.clone()),
            created_at: Set(now_ms()),
            ..Default::default()
        })
        .exec(&txn)
        .await
        .map_err(|e| {
            if super::is_unique_violation(&e) {
                StoreError::Invalid(format!("examples[{i}]: query {} is listed twice", q.id))
            } else {
                e.into()
            }
        })?;
    }
    txn.commit().await?;
    Ok(items.len())
}

/// Adds one example at the end of the list, or replaces the answer and analysis of the query's
/// example where it is one already.
pub async fn add(
    db: &DatabaseConnection,
    p: &project::Model,
    item: ExampleItem,
) -> StoreResult<usize> {
    let mut items: Vec<ExampleItem> = expert_example::Entity::find()
        .filter(expert_example::Column::ProjectId.eq(p.id))
        .order_by_asc(expert_example::Column::Ordinal)
        .all(db)
        .await?
        .into_iter()
        .map(|r| ExampleItem {
            query_id: r.query_id,
            label: serde_json::from_str(&r.label).unwrap_or(serde_json::Value::Null),
            analysis: r.analysis,
        })
        .collect();
    match items.iter_mut().find(|e| e.query_id == item.query_id) {
        Some(e) => *e = item,
        None => items.push(item),
    }
    put(db, p, items).await
}

/// The project's examples in order, with the analysis rendered to safe HTML.
pub async fn list(
    db: &impl ConnectionTrait,
    p: &project::Model,
) -> StoreResult<Vec<ExpertExample>> {
    let rows = expert_example::Entity::find()
        .filter(expert_example::Column::ProjectId.eq(p.id))
        .order_by_asc(expert_example::Column::Ordinal)
        .all(db)
        .await?;
    let mut out = Vec::with_capacity(rows.len());
    for r in rows {
        let q = queries::by_id(db, r.query_id).await?;
        out.push(ExpertExample {
            query: queries::info(&q, p, false),
            label: serde_json::from_str(&r.label).unwrap_or(serde_json::Value::Null),
            analysis_html: app::markdown::render_markdown(&r.analysis),
            analysis: r.analysis,
        });
    }
    Ok(out)
}
