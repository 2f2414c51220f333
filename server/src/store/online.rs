//! Online runs: the feedback buffer of an RL agent that is still training. A run is an empty
//! dataset plus a comparative project with the `schedule` sampler; each pushed segment becomes
//! one episode of the dataset (appended to its step blocks in one transaction) and pairs of
//! segments become queries, served newest first. Retraining every `retrain_every` labels goes
//! through the ordinary training worker (`reward_models.round` numbers the retrainings).

use super::entities::{dataset, dataset_block, episode, label, project, query, reward_model};
use super::{StoreError, StoreResult, datasets, ph, projects, reward_models};
use crate::dataset::RawDataset;
use crate::dataset::blocks::{self, Layout};
use crate::now_ms;
use crate::reward::config::{ModelKind, TrainConfig};
use app::wire::{
    CreateOnlineRun, CreateProject, FeedbackType, OnlineLabel, OnlineRunInfo, OnlineSettings,
    PushedInfo, PushedSegment, RenderHint,
};
use base64::Engine;
use sea_orm::{
    ActiveModelTrait, ActiveValue::Set, ColumnTrait, ConnectionTrait, DatabaseConnection,
    EntityTrait, PaginatorTrait, QueryFilter, QueryOrder, Statement,
};

/// The sampler name that marks a project as an online run's.
pub const SAMPLER: &str = "schedule";
/// Most segments one push may carry.
pub const MAX_PUSH: usize = 1000;

/// An online project's retraining settings.
pub fn settings(p: &project::Model) -> Option<OnlineSettings> {
    if p.sampler != SAMPLER {
        return None;
    }
    p.active
        .as_deref()
        .and_then(|a| serde_json::from_str(a).ok())
}

