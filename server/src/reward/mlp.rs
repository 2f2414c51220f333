//! MLP reward model (paper appendix "Reward Model Structure", **MLP**; reference code's
//! `RewardModel`): input concat(obs, act) → 3 × 256 hidden → 1 → tanh. The segment score is
//! the sum of the step rewards (Bradley–Terry over returns, paper eq. `equ:comparative1`).
//!
//! The ensemble (3 members by default) gives every member its own initialisation seed and its
//! own shuffle; predictions are the member mean.

use candle_core::{Device, Tensor};
use candle_nn::{Linear, VarBuilder};

use super::config::MlpConfig;
use super::error::Result;
use super::nn;

/// One member: `forward` maps `[N, in_dim]` rows to `[N]` step rewards.
#[derive(Clone, Debug)]
pub struct RewardMlp {
    layers: Vec<Linear>,
    head: Linear,
    cfg: MlpConfig,
}

impl RewardMlp {
    pub fn new(vb: VarBuilder, cfg: &MlpConfig, in_dim: usize) -> Result<Self> {
        Self::with_outputs(vb, cfg, in_dim, 1)
    }

    /// The same trunk with `out_dim` outputs (the attribute-strength model and the keypoint
    /// predictor reuse it).
    pub fn with_outputs(
        vb: VarBuilder,
        cfg: &MlpConfig,
        in_dim: usize,
        out_dim: usize,
    ) -> Result<Self> {
        let mut layers = Vec::with_capacity(cfg.hidden.len());
        let mut d = in_dim;
        for (i, &h) in cfg.hidden.iter().enumerate() {
            layers.push(nn::linear(d, h, vb.pp(format!("l{i}")))?);
            d = h;
        }
        let head = nn::linear(d, out_dim, vb.pp("head"))?;
        Ok(Self {
            layers,
            head,
            cfg: cfg.clone(),
        })
    }

    pub fn config(&self) -> &MlpConfig {
        &self.cfg
    }

    /// Where the weights live (inputs must be there too).
    pub fn device(&self) -> &Device {
        self.head.weight().device()
    }

    /// Raw outputs `[N, out_dim]` before any output activation.
    pub fn forward_raw(&self, x: &Tensor) -> Result<Tensor> {
        let mut h = x.clone();
        for l in &self.layers {
            h = nn::activate(
                &nn::apply(l, &h)?,
                self.cfg.activation,
                self.cfg.leaky_slope,
            )?;
        }
        nn::apply(&self.head, &h)
    }

    /// Step rewards `[N]`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let r = self.forward_raw(x)?.squeeze(1)?;
        Ok(if self.cfg.output_tanh { r.tanh()? } else { r })
    }
}

/// `k` independent members.
#[derive(Clone, Debug)]
pub struct MlpEnsemble {
    pub members: Vec<RewardMlp>,
}

impl MlpEnsemble {
    /// `vbs[i]` builds member i (each from its own seeded store, so inits differ).
    pub fn new(vbs: Vec<VarBuilder>, cfg: &MlpConfig, in_dim: usize) -> Result<Self> {
        let members = vbs
            .into_iter()
            .map(|vb| RewardMlp::new(vb, cfg, in_dim))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self { members })
    }

    /// Mean step reward over the members, `[N]`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let outs = self
            .members
            .iter()
            .map(|m| m.forward(x))
            .collect::<Result<Vec<_>>>()?;
        Ok(Tensor::stack(&outs, 0)?.mean(0)?)
    }

    /// Segment scores (sum of step rewards) for `[B, L, in_dim]` inputs, per member mean: `[B]`.
    pub fn segment_scores(&self, x: &Tensor) -> Result<Tensor> {
        let (b, l, d) = x.dims3()?;
        let r = self.forward(&x.reshape((b * l, d))?)?;
        Ok(r.reshape((b, l))?.sum(1)?)
    }
}
