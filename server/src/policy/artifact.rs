//! A trained policy on disk: a folder with `policy.safetensors` (the actor's layers,
//! `actor.l{i}.weight` `[out, in]` and `.bias`) and `policy.json` ([`PolicyConfig`]). Every
//! algorithm acts the same way, `max_action · tanh(mlp((obs − obs_mean) / obs_std))` (IQL's
//! Gaussian actor by its mean), so one loader serves all: this one, and the NumPy-only
//! `python/unirlhf_policy.py` for a researcher's own code.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use candle_core::{Device, Tensor};
use serde::{Deserialize, Serialize};

use super::data::ObsNorm;
use super::nets::{Mlp, dims};
use super::{Algo, PolicyError, Result};

pub const FORMAT: &str = "unirlhf-policy";
pub const VERSION: u32 = 1;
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
}

/// A loaded policy, acting on the CPU.
pub struct Policy {
    pub config: PolicyConfig,
    net: Mlp,
    norm: ObsNorm,
}

fn artifact_err(path: &Path, reason: impl Into<String>) -> PolicyError {
    PolicyError::Artifact {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

impl Policy {
    pub fn new(config: PolicyConfig, net: &Mlp) -> Result<Self> {
        let norm = ObsNorm {
            mean: config.obs_mean.clone(),
            std: config.obs_std.clone(),
        };
        // Its own copy on the CPU: the trainer's may live on a GPU and keep changing.
        let mut tensors = HashMap::new();
        net.named("actor", &mut tensors);
        let tensors = tensors
            .into_iter()
            .map(|(k, t)| Ok((k, t.to_device(&Device::Cpu)?)))
            .collect::<Result<HashMap<_, _>>>()?;
        let net = Mlp::from_named(
            &tensors,
            "actor",
            &dims(config.obs_dim, &config.hidden, config.act_dim),
        )?;
        Ok(Policy { config, net, norm })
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
        let mut x = obs.to_vec();
        self.norm.apply(&mut x);
        let x = Tensor::from_vec(x, (obs.len() / d, d), &Device::Cpu)?;
        let a = (self.net.forward(&x)?.tanh()? * f64::from(self.config.max_action))?;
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
        let mut tensors = HashMap::new();
        self.net.named("actor", &mut tensors);
        let tmp = dir.join(format!(".{WEIGHTS}.tmp"));
        candle_core::safetensors::save(&tensors, &tmp)?;
        std::fs::rename(&tmp, dir.join(WEIGHTS)).map_err(io(dir.join(WEIGHTS)))?;
        let tmp = dir.join(format!(".{CONFIG}.tmp"));
        std::fs::write(&tmp, serde_json::to_vec_pretty(&self.config)?).map_err(io(tmp.clone()))?;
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
        if config.obs_mean.len() != config.obs_dim || config.obs_std.len() != config.obs_dim {
            return Err(artifact_err(
                &cfg_path,
                "obs_mean / obs_std do not match obs_dim",
            ));
        }
        let weights = dir.join(WEIGHTS);
        let tensors = candle_core::safetensors::load(&weights, &Device::Cpu)
            .map_err(|e| artifact_err(&weights, e.to_string()))?;
        let net = Mlp::from_named(
            &tensors,
            "actor",
            &dims(config.obs_dim, &config.hidden, config.act_dim),
        )
        .map_err(|e| artifact_err(&weights, e.to_string()))?;
        let norm = ObsNorm {
            mean: config.obs_mean.clone(),
            std: config.obs_std.clone(),
        };
        Ok(Policy { config, net, norm })
    }
}
