//! The speed benchmark of the issue: a paper-sized workload (1600 training pairs of 200 steps,
//! obs 17, act 6 — D4RL MuJoCo sizes), timing one MLP-ensemble epoch, one transformer epoch,
//! and relabelling 1M transitions with each. Meant for release builds (`unirlhf bench`);
//! threads are candle's (RAYON_NUM_THREADS or all cores). On a GPU (`--device cuda`) the same
//! workload runs as candle graphs there (the fused kernels are CPU-only).

use std::ops::ControlFlow;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use candle_core::Device;

use serde::{Deserialize, Serialize};

use super::config::{ModelKind, TrainConfig};
use super::data::{Pair, PairSet, Steps};
use super::error::{Result, data_err};
use super::model::Model;
use super::nn::FastRng;
use super::predict::predict_rewards;
use super::train::{TrainingSet, train_cancellable};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BenchConfig {
    /// Labelled pairs in all; `val_fraction` of them are held out. The default times training
    /// alone (1600 pairs, no validation), as the PyTorch reference does.
    pub pairs: usize,
    pub val_fraction: f64,
    pub seg_len: usize,
    pub obs_dim: usize,
    pub act_dim: usize,
    /// Steps in the synthetic dataset the segments are drawn from.
    pub dataset_steps: usize,
    pub episode_len: usize,
    pub relabel_steps: usize,
    /// Transformer relabelling can be timed on fewer steps (throughput is per step).
    pub relabel_steps_transformer: usize,
    pub relabel_batch: usize,
    pub mlp_epochs: usize,
    pub transformer_epochs: usize,
    pub skip_transformer: bool,
    pub skip_mlp: bool,
    /// Also time the MLP (and the CNN) on candle's own ops instead of the fused kernels.
    pub candle_baseline: bool,
    /// Pairs of the CNN workload (#19: 40-step segments of 84x84x1 uint8 frames drawn from
    /// 20k steps, ensemble of 3); 0 skips it.
    pub cnn_pairs: usize,
}

impl Default for BenchConfig {
    fn default() -> Self {
        Self {
            pairs: 1600,
            val_fraction: 0.0,
            seg_len: 200,
            obs_dim: 17,
            act_dim: 6,
            dataset_steps: 1_000_000,
            episode_len: 1000,
            relabel_steps: 1_000_000,
            relabel_steps_transformer: 1_000_000,
            relabel_batch: 4096,
            mlp_epochs: 1,
            transformer_epochs: 1,
            skip_transformer: false,
            skip_mlp: false,
            candle_baseline: false,
            cnn_pairs: 0,
        }
    }
}

/// The CNN workload's shapes (PyTorch reference: `scripts/bench_pytorch.py --cnn`).
const CNN_STEPS: usize = 20_000;
const CNN_SEG: usize = 40;
const CNN_SIDE: usize = 84;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BenchReport {
    pub threads: usize,
    /// Where it trained and relabelled (`cpu`, `cuda:0`).
    pub device: String,
    pub train_pairs: usize,
    pub mlp_epoch_s: Option<f64>,
    pub mlp_relabel_tps: Option<f64>,
    /// The same MLP epoch and relabelling on candle's autograd graph (`--candle-baseline`).
    pub mlp_candle_epoch_s: Option<f64>,
    pub mlp_candle_relabel_tps: Option<f64>,
    pub transformer_epoch_s: Option<f64>,
    pub transformer_relabel_tps: Option<f64>,
    /// One CNN epoch on `cnn_pairs` pairs (fused convolutions), and on candle's `conv2d`.
    pub cnn_epoch_s: Option<f64>,
    pub cnn_candle_epoch_s: Option<f64>,
    pub cnn_relabel_tps: Option<f64>,
}

