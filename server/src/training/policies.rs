//! Policy runs on the training worker: the settings a run is queued with, the transitions it
//! trains on (a store dataset with its own rewards or a trained reward model's), and the run
//! itself on the blocking pool: curve points and checkpoints stream back to the store, a
//! cancel is honoured between steps, and a run taken up again after its server died starts
//! from its checkpoint ([`crate::policy::checkpoint`]).

use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use candle_core::Device;
use sea_orm::DatabaseConnection;
use serde::{Deserialize, Serialize};

use super::worker::write_artifact;
use super::{conditioned, sets};
use crate::policy::artifact::{Condition, SubgoalNet};
use crate::policy::checkpoint::Checkpoint;
use crate::policy::data::{Steps, Transitions};
use crate::policy::run::{EvalSpec, Progress, RunSpec, StepLosses, Trainer};
use crate::policy::{Algo, Hyper, PolicyError};
use crate::reward::artifact;
use crate::reward::model::Model;
use crate::store::entities::policy_run;
use crate::store::{datasets, policy_runs, reward_models};

/// A run's settings as stored (defaults filled in).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PolicySettings {
    pub steps: usize,
    pub seed: u64,
    pub env: Option<String>,
    pub eval_every: usize,
    pub eval_episodes: usize,
    pub checkpoint_every: usize,
    pub hyper: Hyper,
    /// An attribute-conditioned run's evaluation target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<Vec<f32>>,
    /// A keypoint-conditioned run's keypoint model (a reward-model run of a keypoint project).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keypoint_model_id: Option<i32>,
}

/// Most steps one run may ask for.
pub const MAX_STEPS: usize = 10_000_000;

impl PolicySettings {
    /// The settings of a request, checked; errors say which field is wrong.
    pub fn from_request(
        r: &app::wire::policy::CreatePolicyRun,
        algo: Algo,
    ) -> Result<Self, String> {
        let steps = r.steps.unwrap_or(100_000);
        if !(1..=MAX_STEPS).contains(&steps) {
            return Err(format!("steps: 1 to {MAX_STEPS}"));
        }
        let hyper =
            Hyper::from_settings(algo, &r.settings).map_err(|e| format!("settings: {e}"))?;
        if let Some(env) = &r.env {
            check_env(env)?;
        }
        let eval_episodes = r.eval_episodes.unwrap_or(10);
        if !(1..=1000).contains(&eval_episodes) {
            return Err("eval_episodes: 1 to 1000".into());
        }
        let checkpoint_every = r.checkpoint_every.unwrap_or(5000);
        if checkpoint_every == 0 {
            return Err("checkpoint_every: at least 1".into());
        }
        Ok(PolicySettings {
            steps,
            seed: r.seed.unwrap_or(0),
            env: r.env.clone(),
            eval_every: r.eval_every.unwrap_or((steps / 10).max(1)),
            eval_episodes,
            checkpoint_every,
            hyper,
            target: r.target.clone(),
            keypoint_model_id: r.keypoint_model_id,
        })
    }
}

/// Environments a server run may open: the built-in one and gymnasium ids. `exec:` adapters
/// run a command line, which only the CLI's user may choose.
fn check_env(env: &str) -> Result<(), String> {
    if env.starts_with("exec:") {
        return Err(
            "env: `exec:` adapters run a command; use them from the CLI \
                    (`unirlhf policy evaluate`)"
                .into(),
        );
    }
    let ok = !env.is_empty()
        && env.len() <= 100
        && env
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_/.:".contains(c));
    if !ok {
        return Err(format!("env: `{env}` is not `demo` or a gymnasium id"));
    }
    Ok(())
}

/// What a run trains on, loaded before the CPU work.
struct Prepared {
    transitions: Transitions,
    spec: RunSpec,
    settings: PolicySettings,
    checkpoint: Option<Checkpoint>,
}

