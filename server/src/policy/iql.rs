//! Implicit Q-learning (Kostrikov, Nair & Levine, "Offline Reinforcement Learning with
//! Implicit Q-Learning", 2021), as CORL's `iql.py`: the value is the `expectile` of the target
//! critics' Q over the dataset's actions (asymmetric L2), the twin critics regress
//! `r + γ·(1 − done)·V(s')`, and the Gaussian actor maximizes the advantage-weighted
//! log-likelihood of the dataset's actions, weights `exp(β·A)` clipped at 100, its learning
//! rate on a cosine schedule over the run.

use candle_core::{DType, Device, Tensor, Var};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::adam::Adam;
use super::checkpoint::Counters;
use super::data::Batch;
use super::nets::{GaussianActor, Mlp, dims, q_value};
use super::td3bc::{Tensors, adam};
use super::{Hyper, Result, config_err};

/// CORL's `EXP_ADV_MAX`.
const EXP_ADV_MAX: f64 = 100.0;

pub struct Iql {
    pub actor: GaussianActor,
    q1: Mlp,
    q2: Mlp,
    q1_target: Mlp,
    q2_target: Mlp,
    v: Mlp,
    actor_opt: Adam,
    q_opt: Adam,
    v_opt: Adam,
    hyper: Hyper,
    total_steps: usize,
    steps: usize,
    dev: Device,
}

#[derive(Clone, Copy, Debug, Default)]
pub struct IqlLog {
    pub value_loss: f32,
    pub q_loss: f32,
    pub actor_loss: f32,
    pub q_mean: f32,
}

fn mse(a: &Tensor, b: &Tensor) -> Result<Tensor> {
    Ok((a - b)?.sqr()?.mean_all()?)
}

/// `mean(|τ − 1(u < 0)| · u²)`, CORL's `asymmetric_l2_loss`.
pub fn expectile_loss(u: &Tensor, tau: f64) -> Result<Tensor> {
    let neg = u.lt(0.0)?.to_dtype(DType::F32)?;
    let weight = ((neg * (1.0 - 2.0 * tau))? + tau)?;
    Ok((weight * u.sqr()?)?.mean_all()?)
}

