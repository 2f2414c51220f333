//! The training worker: claims queued runs from the store (so with several replicas each run
//! is trained by exactly one), trains on the blocking pool, streams per-epoch metrics into the
//! store, honours cancellation between batches, and stores the artifact together with the
//! `succeeded` status. A run whose worker dies stops beating and is failed by the next worker.
//!
//! The worker trains on the device opened at startup (`UNIRLHF_TRAINING_DEVICE`); the trained
//! model's report and round selection run there too, and the artifact is written from the host.

use super::sets;
use crate::reward::artifact;
use crate::reward::config::{ModelKind, TrainConfig};
use crate::reward::error::RewardError;
use crate::reward::train::{EpochReport, train_cancellable};
use crate::store::entities::reward_model;
use crate::store::{datasets, gold, policy_runs, projects, reward_models, rounds};
use app::wire::{EpochInfo, RewardReport};
use candle_core::Device;
use sea_orm::DatabaseConnection;
use std::ops::ControlFlow;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;
use tokio::sync::Notify;

/// How often a running run's worker beats; a run that has not beaten for the `stale` time
/// given to [`spawn_worker`] belongs to a dead worker (keep it several beats long).
const HEARTBEAT: Duration = Duration::from_secs(1);
const IDLE_POLL: Duration = Duration::from_secs(2);

/// Starts the worker loop on the runtime; `notify` wakes it when a run is queued. Runs whose
/// worker stopped beating `stale` ago (a crashed process) are failed, on every poll. Runs
/// train on `device` (opened once by the caller, so a missing GPU fails startup instead).
pub fn spawn_worker(
    db: DatabaseConnection,
    notify: Arc<Notify>,
    stale: Duration,
    device: Device,
) -> tokio::task::JoinHandle<()> {
    let id = format!("{}-{}", std::process::id(), crate::now_ms());
    let stale_ms = stale.as_millis() as i64;
    let poll = IDLE_POLL.min(stale / 2);
    tokio::spawn(async move {
        loop {
            if let Err(e) = reward_models::fail_stale(&db, stale_ms).await {
                tracing::warn!(error = %e, "could not check for stale training runs");
            }
            // A policy run whose worker died resumes from its checkpoint (reward runs are short
            // and start over).
            if let Err(e) = policy_runs::requeue_stale(&db, stale_ms).await {
                tracing::warn!(error = %e, "could not check for stale policy runs");
            }
            match reward_models::claim_next(&db, &id).await {
                Ok(Some(run)) => execute(&db, run, &device).await,
                Ok(None) => match policy_runs::claim_next(&db, &id).await {
                    Ok(Some(run)) => super::policies::execute(&db, run, &device).await,
                    Ok(None) => {
                        let _ = tokio::time::timeout(poll, notify.notified()).await;
                    }
                    Err(e) => {
                        tracing::warn!(error = %e, "could not claim a policy run");
                        tokio::time::sleep(poll).await;
                    }
                },
                Err(e) => {
                    tracing::warn!(error = %e, "could not claim a training run");
                    tokio::time::sleep(poll).await;
                }
            }
        }
    })
}

/// What a finished training hands back to the async side.
struct Outcome {
    config: String,
    weights: Vec<u8>,
    report: RewardReport,
    /// An active round's chosen pairs.
    selected: Vec<(i64, i64)>,
}

/// Everything a run needs, loaded before the CPU work starts.
struct Prepared {
    set: sets::OwnedSet,
    cfg: TrainConfig,
    true_rewards: Vec<f32>,
    round: Option<rounds::RoundPlan>,
    /// Held-out random pairs for the report's agreement with the true reward.
    truth_pairs: Vec<(i64, i64)>,
    seg_len: usize,
}

async fn prepare(db: &DatabaseConnection, run: &reward_model::Model) -> Result<Prepared, String> {
    let kind: ModelKind = run.kind.parse().map_err(|e: RewardError| e.to_string())?;
    let overrides: serde_json::Value =
        serde_json::from_str(&run.settings).unwrap_or(serde_json::Value::Null);
    let cfg = TrainConfig::with_overrides(kind, &overrides).map_err(|e| e.to_string())?;
    let p = projects::by_id(db, run.project_id)
        .await
        .map_err(|e| e.to_string())?;
    let d = datasets::by_id(db, run.dataset_id)
        .await
        .map_err(|e| e.to_string())?;
    // Labels of annotators flagged by the gold filter do not train.
    let rows = gold::usable_rows(db, &p).await.map_err(|e| e.to_string())?;
    let mut specs = Vec::with_capacity(rows.len());
    for r in &rows {
        let value: serde_json::Value =
            serde_json::from_str(&r.label.value).map_err(|e| e.to_string())?;
        specs.push(sets::LabelSpec {
            start_0: r.query.start_0,
            start_1: (r.query.arity != 1).then_some(r.query.start_1),
            value,
        });
    }
    if specs.len() < 2 {
        return Err(format!(
            "the project has {} labels; training needs at least 2",
            specs.len()
        ));
    }
    let raw = datasets::read_steps(db, &d, 0, d.num_steps)
        .await
        .map_err(|e| e.to_string())?;
    let (steps, true_rewards) = sets::steps_from_store(&d, raw)?;
    let round = rounds::plan(db, run).await.map_err(|e| e.to_string())?;
    let spans = projects::episode_spans(db, d.id)
        .await
        .map_err(|e| e.to_string())?;
    let truth_pairs = sets::truth_pairs(&spans, i64::from(p.segment_length));
    let set = sets::training_set(
        projects::feedback_type(&p),
        &projects::feedback_config(&p),
        steps,
        p.segment_length as usize,
        &specs,
    )?;
    Ok(Prepared {
        set,
        cfg,
        true_rewards,
        round,
        truth_pairs,
        seg_len: p.segment_length as usize,
    })
}

