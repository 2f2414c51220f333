//! Learning tests on small synthetic data with known answers, artifact round trips and the
//! transformer's relabelling windows.

use std::ops::ControlFlow;

use candle_core::{Device, Tensor};

use super::config::{CnnConfig, ConvLayer, ModelKind, TrainConfig};
use super::data::*;
use super::error::{Result, RewardError};
use super::model::{InputSpec, Model, RewardEnsemble, RewardNet, StepIndex};
use super::nn::FastRng;
use super::predict::{self, ObsChunk, Relabeler};
use super::train::{EpochReport, Trained, TrainingSet, train};
use super::transformer::PtBatch;
use super::{artifact, losses};

pub(super) fn uniform(rng: &mut FastRng) -> f32 {
    (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32
}

/// Like [`random_steps`], but observation 0 is a slowly varying AR(1) process, as states are
/// along real trajectories.
pub(super) fn smooth_steps(n: usize, obs_dim: usize, act_dim: usize, seed: u64) -> Steps {
    let mut s = random_steps(n, obs_dim, act_dim, seed);
    if let Observations::Vector { data, dim } = &mut s.obs {
        let mut rng = FastRng::new(seed ^ 99);
        let mut x = 0f32;
        for t in 0..n {
            x = 0.9 * x + 0.45 * (uniform(&mut rng) * 2.0 - 1.0);
            data[t * *dim] = x;
        }
    }
    s
}

pub(super) fn random_steps(n: usize, obs_dim: usize, act_dim: usize, seed: u64) -> Steps {
    let mut rng = FastRng::new(seed);
    let obs = (0..n * obs_dim)
        .map(|_| uniform(&mut rng) * 2.0 - 1.0)
        .collect();
    let act = (0..n * act_dim)
        .map(|_| uniform(&mut rng) * 2.0 - 1.0)
        .collect();
    Steps::vector(obs, obs_dim, act, act_dim).expect("valid steps")
}

/// Pairs labelled by the summed observation dimension 0 (ties when nearly equal).
pub(super) fn planted_pairs(steps: Steps, seg_len: usize, n_pairs: usize, seed: u64) -> PairSet {
    let Observations::Vector { data, dim } = &steps.obs else {
        unreachable!()
    };
    let ret = |s: usize| -> f32 { (s..s + seg_len).map(|t| data[t * dim]).sum() };
    let mut rng = FastRng::new(seed);
    let span = (steps.len() - seg_len) as u64;
    let pairs = (0..n_pairs)
        .map(|_| {
            let a = (rng.next_u64() % span) as usize;
            let b = (rng.next_u64() % span) as usize;
            let d = ret(a) - ret(b);
            let label = if d.abs() < 0.05 {
                [0.5, 0.5]
            } else if d > 0.0 {
                [1.0, 0.0]
            } else {
                [0.0, 1.0]
            };
            Pair {
                start0: a,
                start1: b,
                label,
            }
        })
        .collect();
    PairSet {
        steps,
        seg_len,
        pairs,
    }
}

pub(super) fn quiet() -> impl FnMut(EpochReport) -> ControlFlow<()> {
    |_| ControlFlow::Continue(())
}

fn final_report(t: &Trained) -> &EpochReport {
    t.report.last().expect("at least one epoch")
}

fn obs_column(steps: &Steps, col: usize) -> Vec<f32> {
    let Observations::Vector { data, dim } = &steps.obs else {
        unreachable!()
    };
    data.chunks(*dim).map(|r| r[col]).collect()
}

#[test]
fn mlp_ensemble_learns_a_one_dimension_preference() -> Result<()> {
    let set = planted_pairs(random_steps(3000, 4, 2, 1), 10, 400, 2);
    let mut cfg = TrainConfig::for_kind(ModelKind::Mlp);
    cfg.mlp.hidden = vec![64, 64, 64];
    cfg.epochs = 15;
    cfg.lr = 1e-3;
    let mut seen = Vec::new();
    let trained = train(TrainingSet::Comparative(&set), &cfg, &mut |r| {
        seen.push(r.epoch);
        ControlFlow::Continue(())
    })?;
    assert_eq!(seen, (1..=15).collect::<Vec<_>>());
    let last = final_report(&trained);
    let acc = last.val_accuracy_decisive.unwrap_or(0.0);
    assert!(acc > 0.95, "held-out accuracy {acc}");
    assert_eq!(trained.report.val_count, 80);
    assert_eq!(trained.report.train_count, 320);
    // The learned step reward increases with the planted dimension.
    let model = trained.model.as_reward().expect("reward model");
    assert_eq!(model.len(), 3);
    let r = predict::predict_rewards(model, &set.steps, 1000)?;
    let corr = predict::pearson(&r, &obs_column(&set.steps, 0)).unwrap_or(0.0);
    assert!(corr > 0.9, "pearson {corr}");
    Ok(())
}

/// D4RL-like scales: dimension 0 around 500 (± 1), the others around −40 ± 20. Without input
/// standardisation the tanh head saturates and the same run does not learn the preference.
#[test]
fn inputs_are_standardised_and_the_saved_model_takes_raw_inputs() -> Result<()> {
    let mut steps = random_steps(3000, 4, 2, 1);
    if let Observations::Vector { data, .. } = &mut steps.obs {
        for (i, v) in data.iter_mut().enumerate() {
            *v = if i % 4 == 0 {
                500.0 + *v
            } else {
                -40.0 + 20.0 * *v
            };
        }
    }
    let set = planted_pairs(steps, 10, 400, 2);
    let mut cfg = TrainConfig::for_kind(ModelKind::Mlp);
    cfg.mlp.hidden = vec![64, 64, 64];
    cfg.epochs = 15;
    cfg.lr = 1e-3;
    let trained = train(TrainingSet::Comparative(&set), &cfg, &mut quiet())?;
    let acc = final_report(&trained).val_accuracy_decisive.unwrap_or(0.0);
    assert!(acc > 0.9, "held-out accuracy with standardisation {acc}");
    // The frozen model reads raw observations: its rewards still follow dimension 0.
    let model = trained.model.as_reward().expect("reward model");
    let r = predict::predict_rewards(model, &set.steps, 1000)?;
    let corr = predict::pearson(&r, &obs_column(&set.steps, 0)).unwrap_or(0.0);
    assert!(corr > 0.9, "pearson on raw inputs {corr}");
    cfg.normalize_inputs = false;
    let raw = train(TrainingSet::Comparative(&set), &cfg, &mut quiet())?;
    let raw_acc = final_report(&raw).val_accuracy_decisive.unwrap_or(0.0);
    eprintln!("held-out accuracy: {acc:.3} standardised, {raw_acc:.3} raw");
    assert!(raw_acc < 0.6, "without standardisation {raw_acc}");
    Ok(())
}

pub(super) fn small_transformer(cfg: &mut TrainConfig) {
    cfg.transformer.embd_dim = 32;
    cfg.transformer.n_head = 2;
    cfg.transformer.ff_dim = 64;
    cfg.transformer.pref_attn_dim = 16;
    cfg.transformer.max_positions = 64;
}

#[test]
fn transformer_learns_a_one_dimension_preference() -> Result<()> {
    // Observation 0 varies smoothly along the trajectory, as states do; the transformer's
    // inductive bias is for such data (with i.i.d. steps it needs many more labels).
    let mut steps = smooth_steps(3000, 4, 2, 3);
    let timeouts: Vec<bool> = (0..3000).map(|i| (i + 1) % 50 == 0).collect();
    steps = steps.with_episode_ends(&[], &timeouts)?;
    let set = planted_pairs(steps, 10, 1000, 4);
    let mut cfg = TrainConfig::for_kind(ModelKind::Transformer);
    small_transformer(&mut cfg);
    cfg.epochs = 10;
    cfg.lr = 1e-3;
    cfg.batch_size = 32;
    let trained = train(TrainingSet::Comparative(&set), &cfg, &mut quiet())?;
    let acc = final_report(&trained).val_accuracy_decisive.unwrap_or(0.0);
    assert!(acc > 0.95, "held-out accuracy {acc}");
    Ok(())
}

pub(super) fn image_steps(n: usize, side: usize, seed: u64) -> (Steps, Vec<f32>) {
    let mut rng = FastRng::new(seed);
    let mut data = Vec::with_capacity(n * side * side);
    let mut brightness = Vec::with_capacity(n);
    for _ in 0..n {
        let b = uniform(&mut rng);
        brightness.push(b);
        for _ in 0..side * side {
            let v = (b * 200.0 + uniform(&mut rng) * 55.0).clamp(0.0, 255.0);
            data.push(v as u8);
        }
    }
    (
        Steps::images(data, 1, side, side, vec![], 0).expect("valid"),
        brightness,
    )
}

/// `n_pairs` random pairs of `seg_len`-step windows of [`image_steps`] frames, the brighter one
/// preferred.
pub(super) fn brightness_pairs(
    (steps, bright): (Steps, Vec<f32>),
    seg_len: usize,
    n_pairs: usize,
    seed: u64,
) -> PairSet {
    let mut rng = FastRng::new(seed);
    let span = (bright.len() - seg_len) as u64;
    let pairs = (0..n_pairs)
        .map(|_| {
            let a = (rng.next_u64() % span) as usize;
            let b = (rng.next_u64() % span) as usize;
            let ra: f32 = bright[a..a + seg_len].iter().sum();
            let rb: f32 = bright[b..b + seg_len].iter().sum();
            Pair {
                start0: a,
                start1: b,
                label: if ra > rb { [1.0, 0.0] } else { [0.0, 1.0] },
            }
        })
        .collect();
    PairSet {
        steps,
        seg_len,
        pairs,
    }
}

#[test]
fn cnn_learns_brightness_on_16x16_images() -> Result<()> {
    let seg = 4;
    let set = brightness_pairs(image_steps(1500, 16, 5), seg, 600, 6);
    let mut cfg = TrainConfig::for_kind(ModelKind::Cnn);
    // The Nature-DQN kernels need at least 36x36 pixels; tiny frames get a smaller trunk.
    cfg.cnn = CnnConfig {
        convs: vec![
            ConvLayer {
                channels: 8,
                kernel: 4,
                stride: 2,
            },
            ConvLayer {
                channels: 16,
                kernel: 3,
                stride: 1,
            },
        ],
        hidden: vec![64, 64],
        ..CnnConfig::default()
    };
    cfg.ensemble_size = 1;
    cfg.epochs = 5;
    cfg.lr = 1e-3;
    cfg.batch_size = 32;
    let trained = train(TrainingSet::Comparative(&set), &cfg, &mut quiet())?;
    let acc = final_report(&trained).val_accuracy_decisive.unwrap_or(0.0);
    assert!(acc > 0.95, "held-out accuracy {acc}");
    Ok(())
}

#[test]
fn evaluative_rbrl_learns_planted_ratings() -> Result<()> {
    let steps = random_steps(3000, 3, 1, 7);
    let seg = 10;
    let col = obs_column(&steps, 0);
    let mut rng = FastRng::new(8);
    let ratings: Vec<Rating> = (0..300)
        .map(|_| {
            let s = (rng.next_u64() % (3000 - seg as u64)) as usize;
            let m: f32 = col[s..s + seg].iter().sum::<f32>() / seg as f32;
            let class = if m < -0.1 {
                0
            } else if m < 0.1 {
                1
            } else {
                2
            };
            Rating { start: s, class }
        })
        .collect();
    let set = RatingSet {
        steps,
        seg_len: seg,
        n_classes: 3,
        ratings,
    };
    let mut cfg = TrainConfig::for_kind(ModelKind::Mlp);
    cfg.mlp.hidden = vec![64, 64, 64];
    cfg.epochs = 20;
    cfg.lr = 1e-3;
    cfg.ensemble_size = 1;
    let trained = train(TrainingSet::Evaluative(&set), &cfg, &mut quiet())?;
    let acc = final_report(&trained).val_accuracy.unwrap_or(0.0);
    assert!(acc > 0.9, "pairwise order agreement {acc}");
    Ok(())
}

#[test]
fn attribute_learner_recovers_planted_attributes() -> Result<()> {
    let steps = random_steps(3000, 3, 1, 9);
    let seg = 10;
    let c0 = obs_column(&steps, 0);
    let c1 = obs_column(&steps, 1);
    let mean = |c: &[f32], s: usize| c[s..s + seg].iter().sum::<f32>() / seg as f32;
    let cmp = |a: f32, b: f32| if a > b { [1.0, 0.0] } else { [0.0, 1.0] };
    let mut rng = FastRng::new(10);
    let pairs = (0..300)
        .map(|_| {
            let a = (rng.next_u64() % (3000 - seg as u64)) as usize;
            let b = (rng.next_u64() % (3000 - seg as u64)) as usize;
            AttributePair {
                start0: a,
                start1: b,
                labels: vec![
                    cmp(mean(&c0, a), mean(&c0, b)),
                    cmp(mean(&c1, a), mean(&c1, b)),
                ],
            }
        })
        .collect();
    let set = AttributeSet {
        steps,
        seg_len: seg,
        attributes: vec!["speed".into(), "height".into()],
        pairs,
        // Corner targets: "much of one attribute, little of the other" and so on.
        targets: vec![
            vec![1.0, 0.0],
            vec![0.0, 1.0],
            vec![1.0, 1.0],
            vec![0.0, 0.0],
        ],
    };
    let mut cfg = TrainConfig::for_kind(ModelKind::Mlp);
    cfg.mlp.hidden = vec![64, 64, 64];
    cfg.attribute.zeta_hidden = vec![64, 64];
    cfg.epochs = 20;
    cfg.attribute.zeta_epochs = 15;
    cfg.attribute.targets_per_pair = 4;
    cfg.lr = 1e-3;
    cfg.ensemble_size = 1;
    let trained = train(TrainingSet::Attribute(&set), &cfg, &mut quiet())?;
    let zeta_acc = trained
        .report
        .epochs
        .iter()
        .rfind(|r| r.stage == "attribute_strength")
        .and_then(|r| r.val_accuracy)
        .unwrap_or(0.0);
    assert!(zeta_acc > 0.9, "attribute strength accuracy {zeta_acc}");
    let reward_acc = final_report(&trained).val_accuracy.unwrap_or(0.0);
    assert!(
        reward_acc > 0.85,
        "conditioned reward vs pseudo-labels {reward_acc}"
    );
    // Targeting "high speed, low height" rewards steps with large obs0 and small obs1.
    let Model::Attribute(m) = &trained.model else {
        panic!("attribute model")
    };
    let r = predict::predict_rewards_conditioned(m, &set.steps, &[1.0, 0.0], 512)?;
    let want: Vec<f32> = c0.iter().zip(&c1).map(|(a, b)| a - b).collect();
    let corr = predict::pearson(&r, &want).unwrap_or(0.0);
    assert!(corr > 0.7, "pearson {corr}");

    // Per-step targets: the same rewards as one target for all, step by step.
    let n = set.steps.len();
    let same: Vec<f32> = (0..n).flat_map(|_| [1.0, 0.0]).collect();
    let per = predict::predict_rewards_per_target(m, &set.steps, &same, 700)?;
    for (a, b) in per.iter().zip(&r) {
        assert!((a - b).abs() < 1e-5, "{a} vs {b}");
    }
    let mixed: Vec<f32> = (0..n)
        .flat_map(|t| if t % 2 == 0 { [1.0, 0.0] } else { [0.0, 1.0] })
        .collect();
    let other = predict::predict_rewards_conditioned(m, &set.steps, &[0.0, 1.0], 512)?;
    let per = predict::predict_rewards_per_target(m, &set.steps, &mixed, 700)?;
    for t in 0..n {
        let want = if t % 2 == 0 { r[t] } else { other[t] };
        assert!((per[t] - want).abs() < 1e-5, "step {t}");
    }
    assert!(predict::predict_rewards_per_target(m, &set.steps, &same[2..], 700).is_err());

    // Strengths: constant within an episode, ζ's episode mean normalized, and they order
    // episodes as their mean obs0 does (the planted speed).
    let mut steps = set.steps.clone();
    steps.episode_ends = (0..n).map(|t| t % 500 == 499).collect();
    let st = predict::attribute_strengths(m, &steps, 256)?;
    assert_eq!(st.len(), n * 2);
    for e in 0..6 {
        let first = &st[e * 1000..e * 1000 + 2];
        assert!(st[e * 1000..(e + 1) * 1000].chunks(2).all(|c| c == first));
        assert!(first.iter().all(|v| (0.0..=1.0).contains(v)), "{first:?}");
    }
    let ep_mean = |e: usize| c0[e * 500..(e + 1) * 500].iter().sum::<f32>();
    let by_strength: Vec<f32> = (0..6).map(|e| st[e * 1000]).collect();
    let by_truth: Vec<f32> = (0..6).map(ep_mean).collect();
    let corr = predict::pearson(&by_strength, &by_truth).unwrap_or(0.0);
    assert!(corr > 0.7, "episode strengths vs mean obs0: {corr}");
    Ok(())
}

#[test]
fn keypoint_predictor_learns_the_nearest_key_state() -> Result<()> {
    // Each segment walks x from 0 to 1 with a constant c; keys at steps 5 and 14, so the
    // target is (x_5, c) before the midpoint and (x_14, c) after.
    let (len, n_seg) = (20usize, 120usize);
    let mut rng = FastRng::new(11);
    let mut obs = Vec::new();
    for _ in 0..n_seg {
        let c = uniform(&mut rng) * 2.0 - 1.0;
        for t in 0..len {
            obs.extend_from_slice(&[t as f32 / (len - 1) as f32, c]);
        }
    }
    let steps = Steps::vector(obs, 2, vec![], 0)?;
    let segments = (0..n_seg)
        .map(|i| KeypointSegment {
            start: i * len,
            len,
            keys: vec![5, 14],
        })
        .collect();
    let set = KeypointSet { steps, segments };
    let mut cfg = TrainConfig::for_kind(ModelKind::Mlp);
    cfg.mlp.hidden = vec![64, 64];
    cfg.epochs = 60;
    cfg.lr = 3e-3;
    cfg.batch_size = 8;
    let trained = train(TrainingSet::Keypoint(&set), &cfg, &mut quiet())?;
    let mse = final_report(&trained).val_loss.unwrap_or(1.0);
    assert!(
        mse < 0.01,
        "validation mse {mse} (predicting the mean gives about 0.2)"
    );
    Ok(())
}

#[test]
fn saliency_predictor_learns_box_masks() -> Result<()> {
    let (side, n) = (16usize, 160usize);
    let mut rng = FastRng::new(12);
    let mut data = Vec::with_capacity(n * 3 * side * side);
    let mut frames = Vec::new();
    for f in 0..n {
        let x0 = (rng.next_u64() % (side as u64 - 4)) as usize;
        let y0 = (rng.next_u64() % (side as u64 - 4)) as usize;
        for _c in 0..3 {
            for y in 0..side {
                for x in 0..side {
                    let inside = (x0..x0 + 4).contains(&x) && (y0..y0 + 4).contains(&y);
                    let base = if inside { 200.0 } else { 30.0 };
                    data.push((base + uniform(&mut rng) * 40.0) as u8);
                }
            }
        }
        frames.push(VisualFrame {
            step: f,
            boxes: vec![BoxPx {
                x_min: x0 as f32,
                y_min: y0 as f32,
                x_max: (x0 + 4) as f32,
                y_max: (y0 + 4) as f32,
            }],
        });
    }
    let set = VisualSet {
        steps: Steps::images(data, 3, side, side, vec![], 0)?,
        frames,
    };
    let mut cfg = TrainConfig::for_kind(ModelKind::Cnn);
    cfg.saliency.channels = 8;
    cfg.epochs = 15;
    cfg.lr = 3e-3;
    cfg.batch_size = 16;
    let trained = train(TrainingSet::Visual(&set), &cfg, &mut quiet())?;
    let iou = final_report(&trained).val_accuracy.unwrap_or(0.0);
    assert!(iou > 0.7, "validation IoU {iou}");
    let Model::Saliency(m) = &trained.model else {
        panic!("saliency model")
    };
    let Observations::Image { data, .. } = &set.steps.obs else {
        unreachable!()
    };
    let map = predict::predict_saliency(m, &data[..3 * side * side], side, side)?;
    assert_eq!(map.len(), side * side);
    assert!(map.iter().all(|v| (0.0..=1.0).contains(v)));
    Ok(())
}

#[test]
fn cancelling_from_the_callback_stops_training() {
    let set = planted_pairs(random_steps(500, 2, 1, 13), 5, 40, 14);
    let mut cfg = TrainConfig::for_kind(ModelKind::Mlp);
    cfg.epochs = 50;
    cfg.mlp.hidden = vec![16];
    let mut calls = 0;
    let r = train(TrainingSet::Comparative(&set), &cfg, &mut |_| {
        calls += 1;
        ControlFlow::Break(())
    });
    assert!(matches!(r, Err(RewardError::Cancelled)));
    assert_eq!(calls, 1);
}

#[test]
fn same_seed_same_run_other_seed_other_run() -> Result<()> {
    let set = planted_pairs(random_steps(500, 2, 1, 15), 5, 60, 16);
    let mut cfg = TrainConfig::for_kind(ModelKind::Transformer);
    small_transformer(&mut cfg);
    cfg.epochs = 2;
    let a = train(TrainingSet::Comparative(&set), &cfg, &mut quiet())?;
    let b = train(TrainingSet::Comparative(&set), &cfg, &mut quiet())?;
    let loss = |t: &Trained| {
        t.report
            .epochs
            .iter()
            .map(|e| e.train_loss)
            .collect::<Vec<_>>()
    };
    assert_eq!(loss(&a), loss(&b));
    cfg.seed = 1;
    let c = train(TrainingSet::Comparative(&set), &cfg, &mut quiet())?;
    assert_ne!(loss(&a), loss(&c));
    Ok(())
}

fn rewards(model: &Model, steps: &Steps) -> Result<Vec<f32>> {
    predict::predict_rewards(model.as_reward().expect("reward model"), steps, 37)
}

#[test]
fn artifacts_round_trip_to_identical_predictions() -> Result<()> {
    let dir = std::env::temp_dir().join(format!("reward-artifact-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut steps = random_steps(400, 3, 2, 17);
    let timeouts: Vec<bool> = (0..400).map(|i| (i + 1) % 60 == 0).collect();
    steps = steps.with_episode_ends(&[], &timeouts)?;
    let set = planted_pairs(steps, 8, 40, 18);
    for kind in [ModelKind::Mlp, ModelKind::Transformer] {
        let mut cfg = TrainConfig::for_kind(kind);
        small_transformer(&mut cfg);
        cfg.mlp.hidden = vec![32, 32];
        cfg.epochs = 2;
        let trained = train(TrainingSet::Comparative(&set), &cfg, &mut quiet())?;
        let target = dir.join(kind.as_str());
        trained.save(&target)?;
        // Saving again over an existing model replaces it atomically.
        trained.save(&target)?;
        let loaded = artifact::load(&target)?;
        assert_eq!(loaded.meta.kind, kind);
        assert_eq!(loaded.meta.report.as_ref().map(|r| r.epochs.len()), Some(2));
        assert_eq!(
            rewards(&trained.model, &set.steps)?,
            rewards(&loaded.model, &set.steps)?
        );
    }
    // Keypoint and saliency models too.
    let kp = KeypointSet {
        steps: random_steps(40, 2, 0, 19),
        segments: vec![KeypointSegment {
            start: 0,
            len: 40,
            keys: vec![3, 30],
        }],
    };
    let mut cfg = TrainConfig::for_kind(ModelKind::Mlp);
    cfg.epochs = 1;
    cfg.mlp.hidden = vec![8];
    cfg.val_fraction = 0.0;
    let t = train(TrainingSet::Keypoint(&kp), &cfg, &mut quiet())?;
    t.save(&dir.join("kp"))?;
    let Model::Keypoint(a) = &t.model else {
        panic!()
    };
    let Model::Keypoint(b) = &artifact::load(&dir.join("kp"))?.model else {
        panic!()
    };
    let Observations::Vector { data, .. } = &kp.steps.obs else {
        unreachable!()
    };
    assert_eq!(
        predict::predict_keypoints(a, data, 7)?,
        predict::predict_keypoints(b, data, 7)?
    );

    // Damaged artifacts are clear errors.
    let mlp_dir = dir.join("mlp");
    let w = mlp_dir.join(artifact::WEIGHTS_FILE);
    let bytes = std::fs::read(&w).map_err(|e| RewardError::Data(e.to_string()))?;
    std::fs::write(&w, &bytes[..bytes.len() / 2]).map_err(|e| RewardError::Data(e.to_string()))?;
    let err = artifact::load(&mlp_dir)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("truncated"), "{err}");
    std::fs::remove_file(&w).map_err(|e| RewardError::Data(e.to_string()))?;
    let err = artifact::load(&mlp_dir)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("missing model.safetensors"), "{err}");
    let c = dir.join("transformer").join(artifact::CONFIG_FILE);
    let text = std::fs::read(&c).map_err(|e| RewardError::Data(e.to_string()))?;
    std::fs::write(&c, &text[..text.len() / 3]).map_err(|e| RewardError::Data(e.to_string()))?;
    let err = artifact::load(&dir.join("transformer"))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("config.json"), "{err}");
    assert!(artifact::load(&dir.join("nothing-here")).is_err());
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}

