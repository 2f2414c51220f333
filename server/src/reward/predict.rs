//! Using trained models: per-step rewards for relabelling (ensemble mean), streamed in batches
//! so memory stays at the output array plus one batch, and a Pearson correlation helper for
//! the learned-vs-true reward report.
//!
//! Transformer windows follow the paper ("take the trajectory of length H up to t and use the
//! last output") with the window cut at the episode start (`terminals`/`timeouts`), see
//! [`super::transformer`]. A [`Relabeler`] carries the last H−1 steps of the current episode
//! from one pushed chunk to the next, so a dataset can be fed in pieces of any size.
//!
//! Batches are built on the model's device; only the rewards come back to the host.

use candle_core::Tensor;

use super::config::ModelKind;
use super::data::{ObsSpec, Observations, Steps};
use super::error::{Result, config_err, data_err};
use super::fused::FusedMlp;
use super::fused::cnn::FusedCnn;
use super::model::{AttributeModel, KeypointModel, RewardEnsemble, RewardNet, SaliencyModel};
use super::transformer::{BandMemo, EpisodeClock, FusedRelabel, PtBatch};

/// Observations of a chunk of transitions.
#[derive(Clone, Copy, Debug)]
pub enum ObsChunk<'a> {
    Vector(&'a [f32]),
    Image(&'a [u8]),
}

/// Frames per CNN batch (about 0.4 GB of activations on 84x84 frames).
const CNN_BATCH: usize = 256;
/// New steps per transformer batch. Measured on the hopper shape (H 200, 2 cores), session
/// 13: 128 → 5.8k steps/s, 256 → 7.0k, 512 → 5.7k, 8192 → 0.86k at 15 GB; session 15 (blocked
/// attention, memoized bias): 256 → 10.6–12.6k, 512 → 10.1k, 1024 → 12.8k (noisy).
const TRANSFORMER_QUERIES: usize = 256;
/// New steps per push into the fused transformer kernel ([`FusedRelabel`]), which keeps its
/// context's keys and values: past a few windows a larger push only costs memory.
const KERNEL_QUERIES: usize = 1024;

/// Streaming per-step reward prediction.
pub struct Relabeler<'m> {
    model: &'m RewardEnsemble,
    cond: Option<Vec<f32>>,
    batch: usize,
    window: usize,
    /// Context for the transformer: the latest steps of the current episode (at most H−1).
    ctx_obs: Vec<f32>,
    ctx_act: Vec<f32>,
    ctx_pos: Vec<u32>,
    /// Episode ids of the context steps (ids of adjacent episodes differ).
    ctx_ep: Vec<u32>,
    /// Episode timestep and id of the next step pushed.
    clock: EpisodeClock,
    /// The members as fused CPU kernels (MLP models with `mlp.fused_cpu`).
    fused: Option<Vec<FusedMlp>>,
    /// The members as the fused CPU CNN (CNN models with `cnn.fused_cpu`).
    fused_cnn: Option<Vec<FusedCnn>>,
    /// Per transformer member: attention bias and mask kept across chunks.
    memos: Vec<BandMemo>,
    /// The members as the fused one-layer transformer kernel (CPU, `transformer.fused_cpu`).
    kernels: Option<Vec<FusedRelabel>>,
}

impl<'m> Relabeler<'m> {
    /// `batch`: transitions per forward pass (memory per pass grows with it).
    pub fn new(model: &'m RewardEnsemble, batch: usize) -> Result<Self> {
        if model.spec.cond_dim != 0 {
            return Err(config_err(
                "this reward model is conditioned on attributes; use Relabeler::conditioned",
            ));
        }
        Self::build(model, None, batch)
    }

    /// For attribute-conditioned reward models: every step gets the same target vector.
    pub fn conditioned(model: &'m RewardEnsemble, target: Vec<f32>, batch: usize) -> Result<Self> {
        if target.len() != model.spec.cond_dim {
            return Err(data_err(format!(
                "target has {} values, the model has {} attributes",
                target.len(),
                model.spec.cond_dim
            )));
        }
        Self::build(model, Some(target), batch)
    }

