//! Conservative Q-learning (Kumar, Zhou, Tucker & Levine, "Conservative Q-Learning for Offline
//! Reinforcement Learning", 2020) for continuous actions, as CORL's `cql.py` (after
//! young-geng/CQL): soft actor-critic with a tanh-Gaussian actor and automatic entropy
//! tuning, whose twin critics add the conservative term
//! `α_cql · (τ·logsumexp(Q(s, a')/τ) − Q(s, a_data))` over `n` uniform actions and `n` actions of
//! the current policy at `s` and at `s'`, each importance-weighted by its density.
//!
//! As in CORL, every loss of a step is computed with the step's starting parameters, and then
//! the temperature, the actor and the critics take their Adam steps; the targets follow by
//! `tau` every step. The entropy temperature is not backed up into the TD target
//! (`backup_entropy = False`), no Lagrange multiplier is tuned (`cql_lagrange = False`), and the
//! behaviour-cloning warm-up is off (`bc_steps = 0`), CORL's D4RL locomotion settings.

use candle_core::{D, DType, Device, Tensor, Var};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::adam::Adam;
use super::checkpoint::{self, Counters};
use super::data::Batch;
use super::nets::{Dense, LOG_STD_MAX, LOG_STD_MIN, Mlp, dims, q_value};
use super::td3bc::{Tensors, adam};
use super::{Hyper, Result, config_err};

/// CORL's `TanhGaussianPolicy`: one MLP gives the mean and the raw log-std of each action
/// dimension; `log_std = multiplier · raw + offset` (both trained, from 1 and −1), clamped to
/// [−20, 2]; actions are `max_action · tanh(u)` with `u ~ N(mean, std)`.
pub struct TanhGaussianActor {
    pub net: Mlp,
    pub log_std_multiplier: Var,
    pub log_std_offset: Var,
    pub max_action: f64,
    pub act_dim: usize,
}

/// `log(1 + exp(x))`, stable for large |x|.
fn softplus(x: &Tensor) -> Result<Tensor> {
    Ok((x.relu()? + (x.abs()?.neg()?.exp()? + 1.0)?.log()?)?)
}

impl TanhGaussianActor {
    fn heads(&self, obs: &Tensor) -> Result<(Tensor, Tensor)> {
        let out = self.net.forward(obs)?;
        let mean = out.narrow(1, 0, self.act_dim)?;
        let raw = out.narrow(1, self.act_dim, self.act_dim)?;
        let log_std = raw
            .broadcast_mul(self.log_std_multiplier.as_tensor())?
            .broadcast_add(self.log_std_offset.as_tensor())?
            .clamp(LOG_STD_MIN, LOG_STD_MAX)?;
        Ok((mean, log_std))
    }

    /// A reparameterized sample for standard-normal noise `eps` (`[N, act_dim]`): the action
    /// (times `max_action`) and the sum over dimensions of its log density before that scaling
    /// (the tanh-transformed normal, as PyTorch's `TanhTransform`).
    pub fn sample(&self, obs: &Tensor, eps: &Tensor) -> Result<(Tensor, Tensor)> {
        let (mean, log_std) = self.heads(obs)?;
        let u = (mean + (log_std.exp()? * eps)?)?;
        let half_log_2pi = 0.5 * (2.0 * std::f64::consts::PI).ln();
        let normal = ((eps.sqr()? * -0.5)? - (log_std + half_log_2pi)?)?;
        // log(1 − tanh(u)²) = 2·(log 2 − u − softplus(−2u)), without the cancellation.
        let log_det = (((softplus(&(&u * -2.0)?)? + &u)? * -2.0)? + 2.0 * std::f64::consts::LN_2)?;
        let log_prob = (normal - log_det)?.sum(D::Minus1)?;
        Ok(((u.tanh()? * self.max_action)?, log_prob))
    }

    /// The deterministic action `max_action · tanh(mean)`.
    pub fn act(&self, obs: &Tensor) -> Result<Tensor> {
        Ok((self.heads(obs)?.0.tanh()? * self.max_action)?)
    }

    /// The MLP that gives the mean alone (the artifact's actor): the last layer's first
    /// `act_dim` rows, sharing nothing with the trained net.
    pub fn mean_net(&self) -> Result<Mlp> {
        let mut net = self.net.duplicate()?;
        if let Some(last) = net.layers.last_mut() {
            *last = Dense {
                w: Var::from_tensor(&last.w.as_tensor().narrow(0, 0, self.act_dim)?.copy()?)?,
                b: Var::from_tensor(&last.b.as_tensor().narrow(0, 0, self.act_dim)?.copy()?)?,
            };
        }
        Ok(net)
    }

