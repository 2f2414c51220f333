//! Fused CPU training and inference for the CNN reward model ([`crate::reward::cnn`]):
//! the Nature-DQN convolutions and the MLP trunk as plain arrays, forward, Bradley–Terry
//! backward and AdamW without candle's op-by-op graph.
//!
//! Why (#19): even with the convolutions as one fused op each, a candle CNN epoch spent most of
//! its time outside gemm (im2col per image, bias broadcasts, activations, fresh
//! multi-hundred-megabyte buffers: all of a 64-pair batch's 5120 frames were live at once, 6 GB
//! peak) and ran at about a sixth of the gemm peak. Here, as for the MLP, each thread takes whole
//! pairs of the batch and runs them a micro-chunk at a time:
//! - the frames stay `u8` in the dataset; the first layer's patch matrix reads them directly;
//! - one gemm per layer and direction over every frame of the micro-chunk (N = frames · OH·OW,
//!   so the products are large even though each image is small), activations kept channel-major
//!   `[C, F, H, W]` so a layer's output is the next layer's input without a copy;
//! - bias, activation and their gradients are single vectorised passes;
//! - only one micro-chunk's activations are live per thread, whatever the batch size.
//!
//! A pair longer than [`WHOLE_PAIR_FRAMES`] (long segments) is run twice: once for its scores, then
//! chunk by chunk with the loss gradient known. The tests hold the gradients, the updates and
//! the predictions equal to candle's autograd on [`crate::reward::cnn::RewardCnn`].

use std::collections::HashMap;

use candle_core::{Tensor, Var};
use rayon::prelude::*;

use super::{AdamW, FusedMlp, Grads, Worker, add_assign, bradley_terry_pair, split, tensor_vec};
use crate::reward::config::{CnnConfig, MlpConfig};
use crate::reward::conv::matmul;
use crate::reward::error::{Result, config_err, data_err};
use crate::reward::simd::simd_kernel;

/// Frames per micro-chunk: room for one pair of 40-step segments (the benchmark workload),
/// whose first-layer patch matrix is 64 × 32000 floats (8 MB): the gemms are wide.
const MICRO_FRAMES: usize = 96;
/// The longest pair (both segments, in frames) run as one chunk; longer ones take the two-pass
/// path. 256 frames of Nature-DQN activations and patches are about 100 MB per thread.
const WHOLE_PAIR_FRAMES: usize = 256;

/// Geometry of one valid (unpadded) convolution.
#[derive(Clone, Copy, Debug)]
struct Geom {
    c: usize,
    h: usize,
    w: usize,
    oc: usize,
    k: usize,
    stride: usize,
    oh: usize,
    ow: usize,
}

impl Geom {
    fn ckk(&self) -> usize {
        self.c * self.k * self.k
    }
    fn hw(&self) -> usize {
        self.h * self.w
    }
    fn ohw(&self) -> usize {
        self.oh * self.ow
    }

    /// The patch matrix `[C·K·K, F·OH·OW]` of `frames` images into `col`; `plane(c, f)` is
    /// channel `c` of image `f` (`H·W` values), scaled by `scale` on the way.
    fn im2col<'a, T: Copy + Into<f32> + 'a>(
        &self,
        frames: usize,
        plane: impl Fn(usize, usize) -> &'a [T],
        scale: f32,
        col: &mut [f32],
    ) {
        let (ohw, n) = (self.ohw(), frames * self.ohw());
        for c in 0..self.c {
            for ki in 0..self.k {
                for kj in 0..self.k {
                    let row = (c * self.k + ki) * self.k + kj;
                    let dst = &mut col[row * n..(row + 1) * n];
                    for f in 0..frames {
                        let src = plane(c, f);
                        for oy in 0..self.oh {
                            let y = oy * self.stride + ki;
                            let line = &src[y * self.w + kj..];
                            let out = &mut dst[f * ohw + oy * self.ow..][..self.ow];
                            for (ox, v) in out.iter_mut().enumerate() {
                                *v = line[ox * self.stride].into() * scale;
                            }
                        }
                    }
                }
            }
        }
    }

