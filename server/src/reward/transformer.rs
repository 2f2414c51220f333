//! Preference Transformer reward model (paper appendix "Reward Model Structure", **Transformer**,
//! following Kim et al., ICLR 2023, and its public code).
//!
//! * Tokens: each step gives two tokens, a linear embedding of the observation and one of the
//!   action, each plus a learned embedding of the step's index within its episode (PT's
//!   `timestep` embedding), interleaved `s_0, a_0, s_1, a_1, …` and layer-normed.
//! * A causal GPT block (1 layer, 4 heads, width 256, feed-forward 1024, dropout 0.1; pre-LN
//!   GPT-2 layout). Tokens never attend across an episode end, even inside one segment.
//! * Addition to PT (`relative_bias`, on by default): a learned attention bias per head for
//!   each step distance and token-type pair, over a fixed recency prior (slopes 1, 1/2, 1/4, …
//!   per head, as in ALiBi). In PT an action token can only learn about its own state by
//!   attention, and with near-uniform attention at initialisation the model first settles on
//!   prefix averages; on a synthetic task where the preference follows one observation
//!   dimension (800 training pairs of 10 steps, 10 epochs) held-out accuracy was 0.92 without
//!   and 0.97 with the bias (0.82–0.85 vs 0.93 with i.i.d. observations). The bias depends
//!   only on distances, so windowed relabelling stays exact.
//! * The preference attention layer: one linear map of the action-token outputs x_t gives a
//!   query, a key and the reward r_t (value of width 1); with a_{it} = softmax_t'(<q_i, k_t'>)
//!   over the segment, w_t = 1/H Σ_i a_{it} and the segment score is Σ_t w_t r_t.
//!
//! Relabelling (paper: "when predicting r_t, take the trajectory of length H up to time t and
//! use the last output"): the window of step t is the steps `max(episode start, t-H+1)..=t`, so
//! at an episode start the window is simply shorter; the missing steps are masked out of the
//! attention (equivalent to PT's left padding with a zero attention mask), and windows never
//! reach into the previous episode. Because positions are episode timesteps, a token's
//! embedding does not depend on which window it is in, so with one layer the windows of all
//! steps can be evaluated in one banded causal pass ([`PreferenceTransformer::step_rewards_banded`])
//! instead of one forward pass per step; the per-window pass is kept for deeper models and as
//! the reference the banded pass is tested against.

mod relabel;

pub use self::relabel::FusedRelabel;

use std::ops::Range;

use candle_core::{DType, Device, Tensor};
use candle_nn::{Linear, VarBuilder};

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use super::attention::{FusedAttention, QueryRows, composed_attention};
use super::config::TransformerConfig;
use super::error::{Result, data_err};
use super::nn::{self, FastRng, LayerNorm};

const MASKED: f32 = -1e9;

/// The attention bias and mask of banded relabelling, kept from one chunk to the next: they
/// depend on token positions only, never on the steps' values, and every chunk but the first
/// and last has the same shape. Built anew per chunk they were two thirds of the serial time
/// of a relabel. Only for a model whose weights do not change while the memo lives.
#[derive(Debug, Default)]
pub struct BandMemo(Mutex<HashMap<MemoKey, Tensor>>);

#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
struct MemoKey {
    /// A block's bias (`Some(layer)`) or the shared mask (`None`).
    layer: Option<usize>,
    rows: QueryRows,
    tokens: usize,
    /// The mask's band (0 for a bias).
    band: usize,
}

/// Memo entries before it starts over (a few shapes occur; each is a few MB).
const MEMO_ENTRIES: usize = 16;

