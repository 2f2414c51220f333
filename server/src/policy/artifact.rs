//! A trained policy on disk: a folder with `policy.safetensors` (the actor's layers,
//! `actor.l{i}.weight` `[out, in]` and `.bias`) and `policy.json` ([`PolicyConfig`]). Every
//! algorithm acts the same way, `max_action · tanh(mlp((obs − obs_mean) / obs_std))` (IQL's
//! Gaussian actor by its mean), so one loader serves all: this one, and the NumPy-only
//! `python/unirlhf_policy.py` for a researcher's own code. A conditioned policy (the paper's
//! attribute-conditioned TD3+BC, [`Condition`]) takes `concat(obs, target)` in place of `obs`;
//! a keypoint-conditioned one ([`Subgoal`]) `concat(obs, g(obs))`, with the keypoint predictor
//! g stored beside the actor as `subgoal.l{i}.*`; `obs_mean` / `obs_std` cover the whole input
//! (`obs`, then the subgoal, then the target). A discrete-action policy (discrete CQL,
//! [`PolicyConfig::discrete`] = n) stores its Q-network as the actor, `n` outputs, and acts
//! by the index of the largest: one action number per step. On image observations
//! ([`PolicyConfig::image`]) that Q-network starts with convolutions, `actor.conv{i}.*`
//! ([`super::conv`]); it reads the pixels' byte values and `obs_mean` / `obs_std` are empty.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use candle_core::{Device, Tensor};
use serde::{Deserialize, Serialize};

use super::conv::{ImageInput, Net};
use super::data::ObsNorm;
use super::nets::{Mlp, dims};
use super::{Algo, PolicyError, Result};

pub const FORMAT: &str = "unirlhf-policy";
/// Version 2 adds [`PolicyConfig::condition`] and [`PolicyConfig::subgoal`], version 3
/// [`PolicyConfig::discrete`] and [`PolicyConfig::image`]; a policy is written with the oldest version that holds it
/// ([`PolicyConfig::min_version`]), so older loaders keep reading what they can.
pub const VERSION: u32 = 3;
pub const WEIGHTS: &str = "policy.safetensors";
pub const CONFIG: &str = "policy.json";

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicyConfig {
    pub format: String,
    pub version: u32,
    pub algo: Algo,
    pub obs_dim: usize,
    pub act_dim: usize,
    pub hidden: Vec<usize>,
    pub max_action: f32,
    pub obs_mean: Vec<f32>,
    pub obs_std: Vec<f32>,
    /// Gradient steps it was trained for.
    pub steps: usize,
    pub seed: u64,
    /// Where the rewards came from: `oracle` (the file's), `rewards:FILE`, `model:DIR`.
    pub reward: String,
    pub dataset: String,
    /// What the policy takes besides the observation (none: the observation alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub condition: Option<Condition>,
    /// A keypoint-conditioned policy's subgoal predictor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subgoal: Option<Subgoal>,
    /// Discrete actions: the number of them; the actor gives one Q-value each and the
    /// action is the argmax (`act_dim` is 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discrete: Option<usize>,
    /// Image observations (`obs_dim` = `C · H · W` pixels, channels first) and the
    /// convolutions before the actor's MLP, whose `hidden` widths follow them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<ImageInput>,
}

/// The keypoint predictor g(s) of a keypoint-conditioned policy (the paper's appendix on
/// keypoint feedback: "the policy are trained with inputs that consist of the states and
/// keypoint predictions as an additional concatenation, π(s_t, g(s_t))"): an MLP from the
/// observation to the predicted nearest key state, leaky ReLU between layers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Subgoal {
    /// Hidden widths; input and output are the observation.
    pub hidden: Vec<usize>,
    /// The leaky ReLU's negative slope (0: ReLU).
    pub slope: f32,
}

/// The target attribute strengths an attribute-conditioned policy acts for (the paper's
/// §5.3: "we concatenated the target relative attribute strengths to the inputs of both the
/// policy and value networks"), appended to every observation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    /// The attribute model's names, in input order.
    pub attributes: Vec<String>,
    /// Strengths in [0, 1], one per attribute: what the policy acts for unless told another.
    pub target: Vec<f32>,
}

impl Condition {
    /// A condition for `attributes` with `target`, checked: one value in [0, 1] each.
    pub fn new(attributes: Vec<String>, target: Vec<f32>) -> Result<Self> {
        if target.len() != attributes.len() {
            return Err(PolicyError::Config(format!(
                "the target has {} values for {} attributes ({})",
                target.len(),
                attributes.len(),
                attributes.join(", ")
            )));
        }
        if let Some(v) = target.iter().find(|v| !(0.0..=1.0).contains(*v)) {
            return Err(PolicyError::Config(format!(
                "target strength {v} is outside [0, 1]"
            )));
        }
        Ok(Condition { attributes, target })
    }
}

/// A subgoal predictor with its weights (`subgoal.l{i}.weight` / `.bias`, on the CPU), as a
/// run carries it into its policy.
#[derive(Clone, Debug)]
pub struct SubgoalNet {
    pub spec: Subgoal,
    pub tensors: HashMap<String, Tensor>,
}