    /// Adds the patch-matrix gradient `dcol` onto `dimg` (`[C, F, H, W]`, zeroed by the caller).
    fn col2im(&self, frames: usize, dcol: &[f32], dimg: &mut [f32]) {
        let (ohw, n, hw) = (self.ohw(), frames * self.ohw(), self.hw());
        for c in 0..self.c {
            for ki in 0..self.k {
                for kj in 0..self.k {
                    let row = (c * self.k + ki) * self.k + kj;
                    let src = &dcol[row * n..(row + 1) * n];
                    for f in 0..frames {
                        let plane = &mut dimg[(c * frames + f) * hw..][..hw];
                        for oy in 0..self.oh {
                            let y = oy * self.stride + ki;
                            let line = &mut plane[y * self.w + kj..];
                            let g = &src[f * ohw + oy * self.ow..][..self.ow];
                            for (ox, &v) in g.iter().enumerate() {
                                line[ox * self.stride] += v;
                            }
                        }
                    }
                }
            }
        }
    }
}

/// One convolution layer: weight `[OC, C·K·K]` (candle's `[OC, C, K, K]` flattened) and bias.
#[derive(Clone, Debug)]
pub struct FusedConv {
    g: Geom,
    pub w: Vec<f32>,
    pub b: Vec<f32>,
}

/// The CNN as plain arrays: the convolutions, then the MLP trunk on the flattened features.
#[derive(Clone, Debug)]
pub struct FusedCnn {
    pub convs: Vec<FusedConv>,
    pub trunk: FusedMlp,
    /// Bytes per frame (`C·H·W`).
    frame: usize,
}

/// The trunk's settings as the MLP kernels read them.
fn trunk_cfg(cfg: &CnnConfig) -> MlpConfig {
    MlpConfig {
        hidden: cfg.hidden.clone(),
        activation: cfg.activation,
        leaky_slope: cfg.leaky_slope,
        output_tanh: cfg.output_tanh,
        fused_cpu: true,
    }
}

impl FusedCnn {
    /// Copy the parameters `conv{i}.*`, `l{i}.*` and `head.*` of a
    /// [`crate::reward::cnn::RewardCnn`] for `image` = `(C, H, W)` out of `tensors`.
    pub fn from_tensors(
        tensors: &HashMap<String, Tensor>,
        cfg: &CnnConfig,
        image: (usize, usize, usize),
    ) -> Result<Self> {
        if cfg.convs.is_empty() {
            return Err(config_err("the fused CNN needs at least one convolution"));
        }
        let (mut c, mut h, mut w) = image;
        let mut convs = Vec::with_capacity(cfg.convs.len());
        for (i, l) in cfg.convs.iter().enumerate() {
            if l.kernel == 0 || l.stride == 0 || h < l.kernel || w < l.kernel {
                return Err(config_err(format!("conv layer {i} does not fit the image")));
            }
            let g = Geom {
                c,
                h,
                w,
                oc: l.channels,
                k: l.kernel,
                stride: l.stride,
                oh: (h - l.kernel) / l.stride + 1,
                ow: (w - l.kernel) / l.stride + 1,
            };
            let get = |p: &str| {
                tensors
                    .get(&format!("conv{i}.{p}"))
                    .ok_or_else(|| config_err(format!("model has no tensor conv{i}.{p}")))
            };
            let (wt, b) = (tensor_vec(get("weight")?)?, tensor_vec(get("bias")?)?);
            if wt.len() != g.oc * g.ckk() || b.len() != g.oc {
                return Err(config_err(format!("tensor conv{i} has the wrong shape")));
            }
            (c, h, w) = (g.oc, g.oh, g.ow);
            convs.push(FusedConv { g, w: wt, b });
        }
        let trunk = FusedMlp::from_tensors(tensors, "", &trunk_cfg(cfg), c * h * w)?;
        Ok(Self {
            convs,
            trunk,
            frame: image.0 * image.1 * image.2,
        })
    }

