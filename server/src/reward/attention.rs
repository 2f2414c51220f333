//! Fused multi-head attention for the Preference Transformer's CPU training: a candle custom
//! op (forward and backward) over the packed `qkv` projection.
//!
//! Why: composed from candle ops, attention on a paper-sized batch (128 segments × 4 heads ×
//! 200 query × 400 key tokens) materialises about ten 160 MB tensors per pass (scores, bias,
//! mask, softmax steps, dropout) forward and as many backward. Here each (segment, head) tile
//! of scores lives in a thread's cache from the score product to the value product; the
//! backward pass recomputes the tile instead of storing it (FlashAttention's trade, Dao et al.
//! 2022), and dropout masks are regenerated from a per-tile seed. The additive bias (the
//! relative-position table plus prior, `[heads, Tq, T]`) gets its gradient; the mask (causal,
//! episode ends, padding) is constant. Tested against the composed attention, gradients
//! included.
//!
//! The op has a CPU kernel only. [`FusedAttention::apply`] runs it on CPU tensors and
//! [`composed_attention`] on any other device; the composed version draws its dropout masks
//! from the same per-tile seeds ([`dropout_masks`]), so both compute the same numbers.

use std::sync::Arc;

use candle_core::{CpuStorage, CustomOp2, D, Layout, Shape, Storage, Tensor};
use gemm::{Parallelism, gemm};
use rayon::prelude::*;

use super::nn::FastRng;

/// Which tokens ask queries: `count` tokens `first, first + step, …`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct QueryRows {
    pub first: usize,
    pub step: usize,
    pub count: usize,
}

/// The op's constants.
#[derive(Clone, Debug)]
pub struct FusedAttention {
    pub batch: usize,
    /// Tokens (keys) per sequence.
    pub tokens: usize,
    pub heads: usize,
    /// Model width D (`qkv` is `[B, T, 3D]`).
    pub width: usize,
    pub queries: QueryRows,
    /// Additive mask `[nb, Tq, T]` with nb = 1 (shared) or B.
    pub mask: Arc<Vec<f32>>,
    pub mask_batches: usize,
    pub dropout: f32,
    /// Dropout seed (training); `None` in evaluation.
    pub seed: Option<u64>,
}

fn err(msg: impl Into<String>) -> candle_core::Error {
    candle_core::Error::Msg(msg.into())
}

