//! The fused CNN against candle's autograd and optimiser on the same parameters.

use super::*;
use crate::reward::cnn::RewardCnn;
use crate::reward::config::{Activation, ConvLayer};
use crate::reward::fused::tests::close;
use crate::reward::losses;
use crate::reward::model::{Params, build_fresh};
use crate::reward::nn::FastRng;
use candle_core::Device;
use candle_nn::Optimizer;

const IMAGE: (usize, usize, usize) = (2, 13, 12);
const SEG: usize = 3;
const LABELS: [[f32; 2]; 5] = [[1.0, 0.0], [0.0, 1.0], [0.5, 0.5], [0.7, 0.3], [1.0, 0.0]];

fn small_cfg(output_tanh: bool, activation: Activation) -> CnnConfig {
    CnnConfig {
        convs: vec![
            ConvLayer {
                channels: 3,
                kernel: 4,
                stride: 2,
            },
            ConvLayer {
                channels: 4,
                kernel: 3,
                stride: 1,
            },
        ],
        hidden: vec![8, 6],
        activation,
        leaky_slope: 0.05,
        output_tanh,
        fused_cpu: true,
    }
}

fn frames(n: usize, seed: u64) -> Vec<u8> {
    let mut rng = FastRng::new(seed);
    let size = IMAGE.0 * IMAGE.1 * IMAGE.2;
    (0..n * size)
        .map(|_| (rng.next_u64() >> 56) as u8)
        .collect()
}

fn candle_net(cfg: &CnnConfig) -> (RewardCnn, Params) {
    build_fresh(7, &Device::Cpu, |vb| RewardCnn::new(vb, cfg, IMAGE)).expect("net")
}

/// Images `[N, C, H, W]` of the frames starting at each start, in [0, 1].
fn images(data: &[u8], starts: &[usize], len: usize) -> Tensor {
    let size = IMAGE.0 * IMAGE.1 * IMAGE.2;
    let x: Vec<f32> = starts
        .iter()
        .flat_map(|&s| data[s * size..(s + len) * size].iter())
        .map(|&b| b as f32 / 255.0)
        .collect();
    let n = starts.len() * len;
    Tensor::from_vec(x, (n, IMAGE.0, IMAGE.1, IMAGE.2), &Device::Cpu).expect("x")
}

fn candle_loss(net: &RewardCnn, data: &[u8], starts: &[[usize; 2]], labels: &[[f32; 2]]) -> Tensor {
    let b = labels.len();
    let flat: Vec<usize> = starts.iter().flatten().copied().collect();
    let pairs = net
        .forward(&images(data, &flat, SEG))
        .and_then(|r| Ok(r.reshape((b, 2, SEG))?.sum(2)?))
        .expect("scores");
    let y: Vec<f32> = labels.iter().flatten().copied().collect();
    let target = Tensor::from_vec(y, (b, 2), &Device::Cpu).expect("target");
    losses::bradley_terry(&pairs, &target).expect("loss")
}

fn pair_starts(n: usize) -> Vec<[usize; 2]> {
    (0..n).map(|p| [3 * p, 3 * p + 17]).collect()
}

fn names(cfg: &CnnConfig) -> Vec<String> {
    (0..cfg.convs.len())
        .map(|i| format!("conv{i}"))
        .chain((0..cfg.hidden.len()).map(|i| format!("l{i}")))
        .chain(["head".to_string()])
        .collect()
}

#[test]
fn fused_cnn_gradients_match_candle_autograd_on_short_and_long_segments() {
    for (tanh, act) in [
        (false, Activation::LeakyRelu),
        (true, Activation::LeakyRelu),
        (false, Activation::Relu),
    ] {
        let cfg = small_cfg(tanh, act);
        let (net, params) = candle_net(&cfg);
        let data = frames(40, 3);
        let starts = pair_starts(LABELS.len());
        let loss = candle_loss(&net, &data, &starts, &LABELS);
        let grads = loss.backward().expect("backward");
        let vars = params.named_vars().expect("vars");
        let closs = loss.to_scalar::<f32>().expect("scalar") as f64;
        // 7 frames per chunk: two pairs' worth of frames never fit, and one 3-frame segment
        // splits over chunks only on the long path (micro < 2·SEG).
        for micro in [MICRO_FRAMES, 7, 2] {
            let fused =
                FusedCnn::from_tensors(&params.tensors().expect("t"), &cfg, IMAGE).expect("fused");
            let mut tr = FusedCnnTrainer::new(fused, 1e-3, 0.0);
            // The defaults, then one pair per chunk, then segments split over chunks.
            (tr.micro, tr.whole_pair) = (
                micro,
                if micro == MICRO_FRAMES {
                    WHOLE_PAIR_FRAMES
                } else {
                    micro
                },
            );
            let floss = tr
                .loss_and_grads(&data, &starts, SEG, &LABELS)
                .expect("grads");
            assert!((floss - closs).abs() < 1e-5, "loss {floss} vs {closs}");
            let w0 = &tr.workers[0];
            let fgrads: Vec<_> = w0.grads.iter().chain(&w0.mlp.grads).collect();
            for (name, g) in names(&cfg).iter().zip(fgrads) {
                for (p, got) in [("weight", &g.0), ("bias", &g.1)] {
                    let want = grads
                        .get(&vars[&format!("{name}.{p}")])
                        .expect("grad")
                        .flatten_all()
                        .and_then(|t| t.to_vec1::<f32>())
                        .expect("vec");
                    close(
                        got,
                        &want,
                        1e-3,
                        &format!("tanh {tanh} {act:?} micro {micro} {name}.{p}"),
                    );
                }
            }
        }
    }
}

