//! Datasets in the store: import (one transaction: metadata, episodes, step blocks), metadata
//! look-ups, and reading the steps of a segment back.

use super::entities::{dataset, dataset_block, episode, episode_final, label, project};
use super::{StoreError, StoreResult};
use crate::dataset::blocks::{Layout, Steps};
use crate::dataset::qlearning::QIndex;
use crate::dataset::{self as files, RawDataset};
use crate::{now_ms, rfc3339};
use app::wire::{DatasetInfo, RenderHint};
use sea_orm::{
    ActiveModelTrait, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait,
    PaginatorTrait, QueryFilter, QueryOrder, QuerySelect, Set,
};
use std::sync::Arc;

/// A validated dataset name: 1-128 printable characters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DatasetName(String);

impl DatasetName {
    pub fn parse(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if s.is_empty() || s.chars().count() > 128 || s.chars().any(char::is_control) {
            return Err("dataset name must have 1 to 128 printable characters".into());
        }
        Ok(DatasetName(s.to_owned()))
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

pub struct NewDataset<'a> {
    pub name: &'a DatasetName,
    pub domain: &'a str,
    pub env: &'a str,
    pub source: &'a str,
    pub render: RenderHint,
}

/// Stores a dataset read from a file. All or nothing: a failure leaves no trace.
pub async fn insert(
    db: &DatabaseConnection,
    new: NewDataset<'_>,
    raw: &RawDataset,
) -> StoreResult<dataset::Model> {
    let txn = super::begin_write(db).await?;
    let model = insert_in(&txn, new, raw).await?;
    txn.commit().await?;
    Ok(model)
}

/// [`insert`] inside the caller's transaction.
pub async fn insert_in(
    txn: &impl ConnectionTrait,
    new: NewDataset<'_>,
    raw: &RawDataset,
) -> StoreResult<dataset::Model> {
    let layout = Layout::of(raw);
    let block_steps = layout.block_steps();
    let episodes = files::split_episodes(raw);
    let frame_shape = files::frame_shape(raw).map(|s| serde_json::json!(s).to_string());
    let model = dataset::ActiveModel {
        name: Set(new.name.as_str().to_owned()),
        domain: Set(new.domain.to_owned()),
        env: Set(new.env.to_owned()),
        source: Set(new.source.to_owned()),
        num_steps: Set(raw.num_steps as i64),
        num_episodes: Set(episodes.len() as i32),
        obs_shape: Set(serde_json::json!(files::obs_shape(raw)).to_string()),
        act_dim: Set(layout.act_dim as i32),
        qpos_dim: Set(layout.qpos_dim as i32),
        qvel_dim: Set(layout.qvel_dim as i32),
        frame_shape: Set(frame_shape),
        block_steps: Set(block_steps as i32),
        render: Set(
            serde_json::to_string(&new.render).map_err(|e| StoreError::Invalid(e.to_string()))?
        ),
        created_at: Set(now_ms()),
        obs_keys: Set(serde_json::json!(raw.obs_keys).to_string()),
        frame_stack: Set(raw.frame_stack.as_ref().map_or(0, |s| s.depth as i32)),
        stack_breaks: Set(raw.frame_stack.as_ref().map(encode_breaks)),
        ..Default::default()
    }
    .insert(txn)
    .await
    .map_err(|e| {
        if super::is_unique_violation(&e) {
            StoreError::Conflict(format!(
                "a dataset named `{}` already exists",
                new.name.as_str()
            ))
        } else {
            e.into()
        }
    })?;

    for chunk in episodes.chunks(500).enumerate() {
        let (c, eps) = chunk;
        let rows = eps.iter().enumerate().map(|(i, e)| {
            let (start, len) = (e.start, e.length);
            let ret: f64 = raw.rewards[start..start + len]
                .iter()
                .map(|&r| f64::from(r))
                .sum();
            episode::ActiveModel {
                dataset_id: Set(model.id),
                ordinal: Set((c * 500 + i) as i32),
                start: Set(start as i64),
                length: Set(len as i32),
                terminal: Set(e.terminal),
                timeout: Set(e.timeout),
                total_reward: Set(ret),
                ..Default::default()
            }
        });
        episode::Entity::insert_many(rows).exec(txn).await?;
    }
    let finals = files::final_rows(raw).filter(|rows| rows.len() == episodes.len());
    if let Some(finals) = finals {
        for chunk in finals.chunks(500).enumerate() {
            let (c, rows) = chunk;
            let rows = rows
                .iter()
                .enumerate()
                .map(|(i, obs)| episode_final::ActiveModel {
                    dataset_id: Set(model.id),
                    ordinal: Set((c * 500 + i) as i32),
                    obs: Set(obs.clone()),
                    ..Default::default()
                });
            episode_final::Entity::insert_many(rows).exec(txn).await?;
        }
    }

    let mut start = 0;
    let mut index = 0;
    while start < raw.num_steps {
        let end = (start + block_steps).min(raw.num_steps);
        dataset_block::ActiveModel {
            dataset_id: Set(model.id),
            block_index: Set(index),
            data: Set(layout.encode(raw, start..end)),
            ..Default::default()
        }
        .insert(txn)
        .await?;
        start = end;
        index += 1;
    }
    Ok(model)
}

/// Each episode's final observation (see [`episode_final`]), in episode order; `None` for an
/// episode the source had none for.
pub async fn final_observations(
    db: &impl ConnectionTrait,
    d: &dataset::Model,
) -> StoreResult<Vec<Option<Vec<u8>>>> {
    let mut out = vec![None; usize::try_from(d.num_episodes).unwrap_or(0)];
    let rows = episode_final::Entity::find()
        .filter(episode_final::Column::DatasetId.eq(d.id))
        .all(db)
        .await?;
    for r in rows {
        if let Some(slot) = usize::try_from(r.ordinal).ok().and_then(|i| out.get_mut(i)) {
            *slot = Some(r.obs);
        }
    }
    Ok(out)
}

/// The observation's named parts ([`RawDataset::obs_keys`]); rows stored before the parts
/// had shapes hold `[name, width]` pairs, read as one-dimensional parts.
pub fn obs_parts(d: &dataset::Model) -> Vec<files::ObsPart> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum Stored {
        Part(files::ObsPart),
        Pair(String, usize),
    }
    let stored: Vec<Stored> = serde_json::from_str(&d.obs_keys).unwrap_or_default();
    stored
        .into_iter()
        .map(|p| match p {
            Stored::Part(p) => p,
            Stored::Pair(name, width) => files::ObsPart {
                name,
                shape: vec![width],
            },
        })
        .collect()
}