/// The dropout seed of tile (sequence `b`, head `h`) from the op's seed.
fn tile_seed(seed: u64, heads: usize, b: usize, h: usize) -> u64 {
    seed ^ ((b * heads + h) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// The fused op's dropout masks for all tiles, `batch · heads` tiles of `tile` values (the
/// `[B, H, Tq, T]` layout), for the composed path.
pub fn dropout_masks(seed: u64, batch: usize, heads: usize, tile: usize, p: f32) -> Vec<f32> {
    let mut m = vec![0f32; batch * heads * tile];
    for (i, t) in m.chunks_mut(tile.max(1)).enumerate() {
        FastRng::new(tile_seed(seed, heads, i / heads, i % heads)).fill_dropout(t, p);
    }
    m
}

/// The attention of [`FusedAttention`] composed from candle ops (differentiable on every
/// device): `qkv` `[B, T, 3D]`, `bias` (none, `[H, Tq, T]` or `[1, H, Tq, T]`), `mask`
/// additive and broadcastable to `[B, H, Tq, T]`; dropout with the fused op's masks when
/// `seed` is set.
pub fn composed_attention(
    qkv: &Tensor,
    bias: Option<&Tensor>,
    mask: &Tensor,
    queries: QueryRows,
    heads: usize,
    dropout: f32,
    seed: Option<u64>,
) -> candle_core::Result<Tensor> {
    let (b, t, d3) = qkv.dims3()?;
    let d = d3 / 3;
    if heads == 0 || !d.is_multiple_of(heads) {
        return Err(err(
            "composed attention: width is not a multiple of the heads",
        ));
    }
    let (hd, tq) = (d / heads, queries.count);
    let q = qkv.narrow(2, 0, d)?;
    let q = if queries.first == 0 && queries.step == 1 && tq == t {
        q
    } else {
        let rows: Vec<u32> = (0..tq)
            .map(|i| (queries.first + i * queries.step) as u32)
            .collect();
        q.contiguous()?
            .index_select(&Tensor::new(rows.as_slice(), qkv.device())?, 1)?
    };
    let split = |z: Tensor, len: usize| -> candle_core::Result<Tensor> {
        z.reshape((b, len, heads, hd))?
            .transpose(1, 2)?
            .contiguous()
    };
    let q = split(q, tq)?;
    let k = split(qkv.narrow(2, d, d)?, t)?;
    let v = split(qkv.narrow(2, 2 * d, d)?, t)?;
    let att = (q.matmul(&k.t()?)? * (1.0 / (hd as f64).sqrt()))?;
    let att = match bias {
        Some(bias) if bias.rank() == 3 => att.broadcast_add(&bias.unsqueeze(0)?)?,
        Some(bias) => att.broadcast_add(bias)?,
        None => att,
    };
    let att = att.broadcast_add(mask)?;
    // candle-nn's `softmax_last_dim` has no backward; this one is composed.
    let att = candle_nn::ops::softmax(&att, D::Minus1)?;
    let att = match seed.filter(|_| dropout > 0.0) {
        Some(seed) => {
            let m = dropout_masks(seed, b, heads, tq * t, dropout);
            (att * Tensor::from_vec(m, (b, heads, tq, t), qkv.device())?)?
        }
        None => att,
    };
    att.matmul(&v)?.transpose(1, 2)?.reshape((b, tq, d))
}
/// The contiguous f32 data of a CPU storage under `layout`.
fn f32_data<'a>(s: &'a CpuStorage, layout: &Layout) -> candle_core::Result<&'a [f32]> {
    let CpuStorage::F32(v) = s else {
        return Err(err("fused attention expects f32"));
    };
    match layout.contiguous_offsets() {
        Some((a, b)) => Ok(&v[a..b]),
        None => Err(err("fused attention expects contiguous inputs")),
    }
}

/// gemm on this thread: `dst = beta·lhs·rhs (+ dst when accumulate)`, strides in elements.
#[allow(clippy::too_many_arguments)]
pub(super) unsafe fn mm(
    m: usize,
    n: usize,
    k: usize,
    dst: *mut f32,
    dst_rs: usize,
    accumulate: bool,
    lhs: *const f32,
    lhs_rs: usize,
    lhs_cs: usize,
    rhs: *const f32,
    rhs_rs: usize,
    rhs_cs: usize,
    beta: f32,
) {
    // SAFETY: the caller guarantees the pointers cover the m×k, k×n and m×n views.
    unsafe {
        gemm(
            m,
            n,
            k,
            dst,
            1,
            dst_rs as isize,
            accumulate,
            lhs,
            lhs_cs as isize,
            lhs_rs as isize,
            rhs,
            rhs_cs as isize,
            rhs_rs as isize,
            1.0,
            beta,
            false,
            false,
            false,
            Parallelism::None,
        )
    }
}

/// `row += bias + mask`, then softmax in place.
fn softmax_row(row: &mut [f32], brow: &[f32], mrow: &[f32]) {
    let mut mx = f32::NEG_INFINITY;
    for ((v, &bv), &mv) in row.iter_mut().zip(brow).zip(mrow) {
        *v += bv + mv;
        mx = mx.max(*v);
    }
    let mut sum = 0f32;
    for v in row.iter_mut() {
        // Masked entries (−1e9) are exactly zero after the exponential: skip exp.
        *v = if *v - mx < -80.0 {
            0.0
        } else {
            (*v - mx).exp()
        };
        sum += *v;
    }
    let inv = 1.0 / sum;
    row.iter_mut().for_each(|v| *v *= inv);
}

/// A mask entry at or below this is a masked key (the model uses −1e9): its probability is
/// exactly zero whenever its row has any key that is not masked.
const MASKED_BELOW: f32 = -1e8;