    fn build(model: &'m RewardEnsemble, cond: Option<Vec<f32>>, batch: usize) -> Result<Self> {
        let window = model
            .cfg
            .transformer
            .window
            .unwrap_or(model.spec.seg_len)
            .max(1);
        let fused = (0..model.len())
            .map(|i| model.fused_member(i))
            .collect::<Result<Option<Vec<_>>>>()?;
        let fused_cnn = (0..model.len())
            .map(|i| model.fused_cnn_member(i))
            .collect::<Result<Option<Vec<_>>>>()?;
        let kernels = if model.kind() == ModelKind::Transformer && cond.is_none() {
            (0..model.len())
                .map(|i| match model.member(i) {
                    RewardNet::Transformer(m) => FusedRelabel::new(m, window),
                    _ => Ok(None),
                })
                .collect::<Result<Option<Vec<_>>>>()?
        } else {
            None
        };
        // One batch's memory and work: a CNN batch holds its images' activations; a
        // transformer batch of n steps attends from each of them over the H−1 steps of
        // context plus the batch (2(H−1+n) tokens), so past a few windows a larger batch only
        // adds attention nobody uses (8192 steps: ~40x the work of H-step queries, 15 GB).
        let cap = match model.kind() {
            ModelKind::Cnn => CNN_BATCH,
            ModelKind::Transformer if kernels.is_some() => KERNEL_QUERIES,
            ModelKind::Transformer => TRANSFORMER_QUERIES,
            ModelKind::Mlp => usize::MAX,
        };
        Ok(Self {
            model,
            cond,
            batch: batch.clamp(1, cap),
            window,
            ctx_obs: Vec::new(),
            ctx_act: Vec::new(),
            ctx_pos: Vec::new(),
            ctx_ep: Vec::new(),
            clock: EpisodeClock::default(),
            fused,
            fused_cnn,
            memos: (0..model.len()).map(|_| BandMemo::default()).collect(),
            kernels,
        })
    }

    /// Rewards of the next transitions, appended to `out`. `episode_ends` (terminals |
    /// timeouts) may be empty when no episode ends in this chunk.
    pub fn push(
        &mut self,
        obs: ObsChunk,
        act: &[f32],
        episode_ends: &[bool],
        out: &mut Vec<f32>,
    ) -> Result<()> {
        let spec = &self.model.spec;
        let step = match spec.obs {
            ObsSpec::Vector { dim } => dim,
            ObsSpec::Image {
                channels,
                height,
                width,
            } => channels * height * width,
        };
        let (n, obs_len) = match obs {
            ObsChunk::Vector(o) => {
                if !matches!(spec.obs, ObsSpec::Vector { .. }) {
                    return Err(data_err("the model expects image observations"));
                }
                (o.len() / step, o.len())
            }
            ObsChunk::Image(o) => {
                if !matches!(spec.obs, ObsSpec::Image { .. }) {
                    return Err(data_err("the model expects vector observations"));
                }
                (o.len() / step, o.len())
            }
        };
        if obs_len != n * step || act.len() != n * spec.act_dim {
            return Err(data_err(
                "observation/action arrays do not match the model's sizes",
            ));
        }
        if !episode_ends.is_empty() && episode_ends.len() != n {
            return Err(data_err(
                "episode_ends does not match the number of transitions",
            ));
        }
        if let ObsChunk::Vector(o) = obs
            && o.iter().chain(act).any(|v| !v.is_finite())
        {
            return Err(data_err("observations or actions contain NaN or infinity"));
        }
        out.reserve(n);
        let ad = spec.act_dim;
        for lo in (0..n).step_by(self.batch) {
            let hi = (lo + self.batch).min(n);
            let ends = if episode_ends.is_empty() {
                &[][..]
            } else {
                &episode_ends[lo..hi]
            };
            let part = match obs {
                ObsChunk::Vector(o) => ObsChunk::Vector(&o[lo * step..hi * step]),
                ObsChunk::Image(o) => ObsChunk::Image(&o[lo * step..hi * step]),
            };
            let r = self.chunk(part, &act[lo * ad..hi * ad], ends, hi - lo)?;
            out.extend_from_slice(&r);
        }
        Ok(())
    }

