//! Fused CPU kernels for the MLP reward model: forward, Bradley–Terry backward and AdamW
//! without candle's op-by-op graph.
//!
//! Why: a profile of a candle MLP-ensemble epoch showed about a fifth of the time in the matrix
//! products and the rest in full-size elementwise temporaries, allocator page faults and thread
//! barriers between ops. This runs the same network (the parameters `l{i}.weight`, `l{i}.bias`,
//! `head.*` of [`super::mlp::RewardMlp`], the same loss and candle's AdamW update) as one gemm
//! per layer and direction with the bias folded into the product, activation derivatives
//! applied in place, and buffers kept across batches. Rows are split across threads by whole
//! segments, so each thread runs the whole stack on its share without barriers, and the weight
//! gradients are reduced once per batch. The tests check it against candle's autograd.

use std::collections::HashMap;

use candle_core::{Tensor, Var};
use gemm::{Parallelism, gemm};
use rayon::prelude::*;

use super::config::{Activation, MlpConfig};
use super::error::{Result, config_err, data_err};

/// One affine layer, weight row-major `[out, in]` as in candle's `Linear`.
#[derive(Clone, Debug)]
pub struct Dense {
    pub in_dim: usize,
    pub out_dim: usize,
    pub w: Vec<f32>,
    pub b: Vec<f32>,
}

/// The MLP as plain arrays: hidden layers with the activation, then a one-output head.
#[derive(Clone, Debug)]
pub struct FusedMlp {
    pub layers: Vec<Dense>,
    /// Leaky-ReLU slope (0 for ReLU).
    pub slope: f32,
    pub output_tanh: bool,
}

fn tensor_vec(t: &Tensor) -> Result<Vec<f32>> {
    Ok(t.flatten_all()?.to_vec1::<f32>()?)
}

impl FusedMlp {
    /// The layer names in parameter order.
    fn names(cfg: &MlpConfig) -> Vec<String> {
        (0..cfg.hidden.len())
            .map(|i| format!("l{i}"))
            .chain(std::iter::once("head".to_string()))
            .collect()
    }

    /// Copy the parameters named `{prefix}l0.weight` … `{prefix}head.bias` out of `tensors`.
    pub fn from_tensors(
        tensors: &HashMap<String, Tensor>,
        prefix: &str,
        cfg: &MlpConfig,
        in_dim: usize,
    ) -> Result<Self> {
        let mut layers = Vec::new();
        let mut d = in_dim;
        let dims: Vec<usize> = cfg.hidden.iter().copied().chain([1]).collect();
        for (name, &out) in Self::names(cfg).iter().zip(&dims) {
            let get = |p: &str| {
                tensors
                    .get(&format!("{prefix}{name}.{p}"))
                    .ok_or_else(|| config_err(format!("model has no tensor {prefix}{name}.{p}")))
            };
            let w = tensor_vec(get("weight")?)?;
            let b = tensor_vec(get("bias")?)?;
            if w.len() != out * d || b.len() != out {
                return Err(config_err(format!("tensor {prefix}{name} has the wrong shape")));
            }
            layers.push(Dense {
                in_dim: d,
                out_dim: out,
                w,
                b,
            });
            d = out;
        }
        Ok(Self {
            layers,
            slope: match cfg.activation {
                Activation::Relu => 0.0,
                Activation::LeakyRelu => cfg.leaky_slope as f32,
            },
            output_tanh: cfg.output_tanh,
        })
    }

    /// Write the parameters back into candle variables named as in [`Self::from_tensors`].
    pub fn store(&self, vars: &HashMap<String, Var>, cfg: &MlpConfig) -> Result<()> {
        for (name, l) in Self::names(cfg).iter().zip(&self.layers) {
            for (p, data, shape) in [
                ("weight", &l.w, vec![l.out_dim, l.in_dim]),
                ("bias", &l.b, vec![l.out_dim]),
            ] {
                let var = vars
                    .get(&format!("{name}.{p}"))
                    .ok_or_else(|| config_err(format!("model has no variable {name}.{p}")))?;
                var.set(&Tensor::from_slice(data, shape, var.device())?)?;
            }
        }
        Ok(())
    }