/// Query rows per task of the blocked forward pass.
const ROW_BLOCK: usize = 32;

/// The keys `lo..hi` outside of which every row of `rows` (`[n, T]` mask rows) is masked, or
/// all keys when some row is masked everywhere (its softmax is uniform over all T keys, as in
/// the tiled pass).
fn key_span(rows: &[f32], t: usize) -> (usize, usize) {
    let (mut lo, mut hi) = (t, 0);
    for row in rows.chunks_exact(t) {
        match (
            row.iter().position(|&m| m > MASKED_BELOW),
            row.iter().rposition(|&m| m > MASKED_BELOW),
        ) {
            (Some(a), Some(z)) => {
                lo = lo.min(a);
                hi = hi.max(z + 1);
            }
            _ => return (0, t),
        }
    }
    if lo >= hi { (0, t) } else { (lo, hi) }
}

impl FusedAttention {
    fn tq(&self) -> usize {
        self.queries.count
    }

    fn head_dim(&self) -> usize {
        self.width / self.heads
    }

    /// Whether this pass drops out attention (training with a seed and a rate above 0).
    fn drops_out(&self) -> bool {
        self.seed.is_some() && self.dropout > 0.0
    }

    fn tile_seed(&self, b: usize, h: usize) -> Option<u64> {
        self.seed
            .filter(|_| self.drops_out())
            .map(|s| tile_seed(s, self.heads, b, h))
    }

    /// Softmax probabilities of tile (b, h) into `p` (`[Tq, T]`), and the dropped-out copy into
    /// `pd` when dropout is on. Returns whether `pd` was written.
    fn probs(
        &self,
        qkv: &[f32],
        bias: &[f32],
        b: usize,
        h: usize,
        p: &mut [f32],
        pd: &mut [f32],
    ) -> bool {
        let (t, tq, d, hd) = (self.tokens, self.tq(), self.width, self.head_dim());
        let row3 = 3 * d;
        let base = b * t * row3;
        let q0 = base + self.queries.first * row3 + h * hd;
        let k0 = base + d + h * hd;
        let scale = 1.0 / (hd as f32).sqrt();
        // SAFETY: q rows `first + i·step` (< T) and all T key rows of sequence b, head h.
        unsafe {
            mm(
                tq,
                t,
                hd,
                p.as_mut_ptr(),
                t,
                false,
                qkv.as_ptr().add(q0),
                self.queries.step * row3,
                1,
                qkv.as_ptr().add(k0),
                1,
                row3,
                scale,
            );
        }
        let bias = &bias[h * tq * t..(h + 1) * tq * t];
        let mb = if self.mask_batches == 1 { 0 } else { b };
        let mask = &self.mask[mb * tq * t..(mb + 1) * tq * t];
        for ((row, brow), mrow) in p
            .chunks_exact_mut(t)
            .zip(bias.chunks_exact(t))
            .zip(mask.chunks_exact(t))
        {
            softmax_row(row, brow, mrow);
        }
        match self.tile_seed(b, h) {
            Some(seed) => {
                FastRng::new(seed).fill_dropout(pd, self.dropout);
                pd.iter_mut().zip(p.iter()).for_each(|(m, &pv)| *m *= pv);
                true
            }
            None => false,
        }
    }

    fn check(&self, qkv: &[f32], bias: &[f32]) -> candle_core::Result<()> {
        let (t, tq) = (self.tokens, self.tq());
        if qkv.len() != self.batch * t * 3 * self.width
            || bias.len() != self.heads * tq * t
            || self.mask.len() != self.mask_batches * tq * t
            || !self.width.is_multiple_of(self.heads)
            || (tq > 0 && self.queries.first + (tq - 1) * self.queries.step >= t)
        {
            return Err(err("fused attention: inconsistent shapes"));
        }
        Ok(())
    }

