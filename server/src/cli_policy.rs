//! The offline RL commands of the CLI: `policy train` (a policy from a dataset, with the
//! file's rewards, a relabeled file's or a reward model's) and `policy evaluate` (a trained
//! policy in an environment). Each prints one JSON object as its last line.

use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow, bail};
use clap::{Args, Subcommand};

use crate::dataset::demo;
use crate::dataset::source::{Observations, read_dataset};
use crate::policy::artifact::{Condition, Policy, SubgoalNet};
use crate::policy::data::{Steps, Transitions};
use crate::policy::env;
use crate::policy::run::{self, EvalSpec, Progress, RunSpec};
use crate::policy::{Algo, Hyper};
use crate::reward::artifact;
use crate::reward::device::TrainingDevice;
use crate::reward::model::{AttributeModel, Model};
use crate::store::datasets;
use crate::training::{conditioned, sets};

#[derive(Subcommand)]
pub enum PolicyCmd {
    /// Train a policy with offline RL (IQL, TD3+BC) or behaviour cloning.
    Train(TrainArgs),
    /// Score a trained policy in an environment over seeded episodes.
    Evaluate(EvaluateArgs),
    /// Gradient steps per second of each algorithm on synthetic transitions (the workload of
    /// `scripts/bench_policy_pytorch.py`: batch 256, 2x256 MLPs, obs 17 / act 6).
    Bench(BenchArgs),
}

#[derive(Args)]
pub struct BenchArgs {
    #[arg(long, default_value_t = 17)]
    obs_dim: usize,
    #[arg(long, default_value_t = 6)]
    act_dim: usize,
    #[arg(long, default_value_t = 256)]
    batch: usize,
    #[arg(long, default_value_t = 256)]
    hidden: usize,
    /// Timed steps per algorithm (after `--warmup` untimed ones).
    #[arg(long, default_value_t = 1000)]
    steps: usize,
    #[arg(long, default_value_t = 50)]
    warmup: usize,
    /// Comma-separated: td3bc, iql, cql, bc, discrete_cql (default td3bc,iql,bc; with
    /// `--image`, discrete_cql, the one algorithm that reads images).
    #[arg(long)]
    algos: Option<String>,
    #[arg(long, default_value = "cpu")]
    device: TrainingDevice,
    /// Image observations `C,H,W` (e.g. `4,84,84`, Atari's stacked frames) for discrete CQL
    /// with its Nature-DQN trunk and d3rlpy's defaults (batch 32 unless `--batch` says),
    /// `--act-dim` actions.
    #[arg(long, value_delimiter = ',')]
    image: Option<Vec<usize>>,
    /// Adam as composed tensor ops (the baseline of the in-place update).
    #[arg(long)]
    candle_baseline: bool,
}