    fn chunk(&mut self, obs: ObsChunk, act: &[f32], ends: &[bool], n: usize) -> Result<Vec<f32>> {
        let k = self.model.len() as f32;
        let mut acc = vec![0f32; n];
        if let (Some(fused), ObsChunk::Vector(o)) = (&self.fused, obs) {
            let x = self.vector_rows(o, act, n)?;
            let mut r = vec![0f32; n];
            for m in fused {
                m.predict(&x, &mut r);
                acc.iter_mut().zip(&r).for_each(|(a, v)| *a += v / k);
            }
            return Ok(acc);
        }
        if let (Some(kernels), ObsChunk::Vector(o)) = (&mut self.kernels, obs) {
            for kernel in kernels {
                let r = kernel.push(o, act, ends, n)?;
                acc.iter_mut().zip(&r).for_each(|(a, v)| *a += v / k);
            }
            return Ok(acc);
        }
        if let (Some(fused), ObsChunk::Image(o)) = (&self.fused_cnn, obs) {
            let mut r = vec![0f32; n];
            for m in fused {
                m.predict(o, &mut r)?;
                acc.iter_mut().zip(&r).for_each(|(a, v)| *a += v / k);
            }
            return Ok(acc);
        }
        match self.model.kind() {
            ModelKind::Mlp | ModelKind::Cnn => {
                let x = self.pointwise_input(obs, act, n)?;
                for i in 0..self.model.len() {
                    let r = match self.model.member(i) {
                        RewardNet::Mlp(m) => m.forward(&x)?,
                        RewardNet::Cnn(m) => m.forward(&x)?,
                        RewardNet::Transformer(_) => return Err(config_err("mixed ensemble")),
                    };
                    for (a, v) in acc.iter_mut().zip(r.to_vec1::<f32>()?) {
                        *a += v / k;
                    }
                }
            }
            ModelKind::Transformer => {
                let ObsChunk::Vector(o) = obs else {
                    return Err(data_err("the transformer expects vector observations"));
                };
                acc = self.transformer_chunk(o, act, ends, n)?;
            }
        }
        Ok(acc)
    }

    /// Rows concat(obs, act, cond) of `n` vector transitions.
    fn vector_rows(&self, o: &[f32], act: &[f32], n: usize) -> Result<Vec<f32>> {
        let ObsSpec::Vector { dim } = self.model.spec.obs else {
            return Err(data_err("the model expects image observations"));
        };
        let ad = self.model.spec.act_dim;
        let cd = self.cond.as_ref().map_or(0, |c| c.len());
        let mut rows = Vec::with_capacity(n * (dim + ad + cd));
        for t in 0..n {
            rows.extend_from_slice(&o[t * dim..(t + 1) * dim]);
            rows.extend_from_slice(&act[t * ad..(t + 1) * ad]);
            if let Some(c) = &self.cond {
                rows.extend_from_slice(c);
            }
        }
        Ok(rows)
    }

    fn pointwise_input(&self, obs: ObsChunk, act: &[f32], n: usize) -> Result<Tensor> {
        let spec = &self.model.spec;
        match (obs, &spec.obs) {
            (ObsChunk::Vector(o), ObsSpec::Vector { .. }) => {
                let rows = self.vector_rows(o, act, n)?;
                let d = rows.len() / n.max(1);
                Ok(Tensor::from_vec(rows, (n, d), self.model.device())?)
            }
            (
                ObsChunk::Image(o),
                ObsSpec::Image {
                    channels,
                    height,
                    width,
                },
            ) => {
                let x: Vec<f32> = o.iter().map(|&b| b as f32 / 255.0).collect();
                Ok(Tensor::from_vec(
                    x,
                    (n, *channels, *height, *width),
                    self.model.device(),
                )?)
            }
            _ => Err(data_err("observation kind does not match the model")),
        }
    }

