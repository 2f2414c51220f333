//! The composed path against the fused CPU path, end to end.
//!
//! A CUDA build (and any non-CPU device) trains every model as candle graphs: the MLP without
//! `reward::fused`, the transformer with the composed attention, layer norm and GELU, the CNN
//! with candle's `conv2d` instead of `reward::conv`. No GPU
//! runs in CI, so these tests force that path on the CPU (`fused_cpu = false`) and check that
//! a short training run gives the same losses, gradients and weights as the fused path. The
//! fused ops are unit-tested against their composed versions in their own modules; here the
//! whole trainer is (shuffles, dropout streams, optimiser, validation, freezing).

use std::collections::HashMap;
use std::ops::ControlFlow;

use candle_core::{Device, Tensor};

use super::config::{CnnConfig, ConvLayer, ModelKind, TrainConfig};
use super::data::PairSet;
use super::error::{Result, RewardError};
use super::model::{InputSpec, Model, RewardEnsemble, StepIndex};
use super::nn::FastRng;
use super::tests::{
    brightness_pairs, image_steps, planted_pairs, quiet, random_steps, small_transformer,
    smooth_steps,
};
use super::train::{EpochReport, Trained, TrainingSet, train, train_cancellable};
use super::{artifact, losses, predict};

fn fail(msg: String) -> RewardError {
    RewardError::Data(msg)
}

/// `|a - b| <= tol · max(1, |b|)` for every value.
fn close(a: &[f32], b: &[f32], tol: f32, what: &str) -> Result<()> {
    if a.len() != b.len() {
        return Err(fail(format!("{what}: {} vs {} values", a.len(), b.len())));
    }
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        // Written so that a NaN on either side fails too.
        let ok = (x - y).abs() <= tol * y.abs().max(1.0);
        if !ok {
            return Err(fail(format!("{what}[{i}]: fused {x} vs composed {y}")));
        }
    }
    Ok(())
}

/// Every parameter's gradient, by name.
type NamedGrads = Vec<(String, Vec<f32>)>;

fn losses_of(t: &Trained) -> Vec<f32> {
    t.report
        .epochs
        .iter()
        .map(|e| e.train_loss as f32)
        .collect()
}

fn flat(t: &Tensor) -> Result<Vec<f32>> {
    Ok(t.flatten_all()?.to_vec1::<f32>()?)
}

/// Every weight of two reward models, name by name.
fn same_weights(a: &Model, b: &Model, tol: f32) -> Result<()> {
    let tensors = |m: &Model| -> Result<HashMap<String, Tensor>> {
        m.as_reward()
            .ok_or_else(|| fail("not a reward model".into()))?
            .tensors()
    };
    let (ta, tb) = (tensors(a)?, tensors(b)?);
    if ta.len() != tb.len() || ta.is_empty() {
        return Err(fail(format!("{} vs {} tensors", ta.len(), tb.len())));
    }
    for (name, t) in &ta {
        let u = tb
            .get(name)
            .ok_or_else(|| fail(format!("composed model lacks {name}")))?;
        close(&flat(t)?, &flat(u)?, tol, name)?;
    }
    Ok(())
}

/// Trains `cfg` twice, fused and composed, and compares the epochs' losses and validation
/// accuracy, the weights and the relabelled rewards.
fn fused_and_composed_agree(
    set: &PairSet,
    mut cfg: TrainConfig,
    tol: f32,
) -> Result<(Trained, Trained)> {
    cfg.mlp.fused_cpu = true;
    cfg.transformer.fused_cpu = true;
    cfg.cnn.fused_cpu = true;
    let fused = train(TrainingSet::Comparative(set), &cfg, &mut quiet())?;
    cfg.mlp.fused_cpu = false;
    cfg.transformer.fused_cpu = false;
    cfg.cnn.fused_cpu = false;
    let composed = train(TrainingSet::Comparative(set), &cfg, &mut quiet())?;
    assert_eq!(fused.report.epochs.len(), cfg.epochs);
    let (lf, lc) = (losses_of(&fused), losses_of(&composed));
    eprintln!("{:?} losses: fused {lf:?}, composed {lc:?}", cfg.kind);
    close(&lf, &lc, tol, "epoch loss")?;
    for (a, b) in fused.report.epochs.iter().zip(&composed.report.epochs) {
        let (va, vb) = (
            a.val_loss.unwrap_or(f64::NAN),
            b.val_loss.unwrap_or(f64::NAN),
        );
        close(&[va as f32], &[vb as f32], tol, "validation loss")?;
    }
    same_weights(&fused.model, &composed.model, 10.0 * tol)?;
    let reward = |t: &Trained| -> Result<Vec<f32>> {
        let m = t
            .model
            .as_reward()
            .ok_or_else(|| fail("not a reward model".into()))?;
        predict::predict_rewards(m, &set.steps, 64)
    };
    close(
        &reward(&fused)?,
        &reward(&composed)?,
        10.0 * tol,
        "relabelled reward",
    )?;
    Ok((fused, composed))
}