/// Random frames with a moving blob (so the CNN sees structure), `[N, 1, 84, 84]`.
fn cnn_synthetic(pairs: usize) -> Result<PairSet> {
    let mut rng = FastRng::new(11);
    let side = CNN_SIDE;
    let mut data = vec![0u8; CNN_STEPS * side * side];
    for (t, frame) in data.chunks_exact_mut(side * side).enumerate() {
        let (cx, cy) = ((t * 3) % side, (t * 7 / 5) % side);
        for (i, px) in frame.iter_mut().enumerate() {
            let (x, y) = (i % side, i / side);
            let near = x.abs_diff(cx) < 6 && y.abs_diff(cy) < 6;
            *px = if near {
                255
            } else {
                (rng.next_u64() % 32) as u8
            };
        }
    }
    let act = vec![0.0f32; CNN_STEPS];
    let steps = Steps::images(data, 1, side, side, act, 1)?;
    let span = (CNN_STEPS - CNN_SEG) as u64;
    let pairs = (0..pairs)
        .map(|i| Pair {
            start0: (rng.next_u64() % span) as usize,
            start1: (rng.next_u64() % span) as usize,
            label: if i % 2 == 0 { [1.0, 0.0] } else { [0.0, 1.0] },
        })
        .collect();
    Ok(PairSet {
        steps,
        seg_len: CNN_SEG,
        pairs,
    })
}

