//! A policy run: the algorithm's gradient steps on minibatches of the transitions, with an
//! evaluation in the environment every `eval_every` steps, and the trained [`Policy`].

use std::ops::ControlFlow;
use std::time::Instant;

use candle_core::Device;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::artifact::{FORMAT, Policy, PolicyConfig, VERSION};
use super::bc::Bc;
use super::data::{Batch, ObsNorm, Transitions};
use super::env::{self, EvalReport};
use super::iql::Iql;
use super::nets::Mlp;
use super::td3bc::Td3Bc;
use super::{Algo, Hyper, Result, config_err};

/// What to train and how.
#[derive(Clone, Debug)]
pub struct RunSpec {
    pub algo: Algo,
    pub hyper: Hyper,
    pub steps: usize,
    pub seed: u64,
    /// Score in this environment every `eval_every` steps and at the end.
    pub eval: Option<EvalSpec>,
    /// `max_episode_steps` of reward scaling (default: the data's longest episode).
    pub max_episode_steps: Option<usize>,
    /// For the artifact: where the rewards and the data came from.
    pub reward: String,
    pub dataset: String,
}

#[derive(Clone, Debug)]
pub struct EvalSpec {
    pub env: String,
    pub every: usize,
    pub episodes: usize,
}

/// Losses at one step, for curves (absent where the algorithm has none).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct StepLosses {
    pub step: usize,
    pub actor_loss: Option<f32>,
    pub critic_loss: Option<f32>,
    pub value_loss: Option<f32>,
    pub q_mean: Option<f32>,
}

