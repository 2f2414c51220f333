//! A policy run: the algorithm's gradient steps on minibatches of the transitions, with an
//! evaluation in the environment every `eval_every` steps, and the trained [`Policy`].

use std::ops::ControlFlow;
use std::time::Instant;

use candle_core::Device;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::artifact::{Condition, FORMAT, Policy, PolicyConfig, SubgoalNet, VERSION};
use super::bc::Bc;
use super::checkpoint::{self, Checkpoint, CheckpointMeta, Counters};
use super::conv::{ImageInput, Net};
use super::cql::Cql;
use super::data::{Batch, ObsNorm, Transitions};
use super::discrete_cql::{DiscreteCql, action_indices};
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
    /// A conditioned run: the transitions' observations end with the condition's values (its
    /// `target` is what evaluations act for).
    pub condition: Option<Condition>,
    /// A keypoint-conditioned run: the transitions' observations are `concat(obs, g(obs))`
    /// (before any condition) with this g.
    pub subgoal: Option<SubgoalNet>,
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
    Cql(Box<Cql>),
    Bc(Box<Bc>),
    DiscreteCql(Box<DiscreteCql>),
}

impl Learner {
    /// `total_steps` sets IQL's actor schedule; for discrete CQL `act_dim` is the number of
    /// actions, and `image` the observations' shape when they are images.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        algo: Algo,
        obs_dim: usize,
        image: Option<&ImageInput>,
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
            Algo::Cql => Learner::Cql(Box::new(Cql::new(od, ad, max_action, h, seed, dev)?)),
            Algo::Bc => Learner::Bc(Box::new(Bc::new(od, ad, max_action, h, seed, dev)?)),
            Algo::DiscreteCql => {
                Learner::DiscreteCql(Box::new(DiscreteCql::new(od, image, ad, h, seed, dev)?))
            }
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
            Learner::Cql(l) => {
                let log = l.train_step(b)?;
                StepLosses {
                    step,
                    actor_loss: Some(log.actor_loss),
                    critic_loss: Some(log.critic_loss),
                    value_loss: None,
                    q_mean: Some(log.q_mean),
                }
            }
            Learner::Bc(l) => StepLosses {
                step,
                actor_loss: Some(l.train_step(b)?),
                ..Default::default()
            },
            Learner::DiscreteCql(l) => {
                let log = l.train_step(b)?;
                StepLosses {
                    step,
                    actor_loss: None,
                    critic_loss: Some(log.loss),
                    value_loss: None,
                    q_mean: Some(log.q_mean),
                }
            }
        })
    }

    /// The net of the deterministic action `max_action · tanh(net(obs))` (discrete CQL: the
    /// Q-network, whose argmax is the action).
    fn actor(&self) -> Result<Net> {
        let shared = |m: &Mlp| Mlp {
            layers: m
                .layers
                .iter()
                .map(|l| super::nets::Dense {
                    w: l.w.clone(),
                    b: l.b.clone(),
                })
                .collect(),
        };
        Ok(match self {
            Learner::Td3Bc(l) => shared(&l.actor.net).into(),
            Learner::Iql(l) => shared(&l.actor.net).into(),
            Learner::Cql(l) => l.actor.mean_net()?.into(),
            Learner::Bc(l) => shared(&l.actor.net).into(),
            Learner::DiscreteCql(l) => l.q.to_device(&Device::Cpu)?,
        })
    }
}

impl Learner {
    fn state_vars(&self) -> Vec<(String, &candle_core::Var)> {
        match self {
            Learner::Td3Bc(l) => l.state_vars(),
            Learner::Iql(l) => l.state_vars(),
            Learner::Cql(l) => l.state_vars(),
            Learner::Bc(l) => l.state_vars(),
            Learner::DiscreteCql(l) => l.state_vars(),
        }
    }

    fn counters(&self) -> Counters {
        match self {
            Learner::Td3Bc(l) => l.counters(),
            Learner::Iql(l) => l.counters(),
            Learner::Cql(l) => l.counters(),
            Learner::Bc(l) => l.counters(),
            Learner::DiscreteCql(l) => l.counters(),
        }
    }

    fn set_counters(&mut self, c: &Counters) -> Result<()> {
        match self {
            Learner::Td3Bc(l) => l.set_counters(c),
            Learner::Iql(l) => l.set_counters(c),
            Learner::Cql(l) => l.set_counters(c),
            Learner::Bc(l) => l.set_counters(c),
            Learner::DiscreteCql(l) => l.set_counters(c),
        }
    }
}

/// Reports progress; `Break` stops the run (the policy is then the one trained so far).
pub type ProgressFn<'a> = dyn FnMut(Progress) -> ControlFlow<()> + 'a;

