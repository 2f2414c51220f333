//! The trained-model types and how batches are cut from flat step arrays.
//!
//! A [`RewardEnsemble`] is what comparative and evaluative feedback train (any of the three
//! architectures, `ensemble_size` members); [`Model`] adds the models of the other feedback
//! types (attribute strength + conditioned reward, keypoint predictor, saliency predictor) so
//! that one artifact format covers them all. Parameters are either trainable (`VarMap`s) or
//! frozen (plain tensors, as loaded from disk); a finished training run is frozen through the
//! same path as loading, so a saved and reloaded model computes exactly the same numbers.
//!
//! Every model lives on one candle [`Device`] (its weights', see [`super::device`]); the batch
//! tensors cut here are created on it, so nothing but results and exports crosses to the host.

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{VarBuilder, VarMap};
use serde::{Deserialize, Serialize};

use super::cnn::{RewardCnn, SaliencyNet};
use super::config::{ModelKind, TrainConfig};
use super::data::{ObsSpec, Observations, Steps};
use super::error::{Result, config_err, data_err};
use super::fused::FusedMlp;
use super::fused::cnn::FusedCnn;
use super::mlp::RewardMlp;
use super::nn::{self, FastRng, SeededVarMap};
use super::normalize::InputNorm;
use super::transformer::{PreferenceTransformer, PtBatch};

/// Where a model's weights live.
#[derive(Clone)]
pub enum Params {
    Trainable(VarMap),
    Frozen(HashMap<String, Tensor>),
}

impl std::fmt::Debug for Params {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Params::Trainable(_) => f.write_str("Params::Trainable"),
            Params::Frozen(m) => write!(f, "Params::Frozen({} tensors)", m.len()),
        }
    }
}

impl Params {
    pub fn tensors(&self) -> Result<HashMap<String, Tensor>> {
        match self {
            Params::Trainable(map) => nn::snapshot(map),
            Params::Frozen(m) => Ok(m.clone()),
        }
    }

    pub fn vars(&self) -> Result<Vec<Var>> {
        match self {
            Params::Trainable(map) => nn::sorted_vars(map),
            Params::Frozen(_) => Err(config_err("a loaded model cannot be trained further")),
        }
    }

    pub fn named_vars(&self) -> Result<HashMap<String, Var>> {
        match self {
            Params::Trainable(map) => Ok(map
                .data()
                .lock()
                .map_err(|_| candle_core::Error::Msg("variable store lock poisoned".into()))?
                .clone()),
            Params::Frozen(_) => Err(config_err("a loaded model cannot be trained further")),
        }
    }
}