    fn transformer_chunk(
        &mut self,
        obs: &[f32],
        act: &[f32],
        ends: &[bool],
        n: usize,
    ) -> Result<Vec<f32>> {
        let ObsSpec::Vector { dim } = self.model.spec.obs else {
            return Err(data_err("the transformer expects vector observations"));
        };
        let ad = self.model.spec.act_dim;
        let c = self.ctx_pos.len();
        let l = c + n;
        // Sequence = context ++ new steps, with episode ids and timesteps.
        let mut seq_obs = std::mem::take(&mut self.ctx_obs);
        seq_obs.extend_from_slice(obs);
        let mut seq_act = std::mem::take(&mut self.ctx_act);
        seq_act.extend_from_slice(act);
        let mut pos = std::mem::take(&mut self.ctx_pos);
        let mut ep = std::mem::take(&mut self.ctx_ep);
        self.clock.advance(n, ends, |t, e| {
            pos.push(t);
            ep.push(e);
        });
        let crosses = ep.windows(2).any(|w| w[0] != w[1]);
        let k = self.model.len() as f32;
        let mut acc = vec![0f32; n];
        for i in 0..self.model.len() {
            let RewardNet::Transformer(m) = self.model.member(i) else {
                return Err(config_err("mixed ensemble"));
            };
            let r = if m.n_layer() == 1 {
                let batch = PtBatch {
                    obs: Tensor::from_slice(&seq_obs, (1, l, dim), m.device())?,
                    act: Tensor::from_slice(&seq_act, (1, l, ad), m.device())?,
                    pos: pos.clone(),
                    episode: crosses.then(|| ep.clone()),
                    valid: None,
                };
                m.step_rewards_banded(&batch, c..l, self.window, &self.memos[i])?
                    .to_vec1::<f32>()?
            } else {
                windows_rewards(m, &seq_obs, &seq_act, &pos, &ep, c, dim, ad, self.window)?
            };
            for (a, v) in acc.iter_mut().zip(r) {
                *a += v / k;
            }
        }
        // The last H−1 steps are the next chunk's context, even where they belong to an
        // episode that has ended (the mask keeps them out of later windows): so every chunk but
        // the first has one shape, and its attention bias and mask come from the memo.
        let keep_from = l.saturating_sub(self.window - 1);
        self.ctx_obs = seq_obs[keep_from * dim..].to_vec();
        self.ctx_act = seq_act[keep_from * ad..].to_vec();
        self.ctx_pos = pos[keep_from..].to_vec();
        self.ctx_ep = ep[keep_from..].to_vec();
        Ok(acc)
    }
}

/// The per-window evaluation (one left-padded window per query step), exact for any depth.
#[allow(clippy::too_many_arguments)]
pub(super) fn windows_rewards(
    m: &super::transformer::PreferenceTransformer,
    obs: &[f32],
    act: &[f32],
    pos: &[u32],
    ep: &[u32],
    first: usize,
    dim: usize,
    ad: usize,
    h: usize,
) -> Result<Vec<f32>> {
    let l = pos.len();
    let b = l - first;
    let mut wo = vec![0f32; b * h * dim];
    let mut wa = vec![0f32; b * h * ad];
    let mut wp = vec![0u32; b * h];
    let mut valid = vec![false; b * h];
    for (w, t) in (first..l).enumerate() {
        let mut s = t + 1 - h.min(t + 1);
        while ep[s] != ep[t] {
            s += 1;
        }
        let len = t + 1 - s;
        let off = h - len;
        for j in 0..len {
            let (dst, src) = (w * h + off + j, s + j);
            wo[dst * dim..(dst + 1) * dim].copy_from_slice(&obs[src * dim..(src + 1) * dim]);
            wa[dst * ad..(dst + 1) * ad].copy_from_slice(&act[src * ad..(src + 1) * ad]);
            wp[dst] = pos[src];
            valid[dst] = true;
        }
    }
    let batch = PtBatch {
        obs: Tensor::from_vec(wo, (b, h, dim), m.device())?,
        act: Tensor::from_vec(wa, (b, h, ad), m.device())?,
        pos: wp,
        episode: None,
        valid: Some(valid),
    };
    Ok(m.step_rewards_windows(&batch)?.to_vec1::<f32>()?)
}

/// Per-step rewards (ensemble mean) for a whole step array, in batches of `batch` transitions.
pub fn predict_rewards(model: &RewardEnsemble, steps: &Steps, batch: usize) -> Result<Vec<f32>> {
    model.spec.check_steps(steps)?;
    let mut rel = Relabeler::new(model, batch)?;
    run_relabeler(&mut rel, steps)
}