impl SubgoalNet {
    pub fn mlp(&self, obs_dim: usize) -> Result<Mlp> {
        Mlp::from_named(
            &self.tensors,
            "subgoal",
            &dims(obs_dim, &self.spec.hidden, obs_dim),
        )
    }

    /// g(s) of `n` observations, row-major.
    pub fn predict(&self, obs: &[f32], obs_dim: usize) -> Result<Vec<f32>> {
        let net = self.mlp(obs_dim)?;
        let n = obs.len() / obs_dim.max(1);
        let x = Tensor::from_slice(obs, (n, obs_dim), &Device::Cpu)?;
        Ok(net
            .forward_leaky(&x, f64::from(self.spec.slope))?
            .flatten_all()?
            .to_vec1::<f32>()?)
    }
}

impl PolicyConfig {
    /// Numbers the actor reads per step: the observation, the subgoal and the condition.
    pub fn input_dim(&self) -> usize {
        self.obs_dim
            + self.subgoal.as_ref().map_or(0, |_| self.obs_dim)
            + self.condition.as_ref().map_or(0, |c| c.target.len())
    }

    /// The actor's outputs: an action's numbers, or one Q-value per discrete action.
    pub fn output_dim(&self) -> usize {
        self.discrete.unwrap_or(self.act_dim)
    }

    /// The oldest format version that holds this config.
    pub fn min_version(&self) -> u32 {
        if self.discrete.is_some() || self.image.is_some() {
            3
        } else if self.condition.is_some() || self.subgoal.is_some() {
            2
        } else {
            1
        }
    }

    /// The actor MLP's widths (on images, from the convolutions' features).
    fn actor_dims(&self) -> Result<Vec<usize>> {
        let input = match &self.image {
            Some(i) => i.flat()?,
            None => self.input_dim(),
        };
        Ok(dims(input, &self.hidden, self.output_dim()))
    }

    /// The actor from tensors `actor.*`, shapes checked.
    fn actor(&self, tensors: &HashMap<String, Tensor>) -> Result<Net> {
        Net::from_named(tensors, "actor", self.image.as_ref(), &self.actor_dims()?)
    }

    fn subgoal_dims(&self) -> Option<Vec<usize>> {
        self.subgoal
            .as_ref()
            .map(|g| dims(self.obs_dim, &g.hidden, self.obs_dim))
    }
}

/// A loaded policy, acting on the CPU.
pub struct Policy {
    pub config: PolicyConfig,
    net: Net,
    norm: ObsNorm,
    subgoal: Option<Mlp>,
}