/// Build a network on `device` with fresh seeded weights.
pub fn build_fresh<T>(
    seed: u64,
    device: &Device,
    f: impl FnOnce(VarBuilder<'static>) -> Result<T>,
) -> Result<(T, Params)> {
    let (map, vb) = SeededVarMap::builder(seed, device);
    let net = f(vb)?;
    Ok((net, Params::Trainable(map)))
}

/// Build a network on `device` from saved tensors (moved there first, so the network and its
/// `Params` share one copy); a missing or mis-shaped tensor is an error.
pub fn build_frozen<T>(
    tensors: HashMap<String, Tensor>,
    device: &Device,
    f: impl FnOnce(VarBuilder<'static>) -> Result<T>,
) -> Result<(T, Params)> {
    let tensors = tensors
        .into_iter()
        .map(|(k, v)| Ok((k, v.to_device(device)?)))
        .collect::<Result<HashMap<_, _>>>()?;
    let vb = VarBuilder::from_tensors(tensors.clone(), DType::F32, device);
    let net = f(vb)?;
    Ok((net, Params::Frozen(tensors)))
}

/// Tensors under `prefix.`, with the prefix removed.
pub fn sub_tensors(all: &HashMap<String, Tensor>, prefix: &str) -> HashMap<String, Tensor> {
    let p = format!("{prefix}.");
    all.iter()
        .filter_map(|(k, v)| k.strip_prefix(&p).map(|s| (s.to_string(), v.clone())))
        .collect()
}

pub fn add_prefixed(out: &mut HashMap<String, Tensor>, prefix: &str, t: HashMap<String, Tensor>) {
    for (k, v) in t {
        out.insert(format!("{prefix}.{k}"), v);
    }
}

/// What a reward model consumes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputSpec {
    pub obs: ObsSpec,
    pub act_dim: usize,
    /// Width of the conditioning vector (attribute targets), 0 for plain reward models.
    pub cond_dim: usize,
    /// Segment length H used in training (the transformer's relabelling window by default).
    pub seg_len: usize,
}

impl InputSpec {
    pub fn check_steps(&self, steps: &Steps) -> Result<()> {
        if steps.obs_spec() != self.obs {
            return Err(data_err(format!(
                "observations are {:?}, the model expects {:?}",
                steps.obs_spec(),
                self.obs
            )));
        }
        if steps.act_dim != self.act_dim {
            return Err(data_err(format!(
                "actions have {} values, the model expects {}",
                steps.act_dim, self.act_dim
            )));
        }
        Ok(())
    }

    pub fn vector_in_dim(&self) -> Result<usize> {
        match self.obs {
            ObsSpec::Vector { dim } => Ok(dim + self.act_dim + self.cond_dim),
            ObsSpec::Image { .. } => Err(config_err(
                "image observations need the cnn model (mlp and transformer take vectors)",
            )),
        }
    }
}

/// Per-step episode bookkeeping computed once per step array.
#[derive(Clone, Debug)]
pub struct StepIndex {
    pub timesteps: Vec<u32>,
    pub episodes: Vec<u32>,
}

impl StepIndex {
    pub fn new(steps: &Steps) -> Self {
        Self {
            timesteps: steps.timesteps(),
            episodes: steps.episode_ids(),
        }
    }
}

/// Rows concat(obs, act, cond) for the steps `start..start+len` of each segment.
pub fn vector_rows(
    steps: &Steps,
    starts: &[usize],
    len: usize,
    cond: Option<&[Vec<f32>]>,
) -> Result<Vec<f32>> {
    let Observations::Vector { data, dim } = &steps.obs else {
        return Err(data_err("vector observations expected"));
    };
    let ad = steps.act_dim;
    let cd = cond.and_then(|c| c.first()).map_or(0, |c| c.len());
    let mut out = Vec::with_capacity(starts.len() * len * (dim + ad + cd));
    for (i, &s) in starts.iter().enumerate() {
        for t in s..s + len {
            out.extend_from_slice(&data[t * dim..(t + 1) * dim]);
            out.extend_from_slice(&steps.act[t * ad..(t + 1) * ad]);
            if let Some(c) = cond {
                out.extend_from_slice(&c[i]);
            }
        }
    }
    Ok(out)
}

/// Images `[B*L, C, H, W]` scaled to [0, 1], on `device`.
pub fn image_rows(steps: &Steps, starts: &[usize], len: usize, device: &Device) -> Result<Tensor> {
    let Observations::Image {
        data,
        channels,
        height,
        width,
    } = &steps.obs
    else {
        return Err(data_err("image observations expected"));
    };
    let sz = channels * height * width;
    let mut out = Vec::with_capacity(starts.len() * len * sz);
    for &s in starts {
        out.extend(
            data[s * sz..(s + len) * sz]
                .iter()
                .map(|&b| b as f32 / 255.0),
        );
    }
    Ok(Tensor::from_vec(
        out,
        (starts.len() * len, *channels, *height, *width),
        device,
    )?)
}

/// Transformer inputs for whole segments, on `device`.
pub fn pt_batch(
    steps: &Steps,
    index: &StepIndex,
    starts: &[usize],
    len: usize,
    device: &Device,
) -> Result<PtBatch> {
    let Observations::Vector { data, dim } = &steps.obs else {
        return Err(data_err("vector observations expected"));
    };
    let (b, ad) = (starts.len(), steps.act_dim);
    let mut obs = Vec::with_capacity(b * len * dim);
    let mut act = Vec::with_capacity(b * len * ad);
    let mut pos = Vec::with_capacity(b * len);
    let mut ep = Vec::with_capacity(b * len);
    let mut crosses = false;
    for &s in starts {
        obs.extend_from_slice(&data[s * dim..(s + len) * dim]);
        act.extend_from_slice(&steps.act[s * ad..(s + len) * ad]);
        pos.extend_from_slice(&index.timesteps[s..s + len]);
        ep.extend_from_slice(&index.episodes[s..s + len]);
        crosses |= index.episodes[s] != index.episodes[s + len - 1];
    }
    Ok(PtBatch {
        obs: Tensor::from_vec(obs, (b, len, *dim), device)?,
        act: Tensor::from_vec(act, (b, len, ad), device)?,
        pos,
        episode: crosses.then_some(ep),
        valid: None,
    })
}

/// One member network of a reward ensemble.
#[derive(Clone, Debug)]
pub enum RewardNet {
    Mlp(RewardMlp),
    Cnn(RewardCnn),
    Transformer(PreferenceTransformer),
}

impl RewardNet {
    fn new(vb: VarBuilder, cfg: &TrainConfig, spec: &InputSpec) -> Result<Self> {
        Ok(match cfg.kind {
            ModelKind::Mlp => RewardNet::Mlp(RewardMlp::new(vb, &cfg.mlp, spec.vector_in_dim()?)?),
            ModelKind::Cnn => {
                let ObsSpec::Image {
                    channels,
                    height,
                    width,
                } = spec.obs
                else {
                    return Err(config_err("the cnn model needs image observations"));
                };
                if spec.cond_dim != 0 {
                    return Err(config_err("conditioning is only supported by the mlp"));
                }
                RewardNet::Cnn(RewardCnn::new(vb, &cfg.cnn, (channels, height, width))?)
            }
            ModelKind::Transformer => {
                let ObsSpec::Vector { dim } = spec.obs else {
                    return Err(config_err("the transformer needs vector observations"));
                };
                if spec.cond_dim != 0 {
                    return Err(config_err("conditioning is only supported by the mlp"));
                }
                RewardNet::Transformer(PreferenceTransformer::new(
                    vb,
                    &cfg.transformer,
                    dim,
                    spec.act_dim,
                )?)
            }
        })
    }
}

/// `ensemble_size` reward networks of one architecture.
#[derive(Clone, Debug)]
pub struct RewardEnsemble {
    pub cfg: TrainConfig,
    pub spec: InputSpec,
    members: Vec<RewardNet>,
    params: Vec<Params>,
    /// Where the weights live and batches are built.
    device: Device,
}

/// Seed of ensemble member `i`: distinct streams from one run seed.
pub fn member_seed(seed: u64, i: usize) -> u64 {
    seed.wrapping_add((i as u64 + 1).wrapping_mul(0xA076_1D64_78BD_642F))
}

impl RewardEnsemble {
    /// Fresh members on `device`.
    pub fn new(cfg: &TrainConfig, spec: InputSpec, device: &Device) -> Result<Self> {
        cfg.validate()?;
        let mut members = Vec::new();
        let mut params = Vec::new();
        for i in 0..cfg.ensemble_size {
            let (net, p) = build_fresh(member_seed(cfg.seed, i), device, |vb| {
                RewardNet::new(vb, cfg, &spec)
            })?;
            members.push(net);
            params.push(p);
        }
        Ok(Self {
            cfg: cfg.clone(),
            spec,
            members,
            params,
            device: device.clone(),
        })
    }

    /// Rebuild on `device` from tensors named `m{i}.…` (on any device).
    pub fn from_tensors(
        cfg: &TrainConfig,
        spec: InputSpec,
        all: &HashMap<String, Tensor>,
        device: &Device,
    ) -> Result<Self> {
        let mut members = Vec::new();
        let mut params = Vec::new();
        for i in 0..cfg.ensemble_size {
            let t = sub_tensors(all, &format!("m{i}"));
            let (net, p) = build_frozen(t, device, |vb| RewardNet::new(vb, cfg, &spec))?;
            members.push(net);
            params.push(p);
        }
        Ok(Self {
            cfg: cfg.clone(),
            spec,
            members,
            params,
            device: device.clone(),
        })
    }

    pub fn device(&self) -> &Device {
        &self.device
    }

    pub fn tensors(&self) -> Result<HashMap<String, Tensor>> {
        let mut out = HashMap::new();
        for (i, p) in self.params.iter().enumerate() {
            add_prefixed(&mut out, &format!("m{i}"), p.tensors()?);
        }
        Ok(out)
    }

    /// The same weights, detached from the optimiser (what `load` would give back).
    pub fn freeze(&self) -> Result<Self> {
        Self::from_tensors(&self.cfg, self.spec.clone(), &self.tensors()?, &self.device)
    }

    /// [`Self::freeze`] for a model trained on standardised inputs: the standardisation is
    /// folded into the raw-input layers, so the frozen model takes raw inputs.
    pub fn freeze_normalized(&self, norm: Option<&InputNorm>) -> Result<Self> {
        let mut t = self.tensors()?;
        if let Some(n) = norm {
            for i in 0..self.len() {
                n.fold(self.cfg.kind, &mut t, &format!("m{i}."))?;
            }
        }
        Self::from_tensors(&self.cfg, self.spec.clone(), &t, &self.device)
    }

    pub fn len(&self) -> usize {
        self.members.len()
    }

    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    pub fn kind(&self) -> ModelKind {
        self.cfg.kind
    }

    pub fn member(&self, i: usize) -> &RewardNet {
        &self.members[i]
    }

    pub fn member_vars(&self, i: usize) -> Result<Vec<Var>> {
        self.params[i].vars()
    }

    pub fn member_named_vars(&self, i: usize) -> Result<HashMap<String, Var>> {
        self.params[i].named_vars()
    }

    /// Member `i` as the fused CPU kernels' arrays, when it is an MLP with `mlp.fused_cpu` on
    /// and lives on the CPU (on other devices the MLP runs as candle ops).
    pub fn fused_member(&self, i: usize) -> Result<Option<FusedMlp>> {
        if self.cfg.kind != ModelKind::Mlp || !self.cfg.mlp.fused_cpu || !self.device.is_cpu() {
            return Ok(None);
        }
        let tensors = self.params[i].tensors()?;
        let d = self.spec.vector_in_dim()?;
        Ok(Some(FusedMlp::from_tensors(
            &tensors,
            "",
            &self.cfg.mlp,
            d,
        )?))
    }

    /// Member `i` as the fused CPU CNN's arrays, when it is a CNN with `cnn.fused_cpu` on and
    /// lives on the CPU.
    pub fn fused_cnn_member(&self, i: usize) -> Result<Option<FusedCnn>> {
        let ObsSpec::Image {
            channels,
            height,
            width,
        } = self.spec.obs
        else {
            return Ok(None);
        };
        // Without convolutions the model is an MLP on raw pixels: candle's path covers it.
        if self.cfg.kind != ModelKind::Cnn
            || !self.cfg.cnn.fused_cpu
            || !self.device.is_cpu()
            || self.cfg.cnn.convs.is_empty()
        {
            return Ok(None);
        }
        let tensors = self.params[i].tensors()?;
        Ok(Some(FusedCnn::from_tensors(
            &tensors,
            &self.cfg.cnn,
            (channels, height, width),
        )?))
    }

    /// Scores of segments `starts` (length `spec.seg_len`) under member `i`, `[B]`;
    /// `rng` enables dropout (training mode).
    pub fn member_scores(
        &self,
        i: usize,
        steps: &Steps,
        index: &StepIndex,
        starts: &[usize],
        cond: Option<&[Vec<f32>]>,
        rng: Option<&mut FastRng>,
    ) -> Result<Tensor> {
        let len = self.spec.seg_len;
        let b = starts.len();
        match &self.members[i] {
            RewardNet::Mlp(m) => {
                let rows = vector_rows(steps, starts, len, cond)?;
                let d = self.spec.vector_in_dim()?;
                let x = Tensor::from_vec(rows, (b * len, d), &self.device)?;
                Ok(m.forward(&x)?.reshape((b, len))?.sum(1)?)
            }
            RewardNet::Cnn(m) => {
                let x = image_rows(steps, starts, len, &self.device)?;
                Ok(m.forward(&x)?.reshape((b, len))?.sum(1)?)
            }
            RewardNet::Transformer(m) => {
                let batch = pt_batch(steps, index, starts, len, &self.device)?;
                m.segment_scores(&batch, rng)
            }
        }
    }

    /// Every member's segment scores (`[member][segment]`), evaluation mode, in batches of
    /// `batch` segments: what active selection needs to see where the members disagree.
    pub fn member_returns(
        &self,
        steps: &Steps,
        index: &StepIndex,
        starts: &[usize],
        batch: usize,
    ) -> Result<Vec<Vec<f32>>> {
        let batch = batch.max(1);
        (0..self.members.len())
            .map(|i| {
                let mut out = Vec::with_capacity(starts.len());
                for chunk in starts.chunks(batch) {
                    out.extend(
                        self.member_scores(i, steps, index, chunk, None, None)?
                            .to_vec1::<f32>()?,
                    );
                }
                Ok(out)
            })
            .collect()
    }

    /// Ensemble-mean segment scores, evaluation mode, in batches of `batch` segments.
    pub fn scores(
        &self,
        steps: &Steps,
        index: &StepIndex,
        starts: &[usize],
        cond: Option<&[Vec<f32>]>,
        batch: usize,
    ) -> Result<Vec<f32>> {
        let mut out = vec![0f32; starts.len()];
        let k = self.members.len() as f32;
        for i in 0..self.members.len() {
            for (c, chunk) in starts.chunks(batch.max(1)).enumerate() {
                let cc = cond.map(|c0| &c0[c * batch.max(1)..c * batch.max(1) + chunk.len()]);
                let s = self
                    .member_scores(i, steps, index, chunk, cc, None)?
                    .to_vec1::<f32>()?;
                for (j, v) in s.into_iter().enumerate() {
                    out[c * batch.max(1) + j] += v / k;
                }
            }
        }
        Ok(out)
    }
}

/// Attribute feedback: ζ (attribute strengths of a segment) and the reward conditioned on a
/// target attribute vector.
#[derive(Clone, Debug)]
pub struct AttributeModel {
    pub attributes: Vec<String>,
    pub zeta: ZetaModel,
    pub reward: RewardEnsemble,
}

/// ζ: a per-step MLP with one output per attribute, averaged over the segment, then min-max
/// normalised with the range seen on the training segments.
#[derive(Clone, Debug)]
pub struct ZetaModel {
    pub net: RewardMlp,
    pub params: Params,
    pub norm: AttributeNorm,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AttributeNorm {
    pub min: Vec<f32>,
    pub max: Vec<f32>,
}

impl AttributeNorm {
    pub fn apply(&self, raw: &[f32]) -> Vec<f32> {
        raw.iter()
            .zip(self.min.iter().zip(&self.max))
            .map(|(&v, (&lo, &hi))| {
                let span = hi - lo;
                if span > 1e-12 {
                    ((v - lo) / span).clamp(0.0, 1.0)
                } else {
                    0.5
                }
            })
            .collect()
    }
}

impl ZetaModel {
    /// Raw ζ of segments, `[B, k]`.
    pub fn raw(&self, steps: &Steps, starts: &[usize], len: usize) -> Result<Tensor> {
        let rows = vector_rows(steps, starts, len, None)?;
        let b = starts.len();
        let d = rows.len() / (b * len).max(1);
        let x = Tensor::from_vec(rows, (b * len, d), self.net.device())?;
        let y = self.net.forward_raw(&x)?;
        let k = y.dim(1)?;
        Ok(y.reshape((b, len, k))?.mean(1)?)
    }

    /// Normalised strengths in [0, 1]^k of each segment.
    pub fn strengths(&self, steps: &Steps, starts: &[usize], len: usize) -> Result<Vec<Vec<f32>>> {
        let raw = self.raw(steps, starts, len)?.to_vec2::<f32>()?;
        Ok(raw.iter().map(|r| self.norm.apply(r)).collect())
    }
}

/// Keypoint feedback: g(s_t) → the nearest key state.
#[derive(Clone, Debug)]
pub struct KeypointModel {
    pub net: RewardMlp,
    pub params: Params,
    pub obs_dim: usize,
}

impl KeypointModel {
    /// Predicted key states for `[N, obs_dim]` observations, `[N, obs_dim]`.
    pub fn forward(&self, obs: &Tensor) -> Result<Tensor> {
        self.net.forward_raw(obs)
    }
}

/// Visual feedback: saliency maps in [0, 1].
#[derive(Clone, Debug)]
pub struct SaliencyModel {
    pub net: SaliencyNet,
    pub params: Params,
    pub channels: usize,
}

/// Any trained model, as saved in an artifact.
#[derive(Clone, Debug)]
pub enum Model {
    /// Comparative or evaluative feedback.
    Reward(RewardEnsemble),
    Attribute(AttributeModel),
    Keypoint(KeypointModel),
    Saliency(SaliencyModel),
}

impl Model {
    pub fn as_reward(&self) -> Option<&RewardEnsemble> {
        match self {
            Model::Reward(r) => Some(r),
            _ => None,
        }
    }
}
