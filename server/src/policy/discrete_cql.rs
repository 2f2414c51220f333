//! Conservative Q-learning for discrete actions (Kumar, Zhou, Tucker & Levine, 2020, CQL(H)
//! on a Q-network as in the paper's Atari experiments), as d3rlpy's `DiscreteCQL`, which
//! Uni-RLHF uses for its Atari table (paper §5.2): one Q-value per action, Double DQN targets
//! `r + γ·Q_target(s', argmax_a Q(s', a))`, a Huber TD loss, and the conservative term
//! `α · (logsumexp_a Q(s, a) − Q(s, a_data))` (temperature `cql_temp`, 1 in d3rlpy).
//!
//! The target network is copied every `target_update_interval` steps (d3rlpy's hard update;
//! 0 moves it by `tau` every step instead). The policy acts by `argmax_a Q(s, a)`, so the
//! artifact's actor is the Q-network itself ([`super::artifact::PolicyConfig::discrete`]).

use candle_core::{Device, Tensor};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::adam::Adam;
use super::checkpoint::Counters;
use super::conv::{ImageInput, Net};
use super::cql::soft_max;
use super::data::Batch;
use super::td3bc::adam;
use super::{Hyper, Result, config_err, data_err};

pub struct DiscreteCql {
    pub q: Net,
    q_target: Net,
    opt: Adam,
    n_actions: usize,
    hyper: Hyper,
    steps: usize,
    dev: Device,
}

/// Losses of one step.
#[derive(Clone, Copy, Debug, Default)]
pub struct DiscreteCqlLog {
    /// The Huber TD loss plus `α` times the gap.
    pub loss: f32,
    pub td_loss: f32,
    /// `logsumexp_a Q(s, a) − Q(s, a_data)`, before `α`.
    pub cql_gap: f32,
    pub q_mean: f32,
}

/// The Huber loss with threshold 1 (PyTorch's `smooth_l1_loss`, which d3rlpy's DQN uses),
/// averaged: `½x²` inside [−1, 1], `|x| − ½` outside.
pub fn huber(x: &Tensor) -> Result<Tensor> {
    let a = x.abs()?;
    let inside = a.minimum(1.0)?;
    Ok(((inside.sqr()? * 0.5)? + (a - inside)?)?.mean_all()?)
}

/// The action indices of a batch, checked: whole numbers in `0..n`.
pub fn action_indices(act: &[f32], n: usize) -> Result<Vec<u32>> {
    act.iter()
        .map(|&a| {
            if a >= 0.0 && a.fract() == 0.0 && (a as usize) < n {
                Ok(a as u32)
            } else {
                Err(data_err(format!(
                    "action {a} is not one of the {n} discrete actions 0..{}",
                    n - 1
                )))
            }
        })
        .collect()
}

impl DiscreteCql {
    /// On vector observations of `obs_dim` numbers, or on `image`s (the Nature-DQN trunk,
    /// then `hyper.image_hidden`).
    pub fn new(
        obs_dim: usize,
        image: Option<&ImageInput>,
        n_actions: usize,
        hyper: &Hyper,
        seed: u64,
        dev: &Device,
    ) -> Result<Self> {
        if n_actions < 2 {
            return Err(config_err("discrete CQL needs at least 2 actions"));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let hidden = if image.is_some() {
            &hyper.image_hidden
        } else {
            &hyper.hidden
        };
        let q = Net::new(&mut rng, obs_dim, image, hidden, n_actions, dev)?;
        Ok(DiscreteCql {
            opt: adam(q.vars(), hyper.critic_lr, hyper.fused_adam)?,
            q_target: q.duplicate()?,
            q,
            n_actions,
            hyper: hyper.clone(),
            steps: 0,
            dev: dev.clone(),
        })
    }

    pub fn n_actions(&self) -> usize {
        self.n_actions
    }

    pub(crate) fn state_vars(&self) -> Vec<(String, &candle_core::Var)> {
        let mut v = self.q.state_vars("q");
        v.extend(self.q_target.state_vars("q_target"));
        v.extend(self.opt.state_vars("opt"));
        v
    }

    pub(crate) fn counters(&self) -> Counters {
        Counters {
            steps: self.steps,
            adam_steps: vec![self.opt.t],
            rng_word_pos: None,
        }
    }

    pub(crate) fn set_counters(&mut self, c: &Counters) -> Result<()> {
        let [t] = c.adam_steps[..] else {
            return Err(config_err("checkpoint: discrete CQL has one optimizer"));
        };
        (self.steps, self.opt.t) = (c.steps, t);
        Ok(())
    }

    /// Q-values of every action, `[N, n_actions]`.
    pub fn q_values(&self, obs: &Tensor) -> Result<Tensor> {
        self.q.forward(obs)
    }

    pub fn train_step(&mut self, b: &Batch) -> Result<DiscreteCqlLog> {
        let bs = b.size;
        let obs_dim = b.obs.len() / bs.max(1);
        let obs = Tensor::from_slice(&b.obs, (bs, obs_dim), &self.dev)?;
        let next_obs = Tensor::from_slice(&b.next_obs, (bs, obs_dim), &self.dev)?;
        let rew = Tensor::from_slice(&b.rew, bs, &self.dev)?;
        let not_done: Vec<f32> = b.done.iter().map(|d| 1.0 - d).collect();
        let not_done = Tensor::from_vec(not_done, bs, &self.dev)?;
        let idx = Tensor::from_vec(action_indices(&b.act, self.n_actions)?, (bs, 1), &self.dev)?;
        self.steps += 1;

        // Double DQN: the online net picks the next action, the target net values it.
        let next_best = self.q.forward(&next_obs)?.detach().argmax_keepdim(1)?;
        let next_q = self
            .q_target
            .forward(&next_obs)?
            .gather(&next_best, 1)?
            .squeeze(1)?;
        let y = (rew + (not_done * self.hyper.discount)?.mul(&next_q)?)?.detach();

        let q_all = self.q.forward(&obs)?;
        let q_data = q_all.gather(&idx, 1)?.squeeze(1)?;
        let td_loss = huber(&(&q_data - y)?)?;
        let gap = (soft_max(&q_all, self.hyper.cql_temp)? - &q_data)?.mean_all()?;
        let loss = (&td_loss + (&gap * self.hyper.cql_alpha)?)?;
        self.opt.backward_step(&loss)?;

        let every = self.hyper.target_update_interval;
        if every == 0 {
            self.q_target.soft_update(&self.q, self.hyper.tau)?;
        } else if self.steps.is_multiple_of(every) {
            self.q_target.soft_update(&self.q, 1.0)?;
        }
        Ok(DiscreteCqlLog {
            loss: loss.to_scalar::<f32>()?,
            td_loss: td_loss.to_scalar::<f32>()?,
            cql_gap: gap.to_scalar::<f32>()?,
            q_mean: q_data.mean_all()?.to_scalar::<f32>()?,
        })
    }
}

#[cfg(test)]
mod tests;
