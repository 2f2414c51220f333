//! Offline RL on labelled data: policies learned from a dataset's transitions with the oracle
//! reward, a relabeled reward or a reward model's, and scored in an environment. The
//! algorithms follow CORL's single-file implementations (Tarasov et al., 2022), whose D4RL
//! locomotion hyperparameters Uni-RLHF reuses (paper, section 5): TD3+BC (Fujimoto & Gu,
//! 2021), IQL (Kostrikov et al., 2021), CQL (Kumar et al., 2020) and behaviour cloning.
//!
//! - [`data`]: D4RL `qlearning_dataset` transitions, state and reward normalization.
//! - [`nets`]: the networks, as plain candle variables so that seeds decide everything.
//! - [`td3bc`], [`iql`], [`cql`], [`bc`]: one gradient step each, and the deterministic action.
//! - [`discrete_cql`]: CQL for discrete actions (d3rlpy's `DiscreteCQL`, the paper's Atari
//!   backbone), acting by the Q-network's argmax.
//! - [`artifact`]: a trained policy on disk (safetensors + JSON), loaded by CLI and server.
//! - [`env`]: environments behind one protocol (built-in demo, child processes, gymnasium).
//! - [`run`]: the training loop with evaluations, used by the CLI and the server's worker.
//! - [`checkpoint`]: a run's whole state, so that a run resumes exactly where it stopped.
//! - [`adam`]: PyTorch's Adam with its state in the open (for checkpoints).

pub mod adam;
pub mod artifact;
pub mod bc;
pub mod bench;
pub mod checkpoint;
pub mod conv;
pub mod cql;
pub mod data;
pub mod discrete_cql;
pub mod env;
pub mod iql;
pub mod nets;
pub mod run;
pub mod td3bc;
#[cfg(test)]
mod tests;

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    #[error("tensor error: {0}")]
    Candle(#[from] candle_core::Error),
    #[error("invalid training data: {0}")]
    Data(String),
    #[error("invalid configuration: {0}")]
    Config(String),
    #[error("policy artifact {}: {reason}", path.display())]
    Artifact { path: PathBuf, reason: String },
    #[error("environment {env}: {reason}")]
    Env { env: String, reason: String },
    #[error("i/o error on {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("json error: {0}")]
    Json(#[from] serde_json::Error),
}

pub type Result<T> = std::result::Result<T, PolicyError>;

pub(crate) fn config_err(msg: impl Into<String>) -> PolicyError {
    PolicyError::Config(msg.into())
}

pub(crate) fn data_err(msg: impl Into<String>) -> PolicyError {
    PolicyError::Data(msg.into())
}

/// The offline RL algorithms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Algo {
    /// TD3+BC (Fujimoto & Gu, 2021).
    #[value(name = "td3bc", alias = "td3_bc", alias = "td3+bc")]
    #[serde(rename = "td3bc", alias = "td3_bc")]
    Td3Bc,
    /// Implicit Q-learning (Kostrikov et al., 2021).
    Iql,
    /// Conservative Q-learning (Kumar et al., 2020), continuous actions.
    Cql,
    /// Behaviour cloning of the whole dataset (MSE to its actions).
    Bc,
    /// Conservative Q-learning for discrete actions (d3rlpy's `DiscreteCQL`): one action
    /// number `0..n` per step, for MiniGrid, Atari and other discrete tasks.
    #[value(name = "discrete_cql", alias = "discrete-cql", alias = "dcql")]
    #[serde(rename = "discrete_cql", alias = "discrete-cql")]
    DiscreteCql,
}

impl Algo {
    pub fn name(self) -> &'static str {
        match self {
            Algo::Td3Bc => "td3bc",
            Algo::Iql => "iql",
            Algo::Cql => "cql",
            Algo::Bc => "bc",
            Algo::DiscreteCql => "discrete_cql",
        }
    }

    /// Whether the algorithm takes discrete actions (one action number per step).
    pub fn is_discrete(self) -> bool {
        matches!(self, Algo::DiscreteCql)
    }
}

