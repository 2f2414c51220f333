//! Training loops, one per feedback type, all synchronous (the server runs them on a worker
//! thread, never on an async executor thread), on the CPU or the device given to
//! [`train_cancellable`]. On the CPU, comparative training of MLP and CNN ensembles runs the
//! fused kernels of [`super::fused`] (`train/fused.rs`); on other devices every model is a
//! candle graph.
//!
//! Labels are split train/validation (default 80/20, seeded) — the reference code logged only
//! training accuracy. Every ensemble member keeps its own initialisation, shuffle and dropout
//! stream. After each epoch the callback gets an [`EpochReport`]; returning
//! `ControlFlow::Break(())` cancels the run (`RewardError::Cancelled`). For cancellation inside
//! long epochs, [`train_cancellable`] also polls a flag before every batch.
//!
//! Validation accuracy of comparative labels: a decisive label (y0 ≠ y1) is correct when the
//! ensemble-mean scores order the segments the same way; a tie (0.5, 0.5) is correct when
//! |P[σ1 ≻ σ0] − 0.5| < `tie_band` (0.1 by default). `val_accuracy` covers all labels,
//! `val_accuracy_decisive` only the decisive ones (the figure comparable with published
//! accuracies, which ignore ties).

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use candle_core::{Device, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::cnn::SaliencyNet;
use super::config::{ModelKind, TrainConfig};
use super::data::{
    AttributeSet, KeypointSet, Observations, PairSet, RatingSet, Steps, VisualSet, split_indices,
};
use super::error::{Result, RewardError, config_err, data_err};
use super::fused::FusedTrainer;
use super::fused::cnn::FusedCnnTrainer;
use super::losses;
use super::mlp::RewardMlp;
use super::model::{
    AttributeModel, AttributeNorm, InputSpec, KeypointModel, Model, RewardEnsemble, SaliencyModel,
    StepIndex, ZetaModel, build_fresh, build_frozen, member_seed, vector_rows,
};
use super::nn::FastRng;
use super::normalize::InputNorm;

/// Which feedback a model was trained from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Task {
    Comparative,
    Attribute,
    Evaluative,
    Keypoint,
    Visual,
}