async fn prepare(db: &DatabaseConnection, run: &policy_run::Model) -> Result<Prepared, String> {
    let settings: PolicySettings =
        serde_json::from_str(&run.settings).map_err(|e| format!("settings: {e}"))?;
    let algo: Algo = serde_json::from_value(serde_json::Value::String(run.algo.clone()))
        .map_err(|e| format!("algo: {e}"))?;
    let d = datasets::by_id(db, run.dataset_id)
        .await
        .map_err(|e| e.to_string())?;
    let layout = datasets::layout(&d);
    let image = datasets::image_shape(&d);
    if image.is_some() && (settings.target.is_some() || settings.keypoint_model_id.is_some()) {
        return Err(format!(
            "dataset `{}` has image observations: conditioned policies need vectors",
            d.name
        ));
    }
    if image.is_none() && layout.obs_dim == 0 {
        return Err(format!("dataset `{}` has no observations", d.name));
    }
    let stack = datasets::frame_stack(&d);
    let s = datasets::read_steps(db, &d, 0, d.num_steps)
        .await
        .map_err(|e| e.to_string())?;
    let model = match run.reward_model_id {
        Some(id) => Some(
            reward_models::artifact(db, id)
                .await
                .map_err(|e| e.to_string())?,
        ),
        None => None,
    };
    let reward = match run.reward_model_id {
        Some(id) => format!("reward-model:{id}"),
        None => "oracle".into(),
    };
    let checkpoint = match policy_runs::checkpoint(db, run.id)
        .await
        .map_err(|e| e.to_string())?
    {
        Some(c) => Some(Checkpoint::from_parts(&c.meta, c.tensors).map_err(|e| e.to_string())?),
        None => None,
    };
    let subgoal = match settings.keypoint_model_id {
        Some(id) => Some(
            reward_models::artifact(db, id)
                .await
                .map_err(|e| e.to_string())?,
        ),
        None => None,
    };
    let name = d.name.clone();
    let target = settings.target.clone();
    let (transitions, condition, subgoal) =
        tokio::task::spawn_blocking(move || -> Result<_, String> {
            let steps = Steps {
                obs: &s.observations,
                obs_dim: layout.obs_dim,
                actions: &s.actions,
                act_dim: layout.act_dim,
                terminals: &s.terminals,
                timeouts: &s.timeouts,
            };
            let data_err = |e: String| format!("dataset `{}`: {e}", d.name);
            let subgoal = match subgoal {
                Some(stored) => {
                    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
                    write_artifact(dir.path(), &stored.config, &stored.weights)
                        .map_err(|e| e.to_string())?;
                    match artifact::load(dir.path()).map_err(|e| e.to_string())?.model {
                        Model::Keypoint(k) => {
                            Some(conditioned::subgoal_of(&k).map_err(|e| e.to_string())?)
                        }
                        _ => return Err("the keypoint model is not a keypoint model".into()),
                    }
                }
                None => None,
            };
            let model = match model {
                Some(stored) => {
                    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
                    write_artifact(dir.path(), &stored.config, &stored.weights)
                        .map_err(|e| e.to_string())?;
                    Some(artifact::load(dir.path()).map_err(|e| e.to_string())?.model)
                }
                None => None,
            };
            if let Some(shape) = image {
                let rewards = match model {
                    Some(m) => {
                        let m = m
                            .as_reward()
                            .ok_or("the reward model does not predict rewards")?;
                        sets::predict_store(m, &d, &s).map_err(|e| e.to_string())?
                    }
                    None => s.rewards.clone(),
                };
                let t = Transitions::from_stored_images(
                    &s,
                    shape,
                    stack.as_ref(),
                    layout.act_dim,
                    &rewards,
                )
                .map_err(|e| data_err(e.to_string()))?;
                return Ok((t, None, None));
            }
            match (model, target) {
                (Some(Model::Attribute(m)), Some(target)) => {
                    let c = conditioned::attribute_conditioned(&m, steps, target)
                        .map_err(|e| data_err(e.to_string()))?;
                    let t = Transitions::from_parts(
                        Steps {
                            obs: &c.obs,
                            obs_dim: steps.obs_dim + c.condition.target.len(),
                            ..steps
                        },
                        &c.rewards,
                    )
                    .map_err(|e| data_err(e.to_string()))?;
                    Ok((t, Some(c.condition)))
                }
                (Some(Model::Attribute(_)), None) => {
                    Err("an attribute model needs a target to act for".into())
                }
                (Some(model), _) => {
                    let model = model
                        .as_reward()
                        .ok_or("the reward model does not predict rewards")?;
                    let rewards = sets::predict_store(model, &d, &s).map_err(|e| e.to_string())?;
                    plain(steps, &rewards, subgoal.as_ref()).map_err(data_err)
                }
                (None, _) => plain(steps, &s.rewards, subgoal.as_ref()).map_err(data_err),
            }
            .map(|(t, c)| (t, c, subgoal))
        })
        .await
        .map_err(|e| e.to_string())??;
    let spec = RunSpec {
        algo,
        hyper: settings.hyper.clone(),
        steps: settings.steps,
        seed: settings.seed,
        eval: settings.env.clone().map(|env| EvalSpec {
            env,
            every: settings.eval_every,
            episodes: settings.eval_episodes,
        }),
        max_episode_steps: None,
        reward,
        dataset: name,
        condition,
        subgoal,
    };
    Ok(Prepared {
        transitions,
        spec,
        settings,
        checkpoint,
    })
}

