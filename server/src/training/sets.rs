//! Building [`crate::reward::data`] training sets from datasets and labels, and the report of a
//! trained model (held-out accuracy, correlation with the ground-truth reward, scatter sample).

use crate::dataset::blocks;
use crate::dataset::relabel::{
    Arrays, MinariLayout, MinariWritten, RelabelError, write_minari, write_new,
};
use crate::dataset::source::cap::DEFAULT_MAX_ARRAY_BYTES;
use crate::dataset::source::{
    FrameStack, ObsRows, ReadOptions, StreamObs, Streamed, hwc_to_chw, read_dataset_with, restack,
    restack_range, stream_steps,
};
use crate::dataset::{Observations, RawDataset};
use crate::feedback::{self, VisualBox};
use crate::reward::data::ObsSpec;
use crate::reward::data::{
    AttributePair, AttributeSet, BoxPx, KeypointSegment, KeypointSet, Pair, PairSet, Rating,
    RatingSet, Steps, VisualFrame, VisualSet,
};
use crate::reward::model::RewardEnsemble;
use crate::reward::predict::{ObsChunk, Relabeler, pearson, predict_rewards};
use crate::reward::train::{TrainReport, TrainingSet};
use crate::store::datasets;
use crate::store::entities::dataset;
use app::wire::RewardReport;
use app::wire::{FeedbackConfig, FeedbackType};
use std::path::Path;

/// Points in the report's scatter plot.
const SCATTER_POINTS: usize = 1500;
/// Transitions per forward pass when predicting.
pub const PREDICT_BATCH: usize = 8192;

/// The reward model's steps. With `stack`, the observations are each step's newest frame (one
/// channel) and the CNN reads the K frames of each stack as its channels, rebuilt exactly.
fn build(
    obs: Observations,
    stack: Option<&FrameStack>,
    actions: Vec<f32>,
    act_dim: usize,
    terminals: &[bool],
    timeouts: &[bool],
) -> Result<Steps, String> {
    let steps = match (obs, stack) {
        (
            Observations::Image {
                data,
                height,
                width,
                channels: 1,
            },
            Some(stack),
        ) => {
            // Already channels first: K planes of H*W per step.
            let chw = restack(&data, height * width, stack);
            Steps::images(chw, stack.depth, height, width, actions, act_dim)
        }
        (Observations::Vector { data, dim }, _) => Steps::vector(data, dim, actions, act_dim),
        (
            Observations::Image {
                data,
                height,
                width,
                channels,
            },
            _,
        ) => {
            let chw = hwc_to_chw(&data, height, width, channels);
            Steps::images(chw, channels, height, width, actions, act_dim)
        }
    }
    .map_err(|e| e.to_string())?;
    steps
        .with_episode_ends(terminals, timeouts)
        .map_err(|e| e.to_string())
}

/// Steps and ground-truth rewards of a dataset read from a file.
pub fn steps_from_raw(raw: RawDataset) -> Result<(Steps, Vec<f32>), String> {
    let steps = build(
        raw.observations,
        raw.frame_stack.as_ref(),
        raw.actions,
        raw.act_dim,
        &raw.terminals,
        &raw.timeouts,
    )?;
    Ok((steps, raw.rewards))
}

