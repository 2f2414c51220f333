//! `unirlhf benchmark`: the paper's result table for one dataset, from label files to policy
//! scores ([`crate::training::benchmark`]), printed as text, CSV or JSON.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, anyhow, bail};
use clap::Args;

use crate::dataset::demo;
use crate::dataset::source::read_dataset;
use crate::policy::{Algo, Hyper};
use crate::reward::config::ModelKind;
use crate::reward::device::TrainingDevice;
use crate::training::benchmark::{self, BenchmarkSpec, LabelSet};

#[derive(Args)]
pub struct BenchmarkArgs {
    /// An HDF5/NPZ file or `demo` (the built-in demo data).
    #[arg(long)]
    dataset: String,
    /// Label sets as `NAME=FILE` (JSONL export format), e.g. `--labels ST=teacher.jsonl
    /// CS=crowd.jsonl`; a bare `FILE` is named by its stem. Each becomes a column per model.
    #[arg(long, num_args = 1.., required = true)]
    labels: Vec<String>,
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

pub async fn run(args: BenchmarkArgs) -> anyhow::Result<()> {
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
    if args.seeds == 0 || args.steps == 0 || args.episodes == 0 {
        bail!("--seeds, --steps and --episodes must be above 0");
    }
    let sets = label_sets(&args.labels)?;
    let device = args.device.open()?;
    let spec = BenchmarkSpec {
        dataset: args.dataset.clone(),
        algo: args.algo,
        hyper,
        steps: args.steps,
        seeds: (0..args.seeds).collect(),
        env: args.env.clone(),
        episodes: args.episodes,
        eval_every: args.eval_every.unwrap_or((args.steps / 10).max(1)),
        models,
        reward_settings,
    };
    let key = args.dataset.clone();
    let table = tokio::task::spawn_blocking(move || -> anyhow::Result<benchmark::Table> {
        let raw = match demo::builtin(&key) {
            Some(raw) => raw,
            None => {
                let path = PathBuf::from(&key);
                if !path.exists() {
                    bail!("--dataset: no file `{key}` (the benchmark reads a file or `demo`)");
                }
                read_dataset(&path).map_err(|e| anyhow!("{}: {e}", path.display()))?
            }
        };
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
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        for (name, body) in [
            ("table.txt", table.text()),
            ("table.csv", table.csv()),
            ("table.json", serde_json::to_string_pretty(&table)?),
        ] {
            let path = dir.join(name);
            std::fs::write(&path, body)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
    }
    let mut out = std::io::stdout().lock();
    match args.format {
        Format::Text => write!(out, "{}", table.text())?,
        Format::Csv => write!(out, "{}", table.csv())?,
        Format::Json => writeln!(out, "{}", serde_json::to_string(&table)?)?,
    }
    Ok(())
}
