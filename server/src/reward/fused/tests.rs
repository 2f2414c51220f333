//! The fused MLP kernels against candle's autograd and optimiser.

use super::*;
use crate::reward::losses;
use crate::reward::mlp::RewardMlp;
use crate::reward::model::{Params, build_fresh};
use crate::reward::nn::FastRng;
use candle_core::Device;
use candle_nn::Optimizer;

fn small_cfg(activation: Activation) -> MlpConfig {
    MlpConfig {
        hidden: vec![16, 12],
        activation,
        leaky_slope: 0.05,
        output_tanh: true,
        fused_cpu: true,
    }
}

fn rows(n: usize, d: usize, seed: u64) -> Vec<f32> {
    let mut rng = FastRng::new(seed);
    (0..n * d)
        .map(|_| (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32 * 4.0 - 2.0)
        .collect()
}

fn candle_net(cfg: &MlpConfig, d: usize) -> (RewardMlp, Params) {
    build_fresh(11, &Device::Cpu, |vb| RewardMlp::new(vb, cfg, d)).expect("net")
}

/// Candle's Bradley–Terry loss on the fused trainer's row layout.
fn candle_loss(net: &RewardMlp, x: &[f32], d: usize, seg: usize, labels: &[[f32; 2]]) -> Tensor {
    let b = labels.len();
    let xt = Tensor::from_slice(x, (2 * b * seg, d), &Device::Cpu).expect("x");
    // Rows per pair: segment 0, then segment 1.
    let pairs = net
        .forward(&xt)
        .and_then(|r| Ok(r.reshape((b, 2, seg))?.sum(2)?))
        .expect("scores");
    let flat: Vec<f32> = labels.iter().flatten().copied().collect();
    let target = Tensor::from_vec(flat, (b, 2), &Device::Cpu).expect("target");
    losses::bradley_terry(&pairs, &target).expect("loss")
}

/// Asserts `a` (fused) is `b` (candle) to `tol` relative to `b`'s largest magnitude.
pub(super) fn close(a: &[f32], b: &[f32], tol: f32, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = b.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: fused {x} vs candle {y}"
        );
    }
}

const LABELS: [[f32; 2]; 5] = [[1.0, 0.0], [0.0, 1.0], [0.5, 0.5], [0.7, 0.3], [1.0, 0.0]];
/// Long enough segments that each thread's pairs span several micro-chunks.
const LONG_LABELS: [[f32; 2]; 10] = [
    [1.0, 0.0],
    [0.0, 1.0],
    [0.5, 0.5],
    [0.7, 0.3],
    [1.0, 0.0],
    [0.0, 1.0],
    [0.5, 0.5],
    [1.0, 0.0],
    [0.2, 0.8],
    [0.0, 1.0],
];

#[test]
fn fused_gradients_match_candle_autograd() {
    for act in [Activation::LeakyRelu, Activation::Relu] {
        let (d, seg) = (5, 300);
        assert!(MICRO_ROWS / (2 * seg) < LONG_LABELS.len() / 2);
        let cfg = small_cfg(act);
        let (net, params) = candle_net(&cfg, d);
        let x = rows(2 * LONG_LABELS.len() * seg, d, 3);
        let loss = candle_loss(&net, &x, d, seg, &LONG_LABELS);
        let grads = loss.backward().expect("backward");
        let vars = params.named_vars().expect("vars");
        let fused =
            FusedMlp::from_tensors(&params.tensors().expect("t"), "", &cfg, d).expect("fused");
        let mut tr = FusedTrainer::new(fused, 1e-3, 0.0);
        let (floss, fgrads) = tr.grads_bradley_terry(&x, seg, &LONG_LABELS);
        let closs = loss.to_scalar::<f32>().expect("scalar") as f64;
        assert!((floss - closs).abs() < 1e-5, "loss {floss} vs {closs}");
        for (li, name) in ["l0", "l1", "head"].iter().enumerate() {
            for (p, got) in [("weight", &fgrads[li].0), ("bias", &fgrads[li].1)] {
                let var = &vars[&format!("{name}.{p}")];
                let want = grads
                    .get(var)
                    .expect("grad")
                    .flatten_all()
                    .and_then(|t| t.to_vec1::<f32>());
                // Bias gradients sum thousands of rows of both signs; the head's is a
                // near-cancelling sum that candle accumulates in f32 (here in f64), so
                // the bound is absolute (relative to the 1e-3 floor of `close`).
                let tol = match (*name, p) {
                    ("head", "bias") => 0.1,
                    (_, "bias") => 1e-3,
                    _ => 1e-4,
                };
                close(
                    got,
                    &want.expect("vec"),
                    tol,
                    &format!("{act:?} {name}.{p}"),
                );
            }
        }
    }
}

#[test]
fn fused_adamw_steps_match_candle() {
    let (d, seg) = (5, 4);
    let cfg = small_cfg(Activation::LeakyRelu);
    let (net, params) = candle_net(&cfg, d);
    let fused = FusedMlp::from_tensors(&params.tensors().expect("t"), "", &cfg, d).expect("fused");
    let (lr, wd) = (1e-2, 0.1);
    let mut tr = FusedTrainer::new(fused, lr, wd);
    let mut opt = candle_nn::AdamW::new(
        params.vars().expect("vars"),
        candle_nn::ParamsAdamW {
            lr,
            weight_decay: wd,
            ..Default::default()
        },
    )
    .expect("adamw");
    for step in 0..3 {
        let x = rows(2 * LABELS.len() * seg, d, 10 + step);
        let loss = candle_loss(&net, &x, d, seg, &LABELS);
        opt.backward_step(&loss).expect("step");
        tr.step_bradley_terry(&x, seg, &LABELS).expect("fused step");
    }
    let after = params.tensors().expect("t");
    let want = FusedMlp::from_tensors(&after, "", &cfg, d).expect("fused");
    for (a, b) in tr.net.layers.iter().zip(&want.layers) {
        close(&a.w, &b.w, 1e-4, "weight");
        close(&a.b, &b.b, 1e-4, "bias");
    }
}

#[test]
fn fused_predict_matches_candle_forward_and_store_writes_back() {
    let d = 7;
    let cfg = small_cfg(Activation::LeakyRelu);
    let (net, params) = candle_net(&cfg, d);
    let n = 3000; // more than one prediction chunk, and not a multiple of it
    let x = rows(n, d, 5);
    let want = net
        .forward(&Tensor::from_slice(&x, (n, d), &Device::Cpu).expect("x"))
        .and_then(|t| Ok(t.to_vec1::<f32>()?))
        .expect("forward");
    let mut fused =
        FusedMlp::from_tensors(&params.tensors().expect("t"), "", &cfg, d).expect("fused");
    let mut got = vec![0f32; n];
    fused.predict(&x, &mut got);
    close(&got, &want, 1e-5, "reward");
    fused.layers[0].b[0] += 1.0;
    fused
        .store(&params.named_vars().expect("vars"), &cfg)
        .expect("store");
    let back = FusedMlp::from_tensors(&params.tensors().expect("t"), "", &cfg, d).expect("fused");
    assert_eq!(back.layers[0].b, fused.layers[0].b);
}