fn artifact_err(path: &Path, reason: impl Into<String>) -> PolicyError {
    PolicyError::Artifact {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

impl Policy {
    /// The policy of `config` with the actor `net` (and the subgoal net when the config has
    /// one).
    pub fn new(config: PolicyConfig, net: &Net, subgoal: Option<&Mlp>) -> Result<Self> {
        let norm = ObsNorm {
            mean: config.obs_mean.clone(),
            std: config.obs_std.clone(),
        };
        // Its own copy on the CPU: the trainer's may live on a GPU and keep changing.
        let mut tensors = HashMap::new();
        net.named("actor", &mut tensors);
        if let Some(g) = subgoal {
            g.named("subgoal", &mut tensors);
        }
        let tensors = tensors
            .into_iter()
            .map(|(k, t)| Ok((k, t.to_device(&Device::Cpu)?)))
            .collect::<Result<HashMap<_, _>>>()?;
        let net = config.actor(&tensors)?;
        let subgoal = match config.subgoal_dims() {
            Some(d) => Some(Mlp::from_named(&tensors, "subgoal", &d)?),
            None => None,
        };
        Ok(Policy {
            config,
            net,
            norm,
            subgoal,
        })
    }

    /// The same policy acting for another target (conditioned policies only).
    pub fn with_target(mut self, target: Vec<f32>) -> Result<Self> {
        let Some(c) = self.config.condition.take() else {
            return Err(PolicyError::Config(
                "this policy is not conditioned on attributes: it takes no target".into(),
            ));
        };
        self.config.condition = Some(Condition::new(c.attributes, target)?);
        Ok(self)
    }

    /// Actions for `n` observations, row-major.
    pub fn act_batch(&self, obs: &[f32]) -> Result<Vec<f32>> {
        let d = self.config.obs_dim;
        if !obs.len().is_multiple_of(d) {
            return Err(PolicyError::Config(format!(
                "observations of {} numbers are not rows of {d}",
                obs.len()
            )));
        }
        let n = obs.len() / d;
        let goals = match (&self.subgoal, &self.config.subgoal) {
            (Some(net), Some(g)) => {
                let x = Tensor::from_slice(obs, (n, d), &Device::Cpu)?;
                net.forward_leaky(&x, f64::from(g.slope))?
                    .flatten_all()?
                    .to_vec1::<f32>()?
            }
            _ => Vec::new(),
        };
        let target = self
            .config
            .condition
            .as_ref()
            .map_or(&[][..], |c| &c.target);
        let mut x = Vec::with_capacity(n * self.config.input_dim());
        for (i, o) in obs.chunks_exact(d).enumerate() {
            x.extend_from_slice(o);
            if !goals.is_empty() {
                x.extend_from_slice(&goals[i * d..(i + 1) * d]);
            }
            x.extend_from_slice(target);
        }
        self.norm.apply(&mut x);
        let x = Tensor::from_vec(x, (n, self.config.input_dim()), &Device::Cpu)?;
        let out = self.net.forward(&x)?;
        if self.config.discrete.is_some() {
            let best = out.argmax_keepdim(1)?.flatten_all()?.to_vec1::<u32>()?;
            return Ok(best.into_iter().map(|a| a as f32).collect());
        }
        let a = (out.tanh()? * f64::from(self.config.max_action))?;
        Ok(a.flatten_all()?.to_vec1::<f32>()?)
    }

    pub fn act(&self, obs: &[f32]) -> Result<Vec<f32>> {
        if obs.len() != self.config.obs_dim {
            return Err(PolicyError::Config(format!(
                "an observation of {} numbers for a policy of {}",
                obs.len(),
                self.config.obs_dim
            )));
        }
        self.act_batch(obs)
    }

    /// Writes the folder (created if needed); files are renamed into place.
    pub fn save(&self, dir: &Path) -> Result<()> {
        let io = |path: PathBuf| move |source| PolicyError::Io { path, source };
        std::fs::create_dir_all(dir).map_err(io(dir.to_path_buf()))?;
        let mut config = self.config.clone();
        config.version = config.min_version();
        let mut tensors = HashMap::new();
        self.net.named("actor", &mut tensors);
        if let Some(g) = &self.subgoal {
            g.named("subgoal", &mut tensors);
        }
        let tmp = dir.join(format!(".{WEIGHTS}.tmp"));
        candle_core::safetensors::save(&tensors, &tmp)?;
        std::fs::rename(&tmp, dir.join(WEIGHTS)).map_err(io(dir.join(WEIGHTS)))?;
        let tmp = dir.join(format!(".{CONFIG}.tmp"));
        std::fs::write(&tmp, serde_json::to_vec_pretty(&config)?).map_err(io(tmp.clone()))?;
        std::fs::rename(&tmp, dir.join(CONFIG)).map_err(io(dir.join(CONFIG)))?;
        Ok(())
    }

    pub fn load(dir: &Path) -> Result<Self> {
        let cfg_path = dir.join(CONFIG);
        let text = std::fs::read_to_string(&cfg_path).map_err(|e| {
            artifact_err(
                dir,
                format!("cannot read {CONFIG} ({e}): is this a policy folder?"),
            )
        })?;
        let config: PolicyConfig = serde_json::from_str(&text)
            .map_err(|e| artifact_err(&cfg_path, format!("not a policy config: {e}")))?;
        if config.format != FORMAT || config.version > VERSION {
            return Err(artifact_err(
                &cfg_path,
                format!(
                    "format {} version {} is not {FORMAT} version {VERSION} or older",
                    config.format, config.version
                ),
            ));
        }
        if let Some(c) = config.condition.clone() {
            Condition::new(c.attributes, c.target)
                .map_err(|e| artifact_err(&cfg_path, format!("condition: {e}")))?;
        }
        let input = config.input_dim();
        match &config.image {
            Some(i) => {
                if i.pixels() != config.obs_dim
                    || config.discrete.is_none()
                    || config.condition.is_some()
                    || config.subgoal.is_some()
                {
                    return Err(artifact_err(
                        &cfg_path,
                        "an image policy is a discrete one on obs_dim = channels · height · \
                         width pixels, with no condition or subgoal",
                    ));
                }
                if !config.obs_mean.is_empty() || !config.obs_std.is_empty() {
                    return Err(artifact_err(
                        &cfg_path,
                        "an image policy has no obs_mean / obs_std (pixels are scaled by 1/255)",
                    ));
                }
            }
            None if config.obs_mean.len() != input || config.obs_std.len() != input => {
                return Err(artifact_err(
                    &cfg_path,
                    "obs_mean / obs_std do not match obs_dim (plus the condition's target)",
                ));
            }
            None => {}
        }
        let weights = dir.join(WEIGHTS);
        let tensors = candle_core::safetensors::load(&weights, &Device::Cpu)
            .map_err(|e| artifact_err(&weights, e.to_string()))?;
        if config
            .discrete
            .is_some_and(|n| n < 2 || config.act_dim != 1)
        {
            return Err(artifact_err(
                &cfg_path,
                "a discrete policy has act_dim 1 and 2 or more actions",
            ));
        }
        let net = config
            .actor(&tensors)
            .map_err(|e| artifact_err(&weights, e.to_string()))?;
        let subgoal = match config.subgoal_dims() {
            Some(d) => Some(
                Mlp::from_named(&tensors, "subgoal", &d)
                    .map_err(|e| artifact_err(&weights, e.to_string()))?,
            ),
            None => None,
        };
        let norm = ObsNorm {
            mean: config.obs_mean.clone(),
            std: config.obs_std.clone(),
        };
        Ok(Policy {
            config,
            net,
            norm,
            subgoal,
        })
    }
}