/// `(width, height)` of the dataset's frames, when it has image frames.
pub fn frame_size(d: &dataset::Model) -> Option<(u32, u32)> {
    let shape: Vec<u32> = serde_json::from_str(d.frame_shape.as_deref()?).ok()?;
    match shape.as_slice() {
        [h, w, ..] => Some((*w, *h)),
        _ => None,
    }
}

pub async fn by_id(db: &impl ConnectionTrait, id: i32) -> StoreResult<dataset::Model> {
    dataset::Entity::find_by_id(id)
        .one(db)
        .await?
        .ok_or_else(|| StoreError::NotFound(format!("no dataset {id}")))
}

pub async fn by_name(db: &impl ConnectionTrait, name: &str) -> StoreResult<Option<dataset::Model>> {
    Ok(dataset::Entity::find()
        .filter(dataset::Column::Name.eq(name))
        .one(db)
        .await?)
}

pub async fn list(db: &impl ConnectionTrait) -> StoreResult<Vec<dataset::Model>> {
    Ok(dataset::Entity::find()
        .order_by_asc(dataset::Column::Id)
        .all(db)
        .await?)
}

/// Deletes a dataset with its projects, queries, labels and reward models (the foreign keys
/// cascade). Labels are people's work: unless `force`, a dataset with any is a conflict that
/// says what would go. Counted and deleted in one write transaction: on SQLite its write lock
/// keeps labels out in between; on PostgreSQL one committed in that one-statement window goes
/// too.
pub async fn delete(db: &DatabaseConnection, id: i32, force: bool) -> StoreResult<()> {
    let txn = super::begin_write(db).await?;
    if dataset::Entity::find_by_id(id).one(&txn).await?.is_none() {
        return Err(StoreError::NotFound(format!("no dataset {id}")));
    }
    if !force {
        let projects: Vec<i32> = project::Entity::find()
            .select_only()
            .column(project::Column::Id)
            .filter(project::Column::DatasetId.eq(id))
            .into_tuple()
            .all(&txn)
            .await?;
        let labels = if projects.is_empty() {
            0
        } else {
            label::Entity::find()
                .filter(label::Column::ProjectId.is_in(projects.iter().copied()))
                .count(&txn)
                .await?
        };
        if labels > 0 {
            let plural =
                |n: u64, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
            return Err(StoreError::Conflict(format!(
                "deleting dataset {id} would delete its {} and their {} with it; \
                 send the DELETE again with `?force=true` to do that",
                plural(projects.len() as u64, "project", "projects"),
                plural(labels, "label", "labels"),
            )));
        }
    }
    dataset::Entity::delete_by_id(id).exec(&txn).await?;
    txn.commit().await?;
    Ok(())
}