/// Per-step rewards (ensemble mean) of the dataset file at `path`, read in pieces
/// ([`stream_steps`]) so memory holds the rewards and one piece; files that do not stream
/// (Minari, V-D4RL) are read whole. Errors name the file.
pub fn predict_file(model: &RewardEnsemble, path: &Path) -> anyhow::Result<Vec<f32>> {
    let opts = ReadOptions::capped(DEFAULT_MAX_ARRAY_BYTES);
    let mut relabeler = Relabeler::new(model, PREDICT_BATCH)?;
    let mut out = Vec::new();
    let spec = &model.spec;
    let streamed = stream_steps(path, &opts, |rows| -> anyhow::Result<()> {
        if rows.start == 0 {
            let obs = match rows.shape.obs {
                StreamObs::Vector { dim } => ObsSpec::Vector { dim },
                StreamObs::Image {
                    channels,
                    height,
                    width,
                } => ObsSpec::Image {
                    channels,
                    height,
                    width,
                },
            };
            if obs != spec.obs {
                anyhow::bail!(
                    "{}: observations are {obs:?}, the model expects {:?}",
                    path.display(),
                    spec.obs
                );
            }
            if rows.shape.act_dim != spec.act_dim {
                anyhow::bail!(
                    "{}: actions have {} values, the model expects {}",
                    path.display(),
                    rows.shape.act_dim,
                    spec.act_dim
                );
            }
            out.reserve_exact(rows.shape.num_steps);
        }
        let obs = match rows.obs {
            ObsRows::Vector(v) => ObsChunk::Vector(v),
            ObsRows::Image(v) => ObsChunk::Image(v),
        };
        relabeler.push(obs, rows.actions, rows.episode_ends, &mut out)?;
        Ok(())
    })?;
    if let Streamed::Whole(_) = streamed {
        let raw = read_dataset_with(path, &opts)?;
        let (steps, _) =
            steps_from_raw(raw).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        return Ok(predict_rewards(model, &steps, PREDICT_BATCH)?);
    }
    Ok(out)
}

/// Stacked image bytes per relabel piece of a store dataset.
const STORE_PIECE_BYTES: usize = 32 << 20;

/// Per-step rewards (ensemble mean) of a dataset read back from the store, without a second
/// copy of it: vector steps go to the model as they are, image steps (frame stacks rebuilt,
/// channels first) a bounded piece at a time, so a stacked Atari dataset never exists K times
/// over in memory.
pub fn predict_store(
    model: &RewardEnsemble,
    d: &dataset::Model,
    s: &blocks::Steps,
) -> anyhow::Result<Vec<f32>> {
    let layout = datasets::layout(d);
    let image = datasets::image_shape(d);
    let stack = datasets::frame_stack(d);
    let spec = ObsSpec::Image {
        channels: stack
            .as_ref()
            .map_or(image.map_or(0, |i| i[2]), |s| s.depth),
        height: image.map_or(0, |i| i[0]),
        width: image.map_or(0, |i| i[1]),
    };
    let want = if image.is_some() {
        spec
    } else {
        ObsSpec::Vector {
            dim: layout.obs_dim,
        }
    };
    if want != model.spec.obs || layout.act_dim != model.spec.act_dim {
        anyhow::bail!(
            "dataset `{}` has observations {want:?} and {} action values, the model expects \
             {:?} and {}",
            d.name,
            layout.act_dim,
            model.spec.obs,
            model.spec.act_dim
        );
    }
    let Some([h, w, c]) = image else {
        return predict_vectors(
            model,
            &s.observations,
            layout.obs_dim,
            &s.actions,
            layout.act_dim,
            &s.terminals,
            &s.timeouts,
        );
    };
    predict_frames(
        model,
        &s.frames,
        [h, w, c],
        stack.as_ref(),
        &s.actions,
        layout.act_dim,
        &s.terminals,
        &s.timeouts,
    )
}

/// Per-step rewards (ensemble mean) of image steps held in memory: frames `[N, H, W, C]`
/// (`shape` = `[H, W, C]`; with a stack, each step's newest frame), channels first and stacks
/// rebuilt a bounded piece at a time. The caller has checked them against the model.
#[allow(clippy::too_many_arguments)]
fn predict_frames(
    model: &RewardEnsemble,
    frames: &[u8],
    [h, w, c]: [usize; 3],
    stack: Option<&FrameStack>,
    actions: &[f32],
    ad: usize,
    terminals: &[bool],
    timeouts: &[bool],
) -> anyhow::Result<Vec<f32>> {
    let ends = episode_ends(terminals, timeouts);
    let n = ends.len();
    let mut relabeler = Relabeler::new(model, PREDICT_BATCH)?;
    let mut out = Vec::with_capacity(n);
    let frame = h * w * c;
    let step_bytes = stack.map_or(frame, |k| k.depth * frame).max(1);
    let rows = (STORE_PIECE_BYTES / step_bytes).max(1);
    for lo in (0..n).step_by(rows) {
        let hi = (lo + rows).min(n);
        let chw = match stack {
            Some(stack) => restack_range(frames, h * w, stack, lo, hi),
            None => hwc_to_chw(&frames[lo * frame..hi * frame], h, w, c),
        };
        relabeler.push(
            ObsChunk::Image(&chw),
            &actions[lo * ad..hi * ad],
            &ends[lo..hi],
            &mut out,
        )?;
    }
    Ok(out)
}