/// Checks a request and creates the run's dataset and project, all or nothing.
/// Creates the run's empty dataset and project; `gold_key` as in
/// [`crate::config::Settings::gold_key`].
pub async fn create(
    db: &DatabaseConnection,
    req: CreateOnlineRun,
    gold_key: Option<&str>,
) -> StoreResult<project::Model> {
    let bad = |m: String| StoreError::Invalid(m);
    if !(1..=4096).contains(&req.obs_dim) || !(0..=1024).contains(&req.act_dim) {
        return Err(bad("obs_dim must be 1 to 4096 and act_dim 0 to 1024".into()));
    }
    if !(1..=10_000).contains(&req.segment_length) {
        return Err(bad("segment_length must be 1 to 10000 steps".into()));
    }
    if req.online.retrain_every < 2 {
        return Err(bad("online.retrain_every must be at least 2 labels".into()));
    }
    let mut online = req.online.clone();
    if online.training.is_null() {
        online.training = OnlineSettings::default().training;
    }
    TrainConfig::with_overrides(ModelKind::Mlp, &online.training)
        .map_err(|e| bad(format!("online.training: {e}")))?;
    let name = datasets::DatasetName::parse(&format!("online-{}", req.name.trim()))
        .map_err(|e| bad(format!("name: {e}")))?;
    let obs_dim = req.obs_dim as usize;
    if let Some([h, w, c]) = req.frame_shape
        && (!(1..=512).contains(&h) || !(1..=512).contains(&w) || !matches!(c, 1 | 3))
    {
        return Err(bad(format!(
            "frame_shape [{h}, {w}, {c}]: height and width must be 1 to 512, channels 1 or 3"
        )));
    }
    let render = match (&req.render, req.frame_shape) {
        (Some(RenderHint::Frames), None) => {
            return Err(bad(
                "render `frames` needs a frame_shape (the run's steps carry no frames)".into(),
            ));
        }
        (Some(r), _) => r.clone(),
        (None, Some(_)) => RenderHint::Frames,
        (None, None) => RenderHint::TimeSeries {
            dims: (0..obs_dim.min(8)).collect(),
        },
    };
    // Checks the project's settings before anything is stored.
    let valid = projects::ValidProject::parse(CreateProject {
        name: req.name.clone(),
        dataset_id: 0,
        feedback_type: FeedbackType::Comparative,
        feedback_config: Default::default(),
        sampler: "random".into(),
        segment_length: req.segment_length,
        num_queries: 1,
        fps: req.fps,
        overlap: req.overlap,
        seed: Some(0),
        instructions: req.instructions.clone(),
        quality: Default::default(),
        due: None,
        active: None,
    })
    .map_err(bad)?;
    let empty = RawDataset::vectors(
        Vec::new(),
        obs_dim,
        Vec::new(),
        req.act_dim as usize,
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    let txn = super::begin_write(db).await?;
    let d = datasets::insert_in(
        &txn,
        datasets::NewDataset {
            name: &name,
            domain: "online",
            env: "online",
            source: "pushed by an online run",
            render,
        },
        &empty,
    )
    .await?;
    let d = match req.frame_shape {
        // Vector observations with frames beside them: `obs_shape` stays `[obs_dim]`.
        Some(shape) => {
            let mut dm: dataset::ActiveModel = d.into();
            dm.frame_shape = Set(Some(serde_json::json!(shape).to_string()));
            let layout = Layout {
                obs_dim,
                act_dim: req.act_dim as usize,
                qpos_dim: 0,
                qvel_dim: 0,
                frame_len: shape.iter().map(|&x| x as usize).product(),
            };
            dm.block_steps = Set(layout.block_steps() as i32);
            dm.update(&txn).await?
        }
        None => d,
    };
    let p = project::ActiveModel {
        name: Set(valid.name.clone()),
        dataset_id: Set(d.id),
        feedback_type: Set(FeedbackType::Comparative.as_str().to_owned()),
        sampler: Set(SAMPLER.to_owned()),
        segment_length: Set(valid.segment_length),
        num_queries: Set(0),
        fps: Set(valid.fps),
        overlap: Set(valid.overlap),
        seed: Set(0),
        instructions: Set(valid.instructions),
        archived: Set(false),
        created_at: Set(now_ms()),
        gold_secret: Set(Some(crate::crowd::gold::project_secret(
            gold_key,
            &valid.name,
        ))),
        due_at: Set(None),
        feedback_config: Set("{}".into()),
        quality: Set(serde_json::to_string(&valid.quality)
            .map_err(|e| StoreError::Invalid(e.to_string()))?),
        active: Set(Some(
            serde_json::to_string(&online).map_err(|e| StoreError::Invalid(e.to_string()))?,
        )),
        ..Default::default()
    }
    .insert(&txn)
    .await
    .map_err(|e| {
        if super::is_unique_violation(&e) {
            StoreError::Conflict(format!("a project named `{}` already exists", valid.name))
        } else {
            e.into()
        }
    })?;
    txn.commit().await?;
    Ok(p)
}

/// Checks pushed segments against the run's shapes; the first fault names the segment.
fn validate(segs: &[PushedSegment], layout: &Layout, h: usize) -> StoreResult<()> {
    let bad = |m: String| Err(StoreError::Invalid(m));
    if segs.is_empty() || segs.len() > MAX_PUSH {
        return bad(format!("push 1 to {MAX_PUSH} segments"));
    }
    for (i, s) in segs.iter().enumerate() {
        if s.observations.len() != h || s.actions.len() != h {
            return bad(format!(
                "segments[{i}]: {} observations and {} actions; the run's segments have {h} steps",
                s.observations.len(),
                s.actions.len()
            ));
        }
        for (what, rows, dim) in [
            ("observations", &s.observations, layout.obs_dim),
            ("actions", &s.actions, layout.act_dim),
        ] {
            for (t, r) in rows.iter().enumerate() {
                if r.len() != dim {
                    return bad(format!(
                        "segments[{i}].{what}[{t}] has {} values, the run expects {dim}",
                        r.len()
                    ));
                }
                if r.iter().any(|v| !v.is_finite()) {
                    return bad(format!(
                        "segments[{i}].{what}[{t}] is not all finite numbers"
                    ));
                }
            }
        }
        match (&s.frames, layout.frame_len) {
            (None, 0) => {}
            (Some(_), 0) => {
                return bad(format!(
                    "segments[{i}].frames: the run has no frame_shape, so its steps carry no frames"
                ));
            }
            (None, _) => return bad(format!("segments[{i}].frames is missing")),
            (Some(b64), len) => {
                // base64 length first, so an oversized string is refused before decoding.
                let want = h * len;
                if b64.len() != want.div_ceil(3) * 4 {
                    return bad(format!(
                        "segments[{i}].frames is {} base64 characters; {h} frames of {len} bytes \
                         take {}",
                        b64.len(),
                        want.div_ceil(3) * 4
                    ));
                }
            }
        }
        if let Some(r) = &s.rewards {
            if r.len() != h {
                return bad(format!(
                    "segments[{i}].rewards has {} values, not {h}",
                    r.len()
                ));
            }
            if r.iter().any(|v| !v.is_finite()) {
                return bad(format!("segments[{i}].rewards is not all finite numbers"));
            }
        }
    }
    Ok(())
}

/// Appends segments to the run's dataset and pairs them into queries (with a segment left
/// unpaired by the previous push first); all or nothing.
pub async fn push(
    db: &DatabaseConnection,
    p: &project::Model,
    segs: &[PushedSegment],
) -> StoreResult<PushedInfo> {
    let txn = super::begin_write(db).await?;
    super::lock_project(&txn, p.id, super::ProjectLock::Exclusive).await?;
    // The project as it is now: `num_queries` numbers the new queries.
    let p = &projects::by_id(&txn, p.id).await?;
    let d = datasets::by_id(&txn, p.dataset_id).await?;
    let layout = datasets::layout(&d);
    let h = p.segment_length as usize;
    validate(segs, &layout, h)?;
    let bs = d.block_steps.max(1) as usize;
    let old = d.num_steps as usize;
    // The last block is rewritten with the new steps after its own.
    let first_block = old / bs;
    let mut tail = blocks::Steps::default();
    if !old.is_multiple_of(bs) {
        let block = dataset_block::Entity::find()
            .filter(dataset_block::Column::DatasetId.eq(d.id))
            .filter(dataset_block::Column::BlockIndex.eq(first_block as i32))
            .one(&txn)
            .await?
            .ok_or_else(|| {
                StoreError::Db(sea_orm::DbErr::Custom(format!(
                    "dataset {} is missing step block {first_block}",
                    d.id
                )))
            })?;
        let n = old - first_block * bs;
        layout
            .decode_into(&block.data, n, 0..n, &mut tail)
            .map_err(|e| StoreError::Db(sea_orm::DbErr::Custom(e)))?;
        dataset_block::Entity::delete_by_id(block.id)
            .exec(&txn)
            .await?;
    }
    let mut steps = tail;
    for (i, s) in segs.iter().enumerate() {
        if let Some(b64) = &s.frames {
            let frames = base64::engine::general_purpose::STANDARD
                .decode(b64)
                .map_err(|e| StoreError::Invalid(format!("segments[{i}].frames: {e}")))?;
            if frames.len() != h * layout.frame_len {
                return Err(StoreError::Invalid(format!(
                    "segments[{i}].frames holds {} bytes, not {h} frames of {} bytes",
                    frames.len(),
                    layout.frame_len
                )));
            }
            steps.frames.extend_from_slice(&frames);
        }
        for t in 0..h {
            steps.observations.extend_from_slice(&s.observations[t]);
            steps.actions.extend_from_slice(&s.actions[t]);
            steps.rewards.push(s.rewards.as_ref().map_or(0.0, |r| r[t]));
            steps.terminals.push(false);
            // Each segment ends an episode, so no query spans two of them.
            steps.timeouts.push(t + 1 == h);
        }
    }
    let num_steps = steps.rewards.len();
    let mut start = 0;
    let mut index = first_block;
    while start < num_steps {
        let end = (start + bs).min(num_steps);
        dataset_block::ActiveModel {
            dataset_id: Set(d.id),
            block_index: Set(index as i32),
            data: Set(layout.encode_steps(&steps, start..end)),
            ..Default::default()
        }
        .insert(&txn)
        .await?;
        start = end;
        index += 1;
    }
    // Pair in push order, after whatever segment the last push left unpaired (read before
    // this push's segments exist).
    let mut waiting = unpaired(&txn, p, &d).await?;
    let mut new_starts = Vec::with_capacity(segs.len());
    let rows = segs.iter().enumerate().map(|(i, s)| {
        let seg_start = (old + i * h) as i64;
        new_starts.push(seg_start);
        episode::ActiveModel {
            dataset_id: Set(d.id),
            ordinal: Set(d.num_episodes + i as i32),
            start: Set(seg_start),
            length: Set(h as i32),
            terminal: Set(false),
            timeout: Set(false),
            total_reward: Set(s
                .rewards
                .as_ref()
                .map_or(0.0, |r| r.iter().map(|&x| f64::from(x)).sum())),
            ..Default::default()
        }
    });
    episode::Entity::insert_many(rows).exec(&txn).await?;
    let num_segments = d.num_episodes + segs.len() as i32;
    let mut dm: dataset::ActiveModel = d.clone().into();
    dm.num_steps = Set((old + segs.len() * h) as i64);
    dm.num_episodes = Set(num_segments);
    dm.update(&txn).await?;

    waiting.extend(new_starts.iter().copied());
    let pairs: Vec<(i64, i64)> = waiting.chunks_exact(2).map(|c| (c[0], c[1])).collect();
    let base = super::queries::count(&txn, p.id).await?;
    let now = now_ms();
    if !pairs.is_empty() {
        let rows = pairs
            .iter()
            .enumerate()
            .map(|(i, &(a, b))| query::ActiveModel {
                project_id: Set(p.id),
                ordinal: Set(base + i as i32),
                start_0: Set(a),
                start_1: Set(b),
                length: Set(p.segment_length),
                created_at: Set(now),
                arity: Set(2),
                ..Default::default()
            });
        query::Entity::insert_many(rows).exec(&txn).await?;
    }
    let mut pm: project::ActiveModel = p.clone().into();
    pm.num_queries = Set(base + pairs.len() as i32);
    pm.update(&txn).await?;
    txn.commit().await?;
    Ok(PushedInfo {
        segments: (d.num_episodes..num_segments).collect(),
        queries_added: pairs.len() as i32,
        num_segments,
    })
}

/// Starts of the run's segments that are in no query yet, oldest first (at most one after
/// any push, as pushes pair everything they can).
async fn unpaired(
    db: &impl ConnectionTrait,
    p: &project::Model,
    d: &dataset::Model,
) -> StoreResult<Vec<i64>> {
    let backend = db.get_database_backend();
    let sql = format!(
        "SELECT e.start AS start FROM episodes e WHERE e.dataset_id = {p1} \
         AND NOT EXISTS (SELECT 1 FROM queries q WHERE q.project_id = {p2} \
             AND (q.start_0 = e.start OR q.start_1 = e.start)) \
         ORDER BY e.start",
        p1 = ph(backend, 1),
        p2 = ph(backend, 2),
    );
    let rows = db
        .query_all_raw(Statement::from_sql_and_values(
            backend,
            sql,
            [d.id.into(), p.id.into()],
        ))
        .await?;
    rows.iter()
        .map(|r| r.try_get::<i64>("", "start").map_err(Into::into))
        .collect()
}

/// The run as its client sees it.
pub async fn info(db: &impl ConnectionTrait, p: &project::Model) -> StoreResult<OnlineRunInfo> {
    let online = settings(p).unwrap_or_default();
    let d = datasets::by_id(db, p.dataset_id).await?;
    let num_labels = label::Entity::find()
        .filter(label::Column::ProjectId.eq(p.id))
        .count(db)
        .await? as i64;
    let runs = retrainings(db, p.id).await?;
    Ok(OnlineRunInfo {
        project_id: p.id,
        dataset_id: d.id,
        segment_length: p.segment_length,
        num_segments: d.num_episodes,
        num_queries: p.num_queries,
        num_labels,
        online,
        latest_model: runs
            .iter()
            .find(|r| r.status == reward_models::SUCCEEDED)
            .map(|r| r.id),
        training: runs
            .iter()
            .any(|r| r.status == reward_models::QUEUED || r.status == reward_models::RUNNING),
    })
}

/// The run's retraining runs, newest first.
async fn retrainings(
    db: &impl ConnectionTrait,
    project_id: i32,
) -> StoreResult<Vec<reward_model::Model>> {
    Ok(reward_model::Entity::find()
        .filter(reward_model::Column::ProjectId.eq(project_id))
        .filter(reward_model::Column::Round.is_not_null())
        .order_by_desc(reward_model::Column::Id)
        .all(db)
        .await?)
}

/// The run, its settings, its label count and the number of its next retraining, when one
/// is due: `retrain_every` labels more than its live retrainings cover (failed or cancelled
/// ones are tried again) and none queued or running.
async fn due_retraining(
    db: &impl ConnectionTrait,
    project_id: i32,
) -> StoreResult<Option<(project::Model, OnlineSettings, i64, i32)>> {
    let p = projects::by_id(db, project_id).await?;
    let Some(online) = settings(&p) else {
        return Ok(None);
    };
    let runs = retrainings(db, p.id).await?;
    if runs
        .iter()
        .any(|r| r.status == reward_models::QUEUED || r.status == reward_models::RUNNING)
    {
        return Ok(None);
    }
    let done = runs
        .iter()
        .filter(|r| r.status == reward_models::SUCCEEDED)
        .count() as i64;
    let labels = label::Entity::find()
        .filter(label::Column::ProjectId.eq(p.id))
        .count(db)
        .await? as i64;
    if labels < (done + 1) * i64::from(online.retrain_every) {
        return Ok(None);
    }
    let round = runs.first().and_then(|r| r.round).unwrap_or(0) + 1;
    Ok(Some((p, online, labels, round)))
}

/// Queues a retraining when one is due ([`due_retraining`]); asked after every label, so it
/// is read without a lock first and only a due run takes the exclusive lock and asks again.
pub async fn maybe_retrain(
    db: &DatabaseConnection,
    project_id: i32,
    user_id: i32,
) -> StoreResult<Option<reward_model::Model>> {
    if due_retraining(db, project_id).await?.is_none() {
        return Ok(None);
    }
    let txn = super::begin_write(db).await?;
    super::lock_project(&txn, project_id, super::ProjectLock::Exclusive).await?;
    let Some((p, online, labels, round)) = due_retraining(&txn, project_id).await? else {
        return Ok(None);
    };
    let cfg = TrainConfig::with_overrides(ModelKind::Mlp, &online.training)
        .map_err(|e| StoreError::Invalid(format!("online.training: {e}")))?;
    let cfg = serde_json::to_value(&cfg).map_err(|e| StoreError::Invalid(e.to_string()))?;
    let run = reward_models::create_for_round(
        &txn,
        p.id,
        p.dataset_id,
        ModelKind::Mlp.as_str(),
        &cfg,
        user_id,
        round,
    )
    .await?;
    txn.commit().await?;
    tracing::info!(
        project = p.id,
        round,
        run = run.id,
        labels,
        "online retraining queued"
    );
    Ok(Some(run))
}

/// The run's labels after label `after`, oldest first, in segment numbers.
pub async fn labels_after(
    db: &impl ConnectionTrait,
    p: &project::Model,
    after: i32,
    limit: u64,
) -> StoreResult<Vec<OnlineLabel>> {
    let rows = super::labels::rows(db, p.id, None).await?;
    let episodes = datasets::episodes(db, p.dataset_id).await?;
    let segment = |start: i64| -> i32 {
        let i = episodes.partition_point(|e| e.start < start);
        episodes
            .get(i)
            .filter(|e| e.start == start)
            .map_or(-1, |e| e.ordinal)
    };
    Ok(rows
        .into_iter()
        .filter(|r| r.label.id > after)
        .take(limit as usize)
        .map(|r| OnlineLabel {
            id: r.label.id,
            query_id: r.query.id,
            segments: [segment(r.query.start_0), segment(r.query.start_1)],
            label: serde_json::from_str(&r.label.value).unwrap_or(serde_json::Value::Null),
            annotator: r.annotator,
            created_at: crate::rfc3339(r.label.created_at),
        })
        .collect())
}