pub async fn episodes(
    db: &impl ConnectionTrait,
    dataset_id: i32,
) -> StoreResult<Vec<episode::Model>> {
    Ok(episode::Entity::find()
        .filter(episode::Column::DatasetId.eq(dataset_id))
        .order_by_asc(episode::Column::Ordinal)
        .all(db)
        .await?)
}

/// The `qlearning_dataset` index space of a dataset with these episodes (in order) and
/// `num_steps` steps: every timeout step and the last step are dropped.
pub fn qindex_of(num_steps: i64, episodes: &[episode::Model]) -> QIndex {
    QIndex::new(
        num_steps,
        episodes
            .iter()
            .filter(|e| e.timeout)
            .map(|e| e.start + i64::from(e.length) - 1),
    )
}

/// [`qindex_of`] the dataset, from its episodes.
pub async fn qindex(db: &impl ConnectionTrait, d: &dataset::Model) -> StoreResult<QIndex> {
    Ok(qindex_of(d.num_steps, &episodes(db, d.id).await?))
}

pub fn render_hint(d: &dataset::Model) -> RenderHint {
    serde_json::from_str(&d.render).unwrap_or(RenderHint::TimeSeries { dims: vec![0] })
}

/// Whether the observations are the images themselves (an image dataset, for the CNN), as
/// opposed to vector observations with frames to show beside them (an online run's renders).
/// `datasets.stack_breaks`: per break, its step (`u64` LE) and its older frames.
fn encode_breaks(s: &crate::dataset::source::FrameStack) -> Vec<u8> {
    let mut out = Vec::new();
    for (t, frames) in &s.breaks {
        out.extend_from_slice(&(*t as u64).to_le_bytes());
        out.extend_from_slice(frames);
    }
    out
}

/// The frame stacks of a dataset whose observations were stacks of frames.
pub fn frame_stack(d: &dataset::Model) -> Option<crate::dataset::source::FrameStack> {
    let depth = usize::try_from(d.frame_stack).ok().filter(|&k| k > 1)?;
    let [h, w, _]: [usize; 3] = d
        .frame_shape
        .as_deref()
        .and_then(|s| serde_json::from_str(s).ok())?;
    let older = (depth - 1) * h * w;
    let blob = d.stack_breaks.as_deref().unwrap_or_default();
    let breaks = blob
        .chunks(8 + older)
        .filter(|c| c.len() == 8 + older)
        .map(|c| {
            let mut t = [0u8; 8];
            t.copy_from_slice(&c[..8]);
            (u64::from_le_bytes(t) as usize, c[8..].to_vec())
        })
        .collect();
    Some(crate::dataset::source::FrameStack { depth, breaks })
}

/// The frame shape `[H, W, C]` of a dataset whose observations are images (not frames shown
/// beside vector observations).
pub fn image_shape(d: &dataset::Model) -> Option<[usize; 3]> {
    if !image_observations(d) {
        return None;
    }
    d.frame_shape
        .as_deref()
        .and_then(|f| serde_json::from_str(f).ok())
}