/// Where episodes end: a terminal or a timeout.
pub(crate) fn episode_ends(terminals: &[bool], timeouts: &[bool]) -> Vec<bool> {
    terminals.iter().zip(timeouts).map(|(t, o)| t | o).collect()
}

/// Per-step rewards (ensemble mean) of vector steps held in memory (a store dataset's, a
/// policy run's dataset).
pub fn predict_vectors(
    model: &RewardEnsemble,
    obs: &[f32],
    obs_dim: usize,
    actions: &[f32],
    act_dim: usize,
    terminals: &[bool],
    timeouts: &[bool],
) -> anyhow::Result<Vec<f32>> {
    if model.spec.obs != (ObsSpec::Vector { dim: obs_dim }) || model.spec.act_dim != act_dim {
        anyhow::bail!(
            "the dataset has observations of {obs_dim} and {act_dim} action values, the model \
             expects {:?} and {}",
            model.spec.obs,
            model.spec.act_dim
        );
    }
    let ends = episode_ends(terminals, timeouts);
    let mut relabeler = Relabeler::new(model, PREDICT_BATCH)?;
    let mut out = Vec::with_capacity(ends.len());
    relabeler.push(ObsChunk::Vector(obs), actions, &ends, &mut out)?;
    Ok(out)
}

/// Per-step rewards of a dataset file read into memory.
pub fn predict_raw(model: &RewardEnsemble, raw: &RawDataset) -> anyhow::Result<Vec<f32>> {
    let (data, dim) = match &raw.observations {
        Observations::Vector { data, dim } => (data, *dim),
        Observations::Image {
            data,
            height,
            width,
            channels,
        } => {
            let stack = raw.frame_stack.as_ref();
            let want = ObsSpec::Image {
                channels: stack.map_or(*channels, |s| s.depth),
                height: *height,
                width: *width,
            };
            if want != model.spec.obs || raw.act_dim != model.spec.act_dim {
                anyhow::bail!(
                    "the dataset has observations {want:?} and {} action values, the model \
                     expects {:?} and {}",
                    raw.act_dim,
                    model.spec.obs,
                    model.spec.act_dim
                );
            }
            return predict_frames(
                model,
                data,
                [*height, *width, *channels],
                stack,
                &raw.actions,
                raw.act_dim,
                &raw.terminals,
                &raw.timeouts,
            );
        }
    };
    predict_vectors(
        model,
        data,
        dim,
        &raw.actions,
        raw.act_dim,
        &raw.terminals,
        &raw.timeouts,
    )
}

/// Steps and ground-truth rewards of a dataset read back from the store.
pub fn steps_from_store(d: &dataset::Model, s: blocks::Steps) -> Result<(Steps, Vec<f32>), String> {
    let layout = datasets::layout(d);
    let obs = match datasets::image_shape(d) {
        Some([height, width, channels]) => Observations::Image {
            data: s.frames,
            height,
            width,
            channels,
        },
        None => Observations::Vector {
            data: s.observations,
            dim: layout.obs_dim,
        },
    };
    let stack = crate::store::datasets::frame_stack(d);
    let steps = build(
        obs,
        stack.as_ref(),
        s.actions,
        layout.act_dim,
        &s.terminals,
        &s.timeouts,
    )?;
    Ok((steps, s.rewards))
}

/// Comparative labels as `(start_0, start_1, [a, b])`.
pub fn pair_set(
    steps: Steps,
    seg_len: usize,
    labels: &[(i64, i64, [f64; 2])],
) -> Result<PairSet, String> {
    let mut pairs = Vec::with_capacity(labels.len());
    // A segment may end on an episode's last step but must not run past it.
    let crosses = |start: usize| {
        let inner = start..(start + seg_len).saturating_sub(1);
        steps
            .episode_ends
            .get(inner)
            .is_some_and(|ends| ends.iter().any(|&e| e))
    };
    for (i, &(a, b, [y0, y1])) in labels.iter().enumerate() {
        let (Ok(a), Ok(b)) = (usize::try_from(a), usize::try_from(b)) else {
            return Err(format!("negative segment start in a label ({a}, {b})"));
        };
        if let Some(s) = [a, b].into_iter().find(|&s| crosses(s)) {
            return Err(format!(
                "label {}: the segment at step {s} of length {seg_len} crosses an episode end",
                i + 1
            ));
        }
        pairs.push(Pair {
            start0: a,
            start1: b,
            label: [y0 as f32, y1 as f32],
        });
    }
    let set = PairSet {
        steps,
        seg_len,
        pairs,
    };
    set.validate().map_err(|e| e.to_string())?;
    Ok(set)
}