/// Transitions of `steps` with `rewards`, each observation with its subgoal appended when the
/// run is keypoint-conditioned.
fn plain(
    steps: Steps,
    rewards: &[f32],
    subgoal: Option<&SubgoalNet>,
) -> Result<(Transitions, Option<Condition>), String> {
    let t = match subgoal {
        Some(g) => {
            let obs = conditioned::with_subgoals(g, &steps).map_err(|e| e.to_string())?;
            let wide = Steps {
                obs: &obs,
                obs_dim: 2 * steps.obs_dim,
                ..steps
            };
            Transitions::from_parts(wide, rewards)
        }
        None => Transitions::from_parts(steps, rewards),
    };
    Ok((t.map_err(|e| e.to_string())?, None))
}

/// What the blocking side sends back while it trains.
enum Update {
    /// Curve points to store with the checkpoint taken at `step`.
    Checkpoint {
        step: usize,
        meta: String,
        tensors: Vec<u8>,
        points: Vec<(usize, &'static str, String)>,
    },
}

/// The trained policy's two files, the report and the points since the last checkpoint.
struct Outcome {
    step: usize,
    config: String,
    weights: Vec<u8>,
    report: String,
    points: Vec<(usize, &'static str, String)>,
}

/// Mean losses over the steps since the last point.
#[derive(Default)]
struct LossMeans {
    n: usize,
    sums: [f64; 4],
    seen: [bool; 4],
}

impl LossMeans {
    fn add(&mut self, l: &StepLosses) {
        self.n += 1;
        let vals = [l.actor_loss, l.critic_loss, l.value_loss, l.q_mean];
        for (i, v) in vals.iter().enumerate() {
            if let Some(v) = v {
                self.sums[i] += f64::from(*v);
                self.seen[i] = true;
            }
        }
    }