#[derive(Args)]
pub struct TrainArgs {
    #[arg(long, value_enum)]
    algo: Algo,
    /// An HDF5/NPZ file, `demo` (the built-in demo data), or the name of a dataset in the
    /// store. Vector observations, or images for discrete_cql.
    #[arg(long)]
    dataset: String,
    /// Rewards from a relabeled file of the same dataset (`unirlhf relabel --out`), instead
    /// of the dataset's own.
    #[arg(long, conflicts_with = "reward_model")]
    rewards: Option<PathBuf>,
    /// Rewards from a trained reward model (a `train` output folder), predicted here.
    #[arg(long)]
    reward_model: Option<PathBuf>,
    /// An attribute model (a `train` output folder of attribute labels): trains the paper's
    /// attribute-conditioned policy. Every step is conditioned on its episode's attribute
    /// strengths and rewarded by the model for them; the policy then acts for `--target`.
    #[arg(long, conflicts_with_all = ["rewards", "reward_model"], requires = "target")]
    attribute_model: Option<PathBuf>,
    /// A keypoint model (a `train` output folder of keypoint labels): the paper's
    /// keypoint-conditioned policy, whose inputs are the observation and the model's predicted
    /// key state as a subgoal (with any reward source). The policy carries the predictor.
    #[arg(long, conflicts_with = "attribute_model")]
    keypoint_model: Option<PathBuf>,
    /// With `--attribute-model`: the strengths in [0, 1] the policy acts for in evaluations,
    /// one per attribute, comma-separated (e.g. `1,0.5`); `policy evaluate --target` changes it.
    #[arg(long, value_delimiter = ',', requires = "attribute_model")]
    target: Option<Vec<f32>>,
    /// Gradient steps.
    #[arg(long, default_value_t = 1_000_000)]
    steps: usize,
    /// Folder to write `policy.safetensors` and `policy.json` into.
    #[arg(long)]
    out: PathBuf,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Score in this environment (`demo`, a gymnasium id such as `Hopper-v5`, or
    /// `exec:COMMAND`) every `--eval-every` steps and at the end.
    #[arg(long)]
    env: Option<String>,
    #[arg(long, default_value_t = 5000)]
    eval_every: usize,
    #[arg(long, default_value_t = 10)]
    eval_episodes: usize,
    /// Hyperparameters as a JSON object over CORL's defaults for the algorithm, e.g.
    /// '{"batch_size": 256, "hidden": [256, 256], "alpha": 2.5, "beta": 3.0, "expectile": 0.7}'
    /// (CQL: `cql_alpha` 10, `cql_n_actions` 10, `cql_temp` 1, `target_entropy`, three hidden
    /// layers and an actor learning rate of 3e-5 by default).
    #[arg(long)]
    settings: Option<String>,
    /// Train on `cpu`, `cuda` (= `cuda:0`) or `cuda:N` (needs a build with `--features cuda`).
    #[arg(long, default_value = "cpu")]
    device: TrainingDevice,
}

#[derive(Args)]
pub struct EvaluateArgs {
    /// A folder written by `policy train`.
    #[arg(long)]
    policy: PathBuf,
    /// `demo`, a gymnasium id such as `Hopper-v5` (scored with its family's D4RL
    /// references), or `exec:COMMAND` for any program that speaks the adapter protocol.
    #[arg(long)]
    env: String,
    #[arg(long, default_value_t = 10)]
    episodes: usize,
    /// Episode `i` is reset with seed `seed + i`.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// An attribute-conditioned policy: act for these strengths (comma-separated, one per
    /// attribute, in [0, 1]) instead of the target it was trained with.
    #[arg(long, value_delimiter = ',')]
    target: Option<Vec<f32>>,
}

pub async fn run(database_url: &str, cmd: PolicyCmd) -> anyhow::Result<()> {
    match cmd {
        PolicyCmd::Train(args) => train(database_url, args).await,
        PolicyCmd::Evaluate(args) => evaluate(args).await,
        PolicyCmd::Bench(args) => bench(args).await,
    }
}

async fn bench(args: BenchArgs) -> anyhow::Result<()> {
    let algos = args
        .algos
        .as_deref()
        .unwrap_or("td3bc,iql,bc")
        .split(',')
        .map(|a| {
            <Algo as clap::ValueEnum>::from_str(a.trim(), true).map_err(|_| {
                anyhow!("--algos: unknown algorithm `{a}` (td3bc, iql, cql, bc, discrete_cql)")
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    if args.batch == 0 || args.hidden == 0 || args.obs_dim == 0 || args.act_dim == 0 {
        bail!("--batch, --hidden, --obs-dim and --act-dim must be above 0");
    }
    if let Some(image) = args.image.clone() {
        return bench_images(args, image).await;
    }
    let device = args.device.open()?;
    let report = tokio::task::spawn_blocking(move || -> anyhow::Result<serde_json::Value> {
        let hyper = Hyper {
            hidden: vec![args.hidden; 2],
            batch_size: args.batch,
            fused_adam: !args.candle_baseline,
            ..Hyper::default()
        };
        let t = crate::policy::bench::synthetic(100_000, args.obs_dim, args.act_dim, 0);
        let mut out = serde_json::json!({
            "obs_dim": args.obs_dim, "act_dim": args.act_dim, "batch": args.batch,
            "hidden": args.hidden, "steps": args.steps, "fused_adam": !args.candle_baseline,
            "threads": rayon::current_num_threads(),
        });
        for algo in algos {
            let sps = crate::policy::bench::steps_per_s(
                algo,
                &t,
                None,
                &hyper,
                args.warmup,
                args.steps,
                &device,
            )
            .map_err(|e| anyhow!("{e}"))?;
            println!("{}: {sps:.1} steps/s", algo.name());
            out[format!("{}_steps_per_s", algo.name())] = sps.into();
        }
        Ok(out)
    })
    .await??;
    println!("{report}");
    Ok(())
}

/// `policy bench --image C,H,W`: discrete CQL's steps per second on synthetic frames.
async fn bench_images(args: BenchArgs, image: Vec<usize>) -> anyhow::Result<()> {
    let [channels, height, width] = image[..] else {
        bail!("--image: C,H,W");
    };
    if args
        .algos
        .as_deref()
        .is_some_and(|a| a.split(',').any(|a| a.trim() != "discrete_cql"))
    {
        bail!("--image: only discrete_cql reads images (--algos discrete_cql)");
    }
    let input = crate::policy::conv::ImageInput {
        channels,
        height,
        width,
        convs: crate::policy::conv::nature_convs(),
    };
    input.flat().map_err(|e| anyhow!("--image: {e}"))?;
    let batch = if args.batch == 256 { 32 } else { args.batch };
    let device = args.device.open()?;
    let report = tokio::task::spawn_blocking(move || -> anyhow::Result<serde_json::Value> {
        let hyper = Hyper {
            batch_size: batch,
            fused_adam: !args.candle_baseline,
            ..Hyper::defaults_for(Algo::DiscreteCql)
        };
        let t = crate::policy::bench::synthetic_images(2_000, &input, args.act_dim.max(2), 0)
            .map_err(|e| anyhow!("{e}"))?;
        let sps = crate::policy::bench::steps_per_s(
            Algo::DiscreteCql,
            &t,
            Some(&input),
            &hyper,
            args.warmup,
            args.steps,
            &device,
        )
        .map_err(|e| anyhow!("{e}"))?;
        println!("discrete_cql on {channels}x{height}x{width} images: {sps:.1} steps/s");
        Ok(serde_json::json!({
            "image": [channels, height, width], "actions": args.act_dim.max(2), "batch": batch,
            "steps": args.steps, "threads": rayon::current_num_threads(),
            "discrete_cql_steps_per_s": sps,
        }))
    })
    .await??;
    println!("{report}");
    Ok(())
}

/// Rewards of `path` (a relabeled copy of the dataset), checked against its length.
fn rewards_file(path: &Path, n: usize) -> anyhow::Result<Vec<f32>> {
    let raw = read_dataset(path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    if raw.rewards.len() != n {
        bail!(
            "{}: `rewards` has {} steps, the dataset {n}: relabel this dataset to get its rewards",
            path.display(),
            raw.rewards.len()
        );
    }
    Ok(raw.rewards)
}

/// Runs `f` on the reward model in `dir` (a `train` output folder).
fn with_reward_model<T>(
    dir: &Path,
    f: impl FnOnce(&crate::reward::model::RewardEnsemble) -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    let art = artifact::load(dir).map_err(|e| anyhow!("{e}"))?;
    let model = art
        .model
        .as_reward()
        .ok_or_else(|| anyhow!("{}: not a reward model", dir.display()))?;
    f(model)
}

/// The attribute model in `dir` (a `train` output folder of attribute labels).
fn attribute_model(dir: &Path) -> anyhow::Result<AttributeModel> {
    let art = artifact::load(dir).map_err(|e| anyhow!("{e}"))?;
    match art.model {
        Model::Attribute(m) => Ok(m),
        _ => bail!(
            "{}: not an attribute model (train one on attribute labels)",
            dir.display()
        ),
    }
}

/// The keypoint model in `dir` as a policy's subgoal net.
fn keypoint_model(dir: &Path) -> anyhow::Result<SubgoalNet> {
    let art = artifact::load(dir).map_err(|e| anyhow!("{e}"))?;
    match &art.model {
        Model::Keypoint(m) => conditioned::subgoal_of(m),
        _ => bail!(
            "{}: not a keypoint model (train one on keypoint labels)",
            dir.display()
        ),
    }
}

/// The transitions of `s` with `rewards`; for an attribute-conditioned run with each step's
/// strengths appended and the attribute model's rewards, for a keypoint-conditioned one with
/// each observation's subgoal appended.
fn build(
    s: Steps,
    rewards: &[f32],
    attribute: Option<(&AttributeModel, Vec<f32>)>,
    subgoal: Option<&SubgoalNet>,
) -> anyhow::Result<(Transitions, Option<Condition>)> {
    if let Some(g) = subgoal {
        let obs = conditioned::with_subgoals(g, &s)?;
        let wide = Steps {
            obs: &obs,
            obs_dim: 2 * s.obs_dim,
            ..s
        };
        return Ok((Transitions::from_parts(wide, rewards)?, None));
    }
    let Some((model, target)) = attribute else {
        return Ok((Transitions::from_parts(s, rewards)?, None));
    };
    let c = conditioned::attribute_conditioned(model, s, target)?;
    let k = c.condition.target.len();
    // What the data offers shows whether a target is within reach.
    let ranges: Vec<String> = (0..k)
        .map(|a| {
            let v: Vec<f32> = c.episode_strengths.iter().map(|e| e[a]).collect();
            let (lo, hi) = v
                .iter()
                .fold((1f32, 0f32), |(l, h), &x| (l.min(x), h.max(x)));
            let mean = v.iter().sum::<f32>() / v.len().max(1) as f32;
            format!(
                "{} {lo:.2}–{hi:.2} (mean {mean:.2})",
                c.condition.attributes[a]
            )
        })
        .collect();
    eprintln!(
        "attribute strengths of the {} episodes: {}",
        c.episode_strengths.len(),
        ranges.join(", ")
    );
    let t = Transitions::from_parts(
        Steps {
            obs: &c.obs,
            obs_dim: s.obs_dim + k,
            ..s
        },
        &c.rewards,
    )?;
    Ok((t, Some(c.condition)))
}

/// The dataset's transitions with the chosen rewards, the name of the reward source, and the
/// condition of an attribute-conditioned run.
async fn transitions(
    database_url: &str,
    args: &TrainArgs,
    subgoal: Option<&SubgoalNet>,
) -> anyhow::Result<(Transitions, String, Option<Condition>)> {
    let subgoal = subgoal.cloned();
    let reward_name = match (&args.rewards, &args.reward_model, &args.attribute_model) {
        (Some(f), _, _) => format!("rewards:{}", f.display()),
        (_, Some(m), _) => format!("model:{}", m.display()),
        (_, _, Some(m)) => format!("attribute-model:{}", m.display()),
        _ => "oracle".into(),
    };
    let attribute = match &args.attribute_model {
        Some(dir) => {
            let target = args.target.clone().unwrap_or_default();
            let dir = dir.clone();
            let model = tokio::task::spawn_blocking(move || attribute_model(&dir)).await??;
            Some((model, target))
        }
        None => None,
    };
    let path = PathBuf::from(&args.dataset);
    let rewards_path = args.rewards.clone();
    let model_dir = args.reward_model.clone();
    let builtin = demo::builtin(&args.dataset);
    let built = if path.exists() || builtin.is_some() {
        tokio::task::spawn_blocking(
            move || -> anyhow::Result<(Transitions, Option<Condition>)> {
                let raw = match builtin {
                    Some(raw) => raw,
                    None => read_dataset(&path).map_err(|e| anyhow!("{}: {e}", path.display()))?,
                };
                let Observations::Vector { data, dim } = &raw.observations else {
                    if attribute.is_some() || subgoal.is_some() {
                        bail!(
                            "{}: image observations: conditioned policies need vectors",
                            path.display()
                        );
                    }
                    let rewards = match (&rewards_path, &model_dir) {
                        (Some(f), _) => rewards_file(f, raw.num_steps)?,
                        (_, Some(m)) => {
                            with_reward_model(m, |model| sets::predict_raw(model, &raw))?
                        }
                        _ => raw.rewards.clone(),
                    };
                    let t = Transitions::from_raw(&raw, &rewards)
                        .map_err(|e| anyhow!("{}: {e}", path.display()))?;
                    return Ok((t, None));
                };
                // The file is in memory already: predict on it rather than stream it again.
                let rewards = match (&rewards_path, &model_dir) {
                    (Some(f), _) => rewards_file(f, raw.num_steps)?,
                    (_, Some(m)) => with_reward_model(m, |model| sets::predict_raw(model, &raw))?,
                    _ => raw.rewards.clone(),
                };
                let s = Steps {
                    obs: data,
                    obs_dim: *dim,
                    actions: &raw.actions,
                    act_dim: raw.act_dim,
                    terminals: &raw.terminals,
                    timeouts: &raw.timeouts,
                };
                let attribute = attribute.as_ref().map(|(m, t)| (m, t.clone()));
                build(s, &rewards, attribute, subgoal.as_ref())
                    .map_err(|e| anyhow!("{}: {e}", path.display()))
            },
        )
        .await??
    } else {
        let (db, d) = crate::cli_reward::store_dataset(database_url, &args.dataset).await?;
        let s = datasets::read_steps(&db, &d, 0, d.num_steps).await?;
        let layout = datasets::layout(&d);
        let image = datasets::image_shape(&d);
        if image.is_some() && (attribute.is_some() || subgoal.is_some()) {
            bail!(
                "dataset `{}` has image observations: conditioned policies need vectors",
                d.name
            );
        }
        if image.is_none() && layout.obs_dim == 0 {
            bail!("dataset `{}` has no observations", d.name);
        }
        let name = d.name.clone();
        tokio::task::spawn_blocking(
            move || -> anyhow::Result<(Transitions, Option<Condition>)> {
                let rewards = match (&rewards_path, &model_dir) {
                    (Some(f), _) => rewards_file(f, s.terminals.len())?,
                    (_, Some(m)) => {
                        with_reward_model(m, |model| sets::predict_store(model, &d, &s))?
                    }
                    _ => s.rewards.clone(),
                };
                if let Some(shape) = image {
                    let stack = datasets::frame_stack(&d);
                    let t = Transitions::from_stored_images(
                        &s,
                        shape,
                        stack.as_ref(),
                        layout.act_dim,
                        &rewards,
                    )
                    .map_err(|e| anyhow!("dataset `{name}`: {e}"))?;
                    return Ok((t, None));
                }
                let steps = Steps {
                    obs: &s.observations,
                    obs_dim: layout.obs_dim,
                    actions: &s.actions,
                    act_dim: layout.act_dim,
                    terminals: &s.terminals,
                    timeouts: &s.timeouts,
                };
                let attribute = attribute.as_ref().map(|(m, t)| (m, t.clone()));
                build(steps, &rewards, attribute, subgoal.as_ref())
                    .map_err(|e| anyhow!("dataset `{name}`: {e}"))
            },
        )
        .await??
    };
    Ok((built.0, reward_name, built.1))
}

async fn train(database_url: &str, args: TrainArgs) -> anyhow::Result<()> {
    let settings: serde_json::Value = match &args.settings {
        Some(s) => serde_json::from_str(s).context("--settings: not valid JSON")?,
        None => serde_json::Value::Null,
    };
    let hyper =
        Hyper::from_settings(args.algo, &settings).map_err(|e| anyhow!("--settings: {e}"))?;
    let device = args.device.open()?;
    let subgoal = match args.keypoint_model.clone() {
        Some(dir) => Some(tokio::task::spawn_blocking(move || keypoint_model(&dir)).await??),
        None => None,
    };
    let (t, reward, condition) = transitions(database_url, &args, subgoal.as_ref()).await?;
    let spec = RunSpec {
        algo: args.algo,
        hyper,
        steps: args.steps,
        seed: args.seed,
        eval: args.env.clone().map(|env| EvalSpec {
            env,
            every: args.eval_every,
            episodes: args.eval_episodes,
        }),
        max_episode_steps: None,
        reward,
        dataset: args.dataset.clone(),
        condition,
        subgoal,
    };
    let out = args.out.clone();
    let steps = args.steps;
    let (policy, report) = tokio::task::spawn_blocking(move || {
        let tty = std::io::stderr().is_terminal();
        let bar = if tty {
            indicatif::ProgressBar::new(steps as u64)
        } else {
            indicatif::ProgressBar::hidden()
        };
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} steps {per_sec} {elapsed}/{eta} {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        let result = run::train(t, &spec, &device, |p| {
            match p {
                Progress::Step(l) => {
                    if l.step % 100 == 0 {
                        bar.set_position(l.step as u64);
                    }
                }
                Progress::Evaluated(step, r) => {
                    let line = format!(
                        "step {step}: return {:.2} ± {:.2}{}",
                        r.return_mean,
                        r.return_std,
                        r.normalized
                            .map(|n| format!(", normalized {n:.1}"))
                            .unwrap_or_default()
                    );
                    if tty {
                        bar.println(line);
                    } else {
                        eprintln!("{line}");
                    }
                }
            }
            ControlFlow::Continue(())
        });
        bar.finish_and_clear();
        result
    })
    .await??;
    policy
        .save(&out)
        .with_context(|| format!("cannot write the policy to {}", out.display()))?;
    let last = report.evaluations.last().map(|(_, r)| r);
    let summary = serde_json::json!({
        "algo": report.algo,
        "steps": report.steps,
        "seconds": report.seconds,
        "steps_per_s": report.steps_per_s,
        "train_seconds": report.train_seconds,
        "reward_scale": report.reward_scale,
        "out": out,
        "return_mean": last.map(|r| r.return_mean),
        "normalized": last.and_then(|r| r.normalized),
        "evaluations": report.evaluations.iter().map(|(s, r)| serde_json::json!({
            "step": s, "return_mean": r.return_mean, "return_std": r.return_std,
            "normalized": r.normalized,
        })).collect::<Vec<_>>(),
    });
    println!("{summary}");
    Ok(())
}

async fn evaluate(args: EvaluateArgs) -> anyhow::Result<()> {
    let report = tokio::task::spawn_blocking(move || -> anyhow::Result<env::EvalReport> {
        let mut policy = Policy::load(&args.policy).map_err(|e| anyhow!("{e}"))?;
        if let Some(target) = args.target {
            policy = policy
                .with_target(target)
                .map_err(|e| anyhow!("--target: {}: {e}", args.policy.display()))?;
        }
        let mut e = env::open(&args.env).map_err(|e| anyhow!("{e}"))?;
        let spec = e.spec();
        if spec.obs_dim != policy.config.obs_dim || spec.act_dim != policy.config.act_dim {
            bail!(
                "{}: the policy takes observations of {} and gives {} action values; {} has {} \
                 and {}",
                args.policy.display(),
                policy.config.obs_dim,
                policy.config.act_dim,
                spec.name,
                spec.obs_dim,
                spec.act_dim
            );
        }
        env::evaluate(e.as_mut(), args.episodes, args.seed, |o| policy.act(o))
            .map_err(|e| anyhow!("{e}"))
    })
    .await??;
    println!("{}", serde_json::to_string(&report)?);
    Ok(())
}