    /// `y = softmax(q kᵀ/√d + bias + mask) v` per head, `[B, Tq, D]`.
    pub fn forward_data(&self, qkv: &[f32], bias: &[f32]) -> candle_core::Result<Vec<f32>> {
        self.check(qkv, bias)?;
        if !self.drops_out() {
            return Ok(self.forward_blocked(qkv, bias));
        }
        let (t, tq, d, hd) = (self.tokens, self.tq(), self.width, self.head_dim());
        let mut y = vec![0f32; self.batch * tq * d];
        y.par_chunks_mut(tq * d).enumerate().for_each_init(
            || (vec![0f32; tq * t], vec![0f32; tq * t]),
            |(p, pd), (b, yb)| {
                for h in 0..self.heads {
                    let dropped = self.probs(qkv, bias, b, h, p, pd);
                    let probs: &[f32] = if dropped { pd } else { p };
                    let v0 = b * t * 3 * d + 2 * d + h * hd;
                    // SAFETY: probs is Tq×T, v rows of sequence b, yb is Tq×D (head h columns).
                    unsafe {
                        mm(
                            tq,
                            hd,
                            t,
                            yb.as_mut_ptr().add(h * hd),
                            d,
                            false,
                            probs.as_ptr(),
                            t,
                            1,
                            qkv.as_ptr().add(v0),
                            3 * d,
                            1,
                            1.0,
                        );
                    }
                }
            },
        );
        Ok(y)
    }

    /// The forward pass without dropout, in tasks of [`ROW_BLOCK`] query rows of one sequence:
    /// each task multiplies only the keys its rows can see ([`key_span`]), so a causal or banded
    /// mask (relabelling attends H steps back over a chunk of thousands of tokens) skips the
    /// masked part of the score and value products, and a single long sequence still spreads
    /// over every core. Same numbers as the tiled pass up to summation order.
    fn forward_blocked(&self, qkv: &[f32], bias: &[f32]) -> Vec<f32> {
        let (t, tq, d, hd) = (self.tokens, self.tq(), self.width, self.head_dim());
        let row3 = 3 * d;
        let scale = 1.0 / (hd as f32).sqrt();
        let mut y = vec![0f32; self.batch * tq * d];
        if tq == 0 {
            return y;
        }
        y.par_chunks_mut(tq * d)
            .enumerate()
            .flat_map(|(b, yb)| {
                yb.par_chunks_mut(ROW_BLOCK * d)
                    .enumerate()
                    .map(move |(k, yk)| (b, k * ROW_BLOCK, yk))
            })
            .for_each_init(
                || vec![0f32; ROW_BLOCK * t],
                |p, (b, r0, yk)| {
                    let nr = yk.len() / d;
                    let mb = if self.mask_batches == 1 { 0 } else { b };
                    let mask = &self.mask[(mb * tq + r0) * t..(mb * tq + r0 + nr) * t];
                    let (lo, hi) = key_span(mask, t);
                    let kn = hi - lo;
                    let p = &mut p[..nr * kn];
                    let base = b * t * row3;
                    let q0 = base + (self.queries.first + r0 * self.queries.step) * row3;
                    for h in 0..self.heads {
                        // SAFETY: query rows r0.. of the block and key/value rows lo..hi of
                        // sequence b (all < T), head h's columns; p is nr×kn, yk nr×D.
                        unsafe {
                            mm(
                                nr,
                                kn,
                                hd,
                                p.as_mut_ptr(),
                                kn,
                                false,
                                qkv.as_ptr().add(q0 + h * hd),
                                self.queries.step * row3,
                                1,
                                qkv.as_ptr().add(base + lo * row3 + d + h * hd),
                                1,
                                row3,
                                scale,
                            );
                        }
                        let hb = &bias[(h * tq + r0) * t..(h * tq + r0 + nr) * t];
                        for (i, row) in p.chunks_exact_mut(kn).enumerate() {
                            let span = i * t + lo..i * t + hi;
                            softmax_row(row, &hb[span.clone()], &mask[span]);
                        }
                        unsafe {
                            mm(
                                nr,
                                hd,
                                kn,
                                yk.as_mut_ptr().add(h * hd),
                                d,
                                false,
                                p.as_ptr(),
                                kn,
                                1,
                                qkv.as_ptr().add(base + lo * row3 + 2 * d + h * hd),
                                row3,
                                1,
                                1.0,
                            );
                        }
                    }
                },
            );
        y
    }

