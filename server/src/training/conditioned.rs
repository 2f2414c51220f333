//! The inputs of an attribute-conditioned policy run (the paper's §5.3, attribute-conditioned
//! TD3+BC): "we first evaluated the attribute strengths of the trajectories in the datasets,
//! then obtained the rewards corresponding to each time step on the trajectories using the
//! reward model, and finally used evaluated attribute strengths and rewards to train TD3BC".
//! So every step is conditioned on its own episode's strengths (ζ's mean over the episode,
//! constant within it, so a transition and its successor share the condition) and rewarded by
//! the conditioned reward for those strengths; the trained policy then acts for any target.
//!
//! And of a keypoint-conditioned run (the paper's appendix on keypoint feedback, TD3+BC on
//! maze2d): the keypoint predictor g becomes the policy's subgoal net, so every observation is
//! `concat(s, g(s))` in training and when the policy acts.

use crate::policy::artifact::{Condition, Subgoal, SubgoalNet};
use crate::policy::data::Steps;
use crate::reward::config::Activation;
use crate::reward::data::Steps as RewardSteps;
use crate::reward::model::{AttributeModel, KeypointModel};
use crate::reward::predict::{attribute_strengths, predict_rewards_per_target};

use super::sets::{PREDICT_BATCH, episode_ends};

/// A conditioned run's data: observations with each step's strengths appended (rows of
/// `obs_dim + k`), the model's rewards for them, and the condition acting for `target`.
pub struct Conditioned {
    pub obs: Vec<f32>,
    pub rewards: Vec<f32>,
    pub condition: Condition,
    /// The dataset's own strengths per episode (for reports): `k` values per episode.
    pub episode_strengths: Vec<Vec<f32>>,
}

/// The keypoint predictor as a policy's subgoal net: its layers `l{i}` and `head` become
/// `subgoal.l{i}` and `subgoal.l{last}`.
pub fn subgoal_of(model: &KeypointModel) -> anyhow::Result<SubgoalNet> {
    let cfg = model.net.config();
    let slope = match cfg.activation {
        Activation::LeakyRelu => cfg.leaky_slope as f32,
        Activation::Relu => 0.0,
    };
    let tensors = model.params.tensors()?;
    let n = cfg.hidden.len();
    let mut out = std::collections::HashMap::new();
    for i in 0..=n {
        let from = if i == n {
            "head".to_string()
        } else {
            format!("l{i}")
        };
        for p in ["weight", "bias"] {
            let t = tensors
                .get(&format!("{from}.{p}"))
                .ok_or_else(|| anyhow::anyhow!("the keypoint model has no tensor {from}.{p}"))?;
            out.insert(
                format!("subgoal.l{i}.{p}"),
                t.to_device(&candle_core::Device::Cpu)?,
            );
        }
    }
    Ok(SubgoalNet {
        spec: Subgoal {
            hidden: cfg.hidden.clone(),
            slope,
        },
        tensors: out,
    })
}

/// Observations of `s` with their subgoals appended: rows `concat(obs, g(obs))`.
pub fn with_subgoals(g: &SubgoalNet, s: &Steps) -> anyhow::Result<Vec<f32>> {
    let d = s.obs_dim;
    let goals = g.predict(s.obs, d)?;
    if goals.len() != s.obs.len() {
        anyhow::bail!(
            "the keypoint model predicts {} numbers for {} observation values: it was trained \
             on another dataset",
            goals.len(),
            s.obs.len()
        );
    }
    Ok(s.obs
        .chunks_exact(d)
        .zip(goals.chunks_exact(d))
        .flat_map(|(o, g)| o.iter().chain(g).copied())
        .collect())
}

/// The inputs of an attribute-conditioned run on `s` with `model`, acting for `target`.
pub fn attribute_conditioned(
    model: &AttributeModel,
    s: Steps,
    target: Vec<f32>,
) -> anyhow::Result<Conditioned> {
    let condition = Condition::new(model.attributes.clone(), target)?;
    let spec = &model.reward.spec;
    if spec.obs != (crate::reward::data::ObsSpec::Vector { dim: s.obs_dim })
        || spec.act_dim != s.act_dim
    {
        anyhow::bail!(
            "the dataset has observations of {} and {} action values, the attribute model \
             expects {:?} and {}",
            s.obs_dim,
            s.act_dim,
            spec.obs,
            spec.act_dim
        );
    }
    let mut steps = RewardSteps::vector(s.obs.to_vec(), s.obs_dim, s.actions.to_vec(), s.act_dim)?;
    steps.episode_ends = episode_ends(s.terminals, s.timeouts);
    let strengths = attribute_strengths(model, &steps, PREDICT_BATCH)?;
    let rewards = predict_rewards_per_target(model, &steps, &strengths, PREDICT_BATCH)?;
    let k = condition.target.len();
    let obs: Vec<f32> = s
        .obs
        .chunks_exact(s.obs_dim)
        .zip(strengths.chunks_exact(k))
        .flat_map(|(o, c)| o.iter().chain(c).copied())
        .collect();
    let mut episode_strengths = Vec::new();
    for (t, end) in steps.episode_ends.iter().enumerate() {
        if *end || t + 1 == steps.episode_ends.len() {
            episode_strengths.push(strengths[t * k..(t + 1) * k].to_vec());
        }
    }
    Ok(Conditioned {
        obs,
        rewards,
        condition,
        episode_strengths,
    })
}