    pub fn in_dim(&self) -> usize {
        self.layers.first().map_or(0, |l| l.in_dim)
    }

    fn widest(&self) -> usize {
        self.layers.iter().map(|l| l.out_dim).max().unwrap_or(1)
    }

    /// Step rewards of `rows` rows of `x` (`[rows, in_dim]`) into `out`, on this thread.
    /// `scratch` is resized as needed and can be reused across calls.
    pub fn forward_into(&self, x: &[f32], out: &mut [f32], scratch: &mut Vec<f32>) {
        let rows = out.len();
        let w = self.widest();
        scratch.resize(2 * rows * w, 0.0);
        let (a, b) = scratch.split_at_mut(rows * w);
        let (mut cur, mut next) = (a, b);
        let n_hidden = self.layers.len() - 1;
        for (i, l) in self.layers[..n_hidden].iter().enumerate() {
            let input: &[f32] = if i == 0 { x } else { &cur[..rows * l.in_dim] };
            let dst = &mut next[..rows * l.out_dim];
            affine(l, input, rows, dst);
            leaky_inplace(dst, self.slope);
            std::mem::swap(&mut cur, &mut next);
        }
        let head = &self.layers[n_hidden];
        let input: &[f32] = if n_hidden == 0 {
            x
        } else {
            &cur[..rows * head.in_dim]
        };
        affine(head, input, rows, out);
        if self.output_tanh {
            out.iter_mut().for_each(|v| *v = v.tanh());
        }
    }

    /// Step rewards for `x` (`[n, in_dim]`), rows split across the rayon pool.
    pub fn predict(&self, x: &[f32], out: &mut [f32]) {
        let d = self.in_dim();
        // Chunks small enough that a layer's activations stay in cache.
        const CHUNK: usize = 1024;
        out.par_chunks_mut(CHUNK)
            .zip(x.par_chunks(CHUNK * d))
            .for_each_init(Vec::new, |scratch, (o, xi)| self.forward_into(xi, o, scratch));
    }
}

/// `dst[rows, out] = input[rows, in] · Wᵀ + b` on this thread.
fn affine(l: &Dense, input: &[f32], rows: usize, dst: &mut [f32]) {
    debug_assert_eq!(input.len(), rows * l.in_dim);
    debug_assert_eq!(dst.len(), rows * l.out_dim);
    for row in dst.chunks_exact_mut(l.out_dim) {
        row.copy_from_slice(&l.b);
    }
    // SAFETY: the slices hold exactly rows×in, out×in and rows×out elements with the strides
    // given (row-major input and dst, Wᵀ read through W's row-major layout).
    unsafe {
        gemm(
            rows,
            l.out_dim,
            l.in_dim,
            dst.as_mut_ptr(),
            1,
            l.out_dim as isize,
            true,
            input.as_ptr(),
            1,
            l.in_dim as isize,
            l.w.as_ptr(),
            l.in_dim as isize,
            1,
            1.0,
            1.0,
            false,
            false,
            false,
            Parallelism::None,
        );
    }
}

fn leaky_inplace(v: &mut [f32], slope: f32) {
    for x in v.iter_mut() {
        if *x < 0.0 {
            *x *= slope;
        }
    }
}

/// Multiply a gradient by the activation's derivative, read from the activation's output
/// (positive exactly where the input was, for any slope ≥ 0).
fn leaky_grad_inplace(g: &mut [f32], h: &[f32], slope: f32) {
    for (gi, &hi) in g.iter_mut().zip(h) {
        if hi <= 0.0 {
            *gi *= slope;
        }
    }
}

/// Per-thread buffers: the activations of its rows and its share of the gradients.
struct Worker {
    acts: Vec<Vec<f32>>,
    r: Vec<f32>,
    g_a: Vec<f32>,
    g_b: Vec<f32>,
    grads: Vec<(Vec<f32>, Vec<f32>)>,
}

impl Worker {
    fn new(net: &FusedMlp) -> Self {
        Self {
            acts: vec![Vec::new(); net.layers.len() - 1],
            r: Vec::new(),
            g_a: Vec::new(),
            g_b: Vec::new(),
            grads: net
                .layers
                .iter()
                .map(|l| (vec![0.0; l.w.len()], vec![0.0; l.b.len()]))
                .collect(),
        }
    }

