//! Fused CPU kernels for the MLP reward model: forward, Bradley–Terry backward and AdamW
//! without candle's op-by-op graph.
//!
//! Why: a profile of a candle MLP-ensemble epoch showed about a fifth of the time in the matrix
//! products and the rest in full-size elementwise temporaries, allocator page faults and thread
//! barriers between ops. This runs the same network (the parameters `l{i}.weight`, `l{i}.bias`,
//! `head.*` of [`super::mlp::RewardMlp`], the same loss and candle's AdamW update) as one gemm
//! per layer and direction; bias, activation and its derivative, and the bias gradient are each
//! one vectorised pass (AVX-512 or AVX2 when the CPU has it: the crate itself is built for
//! baseline x86-64). Every thread takes whole pairs of the batch and runs forward, loss and
//! backward over a few pairs at a time, so the activations stay in cache and threads never wait
//! for each other inside a batch; their weight gradients are summed once per batch. The tests
//! check gradients and updates against candle's autograd and optimiser.

use std::collections::HashMap;

use candle_core::{Tensor, Var};
use gemm::{Parallelism, gemm};
use rayon::prelude::*;

use super::config::{Activation, MlpConfig};
use super::error::{Result, config_err, data_err};
use super::simd::simd_kernel;

pub mod cnn;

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
                return Err(config_err(format!(
                    "tensor {prefix}{name} has the wrong shape"
                )));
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
            matmul_wt(l, input, rows, dst);
            bias_leaky(dst, &l.b, self.slope);
            std::mem::swap(&mut cur, &mut next);
        }
        let head = &self.layers[n_hidden];
        let input: &[f32] = if n_hidden == 0 {
            x
        } else {
            &cur[..rows * head.in_dim]
        };
        matmul_wt(head, input, rows, out);
        bias_head(out, head.b[0], self.output_tanh);
    }

    /// Step rewards for `x` (`[n, in_dim]`), rows split across the rayon pool.
    pub fn predict(&self, x: &[f32], out: &mut [f32]) {
        let d = self.in_dim();
        // Chunks small enough that a layer's activations stay in cache.
        const CHUNK: usize = 1024;
        out.par_chunks_mut(CHUNK)
            .zip(x.par_chunks(CHUNK * d))
            .for_each_init(Vec::new, |scratch, (o, xi)| {
                self.forward_into(xi, o, scratch)
            });
    }
}

/// `dst[rows, out] = input[rows, in] · Wᵀ` on this thread (bias added by the next pass).
fn matmul_wt(l: &Dense, input: &[f32], rows: usize, dst: &mut [f32]) {
    debug_assert_eq!(input.len(), rows * l.in_dim);
    debug_assert_eq!(dst.len(), rows * l.out_dim);
    if rows == 0 {
        return;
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
            false,
            input.as_ptr(),
            1,
            l.in_dim as isize,
            l.w.as_ptr(),
            l.in_dim as isize,
            1,
            0.0,
            1.0,
            false,
            false,
            false,
            Parallelism::None,
        );
    }
}

simd_kernel! {
    /// `z ← leaky(z + b)` row by row.
    fn bias_leaky(z: &mut [f32], b: &[f32], slope: f32) {
        for row in z.chunks_exact_mut(b.len()) {
            for (v, &bi) in row.iter_mut().zip(b) {
                let x = *v + bi;
                *v = if x < 0.0 { x * slope } else { x };
            }
        }
    }
}

fn bias_head(r: &mut [f32], b: f32, tanh: bool) {
    for v in r.iter_mut() {
        *v = if tanh { (*v + b).tanh() } else { *v + b };
    }
}

simd_kernel! {
    /// `g ← g · leaky'(h)` (read from the activation's output: positive exactly where its input
    /// was, for any slope ≥ 0) and `db += Σ_rows g`.
    fn grad_leaky_db(g: &mut [f32], h: &[f32], slope: f32, db: &mut [f32]) {
        let w = db.len();
        for (row, hrow) in g.chunks_exact_mut(w).zip(h.chunks_exact(w)) {
            for ((v, &hi), d) in row.iter_mut().zip(hrow).zip(db.iter_mut()) {
                let x = if hi <= 0.0 { *v * slope } else { *v };
                *v = x;
                *d += x;
            }
        }
    }
}

simd_kernel! {
    /// The last hidden layer's dZ from the head: `g[n, j] = g_out[n] · w[j] · leaky'(h[n, j])`,
    /// and `db += Σ_rows g`.
    fn head_grad_leaky_db(g: &mut [f32], g_out: &[f32], w: &[f32], h: &[f32], slope: f32, db: &mut [f32]) {
        let width = w.len();
        for ((row, hrow), &go) in g.chunks_exact_mut(width).zip(h.chunks_exact(width)).zip(g_out) {
            for (((v, &wj), &hi), d) in row.iter_mut().zip(w).zip(hrow).zip(db.iter_mut()) {
                let x = go * wj;
                let x = if hi <= 0.0 { x * slope } else { x };
                *v = x;
                *d += x;
            }
        }
    }
}