    /// Write the parameters back into candle variables named as in [`Self::from_tensors`].
    pub fn store(&self, vars: &HashMap<String, Var>, cfg: &CnnConfig) -> Result<()> {
        for (i, l) in self.convs.iter().enumerate() {
            let g = l.g;
            for (p, data, shape) in [
                ("weight", &l.w, vec![g.oc, g.c, g.k, g.k]),
                ("bias", &l.b, vec![g.oc]),
            ] {
                let var = vars
                    .get(&format!("conv{i}.{p}"))
                    .ok_or_else(|| config_err(format!("model has no variable conv{i}.{p}")))?;
                var.set(&Tensor::from_slice(data, shape, var.device())?)?;
            }
        }
        self.trunk.store(vars, &trunk_cfg(cfg))
    }

    /// Bytes per frame.
    pub fn frame_size(&self) -> usize {
        self.frame
    }

    /// Step rewards of contiguous `u8` frames (`[n, C, H, W]`) into `out` (`n`), chunks spread
    /// over the rayon pool.
    pub fn predict(&self, frames: &[u8], out: &mut [f32]) -> Result<()> {
        if frames.len() != out.len() * self.frame {
            return Err(data_err("frame bytes do not match the outputs"));
        }
        // Equal chunks per thread (256 frames in 96-frame chunks would leave a thread idle
        // for a third of the call).
        let threads = rayon::current_num_threads().max(1);
        let rounds = out.len().div_ceil(threads * MICRO_FRAMES).max(1);
        let chunk = out.len().div_ceil(threads * rounds).max(1);
        out.par_chunks_mut(chunk)
            .zip(frames.par_chunks(chunk * self.frame))
            .for_each_init(
                || CnnWorker::new(self),
                |wk, (o, fr)| {
                    let views: Vec<&[u8]> = fr.chunks_exact(self.frame).collect();
                    wk.forward(self, &views);
                    o.copy_from_slice(&wk.mlp.r);
                },
            );
        Ok(())
    }

    /// Segment scores (sum of step rewards over `len` frames from each start) for frames in
    /// `data`, segments spread over the rayon pool.
    pub fn segment_scores(&self, data: &[u8], starts: &[usize], len: usize) -> Result<Vec<f32>> {
        check_bounds(data, self.frame, starts, len)?;
        Ok(starts
            .par_iter()
            .map_init(
                || CnnWorker::new(self),
                |wk, &s| {
                    let mut sum = 0f32;
                    for lo in (0..len).step_by(MICRO_FRAMES) {
                        let views =
                            frame_views(data, self.frame, s + lo, (len - lo).min(MICRO_FRAMES));
                        wk.forward(self, &views);
                        sum += wk.mlp.r.iter().sum::<f32>();
                    }
                    sum
                },
            )
            .collect())
    }
}

fn check_bounds(data: &[u8], frame: usize, starts: &[usize], len: usize) -> Result<()> {
    if starts.iter().any(|&s| (s + len) * frame > data.len()) {
        return Err(data_err("a segment runs past the frames"));
    }
    Ok(())
}

/// Views of `n` frames from frame `start` on.
fn frame_views(data: &[u8], frame: usize, start: usize, n: usize) -> Vec<&[u8]> {
    data[start * frame..(start + n) * frame]
        .chunks_exact(frame)
        .collect()
}

simd_kernel! {
    /// `z ← leaky(z + b[c])` for each channel row `c` of `[OC, N]`.
    fn bias_leaky_planes(z: &mut [f32], b: &[f32], slope: f32) {
        let n = z.len() / b.len().max(1);
        for (row, &bi) in z.chunks_exact_mut(n).zip(b) {
            for v in row.iter_mut() {
                let x = *v + bi;
                *v = if x < 0.0 { x * slope } else { x };
            }
        }
    }
}