fn random_transformer(n_layer: usize, window: usize) -> Result<RewardEnsemble> {
    let mut cfg = TrainConfig::for_kind(ModelKind::Transformer);
    small_transformer(&mut cfg);
    cfg.transformer.n_layer = n_layer;
    cfg.transformer.window = Some(window);
    RewardEnsemble::new(
        &cfg,
        InputSpec {
            obs: ObsSpec::Vector { dim: 3 },
            act_dim: 2,
            cond_dim: 0,
            seg_len: window,
        },
        &Device::Cpu,
    )
}

#[test]
fn transformer_relabel_windows_never_cross_an_episode_end() -> Result<()> {
    let n = 60;
    let h = 8;
    let ends: Vec<bool> = (0..n).map(|i| i == 24 || i == 40).collect();
    let base = random_steps(n, 3, 2, 20).with_episode_ends(&ends, &[])?;
    for n_layer in [1, 2] {
        let model = random_transformer(n_layer, h)?;
        let r0 = predict::predict_rewards(&model, &base, 16)?;
        // Changing the first episode leaves every step of the later episodes unchanged.
        let mut changed = base.clone();
        if let Observations::Vector { data, .. } = &mut changed.obs {
            for v in &mut data[..25 * 3] {
                *v += 3.0;
            }
        }
        let r1 = predict::predict_rewards(&model, &changed, 16)?;
        for t in 25..n {
            assert!(
                (r0[t] - r1[t]).abs() < 1e-5,
                "layer {n_layer}: step {t} moved"
            );
        }
        assert!((0..25).any(|t| (r0[t] - r1[t]).abs() > 1e-4));
        // A step more than H-1 steps back is outside the window.
        let mut far = base.clone();
        if let Observations::Vector { data, .. } = &mut far.obs {
            data[3 * 3] += 5.0;
        }
        let r2 = predict::predict_rewards(&model, &far, 16)?;
        for t in 3 + h..25 {
            assert!(
                (r0[t] - r2[t]).abs() < 1e-5,
                "layer {n_layer}: step {t} saw step 3"
            );
        }
        assert!((r0[3 + h - 1] - r2[3 + h - 1]).abs() > 1e-6);
    }
    Ok(())
}