    /// Forward over `rows` rows, keeping the activations; step rewards in `self.r`.
    fn forward(&mut self, net: &FusedMlp, x: &[f32], rows: usize) {
        let n_hidden = net.layers.len() - 1;
        for i in 0..n_hidden {
            let l = &net.layers[i];
            let (before, after) = self.acts.split_at_mut(i);
            let dst = &mut after[0];
            dst.resize(rows * l.out_dim, 0.0);
            let input: &[f32] = if i == 0 { x } else { &before[i - 1] };
            affine(l, input, rows, dst);
            leaky_inplace(dst, net.slope);
        }
        self.r.resize(rows, 0.0);
        let head = &net.layers[n_hidden];
        let input: &[f32] = if n_hidden == 0 { x } else { &self.acts[n_hidden - 1] };
        affine(head, input, rows, &mut self.r);
        if net.output_tanh {
            self.r.iter_mut().for_each(|v| *v = v.tanh());
        }
    }

    /// Backward from `d_score[s]` (gradient of the loss w.r.t. segment `s`'s score, segments
    /// of `seg_len` rows) into `self.grads` (overwritten).
    fn backward(&mut self, net: &FusedMlp, x: &[f32], d_score: &[f32], seg_len: usize) {
        let rows = self.r.len();
        let n_hidden = net.layers.len() - 1;
        // dL/d(head output) per row.
        let mut g_out = std::mem::take(&mut self.g_b);
        g_out.clear();
        for (s, &ds) in d_score.iter().enumerate() {
            for &r in &self.r[s * seg_len..(s + 1) * seg_len] {
                g_out.push(if net.output_tanh { ds * (1.0 - r * r) } else { ds });
            }
        }
        let head = &net.layers[n_hidden];
        let h_in: &[f32] = if n_hidden == 0 { x } else { &self.acts[n_hidden - 1] };
        weight_grad(&g_out, h_in, rows, 1, head.in_dim, &mut self.grads[n_hidden]);
        if n_hidden == 0 {
            self.g_b = g_out;
            return;
        }
        // dZ of the last hidden layer: outer product with the head weights, times the
        // activation's derivative.
        let h = head.in_dim;
        let mut g = std::mem::take(&mut self.g_a);
        g.resize(rows * h, 0.0);
        for (n, row) in g.chunks_exact_mut(h).enumerate() {
            let gn = g_out[n];
            for (v, &w) in row.iter_mut().zip(&head.w) {
                *v = gn * w;
            }
        }
        leaky_grad_inplace(&mut g, &self.acts[n_hidden - 1], net.slope);
        let mut spare = g_out;
        for i in (0..n_hidden).rev() {
            let l = &net.layers[i];
            let input: &[f32] = if i == 0 { x } else { &self.acts[i - 1] };
            weight_grad(&g, input, rows, l.out_dim, l.in_dim, &mut self.grads[i]);
            if i == 0 {
                break;
            }
            spare.resize(rows * l.in_dim, 0.0);
            // SAFETY: g is rows×out, W is out×in, spare is rows×in, all row-major.
            unsafe {
                gemm(
                    rows,
                    l.in_dim,
                    l.out_dim,
                    spare.as_mut_ptr(),
                    1,
                    l.in_dim as isize,
                    false,
                    g.as_ptr(),
                    1,
                    l.out_dim as isize,
                    l.w.as_ptr(),
                    1,
                    l.in_dim as isize,
                    0.0,
                    1.0,
                    false,
                    false,
                    false,
                    Parallelism::None,
                );
            }
            leaky_grad_inplace(&mut spare, &self.acts[i - 1], net.slope);
            std::mem::swap(&mut g, &mut spare);
        }
        self.g_a = g;
        self.g_b = spare;
    }
}