/// A training set of any feedback type (borrowed: training never needs to own the data).
#[derive(Clone, Copy, Debug)]
pub enum TrainingSet<'a> {
    Comparative(&'a PairSet),
    Attribute(&'a AttributeSet),
    Evaluative(&'a RatingSet),
    Keypoint(&'a KeypointSet),
    Visual(&'a VisualSet),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochReport {
    /// "reward", or "attribute_strength" for the first stage of attribute learning.
    pub stage: String,
    pub epoch: usize,
    pub epochs: usize,
    /// Mean training loss over the epoch's batches (and ensemble members).
    pub train_loss: f64,
    pub val_loss: Option<f64>,
    /// Comparative: all labels (ties via `tie_band`); evaluative: pairwise order agreement of
    /// differently rated segments; attribute: agreement with the (pseudo-)labels; visual: mean
    /// IoU of the map thresholded at 0.5 with the box mask; keypoint: none.
    pub val_accuracy: Option<f64>,
    /// Comparative only: decisive (non-tied) validation labels.
    pub val_accuracy_decisive: Option<f64>,
    pub val_count: usize,
    pub elapsed_s: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainReport {
    pub task: Task,
    pub train_count: usize,
    pub val_count: usize,
    pub threads: usize,
    /// The device the run trained on (`cpu`, `cuda:0`); older artifacts lack it.
    #[serde(default = "cpu_name")]
    pub device: String,
    pub seconds: f64,
    pub epochs: Vec<EpochReport>,
}

fn cpu_name() -> String {
    "cpu".to_string()
}

impl TrainReport {
    pub fn last(&self) -> Option<&EpochReport> {
        self.epochs.last()
    }
}

#[derive(Clone, Debug)]
pub struct Trained {
    pub model: Model,
    pub report: TrainReport,
    pub config: TrainConfig,
}

impl Trained {
    /// Write the model, its configuration and this report to `dir` (see [`super::artifact`]).
    pub fn save(&self, dir: &std::path::Path) -> Result<()> {
        super::artifact::save(dir, &self.model, &self.config, Some(&self.report))
    }
}

pub type Progress<'p> = &'p mut dyn FnMut(EpochReport) -> ControlFlow<()>;

/// Train a model for `set` with `cfg` on the CPU, reporting each epoch to `progress`.
pub fn train(set: TrainingSet, cfg: &TrainConfig, progress: Progress) -> Result<Trained> {
    let never = AtomicBool::new(false);
    train_cancellable(set, cfg, &Device::Cpu, progress, &never)
}

/// [`train`] on `device` (the returned model lives there), also stopping before the next
/// batch once `cancel` is set.
pub fn train_cancellable(
    set: TrainingSet,
    cfg: &TrainConfig,
    device: &Device,
    progress: Progress,
    cancel: &AtomicBool,
) -> Result<Trained> {
    cfg.validate()?;
    let mut run = Run {
        cfg,
        device,
        progress,
        cancel,
        start: Instant::now(),
        history: Vec::new(),
    };
    let (model, task, n_train, n_val) = match set {
        TrainingSet::Comparative(s) => train_comparative(s, &mut run)?,
        TrainingSet::Attribute(s) => train_attribute(s, &mut run)?,
        TrainingSet::Evaluative(s) => train_evaluative(s, &mut run)?,
        TrainingSet::Keypoint(s) => train_keypoint(s, &mut run)?,
        TrainingSet::Visual(s) => train_visual(s, &mut run)?,
    };
    Ok(Trained {
        model,
        config: cfg.clone(),
        report: TrainReport {
            task,
            train_count: n_train,
            val_count: n_val,
            threads: candle_core::utils::get_num_threads(),
            device: super::device::name(device),
            seconds: run.start.elapsed().as_secs_f64(),
            epochs: run.history,
        },
    })
}

struct Run<'a, 'p> {
    cfg: &'a TrainConfig,
    device: &'a Device,
    progress: Progress<'p>,
    cancel: &'a AtomicBool,
    start: Instant,
    history: Vec<EpochReport>,
}

#[derive(Default)]
struct Metrics {
    loss: Option<f64>,
    accuracy: Option<f64>,
    decisive: Option<f64>,
    count: usize,
}

/// Shared epoch loop: `members` models, each with its own variables, optimiser, shuffle and
/// dropout stream; `step` returns the loss of one batch (indices into the training list) or
/// `None` to skip a batch that is too small for the loss.
#[allow(clippy::too_many_arguments)]
fn run_epochs(
    run: &mut Run,
    stage: &str,
    epochs: usize,
    vars: Vec<Vec<Var>>,
    n_train: usize,
    seed: u64,
    mut step: impl FnMut(usize, &[usize], &mut FastRng) -> Result<Option<Tensor>>,
    mut eval: impl FnMut() -> Result<Metrics>,
) -> Result<()> {
    let cfg = run.cfg;
    let params = ParamsAdamW {
        lr: cfg.lr,
        weight_decay: cfg.weight_decay,
        ..ParamsAdamW::default()
    };
    let mut opts = vars
        .into_iter()
        .map(|v| AdamW::new(v, params.clone()))
        .collect::<candle_core::Result<Vec<_>>>()?;
    let mut shuffles = shuffle_rngs(seed, opts.len());
    let mut drops: Vec<FastRng> = (0..opts.len())
        .map(|i| FastRng::new(member_seed(seed, i) ^ 0x0D40_90A7))
        .collect();
    for epoch in 1..=epochs {
        let mut loss_sum = 0f64;
        let mut batches = 0usize;
        for m in 0..opts.len() {
            let mut order: Vec<usize> = (0..n_train).collect();
            order.shuffle(&mut shuffles[m]);
            for chunk in order.chunks(cfg.batch_size) {
                if run.cancel.load(Ordering::Relaxed) {
                    return Err(RewardError::Cancelled);
                }
                let Some(loss) = step(m, chunk, &mut drops[m])? else {
                    continue;
                };
                let value = loss.to_scalar::<f32>()? as f64;
                check_finite(value, epoch)?;
                opts[m].backward_step(&loss)?;
                loss_sum += value;
                batches += 1;
            }
        }
        let metrics = eval()?;
        run.end_epoch(stage, epoch, epochs, loss_sum, batches, metrics)?;
    }
    Ok(())
}

impl Run<'_, '_> {
    /// Record an epoch and report it; a `Break` from the callback cancels the run.
    fn end_epoch(
        &mut self,
        stage: &str,
        epoch: usize,
        epochs: usize,
        loss_sum: f64,
        batches: usize,
        metrics: Metrics,
    ) -> Result<()> {
        let report = EpochReport {
            stage: stage.to_string(),
            epoch,
            epochs,
            train_loss: if batches > 0 {
                loss_sum / batches as f64
            } else {
                f64::NAN
            },
            val_loss: metrics.loss,
            val_accuracy: metrics.accuracy,
            val_accuracy_decisive: metrics.decisive,
            val_count: metrics.count,
            elapsed_s: self.start.elapsed().as_secs_f64(),
        };
        self.history.push(report.clone());
        if (self.progress)(report).is_break() {
            return Err(RewardError::Cancelled);
        }
        Ok(())
    }
}

fn check_finite(value: f64, epoch: usize) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(data_err(format!(
            "training diverged (loss {value}) in epoch {epoch}; lower the learning rate"
        )))
    }
}

fn shuffle_rngs(seed: u64, members: usize) -> Vec<ChaCha8Rng> {
    (0..members)
        .map(|i| ChaCha8Rng::seed_from_u64(member_seed(seed, i) ^ 0x5817_FF1E))
        .collect()
}

fn pair_target(labels: &[[f32; 2]], device: &Device) -> Result<Tensor> {
    let flat: Vec<f32> = labels.iter().flat_map(|l| l.iter().copied()).collect();
    Ok(Tensor::from_vec(flat, (labels.len(), 2), device)?)
}

/// [B, 2] scores from the `2B` scores of (segments 0 …, segments 1 …).
fn pair_scores(scores: &Tensor, b: usize) -> Result<Tensor> {
    Ok(scores.reshape((2, b))?.t()?.contiguous()?)
}

/// Comparative validation metrics from ensemble-mean scores.
fn comparative_metrics(s0: &[f32], s1: &[f32], labels: &[[f32; 2]], tie_band: f32) -> Metrics {
    let n = labels.len();
    if n == 0 {
        return Metrics::default();
    }
    let (mut correct, mut dec_total, mut dec_correct, mut loss) = (0usize, 0usize, 0usize, 0f64);
    for i in 0..n {
        let p1 = losses::preference_prob(s0[i], s1[i]);
        let (y0, y1) = (labels[i][0] as f64, labels[i][1] as f64);
        let p1c = (p1 as f64).clamp(1e-7, 1.0 - 1e-7);
        loss -= y0 * (1.0 - p1c).ln() + y1 * p1c.ln();
        if (labels[i][0] - labels[i][1]).abs() < 1e-6 {
            if (p1 - 0.5).abs() < tie_band {
                correct += 1;
            }
        } else {
            dec_total += 1;
            let want1 = labels[i][1] > labels[i][0];
            let ok = if want1 { s1[i] > s0[i] } else { s0[i] > s1[i] };
            if ok {
                correct += 1;
                dec_correct += 1;
            }
        }
    }
    Metrics {
        loss: Some(loss / n as f64),
        accuracy: Some(correct as f64 / n as f64),
        decisive: (dec_total > 0).then(|| dec_correct as f64 / dec_total as f64),
        count: n,
    }
}

fn input_spec(steps: &super::data::Steps, seg_len: usize, cond_dim: usize) -> InputSpec {
    InputSpec {
        obs: steps.obs_spec(),
        act_dim: steps.act_dim,
        cond_dim,
        seg_len,
    }
}

/// The dataset's input statistics when `normalize_inputs` is on (vector observations only).
fn input_norm(steps: &Steps, cfg: &TrainConfig) -> Option<InputNorm> {
    if cfg.normalize_inputs {
        InputNorm::of(steps)
    } else {
        None
    }
}

fn train_comparative(set: &PairSet, run: &mut Run) -> Result<(Model, Task, usize, usize)> {
    set.validate()?;
    let cfg = run.cfg;
    let norm = input_norm(&set.steps, cfg);
    let normed;
    let set = match &norm {
        Some(n) => {
            normed = PairSet {
                steps: n.apply(&set.steps),
                seg_len: set.seg_len,
                pairs: set.pairs.clone(),
            };
            &normed
        }
        None => set,
    };
    let (mut train_idx, val_idx) = split_indices(set.pairs.len(), cfg.val_fraction, cfg.seed);
    if cfg.drop_ties {
        train_idx.retain(|&i| !set.pairs[i].is_tie());
    }
    if train_idx.is_empty() {
        return Err(data_err("no training labels left after the split"));
    }
    let spec = input_spec(&set.steps, set.seg_len, 0);
    let ens = RewardEnsemble::new(cfg, spec, run.device)?;
    if fused_comparative(run, &ens, set, &train_idx, &val_idx)? {
        return Ok((
            Model::Reward(ens.freeze_normalized(norm.as_ref())?),
            Task::Comparative,
            train_idx.len(),
            val_idx.len(),
        ));
    }
    let index = StepIndex::new(&set.steps);
    let vars = (0..ens.len())
        .map(|i| ens.member_vars(i))
        .collect::<Result<Vec<_>>>()?;
    let val_starts0: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start0).collect();
    let val_starts1: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start1).collect();
    let val_labels: Vec<[f32; 2]> = val_idx.iter().map(|&i| set.pairs[i].label).collect();
    let eval_batch = cfg.batch_size.max(1) * 2;
    run_epochs(
        run,
        "reward",
        cfg.epochs,
        vars,
        train_idx.len(),
        cfg.seed,
        |m, chunk, rng| {
            let pairs: Vec<_> = chunk.iter().map(|&j| set.pairs[train_idx[j]]).collect();
            let b = pairs.len();
            let starts: Vec<usize> = pairs
                .iter()
                .map(|p| p.start0)
                .chain(pairs.iter().map(|p| p.start1))
                .collect();
            let scores = ens.member_scores(m, &set.steps, &index, &starts, None, Some(rng))?;
            let labels: Vec<[f32; 2]> = pairs.iter().map(|p| p.label).collect();
            let target = pair_target(&labels, ens.device())?;
            let loss = losses::bradley_terry(&pair_scores(&scores, b)?, &target)?;
            Ok(Some(loss))
        },
        || {
            if val_idx.is_empty() {
                return Ok(Metrics::default());
            }
            let s0 = ens.scores(&set.steps, &index, &val_starts0, None, eval_batch)?;
            let s1 = ens.scores(&set.steps, &index, &val_starts1, None, eval_batch)?;
            Ok(comparative_metrics(&s0, &s1, &val_labels, cfg.tie_band))
        },
    )?;
    Ok((
        Model::Reward(ens.freeze_normalized(norm.as_ref())?),
        Task::Comparative,
        train_idx.len(),
        val_idx.len(),
    ))
}

fn train_evaluative(set: &RatingSet, run: &mut Run) -> Result<(Model, Task, usize, usize)> {
    set.validate()?;
    let cfg = run.cfg;
    let norm = input_norm(&set.steps, cfg);
    let normed;
    let set = match &norm {
        Some(n) => {
            normed = RatingSet {
                steps: n.apply(&set.steps),
                seg_len: set.seg_len,
                n_classes: set.n_classes,
                ratings: set.ratings.clone(),
            };
            &normed
        }
        None => set,
    };
    let (train_idx, val_idx) = split_indices(set.ratings.len(), cfg.val_fraction, cfg.seed);
    let spec = input_spec(&set.steps, set.seg_len, 0);
    let ens = RewardEnsemble::new(cfg, spec, run.device)?;
    let index = StepIndex::new(&set.steps);
    let vars = (0..ens.len())
        .map(|i| ens.member_vars(i))
        .collect::<Result<Vec<_>>>()?;
    let k = cfg.rating.sharpness;
    let n_classes = set.n_classes;
    let val_starts: Vec<usize> = val_idx.iter().map(|&i| set.ratings[i].start).collect();
    let val_classes: Vec<usize> = val_idx.iter().map(|&i| set.ratings[i].class).collect();
    run_epochs(
        run,
        "reward",
        cfg.epochs,
        vars,
        train_idx.len(),
        cfg.seed,
        |m, chunk, rng| {
            if chunk.len() < 2 {
                return Ok(None);
            }
            let starts: Vec<usize> = chunk
                .iter()
                .map(|&j| set.ratings[train_idx[j]].start)
                .collect();
            let classes: Vec<usize> = chunk
                .iter()
                .map(|&j| set.ratings[train_idx[j]].class)
                .collect();
            let returns = ens.member_scores(m, &set.steps, &index, &starts, None, Some(rng))?;
            Ok(Some(losses::rbrl(&returns, &classes, n_classes, k)?))
        },
        || {
            if val_starts.len() < 2 {
                return Ok(Metrics::default());
            }
            let r = ens.scores(&set.steps, &index, &val_starts, None, cfg.batch_size.max(2))?;
            // A metric of scores already on the host: no need to send them back.
            let rt = Tensor::new(r.as_slice(), &Device::Cpu)?;
            let loss = losses::rbrl(&rt, &val_classes, n_classes, k)?.to_scalar::<f32>()? as f64;
            let (mut agree, mut total) = (0usize, 0usize);
            for i in 0..r.len() {
                for j in i + 1..r.len() {
                    if val_classes[i] != val_classes[j] {
                        total += 1;
                        if (val_classes[i] > val_classes[j]) == (r[i] > r[j]) {
                            agree += 1;
                        }
                    }
                }
            }
            Ok(Metrics {
                loss: Some(loss),
                accuracy: (total > 0).then(|| agree as f64 / total as f64),
                decisive: None,
                count: r.len(),
            })
        },
    )?;
    Ok((
        Model::Reward(ens.freeze_normalized(norm.as_ref())?),
        Task::Evaluative,
        train_idx.len(),
        val_idx.len(),
    ))
}

fn train_keypoint(set: &KeypointSet, run: &mut Run) -> Result<(Model, Task, usize, usize)> {
    set.validate()?;
    let cfg = run.cfg;
    let Observations::Vector { data, dim } = &set.steps.obs else {
        return Err(data_err("keypoint learning needs vector observations"));
    };
    let dim = *dim;
    let device = run.device;
    // Split by segment so validation steps come from segments never seen in training.
    let (train_idx, val_idx) = split_indices(set.segments.len(), cfg.val_fraction, cfg.seed);
    let examples = |idx: &[usize]| -> Vec<(usize, usize)> {
        idx.iter()
            .flat_map(|&i| set.segments[i].targets())
            .collect()
    };
    let tensors = |ex: &[(usize, usize)]| -> Result<(Tensor, Tensor)> {
        let mut x = Vec::with_capacity(ex.len() * dim);
        let mut y = Vec::with_capacity(ex.len() * dim);
        for &(t, key) in ex {
            x.extend_from_slice(&data[t * dim..(t + 1) * dim]);
            y.extend_from_slice(&data[key * dim..(key + 1) * dim]);
        }
        Ok((
            Tensor::from_vec(x, (ex.len(), dim), device)?,
            Tensor::from_vec(y, (ex.len(), dim), device)?,
        ))
    };
    let mlp_cfg = super::config::MlpConfig {
        output_tanh: false,
        ..cfg.mlp.clone()
    };
    let (net, params) = build_fresh(member_seed(cfg.seed, 0), device, |vb| {
        RewardMlp::with_outputs(vb, &mlp_cfg, dim, dim)
    })?;
    let vars = vec![params.vars()?];
    let val_ex = examples(&val_idx);
    let (vx, vy) = if val_ex.is_empty() {
        (None, None)
    } else {
        let (a, b) = tensors(&val_ex)?;
        (Some(a), Some(b))
    };
    run_epochs(
        run,
        "reward",
        cfg.epochs,
        vars,
        train_idx.len(),
        cfg.seed,
        |_, chunk, _| {
            let segs: Vec<usize> = chunk.iter().map(|&j| train_idx[j]).collect();
            let ex = examples(&segs);
            let (x, y) = tensors(&ex)?;
            Ok(Some(losses::keypoint(&net.forward_raw(&x)?, &y)?))
        },
        || match (&vx, &vy) {
            (Some(x), Some(y)) => Ok(Metrics {
                loss: Some(losses::keypoint(&net.forward_raw(x)?, y)?.to_scalar::<f32>()? as f64),
                accuracy: None,
                decisive: None,
                count: val_ex.len(),
            }),
            _ => Ok(Metrics::default()),
        },
    )?;
    let (net, params) = build_frozen(params.tensors()?, device, |vb| {
        RewardMlp::with_outputs(vb, &mlp_cfg, dim, dim)
    })?;
    Ok((
        Model::Keypoint(KeypointModel {
            net,
            params,
            obs_dim: dim,
        }),
        Task::Keypoint,
        train_idx.len(),
        val_idx.len(),
    ))
}

mod attribute;
mod fused;
mod visual;

use self::attribute::train_attribute;
use self::fused::fused_comparative;
use self::visual::train_visual;
pub use self::visual::{box_masks, mean_iou};