    fn take(&mut self, step: usize) -> Option<(usize, &'static str, String)> {
        if self.n == 0 {
            return None;
        }
        let mean = |i: usize| self.seen[i].then(|| self.sums[i] / self.n as f64);
        let p = app::wire::policy::PolicyPoint {
            step: i32::try_from(step).unwrap_or(i32::MAX),
            kind: "train".into(),
            actor_loss: mean(0),
            critic_loss: mean(1),
            value_loss: mean(2),
            q_mean: mean(3),
            return_mean: None,
            return_std: None,
            normalized: None,
        };
        *self = LossMeans::default();
        Some((step, "train", serde_json::to_string(&p).ok()?))
    }
}

fn eval_point(step: usize, r: &crate::policy::env::EvalReport) -> (usize, &'static str, String) {
    let p = app::wire::policy::PolicyPoint {
        step: i32::try_from(step).unwrap_or(i32::MAX),
        kind: "eval".into(),
        actor_loss: None,
        critic_loss: None,
        value_loss: None,
        q_mean: None,
        return_mean: Some(r.return_mean),
        return_std: Some(r.return_std),
        normalized: r.normalized,
    };
    (
        step,
        "eval",
        serde_json::to_string(&p).unwrap_or_else(|_| "{}".into()),
    )
}

/// Trains on a blocking thread; `step` tells the async side how far it got.
fn train_blocking(
    p: Prepared,
    device: &Device,
    cancel: &AtomicBool,
    step: &AtomicUsize,
    tx: tokio::sync::mpsc::UnboundedSender<Update>,
) -> Result<Outcome, PolicyError> {
    let Prepared {
        transitions,
        spec,
        settings,
        checkpoint,
    } = p;
    let mut run = match &checkpoint {
        Some(cp) => Trainer::resume(transitions, &spec, device, cp)?,
        None => Trainer::new(transitions, &spec, device)?,
    };
    step.store(run.step(), Ordering::Relaxed);
    // A loss point about every 1/200 of the run, aligned to steps so a resumed run draws the
    // same points.
    let every = (settings.steps / 200).max(1);
    let mut means = LossMeans::default();
    let mut points: Vec<(usize, &'static str, String)> = Vec::new();
    let mut cancelled = false;
    while run.step() < spec.steps {
        let next = (run.step() / settings.checkpoint_every + 1) * settings.checkpoint_every;
        let mut progress = |p: Progress| {
            match p {
                Progress::Step(l) => {
                    means.add(l);
                    step.store(l.step, Ordering::Relaxed);
                    if l.step.is_multiple_of(every) {
                        points.extend(means.take(l.step));
                    }
                }
                Progress::Evaluated(s, r) => points.push(eval_point(s, r)),
            }
            if cancel.load(Ordering::Relaxed) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        if run.run_to(next, &mut progress)? {
            cancelled = true;
            break;
        }
        if run.step() < spec.steps {
            let cp = run.checkpoint()?;
            let _ = tx.send(Update::Checkpoint {
                step: run.step(),
                meta: cp.meta_json()?,
                tensors: cp.tensors,
                points: std::mem::take(&mut points),
            });
        }
    }
    if cancelled {
        return Err(PolicyError::Config("cancelled".into()));
    }
    let mut progress = |p: Progress| {
        if let Progress::Evaluated(s, r) = p {
            points.push(eval_point(s, r));
        }
        ControlFlow::Continue(())
    };
    let done = run.step();
    let (policy, report) = run.finish(&mut progress)?;
    points.extend(means.take(done));
    let dir = tempfile::tempdir().map_err(|e| PolicyError::Io {
        path: std::env::temp_dir(),
        source: e,
    })?;
    policy.save(dir.path())?;
    let read = |name: &str| {
        let path = dir.path().join(name);
        std::fs::read(&path).map_err(|source| PolicyError::Io { path, source })
    };
    let config = String::from_utf8_lossy(&read(crate::policy::artifact::CONFIG)?).into_owned();
    let weights = read(crate::policy::artifact::WEIGHTS)?;
    Ok(Outcome {
        step: done,
        config,
        weights,
        report: serde_json::to_string(&report)?,
        points,
    })
}

const HEARTBEAT: Duration = Duration::from_secs(1);

/// Trains run `run` (claimed by this worker) to its end, resuming from its checkpoint if it
/// has one.
pub async fn execute(db: &DatabaseConnection, run: policy_run::Model, device: &Device) {
    let id = run.id;
    tracing::info!(run = id, algo = run.algo.as_str(), "policy run started");
    let prepared = match prepare(db, &run).await {
        Ok(p) => p,
        Err(e) => {
            let _ =
                policy_runs::finish_without_policy(db, id, reward_models::FAILED, Some(e)).await;
            return;
        }
    };
    if let Some(cp) = &prepared.checkpoint {
        tracing::info!(
            run = id,
            step = cp.meta.step,
            "policy run resumes from its checkpoint"
        );
        let _ = policy_runs::count_resume(db, id).await;
    }
    let cancel = Arc::new(AtomicBool::new(false));
    let step = Arc::new(AtomicUsize::new(0));
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
    let (flag, at, device) = (cancel.clone(), step.clone(), device.clone());
    let mut task =
        tokio::task::spawn_blocking(move || train_blocking(prepared, &device, &flag, &at, tx));
    let mut beat = tokio::time::interval(HEARTBEAT);
    let store_update = |u: Update| async move {
        let Update::Checkpoint {
            step,
            meta,
            tensors,
            points,
        } = u;
        if let Err(e) = policy_runs::save_checkpoint(db, id, step, &meta, tensors, &points).await {
            tracing::warn!(run = id, error = %e, "could not store a checkpoint");
        }
    };
    let result = loop {
        tokio::select! {
            res = &mut task => break res,
            Some(u) = rx.recv() => store_update(u).await,
            _ = beat.tick() => {
                let at = step.load(Ordering::Relaxed);
                if policy_runs::heartbeat(db, id, at).await.unwrap_or(false) {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
        }
    };
    while let Ok(u) = rx.try_recv() {
        store_update(u).await;
    }
    let end = match result {
        Ok(Ok(out)) => match policy_runs::add_points(db, id, &out.points).await {
            Ok(()) => {
                policy_runs::succeed(db, id, out.step, &out.config, out.weights, &out.report).await
            }
            Err(e) => Err(e),
        },
        Ok(Err(_)) if cancel.load(Ordering::Relaxed) => {
            policy_runs::finish_without_policy(db, id, reward_models::CANCELLED, None).await
        }
        Ok(Err(e)) => {
            policy_runs::finish_without_policy(db, id, reward_models::FAILED, Some(e.to_string()))
                .await
        }
        Err(e) => {
            tracing::error!(run = id, error = %e, "policy run panicked");
            policy_runs::finish_without_policy(
                db,
                id,
                reward_models::FAILED,
                Some("training crashed".into()),
            )
            .await
        }
    };
    if let Err(e) = end {
        tracing::error!(run = id, error = %e, "could not record the end of a policy run");
    }
    tracing::info!(run = id, "policy run ended");
}