#[test]
fn fused_cnn_adamw_steps_match_candle() {
    // With a linear head, a bias whose units never change sign gets the same gradient from
    // both segments of a pair (equal lengths), which cancels to round-off; Adam then scales
    // round-off up to a full step. The tanh head makes each frame's gradient its own.
    let cfg = small_cfg(true, Activation::LeakyRelu);
    let (net, params) = candle_net(&cfg);
    let fused = FusedCnn::from_tensors(&params.tensors().expect("t"), &cfg, IMAGE).expect("fused");
    let (lr, wd) = (1e-2, 0.1);
    let mut tr = FusedCnnTrainer::new(fused, lr, wd);
    let mut opt = candle_nn::AdamW::new(
        params.vars().expect("vars"),
        candle_nn::ParamsAdamW {
            lr,
            weight_decay: wd,
            ..Default::default()
        },
    )
    .expect("adamw");
    let starts = pair_starts(LABELS.len());
    for step in 0..3 {
        let data = frames(40, 10 + step);
        opt.backward_step(&candle_loss(&net, &data, &starts, &LABELS))
            .expect("step");
        tr.step_bradley_terry(&data, &starts, SEG, &LABELS)
            .expect("fused step");
    }
    let want = FusedCnn::from_tensors(&params.tensors().expect("t"), &cfg, IMAGE).expect("fused");
    for (a, b) in tr.net.convs.iter().zip(&want.convs) {
        close(&a.w, &b.w, 1e-4, "conv weight");
        close(&a.b, &b.b, 1e-4, "conv bias");
    }
    for (a, b) in tr.net.trunk.layers.iter().zip(&want.trunk.layers) {
        close(&a.w, &b.w, 1e-4, "weight");
        close(&a.b, &b.b, 1e-4, "bias");
    }
}

#[test]
fn fused_cnn_predictions_match_candle_forward_and_store_writes_back() {
    let cfg = small_cfg(true, Activation::LeakyRelu);
    let (net, params) = candle_net(&cfg);
    let n = 2 * MICRO_FRAMES + 5; // several chunks, the last one partial
    let data = frames(n, 5);
    let want = net
        .forward(&images(&data, &[0], n))
        .and_then(|t| Ok(t.to_vec1::<f32>()?))
        .expect("forward");
    let mut fused =
        FusedCnn::from_tensors(&params.tensors().expect("t"), &cfg, IMAGE).expect("fused");
    let mut got = vec![0f32; n];
    fused.predict(&data, &mut got).expect("predict");
    close(&got, &want, 1e-5, "reward");
    let len = MICRO_FRAMES + 3; // a segment spanning two chunks
    let scores = fused.segment_scores(&data, &[0, 50], len).expect("scores");
    for (&s, start) in scores.iter().zip([0, 50]) {
        let sum: f32 = want[start..start + len].iter().sum();
        assert!(
            (s - sum).abs() < 1e-4 * len as f32,
            "segment {start}: {s} vs {sum}"
        );
    }
    assert!(fused.segment_scores(&data, &[n - 2], len).is_err());
    assert!(fused.predict(&data[1..], &mut got).is_err());
    fused.convs[0].b[0] += 1.0;
    fused
        .store(&params.named_vars().expect("vars"), &cfg)
        .expect("store");
    let back = FusedCnn::from_tensors(&params.tensors().expect("t"), &cfg, IMAGE).expect("fused");
    assert_eq!(back.convs[0].b, fused.convs[0].b);
}