#[test]
fn banded_relabel_equals_one_window_per_step_and_streams() -> Result<()> {
    let n = 50;
    let h = 6;
    let ends: Vec<bool> = (0..n).map(|i| i == 17).collect();
    let steps = random_steps(n, 3, 2, 21).with_episode_ends(&[], &ends)?;
    let model = random_transformer(1, h)?;
    let banded = predict::predict_rewards(&model, &steps, 64)?;
    // Reference: every window evaluated separately.
    let RewardNet::Transformer(m) = model.member(0) else {
        panic!()
    };
    let Observations::Vector { data, .. } = &steps.obs else {
        unreachable!()
    };
    let idx = StepIndex::new(&steps);
    let windows = predict::windows_rewards(
        m,
        data,
        &steps.act,
        &idx.timesteps,
        &idx.episodes,
        0,
        3,
        2,
        h,
    )?;
    for t in 0..n {
        assert!(
            (banded[t] - windows[t]).abs() < 1e-4,
            "step {t}: {} vs {}",
            banded[t],
            windows[t]
        );
    }
    // And both are the last r_t of the segment model's own forward pass over that window
    // (relabeling computes the reward column of the preference layer alone).
    for t in [h - 1, 12, 40] {
        let lo = t + 1 - h;
        let batch = PtBatch {
            obs: Tensor::from_slice(&data[lo * 3..(t + 1) * 3], (1, h, 3), &Device::Cpu)?,
            act: Tensor::from_slice(&steps.act[lo * 2..(t + 1) * 2], (1, h, 2), &Device::Cpu)?,
            pos: idx.timesteps[lo..=t].to_vec(),
            episode: None,
            valid: None,
        };
        let (r, _) = m.forward(&batch, None)?;
        let last = r.squeeze(0)?.to_vec1::<f32>()?[h - 1];
        assert!(
            (last - banded[t]).abs() < 1e-4,
            "step {t}: {last} vs {}",
            banded[t]
        );
    }
    // Pushing the same data in uneven chunks gives the same rewards.
    let mut rel = Relabeler::new(&model, 5)?;
    let mut out = Vec::new();
    let mut lo = 0;
    for size in [3usize, 11, 1, 20, 15] {
        let hi = (lo + size).min(n);
        rel.push(
            ObsChunk::Vector(&data[lo * 3..hi * 3]),
            &steps.act[lo * 2..hi * 2],
            &steps.episode_ends[lo..hi],
            &mut out,
        )?;
        lo = hi;
    }
    assert_eq!(out.len(), n);
    for t in 0..n {
        assert!((out[t] - banded[t]).abs() < 1e-4, "step {t}");
    }
    Ok(())
}