#[test]
fn mlp_ensemble_trains_the_same_on_the_composed_path() -> Result<()> {
    let set = planted_pairs(random_steps(1500, 4, 2, 31), 12, 120, 32);
    let mut cfg = TrainConfig::for_kind(ModelKind::Mlp);
    cfg.mlp.hidden = vec![32, 32];
    cfg.ensemble_size = 2;
    cfg.epochs = 3;
    cfg.batch_size = 16;
    cfg.lr = 1e-3;
    let (fused, composed) = fused_and_composed_agree(&set, cfg, 1e-4)?;
    // Training did something: the loss fell on both paths.
    for t in [&fused, &composed] {
        let l = losses_of(t);
        assert!(l[l.len() - 1] < l[0], "loss did not fall: {l:?}");
    }
    Ok(())
}

#[test]
fn transformer_trains_the_same_on_the_composed_path_dropout_included() -> Result<()> {
    let mut steps = smooth_steps(1200, 4, 2, 33);
    let timeouts: Vec<bool> = (0..1200).map(|i| (i + 1) % 40 == 0).collect();
    steps = steps.with_episode_ends(&[], &timeouts)?;
    let set = planted_pairs(steps, 8, 96, 34);
    let mut cfg = TrainConfig::for_kind(ModelKind::Transformer);
    small_transformer(&mut cfg);
    // Both paths draw the same dropout masks (embedding, attention, projections).
    assert!(cfg.transformer.dropout > 0.0);
    cfg.epochs = 2;
    cfg.batch_size = 16;
    cfg.lr = 1e-3;
    // With a linear reward head, the reward bias gets cancelling gradients from two segments
    // of equal length (Bradley-Terry is blind to an offset): pure round-off, which Adam turns
    // into full steps, so the two paths' summation orders drift it apart. tanh makes it
    // identifiable (the same remedy as the CNN's AdamW test).
    cfg.transformer.reward_tanh = true;
    fused_and_composed_agree(&set, cfg, 2e-4)?;
    Ok(())
}

#[test]
fn transformer_gradients_match_between_the_paths() -> Result<()> {
    // One batch in training mode (dropout on), through two layers so the full-sequence
    // attention and the action-token attention are both used: every parameter's gradient.
    let mut steps = random_steps(300, 3, 2, 35);
    let ends: Vec<bool> = (0..300).map(|i| i % 37 == 36).collect();
    steps = steps.with_episode_ends(&ends, &[])?;
    let set = planted_pairs(steps, 7, 6, 36);
    let idx = StepIndex::new(&set.steps);
    let starts: Vec<usize> = set
        .pairs
        .iter()
        .flat_map(|p| [p.start0, p.start1])
        .collect();
    let labels: Vec<f32> = set.pairs.iter().flat_map(|p| p.label).collect();
    let target = Tensor::from_vec(labels, (set.pairs.len(), 2), &Device::Cpu)?;
    let spec = InputSpec {
        obs: set.steps.obs_spec(),
        act_dim: 2,
        cond_dim: 0,
        seg_len: 7,
    };
    let grads = |fused: bool| -> Result<(f32, NamedGrads)> {
        let mut cfg = TrainConfig::for_kind(ModelKind::Transformer);
        small_transformer(&mut cfg);
        cfg.transformer.n_layer = 2;
        cfg.transformer.dropout = 0.2;
        cfg.transformer.fused_cpu = fused;
        let ens = RewardEnsemble::new(&cfg, spec.clone(), &Device::Cpu)?;
        let mut rng = FastRng::new(99);
        let s = ens.member_scores(0, &set.steps, &idx, &starts, None, Some(&mut rng))?;
        let loss = losses::bradley_terry(&s.reshape((set.pairs.len(), 2))?, &target)?;
        let g = loss.backward()?;
        let mut named: NamedGrads = ens
            .member_named_vars(0)?
            .into_iter()
            .map(|(name, var)| {
                let grad = g
                    .get(var.as_tensor())
                    .ok_or_else(|| fail(format!("no gradient reaches {name}")))?;
                Ok((name, flat(grad)?))
            })
            .collect::<Result<_>>()?;
        named.sort_by(|a, b| a.0.cmp(&b.0));
        Ok((loss.to_scalar::<f32>()?, named))
    };
    let (lf, gf) = grads(true)?;
    let (lc, gc) = grads(false)?;
    close(&[lf], &[lc], 1e-5, "loss")?;
    assert_eq!(gf.len(), gc.len());
    assert!(gf.len() > 20, "only {} parameters", gf.len());
    for ((nf, a), (nc, b)) in gf.iter().zip(&gc) {
        assert_eq!(nf, nc);
        close(a, b, 1e-4, nf)?;
    }
    // Dropout is on: a second draw from another seed changes the loss (the masks are used).
    let mut cfg = TrainConfig::for_kind(ModelKind::Transformer);
    small_transformer(&mut cfg);
    cfg.transformer.n_layer = 2;
    cfg.transformer.dropout = 0.2;
    cfg.transformer.fused_cpu = false;
    let ens = RewardEnsemble::new(&cfg, spec, &Device::Cpu)?;
    let s = ens.member_scores(
        0,
        &set.steps,
        &idx,
        &starts,
        None,
        Some(&mut FastRng::new(7)),
    )?;
    let other = losses::bradley_terry(&s.reshape((set.pairs.len(), 2))?, &target)?;
    assert!((other.to_scalar::<f32>()? - lc).abs() > 1e-6);
    Ok(())
}