simd_kernel! {
    /// `g ← g · leaky'(h)` (read from the output, as in the MLP kernels) and `db[c] += Σ g[c, ·]`
    /// over channel rows of `[OC, N]`.
    fn grad_leaky_db_planes(g: &mut [f32], h: &[f32], slope: f32, db: &mut [f32]) {
        let n = g.len() / db.len().max(1);
        for ((row, hrow), d) in g.chunks_exact_mut(n).zip(h.chunks_exact(n)).zip(db.iter_mut()) {
            let mut acc = 0f32;
            for (v, &hi) in row.iter_mut().zip(hrow) {
                let x = if hi <= 0.0 { *v * slope } else { *v };
                *v = x;
                acc += x;
            }
            *d += acc;
        }
    }
}

/// Per-thread buffers: one micro-chunk's patch matrices and activations, and this thread's
/// share of the batch's gradients.
struct CnnWorker {
    cols: Vec<Vec<f32>>,
    outs: Vec<Vec<f32>>,
    /// Trunk input `[F, flat]` and its gradient.
    x: Vec<f32>,
    gx: Vec<f32>,
    g: Vec<f32>,
    g_prev: Vec<f32>,
    dcol: Vec<f32>,
    mlp: Worker,
    grads: Grads,
    loss: f64,
}

impl CnnWorker {
    fn new(net: &FusedCnn) -> Self {
        let layers = net.convs.len();
        Self {
            cols: vec![Vec::new(); layers],
            outs: vec![Vec::new(); layers],
            x: Vec::new(),
            gx: Vec::new(),
            g: Vec::new(),
            g_prev: Vec::new(),
            dcol: Vec::new(),
            mlp: Worker::new(&net.trunk),
            grads: net
                .convs
                .iter()
                .map(|l| (vec![0.0; l.w.len()], vec![0.0; l.b.len()]))
                .collect(),
            loss: 0.0,
        }
    }

    /// Forward over `frames` (each `C·H·W` bytes), keeping what the backward pass reads; step
    /// rewards in `self.mlp.r`.
    fn forward(&mut self, net: &FusedCnn, frames: &[&[u8]]) {
        let f = frames.len();
        let slope = net.trunk.slope;
        for (l, conv) in net.convs.iter().enumerate() {
            let g = conv.g;
            let n = f * g.ohw();
            let col = &mut self.cols[l];
            col.resize(g.ckk() * n, 0.0);
            let (before, after) = self.outs.split_at_mut(l);
            if l == 0 {
                let hw = g.hw();
                g.im2col(f, |c, i| &frames[i][c * hw..(c + 1) * hw], 1.0 / 255.0, col);
            } else {
                let input = &before[l - 1];
                let hw = g.hw();
                g.im2col(f, |c, i| &input[(c * f + i) * hw..][..hw], 1.0, col);
            }
            let out = &mut after[0];
            out.resize(g.oc * n, 0.0);
            matmul(g.oc, n, g.ckk(), out, false, &conv.w, g.ckk(), 1, col, n, 1);
            bias_leaky_planes(out, &conv.b, slope);
        }
        // Flatten as candle does (`[F, C·OH·OW]`, channel-major per frame).
        let (last, g) = match (self.outs.last(), net.convs.last()) {
            (Some(o), Some(c)) => (o, c.g),
            _ => return,
        };
        let (ohw, flat) = (g.ohw(), g.oc * g.ohw());
        self.x.resize(f * flat, 0.0);
        for c in 0..g.oc {
            for i in 0..f {
                self.x[i * flat + c * ohw..][..ohw]
                    .copy_from_slice(&last[(c * f + i) * ohw..][..ohw]);
            }
        }
        self.mlp.forward(&net.trunk, &self.x, f);
    }

