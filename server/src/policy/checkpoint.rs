//! A policy run's whole state between two gradient steps: every network with its target
//! copies, the optimizers' moments and step counts, the random streams' positions, and the
//! run's own bookkeeping (step, evaluations so far, time spent). A run resumed from it takes
//! exactly the steps the uninterrupted run would have taken (a test holds the two equal), so a
//! server that dies mid-run loses only the steps since the last checkpoint.
//!
//! The tensors are one safetensors blob under their state names; the rest is JSON.

use std::collections::HashMap;

use candle_core::{Device, Tensor, Var};
use serde::{Deserialize, Serialize};

use super::env::EvalReport;
use super::run::StepLosses;
use super::{Algo, PolicyError, Result};

pub const FORMAT: &str = "unirlhf-policy-checkpoint";
pub const VERSION: u32 = 1;

/// A learner's counters beside its tensors.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Counters {
    /// Gradient steps the learner has taken (schedules, delayed actor updates).
    pub steps: usize,
    /// Each optimizer's update count, in the learner's order.
    pub adam_steps: Vec<u64>,
    /// Position of the learner's own random stream (TD3+BC's target noise), in words.
    pub rng_word_pos: Option<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CheckpointMeta {
    pub format: String,
    pub version: u32,
    pub algo: Algo,
    pub seed: u64,
    pub total_steps: usize,
    /// Steps done when it was taken.
    pub step: usize,
    /// Position of the minibatch stream, in words.
    pub batch_rng_word_pos: String,
    pub learner: Counters,
    pub evaluations: Vec<(usize, EvalReport)>,
    pub last: StepLosses,
    pub train_seconds: f64,
    pub eval_seconds: f64,
}

pub struct Checkpoint {
    pub meta: CheckpointMeta,
    /// safetensors bytes of every state variable.
    pub tensors: Vec<u8>,
}

impl Checkpoint {
    /// The meta as JSON (what the store keeps beside the tensors).
    pub fn meta_json(&self) -> Result<String> {
        serde_json::to_string(&self.meta).map_err(|e| PolicyError::Config(e.to_string()))
    }

    pub fn from_parts(meta_json: &str, tensors: Vec<u8>) -> Result<Self> {
        let meta: CheckpointMeta = serde_json::from_str(meta_json)
            .map_err(|e| PolicyError::Config(format!("checkpoint: {e}")))?;
        if meta.format != FORMAT || meta.version != VERSION {
            return Err(PolicyError::Config(format!(
                "checkpoint: format {} version {}, expected {FORMAT} {VERSION}",
                meta.format, meta.version
            )));
        }
        Ok(Checkpoint { meta, tensors })
    }
}

/// The variables' values as safetensors bytes.
pub fn encode(vars: &[(String, &Var)]) -> Result<Vec<u8>> {
    let tensors: HashMap<String, Tensor> = vars
        .iter()
        .map(|(n, v)| Ok((n.clone(), v.as_tensor().to_device(&Device::Cpu)?)))
        .collect::<Result<_>>()?;
    let io = |path: std::path::PathBuf| move |source| PolicyError::Io { path, source };
    let dir = tempfile::tempdir().map_err(io(std::env::temp_dir()))?;
    let path = dir.path().join("state.safetensors");
    candle_core::safetensors::save(&tensors, &path)?;
    std::fs::read(&path).map_err(io(path))
}

/// Sets every variable from `bytes` ([`encode`]'s), each of which must be there with its shape.
pub fn restore(vars: &[(String, &Var)], bytes: &[u8]) -> Result<()> {
    let tensors = candle_core::safetensors::load_buffer(bytes, &Device::Cpu)?;
    if tensors.len() != vars.len() {
        return Err(PolicyError::Config(format!(
            "checkpoint holds {} tensors, the run has {}",
            tensors.len(),
            vars.len()
        )));
    }
    for (name, var) in vars {
        let t = tensors
            .get(name)
            .ok_or_else(|| PolicyError::Config(format!("checkpoint has no tensor {name}")))?;
        if t.dims() != var.dims() {
            return Err(PolicyError::Config(format!(
                "checkpoint tensor {name} has shape {:?}, the run {:?}",
                t.dims(),
                var.dims()
            )));
        }
        var.set(&t.to_device(var.device())?)?;
    }
    Ok(())
}

pub fn word_pos(rng: &rand_chacha::ChaCha8Rng) -> String {
    rng.get_word_pos().to_string()
}

pub fn set_word_pos(rng: &mut rand_chacha::ChaCha8Rng, pos: &str) -> Result<()> {
    let pos: u128 = pos
        .parse()
        .map_err(|_| PolicyError::Config(format!("checkpoint: bad stream position {pos}")))?;
    rng.set_word_pos(pos);
    Ok(())
}
