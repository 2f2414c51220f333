//! Relabeling with a one-layer Preference Transformer as plain f32 kernels on the CPU, exactly
//! the per-window definition of the module header, at the work it needs and no more.
//!
//! With one layer and positions that are episode timesteps, a token's key and value do not
//! depend on the window that reads them, so they are computed once per token and kept for
//! the next H-1 steps (across pushed chunks too); the query, the feed-forward part and the
//! reward column are computed for the action token of each new step only. Per step that is
//! 2 tokens' embedding, layer norm and key/value products, one query, attention over at most
//! 2H keys, and one token's projection and feed-forward: about 1.1M multiply-adds with the
//! paper's sizes, where the banded candle pass recomputes the context's whole projection
//! every chunk (about 1.5M) and pays a tensor per op. The products are `gemm` calls on blocks
//! of steps spread over the rayon pool; the layer norms and GELU are the fused ops' own row
//! kernels ([`super::super::ops`]), so the numbers are the candle path's up to summation
//! order (tests: `reward::tests::fused_transformer_relabel_equals_every_window`).

use candle_nn::Linear;
use gemm::{Parallelism, gemm};
use rayon::prelude::*;

use super::super::attention::mm;
use super::super::error::{Result, data_err};
use super::super::nn::LayerNorm;
use super::super::ops::{gelu_chunk, ln_row};
use super::super::simd::simd_kernel;
use super::{EpisodeClock, PreferenceTransformer};

/// Steps per parallel task of the row-wise passes and the attention.
const ROWS: usize = 64;
/// Query steps per attention product; their keys span the first one's window to the last.
const QUERY_BLOCK: usize = 32;

/// A layer norm's scale, shift and epsilon.
struct Norm {
    w: Vec<f32>,
    b: Vec<f32>,
    eps: f32,
}

impl Norm {
    fn of(ln: &LayerNorm) -> Result<Self> {
        let (w, b, eps) = ln.parts();
        Ok(Self {
            w: w.flatten_all()?.to_vec1()?,
            b: b.flatten_all()?.to_vec1()?,
            eps,
        })
    }

    /// One row `x` into `y`.
    fn row(&self, x: &[f32], y: &mut [f32]) {
        ln_row(x, &self.w, &self.b, self.eps, y);
    }

    /// Every `w.len()`-wide row of `x` into `y`.
    fn rows(&self, x: &[f32], y: &mut [f32]) {
        let d = self.w.len();
        for (xr, yr) in x.chunks_exact(d).zip(y.chunks_exact_mut(d)) {
            self.row(xr, yr);
        }
    }
}

/// [`Norm::rows`] over the rayon pool.
fn rows_par(norm: &Norm, x: &[f32], y: &mut [f32]) {
    let d = norm.w.len();
    y.par_chunks_mut(ROWS * d)
        .zip(x.par_chunks(ROWS * d))
        .for_each(|(yb, xb)| norm.rows(xb, yb));
}

/// A linear layer as candle keeps it: weight `[out, in]`, bias `[out]`.
struct Dense {
    w: Vec<f32>,
    b: Vec<f32>,
    inp: usize,
    out: usize,
}

impl Dense {
    /// Output rows `lo..lo + count` of `l` (a slice of a packed projection).
    fn rows_of(l: &Linear, lo: usize, count: usize) -> Result<Self> {
        let (out, inp) = l.weight().dims2()?;
        if lo + count > out {
            return Err(data_err("projection slice out of range"));
        }
        let w = l.weight().narrow(0, lo, count)?.flatten_all()?.to_vec1()?;
        let b = match l.bias() {
            Some(b) => b.narrow(0, lo, count)?.to_vec1()?,
            None => vec![0.0; count],
        };
        Ok(Self {
            w,
            b,
            inp,
            out: count,
        })
    }

    fn of(l: &Linear) -> Result<Self> {
        let (out, _) = l.weight().dims2()?;
        Self::rows_of(l, 0, out)
    }