simd_kernel! {
    fn add_assign(a: &mut [f32], b: &[f32]) {
        for (x, &y) in a.iter_mut().zip(b) {
            *x += y;
        }
    }
}

simd_kernel! {
    /// candle's AdamW update for one tensor (`scale_*` are the bias corrections).
    fn adamw_update(
        theta: &mut [f32],
        g: &[f32],
        m: &mut [f32],
        v: &mut [f32],
        hp: [f32; 7],
    ) {
        let [b1, b2, scale_m, scale_v, decay, lr, eps] = hp;
        for (((t, &gi), mi), vi) in theta.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
            *mi = *mi * b1 + gi * (1.0 - b1);
            *vi = *vi * b2 + gi * gi * (1.0 - b2);
            let m_hat = *mi * scale_m;
            let v_hat = *vi * scale_v;
            *t = *t * decay - lr * (m_hat / (v_hat.sqrt() + eps));
        }
    }
}

/// `dW[out, in] += dZᵀ · input` on this thread.
fn weight_grad_acc(dz: &[f32], input: &[f32], rows: usize, out: usize, inp: usize, dw: &mut [f32]) {
    if rows == 0 {
        return;
    }
    // SAFETY: dz is rows×out and input rows×in (row-major); dw is out×in row-major.
    unsafe {
        gemm(
            out,
            inp,
            rows,
            dw.as_mut_ptr(),
            1,
            inp as isize,
            true,
            dz.as_ptr(),
            out as isize,
            1,
            input.as_ptr(),
            1,
            inp as isize,
            1.0,
            1.0,
            false,
            false,
            false,
            Parallelism::None,
        );
    }
}

