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
use rayon::prelude::*;

use super::super::attention::mm;
use super::super::error::{Result, data_err};
use super::super::nn::LayerNorm;
use super::super::ops::{gelu_chunk, ln_row};
use super::PreferenceTransformer;

/// Steps per parallel task (the rows of each product).
const ROWS: usize = 64;
/// Query steps per attention product; their keys span the first one's window to the last.
const QUERY_BLOCK: usize = 16;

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

    /// Every `w.len()`-wide row of `x` into `y`.
    fn rows(&self, x: &[f32], y: &mut [f32]) {
        let d = self.w.len();
        for (xr, yr) in x.chunks_exact(d).zip(y.chunks_exact_mut(d)) {
            ln_row(xr, &self.w, &self.b, self.eps, yr);
        }
    }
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

    /// `y[m, out] = x[m, in] · Wᵀ + b`, the rows of `x` `x_rs` elements apart.
    fn apply(&self, m: usize, x: &[f32], x_rs: usize, y: &mut [f32]) {
        if m == 0 {
            return;
        }
        let (inp, out) = (self.inp, self.out);
        assert!(
            x.len() >= (m - 1) * x_rs + inp && y.len() >= m * out && x_rs >= inp,
            "dense layer: buffers too short"
        );
        for yr in y[..m * out].chunks_exact_mut(out) {
            yr.copy_from_slice(&self.b);
        }
        // SAFETY: checked above: x covers m rows of `inp` values `x_rs` apart, y m rows of
        // `out`, and w is `[out, inp]` read as its transpose.
        unsafe {
            mm(
                m,
                out,
                inp,
                y.as_mut_ptr(),
                out,
                true,
                x.as_ptr(),
                x_rs,
                1,
                self.w.as_ptr(),
                1,
                inp,
                1.0,
            );
        }
    }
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
    /// Score bias of an action-token query: `[head][key type (state 0, action 1)][distance]`
    /// for distances `0..window` (the relative-position table plus its recency prior).
    bias: Vec<f32>,
    /// Key|value rows (`2d` each) of the context's tokens, two per step.
    ctx_kv: Vec<f32>,
    /// Episode ids of the context's steps.
    ctx_ep: Vec<u32>,
    next_t: u32,
    next_ep: u32,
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
        if let Some(table) = &block.rel_bias {
            let table: Vec<f32> = table.flatten_all()?.to_vec1()?;
            for h in 0..heads {
                let slope = 0.5f32.powi(h as i32);
                for kt in 0..2 {
                    for dist in 0..window {
                        let dd = dist.min(max_rel - 1);
                        // Query type 1 (action): pair (1, kt) as `Block::bias` indexes it.
                        let v = table[h * 4 * max_rel + (2 + kt) * max_rel + dd];
                        bias[(h * 2 + kt) * window + dist] = v - slope * dd as f32;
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
            next_t: 0,
            next_ep: 0,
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
        let (mut t, mut e) = (self.next_t, self.next_ep);
        for i in 0..n {
            pos.push((t as usize).min(self.max_pos - 1));
            ep.push(e);
            if ends.get(i).copied().unwrap_or(false) {
                e = e.wrapping_add(1);
                t = 0;
            } else {
                t = t.saturating_add(1);
            }
        }
        (self.next_t, self.next_ep) = (t, e);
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
        let mut q = vec![0f32; n * d];
        let mut xa = vec![0f32; n * d];
        kv[2 * c * d2..]
            .par_chunks_mut(ROWS * 2 * d2)
            .zip(q.par_chunks_mut(ROWS * d))
            .zip(xa.par_chunks_mut(ROWS * d))
            .enumerate()
            .for_each(|(bi, ((kvb, qb), xab))| {
                let s0 = bi * ROWS;
                let m = qb.len() / d;
                self.tokens(
                    &obs[s0 * od..],
                    &act[s0 * ad..],
                    &pos[s0..s0 + m],
                    kvb,
                    qb,
                    xab,
                );
            });
        let mut r = vec![0f32; n];
        r.par_chunks_mut(ROWS)
            .enumerate()
            .for_each(|(bi, rb)| self.outputs(bi * ROWS, c, &lo, &kv, &q, &xa, rb));
        let keep = l.min(self.window - 1);
        self.ctx_kv = kv[2 * (l - keep) * d2..].to_vec();
        self.ctx_ep = ep[l - keep..].to_vec();
        Ok(r)
    }

    /// Embeddings of `m` steps' two tokens: their keys and values into `kv`, the action
    /// tokens' queries into `q` and their embeddings (the residual stream) into `xa`.
    fn tokens(
        &self,
        obs: &[f32],
        act: &[f32],
        pos: &[usize],
        kv: &mut [f32],
        q: &mut [f32],
        xa: &mut [f32],
    ) {
        let d = self.d;
        let m = pos.len();
        let mut es = vec![0f32; m * d];
        let mut ea = vec![0f32; m * d];
        self.obs_embed.apply(m, obs, self.obs_dim, &mut es);
        if self.act_dim == 0 {
            // A zero-width action is a zero input of width one: only the bias remains.
            for row in ea.chunks_exact_mut(d) {
                row.copy_from_slice(&self.act_embed.b);
            }
        } else {
            self.act_embed.apply(m, act, self.act_dim, &mut ea);
        }
        let mut x = vec![0f32; 2 * m * d];
        let mut tok = vec![0f32; d];
        for (j, &p) in pos.iter().enumerate() {
            let pe = &self.pos[p * d..(p + 1) * d];
            for (k, src) in [&es, &ea].into_iter().enumerate() {
                for ((v, &a), &b) in tok.iter_mut().zip(&src[j * d..(j + 1) * d]).zip(pe) {
                    *v = a + b;
                }
                let row = 2 * j + k;
                ln_row(
                    &tok,
                    &self.ln_e.w,
                    &self.ln_e.b,
                    self.ln_e.eps,
                    &mut x[row * d..(row + 1) * d],
                );
            }
            xa[j * d..(j + 1) * d].copy_from_slice(&x[(2 * j + 1) * d..(2 * j + 2) * d]);
        }
        let mut h = vec![0f32; 2 * m * d];
        self.ln1.rows(&x, &mut h);
        self.kv.apply(2 * m, &h, d, kv);
        self.q.apply(m, &h[d..], 2 * d, q);
    }

    /// Rewards of new steps `s0..s0 + r.len()`: attention over their windows' keys, the
    /// projection, the feed-forward part and the reward column.
    #[allow(clippy::too_many_arguments)]
    fn outputs(
        &self,
        s0: usize,
        c: usize,
        lo: &[usize],
        kv: &[f32],
        q: &[f32],
        xa: &[f32],
        r: &mut [f32],
    ) {
        let (d, heads) = (self.d, self.heads);
        let hd = d / heads;
        let d2 = 2 * d;
        let m = r.len();
        let scale = 1.0 / (hd as f32).sqrt();
        let mut att = vec![0f32; m * d];
        let mut s = vec![0f32; QUERY_BLOCK * 2 * (self.window + QUERY_BLOCK)];
        for b0 in (0..m).step_by(QUERY_BLOCK) {
            let nq = QUERY_BLOCK.min(m - b0);
            let i0 = s0 + b0;
            let key_lo = 2 * lo[i0];
            let key_hi = 2 * (c + i0 + nq);
            let kn = key_hi - key_lo;
            let s = &mut s[..nq * kn];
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
        let mut x1 = vec![0f32; m * d];
        self.proj.apply(m, &att, d, &mut x1);
        for (v, &a) in x1.iter_mut().zip(&xa[s0 * d..(s0 + m) * d]) {
            *v += a;
        }
        let mut h2 = vec![0f32; m * d];
        self.ln2.rows(&x1, &mut h2);
        let mut f = vec![0f32; m * self.ff];
        self.fc.apply(m, &h2, d, &mut f);
        let mut g = vec![0f32; m * self.ff];
        gelu_chunk(&f, &mut g);
        self.fc_proj.apply(m, &g, self.ff, &mut h2);
        for (v, &a) in x1.iter_mut().zip(&h2) {
            *v += a;
        }
        self.ln_f.rows(&x1, &mut h2);
        for (rv, row) in r.iter_mut().zip(h2.chunks_exact(d)) {
            let v = row.iter().zip(&self.w_r).map(|(a, b)| a * b).sum::<f32>() + self.b_r;
            *rv = if self.reward_tanh { v.tanh() } else { v };
        }
    }

    /// One score row of the query at buffer step `g`, head `h`, over key tokens from `key_lo`:
    /// bias added, keys outside `valid_lo..valid_hi` (other episodes, beyond the window, the
    /// future) dropped, softmax in place.
    fn softmax(
        &self,
        row: &mut [f32],
        h: usize,
        g: usize,
        key_lo: usize,
        valid_lo: usize,
        valid_hi: usize,
    ) {
        let w = self.window;
        let mut mx = f32::NEG_INFINITY;
        for (j, v) in row.iter_mut().enumerate() {
            let kt = key_lo + j;
            if kt < valid_lo || kt >= valid_hi {
                continue;
            }
            *v += self.bias[(h * 2 + kt % 2) * w + (g - kt / 2)];
            mx = mx.max(*v);
        }
        let mut sum = 0f32;
        for (j, v) in row.iter_mut().enumerate() {
            let kt = key_lo + j;
            *v = if kt < valid_lo || kt >= valid_hi {
                0.0
            } else {
                (*v - mx).exp()
            };
            sum += *v;
        }
        let inv = 1.0 / sum;
        row.iter_mut().for_each(|v| *v *= inv);
    }
}

#[cfg(test)]
mod tests;