    /// `y[m, out] = x[m, in] · Wᵀ + b`, the rows of `x` `x_rs` elements apart, one product
    /// over the rayon pool: the weights are packed once per call, so a call covers a whole
    /// push (with 64-row calls, packing `W` cost as much as the product).
    fn apply(&self, m: usize, x: &[f32], x_rs: usize, y: &mut [f32]) {
        if m == 0 {
            return;
        }
        let (inp, out) = (self.inp, self.out);
        assert!(
            x.len() >= (m - 1) * x_rs + inp && y.len() >= m * out && x_rs >= inp,
            "dense layer: buffers too short"
        );
        y[..m * out].par_chunks_mut(out * ROWS).for_each(|yb| {
            yb.chunks_exact_mut(out)
                .for_each(|r| r.copy_from_slice(&self.b))
        });
        let threads = rayon::current_num_threads();
        let par = if threads > 1 && m * out * inp >= 1 << 18 {
            Parallelism::Rayon(threads)
        } else {
            Parallelism::None
        };
        // SAFETY: checked above: x covers m rows of `inp` values `x_rs` apart, y m rows of
        // `out`, and w is `[out, inp]` read as its transpose.
        unsafe {
            gemm(
                m,
                out,
                inp,
                y.as_mut_ptr(),
                1,
                out as isize,
                true,
                x.as_ptr(),
                1,
                x_rs as isize,
                self.w.as_ptr(),
                inp as isize,
                1,
                1.0,
                1.0,
                false,
                false,
                false,
                par,
            );
        }
    }
}

/// Buffers of one push, kept for the next (a push allocates nothing once they have grown).
#[derive(Default)]
struct Scratch {
    es: Vec<f32>,
    ea: Vec<f32>,
    x: Vec<f32>,
    h: Vec<f32>,
    q: Vec<f32>,
    xa: Vec<f32>,
    att: Vec<f32>,
    x1: Vec<f32>,
    h2: Vec<f32>,
    f: Vec<f32>,
    g: Vec<f32>,
}

/// `v` as `len` values (contents unspecified: every caller overwrites them).
fn sized(v: &mut Vec<f32>, len: usize) -> &mut [f32] {
    v.resize(len, 0.0);
    &mut v[..len]
}

/// The kernel of one ensemble member, with the keys and values of the current episode's last
/// H-1 steps carried from one push to the next.
pub struct FusedRelabel {
    d: usize,
    heads: usize,
    ff: usize,
    window: usize,
    max_pos: usize,
    obs_dim: usize,
    act_dim: usize,
    reward_tanh: bool,
    obs_embed: Dense,
    act_embed: Dense,
    pos: Vec<f32>,
    ln_e: Norm,
    ln1: Norm,
    q: Dense,
    kv: Dense,
    proj: Dense,
    ln2: Norm,
    fc: Dense,
    fc_proj: Dense,
    ln_f: Norm,
    w_r: Vec<f32>,
    b_r: f32,
    /// Score bias of an action-token query (the relative-position table plus its recency
    /// prior) per head, in key-token order: entry `2 (window - 1 - distance) + key type`
    /// (state 0, action 1), so a query's keys read one contiguous run of it.
    bias: Vec<f32>,
    /// Key|value rows (`2d` each) of the context's tokens, two per step.
    ctx_kv: Vec<f32>,
    /// Episode ids of the context's steps.
    ctx_ep: Vec<u32>,
    /// Timestep and episode of the next step pushed.
    clock: EpisodeClock,
    scratch: Scratch,
}

impl FusedRelabel {
    /// The kernel for `m` relabeling with windows of `window` steps; `None` for models it does
    /// not cover (more than one layer; non-CPU or `fused_cpu = false` models keep the candle
    /// path, which is what they train with).
    pub fn new(m: &PreferenceTransformer, window: usize) -> Result<Option<Self>> {
        let [block] = m.blocks.as_slice() else {
            return Ok(None);
        };
        if !m.fused() || window == 0 {
            return Ok(None);
        }
        let d = m.cfg.embd_dim;
        let heads = block.n_head;
        let max_rel = block.max_rel;
        let mut bias = vec![0f32; heads * 2 * window];
        let w2 = 2 * window;
        if let Some(table) = &block.rel_bias {
            let table: Vec<f32> = table.flatten_all()?.to_vec1()?;
            for h in 0..heads {
                let slope = 0.5f32.powi(h as i32);
                for kt in 0..2 {
                    for dist in 0..window {
                        let dd = dist.min(max_rel - 1);
                        // Query type 1 (action): pair (1, kt) as `Block::bias` indexes it.
                        let v = table[h * 4 * max_rel + (2 + kt) * max_rel + dd];
                        bias[h * w2 + 2 * (window - 1 - dist) + kt] = v - slope * dd as f32;
                    }
                }
            }
        }
        let (pref_out, _) = m.pref.weight().dims2()?;
        let reward = Dense::rows_of(&m.pref, pref_out - 1, 1)?;
        let (obs_dim, act_dim) = (m.obs_embed.weight().dims2()?.1, m.act_dim);
        Ok(Some(Self {
            d,
            heads,
            ff: m.cfg.ff_dim,
            window,
            max_pos: m.cfg.max_positions,
            obs_dim,
            act_dim,
            reward_tanh: m.cfg.reward_tanh,
            obs_embed: Dense::of(&m.obs_embed)?,
            act_embed: Dense::of(&m.act_embed)?,
            pos: m.pos_embed.flatten_all()?.to_vec1()?,
            ln_e: Norm::of(&m.embed_ln)?,
            ln1: Norm::of(&block.ln1)?,
            q: Dense::rows_of(&block.c_attn, 0, d)?,
            kv: Dense::rows_of(&block.c_attn, d, 2 * d)?,
            proj: Dense::of(&block.c_proj)?,
            ln2: Norm::of(&block.ln2)?,
            fc: Dense::of(&block.fc)?,
            fc_proj: Dense::of(&block.fc_proj)?,
            ln_f: Norm::of(&m.ln_f)?,
            w_r: reward.w,
            b_r: reward.b[0],
            bias,
            ctx_kv: Vec::new(),
            ctx_ep: Vec::new(),
            clock: EpisodeClock::default(),
            scratch: Scratch::default(),
        }))
    }

