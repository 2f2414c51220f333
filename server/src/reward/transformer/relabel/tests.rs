//! The fused relabel kernel against the per-window candle pass (one forward per step).

use candle_core::{Device, Tensor};

use super::super::super::config::{ModelKind, TrainConfig};
use super::super::super::data::Observations;
use super::super::super::error::Result;
use super::super::super::model::{InputSpec, RewardEnsemble, RewardNet, StepIndex};
use super::super::super::nn::FastRng;
use super::super::super::predict::{self, ObsChunk, Relabeler};
use super::super::super::tests::{random_steps, small_transformer, uniform};
use super::FusedRelabel;
use crate::reward::data::ObsSpec;

/// A one-layer transformer with every weight drawn at random (the relative-position table
/// starts at zero, which would hide its indexing).
fn random_model(
    window: usize,
    act_dim: usize,
    tweak: impl Fn(&mut TrainConfig),
) -> Result<RewardEnsemble> {
    let mut cfg = TrainConfig::for_kind(ModelKind::Transformer);
    small_transformer(&mut cfg);
    cfg.transformer.window = Some(window);
    tweak(&mut cfg);
    let model = RewardEnsemble::new(
        &cfg,
        InputSpec {
            obs: ObsSpec::Vector { dim: 3 },
            act_dim,
            cond_dim: 0,
            seg_len: window,
        },
        &Device::Cpu,
    )?;
    let mut rng = FastRng::new(41);
    for var in model.member_vars(0)? {
        let n = var.elem_count();
        let v: Vec<f32> = (0..n)
            .map(|_| (uniform(&mut rng) * 2.0 - 1.0) * 0.3)
            .collect();
        var.set(&Tensor::from_vec(v, var.shape(), &Device::Cpu)?)?;
    }
    Ok(model)
}

#[track_caller]
fn check(model: &RewardEnsemble, window: usize, act_dim: usize, what: &str) -> Result<()> {
    let n = 90;
    // Episodes of 30, 1, 25 and 34 steps: longer than the position table in the last
    // (timesteps clamp), one of a single step, ends inside pushes and at their edges.
    let ends: Vec<bool> = (0..n).map(|i| [29, 30, 55].contains(&i)).collect();
    let steps = random_steps(n, 3, act_dim, 7).with_episode_ends(&ends, &[])?;
    let RewardNet::Transformer(m) = model.member(0) else {
        panic!("a transformer")
    };
    let Observations::Vector { data, .. } = &steps.obs else {
        unreachable!()
    };
    let idx = StepIndex::new(&steps);
    let want = predict::windows_rewards(
        m,
        data,
        &steps.act,
        &idx.timesteps,
        &idx.episodes,
        0,
        3,
        act_dim,
        window,
    )?;
    let mut kernel = FusedRelabel::new(m, window)?.expect("one layer on the CPU");
    let mut got = Vec::new();
    let mut lo = 0;
    for size in [1usize, 13, 16, 2, 40, 30] {
        let hi = (lo + size).min(n);
        got.extend(kernel.push(
            &data[lo * 3..hi * 3],
            &steps.act[lo * act_dim..hi * act_dim],
            &steps.episode_ends[lo..hi],
            hi - lo,
        )?);
        lo = hi;
    }
    assert_eq!(got.len(), n);
    for t in 0..n {
        assert!(
            (got[t] - want[t]).abs() < 1e-4 * want[t].abs().max(1.0),
            "{what}: step {t}: {} vs {}",
            got[t],
            want[t]
        );
    }
    // The Relabeler takes the kernel, and its batches give the same rewards.
    let mut rel = Relabeler::new(model, 7)?;
    let mut out = Vec::new();
    rel.push(
        ObsChunk::Vector(data),
        &steps.act,
        &steps.episode_ends,
        &mut out,
    )?;
    for t in 0..n {
        assert!((out[t] - got[t]).abs() < 1e-5, "{what}: relabeler step {t}");
    }
    Ok(())
}

#[test]
fn fused_transformer_relabel_equals_every_window() -> Result<()> {
    for window in [1, 6, 12] {
        check(&random_model(window, 2, |_| {})?, window, 2, "plain")?;
    }
    let model = random_model(8, 2, |c| {
        c.transformer.max_positions = 20;
        c.transformer.reward_tanh = true;
    })?;
    check(&model, 8, 2, "clamped positions, tanh")?;
    let model = random_model(8, 2, |c| c.transformer.relative_bias = false)?;
    check(&model, 8, 2, "no relative bias")?;
    let model = random_model(5, 0, |_| {})?;
    check(&model, 5, 0, "no actions")?;
    Ok(())
}

#[test]
fn the_kernel_is_for_one_layer_fused_models_only() -> Result<()> {
    let two = random_model(6, 2, |c| c.transformer.n_layer = 2)?;
    let composed = random_model(6, 2, |c| c.transformer.fused_cpu = false)?;
    for model in [two, composed] {
        let RewardNet::Transformer(m) = model.member(0) else {
            panic!("a transformer")
        };
        assert!(FusedRelabel::new(m, 6)?.is_none());
    }
    Ok(())
}

#[test]
fn the_polynomial_exp_is_within_a_few_ulp_of_libm() {
    let mut worst = 0f32;
    for i in 0..=870_000 {
        let x = -(i as f32) * 1e-4;
        let (a, b) = (super::exp_neg(x), x.exp());
        worst = worst.max((a - b).abs() / b);
    }
    assert!(worst < 4e-7, "relative error {worst}");
    assert_eq!(super::exp_neg(0.0), 1.0);
    assert!(super::exp_neg(-1e4) < 1e-37);
}
