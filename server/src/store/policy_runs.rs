//! Policy runs in the store: the run row (claimed by one worker with a conditional update, as
//! reward runs), its latest checkpoint, its curve points and its trained policy. A run whose
//! worker stops beating goes back to `queued` with its checkpoint, so the next worker resumes
//! it instead of starting over.

use super::entities::{policy_artifact, policy_checkpoint, policy_point, policy_run};
use super::reward_models::{CANCELLED, QUEUED, RUNNING, SUCCEEDED};
use super::{StoreError, StoreResult};
use crate::now_ms;
use sea_orm::sea_query::{Expr, ExprTrait, OnConflict};
use sea_orm::{
    ActiveModelTrait, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait, QueryFilter,
    QueryOrder, QuerySelect, Set, TransactionTrait,
};

pub struct NewRun<'a> {
    pub dataset_id: i32,
    pub reward_model_id: Option<i32>,
    pub algo: &'a str,
    pub settings: &'a serde_json::Value,
    pub created_by: i32,
}

pub async fn create(db: &impl ConnectionTrait, r: NewRun<'_>) -> StoreResult<policy_run::Model> {
    Ok(policy_run::ActiveModel {
        dataset_id: Set(r.dataset_id),
        reward_model_id: Set(r.reward_model_id),
        algo: Set(r.algo.to_owned()),
        status: Set(QUEUED.to_owned()),
        settings: Set(r.settings.to_string()),
        error: Set(None),
        report: Set(None),
        cancel_requested: Set(false),
        worker: Set(None),
        heartbeat_at: Set(None),
        step: Set(0),
        resumes: Set(0),
        created_by: Set(r.created_by),
        created_at: Set(now_ms()),
        started_at: Set(None),
        finished_at: Set(None),
        ..Default::default()
    }
    .insert(db)
    .await?)
}

pub async fn by_id(db: &impl ConnectionTrait, id: i32) -> StoreResult<policy_run::Model> {
    policy_run::Entity::find_by_id(id)
        .one(db)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("no policy run {id}")))
}

pub async fn list(db: &impl ConnectionTrait) -> StoreResult<Vec<policy_run::Model>> {
    Ok(policy_run::Entity::find()
        .order_by_desc(policy_run::Column::Id)
        .all(db)
        .await?)
}

/// Claims the oldest queued run for `worker` (a resumed one keeps its `started_at`).
pub async fn claim_next(
    db: &impl ConnectionTrait,
    worker: &str,
) -> StoreResult<Option<policy_run::Model>> {
    let candidate = policy_run::Entity::find()
        .filter(policy_run::Column::Status.eq(QUEUED))
        .order_by_asc(policy_run::Column::Id)
        .limit(1)
        .one(db)
        .await?;
    let Some(c) = candidate else { return Ok(None) };
    let now = now_ms();
    let res = policy_run::Entity::update_many()
        .col_expr(policy_run::Column::Status, Expr::value(RUNNING))
        .col_expr(policy_run::Column::Worker, Expr::value(worker))
        .col_expr(
            policy_run::Column::StartedAt,
            Expr::value(c.started_at.unwrap_or(now)),
        )
        .col_expr(policy_run::Column::HeartbeatAt, Expr::value(now))
        .filter(policy_run::Column::Id.eq(c.id))
        .filter(policy_run::Column::Status.eq(QUEUED))
        .exec(db)
        .await?;
    if res.rows_affected != 1 {
        return Ok(None);
    }
    Ok(Some(by_id(db, c.id).await?))
}

/// Beats for a running run and records its step; whether a cancel was asked for.
pub async fn heartbeat(db: &impl ConnectionTrait, id: i32, step: usize) -> StoreResult<bool> {
    policy_run::Entity::update_many()
        .col_expr(policy_run::Column::HeartbeatAt, Expr::value(now_ms()))
        .col_expr(
            policy_run::Column::Step,
            Expr::value(i32::try_from(step).unwrap_or(i32::MAX)),
        )
        .filter(policy_run::Column::Id.eq(id))
        .filter(policy_run::Column::Status.eq(RUNNING))
        .exec(db)
        .await?;
    Ok(by_id(db, id).await?.cancel_requested)
}