    /// Rewards of the next `n` steps (`obs` `[n, obs_dim]`, `act` `[n, act_dim]`, `ends` the
    /// episode ends or empty when none ends here).
    pub fn push(&mut self, obs: &[f32], act: &[f32], ends: &[bool], n: usize) -> Result<Vec<f32>> {
        let (d, od, ad) = (self.d, self.obs_dim, self.act_dim);
        if obs.len() != n * od || act.len() != n * ad || (!ends.is_empty() && ends.len() != n) {
            return Err(data_err(
                "observation/action arrays do not match the model's sizes",
            ));
        }
        let c = self.ctx_ep.len();
        let l = c + n;
        let mut ep = std::mem::take(&mut self.ctx_ep);
        let mut pos = Vec::with_capacity(n);
        self.clock.advance(n, ends, |t, e| {
            pos.push((t as usize).min(self.max_pos - 1));
            ep.push(e);
        });
        // First step of each new step's window, within the buffer (context first).
        let mut lo = Vec::with_capacity(n);
        let mut first = 0;
        for g in 0..l {
            if g > 0 && ep[g] != ep[g - 1] {
                first = g;
            }
            if g >= c {
                lo.push(first.max((g + 1).saturating_sub(self.window)));
            }
        }
        let d2 = 2 * d;
        let mut kv = std::mem::take(&mut self.ctx_kv);
        kv.resize(2 * l * d2, 0.0);
        let mut sc = std::mem::take(&mut self.scratch);
        self.tokens(obs, act, &pos, &mut kv[2 * c * d2..], &mut sc);
        let mut r = vec![0f32; n];
        self.outputs(c, &lo, &kv, &mut sc, &mut r);
        self.scratch = sc;
        let keep = l.min(self.window - 1);
        kv.drain(..2 * (l - keep) * d2);
        self.ctx_kv = kv;
        self.ctx_ep = ep[l - keep..].to_vec();
        Ok(r)
    }

    /// Embeddings of the new steps' two tokens each: their keys and values into `kv`, the
    /// action tokens' queries into `sc.q` and their embeddings (the residual stream) into
    /// `sc.xa`.
    fn tokens(&self, obs: &[f32], act: &[f32], pos: &[usize], kv: &mut [f32], sc: &mut Scratch) {
        let d = self.d;
        let n = pos.len();
        let es = sized(&mut sc.es, n * d);
        self.obs_embed.apply(n, obs, self.obs_dim, es);
        let ea = sized(&mut sc.ea, n * d);
        if self.act_dim == 0 {
            // A zero-width action is a zero input of width one: only the bias remains.
            for row in ea.chunks_exact_mut(d) {
                row.copy_from_slice(&self.act_embed.b);
            }
        } else {
            self.act_embed.apply(n, act, self.act_dim, ea);
        }
        let (es, ea) = (&sc.es[..n * d], &sc.ea[..n * d]);
        let x = sized(&mut sc.x, 2 * n * d);
        let xa = sized(&mut sc.xa, n * d);
        x.par_chunks_mut(2 * ROWS * d)
            .zip(xa.par_chunks_mut(ROWS * d))
            .enumerate()
            .for_each(|(bi, (xb, xab))| {
                let mut tok = vec![0f32; d];
                for (j, (pair, xa_row)) in xb
                    .chunks_exact_mut(2 * d)
                    .zip(xab.chunks_exact_mut(d))
                    .enumerate()
                {
                    let step = bi * ROWS + j;
                    let pe = &self.pos[pos[step] * d..(pos[step] + 1) * d];
                    for (k, src) in [es, ea].into_iter().enumerate() {
                        let e = &src[step * d..(step + 1) * d];
                        for ((v, &a), &b) in tok.iter_mut().zip(e).zip(pe) {
                            *v = a + b;
                        }
                        self.ln_e.row(&tok, &mut pair[k * d..(k + 1) * d]);
                    }
                    xa_row.copy_from_slice(&pair[d..]);
                }
            });
        let h = sized(&mut sc.h, 2 * n * d);
        rows_par(&self.ln1, &sc.x[..2 * n * d], h);
        let h = &sc.h[..2 * n * d];
        self.kv.apply(2 * n, h, d, kv);
        self.q.apply(n, &h[d..], 2 * d, sized(&mut sc.q, n * d));
    }