/// `dst[rows, in] = g[rows, out] · W[out, in]` on this thread.
fn input_grad(g: &[f32], l: &Dense, rows: usize, dst: &mut [f32]) {
    if rows == 0 {
        return;
    }
    // SAFETY: g is rows×out, W is out×in, dst is rows×in, all row-major.
    unsafe {
        gemm(
            rows,
            l.in_dim,
            l.out_dim,
            dst.as_mut_ptr(),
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
}

/// Rows per micro-chunk: a few pairs whose activations stay in cache through the backward
/// pass (2000 rows × 256 × 4 B = 2 MB per layer). Measured on the bench workload.
const MICRO_ROWS: usize = 2048;

/// Weight and bias gradients of every layer.
type Grads = Vec<(Vec<f32>, Vec<f32>)>;

/// Per-thread buffers: the activations of the current micro-chunk and this thread's share of
/// the batch's gradients.
struct Worker {
    acts: Vec<Vec<f32>>,
    r: Vec<f32>,
    g_out: Vec<f32>,
    g_a: Vec<f32>,
    g_b: Vec<f32>,
    grads: Grads,
    loss: f64,
}

impl Worker {
    fn new(net: &FusedMlp) -> Self {
        Self {
            acts: vec![Vec::new(); net.layers.len() - 1],
            r: Vec::new(),
            g_out: Vec::new(),
            g_a: Vec::new(),
            g_b: Vec::new(),
            grads: net
                .layers
                .iter()
                .map(|l| (vec![0.0; l.w.len()], vec![0.0; l.b.len()]))
                .collect(),
            loss: 0.0,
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
            matmul_wt(l, input, rows, dst);
            bias_leaky(dst, &l.b, net.slope);
        }
        self.r.resize(rows, 0.0);
        let head = &net.layers[n_hidden];
        let input: &[f32] = if n_hidden == 0 {
            x
        } else {
            &self.acts[n_hidden - 1]
        };
        matmul_wt(head, input, rows, &mut self.r);
        bias_head(&mut self.r, head.b[0], net.output_tanh);
    }

    /// Backward of the current micro-chunk from `d_score[s]` (d loss / d score of segment `s`,
    /// segments of `seg_len` rows), added to `self.grads`.
    /// With `gx`, the input's gradient `[rows, in_dim]` is written there too (a trunk under a
    /// convolution stack needs it).
    fn backward(
        &mut self,
        net: &FusedMlp,
        x: &[f32],
        d_score: &[f32],
        seg_len: usize,
        gx: Option<&mut Vec<f32>>,
    ) {
        let rows = self.r.len();
        let n_hidden = net.layers.len() - 1;
        self.g_out.clear();
        for (s, &ds) in d_score.iter().enumerate() {
            for &r in &self.r[s * seg_len..(s + 1) * seg_len] {
                self.g_out.push(if net.output_tanh {
                    ds * (1.0 - r * r)
                } else {
                    ds
                });
            }
        }
        let head = &net.layers[n_hidden];
        let h_in: &[f32] = if n_hidden == 0 {
            x
        } else {
            &self.acts[n_hidden - 1]
        };
        {
            let (dw, db) = &mut self.grads[n_hidden];
            weight_grad_acc(&self.g_out, h_in, rows, 1, head.in_dim, dw);
            db[0] += self.g_out.iter().map(|&v| v as f64).sum::<f64>() as f32;
        }
        if n_hidden == 0 {
            if let Some(gx) = gx {
                gx.clear();
                for &go in &self.g_out {
                    gx.extend(head.w.iter().map(|&w| go * w));
                }
            }
            return;
        }
        let mut g = std::mem::take(&mut self.g_a);
        let mut spare = std::mem::take(&mut self.g_b);
        g.resize(rows * head.in_dim, 0.0);
        head_grad_leaky_db(
            &mut g,
            &self.g_out,
            &head.w,
            &self.acts[n_hidden - 1],
            net.slope,
            &mut self.grads[n_hidden - 1].1,
        );
        for i in (0..n_hidden).rev() {
            let l = &net.layers[i];
            let input: &[f32] = if i == 0 { x } else { &self.acts[i - 1] };
            weight_grad_acc(&g, input, rows, l.out_dim, l.in_dim, &mut self.grads[i].0);
            if i == 0 {
                if let Some(gx) = gx {
                    gx.resize(rows * l.in_dim, 0.0);
                    input_grad(&g, l, rows, gx);
                }
                break;
            }
            spare.resize(rows * l.in_dim, 0.0);
            input_grad(&g, l, rows, &mut spare);
            grad_leaky_db(
                &mut spare,
                &self.acts[i - 1],
                net.slope,
                &mut self.grads[i - 1].1,
            );
            std::mem::swap(&mut g, &mut spare);
        }
        self.g_a = g;
        self.g_b = spare;
    }

    /// Forward, Bradley–Terry loss and backward for this thread's pairs (`x`: for each pair
    /// the rows of its segment 0, then of its segment 1). `batch` is the whole batch's size
    /// (the loss is a mean over it). Gradients are overwritten; the loss sum is in `self.loss`.
    fn pairs(
        &mut self,
        net: &FusedMlp,
        x: &[f32],
        labels: &[[f32; 2]],
        seg_len: usize,
        batch: usize,
    ) {
        for (dw, db) in &mut self.grads {
            dw.fill(0.0);
            db.fill(0.0);
        }
        self.loss = 0.0;
        let d = net.in_dim();
        let per_chunk = (MICRO_ROWS / (2 * seg_len)).max(1);
        let mut d_score = Vec::with_capacity(2 * per_chunk);
        for (c, chunk) in labels.chunks(per_chunk).enumerate() {
            let rows = chunk.len() * 2 * seg_len;
            let lo = c * per_chunk * 2 * seg_len * d;
            let xc = &x[lo..lo + rows * d];
            self.forward(net, xc, rows);
            d_score.clear();
            for (p, y) in chunk.iter().enumerate() {
                let s0: f32 = self.r[2 * p * seg_len..(2 * p + 1) * seg_len].iter().sum();
                let s1: f32 = self.r[(2 * p + 1) * seg_len..(2 * p + 2) * seg_len]
                    .iter()
                    .sum();
                let (loss, d0, d1) = bradley_terry_pair(s0, s1, *y, batch);
                self.loss += loss;
                d_score.extend([d0, d1]);
            }
            self.backward(net, xc, &d_score, seg_len, None);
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
        let sizes: Vec<_> = net.layers.iter().map(|l| (l.w.len(), l.b.len())).collect();
        Self::for_sizes(&sizes, lr, weight_decay)
    }

    /// Moments for tensors of these (weight, bias) lengths, in the order `step_params` takes.
    pub fn for_sizes(sizes: &[(usize, usize)], lr: f64, weight_decay: f64) -> Self {
        let p = candle_nn::ParamsAdamW::default();
        let zeros: Vec<_> = sizes
            .iter()
            .map(|&(w, b)| (vec![0.0; w], vec![0.0; b]))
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
        let params = net.layers.iter_mut().map(|l| (&mut l.w[..], &mut l.b[..]));
        self.step_params(params, grads.iter());
    }

    /// One update of every (weight, bias) pair from its gradients, both in `for_sizes` order.
    fn step_params<'a>(
        &mut self,
        params: impl Iterator<Item = (&'a mut [f32], &'a mut [f32])>,
        grads: impl Iterator<Item = &'a (Vec<f32>, Vec<f32>)>,
    ) {
        self.t += 1;
        let hp = [
            self.beta1 as f32,
            self.beta2 as f32,
            (1.0 / (1.0 - self.beta1.powi(self.t))) as f32,
            (1.0 / (1.0 - self.beta2.powi(self.t))) as f32,
            (1.0 - self.lr * self.weight_decay) as f32,
            self.lr as f32,
            self.eps as f32,
        ];
        for ((((w, b), g), m), v) in params
            .zip(grads)
            .zip(self.m.iter_mut())
            .zip(self.v.iter_mut())
        {
            adamw_update(w, &g.0, &mut m.0, &mut v.0, hp);
            adamw_update(b, &g.1, &mut m.1, &mut v.1, hp);
        }
    }
}

/// Training state of one ensemble member: the network, its optimiser and per-thread buffers.
pub struct FusedTrainer {
    pub net: FusedMlp,
    opt: AdamW,
    workers: Vec<Worker>,
}

impl FusedTrainer {
    pub fn new(net: FusedMlp, lr: f64, weight_decay: f64) -> Self {
        let threads = rayon::current_num_threads().max(1);
        Self {
            opt: AdamW::new(&net, lr, weight_decay),
            workers: (0..threads).map(|_| Worker::new(&net)).collect(),
            net,
        }
    }

    /// Loss (mean over the batch) and summed gradients, left in `workers[0]`.
    fn loss_and_grads(&mut self, x: &[f32], seg_len: usize, labels: &[[f32; 2]]) -> Result<f64> {
        let b = labels.len();
        let d = self.net.in_dim();
        if b == 0 || x.len() != 2 * b * seg_len * d {
            return Err(data_err("batch rows do not match the labels"));
        }
        let parts = split(b, self.workers.len());
        let net = &self.net;
        self.workers
            .par_iter_mut()
            .zip(parts.par_iter())
            .for_each(|(w, &(p0, p1))| {
                let rows = 2 * seg_len * d;
                w.pairs(net, &x[p0 * rows..p1 * rows], &labels[p0..p1], seg_len, b)
            });
        let (first, rest) = self.workers.split_at_mut(1);
        let mut loss = first[0].loss;
        for w in rest.iter() {
            loss += w.loss;
            for ((a, b), (c, e)) in first[0].grads.iter_mut().zip(&w.grads) {
                add_assign(a, c);
                add_assign(b, e);
            }
        }
        Ok(loss / b as f64)
    }

    /// One Bradley–Terry step on a batch of pairs: `x` holds, for each pair, the rows of its
    /// segment 0 and then of its segment 1; `labels` the `(y0, y1)` targets. Returns the batch
    /// loss before the update (soft cross-entropy, mean over pairs).
    pub fn step_bradley_terry(
        &mut self,
        x: &[f32],
        seg_len: usize,
        labels: &[[f32; 2]],
    ) -> Result<f64> {
        let loss = self.loss_and_grads(x, seg_len, labels)?;
        self.opt.step(&mut self.net, &self.workers[0].grads);
        Ok(loss)
    }

    /// Loss and gradients without an update (for the tests).
    #[cfg(test)]
    pub fn grads_bradley_terry(
        &mut self,
        x: &[f32],
        seg_len: usize,
        labels: &[[f32; 2]],
    ) -> (f64, Grads) {
        let loss = self
            .loss_and_grads(x, seg_len, labels)
            .expect("valid batch");
        (loss, self.workers[0].grads.clone())
    }
}

/// Split `n` items into `k` contiguous ranges of near-equal size.
fn split(n: usize, k: usize) -> Vec<(usize, usize)> {
    (0..k).map(|i| (n * i / k, n * (i + 1) / k)).collect()
}

/// One pair's term of `-(1/B) Σ_b Σ_k y_bk log softmax(s_b)_k` and its derivatives by s0, s1.
fn bradley_terry_pair(s0: f32, s1: f32, y: [f32; 2], batch: usize) -> (f64, f32, f32) {
    let (s0, s1) = (s0 as f64, s1 as f64);
    let mx = s0.max(s1);
    let lse = mx + ((s0 - mx).exp() + (s1 - mx).exp()).ln();
    let (lp0, lp1) = (s0 - lse, s1 - lse);
    let (y0, y1) = (y[0] as f64, y[1] as f64);
    let ysum = y0 + y1;
    let b = batch as f64;
    (
        -(y0 * lp0 + y1 * lp1),
        ((lp0.exp() * ysum - y0) / b) as f32,
        ((lp1.exp() * ysum - y1) / b) as f32,
    )
}

#[cfg(test)]
mod tests;
