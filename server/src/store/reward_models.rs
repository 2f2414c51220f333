//! Reward-model training runs in the store. A run is claimed by exactly one worker with a
//! conditional update (`WHERE status = 'queued'`), keeps a heartbeat while it trains, and ends
//! with its artifact written in the same transaction as its `succeeded` status, so a model that
//! loads is always a whole one.

use super::entities::{reward_artifact, reward_epoch, reward_model};
use super::{StoreError, StoreResult};
use crate::{now_ms, rfc3339};
use app::wire::{EpochInfo, RewardModelInfo, RewardReport};
use sea_orm::sea_query::Expr;
use sea_orm::{
    ActiveModelTrait, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait, QueryFilter,
    QueryOrder, QuerySelect, Set,
};

pub const QUEUED: &str = "queued";
pub const RUNNING: &str = "running";
pub const SUCCEEDED: &str = "succeeded";
pub const FAILED: &str = "failed";
pub const CANCELLED: &str = "cancelled";

pub async fn create(
    db: &impl ConnectionTrait,
    project_id: i32,
    dataset_id: i32,
    kind: &str,
    settings: &serde_json::Value,
    created_by: i32,
) -> StoreResult<reward_model::Model> {
    insert(db, project_id, dataset_id, kind, settings, created_by, None).await
}

/// A run that trains the model of an active-selection round (see `store::rounds`).
pub async fn create_for_round(
    db: &impl ConnectionTrait,
    project_id: i32,
    dataset_id: i32,
    kind: &str,
    settings: &serde_json::Value,
    created_by: i32,
    round: i32,
) -> StoreResult<reward_model::Model> {
    insert(
        db,
        project_id,
        dataset_id,
        kind,
        settings,
        created_by,
        Some(round),
    )
    .await
}

async fn insert(
    db: &impl ConnectionTrait,
    project_id: i32,
    dataset_id: i32,
    kind: &str,
    settings: &serde_json::Value,
    created_by: i32,
    round: Option<i32>,
) -> StoreResult<reward_model::Model> {
    Ok(reward_model::ActiveModel {
        round: Set(round),
        project_id: Set(project_id),
        dataset_id: Set(dataset_id),
        kind: Set(kind.to_owned()),
        status: Set(QUEUED.to_owned()),
        settings: Set(settings.to_string()),
        error: Set(None),
        report: Set(None),
        cancel_requested: Set(false),
        worker: Set(None),
        heartbeat_at: Set(None),
        created_by: Set(created_by),
        created_at: Set(now_ms()),
        started_at: Set(None),
        finished_at: Set(None),
        ..Default::default()
    }
    .insert(db)
    .await?)
}

pub async fn by_id(db: &impl ConnectionTrait, id: i32) -> StoreResult<reward_model::Model> {
    reward_model::Entity::find_by_id(id)
        .one(db)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("no reward model {id}")))
}

pub async fn list(db: &impl ConnectionTrait) -> StoreResult<Vec<reward_model::Model>> {
    Ok(reward_model::Entity::find()
        .order_by_desc(reward_model::Column::Id)
        .all(db)
        .await?)
}

pub async fn epochs(db: &impl ConnectionTrait, id: i32) -> StoreResult<Vec<reward_epoch::Model>> {
    Ok(reward_epoch::Entity::find()
        .filter(reward_epoch::Column::ModelId.eq(id))
        .order_by_asc(reward_epoch::Column::Epoch)
        .all(db)
        .await?)
}

pub async fn info(
    db: &impl ConnectionTrait,
    m: &reward_model::Model,
) -> StoreResult<RewardModelInfo> {
    let epochs = epochs(db, m.id)
        .await?
        .into_iter()
        .map(|e| EpochInfo {
            epoch: e.epoch,
            train_loss: e.train_loss,
            val_accuracy: e.val_accuracy,
            val_accuracy_no_ties: e.val_accuracy_no_ties,
            seconds: e.seconds,
        })
        .collect();
    Ok(RewardModelInfo {
        id: m.id,
        project_id: m.project_id,
        dataset_id: m.dataset_id,
        kind: m.kind.clone(),
        status: m.status.clone(),
        settings: serde_json::from_str(&m.settings).unwrap_or(serde_json::Value::Null),
        error: m.error.clone(),
        created_at: rfc3339(m.created_at),
        started_at: m.started_at.map(rfc3339),
        finished_at: m.finished_at.map(rfc3339),
        epochs,
        report: m
            .report
            .as_deref()
            .and_then(|r| serde_json::from_str::<RewardReport>(r).ok()),
        round: m.round,
    })
}

/// Claims the oldest queued run for `worker`; None when there is none (or another worker won).
pub async fn claim_next(
    db: &impl ConnectionTrait,
    worker: &str,
) -> StoreResult<Option<reward_model::Model>> {
    let candidate = reward_model::Entity::find()
        .filter(reward_model::Column::Status.eq(QUEUED))
        .order_by_asc(reward_model::Column::Id)
        .limit(1)
        .one(db)
        .await?;
    let Some(c) = candidate else { return Ok(None) };
    let now = now_ms();
    let res = reward_model::Entity::update_many()
        .col_expr(reward_model::Column::Status, Expr::value(RUNNING))
        .col_expr(reward_model::Column::Worker, Expr::value(worker))
        .col_expr(reward_model::Column::StartedAt, Expr::value(now))
        .col_expr(reward_model::Column::HeartbeatAt, Expr::value(now))
        .filter(reward_model::Column::Id.eq(c.id))
        .filter(reward_model::Column::Status.eq(QUEUED))
        .exec(db)
        .await?;
    if res.rows_affected != 1 {
        return Ok(None);
    }
    Ok(Some(by_id(db, c.id).await?))
}