/// `dW[out, in] = dZᵀ · input`, `db = Σ_rows dZ`, overwriting `grad`.
fn weight_grad(
    dz: &[f32],
    input: &[f32],
    rows: usize,
    out: usize,
    inp: usize,
    grad: &mut (Vec<f32>, Vec<f32>),
) {
    let (dw, db) = grad;
    // SAFETY: dz is rows×out and input rows×in (row-major); dw is out×in row-major.
    unsafe {
        gemm(
            out,
            inp,
            rows,
            dw.as_mut_ptr(),
            1,
            inp as isize,
            false,
            dz.as_ptr(),
            out as isize,
            1,
            input.as_ptr(),
            1,
            inp as isize,
            0.0,
            1.0,
            false,
            false,
            false,
            Parallelism::None,
        );
    }
    db.iter_mut().for_each(|v| *v = 0.0);
    for row in dz.chunks_exact(out) {
        for (a, &v) in db.iter_mut().zip(row) {
            *a += v;
        }
    }
}

/// AdamW with candle's update rule (`candle_nn::AdamW`, default betas and epsilon).
#[derive(Clone, Debug)]
pub struct AdamW {
    pub lr: f64,
    pub weight_decay: f64,
    beta1: f64,
    beta2: f64,
    eps: f64,
    t: i32,
    m: Vec<(Vec<f32>, Vec<f32>)>,
    v: Vec<(Vec<f32>, Vec<f32>)>,
}

impl AdamW {
    pub fn new(net: &FusedMlp, lr: f64, weight_decay: f64) -> Self {
        let p = candle_nn::ParamsAdamW::default();
        let zeros: Vec<_> = net
            .layers
            .iter()
            .map(|l| (vec![0.0; l.w.len()], vec![0.0; l.b.len()]))
            .collect();
        Self {
            lr,
            weight_decay,
            beta1: p.beta1,
            beta2: p.beta2,
            eps: p.eps,
            t: 0,
            m: zeros.clone(),
            v: zeros,
        }
    }

    fn step(&mut self, net: &mut FusedMlp, grads: &[(Vec<f32>, Vec<f32>)]) {
        self.t += 1;
        let (b1, b2) = (self.beta1 as f32, self.beta2 as f32);
        let scale_m = (1.0 / (1.0 - self.beta1.powi(self.t))) as f32;
        let scale_v = (1.0 / (1.0 - self.beta2.powi(self.t))) as f32;
        let decay = (1.0 - self.lr * self.weight_decay) as f32;
        let (lr, eps) = (self.lr as f32, self.eps as f32);
        for (((l, g), m), v) in net
            .layers
            .iter_mut()
            .zip(grads)
            .zip(self.m.iter_mut())
            .zip(self.v.iter_mut())
        {
            for (theta, g, m, v) in [
                (&mut l.w, &g.0, &mut m.0, &mut v.0),
                (&mut l.b, &g.1, &mut m.1, &mut v.1),
            ] {
                for i in 0..theta.len() {
                    let gi = g[i];
                    m[i] = m[i] * b1 + gi * (1.0 - b1);
                    v[i] = v[i] * b2 + gi * gi * (1.0 - b2);
                    let m_hat = m[i] * scale_m;
                    let v_hat = v[i] * scale_v;
                    theta[i] = theta[i] * decay - lr * (m_hat / (v_hat.sqrt() + eps));
                }
            }
        }
    }
}

/// Training state of one ensemble member: the network, its optimiser and per-thread buffers.
pub struct FusedTrainer {
    pub net: FusedMlp,
    opt: AdamW,
    workers: Vec<Worker>,
    d_score: Vec<f32>,
}

impl FusedTrainer {
    pub fn new(net: FusedMlp, lr: f64, weight_decay: f64) -> Self {
        let threads = rayon::current_num_threads().max(1);
        Self {
            opt: AdamW::new(&net, lr, weight_decay),
            workers: (0..threads).map(|_| Worker::new(&net)).collect(),
            net,
            d_score: Vec::new(),
        }
    }