/// Per-step rewards of an attribute-conditioned model for the target attribute vector.
pub fn predict_rewards_conditioned(
    model: &AttributeModel,
    steps: &Steps,
    target: &[f32],
    batch: usize,
) -> Result<Vec<f32>> {
    let spec = &model.reward.spec;
    if steps.obs_spec() != spec.obs || steps.act_dim != spec.act_dim {
        return Err(data_err("the dataset does not match the model's inputs"));
    }
    let mut rel = Relabeler::conditioned(&model.reward, target.to_vec(), batch)?;
    run_relabeler(&mut rel, steps)
}

/// Per-step rewards of an attribute-conditioned model where every step has its own target,
/// `targets[t * k .. (t + 1) * k]` (k attributes): the rewards a conditioned policy learns
/// from when each transition is conditioned on its trajectory's own strengths.
pub fn predict_rewards_per_target(
    model: &AttributeModel,
    steps: &Steps,
    targets: &[f32],
    batch: usize,
) -> Result<Vec<f32>> {
    let ens = &model.reward;
    let k = ens.spec.cond_dim;
    let n = steps.len();
    if steps.obs_spec() != ens.spec.obs || steps.act_dim != ens.spec.act_dim {
        return Err(data_err("the dataset does not match the model's inputs"));
    }
    if k == 0 || targets.len() != n * k {
        return Err(data_err(format!(
            "{} target values for {n} steps of {k} attributes",
            targets.len()
        )));
    }
    let fused = (0..ens.len())
        .map(|i| ens.fused_member(i))
        .collect::<Result<Option<Vec<_>>>>()?;
    let members = ens.len() as f32;
    let mut out = Vec::with_capacity(n);
    let batch = batch.max(1);
    for lo in (0..n).step_by(batch) {
        let hi = (lo + batch).min(n);
        let starts: Vec<usize> = (lo..hi).collect();
        let cond: Vec<Vec<f32>> = targets[lo * k..hi * k]
            .chunks_exact(k)
            .map(<[f32]>::to_vec)
            .collect();
        let rows = super::model::vector_rows(steps, &starts, 1, Some(&cond))?;
        let mut acc = vec![0f32; hi - lo];
        match &fused {
            Some(fused) => {
                let mut r = vec![0f32; hi - lo];
                for m in fused {
                    m.predict(&rows, &mut r);
                    acc.iter_mut().zip(&r).for_each(|(a, v)| *a += v / members);
                }
            }
            None => {
                let d = rows.len() / (hi - lo);
                let x = Tensor::from_vec(rows, (hi - lo, d), ens.device())?;
                for i in 0..ens.len() {
                    let RewardNet::Mlp(m) = ens.member(i) else {
                        return Err(config_err("the attribute-conditioned reward is an mlp"));
                    };
                    for (a, v) in acc.iter_mut().zip(m.forward(&x)?.to_vec1::<f32>()?) {
                        *a += v / members;
                    }
                }
            }
        }
        out.extend(acc);
    }
    Ok(out)
}

/// Each step's attribute strengths in [0, 1]^k (row-major, `n * k`): ζ's mean over the
/// step's whole episode (the paper's "attribute strengths of the trajectories"), normalized
/// with the range the model saw on its training segments.
pub fn attribute_strengths(
    model: &AttributeModel,
    steps: &Steps,
    batch: usize,
) -> Result<Vec<f32>> {
    let zeta = &model.zeta;
    let k = model.attributes.len();
    let n = steps.len();
    let Observations::Vector { .. } = &steps.obs else {
        return Err(data_err("attribute strengths need vector observations"));
    };
    // ζ of every step on its own, then the mean over each episode.
    let mut per_step = Vec::with_capacity(n * k);
    let batch = batch.max(1);
    for lo in (0..n).step_by(batch) {
        let hi = (lo + batch).min(n);
        let starts: Vec<usize> = (lo..hi).collect();
        let rows = super::model::vector_rows(steps, &starts, 1, None)?;
        let d = rows.len() / (hi - lo);
        let x = Tensor::from_vec(rows, (hi - lo, d), zeta.net.device())?;
        per_step.extend(zeta.net.forward_raw(&x)?.flatten_all()?.to_vec1::<f32>()?);
    }
    if per_step.len() != n * k {
        return Err(config_err(
            "ζ gives a different number of attributes than the model names",
        ));
    }
    let mut out = vec![0f32; n * k];
    let mut start = 0;
    for t in 0..n {
        let last = t + 1 == n || steps.episode_ends.get(t).copied().unwrap_or(false);
        if !last {
            continue;
        }
        let len = (t + 1 - start) as f32;
        let mut mean = vec![0f32; k];
        for row in per_step[start * k..(t + 1) * k].chunks_exact(k) {
            mean.iter_mut().zip(row).for_each(|(m, v)| *m += v / len);
        }
        let strengths = zeta.norm.apply(&mean);
        for row in out[start * k..(t + 1) * k].chunks_exact_mut(k) {
            row.copy_from_slice(&strengths);
        }
        start = t + 1;
    }
    Ok(out)
}

