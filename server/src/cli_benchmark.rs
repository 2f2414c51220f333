//! `unirlhf benchmark`: the paper's result table for one dataset, from label files to policy
//! scores ([`crate::training::benchmark`]), printed as text, CSV or JSON.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, anyhow, bail};
use clap::Args;

use crate::dataset::demo;
use crate::dataset::source::{RawDataset, read_dataset};
use crate::policy::{Algo, Hyper};
use crate::reward::config::ModelKind;
use crate::reward::device::TrainingDevice;
use crate::store::datasets;
use crate::training::ablation::{self, AblationSpec, Selection};
use crate::training::benchmark::{self, BenchmarkSpec, LabelSet, PolicySpec};

#[derive(Args)]
pub struct BenchmarkArgs {
    /// An HDF5/NPZ file, `demo` (the built-in demo data), or the name of a dataset in the
    /// store (vector observations).
    #[arg(long)]
    dataset: String,
    /// Label sets as `NAME=FILE` (JSONL export format), e.g. `--labels ST=teacher.jsonl
    /// CS=crowd.jsonl`; a bare `FILE` is named by its stem. Each becomes a column per model.
    #[arg(long, num_args = 1.., required_unless_present = "samplers")]
    labels: Vec<String>,
    /// The query-sampler ablation instead of label files: a scripted teacher labels what each
    /// of these samplers picks in rounds (random, disagreement, entropy), at one budget, and
    /// the table compares them with 95% confidence intervals. The reward model is the
    /// rounds' MLP ensemble; `--steps 0` compares reward models only.
    #[arg(long, value_delimiter = ',', conflicts_with = "labels")]
    samplers: Vec<String>,
    /// Ablation: labels per seed and sampler, the first random batch included.
    #[arg(long, default_value_t = 200)]
    budget: usize,
    /// Ablation: segment length in steps.
    #[arg(long, default_value_t = 10)]
    length: usize,
    /// Ablation: the first batch, drawn at random for every sampler alike.
    #[arg(long, default_value_t = 20)]
    initial: usize,
    /// Ablation: queries per round.
    #[arg(long, default_value_t = 10)]
    per_round: usize,
    /// Ablation: candidates scored per round.
    #[arg(long, default_value_t = 100)]
    pool: usize,
    /// Ablation: the teacher calls segments equal when their returns differ by at most this.
    #[arg(long, default_value_t = 0.0)]
    threshold: f64,
    /// Reward models trained from each label set, comma-separated (mlp, transformer, cnn).
    #[arg(long, value_delimiter = ',', default_value = "mlp,transformer")]
    models: Vec<String>,
    #[arg(long, value_enum, default_value = "iql")]
    algo: Algo,
    /// Seeds 0..N; each seed trains its own reward model and policy.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Gradient steps per policy.
    #[arg(long, default_value_t = 100_000)]
    steps: usize,
    /// Where policies are scored: `demo`, a gymnasium id such as `Hopper-v5`, or
    /// `exec:COMMAND`.
    #[arg(long)]
    env: String,
    #[arg(long, default_value_t = 10)]
    episodes: usize,
    /// Evaluate every this many steps for the learning curves (default: a tenth of the run).
    #[arg(long)]
    eval_every: Option<usize>,
    /// Policy hyperparameters as a JSON object over CORL's defaults for `--algo`.
    #[arg(long)]
    settings: Option<String>,
    /// Reward-model settings as a JSON object over each kind's defaults (as `train
    /// --settings`), e.g. '{"epochs": 50}'.
    #[arg(long)]
    reward_settings: Option<String>,
    /// What stdout gets.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Also write `table.txt`, `table.csv` and `table.json` (with every seed's curve) here.
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long, default_value = "cpu")]
    device: TrainingDevice,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Text,
    Csv,
    Json,
}

fn json_arg(name: &str, s: &Option<String>) -> anyhow::Result<serde_json::Value> {
    match s {
        Some(s) => serde_json::from_str(s).with_context(|| format!("{name}: not valid JSON")),
        None => Ok(serde_json::Value::Null),
    }
}

fn label_sets(args: &[String]) -> anyhow::Result<Vec<LabelSet>> {
    let mut sets: Vec<LabelSet> = Vec::new();
    for a in args {
        let (name, path) = match a.split_once('=') {
            Some((n, p)) if !n.is_empty() => (n.to_string(), PathBuf::from(p)),
            Some(_) => bail!("--labels {a}: the name before `=` is empty"),
            None => {
                let p = PathBuf::from(a);
                let stem = p
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .ok_or_else(|| anyhow!("--labels {a}: not a file name"))?;
                (stem, p)
            }
        };
        if sets.iter().any(|s| s.name == name) {
            bail!("--labels: two label sets are named `{name}`");
        }
        let (feedback, seg_len, labels) = crate::cli_reward::read_labels(&path)?;
        sets.push(LabelSet {
            name,
            feedback,
            seg_len,
            labels,
        });
    }
    Ok(sets)
}