    /// Rewards of the new steps: attention over their windows' keys, the projection, the
    /// feed-forward part and the reward column.
    fn outputs(&self, c: usize, lo: &[usize], kv: &[f32], sc: &mut Scratch, r: &mut [f32]) {
        let (d, ff) = (self.d, self.ff);
        let n = r.len();
        let q = &sc.q[..n * d];
        let att = sized(&mut sc.att, n * d);
        att.par_chunks_mut(ROWS * d)
            .enumerate()
            .for_each_init(Vec::new, |s, (bi, ab)| {
                self.attend(bi * ROWS, c, lo, kv, q, ab, s)
            });
        let x1 = sized(&mut sc.x1, n * d);
        self.proj.apply(n, &sc.att[..n * d], d, x1);
        x1.par_chunks_mut(ROWS * d)
            .zip(sc.xa[..n * d].par_chunks(ROWS * d))
            .for_each(|(v, a)| v.iter_mut().zip(a).for_each(|(v, a)| *v += a));
        let h2 = sized(&mut sc.h2, n * d);
        rows_par(&self.ln2, &sc.x1[..n * d], h2);
        let f = sized(&mut sc.f, n * ff);
        self.fc.apply(n, &sc.h2[..n * d], d, f);
        let g = sized(&mut sc.g, n * ff);
        g.par_chunks_mut(ROWS * ff)
            .zip(sc.f[..n * ff].par_chunks(ROWS * ff))
            .for_each(|(g, f)| gelu_chunk(f, g));
        let h2 = sized(&mut sc.h2, n * d);
        self.fc_proj.apply(n, &sc.g[..n * ff], ff, h2);
        let x1 = &mut sc.x1[..n * d];
        x1.par_chunks_mut(ROWS * d)
            .zip(sc.h2[..n * d].par_chunks(ROWS * d))
            .for_each(|(v, a)| v.iter_mut().zip(a).for_each(|(v, a)| *v += a));
        r.par_chunks_mut(ROWS)
            .zip(sc.x1[..n * d].par_chunks(ROWS * d))
            .for_each(|(rb, xb)| {
                let mut out = vec![0f32; d];
                for (rv, row) in rb.iter_mut().zip(xb.chunks_exact(d)) {
                    self.ln_f.row(row, &mut out);
                    let v = out.iter().zip(&self.w_r).map(|(a, b)| a * b).sum::<f32>() + self.b_r;
                    *rv = if self.reward_tanh { v.tanh() } else { v };
                }
            });
    }

    /// Attention outputs (heads merged) of new steps `s0..` into `att`, in blocks of
    /// [`QUERY_BLOCK`] queries; `s` is the score buffer.
    #[allow(clippy::too_many_arguments)]
    fn attend(
        &self,
        s0: usize,
        c: usize,
        lo: &[usize],
        kv: &[f32],
        q: &[f32],
        att: &mut [f32],
        s: &mut Vec<f32>,
    ) {
        let (d, heads) = (self.d, self.heads);
        let hd = d / heads;
        let d2 = 2 * d;
        let m = att.len() / d;
        let scale = 1.0 / (hd as f32).sqrt();
        for b0 in (0..m).step_by(QUERY_BLOCK) {
            let nq = QUERY_BLOCK.min(m - b0);
            let i0 = s0 + b0;
            let key_lo = 2 * lo[i0];
            let key_hi = 2 * (c + i0 + nq);
            let kn = key_hi - key_lo;
            let s = sized(s, nq * kn);
            for h in 0..heads {
                // SAFETY: query rows i0..i0+nq of `q` (n×d), key/value rows key_lo..key_hi of
                // `kv` (2l × 2d, key_hi ≤ 2l), head h's columns; `s` is nq×kn, `att` m×d.
                unsafe {
                    mm(
                        nq,
                        kn,
                        hd,
                        s.as_mut_ptr(),
                        kn,
                        false,
                        q.as_ptr().add(i0 * d + h * hd),
                        d,
                        1,
                        kv.as_ptr().add(key_lo * d2 + h * hd),
                        1,
                        d2,
                        scale,
                    );
                }
                for (qi, row) in s.chunks_exact_mut(kn).enumerate() {
                    let g = c + i0 + qi;
                    self.softmax(row, h, g, key_lo, 2 * lo[i0 + qi], 2 * g + 2);
                }
                unsafe {
                    mm(
                        nq,
                        hd,
                        kn,
                        att.as_mut_ptr().add(b0 * d + h * hd),
                        d,
                        false,
                        s.as_ptr(),
                        kn,
                        1,
                        kv.as_ptr().add(key_lo * d2 + d + h * hd),
                        d2,
                        1,
                        1.0,
                    );
                }
            }
        }
    }