    /// Gradients `(d qkv, d bias)` from `dy` (`[B, Tq, D]`).
    pub fn backward_data(
        &self,
        qkv: &[f32],
        bias: &[f32],
        dy: &[f32],
    ) -> candle_core::Result<(Vec<f32>, Vec<f32>)> {
        self.check(qkv, bias)?;
        let (t, tq, d, hd) = (self.tokens, self.tq(), self.width, self.head_dim());
        if dy.len() != self.batch * tq * d {
            return Err(err("fused attention: gradient has the wrong shape"));
        }
        let row3 = 3 * d;
        let scale = 1.0 / (hd as f32).sqrt();
        let mut dqkv = vec![0f32; qkv.len()];
        let tile = tq * t;
        let dbias = dqkv
            .par_chunks_mut(t * row3)
            .enumerate()
            .fold(
                || {
                    (
                        vec![0f32; self.heads * tile],
                        vec![0f32; tile],
                        vec![0f32; tile],
                        vec![0f32; tile],
                    )
                },
                |(mut acc, mut p, mut pd, mut g), (b, db)| {
                    let base = b * t * row3;
                    for h in 0..self.heads {
                        let dropped = self.probs(qkv, bias, b, h, &mut p, &mut pd);
                        let dy0 = b * tq * d + h * hd;
                        let v0 = base + 2 * d + h * hd;
                        // g = dY · Vᵀ  (gradient of the dropped-out probabilities)
                        // SAFETY (all products below): views inside sequence b's rows of qkv,
                        // dy and db, and the Tq×T tiles.
                        unsafe {
                            mm(
                                tq,
                                t,
                                hd,
                                g.as_mut_ptr(),
                                t,
                                false,
                                dy.as_ptr().add(dy0),
                                d,
                                1,
                                qkv.as_ptr().add(v0),
                                1,
                                row3,
                                1.0,
                            );
                            // dV = probsᵀ · dY
                            let probs: &[f32] = if dropped { &pd } else { &p };
                            mm(
                                t,
                                hd,
                                tq,
                                db.as_mut_ptr().add(2 * d + h * hd),
                                row3,
                                false,
                                probs.as_ptr(),
                                1,
                                t,
                                dy.as_ptr().add(dy0),
                                d,
                                1,
                                1.0,
                            );
                        }
                        if dropped {
                            // pd = P ⊙ m, so m = pd / P where P > 0; regenerate it instead.
                            let mut m = std::mem::take(&mut pd);
                            FastRng::new(self.tile_seed(b, h).unwrap_or(0))
                                .fill_dropout(&mut m, self.dropout);
                            g.iter_mut().zip(&m).for_each(|(gv, &mv)| *gv *= mv);
                            pd = m;
                        }
                        // dS = P ⊙ (dP − rowsum(dP ⊙ P))
                        for (grow, prow) in g.chunks_exact_mut(t).zip(p.chunks_exact(t)) {
                            let dot: f32 = grow.iter().zip(prow).map(|(a, b)| a * b).sum();
                            grow.iter_mut()
                                .zip(prow)
                                .for_each(|(gv, &pv)| *gv = pv * (*gv - dot));
                        }
                        acc[h * tile..(h + 1) * tile]
                            .iter_mut()
                            .zip(&g)
                            .for_each(|(a, &v)| *a += v);
                        let q0 = self.queries.first * row3 + h * hd;
                        unsafe {
                            // dQ = dS · K · scale, into the query rows
                            mm(
                                tq,
                                hd,
                                t,
                                db.as_mut_ptr().add(q0),
                                self.queries.step * row3,
                                true,
                                g.as_ptr(),
                                t,
                                1,
                                qkv.as_ptr().add(base + d + h * hd),
                                row3,
                                1,
                                scale,
                            );
                            // dK = dSᵀ · Q · scale
                            mm(
                                t,
                                hd,
                                tq,
                                db.as_mut_ptr().add(d + h * hd),
                                row3,
                                false,
                                g.as_ptr(),
                                1,
                                t,
                                qkv.as_ptr().add(base + q0),
                                self.queries.step * row3,
                                1,
                                scale,
                            );
                        }
                    }
                    (acc, p, pd, g)
                },
            )
            .map(|(acc, ..)| acc)
            .reduce(
                || vec![0f32; self.heads * tile],
                |mut a, b| {
                    a.iter_mut().zip(&b).for_each(|(x, y)| *x += y);
                    a
                },
            );
        Ok((dqkv, dbias))
    }