#[test]
fn transformer_score_is_the_weighted_sum_and_gradients_reach_the_embeddings() -> Result<()> {
    // End-to-end finite-difference check through embeddings, the causal block, the custom
    // layer norm and the preference attention (all must be differentiable).
    let set = planted_pairs(random_steps(200, 3, 2, 22), 6, 4, 23);
    let model = random_transformer(1, 6)?;
    let idx = StepIndex::new(&set.steps);
    let starts: Vec<usize> = set
        .pairs
        .iter()
        .flat_map(|p| [p.start0, p.start1])
        .collect();
    let labels = Tensor::new(
        &[[1.0f32, 0.0], [0.0, 1.0], [0.5, 0.5], [1.0, 0.0]],
        &Device::Cpu,
    )?;
    let loss_of = |m: &RewardEnsemble| -> Result<Tensor> {
        let s = m.member_scores(0, &set.steps, &idx, &starts, None, None)?;
        losses::bradley_terry(&s.reshape((4, 2))?, &labels)
    };
    let vars = model.member_vars(0)?;
    let loss = loss_of(&model)?;
    let grads = loss.backward()?;
    let mut checked = 0;
    for var in vars.iter().filter(|v| v.elem_count() > 1).take(6) {
        let g = grads
            .get(var.as_tensor())
            .ok_or_else(|| RewardError::Data("no grad".into()))?;
        let g0 = g.flatten_all()?.to_vec1::<f32>()?[0];
        let orig = var.as_tensor().flatten_all()?.to_vec1::<f32>()?;
        let eps = 1e-2f32;
        let eval = |delta: f32| -> Result<f32> {
            let mut v = orig.clone();
            v[0] += delta;
            var.set(&Tensor::from_vec(v, var.shape(), &Device::Cpu)?)?;
            Ok(loss_of(&model)?.to_scalar::<f32>()?)
        };
        let num = (eval(eps)? - eval(-eps)?) / (2.0 * eps);
        var.set(&Tensor::from_vec(orig, var.shape(), &Device::Cpu)?)?;
        assert!(
            (num - g0).abs() < 2e-3 + 0.05 * num.abs(),
            "numeric {num} vs autodiff {g0}"
        );
        checked += 1;
    }
    assert_eq!(checked, 6);
    // Score = Σ_t w_t r_t with weights summing to one per segment.
    let RewardNet::Transformer(m) = model.member(0) else {
        panic!()
    };
    let batch = super::model::pt_batch(&set.steps, &idx, &starts, 6, &Device::Cpu)?;
    let (r, w) = m.forward(&batch, None)?;
    let wsum = w.sum(1)?.to_vec1::<f32>()?;
    assert!(wsum.iter().all(|s| (s - 1.0).abs() < 1e-5));
    let direct = (r * w)?.sum(1)?.to_vec1::<f32>()?;
    let scores = model
        .member_scores(0, &set.steps, &idx, &starts, None, None)?
        .to_vec1::<f32>()?;
    assert_eq!(direct, scores);
    Ok(())
}