impl Iql {
    /// `total_steps` sets the actor's cosine schedule (CORL: `max_timesteps`).
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        max_action: f32,
        hyper: &Hyper,
        total_steps: usize,
        seed: u64,
        dev: &Device,
    ) -> Result<Self> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let net = Mlp::new(&mut rng, &dims(obs_dim, &hyper.hidden, act_dim), dev)?;
        let log_std = Var::from_tensor(&Tensor::zeros(act_dim, DType::F32, dev)?)?;
        let actor = GaussianActor {
            net,
            log_std,
            max_action: f64::from(max_action),
        };
        let critic_dims = dims(obs_dim + act_dim, &hyper.hidden, 1);
        let q1 = Mlp::new(&mut rng, &critic_dims, dev)?;
        let q2 = Mlp::new(&mut rng, &critic_dims, dev)?;
        let v = Mlp::new(&mut rng, &dims(obs_dim, &hyper.hidden, 1), dev)?;
        Ok(Iql {
            actor_opt: adam(actor.vars(), hyper.actor_lr, hyper.fused_adam)?,
            q_opt: adam(
                [q1.vars(), q2.vars()].concat(),
                hyper.critic_lr,
                hyper.fused_adam,
            )?,
            v_opt: adam(v.vars(), hyper.critic_lr, hyper.fused_adam)?,
            q1_target: q1.duplicate()?,
            q2_target: q2.duplicate()?,
            actor,
            q1,
            q2,
            v,
            hyper: hyper.clone(),
            total_steps: total_steps.max(1),
            steps: 0,
            dev: dev.clone(),
        })
    }

    /// Every variable of the learner's state, by name (checkpoints).
    pub(crate) fn state_vars(&self) -> Vec<(String, &Var)> {
        let mut v = self.actor.net.state_vars("actor");
        v.push(("actor.log_std".into(), &self.actor.log_std));
        v.extend(self.q1.state_vars("q1"));
        v.extend(self.q2.state_vars("q2"));
        v.extend(self.q1_target.state_vars("q1_target"));
        v.extend(self.q2_target.state_vars("q2_target"));
        v.extend(self.v.state_vars("v"));
        v.extend(self.actor_opt.state_vars("actor_opt"));
        v.extend(self.q_opt.state_vars("q_opt"));
        v.extend(self.v_opt.state_vars("v_opt"));
        v
    }

    pub(crate) fn counters(&self) -> Counters {
        Counters {
            steps: self.steps,
            adam_steps: vec![self.actor_opt.t, self.q_opt.t, self.v_opt.t],
            rng_word_pos: None,
        }
    }

    pub(crate) fn set_counters(&mut self, c: &Counters) -> Result<()> {
        let [a, q, v] = c.adam_steps[..] else {
            return Err(config_err("checkpoint: IQL has three optimizers"));
        };
        (self.steps, self.actor_opt.t, self.q_opt.t, self.v_opt.t) = (c.steps, a, q, v);
        Ok(())
    }

    pub fn train_step(&mut self, b: &Batch) -> Result<IqlLog> {
        let h = &self.hyper;
        let act_dim = b.act.len() / b.size.max(1);
        let obs_dim = b.obs.len() / b.size.max(1);
        let t = Tensors::of(b, obs_dim, act_dim, &self.dev)?;
        // V(s') from the value net before this step's update, as CORL takes it.
        let next_v = self.v.forward(&t.next_obs)?.squeeze(1)?.detach();

        // Value: expectile of the target critics' Q at the dataset's actions.
        let target_q = q_value(&self.q1_target, &t.obs, &t.act)?
            .minimum(&q_value(&self.q2_target, &t.obs, &t.act)?)?
            .detach();
        let v = self.v.forward(&t.obs)?.squeeze(1)?;
        let adv = (&target_q - &v)?;
        let value_loss = expectile_loss(&adv, h.expectile)?;
        self.v_opt.backward_step(&value_loss)?;

        // Critics: one-step TD targets through V.
        let targets = (&t.rew + (t.not_done * h.discount)?.mul(&next_v)?)?.detach();
        let q1 = q_value(&self.q1, &t.obs, &t.act)?;
        let q2 = q_value(&self.q2, &t.obs, &t.act)?;
        let q_loss = ((mse(&q1, &targets)? + mse(&q2, &targets)?)? * 0.5)?;
        self.q_opt.backward_step(&q_loss)?;
        self.q1_target.soft_update(&self.q1, h.tau)?;
        self.q2_target.soft_update(&self.q2, h.tau)?;

        // Actor: advantage-weighted regression on the dataset's actions.
        let weights = (adv.detach() * h.beta)?.exp()?.clamp(0.0, EXP_ADV_MAX)?;
        let act = (&t.act / self.actor.max_action)?;
        let bc = self.actor.log_prob(&t.obs, &act)?.neg()?;
        let actor_loss = (weights * bc)?.mean_all()?;
        let progress = self.steps as f64 / self.total_steps as f64;
        let lr = h.actor_lr * 0.5 * (1.0 + (std::f64::consts::PI * progress.min(1.0)).cos());
        self.actor_opt.lr = lr;
        self.actor_opt.backward_step(&actor_loss)?;
        self.steps += 1;
        Ok(IqlLog {
            value_loss: value_loss.to_scalar::<f32>()?,
            q_loss: q_loss.to_scalar::<f32>()?,
            actor_loss: actor_loss.to_scalar::<f32>()?,
            q_mean: q1.mean_all()?.to_scalar::<f32>()?,
        })
    }

    pub fn value(&self, obs: &Tensor) -> Result<Tensor> {
        Ok(self.v.forward(obs)?.squeeze(1)?)
    }

    pub fn q1(&self, obs: &Tensor, act: &Tensor) -> Result<Tensor> {
        q_value(&self.q1, obs, act)
    }
}