/// A stored or imported label, as the training sets need it.
#[derive(Clone, Debug)]
pub struct LabelSpec {
    pub start_0: i64,
    /// `None` for single-segment feedback.
    pub start_1: Option<i64>,
    /// The standardized encoding (see [`crate::feedback`]).
    pub value: serde_json::Value,
}

/// A training set of any feedback type, owning its data.
#[derive(Debug)]
pub enum OwnedSet {
    Comparative(PairSet),
    Attribute(AttributeSet),
    Evaluative(RatingSet),
    Keypoint(KeypointSet),
    Visual(VisualSet),
}

impl OwnedSet {
    pub fn as_training(&self) -> TrainingSet<'_> {
        match self {
            OwnedSet::Comparative(s) => TrainingSet::Comparative(s),
            OwnedSet::Attribute(s) => TrainingSet::Attribute(s),
            OwnedSet::Evaluative(s) => TrainingSet::Evaluative(s),
            OwnedSet::Keypoint(s) => TrainingSet::Keypoint(s),
            OwnedSet::Visual(s) => TrainingSet::Visual(s),
        }
    }

    pub fn steps(&self) -> &Steps {
        match self {
            OwnedSet::Comparative(s) => &s.steps,
            OwnedSet::Attribute(s) => &s.steps,
            OwnedSet::Evaluative(s) => &s.steps,
            OwnedSet::Keypoint(s) => &s.steps,
            OwnedSet::Visual(s) => &s.steps,
        }
    }
}

fn start(s: i64) -> Result<usize, String> {
    usize::try_from(s).map_err(|_| format!("negative segment start {s} in a label"))
}