/// A run in progress: its data (normalized), learner, minibatch stream and evaluations. Runs
/// in pieces ([`Trainer::run_to`]) so a caller can take [`Trainer::checkpoint`]s between them.
pub struct Trainer<'s> {
    spec: &'s RunSpec,
    t: Transitions,
    norm: ObsNorm,
    reward_scale: f32,
    max_action: f32,
    /// Discrete CQL: the number of actions.
    n_actions: Option<usize>,
    /// Image observations: their shape and the convolutions that read them.
    image: Option<ImageInput>,
    learner: Learner,
    rng: ChaCha8Rng,
    batch: Batch,
    environment: Option<Box<dyn env::Env>>,
    done: usize,
    evaluations: Vec<(usize, EvalReport)>,
    last: StepLosses,
    train_seconds: f64,
    eval_seconds: f64,
}

impl<'s> Trainer<'s> {
    /// A fresh run on `t` (consumed: normalized in place).
    pub fn new(mut t: Transitions, spec: &'s RunSpec, dev: &Device) -> Result<Self> {
        spec.hyper.validate()?;
        if spec.steps == 0 {
            return Err(config_err("steps: at least 1"));
        }
        // Open the environment first: a missing simulator should fail before any training.
        let environment = match &spec.eval {
            Some(e) => Some(env::open(&e.env)?),
            None => None,
        };
        let image = image_input(spec, &t, environment.as_deref())?;
        let obs_dim = env_obs_dim(spec, t.obs_dim)?;
        if let Some(e) = &environment
            && (e.spec().obs_dim != obs_dim || e.spec().act_dim != t.act_dim)
        {
            return Err(config_err(format!(
                "environment {} has observations of {} and actions of {}, the dataset {} and {}",
                e.spec().name,
                e.spec().obs_dim,
                e.spec().act_dim,
                obs_dim,
                t.act_dim
            )));
        }
        let h = &spec.hyper;
        let norm = if image.is_some() {
            // Pixels are scaled inside the network, not standardized.
            ObsNorm {
                mean: Vec::new(),
                std: Vec::new(),
            }
        } else if h.normalize_states {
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
            let factor = t.scale_rewards(horizon);
            t.shift_rewards(h.reward_scale as f32, h.reward_bias as f32);
            factor * h.reward_scale as f32
        } else {
            1.0
        };
        let n_actions = discrete_actions(spec, &t, environment.as_deref())?;
        let max_action = if n_actions.is_some() {
            1.0
        } else {
            t.max_action()
        };
        let (od, ad) = (t.obs_dim, n_actions.unwrap_or(t.act_dim));
        let learner = Learner::new(
            spec.algo,
            od,
            image.as_ref(),
            ad,
            max_action,
            h,
            spec.steps,
            spec.seed,
            dev,
        )?;
        Ok(Trainer {
            spec,
            t,
            norm,
            reward_scale,
            max_action,
            n_actions,
            image,
            learner,
            // Batches from their own stream, so the networks' draws do not change with batch
            // size.
            rng: ChaCha8Rng::seed_from_u64(spec.seed ^ 0x5eed_ba7c),
            batch: Batch::default(),
            environment,
            done: 0,
            evaluations: Vec::new(),
            last: StepLosses::default(),
            train_seconds: 0.0,
            eval_seconds: 0.0,
        })
    }

    /// The run of `spec` on `t` as it was when `cp` was taken: the same data, spec and seed
    /// give the steps the uninterrupted run takes.
    pub fn resume(
        t: Transitions,
        spec: &'s RunSpec,
        dev: &Device,
        cp: &Checkpoint,
    ) -> Result<Self> {
        let m = &cp.meta;
        if m.algo != spec.algo || m.seed != spec.seed || m.total_steps != spec.steps {
            return Err(config_err(format!(
                "checkpoint of a {} run (seed {}, {} steps) cannot resume a {} run (seed {}, {} steps)",
                m.algo.name(),
                m.seed,
                m.total_steps,
                spec.algo.name(),
                spec.seed,
                spec.steps
            )));
        }
        if m.step > spec.steps {
            return Err(config_err("checkpoint: past the run's steps"));
        }
        let mut run = Trainer::new(t, spec, dev)?;
        checkpoint::restore(&run.learner.state_vars(), &cp.tensors)?;
        run.learner.set_counters(&m.learner)?;
        checkpoint::set_word_pos(&mut run.rng, &m.batch_rng_word_pos)?;
        run.done = m.step;
        run.evaluations = m.evaluations.clone();
        run.last = m.last.clone();
        run.train_seconds = m.train_seconds;
        run.eval_seconds = m.eval_seconds;
        Ok(run)
    }

    /// Steps done so far.
    pub fn step(&self) -> usize {
        self.done
    }