/// Asks a run to stop: a queued run is cancelled at once, a running one at its next beat.
pub async fn request_cancel(db: &impl ConnectionTrait, id: i32) -> StoreResult<policy_run::Model> {
    let m = by_id(db, id).await?;
    match m.status.as_str() {
        QUEUED => {
            policy_run::Entity::update_many()
                .col_expr(policy_run::Column::Status, Expr::value(CANCELLED))
                .col_expr(policy_run::Column::CancelRequested, Expr::value(true))
                .col_expr(policy_run::Column::FinishedAt, Expr::value(now_ms()))
                .filter(policy_run::Column::Id.eq(id))
                .filter(policy_run::Column::Status.eq(QUEUED))
                .exec(db)
                .await?;
        }
        RUNNING => {
            policy_run::Entity::update_many()
                .col_expr(policy_run::Column::CancelRequested, Expr::value(true))
                .filter(policy_run::Column::Id.eq(id))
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

/// Ends a run without a policy (`failed` or `cancelled`); its checkpoint goes.
pub async fn finish_without_policy(
    db: &DatabaseConnection,
    id: i32,
    status: &str,
    error: Option<String>,
) -> StoreResult<()> {
    let txn = db.begin().await?;
    policy_run::Entity::update_many()
        .col_expr(policy_run::Column::Status, Expr::value(status))
        .col_expr(policy_run::Column::Error, Expr::value(error))
        .col_expr(policy_run::Column::FinishedAt, Expr::value(now_ms()))
        .filter(policy_run::Column::Id.eq(id))
        .exec(&txn)
        .await?;
    policy_checkpoint::Entity::delete_by_id(id)
        .exec(&txn)
        .await?;
    txn.commit().await?;
    Ok(())
}

/// Stores the trained policy with the `succeeded` status in one transaction; the checkpoint
/// goes (the policy is what is kept).
pub async fn succeed(
    db: &DatabaseConnection,
    id: i32,
    step: usize,
    config: &str,
    weights: Vec<u8>,
    report: &str,
) -> StoreResult<()> {
    let txn = db.begin().await?;
    policy_artifact::ActiveModel {
        run_id: Set(id),
        config: Set(config.to_owned()),
        weights: Set(weights),
    }
    .insert(&txn)
    .await?;
    policy_run::Entity::update_many()
        .col_expr(policy_run::Column::Status, Expr::value(SUCCEEDED))
        .col_expr(policy_run::Column::Report, Expr::value(report))
        .col_expr(
            policy_run::Column::Step,
            Expr::value(i32::try_from(step).unwrap_or(i32::MAX)),
        )
        .col_expr(policy_run::Column::FinishedAt, Expr::value(now_ms()))
        .filter(policy_run::Column::Id.eq(id))
        .exec(&txn)
        .await?;
    policy_checkpoint::Entity::delete_by_id(id)
        .exec(&txn)
        .await?;
    txn.commit().await?;
    Ok(())
}

pub async fn artifact(db: &impl ConnectionTrait, id: i32) -> StoreResult<policy_artifact::Model> {
    policy_artifact::Entity::find_by_id(id)
        .one(db)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("policy run {id} has no trained policy")))
}

/// Replaces the run's checkpoint, together with the curve points since the previous one: a
/// resumed run redraws exactly the points after its checkpoint, so none may be stored past it.
pub async fn save_checkpoint(
    db: &DatabaseConnection,
    id: i32,
    step: usize,
    meta: &str,
    tensors: Vec<u8>,
    points: &[(usize, &str, String)],
) -> StoreResult<()> {
    let txn = db.begin().await?;
    add_points_in(&txn, id, points).await?;
    let step = i32::try_from(step).unwrap_or(i32::MAX);
    policy_checkpoint::Entity::insert(policy_checkpoint::ActiveModel {
        run_id: Set(id),
        step: Set(step),
        meta: Set(meta.to_owned()),
        tensors: Set(tensors),
    })
    .on_conflict(
        OnConflict::column(policy_checkpoint::Column::RunId)
            .update_columns([
                policy_checkpoint::Column::Step,
                policy_checkpoint::Column::Meta,
                policy_checkpoint::Column::Tensors,
            ])
            .to_owned(),
    )
    .exec(&txn)
    .await?;
    policy_run::Entity::update_many()
        .col_expr(policy_run::Column::Step, Expr::value(step))
        .filter(policy_run::Column::Id.eq(id))
        .exec(&txn)
        .await?;
    txn.commit().await?;
    Ok(())
}

/// Adds curve points `(step, kind, JSON)` (at the end of a run: those since the checkpoint).
pub async fn add_points(
    db: &impl ConnectionTrait,
    id: i32,
    points: &[(usize, &str, String)],
) -> StoreResult<()> {
    add_points_in(db, id, points).await
}

async fn add_points_in(
    db: &impl ConnectionTrait,
    id: i32,
    points: &[(usize, &str, String)],
) -> StoreResult<()> {
    if points.is_empty() {
        return Ok(());
    }
    let rows = points
        .iter()
        .map(|(step, kind, value)| policy_point::ActiveModel {
            run_id: Set(id),
            step: Set(i32::try_from(*step).unwrap_or(i32::MAX)),
            kind: Set((*kind).to_owned()),
            value: Set(value.clone()),
            ..Default::default()
        });
    // A point already there (the same step drawn again) stays.
    policy_point::Entity::insert_many(rows)
        .on_conflict_do_nothing_on([
            policy_point::Column::RunId,
            policy_point::Column::Kind,
            policy_point::Column::Step,
        ])
        .exec(db)
        .await?;
    Ok(())
}

pub async fn points(db: &impl ConnectionTrait, id: i32) -> StoreResult<Vec<policy_point::Model>> {
    Ok(policy_point::Entity::find()
        .filter(policy_point::Column::RunId.eq(id))
        .order_by_asc(policy_point::Column::Step)
        .order_by_asc(policy_point::Column::Kind)
        .all(db)
        .await?)
}

pub async fn checkpoint(
    db: &impl ConnectionTrait,
    id: i32,
) -> StoreResult<Option<policy_checkpoint::Model>> {
    Ok(policy_checkpoint::Entity::find_by_id(id).one(db).await?)
}

/// The step of the run's checkpoint, without reading its tensors.
pub async fn checkpoint_step(db: &impl ConnectionTrait, id: i32) -> StoreResult<Option<i32>> {
    Ok(policy_checkpoint::Entity::find_by_id(id)
        .select_only()
        .column(policy_checkpoint::Column::Step)
        .into_tuple::<i32>()
        .one(db)
        .await?)
}

/// Notes that the run was taken up again from its checkpoint.
pub async fn count_resume(db: &impl ConnectionTrait, id: i32) -> StoreResult<()> {
    policy_run::Entity::update_many()
        .col_expr(
            policy_run::Column::Resumes,
            Expr::col(policy_run::Column::Resumes).add(1),
        )
        .filter(policy_run::Column::Id.eq(id))
        .exec(db)
        .await?;
    Ok(())
}

/// Runs whose worker stopped beating (a crashed or killed server) go back to the queue, to be
/// resumed from their checkpoint by the next worker.
pub async fn requeue_stale(db: &impl ConnectionTrait, older_than_ms: i64) -> StoreResult<u64> {
    let cutoff = now_ms() - older_than_ms;
    let res = policy_run::Entity::update_many()
        .col_expr(policy_run::Column::Status, Expr::value(QUEUED))
        .col_expr(
            policy_run::Column::Worker,
            Expr::value(Option::<String>::None),
        )
        .filter(policy_run::Column::Status.eq(RUNNING))
        .filter(policy_run::Column::HeartbeatAt.lt(cutoff))
        .exec(db)
        .await?;
    Ok(res.rows_affected)
}