/// The training set for labels of feedback type `kind`. `config` gives the attribute names and
/// rating levels; when it has none (labels from a file), they are taken from the labels.
pub fn training_set(
    kind: FeedbackType,
    config: &FeedbackConfig,
    steps: Steps,
    seg_len: usize,
    labels: &[LabelSpec],
) -> Result<OwnedSet, String> {
    let numbered = |i: usize, e: String| format!("label {}: {e}", i + 1);
    let second = |i: usize, l: &LabelSpec| {
        l.start_1
            .ok_or_else(|| numbered(i, "a pair needs two segments".into()))
    };
    Ok(match kind {
        FeedbackType::Comparative => {
            let mut pairs = Vec::with_capacity(labels.len());
            for (i, l) in labels.iter().enumerate() {
                let y = feedback::comparative(&l.value).map_err(|e| numbered(i, e))?;
                pairs.push((l.start_0, second(i, l)?, y));
            }
            OwnedSet::Comparative(pair_set(steps, seg_len, &pairs)?)
        }
        FeedbackType::Attribute => {
            let k = if config.attributes.is_empty() {
                labels
                    .first()
                    .and_then(|l| l.value.as_array())
                    .map_or(0, Vec::len)
            } else {
                config.attributes.len()
            };
            let mut pairs = Vec::with_capacity(labels.len());
            for (i, l) in labels.iter().enumerate() {
                let ys = feedback::attribute(&l.value, k).map_err(|e| numbered(i, e))?;
                pairs.push(AttributePair {
                    start0: start(l.start_0)?,
                    start1: start(second(i, l)?)?,
                    labels: ys.iter().map(|&[a, b]| [a as f32, b as f32]).collect(),
                });
            }
            let attributes = if config.attributes.is_empty() {
                (1..=k).map(|i| format!("attribute {i}")).collect()
            } else {
                config.attributes.iter().map(|a| a.name.clone()).collect()
            };
            let set = AttributeSet {
                steps,
                seg_len,
                attributes,
                pairs,
                targets: Vec::new(),
            };
            set.validate().map_err(|e| e.to_string())?;
            OwnedSet::Attribute(set)
        }
        FeedbackType::Evaluative => {
            let levels = if config.rating_levels.is_empty() {
                labels
                    .iter()
                    .filter_map(|l| l.value.as_u64())
                    .max()
                    .map_or(0, |m| m as usize + 1)
                    .max(2)
            } else {
                config.rating_levels.len()
            };
            let mut ratings = Vec::with_capacity(labels.len());
            for (i, l) in labels.iter().enumerate() {
                let r = feedback::evaluative(&l.value, levels).map_err(|e| numbered(i, e))?;
                ratings.push(Rating {
                    start: start(l.start_0)?,
                    class: r as usize,
                });
            }
            let set = RatingSet {
                steps,
                seg_len,
                n_classes: levels,
                ratings,
            };
            set.validate().map_err(|e| e.to_string())?;
            OwnedSet::Evaluative(set)
        }
        FeedbackType::Keypoint => {
            let mut segments = Vec::with_capacity(labels.len());
            for (i, l) in labels.iter().enumerate() {
                let keys =
                    feedback::keypoints(&l.value, seg_len as i64).map_err(|e| numbered(i, e))?;
                segments.push(KeypointSegment {
                    start: start(l.start_0)?,
                    len: seg_len,
                    keys: keys.into_iter().map(|k| k as usize).collect(),
                });
            }
            let set = KeypointSet { steps, segments };
            set.validate().map_err(|e| e.to_string())?;
            OwnedSet::Keypoint(set)
        }
        FeedbackType::Visual => {
            // One training frame per labelled (segment, step), boxes of all labels merged.
            let mut frames: std::collections::BTreeMap<usize, Vec<BoxPx>> = Default::default();
            for (i, l) in labels.iter().enumerate() {
                let boxes = l
                    .value
                    .as_array()
                    .ok_or_else(|| numbered(i, "a visual label is a list of boxes".into()))?;
                for b in boxes {
                    let b = VisualBox::from_json(b)
                        .ok_or_else(|| numbered(i, "a box is not in the stored encoding".into()))?;
                    frames
                        .entry(start(l.start_0)? + b.t as usize)
                        .or_default()
                        .push(BoxPx {
                            x_min: b.xmin as f32,
                            y_min: b.ymin as f32,
                            x_max: b.xmax as f32,
                            y_max: b.ymax as f32,
                        });
                }
            }
            let set = VisualSet {
                steps,
                frames: frames
                    .into_iter()
                    .map(|(step, boxes)| VisualFrame { step, boxes })
                    .collect(),
            };
            set.validate().map_err(|e| e.to_string())?;
            OwnedSet::Visual(set)
        }
    })
}

/// Held-out figures from the training report, and the learned-vs-true comparison when the
/// model gives step rewards and the dataset has ground-truth rewards.
/// Held-out segment pairs on which a report checks the learned reward against the true one.
pub struct Truth<'a> {
    pub pairs: &'a [(i64, i64)],
    pub seg_len: usize,
}

impl Truth<'_> {
    pub const NONE: Truth<'static> = Truth {
        pairs: &[],
        seg_len: 0,
    };
}

/// How many held-out pairs a report checks.
const TRUTH_PAIRS: u64 = 2000;

/// Random segment pairs of length `h`, from a seed of their own so that every model of a
/// dataset is checked on the same ones; empty when the dataset has too few segments.
pub fn truth_pairs(spans: &[crate::sampler::EpisodeSpan], h: i64) -> Vec<(i64, i64)> {
    use crate::sampler::{Sampler, random::RandomSampler};
    const SEED: u64 = 0x7275_7468; // "ruth"
    RandomSampler
        .sample(spans, h, TRUTH_PAIRS, SEED)
        .unwrap_or_default()
}