    /// One score row of the query at buffer step `g`, head `h`, over key tokens from `key_lo`:
    /// keys outside `valid_lo..valid_hi` (other episodes, beyond the window, the future)
    /// dropped, the bias added, softmax in place.
    fn softmax(
        &self,
        row: &mut [f32],
        h: usize,
        g: usize,
        key_lo: usize,
        valid_lo: usize,
        valid_hi: usize,
    ) {
        let w2 = 2 * self.window;
        // Key token kt sits at bias entry kt + w2 - 2 - 2g (≥ 0: kt ≥ 2(g - window + 1)).
        let start = h * w2 + w2 + valid_lo - (2 + 2 * g);
        let bias = &self.bias[start..start + (valid_hi - valid_lo)];
        let (a, b) = (valid_lo - key_lo, valid_hi - key_lo);
        row[..a].fill(0.0);
        row[b..].fill(0.0);
        softmax_biased(&mut row[a..b], bias);
    }
}

/// e^x for x ≤ 0 (scores minus their maximum), to about 2 ulp, branch-free so it vectorizes:
/// `2^n · p(r)` with `n = round(x / ln 2)` and a degree-6 polynomial on |r| ≤ ln 2 / 2
/// (libm's `expf` is a call per element, and its underflow path was a tenth of the kernel).
#[inline(always)]
fn exp_neg(x: f32) -> f32 {
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_145_75;
    const LN2_LO: f32 = 1.428_606_8e-6;
    let x = x.max(-87.0);
    let n = (x * LOG2E).round();
    let r = x - n * LN2_HI - n * LN2_LO;
    let p = 1.0 / 720.0;
    let p = p * r + 1.0 / 120.0;
    let p = p * r + 1.0 / 24.0;
    let p = p * r + 1.0 / 6.0;
    let p = p * r + 0.5;
    let p = p * r + 1.0;
    let p = p * r + 1.0;
    // n ∈ [-126, 0]: a normal power of two.
    p * f32::from_bits(((n as i32 + 127) as u32) << 23)
}

simd_kernel! {
    /// `row += bias`, then softmax in place. The maximum and the sum run in [`LANES`]
    /// independent lanes: a single running max or sum is a chain the compiler may not
    /// reorder, and it kept this loop scalar (a third of the kernel).
    fn softmax_biased(row: &mut [f32], bias: &[f32]) {
        let mut lanes = [f32::NEG_INFINITY; LANES];
        let (rows, row_tail) = row.as_chunks_mut::<LANES>();
        let (biases, bias_tail) = bias.as_chunks::<LANES>();
        for (r, b) in rows.iter_mut().zip(biases) {
            for i in 0..LANES {
                r[i] += b[i];
                lanes[i] = lanes[i].max(r[i]);
            }
        }
        let mut mx = lanes.iter().fold(f32::NEG_INFINITY, |m, &v| m.max(v));
        for (v, &b) in row_tail.iter_mut().zip(bias_tail) {
            *v += b;
            mx = mx.max(*v);
        }
        let mut sums = [0f32; LANES];
        let (rows, row_tail) = row.as_chunks_mut::<LANES>();
        for r in rows.iter_mut() {
            for i in 0..LANES {
                r[i] = exp_neg(r[i] - mx);
                sums[i] += r[i];
            }
        }
        let mut sum: f32 = sums.iter().sum();
        for v in row_tail.iter_mut() {
            *v = exp_neg(*v - mx);
            sum += *v;
        }
        let inv = 1.0 / sum;
        row.iter_mut().for_each(|v| *v *= inv);
    }
}

/// Independent accumulators of a vectorized reduction (one AVX-512 register of f32).
const LANES: usize = 16;

#[cfg(test)]
mod tests;