pub fn image_observations(d: &dataset::Model) -> bool {
    d.frame_shape.is_some()
        && serde_json::from_str::<Vec<usize>>(&d.obs_shape).is_ok_and(|s| s.len() == 3)
}

pub fn layout(d: &dataset::Model) -> Layout {
    let frame_shape: Option<Vec<usize>> = d
        .frame_shape
        .as_deref()
        .and_then(|s| serde_json::from_str(s).ok());
    let frame_len = frame_shape.map(|s| s.iter().product()).unwrap_or(0);
    let obs_shape: Vec<usize> = serde_json::from_str(&d.obs_shape).unwrap_or_default();
    Layout {
        // Image observations are stored once, as the frames.
        obs_dim: if image_observations(d) {
            0
        } else {
            obs_shape.iter().product()
        },
        act_dim: d.act_dim as usize,
        qpos_dim: d.qpos_dim as usize,
        qvel_dim: d.qvel_dim as usize,
        frame_len,
    }
}

pub fn info(d: &dataset::Model) -> DatasetInfo {
    DatasetInfo {
        id: d.id,
        name: d.name.clone(),
        domain: d.domain.clone(),
        env: d.env.clone(),
        source: d.source.clone(),
        num_steps: d.num_steps,
        num_episodes: d.num_episodes,
        obs_shape: serde_json::from_str(&d.obs_shape).unwrap_or_default(),
        act_dim: d.act_dim as usize,
        qpos_dim: d.qpos_dim as usize,
        qvel_dim: d.qvel_dim as usize,
        frame_shape: d
            .frame_shape
            .as_deref()
            .and_then(|s| serde_json::from_str(s).ok()),
        render: render_hint(d),
        obs_keys: obs_parts(d),
        frame_stack: usize::try_from(d.frame_stack).unwrap_or(0),
        created_at: rfc3339(d.created_at),
    }
}

/// Step blocks by their row id, as the annotators' segment reads use them: a block row is
/// never changed in place (an online push replaces the last block with a new row), and row
/// ids are never reused, so a cached block is never stale, whichever replica wrote it. On
/// PostgreSQL each segment would otherwise move a megabyte block over the socket twice.
#[derive(Clone)]
pub struct BlockCache(Arc<quick_cache::sync::Cache<i32, Arc<Vec<u8>>, BlockWeight>>);

#[derive(Clone)]
struct BlockWeight;

impl quick_cache::Weighter<i32, Arc<Vec<u8>>> for BlockWeight {
    fn weight(&self, _id: &i32, data: &Arc<Vec<u8>>) -> u64 {
        data.len().max(1) as u64
    }
}

impl BlockCache {
    /// A cache of at most `bytes` of block data.
    pub fn new(bytes: u64) -> Self {
        // About a megabyte a block (`blocks::BLOCK_BYTES`).
        let items = (bytes / (1 << 20)).max(4) as usize;
        BlockCache(Arc::new(quick_cache::sync::Cache::with_weighter(
            items,
            bytes.max(1),
            BlockWeight,
        )))
    }
}

/// The block indices a range of steps lies in, after checking that it lies in the dataset.
fn block_span(d: &dataset::Model, start: i64, length: i64) -> StoreResult<(i32, i32)> {
    if start < 0 || length <= 0 || start.saturating_add(length) > d.num_steps {
        return Err(StoreError::Invalid(format!(
            "steps {start}..{} are outside the dataset's {} steps",
            start.saturating_add(length),
            d.num_steps
        )));
    }
    let bs = i64::from(d.block_steps.max(1));
    Ok(((start / bs) as i32, ((start + length - 1) / bs) as i32))
}