pub async fn heartbeat(db: &impl ConnectionTrait, id: i32) -> StoreResult<()> {
    reward_model::Entity::update_many()
        .col_expr(reward_model::Column::HeartbeatAt, Expr::value(now_ms()))
        .filter(reward_model::Column::Id.eq(id))
        .exec(db)
        .await?;
    Ok(())
}

pub async fn add_epoch(db: &impl ConnectionTrait, id: i32, e: &EpochInfo) -> StoreResult<()> {
    reward_epoch::ActiveModel {
        model_id: Set(id),
        epoch: Set(e.epoch),
        train_loss: Set(e.train_loss),
        val_accuracy: Set(e.val_accuracy),
        val_accuracy_no_ties: Set(e.val_accuracy_no_ties),
        seconds: Set(e.seconds),
        ..Default::default()
    }
    .insert(db)
    .await?;
    heartbeat(db, id).await
}

pub async fn cancel_requested(db: &impl ConnectionTrait, id: i32) -> StoreResult<bool> {
    Ok(by_id(db, id).await?.cancel_requested)
}

/// Asks a run to stop: a queued run is cancelled at once, a running one at its next epoch.
pub async fn request_cancel(
    db: &impl ConnectionTrait,
    id: i32,
) -> StoreResult<reward_model::Model> {
    let m = by_id(db, id).await?;
    match m.status.as_str() {
        QUEUED => {
            reward_model::Entity::update_many()
                .col_expr(reward_model::Column::Status, Expr::value(CANCELLED))
                .col_expr(reward_model::Column::CancelRequested, Expr::value(true))
                .col_expr(reward_model::Column::FinishedAt, Expr::value(now_ms()))
                .filter(reward_model::Column::Id.eq(id))
                .filter(reward_model::Column::Status.eq(QUEUED))
                .exec(db)
                .await?;
        }
        RUNNING => {
            reward_model::Entity::update_many()
                .col_expr(reward_model::Column::CancelRequested, Expr::value(true))
                .filter(reward_model::Column::Id.eq(id))
                .exec(db)
                .await?;
        }
        _ => {
            return Err(StoreError::Conflict(format!(
                "the run has already ended ({})",
                m.status
            )));
        }
    }
    by_id(db, id).await
}

/// Ends a run without a model (`failed` or `cancelled`).
pub async fn finish_without_model(
    db: &impl ConnectionTrait,
    id: i32,
    status: &str,
    error: Option<String>,
) -> StoreResult<()> {
    reward_model::Entity::update_many()
        .col_expr(reward_model::Column::Status, Expr::value(status))
        .col_expr(reward_model::Column::Error, Expr::value(error))
        .col_expr(reward_model::Column::FinishedAt, Expr::value(now_ms()))
        .filter(reward_model::Column::Id.eq(id))
        .exec(db)
        .await?;
    Ok(())
}

/// Stores a run's model with its `succeeded` status and, for an active round's run, its chosen
/// pairs (`(project, pairs)`) as queries, all in one transaction; returns how many were added.
pub async fn succeed_with_round(
    db: &DatabaseConnection,
    id: i32,
    config: &str,
    weights: Vec<u8>,
    report: &RewardReport,
    round: Option<(i32, &[(i64, i64)])>,
) -> StoreResult<usize> {
    let txn = super::begin_write(db).await?;
    let added = match round {
        Some((project_id, pairs)) => super::rounds::append_in(&txn, project_id, pairs).await?,
        None => 0,
    };
    reward_artifact::ActiveModel {
        model_id: Set(id),
        config: Set(config.to_owned()),
        weights: Set(weights),
    }
    .insert(&txn)
    .await?;
    let report = serde_json::to_string(report).map_err(|e| StoreError::Invalid(e.to_string()))?;
    reward_model::Entity::update_many()
        .col_expr(reward_model::Column::Status, Expr::value(SUCCEEDED))
        .col_expr(reward_model::Column::Report, Expr::value(report))
        .col_expr(reward_model::Column::FinishedAt, Expr::value(now_ms()))
        .filter(reward_model::Column::Id.eq(id))
        .exec(&txn)
        .await?;
    txn.commit().await?;
    Ok(added)
}

pub async fn artifact(db: &impl ConnectionTrait, id: i32) -> StoreResult<reward_artifact::Model> {
    reward_artifact::Entity::find_by_id(id)
        .one(db)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("reward model {id} has no trained weights")))
}

/// Runs whose worker stopped beating (a crashed or killed server) end as failed.
pub async fn fail_stale(db: &impl ConnectionTrait, older_than_ms: i64) -> StoreResult<u64> {
    let cutoff = now_ms() - older_than_ms;
    let res = reward_model::Entity::update_many()
        .col_expr(reward_model::Column::Status, Expr::value(FAILED))
        .col_expr(
            reward_model::Column::Error,
            Expr::value("interrupted: the server running it stopped during training"),
        )
        .col_expr(reward_model::Column::FinishedAt, Expr::value(now_ms()))
        .filter(reward_model::Column::Status.eq(RUNNING))
        .filter(reward_model::Column::HeartbeatAt.lt(cutoff))
        .exec(db)
        .await?;
    Ok(res.rows_affected)
}