/// What a run reports as it goes.
pub enum Progress<'a> {
    Step(&'a StepLosses),
    Evaluated(usize, &'a EvalReport),
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunReport {
    pub algo: Algo,
    pub steps: usize,
    pub seconds: f64,
    pub steps_per_s: f64,
    /// Gradient steps only (evaluations left out).
    pub train_seconds: f64,
    pub evaluations: Vec<(usize, EvalReport)>,
    pub last: StepLosses,
    pub reward_scale: f32,
}

/// Whichever algorithm a run trains.
pub(crate) enum Learner {
    Td3Bc(Box<Td3Bc>),
    Iql(Box<Iql>),
    Bc(Box<Bc>),
}

impl Learner {
    /// `total_steps` sets IQL's actor schedule.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        algo: Algo,
        obs_dim: usize,
        act_dim: usize,
        max_action: f32,
        h: &Hyper,
        total_steps: usize,
        seed: u64,
        dev: &Device,
    ) -> Result<Self> {
        let (od, ad) = (obs_dim, act_dim);
        Ok(match algo {
            Algo::Td3Bc => Learner::Td3Bc(Box::new(Td3Bc::new(od, ad, max_action, h, seed, dev)?)),
            Algo::Iql => Learner::Iql(Box::new(Iql::new(
                od,
                ad,
                max_action,
                h,
                total_steps,
                seed,
                dev,
            )?)),
            Algo::Bc => Learner::Bc(Box::new(Bc::new(od, ad, max_action, h, seed, dev)?)),
        })
    }

    pub(crate) fn step(&mut self, b: &Batch, step: usize) -> Result<StepLosses> {
        Ok(match self {
            Learner::Td3Bc(l) => {
                let log = l.train_step(b)?;
                StepLosses {
                    step,
                    actor_loss: log.actor_loss,
                    critic_loss: Some(log.critic_loss),
                    value_loss: None,
                    q_mean: Some(log.q_mean),
                }
            }
            Learner::Iql(l) => {
                let log = l.train_step(b)?;
                StepLosses {
                    step,
                    actor_loss: Some(log.actor_loss),
                    critic_loss: Some(log.q_loss),
                    value_loss: Some(log.value_loss),
                    q_mean: Some(log.q_mean),
                }
            }
            Learner::Bc(l) => StepLosses {
                step,
                actor_loss: Some(l.train_step(b)?),
                ..Default::default()
            },
        })
    }

    fn actor(&self) -> &Mlp {
        match self {
            Learner::Td3Bc(l) => &l.actor.net,
            Learner::Iql(l) => &l.actor.net,
            Learner::Bc(l) => &l.actor.net,
        }
    }
}

/// Trains a policy on `t` (consumed: normalized in place). `progress` may stop the run early
/// by answering `Break`; the policy is then the one trained so far.
pub fn train(
    mut t: Transitions,
    spec: &RunSpec,
    dev: &Device,
    mut progress: impl FnMut(Progress) -> ControlFlow<()>,
) -> Result<(Policy, RunReport)> {
    spec.hyper.validate()?;
    if spec.steps == 0 {
        return Err(config_err("steps: at least 1"));
    }
    // Open the environment first: a missing simulator should fail before any training.
    let mut environment = match &spec.eval {
        Some(e) => Some(env::open(&e.env)?),
        None => None,
    };
    if let Some(e) = &environment
        && (e.spec().obs_dim != t.obs_dim || e.spec().act_dim != t.act_dim)
    {
        return Err(config_err(format!(
            "environment {} has observations of {} and actions of {}, the dataset {} and {}",
            e.spec().name,
            e.spec().obs_dim,
            e.spec().act_dim,
            t.obs_dim,
            t.act_dim
        )));
    }
    let h = &spec.hyper;
    let norm = if h.normalize_states {
        ObsNorm::of(&t.obs, t.obs_dim)
    } else {
        ObsNorm::identity(t.obs_dim)
    };
    t.normalize_states(&norm);
    let reward_scale = if h.scales_reward(spec.algo) {
        let horizon = spec
            .max_episode_steps
            .or_else(|| environment.as_ref().map(|e| e.spec().max_episode_steps))
            .unwrap_or(t.longest_episode)
            .max(1);
        t.scale_rewards(horizon)
    } else {
        1.0
    };
    let max_action = t.max_action();
    let (od, ad) = (t.obs_dim, t.act_dim);
    let mut learner = Learner::new(spec.algo, od, ad, max_action, h, spec.steps, spec.seed, dev)?;
    let config = |steps: usize| PolicyConfig {
        format: FORMAT.into(),
        version: VERSION,
        algo: spec.algo,
        obs_dim: od,
        act_dim: ad,
        hidden: h.hidden.clone(),
        max_action,
        obs_mean: norm.mean.clone(),
        obs_std: norm.std.clone(),
        steps,
        seed: spec.seed,
        reward: spec.reward.clone(),
        dataset: spec.dataset.clone(),
    };
    // Batches from their own stream, so the networks' draws do not change with batch size.
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed ^ 0x5eed_ba7c);
    let mut batch = Batch::default();
    let started = Instant::now();
    let mut eval_time = 0f64;
    let mut evaluations = Vec::new();
    let mut last = StepLosses::default();
    let mut done = 0;
    let mut evaluate = |learner: &Learner, step: usize| -> Result<Option<EvalReport>> {
        let (Some(e), Some(espec)) = (environment.as_mut(), spec.eval.as_ref()) else {
            return Ok(None);
        };
        let policy = Policy::new(config(step), learner.actor())?;
        // Evaluation seeds stay clear of training seeds' episodes and of each other's runs.
        let report = env::evaluate(e.as_mut(), espec.episodes, 10_000 + spec.seed * 1000, |o| {
            policy.act(o)
        })?;
        Ok(Some(report))
    };
    for step in 1..=spec.steps {
        t.sample_into(&mut rng, h.batch_size, &mut batch);
        last = learner.step(&batch, step)?;
        done = step;
        let mut stop = progress(Progress::Step(&last)).is_break();
        let due = spec
            .eval
            .as_ref()
            .is_some_and(|e| e.every > 0 && step % e.every == 0 && step < spec.steps);
        if due {
            let t0 = Instant::now();
            if let Some(r) = evaluate(&learner, step)? {
                stop |= progress(Progress::Evaluated(step, &r)).is_break();
                evaluations.push((step, r));
            }
            eval_time += t0.elapsed().as_secs_f64();
        }
        if stop {
            break;
        }
    }
    let train_seconds = started.elapsed().as_secs_f64() - eval_time;
    let t0 = Instant::now();
    if let Some(r) = evaluate(&learner, done)? {
        let _ = progress(Progress::Evaluated(done, &r));
        evaluations.push((done, r));
    }
    eval_time += t0.elapsed().as_secs_f64();
    let policy = Policy::new(config(done), learner.actor())?;
    let seconds = train_seconds + eval_time;
    Ok((
        policy,
        RunReport {
            algo: spec.algo,
            steps: done,
            seconds,
            steps_per_s: done as f64 / train_seconds.max(1e-9),
            train_seconds,
            evaluations,
            last,
            reward_scale,
        },
    ))
}