    pub fn vars(&self) -> Vec<Var> {
        let mut v = self.net.vars();
        v.push(self.log_std_multiplier.clone());
        v.push(self.log_std_offset.clone());
        v
    }
}

pub struct Cql {
    pub actor: TanhGaussianActor,
    q1: Mlp,
    q2: Mlp,
    q1_target: Mlp,
    q2_target: Mlp,
    log_alpha: Var,
    actor_opt: Adam,
    critic_opt: Adam,
    alpha_opt: Adam,
    hyper: Hyper,
    target_entropy: f64,
    steps: usize,
    rng: ChaCha8Rng,
    dev: Device,
}

/// Losses of one step.
#[derive(Clone, Copy, Debug, Default)]
pub struct CqlLog {
    /// Both critics' TD errors plus their conservative terms.
    pub critic_loss: f32,
    /// The conservative gap `logsumexp Q(s, ·) − Q(s, a)` of the first critic (before `α_cql`).
    pub cql_gap: f32,
    pub actor_loss: f32,
    pub alpha: f32,
    pub q_mean: f32,
}

fn mse(a: &Tensor, b: &Tensor) -> Result<Tensor> {
    Ok((a - b)?.sqr()?.mean_all()?)
}

/// `τ · logsumexp(x / τ)` over dimension 1. The row maximum is taken as a constant: the value
/// and its gradient are the same for any shift.
pub fn soft_max(x: &Tensor, temp: f64) -> Result<Tensor> {
    let x = (x / temp)?;
    let m = x.max_keepdim(1)?.detach();
    let lse = (x.broadcast_sub(&m)?.exp()?.sum_keepdim(1)?.log()? + m)?;
    Ok((lse.squeeze(1)? * temp)?)
}

/// CORL's critic initialization: orthogonal weights (gain √2, the last layer 1e-2), zero biases.
fn orthogonal_mlp(rng: &mut impl Rng, widths: &[usize], dev: &Device) -> Result<Mlp> {
    let n = widths.len() - 1;
    let layers = widths
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let gain = if i + 1 == n { 1e-2 } else { 2f64.sqrt() };
            Dense::orthogonal(rng, w[0], w[1], gain, dev)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Mlp { layers })
}

