//! The wire form of a segment's step data.

use super::blocks::Steps;
use crate::store::entities::dataset;
use app::wire::{SegmentData, encode_f32};
use base64::Engine;

pub fn segment_data(
    d: &dataset::Model,
    start: i64,
    length: i32,
    steps: &Steps,
    with_rewards: bool,
    proposals: Vec<app::wire::FrameProposals>,
) -> SegmentData {
    let layout = crate::store::datasets::layout(d);
    let frame_shape: Option<Vec<usize>> = d
        .frame_shape
        .as_deref()
        .and_then(|s| serde_json::from_str(s).ok());
    SegmentData {
        start,
        length,
        encoding: "f32le-base64".into(),
        obs_dim: layout.obs_dim,
        act_dim: layout.act_dim,
        observations: encode_f32(&steps.observations),
        actions: encode_f32(&steps.actions),
        rewards: with_rewards.then(|| encode_f32(&steps.rewards)),
        qpos_dim: layout.qpos_dim,
        qpos: (layout.qpos_dim > 0).then(|| encode_f32(&steps.qpos)),
        frames: frame_shape
            .is_some()
            .then(|| base64::engine::general_purpose::STANDARD.encode(&steps.frames)),
        frame_shape,
        proposals,
    }
}