    /// Segment scores (sum of step rewards) of `segments` segments of `seg_len` rows of `x`,
    /// keeping the activations for [`Self::backward_step`].
    fn forward_segments(&mut self, x: &[f32], segments: usize, seg_len: usize) -> Vec<f32> {
        let d = self.net.in_dim();
        let parts = split(segments, self.workers.len());
        let net = &self.net;
        self.workers
            .par_iter_mut()
            .zip(parts.par_iter())
            .for_each(|(w, &(s0, s1))| {
                w.forward(net, &x[s0 * seg_len * d..s1 * seg_len * d], (s1 - s0) * seg_len)
            });
        let mut scores = Vec::with_capacity(segments);
        for (w, &(s0, s1)) in self.workers.iter().zip(&parts) {
            for s in 0..s1 - s0 {
                scores.push(w.r[s * seg_len..(s + 1) * seg_len].iter().sum());
            }
        }
        scores
    }

    fn backward_step(&mut self, x: &[f32], segments: usize, seg_len: usize) {
        let d = self.net.in_dim();
        let parts = split(segments, self.workers.len());
        let net = &self.net;
        let d_score = &self.d_score;
        self.workers
            .par_iter_mut()
            .zip(parts.par_iter())
            .for_each(|(w, &(s0, s1))| {
                if s1 > s0 {
                    w.backward(net, &x[s0 * seg_len * d..s1 * seg_len * d], &d_score[s0..s1], seg_len)
                } else {
                    w.grads
                        .iter_mut()
                        .for_each(|(a, b)| (a.fill(0.0), b.fill(0.0)).1);
                }
            });
        let (first, rest) = self.workers.split_at_mut(1);
        for w in rest.iter() {
            for ((a, b), (c, e)) in first[0].grads.iter_mut().zip(&w.grads) {
                a.iter_mut().zip(c).for_each(|(x, y)| *x += y);
                b.iter_mut().zip(e).for_each(|(x, y)| *x += y);
            }
        }
        self.opt.step(&mut self.net, &first[0].grads);
    }

    /// One Bradley–Terry step on a batch of pairs: `x` holds the rows of the `2B` segments
    /// (segment 0 of every pair, then segment 1 of every pair), `labels` the `(y0, y1)` targets.
    /// Returns the batch loss before the update (soft cross-entropy, mean over pairs).
    pub fn step_bradley_terry(&mut self, x: &[f32], seg_len: usize, labels: &[[f32; 2]]) -> Result<f64> {
        let b = labels.len();
        if b == 0 || x.len() != 2 * b * seg_len * self.net.in_dim() {
            return Err(data_err("batch rows do not match the labels"));
        }
        let scores = self.forward_segments(x, 2 * b, seg_len);
        let (loss, d) = bradley_terry_grad(&scores, labels);
        self.d_score = d;
        self.backward_step(x, 2 * b, seg_len);
        Ok(loss)
    }

    /// Gradients of the Bradley–Terry loss without an update (for the tests).
    #[cfg(test)]
    pub fn grads_bradley_terry(
        &mut self,
        x: &[f32],
        seg_len: usize,
        labels: &[[f32; 2]],
    ) -> (f64, Vec<(Vec<f32>, Vec<f32>)>) {
        let b = labels.len();
        let scores = self.forward_segments(x, 2 * b, seg_len);
        let (loss, d) = bradley_terry_grad(&scores, labels);
        self.d_score = d;
        let saved = self.net.clone();
        let saved_opt = self.opt.clone();
        self.backward_step(x, 2 * b, seg_len);
        self.net = saved;
        self.opt = saved_opt;
        (loss, self.workers[0].grads.clone())
    }
}

/// Split `n` items into `k` contiguous ranges of near-equal size.
fn split(n: usize, k: usize) -> Vec<(usize, usize)> {
    (0..k).map(|i| (n * i / k, n * (i + 1) / k)).collect()
}

/// Loss and d loss / d score for scores laid out as (segments 0 …, segments 1 …):
/// `-(1/B) Σ_b Σ_k y_bk log softmax(s_b)_k`.
fn bradley_terry_grad(scores: &[f32], labels: &[[f32; 2]]) -> (f64, Vec<f32>) {
    let b = labels.len();
    let mut d = vec![0f32; 2 * b];
    let mut loss = 0f64;
    for (i, y) in labels.iter().enumerate() {
        let (s0, s1) = (scores[i] as f64, scores[b + i] as f64);
        let mx = s0.max(s1);
        let lse = mx + ((s0 - mx).exp() + (s1 - mx).exp()).ln();
        let (lp0, lp1) = (s0 - lse, s1 - lse);
        let (y0, y1) = (y[0] as f64, y[1] as f64);
        loss -= y0 * lp0 + y1 * lp1;
        let ysum = y0 + y1;
        d[i] = ((lp0.exp() * ysum - y0) / b as f64) as f32;
        d[b + i] = ((lp1.exp() * ysum - y1) / b as f64) as f32;
    }
    (loss / b as f64, d)
}