    /// Backward of the current micro-chunk from `d_score[s]` (segments of `seg_len` frames),
    /// added to the gradients.
    fn backward(&mut self, net: &FusedCnn, d_score: &[f32], seg_len: usize) {
        let Some(last) = net.convs.last() else {
            return;
        };
        let f = self.mlp.r.len();
        self.mlp
            .backward(&net.trunk, &self.x, d_score, seg_len, Some(&mut self.gx));
        let (ohw, flat) = (last.g.ohw(), last.g.oc * last.g.ohw());
        self.g.resize(last.g.oc * f * ohw, 0.0);
        for c in 0..last.g.oc {
            for i in 0..f {
                self.g[(c * f + i) * ohw..][..ohw]
                    .copy_from_slice(&self.gx[i * flat + c * ohw..][..ohw]);
            }
        }
        let slope = net.trunk.slope;
        for (l, conv) in net.convs.iter().enumerate().rev() {
            let g = conv.g;
            let n = f * g.ohw();
            let (dw, db) = &mut self.grads[l];
            grad_leaky_db_planes(&mut self.g, &self.outs[l], slope, db);
            // dW[OC, CKK] += dZ[OC, N] · colᵀ (col read transposed through its strides).
            matmul(
                g.oc,
                g.ckk(),
                n,
                dw,
                true,
                &self.g,
                n,
                1,
                &self.cols[l],
                1,
                n,
            );
            if l == 0 {
                break;
            }
            // dcol[CKK, N] = Wᵀ · dZ, then scattered onto the previous activation.
            self.dcol.resize(g.ckk() * n, 0.0);
            matmul(
                g.ckk(),
                n,
                g.oc,
                &mut self.dcol,
                false,
                &conv.w,
                1,
                g.ckk(),
                &self.g,
                n,
                1,
            );
            self.g_prev.clear();
            self.g_prev.resize(g.c * f * g.hw(), 0.0);
            g.col2im(f, &self.dcol, &mut self.g_prev);
            std::mem::swap(&mut self.g, &mut self.g_prev);
        }
    }

    fn zero(&mut self) {
        for (dw, db) in self.grads.iter_mut().chain(self.mlp.grads.iter_mut()) {
            dw.fill(0.0);
            db.fill(0.0);
        }
        self.loss = 0.0;
    }

    /// Forward, Bradley–Terry loss and backward for this thread's pairs (`starts[p]` = the
    /// first frames of pair `p`'s two segments in `data`). `batch` is the whole batch's size
    /// (the loss is a mean over it).
    #[allow(clippy::too_many_arguments)]
    fn pairs(
        &mut self,
        net: &FusedCnn,
        data: &[u8],
        starts: &[[usize; 2]],
        labels: &[[f32; 2]],
        seg_len: usize,
        batch: usize,
        (micro, whole_pair): (usize, usize),
    ) {
        self.zero();
        let fr = net.frame;
        if 2 * seg_len <= whole_pair {
            let per_chunk = (micro / (2 * seg_len)).max(1);
            let mut d_score = Vec::with_capacity(2 * per_chunk);
            for (sc, yc) in starts.chunks(per_chunk).zip(labels.chunks(per_chunk)) {
                let views: Vec<&[u8]> = sc
                    .iter()
                    .flatten()
                    .flat_map(|&s| frame_views(data, fr, s, seg_len))
                    .collect();
                self.forward(net, &views);
                d_score.clear();
                for (p, y) in yc.iter().enumerate() {
                    let r = &self.mlp.r;
                    let s0: f32 = r[2 * p * seg_len..(2 * p + 1) * seg_len].iter().sum();
                    let s1: f32 = r[(2 * p + 1) * seg_len..(2 * p + 2) * seg_len].iter().sum();
                    let (loss, d0, d1) = bradley_terry_pair(s0, s1, *y, batch);
                    self.loss += loss;
                    d_score.extend([d0, d1]);
                }
                self.backward(net, &d_score, seg_len);
            }
            return;
        }
        // Segments longer than a micro-chunk: scores first, then the backward chunk by chunk
        // with every frame's loss gradient known (one extra forward pass).
        for (pair, y) in starts.iter().zip(labels) {
            let mut s = [0f32; 2];
            for (side, &start) in pair.iter().enumerate() {
                for lo in (0..seg_len).step_by(micro) {
                    let n = (seg_len - lo).min(micro);
                    self.forward(net, &frame_views(data, fr, start + lo, n));
                    s[side] += self.mlp.r.iter().sum::<f32>();
                }
            }
            let (loss, d0, d1) = bradley_terry_pair(s[0], s[1], *y, batch);
            self.loss += loss;
            for (&start, d) in pair.iter().zip([d0, d1]) {
                for lo in (0..seg_len).step_by(micro) {
                    let n = (seg_len - lo).min(micro);
                    self.forward(net, &frame_views(data, fr, start + lo, n));
                    self.backward(net, &[d], n);
                }
            }
        }
    }
}