    pub fn checkpoint(&self) -> Result<Checkpoint> {
        Ok(Checkpoint {
            meta: CheckpointMeta {
                format: checkpoint::FORMAT.into(),
                version: checkpoint::VERSION,
                algo: self.spec.algo,
                seed: self.spec.seed,
                total_steps: self.spec.steps,
                step: self.done,
                batch_rng_word_pos: checkpoint::word_pos(&self.rng),
                learner: self.learner.counters(),
                evaluations: self.evaluations.clone(),
                last: self.last.clone(),
                train_seconds: self.train_seconds,
                eval_seconds: self.eval_seconds,
            },
            tensors: checkpoint::encode(&self.learner.state_vars())?,
        })
    }

    fn config(&self, steps: usize) -> PolicyConfig {
        let (spec, h) = (self.spec, &self.spec.hyper);
        let mut config = PolicyConfig {
            format: FORMAT.into(),
            version: VERSION,
            algo: spec.algo,
            obs_dim: env_obs_dim(spec, self.t.obs_dim).unwrap_or(self.t.obs_dim),
            act_dim: self.t.act_dim,
            hidden: if self.image.is_some() {
                h.image_hidden.clone()
            } else {
                h.hidden.clone()
            },
            max_action: self.max_action,
            obs_mean: self.norm.mean.clone(),
            obs_std: self.norm.std.clone(),
            steps,
            seed: spec.seed,
            reward: spec.reward.clone(),
            dataset: spec.dataset.clone(),
            condition: spec.condition.clone(),
            subgoal: spec.subgoal.as_ref().map(|g| g.spec.clone()),
            discrete: self.n_actions,
            image: self.image.clone(),
        };
        config.version = config.min_version();
        config
    }

    /// The policy as trained so far.
    fn policy(&self, steps: usize) -> Result<Policy> {
        let config = self.config(steps);
        let subgoal = match &self.spec.subgoal {
            Some(g) => Some(g.mlp(config.obs_dim)?),
            None => None,
        };
        Policy::new(config, &self.learner.actor()?, subgoal.as_ref())
    }

    fn evaluate(&mut self) -> Result<Option<EvalReport>> {
        let Some(espec) = self.spec.eval.as_ref() else {
            return Ok(None);
        };
        let policy = self.policy(self.done)?;
        let Some(e) = self.environment.as_mut() else {
            return Ok(None);
        };
        // Evaluation seeds stay clear of training seeds' episodes and of each other's runs.
        let t0 = Instant::now();
        let seed = 10_000 + self.spec.seed * 1000;
        let report = env::evaluate(e.as_mut(), espec.episodes, seed, |o| policy.act(o))?;
        self.eval_seconds += t0.elapsed().as_secs_f64();
        Ok(Some(report))
    }

    /// Trains until `until` steps are done (at most the run's), evaluating on the way.
    /// `Break` from `progress` stops early; returns whether it did.
    pub fn run_to(&mut self, until: usize, progress: &mut ProgressFn) -> Result<bool> {
        let (spec, h) = (self.spec, &self.spec.hyper);
        let until = until.min(spec.steps);
        let mut started = Instant::now();
        while self.done < until {
            let step = self.done + 1;
            self.t
                .sample_into(&mut self.rng, h.batch_size, &mut self.batch);
            self.last = self.learner.step(&self.batch, step)?;
            self.done = step;
            let mut stop = progress(Progress::Step(&self.last)).is_break();
            let due = spec
                .eval
                .as_ref()
                .is_some_and(|e| e.every > 0 && step.is_multiple_of(e.every) && step < spec.steps);
            if due {
                self.train_seconds += started.elapsed().as_secs_f64();
                if let Some(r) = self.evaluate()? {
                    stop |= progress(Progress::Evaluated(step, &r)).is_break();
                    self.evaluations.push((step, r));
                }
                started = Instant::now();
            }
            if stop {
                self.train_seconds += started.elapsed().as_secs_f64();
                return Ok(true);
            }
        }
        self.train_seconds += started.elapsed().as_secs_f64();
        Ok(false)
    }

    /// The final evaluation and the trained policy.
    pub fn finish(mut self, progress: &mut ProgressFn) -> Result<(Policy, RunReport)> {
        let done = self.done;
        if self.evaluations.last().map(|(s, _)| *s) != Some(done)
            && let Some(r) = self.evaluate()?
        {
            let _ = progress(Progress::Evaluated(done, &r));
            self.evaluations.push((done, r));
        }
        let policy = self.policy(done)?;
        let train_seconds = self.train_seconds;
        Ok((
            policy,
            RunReport {
                algo: self.spec.algo,
                steps: done,
                seconds: train_seconds + self.eval_seconds,
                steps_per_s: done as f64 / train_seconds.max(1e-9),
                train_seconds,
                evaluations: self.evaluations,
                last: self.last,
                reward_scale: self.reward_scale,
            },
        ))
    }
}