impl BandMemo {
    fn get_or(&self, key: MemoKey, make: impl FnOnce() -> Result<Tensor>) -> Result<Tensor> {
        if let Some(t) = self.lock().get(&key) {
            return Ok(t.clone());
        }
        let t = make()?;
        let mut m = self.lock();
        if m.len() >= MEMO_ENTRIES {
            m.clear();
        }
        m.insert(key, t.clone());
        Ok(t)
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<MemoKey, Tensor>> {
        // A panic while holding it leaves only complete entries behind.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}

#[derive(Clone, Debug)]
struct Block {
    /// Learned attention bias per head, indexed by (query token type, key token type, step
    /// distance); `None` when `relative_bias` is off.
    rel_bias: Option<Tensor>,
    max_rel: usize,
    ln1: LayerNorm,
    c_attn: Linear,
    c_proj: Linear,
    ln2: LayerNorm,
    fc: Linear,
    fc_proj: Linear,
    n_head: usize,
    dropout: f32,
    /// The fused CPU ops (attention, layer norm, GELU): `transformer.fused_cpu` on a CPU model.
    fused: bool,
}

/// Which tokens a block computes outputs for.
#[derive(Clone, Debug)]
enum Queries {
    All,
    /// Action tokens of the steps in the range (the only outputs the last layer needs).
    ActionSteps(Range<usize>),
}

impl Block {
    fn new(vb: VarBuilder, cfg: &TransformerConfig) -> Result<Self> {
        let d = cfg.embd_dim;
        let fused = fused_ops(&vb, cfg);
        let max_rel = cfg.max_positions;
        let rel_bias = if cfg.relative_bias {
            Some(vb.get_with_hints(
                (cfg.n_head, 4 * max_rel),
                "rel_bias",
                candle_nn::Init::Const(0.0),
            )?)
        } else {
            None
        };
        Ok(Self {
            rel_bias,
            max_rel,
            ln1: LayerNorm::new(d, vb.pp("ln1"), fused)?,
            c_attn: nn::linear_gpt(d, 3 * d, vb.pp("attn"))?,
            c_proj: nn::linear_gpt(d, d, vb.pp("attn_proj"))?,
            ln2: LayerNorm::new(d, vb.pp("ln2"), fused)?,
            fc: nn::linear_gpt(d, cfg.ff_dim, vb.pp("fc"))?,
            fc_proj: nn::linear_gpt(cfg.ff_dim, d, vb.pp("fc_proj"))?,
            n_head: cfg.n_head,
            dropout: cfg.dropout,
            fused,
        })
    }

    /// `x`: `[B, T, D]`; `mask`: additive, broadcastable to `[B, heads, Tq, T]`.
    fn forward(
        &self,
        x: &Tensor,
        mask: &Tensor,
        queries: &Queries,
        mut rng: Option<&mut FastRng>,
        memo: Option<(&BandMemo, usize)>,
    ) -> Result<Tensor> {
        let (b, t, d) = x.dims3()?;
        let h = self.ln1.forward(x)?;
        let qkv = nn::apply_fused(&self.c_attn, &h, self.fused)?;
        let resid = match queries {
            Queries::All => x.clone(),
            Queries::ActionSteps(r) => x
                .reshape((b, t / 2, 2, d))?
                .narrow(2, 1, 1)?
                .narrow(1, r.start, r.len())?
                .reshape((b, r.len(), d))?,
        };
        let y = if self.fused {
            self.attention_fused(&qkv, mask, queries, t, rng.as_deref_mut(), memo)?
        } else {
            self.attention_composed(&qkv, mask, queries, t, rng.as_deref_mut(), memo)?
        };
        let y = nn::dropout(
            &nn::apply_fused(&self.c_proj, &y, self.fused)?,
            self.dropout,
            rng.as_deref_mut(),
        )?;
        let x1 = (resid + y)?;
        let h = nn::apply_fused(&self.fc, &self.ln2.forward(&x1)?, self.fused)?;
        let m = if self.fused {
            super::ops::gelu(&h)?
        } else {
            super::ops::composed_gelu(&h)?
        };
        let m = nn::dropout(
            &nn::apply_fused(&self.fc_proj, &m, self.fused)?,
            self.dropout,
            rng,
        )?;
        Ok((x1 + m)?)
    }
}

impl Block {
    /// Attention outputs `[B, Tq, D]` (heads merged) from the packed projection, one fused op.
    fn attention_fused(
        &self,
        qkv: &Tensor,
        mask: &Tensor,
        queries: &Queries,
        t: usize,
        rng: Option<&mut FastRng>,
        memo: Option<(&BandMemo, usize)>,
    ) -> Result<Tensor> {
        let (b, _, d3) = qkv.dims3()?;
        let rows = query_rows(queries, t);
        let bias = match &self.rel_bias {
            Some(table) => self.bias_memo(table, queries, t, memo)?.squeeze(0)?,
            None => Tensor::zeros((self.n_head, rows.count, t), DType::F32, qkv.device())?,
        };
        let (nb, _, _, _) = mask.dims4()?;
        let op = FusedAttention {
            batch: b,
            tokens: t,
            heads: self.n_head,
            width: d3 / 3,
            queries: rows,
            mask: Arc::new(mask.flatten_all()?.to_vec1::<f32>()?),
            mask_batches: nb,
            dropout: self.dropout,
            seed: rng.filter(|_| self.dropout > 0.0).map(|r| r.next_u64()),
        };
        Ok(op.apply(qkv, &bias)?)
    }

    /// The same attention composed from candle ops: the path on other devices, and the
    /// reference the fused op is tested against. It takes one seed from `rng` and derives the
    /// fused op's dropout masks from it, so both paths train identically.
    fn attention_composed(
        &self,
        qkv: &Tensor,
        mask: &Tensor,
        queries: &Queries,
        t: usize,
        rng: Option<&mut FastRng>,
        memo: Option<(&BandMemo, usize)>,
    ) -> Result<Tensor> {
        let rows = query_rows(queries, t);
        let bias = match &self.rel_bias {
            Some(table) => Some(self.bias_memo(table, queries, t, memo)?),
            None => None,
        };
        Ok(composed_attention(
            qkv,
            bias.as_ref(),
            mask,
            rows,
            self.n_head,
            self.dropout,
            rng.filter(|_| self.dropout > 0.0).map(|r| r.next_u64()),
        )?)
    }

    /// [`Self::bias`], through `memo` (with this block's layer index) when there is one.
    fn bias_memo(
        &self,
        table: &Tensor,
        queries: &Queries,
        t: usize,
        memo: Option<(&BandMemo, usize)>,
    ) -> Result<Tensor> {
        match memo {
            Some((m, layer)) => {
                let key = MemoKey {
                    layer: Some(layer),
                    rows: query_rows(queries, t),
                    tokens: t,
                    band: 0,
                };
                m.get_or(key, || self.bias(table, queries, t))
            }
            None => self.bias(table, queries, t),
        }
    }

    /// The relative-position bias `[1, heads, Tq, T]` for the query tokens.
    fn bias(&self, table: &Tensor, queries: &Queries, t: usize) -> Result<Tensor> {
        let q_tokens: Vec<usize> = match queries {
            Queries::All => (0..t).collect(),
            Queries::ActionSteps(r) => r.clone().map(|s| 2 * s + 1).collect(),
        };
        let r = self.max_rel;
        let tq = q_tokens.len();
        let mut idx = Vec::with_capacity(tq * t);
        let mut dist = Vec::with_capacity(tq * t);
        for &qt in &q_tokens {
            for kt in 0..t {
                // Future keys are masked anyway; give them distance 0.
                let d = (qt / 2).saturating_sub(kt / 2).min(r - 1);
                let pair = (qt % 2) * 2 + kt % 2;
                idx.push((pair * r + d) as u32);
                dist.push(d as f32);
            }
        }
        // Recency prior (ALiBi-like slopes 1, 1/2, 1/4, … per head) under the learned table:
        // the learned part starts at zero, so at initialisation head 0 already looks mostly at
        // the current step — the Markovian solution is reachable in a few updates instead of
        // hundreds — and weight decay pulls the table back toward the prior, not toward zero.
        let mut prior = Vec::with_capacity(self.n_head * tq * t);
        for h in 0..self.n_head {
            let slope = 0.5f32.powi(h as i32);
            prior.extend(dist.iter().map(|d| -slope * d));
        }
        let prior = Tensor::from_vec(prior, (1, self.n_head, tq, t), table.device())?;
        let n = idx.len();
        let idx = Tensor::from_vec(idx, n, table.device())?;
        Ok((table
            .index_select(&idx, 1)?
            .reshape((1, self.n_head, tq, t))?
            + prior)?)
    }
}

/// The query tokens of `queries` in a sequence of `t` tokens.
fn query_rows(queries: &Queries, t: usize) -> QueryRows {
    match queries {
        Queries::All => QueryRows {
            first: 0,
            step: 1,
            count: t,
        },
        Queries::ActionSteps(r) => QueryRows {
            first: 2 * r.start + 1,
            step: 2,
            count: r.len(),
        },
    }
}

/// Whether a model built on `vb` uses the fused CPU ops: they exist for the CPU only, and
/// `fused_cpu = false` forces the composed ops there too (the tests compare the two).
fn fused_ops(vb: &VarBuilder, cfg: &TransformerConfig) -> bool {
    cfg.fused_cpu && vb.device().is_cpu()
}

/// Episode timestep and id of the next step of a relabeled stream: a step after an episode
/// end starts the next episode at timestep 0 (ids of adjacent episodes differ).
#[derive(Clone, Copy, Debug, Default)]
pub struct EpisodeClock {
    t: u32,
    ep: u32,
}

impl EpisodeClock {
    /// Calls `f(timestep, episode)` for each of `n` steps in order; `ends` (terminals |
    /// timeouts, or empty when none ends) moves the clock to the next episode after a step.
    pub fn advance(&mut self, n: usize, ends: &[bool], mut f: impl FnMut(u32, u32)) {
        for i in 0..n {
            f(self.t, self.ep);
            if ends.get(i).copied().unwrap_or(false) {
                self.ep = self.ep.wrapping_add(1);
                self.t = 0;
            } else {
                self.t = self.t.saturating_add(1);
            }
        }
    }
}

/// Inputs for `B` sequences of `L` steps (tensors on the model's device).
pub struct PtBatch {
    /// `[B, L, obs_dim]`
    pub obs: Tensor,
    /// `[B, L, act_dim]`
    pub act: Tensor,
    /// Position (episode timestep) of every step, `B * L` values.
    pub pos: Vec<u32>,
    /// Episode id of every step; `None` when no sequence crosses an episode end.
    pub episode: Option<Vec<u32>>,
    /// `false` for padding steps; `None` when there is none.
    pub valid: Option<Vec<bool>>,
}

#[derive(Clone, Debug)]
pub struct PreferenceTransformer {
    obs_embed: Linear,
    act_embed: Linear,
    pos_embed: Tensor,
    embed_ln: LayerNorm,
    blocks: Vec<Block>,
    ln_f: LayerNorm,
    pref: Linear,
    cfg: TransformerConfig,
    act_dim: usize,
}

impl PreferenceTransformer {
    pub fn new(
        vb: VarBuilder,
        cfg: &TransformerConfig,
        obs_dim: usize,
        act_dim: usize,
    ) -> Result<Self> {
        let d = cfg.embd_dim;
        let fused = fused_ops(&vb, cfg);
        let pos_embed = vb.get_with_hints(
            (cfg.max_positions, d),
            "pos_embed",
            candle_nn::Init::Randn {
                mean: 0.0,
                stdev: 0.02,
            },
        )?;
        let blocks = (0..cfg.n_layer)
            .map(|i| Block::new(vb.pp(format!("block{i}")), cfg))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            obs_embed: nn::linear(obs_dim, d, vb.pp("obs_embed"))?,
            // A zero-width action still needs a weight of shape [d, 0]; keep at least 1 column
            // and feed zeros so the parameter layout is the same for every dataset.
            act_embed: nn::linear(act_dim.max(1), d, vb.pp("act_embed"))?,
            pos_embed,
            embed_ln: LayerNorm::new(d, vb.pp("embed_ln"), fused)?,
            blocks,
            ln_f: LayerNorm::new(d, vb.pp("ln_f"), fused)?,
            pref: nn::linear(d, 2 * cfg.pref_attn_dim + 1, vb.pp("pref"))?,
            cfg: cfg.clone(),
            act_dim,
        })
    }

    pub fn config(&self) -> &TransformerConfig {
        &self.cfg
    }

    /// Whether the fused CPU ops run (as each block decides with [`fused_ops`]).
    fn fused(&self) -> bool {
        self.cfg.fused_cpu && self.device().is_cpu()
    }

    /// Where the weights live (batches must be built there).
    pub fn device(&self) -> &Device {
        self.pos_embed.device()
    }

    /// Clamp episode timesteps into the position table.
    pub fn position(&self, timestep: u32) -> u32 {
        timestep.min(self.cfg.max_positions as u32 - 1)
    }

    fn embed(&self, batch: &PtBatch, rng: Option<&mut FastRng>) -> Result<Tensor> {
        let (b, l, _) = batch.obs.dims3()?;
        let d = self.cfg.embd_dim;
        let pos: Vec<u32> = batch.pos.iter().map(|&p| self.position(p)).collect();
        if pos.len() != b * l {
            return Err(data_err("position count does not match the batch"));
        }
        let dev = self.device();
        let pos = Tensor::from_vec(pos, b * l, dev)?;
        let pe = self.pos_embed.index_select(&pos, 0)?.reshape((b, l, d))?;
        let es = nn::apply_fused(&self.obs_embed, &batch.obs, self.fused())?.broadcast_add(&pe)?;
        let act = if self.act_dim == 0 {
            Tensor::zeros((b, l, 1), DType::F32, dev)?
        } else {
            batch.act.clone()
        };
        let ea = nn::apply_fused(&self.act_embed, &act, self.fused())?.broadcast_add(&pe)?;
        let x = Tensor::stack(&[es, ea], 2)?.reshape((b, 2 * l, d))?;
        let x = self.embed_ln.forward(&x)?;
        nn::dropout(&x, self.cfg.dropout, rng)
    }

    /// Additive attention mask `[B or 1, 1, Tq, 2L]` for the given query tokens.
    fn mask(
        &self,
        batch: &PtBatch,
        b: usize,
        l: usize,
        queries: &Queries,
        band: Option<usize>,
    ) -> Result<Tensor> {
        let t = 2 * l;
        let q_tokens: Vec<usize> = match queries {
            Queries::All => (0..t).collect(),
            Queries::ActionSteps(r) => r.clone().map(|s| 2 * s + 1).collect(),
        };
        let per_example = batch.episode.is_some() || batch.valid.is_some();
        let nb = if per_example { b } else { 1 };
        let mut m = vec![MASKED; nb * q_tokens.len() * t];
        for e in 0..nb {
            for (qi, &qt) in q_tokens.iter().enumerate() {
                let qs = qt / 2;
                let row = &mut m[(e * q_tokens.len() + qi) * t..(e * q_tokens.len() + qi + 1) * t];
                for (kt, slot) in row.iter_mut().enumerate().take(qt + 1) {
                    let ks = kt / 2;
                    let outside_band = band.is_some_and(|h| qs - ks >= h);
                    let other_episode = batch
                        .episode
                        .as_ref()
                        .is_some_and(|ep| ep[e * l + ks] != ep[e * l + qs]);
                    let padding = batch.valid.as_ref().is_some_and(|v| !v[e * l + ks]);
                    if outside_band || other_episode || padding {
                        continue;
                    }
                    *slot = 0.0;
                }
            }
        }
        Ok(Tensor::from_vec(
            m,
            (nb, 1, q_tokens.len(), t),
            self.device(),
        )?)
    }

    /// Action-token outputs `[B, |steps|, D]` after the final layer norm. `memo`: keep the
    /// bias and mask for the next call of the same shape (banded relabelling).
    fn encode(
        &self,
        batch: &PtBatch,
        steps: Range<usize>,
        band: Option<usize>,
        mut rng: Option<&mut FastRng>,
        memo: Option<&BandMemo>,
    ) -> Result<Tensor> {
        let (b, l, _) = batch.obs.dims3()?;
        let mut x = self.embed(batch, rng.as_deref_mut())?;
        let n = self.blocks.len();
        let full_mask = if n > 1 {
            Some(self.mask(batch, b, l, &Queries::All, band)?)
        } else {
            None
        };
        let last = Queries::ActionSteps(steps);
        // A mask without episode ends or padding depends on the shape alone.
        let last_mask = match memo {
            Some(m) if batch.episode.is_none() && batch.valid.is_none() => {
                let key = MemoKey {
                    layer: None,
                    rows: query_rows(&last, 2 * l),
                    tokens: 2 * l,
                    band: band.unwrap_or(usize::MAX),
                };
                m.get_or(key, || self.mask(batch, b, l, &last, band))?
            }
            _ => self.mask(batch, b, l, &last, band)?,
        };
        for (i, block) in self.blocks.iter().enumerate() {
            let memo = memo.map(|m| (m, i));
            if i + 1 == n {
                x = block.forward(&x, &last_mask, &last, rng.as_deref_mut(), memo)?;
            } else if let Some(fm) = &full_mask {
                x = block.forward(&x, fm, &Queries::All, rng.as_deref_mut(), memo)?;
            }
        }
        self.ln_f.forward(&x)
    }

    /// (r_t, w_t), each `[B, |steps|]`, from the preference attention layer.
    fn preference(&self, x: &Tensor, valid: Option<&Tensor>) -> Result<(Tensor, Tensor)> {
        let p = self.cfg.pref_attn_dim;
        let z = nn::apply_fused(&self.pref, x, self.fused())?;
        let q = z.narrow(2, 0, p)?;
        let k = z.narrow(2, p, p)?;
        let r = z.narrow(2, 2 * p, 1)?.squeeze(2)?;
        let r = if self.cfg.reward_tanh { r.tanh()? } else { r };
        let att = (q.matmul(&k.t()?)? * (1.0 / (p as f64).sqrt()))?;
        let att = match valid {
            Some(v) => att.broadcast_add(v)?,
            None => att,
        };
        let att = nn::softmax_last(&att)?;
        let w = att.mean(1)?;
        Ok((r, w))
    }

    /// Per-step rewards and importance weights of whole segments, `[B, L]` each.
    pub fn forward(&self, batch: &PtBatch, rng: Option<&mut FastRng>) -> Result<(Tensor, Tensor)> {
        let (_, l, _) = batch.obs.dims3()?;
        let x = self.encode(batch, 0..l, None, rng, None)?;
        let valid = match &batch.valid {
            Some(v) => {
                let (b, _, _) = batch.obs.dims3()?;
                let m: Vec<f32> = v.iter().map(|&ok| if ok { 0.0 } else { MASKED }).collect();
                Some(Tensor::from_vec(m, (b, 1, l), self.device())?)
            }
            None => None,
        };
        self.preference(&x, valid.as_ref())
    }

    /// Segment scores Σ_t w_t r_t, `[B]`.
    pub fn segment_scores(&self, batch: &PtBatch, rng: Option<&mut FastRng>) -> Result<Tensor> {
        let (r, w) = self.forward(batch, rng)?;
        Ok((r * w)?.sum(1)?)
    }

    /// r_t for the steps `query` of one sequence (`B = 1`) whose earlier steps are context:
    /// each query step sees at most `window` steps ending at itself, within its episode.
    /// Exact only for one layer (see the module header). `memo` carries the bias and mask
    /// over to the next call with the same window (one memo per model, while it is unchanged).
    pub fn step_rewards_banded(
        &self,
        batch: &PtBatch,
        query: Range<usize>,
        window: usize,
        memo: &BandMemo,
    ) -> Result<Tensor> {
        let x = self.encode(batch, query, Some(window), None, Some(memo))?;
        Ok(self.step_reward(&x)?.squeeze(0)?)
    }

    /// r_t alone, `[B, T]` of `x` `[B, T, D]`: the preference layer's reward column, without
    /// the q and k columns only segment scores use (`2p` of its `2p + 1` outputs, about a
    /// tenth of a relabeled step's work).
    fn step_reward(&self, x: &Tensor) -> Result<Tensor> {
        let p = self.cfg.pref_attn_dim;
        let (b, t, d) = x.dims3()?;
        let w = self.pref.weight().narrow(0, 2 * p, 1)?;
        let r = x.contiguous()?.reshape((b * t, d))?.matmul(&w.t()?)?;
        let r = match self.pref.bias() {
            Some(bias) => r.broadcast_add(&bias.narrow(0, 2 * p, 1)?)?,
            None => r,
        }
        .reshape((b, t))?;
        Ok(if self.cfg.reward_tanh { r.tanh()? } else { r })
    }

    /// r_t as the last output of each window: `batch` holds `B` windows of `L` steps, padding
    /// marked in `valid`, the step of interest last. Returns `[B]`.
    pub fn step_rewards_windows(&self, batch: &PtBatch) -> Result<Tensor> {
        let (_, l, _) = batch.obs.dims3()?;
        let x = self.encode(batch, l - 1..l, None, None, None)?;
        Ok(self.step_reward(&x)?.squeeze(1)?)
    }

    pub fn n_layer(&self) -> usize {
        self.blocks.len()
    }
}