/// Share of `pairs` (segments of `len` steps) that `learned` orders as `truth` does; pairs of
/// equal true return are left out.
pub fn pair_agreement(
    truth: &[f32],
    learned: &[f32],
    pairs: &[(i64, i64)],
    len: usize,
) -> Option<f64> {
    let sum = |r: &[f32], s: i64| -> Option<f64> {
        let s = usize::try_from(s).ok()?;
        Some(r.get(s..s + len)?.iter().map(|&x| f64::from(x)).sum())
    };
    let (mut agree, mut n) = (0usize, 0usize);
    for &(a, b) in pairs {
        let (Some(ta), Some(tb), Some(la), Some(lb)) = (
            sum(truth, a),
            sum(truth, b),
            sum(learned, a),
            sum(learned, b),
        ) else {
            continue;
        };
        if (ta - tb).abs() <= 1e-9 {
            continue;
        }
        n += 1;
        agree += usize::from((ta > tb) == (la > lb));
    }
    (n > 0).then(|| agree as f64 / n as f64)
}

/// The queries an active round keeps: the `plan.take` best pairs of its pool under the
/// round's criterion, scored by every member of the just-trained ensemble.
pub fn select_round(
    model: &RewardEnsemble,
    steps: &Steps,
    plan: &crate::store::rounds::RoundPlan,
    seg_len: usize,
) -> Result<Vec<(i64, i64)>, crate::reward::error::RewardError> {
    let mut segments: Vec<i64> = plan.pool.iter().flat_map(|&(a, b)| [a, b]).collect();
    segments.sort_unstable();
    segments.dedup();
    let starts: Vec<usize> = segments
        .iter()
        .filter_map(|&s| usize::try_from(s).ok())
        .filter(|&s| s + seg_len <= steps.len())
        .collect();
    let segments: Vec<i64> = starts.iter().map(|&s| s as i64).collect();
    let index = crate::reward::model::StepIndex::new(steps);
    let returns = model.member_returns(steps, &index, &starts, 1024)?;
    Ok(crate::sampler::active::best_pairs(
        plan.criterion,
        &plan.pool,
        &segments,
        &returns,
        plan.take,
    ))
}

pub fn report(
    model: Option<&RewardEnsemble>,
    steps: &Steps,
    true_rewards: &[f32],
    train: &TrainReport,
    truth: &Truth<'_>,
) -> Result<RewardReport, String> {
    let last = train.last();
    let mut report = RewardReport {
        train_labels: train.train_count,
        val_labels: train.val_count,
        val_accuracy: last.and_then(|e| e.val_accuracy).unwrap_or(0.0),
        val_accuracy_no_ties: last.and_then(|e| e.val_accuracy_decisive),
        pearson: None,
        truth_accuracy: None,
        scatter: Vec::new(),
    };
    let has_truth = !true_rewards.is_empty() && true_rewards.iter().any(|&r| r != true_rewards[0]);
    if let (Some(model), true) = (model, has_truth) {
        let learned = predict_rewards(model, steps, PREDICT_BATCH).map_err(|e| e.to_string())?;
        report.pearson = pearson(true_rewards, &learned);
        report.truth_accuracy = pair_agreement(true_rewards, &learned, truth.pairs, truth.seg_len);
        let stride = (learned.len() / SCATTER_POINTS).max(1);
        report.scatter = true_rewards
            .iter()
            .zip(&learned)
            .step_by(stride)
            .map(|(&t, &l)| [t, l])
            .collect();
    }
    Ok(report)
}

/// What a Minari export of a store dataset needs beside its steps ([`minari_extras`]).
pub struct MinariExtras {
    /// `(start, length)` per episode.
    pub episodes: Vec<(usize, usize)>,
    /// Per episode, the final observation kept at import.
    pub finals: Vec<Option<Vec<u8>>>,
    pub parts: Vec<crate::dataset::ObsPart>,
    pub dataset_id: String,
}

/// Reads what [`write_store_dataset`] needs to write `d` as Minari, naming it `name`.
pub async fn minari_extras(
    db: &impl sea_orm::ConnectionTrait,
    d: &dataset::Model,
    name: &str,
) -> crate::store::StoreResult<MinariExtras> {
    let episodes = datasets::episodes(db, d.id)
        .await?
        .iter()
        .map(|e| (e.start as usize, e.length as usize))
        .collect();
    Ok(MinariExtras {
        episodes,
        finals: datasets::final_observations(db, d).await?,
        parts: datasets::obs_parts(d),
        dataset_id: crate::dataset::relabel::minari_id(name),
    })
}