impl Cql {
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        max_action: f32,
        hyper: &Hyper,
        seed: u64,
        dev: &Device,
    ) -> Result<Self> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // The actor keeps PyTorch's default init but for its last layer (CORL
        // `init_module_weights` without orthogonal init: xavier-uniform with gain 1e-2, zero
        // bias), so its first actions are near tanh(0) with std e^−1.
        let mut net = Mlp::new(&mut rng, &dims(obs_dim, &hyper.hidden, 2 * act_dim), dev)?;
        if let Some(last) = net.layers.last_mut() {
            let fan_in = last.w.dims()[1];
            *last = Dense::xavier_uniform(&mut rng, fan_in, 2 * act_dim, 1e-2, dev)?;
        }
        let scalar = |v: f32| -> Result<Var> { Ok(Var::from_tensor(&Tensor::new(&[v], dev)?)?) };
        let actor = TanhGaussianActor {
            net,
            log_std_multiplier: scalar(1.0)?,
            log_std_offset: scalar(-1.0)?,
            max_action: f64::from(max_action),
            act_dim,
        };
        let critic_dims = dims(obs_dim + act_dim, &hyper.hidden, 1);
        let q1 = orthogonal_mlp(&mut rng, &critic_dims, dev)?;
        let q2 = orthogonal_mlp(&mut rng, &critic_dims, dev)?;
        let log_alpha = scalar(0.0)?;
        Ok(Cql {
            actor_opt: adam(actor.vars(), hyper.actor_lr, hyper.fused_adam)?,
            critic_opt: adam(
                [q1.vars(), q2.vars()].concat(),
                hyper.critic_lr,
                hyper.fused_adam,
            )?,
            // CORL tunes the temperature at the policy's learning rate.
            alpha_opt: adam(vec![log_alpha.clone()], hyper.actor_lr, hyper.fused_adam)?,
            q1_target: q1.duplicate()?,
            q2_target: q2.duplicate()?,
            actor,
            q1,
            q2,
            log_alpha,
            target_entropy: hyper.target_entropy.unwrap_or(-(act_dim as f64)),
            hyper: hyper.clone(),
            steps: 0,
            rng,
            dev: dev.clone(),
        })
    }

    /// Every variable of the learner's state, by name (checkpoints).
    pub(crate) fn state_vars(&self) -> Vec<(String, &Var)> {
        let mut v = self.actor.net.state_vars("actor");
        v.push((
            "actor.log_std_multiplier".into(),
            &self.actor.log_std_multiplier,
        ));
        v.push(("actor.log_std_offset".into(), &self.actor.log_std_offset));
        v.push(("log_alpha".into(), &self.log_alpha));
        v.extend(self.q1.state_vars("q1"));
        v.extend(self.q2.state_vars("q2"));
        v.extend(self.q1_target.state_vars("q1_target"));
        v.extend(self.q2_target.state_vars("q2_target"));
        v.extend(self.actor_opt.state_vars("actor_opt"));
        v.extend(self.critic_opt.state_vars("critic_opt"));
        v.extend(self.alpha_opt.state_vars("alpha_opt"));
        v
    }

    pub(crate) fn counters(&self) -> Counters {
        Counters {
            steps: self.steps,
            adam_steps: vec![self.actor_opt.t, self.critic_opt.t, self.alpha_opt.t],
            rng_word_pos: Some(checkpoint::word_pos(&self.rng)),
        }
    }

    pub(crate) fn set_counters(&mut self, c: &Counters) -> Result<()> {
        let [a, q, t] = c.adam_steps[..] else {
            return Err(config_err("checkpoint: CQL has three optimizers"));
        };
        (
            self.steps,
            self.actor_opt.t,
            self.critic_opt.t,
            self.alpha_opt.t,
        ) = (c.steps, a, q, t);
        let pos = c.rng_word_pos.as_deref().unwrap_or("0");
        checkpoint::set_word_pos(&mut self.rng, pos)
    }

    fn normal(&mut self, shape: (usize, usize)) -> Result<Tensor> {
        let v: Vec<f32> = (0..shape.0 * shape.1)
            .map(|_| {
                let z: f64 = StandardNormal.sample(&mut self.rng);
                z as f32
            })
            .collect();
        Ok(Tensor::from_vec(v, shape, &self.dev)?)
    }

    /// Each row of `x` (`[B, d]`) `n` times in a row: `[B·n, d]`.
    fn repeat_rows(x: &Tensor, n: usize) -> Result<Tensor> {
        let (b, d) = x.dims2()?;
        Ok(x.unsqueeze(1)?
            .broadcast_as((b, n, d))?
            .reshape((b * n, d))?)
    }

    pub fn train_step(&mut self, b: &Batch) -> Result<CqlLog> {
        let act_dim = self.actor.act_dim;
        let obs_dim = b.obs.len() / b.size.max(1);
        let t = Tensors::of(b, obs_dim, act_dim, &self.dev)?;
        let (bs, n) = (b.size, self.hyper.cql_n_actions);
        let (discount, cql_alpha, temp) = (
            self.hyper.discount,
            self.hyper.cql_alpha,
            self.hyper.cql_temp,
        );
        self.steps += 1;

        // Draws, in a fixed order so that a seed decides the run.
        let eps_pi = self.normal((bs, act_dim))?;
        let eps_next = self.normal((bs, act_dim))?;
        let uniform: Vec<f32> = (0..bs * n * act_dim)
            .map(|_| self.rng.gen_range(-1.0f32..1.0))
            .collect();
        let random_actions = Tensor::from_vec(uniform, (bs * n, act_dim), &self.dev)?;
        let eps_cql = self.normal((2 * bs * n, act_dim))?;

        // Temperature: pulls the policy's entropy towards the target.
        let (new_actions, log_pi) = self.actor.sample(&t.obs, &eps_pi)?;
        let entropy_gap = f64::from(
            (log_pi.detach() + self.target_entropy)?
                .mean_all()?
                .to_scalar::<f32>()?,
        );
        let alpha = f64::from(self.log_alpha.as_tensor().exp()?.to_vec1::<f32>()?[0]);
        let alpha_loss = (self.log_alpha.as_tensor().sum_all()? * -entropy_gap)?;

        // Actor: soft policy improvement against the smaller critic.
        let q_new = q_value(&self.q1, &t.obs, &new_actions)?.minimum(&q_value(
            &self.q2,
            &t.obs,
            &new_actions,
        )?)?;
        let actor_loss = ((log_pi * alpha)? - q_new)?.mean_all()?;

        // Critics: TD to the targets' smaller Q at one policy action of s'.
        let (next_actions, _) = self.actor.sample(&t.next_obs, &eps_next)?;
        let next_actions = next_actions.detach();
        let target_q = q_value(&self.q1_target, &t.next_obs, &next_actions)?.minimum(&q_value(
            &self.q2_target,
            &t.next_obs,
            &next_actions,
        )?)?;
        let td_target = (&t.rew + (&t.not_done * discount)?.mul(&target_q)?)?.detach();
        let q1_data = q_value(&self.q1, &t.obs, &t.act)?;
        let q2_data = q_value(&self.q2, &t.obs, &t.act)?;

        // The conservative term: every sampled action is scored at s, each row of a state's 3n
        // actions corrected by its log density (uniform on [−1, 1]^d: d·log ½).
        let obs_n = Self::repeat_rows(&t.obs, n)?;
        let next_obs_n = Self::repeat_rows(&t.next_obs, n)?;
        let (policy_actions, policy_log_p) = self
            .actor
            .sample(&Tensor::cat(&[&obs_n, &next_obs_n], 0)?, &eps_cql)?;
        let (policy_actions, policy_log_p) = (policy_actions.detach(), policy_log_p.detach());
        let current = policy_actions.narrow(0, 0, bs * n)?;
        let next = policy_actions.narrow(0, bs * n, bs * n)?;
        let per_state = |x: &Tensor, d: usize| -> Result<Tensor> { Ok(x.reshape((bs, n, d))?) };
        let actions = Tensor::cat(
            &[
                per_state(&random_actions, act_dim)?,
                per_state(&next, act_dim)?,
                per_state(&current, act_dim)?,
            ],
            1,
        )?
        .reshape((bs * 3 * n, act_dim))?;
        let obs_3n = Self::repeat_rows(&t.obs, 3 * n)?;
        let random_density = act_dim as f64 * 0.5f64.ln();
        let density = Tensor::cat(
            &[
                Tensor::full(random_density as f32, (bs, n), &self.dev)?,
                per_state(&policy_log_p.narrow(0, bs * n, bs * n)?, 1)?.squeeze(2)?,
                per_state(&policy_log_p.narrow(0, 0, bs * n)?, 1)?.squeeze(2)?,
            ],
            1,
        )?;
        let gap = |q: &Mlp, q_data: &Tensor| -> Result<Tensor> {
            let scored = q_value(q, &obs_3n, &actions)?.reshape((bs, 3 * n))?;
            let ood = soft_max(&(scored - &density)?, temp)?;
            Ok((ood - q_data)?.mean_all()?)
        };
        let gap1 = gap(&self.q1, &q1_data)?;
        let gap2 = gap(&self.q2, &q2_data)?;
        let critic_loss = ((mse(&q1_data, &td_target)? + mse(&q2_data, &td_target)?)?
            + ((&gap1 + &gap2)? * cql_alpha)?)?;

        self.alpha_opt.backward_step(&alpha_loss)?;
        // The actor's loss also reaches the critics; only its own optimizer steps.
        let grads = actor_loss.backward()?;
        self.actor_opt.step(&grads)?;
        self.critic_opt.backward_step(&critic_loss)?;
        self.q1_target.soft_update(&self.q1, self.hyper.tau)?;
        self.q2_target.soft_update(&self.q2, self.hyper.tau)?;

        Ok(CqlLog {
            critic_loss: critic_loss.to_scalar::<f32>()?,
            cql_gap: gap1.to_scalar::<f32>()?,
            actor_loss: actor_loss.to_scalar::<f32>()?,
            alpha: alpha as f32,
            q_mean: q1_data.mean_all()?.to_scalar::<f32>()?,
        })
    }

    /// Q₁ of state-action rows (for tests and curves).
    pub fn q1(&self, obs: &Tensor, act: &Tensor) -> Result<Tensor> {
        q_value(&self.q1, obs, act)
    }

    /// The entropy temperature.
    pub fn alpha(&self) -> Result<f32> {
        Ok(self
            .log_alpha
            .as_tensor()
            .exp()?
            .to_dtype(DType::F32)?
            .to_vec1::<f32>()?[0])
    }
}

#[cfg(test)]
mod tests;