/// Decodes steps `start..start + length` from `blocks` (index, data), all of the span in order.
fn decode_span<'a>(
    d: &dataset::Model,
    (first, last): (i32, i32),
    blocks: impl ExactSizeIterator<Item = (i32, &'a [u8])>,
    start: i64,
    length: i64,
) -> StoreResult<Steps> {
    if blocks.len() as i64 != i64::from(last - first) + 1 {
        return Err(StoreError::Db(sea_orm::DbErr::Custom(format!(
            "dataset {} is missing step blocks {first}..={last}",
            d.id
        ))));
    }
    let layout = layout(d);
    let bs = i64::from(d.block_steps.max(1));
    let mut steps = Steps::default();
    for (index, data) in blocks {
        let block_start = i64::from(index) * bs;
        let n = (d.num_steps - block_start).min(bs);
        let lo = (start - block_start).max(0);
        let hi = (start + length - block_start).min(n);
        layout
            .decode_into(data, n as usize, lo as usize..hi as usize, &mut steps)
            .map_err(|e| StoreError::Db(sea_orm::DbErr::Custom(e)))?;
    }
    Ok(steps)
}

/// Steps `start..start + length` of dataset `d`.
pub async fn read_steps(
    db: &impl ConnectionTrait,
    d: &dataset::Model,
    start: i64,
    length: i64,
) -> StoreResult<Steps> {
    let span = block_span(d, start, length)?;
    let blocks = dataset_block::Entity::find()
        .filter(dataset_block::Column::DatasetId.eq(d.id))
        .filter(dataset_block::Column::BlockIndex.between(span.0, span.1))
        .order_by_asc(dataset_block::Column::BlockIndex)
        .all(db)
        .await?;
    decode_span(
        d,
        span,
        blocks.iter().map(|b| (b.block_index, b.data.as_slice())),
        start,
        length,
    )
}

/// [`read_steps`] of segments of `length` steps at each of `starts` through `cache`: the block
/// ids of all of them come from one statement (a query's two segments are one round trip),
/// and from the store only the data of the blocks the cache lacks.
pub async fn read_segments_cached(
    db: &impl ConnectionTrait,
    cache: &BlockCache,
    d: &dataset::Model,
    starts: &[i64],
    length: i64,
) -> StoreResult<Vec<Steps>> {
    let spans = starts
        .iter()
        .map(|&s| block_span(d, s, length))
        .collect::<StoreResult<Vec<_>>>()?;
    if spans.is_empty() {
        return Ok(Vec::new());
    }
    let backend = db.get_database_backend();
    let ranges: Vec<String> = (0..spans.len())
        .map(|i| {
            format!(
                "block_index BETWEEN {} AND {}",
                super::ph(backend, 2 + 2 * i),
                super::ph(backend, 3 + 2 * i)
            )
        })
        .collect();
    // Read by name: the lite rows of a tuple select do not keep the column order.
    let sql = format!(
        "SELECT id AS id, block_index AS block_index FROM dataset_blocks \
         WHERE dataset_id = {} AND ({}) ORDER BY block_index",
        super::ph(backend, 1),
        ranges.join(" OR ")
    );
    let mut values: Vec<sea_orm::Value> = vec![d.id.into()];
    for &(lo, hi) in &spans {
        values.extend([lo.into(), hi.into()]);
    }
    let rows = db
        .query_all_raw(sea_orm::Statement::from_sql_and_values(
            backend, sql, values,
        ))
        .await?;
    let mut blocks = std::collections::BTreeMap::new();
    for row in rows {
        let (id, index) = (
            row.try_get::<i32>("", "id")?,
            row.try_get::<i32>("", "block_index")?,
        );
        let data = match cache.0.get(&id) {
            Some(data) => data,
            None => {
                let row = dataset_block::Entity::find_by_id(id)
                    .one(db)
                    .await?
                    .ok_or_else(|| {
                        StoreError::Db(sea_orm::DbErr::Custom(format!(
                            "step block {id} of dataset {} went away",
                            d.id
                        )))
                    })?;
                let data = Arc::new(row.data);
                cache.0.insert(id, data.clone());
                data
            }
        };
        blocks.insert(index, data);
    }
    spans
        .iter()
        .zip(starts)
        .map(|(&span, &start)| {
            let (first, last) = span;
            let these: Vec<(i32, &[u8])> = blocks
                .range(first..=last)
                .map(|(i, b)| (*i, b.as_slice()))
                .collect();
            decode_span(d, span, these.into_iter(), start, length)
        })
        .collect()
}