    /// Apply to tensors `qkv` `[B, T, 3D]` and `bias` (`[H, Tq, T]` or `[1, H, Tq, T]`): the
    /// fused op on the CPU, [`composed_attention`] with the same mask and dropout elsewhere.
    pub fn apply(self, qkv: &Tensor, bias: &Tensor) -> candle_core::Result<Tensor> {
        if !qkv.device().is_cpu() {
            let mask = Tensor::from_slice(
                self.mask.as_slice(),
                (self.mask_batches, 1, self.tq(), self.tokens),
                qkv.device(),
            )?;
            return composed_attention(
                qkv,
                Some(bias),
                &mask,
                self.queries,
                self.heads,
                self.dropout,
                self.seed,
            );
        }
        qkv.contiguous()?.apply_op2(&bias.contiguous()?, self)
    }
}

fn cpu_f32(t: &Tensor) -> candle_core::Result<Vec<f32>> {
    let (storage, layout) = t.storage_and_layout();
    match &*storage {
        Storage::Cpu(s) => Ok(f32_data(s, layout)?.to_vec()),
        _ => Err(err("fused attention runs on the CPU")),
    }
}

impl CustomOp2 for FusedAttention {
    fn name(&self) -> &'static str {
        "fused-attention"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> candle_core::Result<(CpuStorage, Shape)> {
        let y = self.forward_data(f32_data(s1, l1)?, f32_data(s2, l2)?)?;
        Ok((
            CpuStorage::F32(y),
            Shape::from((self.batch, self.tq(), self.width)),
        ))
    }