#[test]
fn cnn_trains_on_the_device_path_and_its_artifact_reloads_on_the_device() -> Result<()> {
    // A short run through `train_cancellable` with an explicit device learns and reports that
    // device, candle's `conv2d` (what a GPU runs, `cnn.fused_cpu = false`) trains the same
    // up to summation order, and the artifact (written from the host) reloads onto the device
    // with identical rewards.
    let set = brightness_pairs(image_steps(600, 12, 37), 3, 160, 38);
    let mut cfg = TrainConfig::for_kind(ModelKind::Cnn);
    cfg.cnn = CnnConfig {
        convs: vec![ConvLayer {
            channels: 4,
            kernel: 3,
            stride: 2,
        }],
        hidden: vec![16],
        ..CnnConfig::default()
    };
    cfg.ensemble_size = 2;
    cfg.epochs = 4;
    cfg.batch_size = 16;
    cfg.lr = 3e-3;
    let device = Device::Cpu;
    let never = std::sync::atomic::AtomicBool::new(false);
    let mut seen = Vec::new();
    let mut progress = |e: EpochReport| {
        seen.push(e.train_loss);
        ControlFlow::Continue(())
    };
    let a = train_cancellable(
        TrainingSet::Comparative(&set),
        &cfg,
        &device,
        &mut progress,
        &never,
    )?;
    assert_eq!(a.report.device, "cpu");
    assert_eq!(seen.len(), 4);
    assert!(seen[3] < seen[0], "loss did not fall: {seen:?}");
    let acc = a.report.last().and_then(|e| e.val_accuracy).unwrap_or(0.0);
    assert!(acc > 0.7, "validation accuracy {acc}");
    // candle's `conv2d` trains the same: the epoch losses agree. (Not the weights: Adam turns
    // the gemms' other summation order in near-zero gradients into whole steps, so a dead
    // unit's bias drifts; `cnn::tests` holds the model's gradients equal batch by batch.)
    let mut composed = cfg.clone();
    composed.cnn.fused_cpu = false;
    let b = train(TrainingSet::Comparative(&set), &composed, &mut quiet())?;
    close(&losses_of(&a), &losses_of(&b), 1e-3, "epoch loss")?;
    let dir = tempfile::tempdir().map_err(|e| fail(e.to_string()))?;
    let path = dir.path().join("cnn");
    a.save(&path)?;
    let loaded = artifact::load_on(&path, &device)?;
    assert_eq!(
        loaded.meta.report.as_ref().map(|r| r.device.as_str()),
        Some("cpu")
    );
    let model = |m: &Model| -> Result<RewardEnsemble> {
        m.as_reward()
            .cloned()
            .ok_or_else(|| fail("not a reward model".into()))
    };
    let (ma, ml) = (model(&a.model)?, model(&loaded.model)?);
    assert!(ml.device().is_cpu());
    let ra = predict::predict_rewards(&ma, &set.steps, 50)?;
    let rl = predict::predict_rewards(&ml, &set.steps, 50)?;
    assert_eq!(ra, rl);
    Ok(())
}