/// Writes a store dataset with `rewards` in place of its own: a new HDF5/NPZ file (by
/// `out`'s extension), or with `minari` the Minari folder `out`.
pub fn write_store_dataset(
    d: &crate::store::entities::dataset::Model,
    raw: &crate::dataset::blocks::Steps,
    rewards: &[f32],
    out: &Path,
    minari: Option<&MinariExtras>,
) -> Result<Option<MinariWritten>, RelabelError> {
    let layout = datasets::layout(d);
    // Frames shown beside vector observations (online runs) are not part of the dataset file.
    let frame_shape = datasets::image_shape(d).map(|s| s.to_vec());
    let mut obs_shape = frame_shape.clone().unwrap_or_else(|| vec![layout.obs_dim]);
    // Frame stacks go out as they came in: `[N, K, H, W]`.
    let stacks = datasets::frame_stack(d).and_then(|stack| match obs_shape[..] {
        [h, w, 1] => {
            obs_shape = vec![stack.depth, h, w];
            Some(restack(&raw.frames, h * w, &stack))
        }
        _ => None,
    });
    let arrays = Arrays {
        observations: &raw.observations,
        obs_shape: &obs_shape,
        frames_u8: frame_shape
            .as_ref()
            .map(|_| stacks.as_deref().unwrap_or(raw.frames.as_slice())),
        actions: &raw.actions,
        act_dim: layout.act_dim,
        rewards,
        terminals: &raw.terminals,
        timeouts: &raw.timeouts,
        qpos: (layout.qpos_dim > 0).then_some((raw.qpos.as_slice(), layout.qpos_dim)),
        qvel: (layout.qvel_dim > 0).then_some((raw.qvel.as_slice(), layout.qvel_dim)),
    };
    let Some(m) = minari else {
        return write_new(out, &arrays).map(|()| None);
    };
    // A stack's final observation would be a whole stack; only the newest frame was kept.
    let no_finals = vec![None; m.episodes.len()];
    let layout = MinariLayout {
        episodes: &m.episodes,
        finals: if stacks.is_some() {
            &no_finals
        } else {
            &m.finals
        },
        parts: &m.parts,
        dataset_id: &m.dataset_id,
    };
    write_minari(out, &arrays, &layout).map(Some)
}

/// Writes a dataset read from a file as the Minari folder `out`, with `rewards`.
pub fn write_raw_minari(
    raw: &RawDataset,
    rewards: &[f32],
    out: &Path,
    dataset_id: &str,
) -> Result<MinariWritten, RelabelError> {
    let episodes: Vec<(usize, usize)> = crate::dataset::split_episodes(raw)
        .iter()
        .map(|e| (e.start, e.length))
        .collect();
    let finals = crate::dataset::final_rows(raw)
        .filter(|rows| rows.len() == episodes.len() && raw.frame_stack.is_none())
        .map_or_else(
            || vec![None; episodes.len()],
            |rows| rows.into_iter().map(Some).collect(),
        );
    let (obs_shape, floats, frames) = match &raw.observations {
        Observations::Vector { data, dim } => (vec![*dim], data.as_slice(), None),
        Observations::Image {
            data,
            height,
            width,
            channels,
        } => (vec![*height, *width, *channels], &[][..], Some(data)),
    };
    let stacks = match (&raw.frame_stack, &raw.observations) {
        (Some(stack), Observations::Image { height, width, .. }) => Some((
            restack(
                frames.map_or(&[][..], |f| f.as_slice()),
                height * width,
                stack,
            ),
            vec![stack.depth, *height, *width],
        )),
        _ => None,
    };
    let arrays = Arrays {
        observations: floats,
        obs_shape: stacks.as_ref().map_or(&obs_shape, |(_, s)| s),
        frames_u8: stacks
            .as_ref()
            .map(|(d, _)| d.as_slice())
            .or(frames.map(|f| f.as_slice())),
        actions: &raw.actions,
        act_dim: raw.act_dim,
        rewards,
        terminals: &raw.terminals,
        timeouts: &raw.timeouts,
        qpos: None,
        qvel: None,
    };
    write_minari(
        out,
        &arrays,
        &MinariLayout {
            episodes: &episodes,
            finals: &finals,
            parts: &raw.obs_keys,
            dataset_id,
        },
    )
}