    fn bwd(
        &self,
        qkv: &Tensor,
        bias: &Tensor,
        _res: &Tensor,
        grad: &Tensor,
    ) -> candle_core::Result<(Option<Tensor>, Option<Tensor>)> {
        let (dq, db) = self.backward_data(
            &cpu_f32(qkv)?,
            &cpu_f32(bias)?,
            &cpu_f32(&grad.contiguous()?)?,
        )?;
        Ok((
            Some(Tensor::from_vec(dq, qkv.shape(), qkv.device())?),
            Some(Tensor::from_vec(db, bias.shape(), bias.device())?),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{Device, Var};

    fn uniform(rng: &mut FastRng, n: usize, scale: f32) -> Vec<f32> {
        (0..n)
            .map(|_| ((rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0) * scale)
            .collect()
    }

    /// The composed version with the op's own mask and dropout seeds.
    fn reference(op: &FusedAttention, qkv: &Tensor, bias: &Tensor) -> candle_core::Result<Tensor> {
        let mask = Tensor::from_slice(
            op.mask.as_slice(),
            (op.mask_batches, 1, op.queries.count, op.tokens),
            &Device::Cpu,
        )?;
        composed_attention(
            qkv,
            Some(bias),
            &mask,
            op.queries,
            op.heads,
            op.dropout,
            op.seed,
        )
    }

    fn check(queries: QueryRows, per_batch_mask: bool, dropout: f32) -> candle_core::Result<()> {
        let nb = if per_batch_mask { 3 } else { 1 };
        check_masked(3, 10, queries, nb, dropout, |e, qt, kt| {
            // causal, and per sequence a different cut (an episode start)
            let cut = if per_batch_mask { e } else { 0 };
            kt > qt || (kt < cut && qt >= cut)
        })
    }

    /// Fused vs composed on `b` sequences of `t` tokens, with `masked(sequence, query token,
    /// key token)` giving the mask (`nb` = 1: shared by all sequences).
    fn check_masked(
        b: usize,
        t: usize,
        queries: QueryRows,
        nb: usize,
        dropout: f32,
        masked: impl Fn(usize, usize, usize) -> bool,
    ) -> candle_core::Result<()> {
        let (d, h) = (8, 2);
        let tq = queries.count;
        let mut rng = FastRng::new(5);
        let qkv = Var::from_vec(
            uniform(&mut rng, b * t * 3 * d, 1.5),
            (b, t, 3 * d),
            &Device::Cpu,
        )?;
        let bias = Var::from_vec(uniform(&mut rng, h * tq * t, 0.5), (h, tq, t), &Device::Cpu)?;
        let mut mask = vec![0f32; nb * tq * t];
        for e in 0..nb {
            for i in 0..tq {
                let qt = queries.first + i * queries.step;
                for kt in 0..t {
                    if masked(e, qt, kt) {
                        mask[(e * tq + i) * t + kt] = -1e9;
                    }
                }
            }
        }
        let op = FusedAttention {
            batch: b,
            tokens: t,
            heads: h,
            width: d,
            queries,
            mask: Arc::new(mask),
            mask_batches: nb,
            dropout,
            seed: Some(77),
        };
        let got = op.clone().apply(qkv.as_tensor(), bias.as_tensor())?;
        let want = reference(&op, qkv.as_tensor(), bias.as_tensor())?;
        let diff = (&got - &want)?.abs()?.max_all()?.to_scalar::<f32>()?;
        assert!(diff < 1e-5, "forward differs by {diff}");
        // A loss that weights every output differently.
        let w = Tensor::from_vec(uniform(&mut rng, b * tq * d, 1.0), (b, tq, d), &Device::Cpu)?;
        let g_got = (&got * &w)?.sum_all()?.backward()?;
        let g_want = (&want * &w)?.sum_all()?.backward()?;
        for (name, var) in [("qkv", &qkv), ("bias", &bias)] {
            let a = g_got
                .get(var)
                .expect("grad")
                .flatten_all()?
                .to_vec1::<f32>()?;
            let e = g_want
                .get(var)
                .expect("grad")
                .flatten_all()?
                .to_vec1::<f32>()?;
            for (i, (x, y)) in a.iter().zip(&e).enumerate() {
                assert!(
                    (x - y).abs() < 1e-4,
                    "{name}[{i}]: fused {x} vs composed {y}"
                );
            }
        }
        Ok(())
    }

    #[test]
    fn fused_attention_matches_composed_forward_and_gradients() -> candle_core::Result<()> {
        let all = QueryRows {
            first: 0,
            step: 1,
            count: 10,
        };
        let actions = QueryRows {
            first: 3,
            step: 2,
            count: 3,
        };
        check(all, false, 0.0)?;
        check(actions, true, 0.0)?;
        check(all, true, 0.3)?;
        check(actions, false, 0.3)
    }

    /// The blocked forward pass over several row blocks: a band (relabelling's window), an
    /// episode start inside the sequence, and a padding row with every key masked.
    #[test]
    fn blocked_forward_matches_composed_with_bands_and_masked_rows() -> candle_core::Result<()> {
        let t = 3 * ROW_BLOCK + 7;
        let all = QueryRows {
            first: 0,
            step: 1,
            count: t,
        };
        check_masked(2, t, all, 2, 0.0, |e, qt, kt| {
            let start = if e == 1 && qt >= 40 { 40 } else { 0 };
            kt > qt || qt - kt >= 9 || kt < start || qt == 50
        })?;
        let actions = QueryRows {
            first: 11,
            step: 2,
            count: (t - 12) / 2,
        };
        check_masked(1, t, actions, 1, 0.0, |_, qt, kt| {
            kt > qt || qt - kt >= 2 * 5
        })
    }
}
