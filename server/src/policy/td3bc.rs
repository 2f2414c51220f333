//! TD3+BC (Fujimoto & Gu, "A Minimalist Approach to Offline Reinforcement Learning", 2021), as
//! CORL's `td3_bc.py`: twin critics with clipped double-Q targets and target policy smoothing;
//! every `policy_freq` steps the actor maximizes `λ·Q(s, π(s)) − ‖π(s) − a‖²` with
//! `λ = α / mean|Q|`, and the targets move by `tau`.

use candle_core::{Device, Tensor, Var};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::adam::Adam;
use super::checkpoint::{self, Counters};
use super::data::Batch;
use super::nets::{Actor, Mlp, dims, q_value};
use super::{Hyper, Result, config_err};

pub struct Td3Bc {
    pub actor: Actor,
    actor_target: Actor,
    q1: Mlp,
    q2: Mlp,
    q1_target: Mlp,
    q2_target: Mlp,
    actor_opt: Adam,
    critic_opt: Adam,
    hyper: Hyper,
    steps: usize,
    rng: ChaCha8Rng,
    dev: Device,
}

/// Losses of one step (the actor's only on the steps it is updated).
#[derive(Clone, Copy, Debug, Default)]
pub struct Td3BcLog {
    pub critic_loss: f32,
    pub actor_loss: Option<f32>,
    pub q_mean: f32,
}

pub(crate) fn adam(vars: Vec<candle_core::Var>, lr: f64, fused: bool) -> Result<Adam> {
    let mut opt = Adam::new(vars, lr)?;
    opt.fused = fused;
    Ok(opt)
}

/// A batch as tensors: observations, actions, rewards, next observations, not-done.
pub(crate) struct Tensors {
    pub obs: Tensor,
    pub act: Tensor,
    pub rew: Tensor,
    pub next_obs: Tensor,
    pub not_done: Tensor,
}

impl Tensors {
    pub fn of(b: &Batch, obs_dim: usize, act_dim: usize, dev: &Device) -> Result<Self> {
        let not_done: Vec<f32> = b.done.iter().map(|d| 1.0 - d).collect();
        Ok(Tensors {
            obs: Tensor::from_slice(&b.obs, (b.size, obs_dim), dev)?,
            act: Tensor::from_slice(&b.act, (b.size, act_dim), dev)?,
            rew: Tensor::from_slice(&b.rew, b.size, dev)?,
            next_obs: Tensor::from_slice(&b.next_obs, (b.size, obs_dim), dev)?,
            not_done: Tensor::from_vec(not_done, b.size, dev)?,
        })
    }
}

fn mse(a: &Tensor, b: &Tensor) -> Result<Tensor> {
    Ok((a - b)?.sqr()?.mean_all()?)
}

