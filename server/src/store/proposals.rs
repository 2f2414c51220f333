//! Proposal boxes of visual datasets (per frame, e.g. from an object detector): validated
//! against the dataset's frames, stored per global step, served with segment data.

use std::collections::BTreeMap;

use app::wire::{FrameProposals, ProposalBox};
use sea_orm::{
    ActiveValue::Set, ColumnTrait, ConnectionTrait, DatabaseConnection, EntityTrait, QueryFilter,
    QueryOrder,
};

use super::entities::{dataset, dataset_proposal};
use super::{StoreError, StoreResult, datasets};

/// Most proposal boxes on one frame; more is not reviewable by a person.
pub const MAX_PER_FRAME: usize = 64;
/// Most frames in one request.
pub const MAX_FRAMES: usize = 100_000;

/// Why `proposals` cannot be stored for `d`, naming the first bad frame and box.
pub fn validate(d: &dataset::Model, proposals: &[FrameProposals]) -> Result<(), String> {
    let (w, h) =
        datasets::frame_size(d).ok_or("proposal boxes need a dataset with image frames")?;
    if proposals.len() > MAX_FRAMES {
        return Err(format!("at most {MAX_FRAMES} frames per request"));
    }
    let (w, h) = (w as f32, h as f32);
    for (i, f) in proposals.iter().enumerate() {
        if !(0..d.num_steps).contains(&f.step) {
            return Err(format!(
                "proposals[{i}].step: {} is outside the dataset (0..{})",
                f.step, d.num_steps
            ));
        }
        if f.boxes.len() > MAX_PER_FRAME {
            return Err(format!(
                "proposals[{i}]: at most {MAX_PER_FRAME} boxes per frame"
            ));
        }
        for (j, b) in f.boxes.iter().enumerate() {
            let [x0, y0, x1, y1] = b.bbox;
            let at = format!("proposals[{i}].boxes[{j}]");
            if !b.bbox.iter().all(|v| v.is_finite()) {
                return Err(format!("{at}.box: coordinates must be numbers"));
            }
            if !(x0 < x1 && y0 < y1) {
                return Err(format!("{at}.box: needs xmin < xmax and ymin < ymax"));
            }
            if x0 < 0.0 || y0 < 0.0 || x1 > w || y1 > h {
                return Err(format!("{at}.box: must lie inside the {w}×{h} frame"));
            }
            if let Some(c) = &b.class
                && (c.trim().is_empty() || c.len() > 64)
            {
                return Err(format!("{at}.class: 1 to 64 characters"));
            }
            if b.score.is_some_and(|s| !(0.0..=1.0).contains(&s)) {
                return Err(format!("{at}.score: must be between 0 and 1"));
            }
        }
    }
    Ok(())
}

/// Replaces the proposals of the frames named (a frame with no boxes clears its proposals), in
/// one transaction. Returns the number of frames that now hold proposals from this request.
pub async fn put(
    db: &DatabaseConnection,
    d: &dataset::Model,
    proposals: Vec<FrameProposals>,
) -> StoreResult<usize> {
    validate(d, &proposals).map_err(StoreError::Invalid)?;
    // The last entry for a step wins, as a later line of a file would.
    let by_step: BTreeMap<i64, Vec<ProposalBox>> =
        proposals.into_iter().map(|f| (f.step, f.boxes)).collect();
    let txn = super::begin_write(db).await?;
    let steps: Vec<i64> = by_step.keys().copied().collect();
    for chunk in steps.chunks(500) {
        dataset_proposal::Entity::delete_many()
            .filter(dataset_proposal::Column::DatasetId.eq(d.id))
            .filter(dataset_proposal::Column::Step.is_in(chunk.iter().copied()))
            .exec(&txn)
            .await?;
    }
    let rows: Vec<dataset_proposal::ActiveModel> = by_step
        .into_iter()
        .filter(|(_, boxes)| !boxes.is_empty())
        .map(|(step, boxes)| {
            let boxes =
                serde_json::to_string(&boxes).map_err(|e| StoreError::Invalid(e.to_string()))?;
            Ok(dataset_proposal::ActiveModel {
                dataset_id: Set(d.id),
                step: Set(step),
                boxes: Set(boxes),
                ..Default::default()
            })
        })
        .collect::<StoreResult<_>>()?;
    let stored = rows.len();
    for chunk in rows.chunks(500) {
        dataset_proposal::Entity::insert_many(chunk.to_vec())
            .exec(&txn)
            .await?;
    }
    txn.commit().await?;
    Ok(stored)
}

/// The proposals a segment shows: none for datasets without frames (no query spent).
pub async fn for_segment(
    db: &impl ConnectionTrait,
    d: &dataset::Model,
    start: i64,
    length: i64,
) -> StoreResult<Vec<FrameProposals>> {
    if d.frame_shape.is_none() {
        return Ok(Vec::new());
    }
    in_range(db, d.id, start, length).await
}

/// The proposals of steps `start .. start + length`, in step order.
pub async fn in_range(
    db: &impl ConnectionTrait,
    dataset_id: i32,
    start: i64,
    length: i64,
) -> StoreResult<Vec<FrameProposals>> {
    let rows = dataset_proposal::Entity::find()
        .filter(dataset_proposal::Column::DatasetId.eq(dataset_id))
        .filter(dataset_proposal::Column::Step.gte(start))
        .filter(dataset_proposal::Column::Step.lt(start + length))
        .order_by_asc(dataset_proposal::Column::Step)
        .all(db)
        .await?;
    rows.into_iter()
        .map(|r| {
            let boxes = serde_json::from_str(&r.boxes).map_err(|e| {
                StoreError::Invalid(format!("stored proposals of step {}: {e}", r.step))
            })?;
            Ok(FrameProposals {
                step: r.step,
                boxes,
            })
        })
        .collect()
}