/// Training state of one CNN ensemble member: the network, its optimiser and per-thread
/// buffers.
pub struct FusedCnnTrainer {
    pub net: FusedCnn,
    opt: AdamW,
    workers: Vec<CnnWorker>,
    /// Frames per micro-chunk and the longest pair kept in one chunk (smaller in the tests, to
    /// reach the long-segment path).
    micro: usize,
    whole_pair: usize,
}

impl FusedCnnTrainer {
    pub fn new(net: FusedCnn, lr: f64, weight_decay: f64) -> Self {
        let threads = rayon::current_num_threads().max(1);
        let sizes: Vec<_> = net
            .convs
            .iter()
            .map(|l| (l.w.len(), l.b.len()))
            .chain(net.trunk.layers.iter().map(|l| (l.w.len(), l.b.len())))
            .collect();
        Self {
            opt: AdamW::for_sizes(&sizes, lr, weight_decay),
            workers: (0..threads).map(|_| CnnWorker::new(&net)).collect(),
            net,
            micro: MICRO_FRAMES,
            whole_pair: WHOLE_PAIR_FRAMES,
        }
    }

    /// Loss (mean over the batch) and summed gradients, left in `workers[0]`.
    fn loss_and_grads(
        &mut self,
        data: &[u8],
        starts: &[[usize; 2]],
        seg_len: usize,
        labels: &[[f32; 2]],
    ) -> Result<f64> {
        let b = labels.len();
        if b == 0 || starts.len() != b || seg_len == 0 {
            return Err(data_err("batch segments do not match the labels"));
        }
        let flat: Vec<usize> = starts.iter().flatten().copied().collect();
        check_bounds(data, self.net.frame, &flat, seg_len)?;
        let parts = split(b, self.workers.len());
        let (net, sizes) = (&self.net, (self.micro, self.whole_pair));
        self.workers
            .par_iter_mut()
            .zip(parts.par_iter())
            .for_each(|(w, &(p0, p1))| {
                w.pairs(
                    net,
                    data,
                    &starts[p0..p1],
                    &labels[p0..p1],
                    seg_len,
                    b,
                    sizes,
                )
            });
        let (first, rest) = self.workers.split_at_mut(1);
        let head = &mut first[0];
        let mut loss = head.loss;
        for w in rest.iter() {
            loss += w.loss;
            let theirs = w.grads.iter().chain(&w.mlp.grads);
            for ((a, bias), (c, e)) in head
                .grads
                .iter_mut()
                .chain(head.mlp.grads.iter_mut())
                .zip(theirs)
            {
                add_assign(a, c);
                add_assign(bias, e);
            }
        }
        Ok(loss / b as f64)
    }

    /// One Bradley–Terry step on a batch of pairs whose segments start at `starts` (frame
    /// indices into `data`, `seg_len` frames each); returns the batch loss before the update.
    pub fn step_bradley_terry(
        &mut self,
        data: &[u8],
        starts: &[[usize; 2]],
        seg_len: usize,
        labels: &[[f32; 2]],
    ) -> Result<f64> {
        let loss = self.loss_and_grads(data, starts, seg_len, labels)?;
        let w0 = &self.workers[0];
        let grads = w0.grads.iter().chain(&w0.mlp.grads);
        let params = self
            .net
            .convs
            .iter_mut()
            .map(|l| (&mut l.w[..], &mut l.b[..]))
            .chain(
                self.net
                    .trunk
                    .layers
                    .iter_mut()
                    .map(|l| (&mut l.w[..], &mut l.b[..])),
            );
        self.opt.step_params(params, grads);
        Ok(loss)
    }
}

#[cfg(test)]
mod tests;