#[cfg(test)]
mod tests {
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
        build_fresh(11, |vb| RewardMlp::new(vb, cfg, d)).expect("net")
    }

    /// Candle's Bradley–Terry loss for segments laid out as (segments 0 …, segments 1 …).
    fn candle_loss(net: &RewardMlp, x: &[f32], d: usize, seg: usize, labels: &[[f32; 2]]) -> Tensor {
        let b = labels.len();
        let xt = Tensor::from_slice(x, (2 * b * seg, d), &Device::Cpu).expect("x");
        let scores = net.forward(&xt).and_then(|r| Ok(r.reshape((2 * b, seg))?.sum(1)?));
        let pairs = scores
            .and_then(|s| Ok(s.reshape((2, b))?.t()?.contiguous()?))
            .expect("scores");
        let flat: Vec<f32> = labels.iter().flatten().copied().collect();
        let target = Tensor::from_vec(flat, (b, 2), &Device::Cpu).expect("target");
        losses::bradley_terry(&pairs, &target).expect("loss")
    }

    fn close(a: &[f32], b: &[f32], tol: f32, what: &str) {
        assert_eq!(a.len(), b.len(), "{what}: lengths");
        let scale = b.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!((x - y).abs() <= tol * scale, "{what}[{i}]: fused {x} vs candle {y}");
        }
    }

    const LABELS: [[f32; 2]; 5] = [[1.0, 0.0], [0.0, 1.0], [0.5, 0.5], [0.7, 0.3], [1.0, 0.0]];

    #[test]
    fn fused_gradients_match_candle_autograd() {
        for act in [Activation::LeakyRelu, Activation::Relu] {
            let (d, seg) = (5, 4);
            let cfg = small_cfg(act);
            let (net, params) = candle_net(&cfg, d);
            let x = rows(2 * LABELS.len() * seg, d, 3);
            let loss = candle_loss(&net, &x, d, seg, &LABELS);
            let grads = loss.backward().expect("backward");
            let vars = params.named_vars().expect("vars");
            let fused = FusedMlp::from_tensors(&params.tensors().expect("t"), "", &cfg, d).expect("fused");
            let mut tr = FusedTrainer::new(fused, 1e-3, 0.0);
            let (floss, fgrads) = tr.grads_bradley_terry(&x, seg, &LABELS);
            let closs = loss.to_scalar::<f32>().expect("scalar") as f64;
            assert!((floss - closs).abs() < 1e-5, "loss {floss} vs {closs}");
            for (li, name) in ["l0", "l1", "head"].iter().enumerate() {
                for (p, got) in [("weight", &fgrads[li].0), ("bias", &fgrads[li].1)] {
                    let var = &vars[&format!("{name}.{p}")];
                    let want = grads.get(var).expect("grad").flatten_all().and_then(|t| t.to_vec1::<f32>());
                    close(got, &want.expect("vec"), 1e-4, &format!("{act:?} {name}.{p}"));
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
            candle_nn::ParamsAdamW { lr, weight_decay: wd, ..Default::default() },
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
        let mut fused = FusedMlp::from_tensors(&params.tensors().expect("t"), "", &cfg, d).expect("fused");
        let mut got = vec![0f32; n];
        fused.predict(&x, &mut got);
        close(&got, &want, 1e-5, "reward");
        fused.layers[0].b[0] += 1.0;
        fused.store(&params.named_vars().expect("vars"), &cfg).expect("store");
        let back = FusedMlp::from_tensors(&params.tensors().expect("t"), "", &cfg, d).expect("fused");
        assert_eq!(back.layers[0].b, fused.layers[0].b);
    }
}