pub fn epoch_info(e: &EpochReport) -> EpochInfo {
    EpochInfo {
        epoch: e.epoch as i32,
        train_loss: e.train_loss,
        val_accuracy: e.val_accuracy.unwrap_or(0.0),
        val_accuracy_no_ties: e.val_accuracy_decisive,
        seconds: e.elapsed_s,
    }
}

/// Trains and reports; runs on a blocking thread.
fn train_blocking(
    prepared: Prepared,
    device: &Device,
    cancel: &AtomicBool,
    tx: tokio::sync::mpsc::UnboundedSender<EpochReport>,
) -> Result<Outcome, RewardError> {
    let Prepared {
        set,
        cfg,
        true_rewards,
        round,
        truth_pairs,
        seg_len,
    } = prepared;
    let mut progress = |e: EpochReport| {
        let _ = tx.send(e);
        ControlFlow::Continue(())
    };
    let trained = train_cancellable(set.as_training(), &cfg, device, &mut progress, cancel)?;
    let report = sets::report(
        trained.model.as_reward(),
        set.steps(),
        &true_rewards,
        &trained.report,
        &sets::Truth {
            pairs: &truth_pairs,
            seg_len,
        },
    )
    .map_err(RewardError::Data)?;
    let selected = match (round, trained.model.as_reward()) {
        (Some(plan), Some(model)) => sets::select_round(model, set.steps(), &plan, seg_len)?,
        _ => Vec::new(),
    };
    let dir = tempfile::tempdir().map_err(|e| RewardError::Io {
        path: std::env::temp_dir(),
        source: e,
    })?;
    trained.save(dir.path())?;
    let (config, weights) = read_artifact(dir.path())?;
    Ok(Outcome {
        config,
        weights,
        report,
        selected,
    })
}

/// The two files of a saved artifact.
pub fn read_artifact(dir: &Path) -> Result<(String, Vec<u8>), RewardError> {
    let cfg_path = dir.join(artifact::CONFIG_FILE);
    let w_path = dir.join(artifact::WEIGHTS_FILE);
    let config = std::fs::read_to_string(&cfg_path).map_err(|e| RewardError::Io {
        path: cfg_path,
        source: e,
    })?;
    let weights = std::fs::read(&w_path).map_err(|e| RewardError::Io {
        path: w_path,
        source: e,
    })?;
    Ok((config, weights))
}

/// Writes an artifact kept in the store to `dir` (for loading or downloading).
pub fn write_artifact(dir: &Path, config: &str, weights: &[u8]) -> std::io::Result<()> {
    std::fs::write(dir.join(artifact::CONFIG_FILE), config)?;
    std::fs::write(dir.join(artifact::WEIGHTS_FILE), weights)
}

async fn execute(db: &DatabaseConnection, run: reward_model::Model, device: &Device) {
    let id = run.id;
    tracing::info!(run = id, kind = run.kind.as_str(), "training started");
    let prepared = match prepare(db, &run).await {
        Ok(p) => p,
        Err(e) => {
            let _ =
                reward_models::finish_without_model(db, id, reward_models::FAILED, Some(e)).await;
            return;
        }
    };
    let cancel = Arc::new(AtomicBool::new(false));
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
    let flag = cancel.clone();
    let device = device.clone();
    let mut task =
        tokio::task::spawn_blocking(move || train_blocking(prepared, &device, &flag, tx));
    let mut beat = tokio::time::interval(HEARTBEAT);
    let result = loop {
        tokio::select! {
            res = &mut task => break res,
            Some(e) = rx.recv() => {
                if let Err(err) = reward_models::add_epoch(db, id, &epoch_info(&e)).await {
                    tracing::warn!(run = id, error = %err, "could not record an epoch");
                }
            }
            _ = beat.tick() => {
                let _ = reward_models::heartbeat(db, id).await;
                if reward_models::cancel_requested(db, id).await.unwrap_or(false) {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
        }
    };
    while let Ok(e) = rx.try_recv() {
        let _ = reward_models::add_epoch(db, id, &epoch_info(&e)).await;
    }
    let end = match result {
        Ok(Ok(out)) => {
            let selected = out.selected;
            let round = (!selected.is_empty()).then_some((run.project_id, selected.as_slice()));
            let end = reward_models::succeed_with_round(
                db,
                id,
                &out.config,
                out.weights,
                &out.report,
                round,
            )
            .await;
            if let (Ok(n), Some(_)) = (&end, round) {
                tracing::info!(run = id, added = n, "active round added queries");
            }
            end.map(|_| ())
        }
        Ok(Err(RewardError::Cancelled)) => {
            reward_models::finish_without_model(db, id, reward_models::CANCELLED, None).await
        }
        Ok(Err(e)) => {
            reward_models::finish_without_model(db, id, reward_models::FAILED, Some(e.to_string()))
                .await
        }
        Err(e) => {
            tracing::error!(run = id, error = %e, "training worker panicked");
            reward_models::finish_without_model(
                db,
                id,
                reward_models::FAILED,
                Some("training crashed".into()),
            )
            .await
        }
    };
    if let Err(e) = end {
        tracing::error!(run = id, error = %e, "could not record the end of a training run");
    }
    tracing::info!(run = id, "training ended");
}