/// Hyperparameters shared by the algorithms; the defaults are CORL's for D4RL locomotion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Hyper {
    pub hidden: Vec<usize>,
    pub batch_size: usize,
    pub discount: f64,
    /// Soft target update rate.
    pub tau: f64,
    pub actor_lr: f64,
    pub critic_lr: f64,
    /// TD3+BC: weight of the Q term against the BC term.
    pub alpha: f64,
    /// TD3+BC: target policy smoothing noise and its clip, in units of the largest action.
    pub policy_noise: f64,
    pub noise_clip: f64,
    /// TD3+BC: actor and target updates every this many critic updates.
    pub policy_freq: usize,
    /// IQL: inverse temperature of the advantage weights.
    pub beta: f64,
    /// IQL: the value expectile.
    pub expectile: f64,
    /// CQL: weight of the conservative term (CORL `cql_alpha`).
    pub cql_alpha: f64,
    /// CQL: actions sampled per state and kind (uniform, policy at s, policy at s').
    pub cql_n_actions: usize,
    /// CQL: temperature of the logsumexp.
    pub cql_temp: f64,
    /// CQL: the entropy the temperature tuning aims at (`None` = −action dimensions).
    pub target_entropy: Option<f64>,
    /// Standardize observations with the dataset's mean and std (CORL `normalize`).
    pub normalize_states: bool,
    /// Scale rewards as CORL does for the algorithm: IQL and CQL by `horizon / (max − min
    /// episode return)`; TD3+BC and BC leave them as they are. `None` = the algorithm's
    /// default.
    pub normalize_reward: Option<bool>,
    /// After that normalization, rewards become `reward · reward_scale + reward_bias` (CORL
    /// `cql.py`, whose defaults are 5 and −1; 1 and 0 for the others).
    pub reward_scale: f64,
    pub reward_bias: f64,
    /// Discrete CQL: copy the Q-network into its target every this many steps (d3rlpy's
    /// `target_update_interval`); 0 moves the target by `tau` every step.
    pub target_update_interval: usize,
    /// Discrete CQL: the number of actions (default: the environment's, else the largest
    /// action in the data plus one).
    pub n_actions: Option<usize>,
    /// Image observations (discrete CQL): the convolutions before the MLP (default the
    /// Nature DQN's, [`conv::nature_convs`]) ...
    pub convs: Vec<crate::reward::config::ConvLayer>,
    /// ... and the MLP's hidden widths after them (d3rlpy's pixel encoder: one layer of 512),
    /// in place of `hidden`.
    pub image_hidden: Vec<usize>,
    /// Adam's update in place on the CPU (the same numbers as the composed ops, faster).
    pub fused_adam: bool,
}

impl Default for Hyper {
    fn default() -> Self {
        Hyper {
            hidden: vec![256, 256],
            batch_size: 256,
            discount: 0.99,
            tau: 0.005,
            actor_lr: 3e-4,
            critic_lr: 3e-4,
            alpha: 2.5,
            policy_noise: 0.2,
            noise_clip: 0.5,
            policy_freq: 2,
            beta: 3.0,
            expectile: 0.7,
            cql_alpha: 10.0,
            cql_n_actions: 10,
            cql_temp: 1.0,
            target_entropy: None,
            normalize_states: true,
            normalize_reward: None,
            reward_scale: 1.0,
            reward_bias: 0.0,
            target_update_interval: 0,
            n_actions: None,
            convs: conv::nature_convs(),
            image_hidden: vec![512],
            fused_adam: true,
        }
    }
}

impl Hyper {
    /// CORL's defaults for `algo`: CQL has three hidden layers, a policy learning rate of
    /// 3e-5 and rewards normalized, then times 5 minus 1 (`cql.py` with its hopper-medium
    /// config); the others share [`Hyper::default`].
    ///
    /// CQL's rewards are normalized by default because its soft actor-critic starts with an
    /// entropy temperature of 1 that its policy learning rate lowers only slowly: on rewards
    /// of a unit or less per step (the demo's are minus a distance) the entropy bonus
    /// outweighs every Q difference between actions, the policy's mean drifts to the
    /// entropy-maximizing zero, and the score falls as it trains.
    pub fn defaults_for(algo: Algo) -> Hyper {
        match algo {
            Algo::Cql => Hyper {
                hidden: vec![256, 256, 256],
                actor_lr: 3e-5,
                normalize_reward: Some(true),
                reward_scale: 5.0,
                reward_bias: -1.0,
                ..Hyper::default()
            },
            // d3rlpy's `DiscreteCQLConfig` (the paper's Atari runs) with its vector encoder.
            Algo::DiscreteCql => Hyper {
                batch_size: 32,
                critic_lr: 6.25e-5,
                cql_alpha: 1.0,
                target_update_interval: 8000,
                ..Hyper::default()
            },
            _ => Hyper::default(),
        }
    }