fn run_relabeler(rel: &mut Relabeler, steps: &Steps) -> Result<Vec<f32>> {
    let mut out = Vec::with_capacity(steps.len());
    let obs = match &steps.obs {
        Observations::Vector { data, .. } => ObsChunk::Vector(data),
        Observations::Image { data, .. } => ObsChunk::Image(data),
    };
    rel.push(obs, &steps.act, &steps.episode_ends, &mut out)?;
    Ok(out)
}

/// Predicted key states g(s) for `[N * obs_dim]` observations.
pub fn predict_keypoints(model: &KeypointModel, obs: &[f32], batch: usize) -> Result<Vec<f32>> {
    let d = model.obs_dim;
    if d == 0 || !obs.len().is_multiple_of(d) {
        return Err(data_err(
            "observation array does not match the model's size",
        ));
    }
    let mut out = Vec::with_capacity(obs.len());
    for chunk in obs.chunks(batch.max(1) * d) {
        let x = Tensor::from_slice(chunk, (chunk.len() / d, d), model.net.device())?;
        out.extend(model.forward(&x)?.flatten_all()?.to_vec1::<f32>()?);
    }
    Ok(out)
}

/// Saliency map in [0, 1] (`height * width`, row-major) of one `[C, H, W]` frame.
pub fn predict_saliency(
    model: &SaliencyModel,
    frame: &[u8],
    height: usize,
    width: usize,
) -> Result<Vec<f32>> {
    if frame.len() != model.channels * height * width {
        return Err(data_err(
            "frame size does not match channels x height x width",
        ));
    }
    let x: Vec<f32> = frame.iter().map(|&b| b as f32 / 255.0).collect();
    let x = Tensor::from_vec(x, (1, model.channels, height, width), model.net.device())?;
    Ok(model.net.forward(&x)?.flatten_all()?.to_vec1::<f32>()?)
}

/// Pearson correlation of two equally long series; `None` when undefined (fewer than two
/// values or a constant series).
pub fn pearson(a: &[f32], b: &[f32]) -> Option<f64> {
    if a.len() != b.len() || a.len() < 2 {
        return None;
    }
    let n = a.len() as f64;
    let ma = a.iter().map(|&x| x as f64).sum::<f64>() / n;
    let mb = b.iter().map(|&x| x as f64).sum::<f64>() / n;
    let (mut sab, mut saa, mut sbb) = (0f64, 0f64, 0f64);
    for (&x, &y) in a.iter().zip(b) {
        let (dx, dy) = (x as f64 - ma, y as f64 - mb);
        sab += dx * dy;
        saa += dx * dx;
        sbb += dy * dy;
    }
    if saa <= 0.0 || sbb <= 0.0 {
        return None;
    }
    Some(sab / (saa.sqrt() * sbb.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pearson_known_values() {
        let a = [1.0, 2.0, 3.0, 4.0];
        assert!((pearson(&a, &[2.0, 4.0, 6.0, 8.0]).unwrap_or(0.0) - 1.0).abs() < 1e-12);
        assert!((pearson(&a, &[4.0, 3.0, 2.0, 1.0]).unwrap_or(0.0) + 1.0).abs() < 1e-12);
        assert_eq!(pearson(&a, &[1.0; 4]), None);
        assert_eq!(pearson(&a[..1], &a[..1]), None);
    }
}