fn synthetic(cfg: &BenchConfig) -> Result<PairSet> {
    let mut rng = FastRng::new(42);
    let mut unif = move || (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0;
    let n = cfg.dataset_steps.max(cfg.seg_len + 1);
    let obs: Vec<f32> = (0..n * cfg.obs_dim).map(|_| unif()).collect();
    let act: Vec<f32> = (0..n * cfg.act_dim).map(|_| unif()).collect();
    let timeouts: Vec<bool> = (0..n)
        .map(|i| (i + 1) % cfg.episode_len.max(1) == 0)
        .collect();
    let steps =
        Steps::vector(obs, cfg.obs_dim, act, cfg.act_dim)?.with_episode_ends(&[], &timeouts)?;
    let span = (n - cfg.seg_len) as u64;
    let mut r2 = FastRng::new(7);
    let pairs = (0..cfg.pairs)
        .map(|_| {
            let a = (r2.next_u64() % span) as usize;
            let b = (r2.next_u64() % span) as usize;
            let label = match r2.next_u64() % 3 {
                0 => [1.0, 0.0],
                1 => [0.0, 1.0],
                _ => [0.5, 0.5],
            };
            Pair {
                start0: a,
                start1: b,
                label,
            }
        })
        .collect();
    Ok(PairSet {
        steps,
        seg_len: cfg.seg_len,
        pairs,
    })
}

fn relabel_tps(model: &Model, steps: &Steps, n: usize, batch: usize) -> Result<f64> {
    let reward = model
        .as_reward()
        .ok_or_else(|| data_err("not a reward model"))?;
    let n = n.min(steps.len());
    let sub = Steps {
        obs: match &steps.obs {
            super::data::Observations::Vector { data, dim } => super::data::Observations::Vector {
                data: data[..n * dim].to_vec(),
                dim: *dim,
            },
            other => other.clone(),
        },
        act: steps.act[..n * steps.act_dim].to_vec(),
        act_dim: steps.act_dim,
        episode_ends: steps
            .episode_ends
            .get(..n)
            .map_or_else(Vec::new, <[bool]>::to_vec),
    };
    let t = Instant::now();
    let r = predict_rewards(reward, &sub, batch)?;
    let s = t.elapsed().as_secs_f64();
    if r.len() != n {
        return Err(data_err("relabel returned the wrong number of rewards"));
    }
    Ok(n as f64 / s)
}

/// Run the benchmark on `device`; `log` receives one line per finished measurement.
pub fn run(cfg: &BenchConfig, device: &Device, log: &mut dyn FnMut(&str)) -> Result<BenchReport> {
    let set = synthetic(cfg)?;
    let threads = candle_core::utils::get_num_threads();
    let device_name = super::device::name(device);
    let train_pairs =
        set.pairs.len() - (set.pairs.len() as f64 * cfg.val_fraction).round() as usize;
    log(&format!(
        "workload: {train_pairs} training pairs x 2 segments x {} steps, obs {}, act {}; {threads} threads, device {device_name}",
        cfg.seg_len, cfg.obs_dim, cfg.act_dim
    ));
    let never = AtomicBool::new(false);
    let epoch_time = |set: &PairSet,
                      kind: ModelKind,
                      fused: bool,
                      epochs: usize,
                      log: &mut dyn FnMut(&str)|
     -> Result<(f64, Model)> {
        let mut tc = TrainConfig::for_kind(kind);
        tc.mlp.fused_cpu = fused;
        tc.cnn.fused_cpu = fused;
        tc.epochs = epochs.max(1);
        tc.val_fraction = cfg.val_fraction;
        let mut times = Vec::new();
        let mut last = 0.0;
        let mut progress = |r: super::train::EpochReport| {
            times.push(r.elapsed_s - last);
            last = r.elapsed_s;
            ControlFlow::Continue(())
        };
        let trained = train_cancellable(
            TrainingSet::Comparative(set),
            &tc,
            device,
            &mut progress,
            &never,
        )?;
        let best = times.iter().copied().fold(f64::INFINITY, f64::min);
        let path = match kind {
            _ if !device.is_cpu() => " (candle graph on the GPU)",
            ModelKind::Mlp if fused => " (fused CPU kernels)",
            ModelKind::Mlp => " (candle autograd graph)",
            ModelKind::Cnn if fused => " (fused convolutions)",
            ModelKind::Cnn => " (candle conv2d)",
            _ => "",
        };
        log(&format!(
            "{}{path}: {best:.2} s per epoch (ensemble of {}), epochs {times:?}",
            kind.as_str(),
            tc.ensemble_size
        ));
        Ok((best, trained.model))
    };
    let (mut mlp_epoch_s, mut mlp_relabel_tps) = (None, None);
    let (mut mlp_candle_epoch_s, mut mlp_candle_relabel_tps) = (None, None);
    if !cfg.skip_mlp {
        let (s, mlp) = epoch_time(&set, ModelKind::Mlp, true, cfg.mlp_epochs, log)?;
        let tps = relabel_tps(&mlp, &set.steps, cfg.relabel_steps, cfg.relabel_batch)?;
        log(&format!("mlp relabel (fused): {tps:.0} transitions/s"));
        (mlp_epoch_s, mlp_relabel_tps) = (Some(s), Some(tps));
        if cfg.candle_baseline {
            let (s, m) = epoch_time(&set, ModelKind::Mlp, false, cfg.mlp_epochs, log)?;
            let tps = relabel_tps(&m, &set.steps, cfg.relabel_steps, cfg.relabel_batch)?;
            log(&format!(
                "mlp relabel (candle graph): {tps:.0} transitions/s"
            ));
            (mlp_candle_epoch_s, mlp_candle_relabel_tps) = (Some(s), Some(tps));
        }
    }
    let (mut transformer_epoch_s, mut transformer_relabel_tps) = (None, None);
    if !cfg.skip_transformer {
        let (s, pt) = epoch_time(
            &set,
            ModelKind::Transformer,
            true,
            cfg.transformer_epochs,
            log,
        )?;
        transformer_epoch_s = Some(s);
        let tps = relabel_tps(
            &pt,
            &set.steps,
            cfg.relabel_steps_transformer,
            cfg.relabel_batch.min(512),
        )?;
        log(&format!("transformer relabel: {tps:.0} transitions/s"));
        transformer_relabel_tps = Some(tps);
    }
    let (mut cnn_epoch_s, mut cnn_candle_epoch_s, mut cnn_relabel_tps) = (None, None, None);
    if cfg.cnn_pairs > 0 {
        let images = cnn_synthetic(cfg.cnn_pairs)?;
        log(&format!(
            "cnn workload: {} pairs x 2 segments x {CNN_SEG} frames of {CNN_SIDE}x{CNN_SIDE}x1 from {CNN_STEPS} steps",
            cfg.cnn_pairs
        ));
        let (s, cnn) = epoch_time(&images, ModelKind::Cnn, true, 1, log)?;
        cnn_epoch_s = Some(s);
        let tps = relabel_tps(&cnn, &images.steps, CNN_STEPS, 256)?;
        log(&format!("cnn relabel: {tps:.0} frames/s"));
        cnn_relabel_tps = Some(tps);
        if cfg.candle_baseline {
            let (s, _) = epoch_time(&images, ModelKind::Cnn, false, 1, log)?;
            cnn_candle_epoch_s = Some(s);
        }
    }
    Ok(BenchReport {
        threads,
        device: device_name,
        train_pairs,
        mlp_epoch_s,
        mlp_relabel_tps,
        mlp_candle_epoch_s,
        mlp_candle_relabel_tps,
        transformer_epoch_s,
        transformer_relabel_tps,
        cnn_epoch_s,
        cnn_candle_epoch_s,
        cnn_relabel_tps,
    })
}