pub async fn run(database_url: &str, args: BenchmarkArgs) -> anyhow::Result<()> {
    let models = args
        .models
        .iter()
        .map(|m| {
            m.trim()
                .parse::<ModelKind>()
                .map_err(|e| anyhow!("--models: {e}"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let hyper = Hyper::from_settings(args.algo, &json_arg("--settings", &args.settings)?)
        .map_err(|e| anyhow!("--settings: {e}"))?;
    let reward_settings = match json_arg("--reward-settings", &args.reward_settings)? {
        serde_json::Value::Null => serde_json::json!({}),
        v @ serde_json::Value::Object(_) => v,
        _ => bail!("--reward-settings: a JSON object"),
    };
    if !args.samplers.is_empty() {
        return run_ablation(database_url, args, hyper, reward_settings).await;
    }
    if args.seeds == 0 || args.steps == 0 || args.episodes == 0 {
        bail!("--seeds, --steps and --episodes must be above 0");
    }
    let sets = label_sets(&args.labels)?;
    let device = args.device.open()?;
    let spec = BenchmarkSpec {
        dataset: args.dataset.clone(),
        policy: PolicySpec {
            algo: args.algo,
            hyper,
            steps: args.steps,
            env: args.env.clone(),
            episodes: args.episodes,
            eval_every: args.eval_every.unwrap_or((args.steps / 10).max(1)),
        },
        seeds: (0..args.seeds).collect(),
        models,
        reward_settings,
    };
    let raw = load(database_url, &args.dataset).await?;
    let table = tokio::task::spawn_blocking(move || -> anyhow::Result<benchmark::Table> {
        let mut progress = |column: &str, r: &benchmark::SeedRun| {
            eprintln!(
                "{column} seed {}: {:.1}{} ({:.1} s)",
                r.seed,
                r.score,
                r.reward_pearson
                    .map(|p| format!(", reward r {p:.3}"))
                    .unwrap_or_default(),
                r.seconds
            );
        };
        benchmark::run(&raw, &sets, &spec, &device, &mut progress)
    })
    .await??;
    print(&args, "table", table.text(), table.csv(), &table)
}

/// The dataset: the built-in demo data, a file, or a dataset of the store.
async fn load(database_url: &str, key: &str) -> anyhow::Result<RawDataset> {
    if let Some(raw) = demo::builtin(key) {
        return Ok(raw);
    }
    let path = PathBuf::from(key);
    if path.exists() {
        return tokio::task::spawn_blocking(move || {
            read_dataset(&path).map_err(|e| anyhow!("{}: {e}", path.display()))
        })
        .await?;
    }
    let (db, d) = crate::cli_reward::store_dataset(database_url, key).await?;
    let layout = datasets::layout(&d);
    if datasets::image_shape(&d).is_some() || layout.obs_dim == 0 {
        bail!(
            "dataset `{}` has image observations: policies need vectors",
            d.name
        );
    }
    let s = datasets::read_steps(&db, &d, 0, d.num_steps).await?;
    Ok(RawDataset::vectors(
        s.observations,
        layout.obs_dim,
        s.actions,
        layout.act_dim,
        s.rewards,
        s.terminals,
        s.timeouts,
    ))
}

/// Writes `{stem}.txt/.csv/.json` under `--out` and the chosen format to stdout.
fn print(
    args: &BenchmarkArgs,
    stem: &str,
    text: String,
    csv: String,
    table: &impl serde::Serialize,
) -> anyhow::Result<()> {
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let pretty = serde_json::to_string_pretty(table)?;
        for (ext, body) in [("txt", &text), ("csv", &csv), ("json", &pretty)] {
            let path = dir.join(format!("{stem}.{ext}"));
            std::fs::write(&path, body)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
    }
    let mut out = std::io::stdout().lock();
    match args.format {
        Format::Text => write!(out, "{text}")?,
        Format::Csv => write!(out, "{csv}")?,
        Format::Json => writeln!(out, "{}", serde_json::to_string(table)?)?,
    }
    Ok(())
}

async fn run_ablation(
    database_url: &str,
    args: BenchmarkArgs,
    hyper: Hyper,
    reward_settings: serde_json::Value,
) -> anyhow::Result<()> {
    let selections = args
        .samplers
        .iter()
        .map(|s| {
            Selection::parse(s.trim())
                .ok_or_else(|| anyhow!("--samplers: `{s}` is not random, disagreement or entropy"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    if args.seeds == 0 || args.episodes == 0 {
        bail!("--seeds and --episodes must be above 0");
    }
    // The rounds' ensemble as a project's active rounds train it, under the user's settings.
    let mut settings = app::wire::ActiveSettings::default().training;
    if let (Some(base), Some(over)) = (settings.as_object_mut(), reward_settings.as_object()) {
        base.extend(over.clone());
    }
    let spec = AblationSpec {
        dataset: args.dataset.clone(),
        selections,
        seg_len: args.length,
        budget: args.budget,
        initial: args.initial,
        per_round: args.per_round,
        pool: args.pool,
        threshold: args.threshold,
        seeds: (0..args.seeds).collect(),
        reward_settings: settings,
        policy: (args.steps > 0).then(|| PolicySpec {
            algo: args.algo,
            hyper,
            steps: args.steps,
            env: args.env.clone(),
            episodes: args.episodes,
            eval_every: args.eval_every.unwrap_or(args.steps),
        }),
    };
    let device = args.device.open()?;
    let raw = load(database_url, &args.dataset).await?;
    let table = tokio::task::spawn_blocking(move || -> anyhow::Result<ablation::AblationTable> {
        let mut progress = |s: Selection, r: &ablation::AblationRun| {
            let fig = |v: Option<f64>, d: usize| v.map_or("-".into(), |v| format!("{v:.d$}"));
            eprintln!(
                "{} seed {}: {} labels in {} rounds, pair accuracy {}, reward r {}, score {} \
                 ({:.1} s)",
                s.name(),
                r.seed,
                r.labels,
                r.rounds,
                fig(r.accuracy, 3),
                fig(r.pearson, 3),
                fig(r.score, 1),
                r.seconds
            );
        };
        ablation::run(&raw, &spec, &device, &mut progress)
    })
    .await??;
    print(&args, "ablation", table.text(), table.csv(), &table)
}