    /// `settings` (a JSON object, or null for none) over the defaults for `algo`; an unknown
    /// key or a value of the wrong type is an error naming it.
    pub fn from_settings(algo: Algo, settings: &serde_json::Value) -> Result<Hyper> {
        let mut base = serde_json::to_value(Hyper::defaults_for(algo))?;
        match (settings, &mut base) {
            (serde_json::Value::Null, _) => {}
            (serde_json::Value::Object(over), serde_json::Value::Object(base)) => {
                for (k, v) in over {
                    base.insert(k.clone(), v.clone());
                }
            }
            _ => return Err(config_err("settings: a JSON object of hyperparameters")),
        }
        let h: Hyper = serde_json::from_value(base).map_err(|e| config_err(e.to_string()))?;
        h.validate()?;
        Ok(h)
    }

    pub fn validate(&self) -> Result<()> {
        if self.hidden.is_empty() || self.hidden.iter().any(|&h| h == 0 || h > 4096) {
            return Err(config_err("hidden: 1 or more layers of 1 to 4096 units"));
        }
        if self.image_hidden.is_empty() || self.image_hidden.iter().any(|&h| h == 0 || h > 4096) {
            return Err(config_err(
                "image_hidden: 1 or more layers of 1 to 4096 units",
            ));
        }
        if self.convs.is_empty() || self.convs.len() > 8 {
            return Err(config_err("convs: 1 to 8 convolution layers"));
        }
        if self.batch_size == 0 || self.batch_size > 65536 {
            return Err(config_err("batch_size: 1 to 65536"));
        }
        let unit = |name: &str, v: f64| {
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(config_err(format!("{name}: from 0 to 1, got {v}")))
            }
        };
        unit("discount", self.discount)?;
        unit("tau", self.tau)?;
        if !(self.expectile > 0.0 && self.expectile < 1.0) {
            return Err(config_err("expectile: strictly between 0 and 1"));
        }
        for (name, v) in [("actor_lr", self.actor_lr), ("critic_lr", self.critic_lr)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(config_err(format!("{name}: a positive number")));
            }
        }
        if self.policy_freq == 0 {
            return Err(config_err("policy_freq: at least 1"));
        }
        if !(1..=1000).contains(&self.cql_n_actions) {
            return Err(config_err("cql_n_actions: 1 to 1000"));
        }
        if !(self.cql_temp > 0.0 && self.cql_temp.is_finite()) {
            return Err(config_err("cql_temp: a positive number"));
        }
        if self.n_actions.is_some_and(|n| !(2..=65536).contains(&n)) {
            return Err(config_err("n_actions: 2 to 65536"));
        }
        if self.target_entropy.is_some_and(|t| !t.is_finite()) {
            return Err(config_err("target_entropy: a finite number"));
        }
        for (name, v) in [
            ("reward_scale", self.reward_scale),
            ("reward_bias", self.reward_bias),
        ] {
            if !v.is_finite() {
                return Err(config_err(format!("{name}: a finite number")));
            }
        }
        for (name, v) in [
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("cql_alpha", self.cql_alpha),
            ("policy_noise", self.policy_noise),
            ("noise_clip", self.noise_clip),
        ] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(config_err(format!("{name}: zero or more")));
            }
        }
        Ok(())
    }

    /// Whether rewards are scaled for `algo` (CORL's per-algorithm default unless set).
    pub fn scales_reward(&self, algo: Algo) -> bool {
        self.normalize_reward
            .unwrap_or(matches!(algo, Algo::Iql | Algo::Cql))
    }
}