impl Td3Bc {
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        max_action: f32,
        hyper: &Hyper,
        seed: u64,
        dev: &Device,
    ) -> Result<Self> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let actor = Mlp::new(&mut rng, &dims(obs_dim, &hyper.hidden, act_dim), dev)?;
        let critic_dims = dims(obs_dim + act_dim, &hyper.hidden, 1);
        let q1 = Mlp::new(&mut rng, &critic_dims, dev)?;
        let q2 = Mlp::new(&mut rng, &critic_dims, dev)?;
        let actor_opt = adam(actor.vars(), hyper.actor_lr, hyper.fused_adam)?;
        let critic_opt = adam(
            [q1.vars(), q2.vars()].concat(),
            hyper.critic_lr,
            hyper.fused_adam,
        )?;
        let max_action = f64::from(max_action);
        Ok(Td3Bc {
            actor_target: Actor {
                net: actor.duplicate()?,
                max_action,
            },
            q1_target: q1.duplicate()?,
            q2_target: q2.duplicate()?,
            actor: Actor {
                net: actor,
                max_action,
            },
            q1,
            q2,
            actor_opt,
            critic_opt,
            hyper: hyper.clone(),
            steps: 0,
            rng,
            dev: dev.clone(),
        })
    }

    /// Every variable of the learner's state, by name (checkpoints).
    pub(crate) fn state_vars(&self) -> Vec<(String, &Var)> {
        let mut v = self.actor.net.state_vars("actor");
        v.extend(self.actor_target.net.state_vars("actor_target"));
        v.extend(self.q1.state_vars("q1"));
        v.extend(self.q2.state_vars("q2"));
        v.extend(self.q1_target.state_vars("q1_target"));
        v.extend(self.q2_target.state_vars("q2_target"));
        v.extend(self.actor_opt.state_vars("actor_opt"));
        v.extend(self.critic_opt.state_vars("critic_opt"));
        v
    }

    pub(crate) fn counters(&self) -> Counters {
        Counters {
            steps: self.steps,
            adam_steps: vec![self.actor_opt.t, self.critic_opt.t],
            rng_word_pos: Some(checkpoint::word_pos(&self.rng)),
        }
    }

    pub(crate) fn set_counters(&mut self, c: &Counters) -> Result<()> {
        let [a, q] = c.adam_steps[..] else {
            return Err(config_err("checkpoint: TD3+BC has two optimizers"));
        };
        (self.steps, self.actor_opt.t, self.critic_opt.t) = (c.steps, a, q);
        let pos = c.rng_word_pos.as_deref().unwrap_or("0");
        checkpoint::set_word_pos(&mut self.rng, pos)
    }

    pub fn train_step(&mut self, b: &Batch) -> Result<Td3BcLog> {
        let h = &self.hyper;
        let max_action = self.actor.max_action;
        let act_dim = b.act.len() / b.size.max(1);
        let obs_dim = b.obs.len() / b.size.max(1);
        let t = Tensors::of(b, obs_dim, act_dim, &self.dev)?;
        self.steps += 1;

        // Critics: clipped double-Q target with smoothed target actions.
        let clip = h.noise_clip * max_action;
        let noise: Vec<f32> = (0..b.size * act_dim)
            .map(|_| {
                let z: f64 = StandardNormal.sample(&mut self.rng);
                (z * h.policy_noise * max_action).clamp(-clip, clip) as f32
            })
            .collect();
        let noise = Tensor::from_vec(noise, (b.size, act_dim), &self.dev)?;
        let next_act =
            (self.actor_target.forward(&t.next_obs)? + noise)?.clamp(-max_action, max_action)?;
        let tq = q_value(&self.q1_target, &t.next_obs, &next_act)?.minimum(&q_value(
            &self.q2_target,
            &t.next_obs,
            &next_act,
        )?)?;
        let target = (&t.rew + (t.not_done * h.discount)?.mul(&tq)?)?.detach();
        let q1 = q_value(&self.q1, &t.obs, &t.act)?;
        let q2 = q_value(&self.q2, &t.obs, &t.act)?;
        let critic_loss = (mse(&q1, &target)? + mse(&q2, &target)?)?;
        self.critic_opt.backward_step(&critic_loss)?;
        let mut log = Td3BcLog {
            critic_loss: critic_loss.to_scalar::<f32>()?,
            actor_loss: None,
            q_mean: q1.mean_all()?.to_scalar::<f32>()?,
        };

        if self.steps.is_multiple_of(h.policy_freq) {
            let pi = self.actor.forward(&t.obs)?;
            let q = q_value(&self.q1, &t.obs, &pi)?;
            let lambda = h.alpha / (f64::from(q.abs()?.mean_all()?.to_scalar::<f32>()?) + 1e-12);
            let actor_loss = ((q.mean_all()? * -lambda)? + mse(&pi, &t.act)?)?;
            // Only the actor's optimizer steps: the critics' gradients of this loss are dropped.
            let grads = actor_loss.backward()?;
            self.actor_opt.step(&grads)?;
            log.actor_loss = Some(actor_loss.to_scalar::<f32>()?);
            self.actor_target.net.soft_update(&self.actor.net, h.tau)?;
            self.q1_target.soft_update(&self.q1, h.tau)?;
            self.q2_target.soft_update(&self.q2, h.tau)?;
        }
        Ok(log)
    }

    /// Q₁ of state-action rows (for tests and curves).
    pub fn q1(&self, obs: &Tensor, act: &Tensor) -> Result<Tensor> {
        q_value(&self.q1, obs, act)
    }
}
