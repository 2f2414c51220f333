//! Environments a policy is scored in, behind one protocol: JSON lines with a child process
//! ([`process`]: `spec`, `reset {seed}`, `step {action}`, optional `render`), the paper's
//! "custom environment" interface made concrete, so any simulator plugs in without rebuilding
//! the server. The built-in demo environment answers the same requests in this process
//! ([`demo`]), so the whole loop runs with no Python simulator.
//!
//! What `--env` names: `demo` (the built-in point mass), `exec:COMMAND ARGS...` (any program
//! that speaks the protocol on stdin/stdout), or else a gymnasium id such as `Hopper-v5`, run
//! by `python/gymnasium_env.py` with `UNIRLHF_PYTHON` (default `python3`).

pub mod demo;
pub mod process;
pub mod scores;

use serde::{Deserialize, Serialize};

use super::{PolicyError, Result};

/// What an environment says about itself (`spec`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnvSpec {
    pub name: String,
    pub obs_dim: usize,
    pub act_dim: usize,
    /// Bounds of each action dimension; actions are clipped to them.
    pub act_low: Vec<f32>,
    pub act_high: Vec<f32>,
    /// Episodes are truncated after this many steps.
    pub max_episode_steps: usize,
    /// Discrete actions: one action number per step, from `act_low` to `act_high` (the
    /// gymnasium adapter's `Discrete(n)` is `act_dim` 1, 0 to n − 1).
    #[serde(default)]
    pub discrete: bool,
    /// Image observations: `[channels, height, width]`, each observation that many pixel
    /// values (0 to 255) channels first (`obs_dim` is their product); `None` for vectors.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<[usize; 3]>,
    /// The task family whose D4RL references score it (`hopper`, `maze2d-umaze`, ...).
    #[serde(default)]
    pub family: Option<String>,
    /// Returns that normalize to 0 and 100, when the environment gives them (the demo does).
    #[serde(default)]
    pub ref_min: Option<f64>,
    #[serde(default)]
    pub ref_max: Option<f64>,
}

impl EnvSpec {
    /// The number of discrete actions (`None` for continuous actions).
    pub fn n_actions(&self) -> Option<usize> {
        match (self.discrete, self.act_high.first()) {
            (true, Some(&hi)) if self.act_dim == 1 && hi >= 1.0 => Some(hi as usize + 1),
            _ => None,
        }
    }

    /// The score references: the environment's own, else its family's D4RL ones.
    pub fn references(&self) -> Option<(f64, f64)> {
        match (self.ref_min, self.ref_max) {
            (Some(lo), Some(hi)) if hi > lo => Some((lo, hi)),
            _ => self.family.as_deref().and_then(scores::d4rl_reference),
        }
    }
}

/// One step's outcome.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepOut {
    pub obs: Vec<f32>,
    pub reward: f64,
    pub terminated: bool,
    pub truncated: bool,
}

pub trait Env: Send {
    fn spec(&self) -> &EnvSpec;
    fn reset(&mut self, seed: u64) -> Result<Vec<f32>>;
    fn step(&mut self, action: &[f32]) -> Result<StepOut>;
}

/// Opens the environment `--env` names (see the module docs).
pub fn open(name: &str) -> Result<Box<dyn Env>> {
    let name = name.trim();
    if name.eq_ignore_ascii_case("demo") || name.eq_ignore_ascii_case("pointmass") {
        return Ok(Box::new(demo::DemoEnv::new()));
    }
    if let Some(cmd) = name.strip_prefix("exec:") {
        let words: Vec<String> = cmd.split_whitespace().map(str::to_owned).collect();
        let Some((program, args)) = words.split_first() else {
            return Err(PolicyError::Env {
                env: name.into(),
                reason: "exec: names no program".into(),
            });
        };
        return Ok(Box::new(process::ProcessEnv::spawn(
            name, program, args, None,
        )?));
    }
    if name.is_empty() || !name.contains("-v") {
        return Err(PolicyError::Env {
            env: name.into(),
            reason: "not `demo`, `exec:COMMAND` or a gymnasium id such as `Hopper-v5`".into(),
        });
    }
    process::ProcessEnv::gymnasium(name).map(|e| Box::new(e) as Box<dyn Env>)
}

/// What [`evaluate`] measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    pub env: String,
    pub episodes: usize,
    pub return_mean: f64,
    pub return_std: f64,
    /// `100 · (return − min) / (max − min)` with the environment's references; `None`
    /// without references.
    pub normalized: Option<f64>,
    pub normalized_std: Option<f64>,
    pub returns: Vec<f64>,
}

/// Runs `episodes` episodes seeded `seed, seed + 1, ...` with the deterministic `policy`.
pub fn evaluate(
    env: &mut dyn Env,
    episodes: usize,
    seed: u64,
    mut policy: impl FnMut(&[f32]) -> Result<Vec<f32>>,
) -> Result<EvalReport> {
    let spec = env.spec().clone();
    let mut returns = Vec::with_capacity(episodes);
    for e in 0..episodes {
        let mut obs = env.reset(seed.wrapping_add(e as u64))?;
        let mut ret = 0f64;
        for _ in 0..spec.max_episode_steps.max(1) {
            let mut a = policy(&obs)?;
            if a.len() != spec.act_dim {
                return Err(PolicyError::Env {
                    env: spec.name.clone(),
                    reason: format!(
                        "the policy gives {} action numbers, the environment takes {}",
                        a.len(),
                        spec.act_dim
                    ),
                });
            }
            for ((x, lo), hi) in a.iter_mut().zip(&spec.act_low).zip(&spec.act_high) {
                *x = x.clamp(*lo, *hi);
            }
            let out = env.step(&a)?;
            ret += out.reward;
            obs = out.obs;
            if out.terminated || out.truncated {
                break;
            }
        }
        returns.push(ret);
    }
    let n = returns.len().max(1) as f64;
    let mean = returns.iter().sum::<f64>() / n;
    let std = (returns.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n).sqrt();
    let refs = spec.references();
    Ok(EvalReport {
        env: spec.name,
        episodes,
        return_mean: mean,
        return_std: std,
        normalized: refs.map(|(lo, hi)| 100.0 * (mean - lo) / (hi - lo)),
        normalized_std: refs.map(|(lo, hi)| 100.0 * std / (hi - lo)),
        returns,
    })
}
