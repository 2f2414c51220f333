//! Behaviour cloning (CORL's `any_percent_bc.py` on the whole dataset): the deterministic actor
//! regresses the dataset's actions with MSE. The baseline the RL algorithms must beat on data
//! that mixes good and bad behaviour.

use candle_core::{Device, Tensor, Var};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::adam::Adam;
use super::checkpoint::Counters;
use super::data::Batch;
use super::nets::{Actor, Mlp, dims};
use super::td3bc::adam;
use super::{Hyper, Result, config_err};

pub struct Bc {
    pub actor: Actor,
    opt: Adam,
    dev: Device,
}

impl Bc {
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        max_action: f32,
        hyper: &Hyper,
        seed: u64,
        dev: &Device,
    ) -> Result<Self> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let net = Mlp::new(&mut rng, &dims(obs_dim, &hyper.hidden, act_dim), dev)?;
        Ok(Bc {
            opt: adam(net.vars(), hyper.actor_lr, hyper.fused_adam)?,
            actor: Actor {
                net,
                max_action: f64::from(max_action),
            },
            dev: dev.clone(),
        })
    }

    /// Every variable of the learner's state, by name (checkpoints).
    pub(crate) fn state_vars(&self) -> Vec<(String, &Var)> {
        let mut v = self.actor.net.state_vars("actor");
        v.extend(self.opt.state_vars("opt"));
        v
    }

    pub(crate) fn counters(&self) -> Counters {
        Counters {
            steps: 0,
            adam_steps: vec![self.opt.t],
            rng_word_pos: None,
        }
    }

    pub(crate) fn set_counters(&mut self, c: &Counters) -> Result<()> {
        let [t] = c.adam_steps[..] else {
            return Err(config_err("checkpoint: BC has one optimizer"));
        };
        self.opt.t = t;
        Ok(())
    }

    /// One step; returns the MSE.
    pub fn train_step(&mut self, b: &Batch) -> Result<f32> {
        let act_dim = b.act.len() / b.size.max(1);
        let obs_dim = b.obs.len() / b.size.max(1);
        let obs = Tensor::from_slice(&b.obs, (b.size, obs_dim), &self.dev)?;
        let act = Tensor::from_slice(&b.act, (b.size, act_dim), &self.dev)?;
        let loss = (self.actor.forward(&obs)? - act)?.sqr()?.mean_all()?;
        self.opt.backward_step(&loss)?;
        Ok(loss.to_scalar::<f32>()?)
    }
}