/// The number of actions of a discrete run (`None` for the continuous algorithms), checked
/// against the data and the environment: a discrete algorithm needs one whole action number
/// per step, and each kind of algorithm an environment whose actions are of its kind.
fn discrete_actions(
    spec: &RunSpec,
    t: &Transitions,
    environment: Option<&dyn env::Env>,
) -> Result<Option<usize>> {
    let env_n = environment.and_then(|e| e.spec().n_actions());
    if !spec.algo.is_discrete() {
        if let Some(e) = environment.filter(|e| e.spec().discrete) {
            return Err(config_err(format!(
                "environment {} has discrete actions: train for it with discrete_cql",
                e.spec().name
            )));
        }
        return Ok(None);
    }
    if let Some(e) = environment.filter(|e| !e.spec().discrete) {
        return Err(config_err(format!(
            "environment {} has continuous actions: discrete_cql needs discrete ones",
            e.spec().name
        )));
    }
    if t.act_dim != 1 {
        return Err(config_err(format!(
            "discrete_cql takes one action number per step; this dataset has {} per step",
            t.act_dim
        )));
    }
    let largest = t.act.iter().fold(0f32, |m, &a| m.max(a));
    let n = spec
        .hyper
        .n_actions
        .or(env_n)
        .unwrap_or(largest as usize + 1)
        .max(2);
    action_indices(&t.act, n).map_err(|e| match e {
        super::PolicyError::Data(m) => config_err(format!("the dataset's actions: {m}")),
        other => other,
    })?;
    Ok(Some(n))
}

/// The images' shape and convolutions for image transitions (`None` for vectors), checked:
/// only discrete CQL reads images, with neither a condition nor a subgoal, and an environment
/// must give images of the same shape.
fn image_input(
    spec: &RunSpec,
    t: &Transitions,
    environment: Option<&dyn env::Env>,
) -> Result<Option<ImageInput>> {
    let env_image = environment.and_then(|e| e.spec().image);
    let Some(img) = &t.images else {
        if let (Some(e), Some([c, h, w])) = (environment, env_image) {
            return Err(config_err(format!(
                "environment {} gives {c}x{h}x{w} images; the dataset's observations are vectors",
                e.spec().name
            )));
        }
        return Ok(None);
    };
    let shape = [img.channels, img.height, img.width];
    if !spec.algo.is_discrete() {
        return Err(config_err(format!(
            "{} reads vector observations; this dataset's are {}x{}x{} images: train on it \
             with discrete_cql",
            spec.algo.name(),
            shape[0],
            shape[1],
            shape[2]
        )));
    }
    if spec.condition.is_some() || spec.subgoal.is_some() {
        return Err(config_err(
            "conditioned policies read vector observations; this dataset's are images",
        ));
    }
    if let Some(e) = environment
        && env_image != Some(shape)
    {
        let gives = env_image.map_or_else(
            || "vector observations".to_owned(),
            |[c, h, w]| format!("{c}x{h}x{w} images"),
        );
        return Err(config_err(format!(
            "environment {} gives {gives}; the dataset's observations are {}x{}x{} images",
            e.spec().name,
            shape[0],
            shape[1],
            shape[2]
        )));
    }
    let input = ImageInput {
        channels: img.channels,
        height: img.height,
        width: img.width,
        convs: spec.hyper.convs.clone(),
    };
    input.flat()?;
    Ok(Some(input))
}

/// The environment's observation width for transitions of `width` numbers per observation:
/// less the condition's target, halved when a subgoal doubles it.
fn env_obs_dim(spec: &RunSpec, width: usize) -> Result<usize> {
    let k = spec.condition.as_ref().map_or(0, |c| c.target.len());
    let rest = width.saturating_sub(k);
    let obs = if spec.subgoal.is_some() {
        rest / 2
    } else {
        rest
    };
    if obs == 0 || (spec.subgoal.is_some() && !rest.is_multiple_of(2)) {
        return Err(config_err(
            "the transitions' observations do not hold the observation, subgoal and condition",
        ));
    }
    Ok(obs)
}

/// Trains a policy on `t` (consumed: normalized in place). `progress` may stop the run early
/// by answering `Break`; the policy is then the one trained so far.
pub fn train(
    t: Transitions,
    spec: &RunSpec,
    dev: &Device,
    mut progress: impl FnMut(Progress) -> ControlFlow<()>,
) -> Result<(Policy, RunReport)> {
    let mut run = Trainer::new(t, spec, dev)?;
    run.run_to(spec.steps, &mut progress)?;
    run.finish(&mut progress)
}
