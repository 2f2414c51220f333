//! The reward-learning commands of the CLI: `train`, `relabel`, `bench`. They work on files
//! without a server; a dataset may also be named from the store (`DATABASE_URL`).

use crate::dataset::relabel::write_relabeled;
use crate::dataset::source::read_dataset;
use crate::export::jsonl;
use crate::reward::artifact;
use crate::reward::bench::{BenchConfig, run as run_bench};
use crate::reward::config::{ModelKind, TrainConfig};
use crate::reward::data::Steps;
use crate::reward::device::TrainingDevice;
use crate::reward::train::{EpochReport, train_cancellable};
use crate::store::{self, datasets};
use crate::training::sets;
use anyhow::{Context, anyhow, bail};
use clap::Args;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

#[derive(Args)]
pub struct TrainArgs {
    /// An HDF5/NPZ file, `demo` (the built-in demo data), or the name of a dataset in the
    /// store.
    #[arg(long)]
    dataset: String,
    /// Comparative labels in the JSONL export format.
    #[arg(long)]
    labels: PathBuf,
    #[arg(long, default_value = "mlp")]
    model: String,
    #[arg(long)]
    epochs: Option<usize>,
    /// Other settings as a JSON object, e.g. '{"lr": 0.0003, "ensemble_size": 3}'.
    #[arg(long)]
    settings: Option<String>,
    /// Directory to write `model.safetensors` and `config.json` into.
    #[arg(long)]
    out: PathBuf,
    /// Train on `cpu`, `cuda` (= `cuda:0`) or `cuda:N` (needs a build with `--features cuda`).
    #[arg(long, default_value = "cpu")]
    device: TrainingDevice,
    /// The share of labels held out for the validation figure (default: the settings'
    /// `val_fraction`, 0.2).
    #[arg(long)]
    val_fraction: Option<f64>,
    /// What the held-out labels are for. `refit` (default): train with them held out and
    /// report the validation accuracy, then train again on all labels and write that model,
    /// so no label of a fixed budget is lost to the figure (twice the time). `keep`: write the
    /// model trained without them (its validation accuracy is its own). `none`: no split, one
    /// fit on all labels, no validation figure (the same as `--val-fraction 0`).
    #[arg(long, value_enum, default_value = "refit")]
    holdout: Holdout,
}

/// See [`TrainArgs::holdout`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Holdout {
    Refit,
    Keep,
    None,
}

#[derive(Args)]
pub struct RelabelArgs {
    /// A directory written by `train` (or an unzipped artifact download).
    #[arg(long)]
    model: PathBuf,
    /// An HDF5/NPZ file, or the name of a dataset in the store.
    #[arg(long)]
    dataset: String,
    /// Output file, `.hdf5`/`.h5` or `.npz`; with `--format minari` a new folder.
    #[arg(long)]
    out: PathBuf,
    /// `hdf5` or `npz` (default: from `--out`'s extension; a file dataset keeps its own
    /// layout, Minari and V-D4RL included), or `minari`: a Minari dataset folder
    /// (`data/main_data.hdf5` + `data/metadata.json`) whatever the source.
    #[arg(long, value_enum)]
    format: Option<RelabelFormat>,
    /// Predict on `cpu`, `cuda` (= `cuda:0`) or `cuda:N` (needs a build with `--features cuda`).
    #[arg(long, default_value = "cpu")]
    device: TrainingDevice,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RelabelFormat {
    Hdf5,
    Npz,
    Minari,
}

#[derive(Args)]
pub struct BenchArgs {
    /// Skip the Preference Transformer (it is the slow part).
    #[arg(long)]
    skip_transformer: bool,
    /// Skip the MLP (to time or profile the transformer alone).
    #[arg(long)]
    skip_mlp: bool,
    /// Training pairs (no validation split, so the epoch time is training alone).
    #[arg(long, default_value_t = 1600)]
    pairs: usize,
    /// Transitions to relabel.
    #[arg(long, default_value_t = 1_000_000)]
    relabel_steps: usize,
    /// Also time the MLP on candle's autograd graph (`mlp.fused_cpu = false`) and the CNN on
    /// candle's `conv2d` (`cnn.fused_cpu = false`), the baselines of the fused kernels.
    #[arg(long)]
    candle_baseline: bool,
    /// Segment length, observation and action widths of the MLP and transformer workload
    /// (default: the paper's MuJoCo size, 200 / 17 / 6; #19's MiniGrid shape is 50 / 151 / 7,
    /// its hopper shape 200 / 11 / 3).
    #[arg(long, default_value_t = 200)]
    seg_len: usize,
    #[arg(long, default_value_t = 17)]
    obs_dim: usize,
    #[arg(long, default_value_t = 6)]
    act_dim: usize,
    /// Also time one CNN epoch on this many pairs of 40-step segments of 84x84x1 frames
    /// (ensemble of 3; the #19 workload is 1600); 0 skips it.
    #[arg(long, default_value_t = 0)]
    cnn_pairs: usize,
    /// Run on `cpu`, `cuda` (= `cuda:0`) or `cuda:N` (needs a build with `--features cuda`).
    #[arg(long, default_value = "cpu")]
    device: TrainingDevice,
}

/// The dataset's steps and rewards, from a file or the store. For a store dataset also the
/// arrays needed to write it out again.
enum Source {
    File(PathBuf),
    Store(
        Box<crate::store::entities::dataset::Model>,
        Box<crate::dataset::blocks::Steps>,
        sea_orm::DatabaseConnection,
    ),
}

/// The store's dataset named `key`, for commands that take a file or a dataset name.
pub(crate) async fn store_dataset(
    database_url: &str,
    key: &str,
) -> anyhow::Result<(
    sea_orm::DatabaseConnection,
    crate::store::entities::dataset::Model,
)> {
    let db = store::connect(database_url, None)
        .await
        .with_context(|| format!("no file `{key}`, and cannot open the store"))?;
    store::migrate(&db).await?;
    let d = datasets::by_name(&db, key)
        .await?
        .ok_or_else(|| anyhow!("no file or dataset named `{key}`"))?;
    Ok((db, d))
}

/// The dataset's steps and true rewards: the built-in demo data, a file, or the store's.
async fn load(database_url: &str, key: &str) -> anyhow::Result<(Steps, Vec<f32>)> {
    if let Some(raw) = crate::dataset::demo::builtin(key) {
        return sets::steps_from_raw(raw).map_err(anyhow::Error::msg);
    }
    let path = PathBuf::from(key);
    if path.exists() {
        let p2 = path.clone();
        let raw = tokio::task::spawn_blocking(move || read_dataset(&p2)).await??;
        return sets::steps_from_raw(raw).map_err(|e| anyhow!("{}: {e}", path.display()));
    }
    let (db, d) = store_dataset(database_url, key).await?;
    let raw = datasets::read_steps(&db, &d, 0, d.num_steps).await?;
    sets::steps_from_store(&d, raw).map_err(anyhow::Error::msg)
}

/// A JSONL label file (the export format): its feedback type, segment length and labels, all
/// lines of one type and one length. Errors name the file and the line.
pub(crate) fn read_labels(
    path: &std::path::Path,
) -> anyhow::Result<(app::wire::FeedbackType, usize, Vec<sets::LabelSpec>)> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let lines = jsonl::parse(&text).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let mut specs = Vec::with_capacity(lines.len());
    let mut seg_len = None;
    let mut kind = None;
    for (n, l) in &lines {
        let here = app::wire::FeedbackType::parse(&l.feedback).ok_or_else(|| {
            anyhow!(
                "{}: line {n}: unknown feedback `{}`",
                path.display(),
                l.feedback
            )
        })?;
        if *kind.get_or_insert(here) != here {
            bail!(
                "{}: line {n}: all labels must have the same feedback type",
                path.display()
            );
        }
        if *seg_len.get_or_insert(l.length) != l.length {
            bail!(
                "{}: line {n}: all labels must have the same length",
                path.display()
            );
        }
        specs.push(sets::LabelSpec {
            start_0: l.start_0,
            start_1: l.start_1,
            value: l.label.clone(),
        });
    }
    match (seg_len, kind) {
        (Some(s), Some(k)) => Ok((k, s as usize, specs)),
        _ => bail!("{}: no labels", path.display()),
    }
}

pub async fn train(database_url: &str, args: TrainArgs) -> anyhow::Result<()> {
    let kind: ModelKind = args.model.parse()?;
    let mut overrides: serde_json::Value = match &args.settings {
        Some(s) => serde_json::from_str(s).context("--settings is not a JSON object")?,
        None => serde_json::json!({}),
    };
    if let (Some(e), Some(obj)) = (args.epochs, overrides.as_object_mut()) {
        obj.insert("epochs".into(), e.into());
    }
    let val_fraction = match args.holdout {
        Holdout::None => Some(0.0),
        _ => args.val_fraction,
    };
    if let (Some(v), Some(obj)) = (val_fraction, overrides.as_object_mut()) {
        obj.insert("val_fraction".into(), v.into());
    }
    let cfg = TrainConfig::with_overrides(kind, &overrides)?;
    let refit = args.holdout == Holdout::Refit && cfg.val_fraction > 0.0;
    // Open the device first: a missing GPU should fail before the dataset is read.
    let device = args.device.open()?;
    let (kind, seg_len, specs) = read_labels(&args.labels)?;
    let (steps, true_rewards) = load(database_url, &args.dataset).await?;
    let set = sets::training_set(kind, &Default::default(), steps, seg_len, &specs)
        .map_err(|e| anyhow!("{}: {e}", args.labels.display()))?;
    let out = args.out.clone();
    tokio::task::spawn_blocking(move || -> anyhow::Result<()> {
        use std::io::IsTerminal;
        let tty = std::io::stderr().is_terminal();
        let bar = if tty {
            indicatif::ProgressBar::new(cfg.epochs as u64)
        } else {
            indicatif::ProgressBar::hidden()
        };
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} epochs {elapsed} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        let pass = std::cell::Cell::new("");
        let mut progress = |e: EpochReport| {
            let line = format!(
                "{pass}epoch {:>4}  loss {:.4}  val acc {}  ({:.1}s)",
                e.epoch,
                e.train_loss,
                e.val_accuracy
                    .map(|a| format!("{:.3}", a))
                    .unwrap_or_else(|| "-".into()),
                e.elapsed_s,
                pass = pass.get(),
            );
            // Without a terminal there is no bar, and a hidden bar would swallow its lines.
            if tty {
                bar.println(line);
            } else {
                println!("{line}");
            }
            bar.inc(1);
            ControlFlow::Continue(())
        };
        let never = AtomicBool::new(false);
        let trained = train_cancellable(set.as_training(), &cfg, &device, &mut progress, &never)?;
        let pearson = |trained: &crate::reward::train::Trained| {
            sets::report(
                trained.model.as_reward(),
                set.steps(),
                &true_rewards,
                &trained.report,
                &sets::Truth::NONE,
            )
            .map_err(anyhow::Error::msg)
        };
        let r = pearson(&trained)?;
        println!(
            "validation accuracy {:.3} ({} train / {} validation labels){}",
            r.val_accuracy,
            r.train_labels,
            r.val_labels,
            r.pearson
                .map(|p| format!(", Pearson r with true rewards {p:.3}"))
                .unwrap_or_default()
        );
        let trained = if refit {
            // The same run again, seed included, with every label in training.
            let all = TrainConfig {
                val_fraction: 0.0,
                ..cfg.clone()
            };
            bar.reset();
            pass.set("refit ");
            let again = train_cancellable(set.as_training(), &all, &device, &mut progress, &never)?;
            let r = pearson(&again)?;
            println!(
                "refit on all {} labels (the validation figure above is of the same run with a \
                 share held out){}",
                again.report.train_count,
                r.pearson
                    .map(|p| format!(", Pearson r with true rewards {p:.3}"))
                    .unwrap_or_default()
            );
            again
        } else {
            trained
        };
        bar.finish_and_clear();
        trained.save(&out)?;
        println!("model written to {}", out.display());
        Ok(())
    })
    .await??;
    Ok(())
}

pub async fn relabel(database_url: &str, args: RelabelArgs) -> anyhow::Result<()> {
    let minari = args.format == Some(RelabelFormat::Minari);
    let ext_format = match args.out.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("hdf5") || e.eq_ignore_ascii_case("h5") => {
            Some(RelabelFormat::Hdf5)
        }
        Some(e) if e.eq_ignore_ascii_case("npz") => Some(RelabelFormat::Npz),
        _ => None,
    };
    match (args.format, ext_format) {
        (Some(RelabelFormat::Minari), _) => {}
        (Some(f), Some(e)) if f == e => {}
        (Some(f), _) => bail!(
            "{}: --format {} needs the extension {}",
            args.out.display(),
            if f == RelabelFormat::Npz {
                "npz"
            } else {
                "hdf5"
            },
            if f == RelabelFormat::Npz {
                ".npz"
            } else {
                ".hdf5 or .h5"
            }
        ),
        (None, Some(_)) => {}
        (None, None) => bail!(
            "{}: cannot tell the output format from the extension (.hdf5, .h5 or .npz); \
             give --format minari for a Minari dataset folder",
            args.out.display()
        ),
    }
    let model_dir = args.model.clone();
    let device = args.device.open()?;
    let art = tokio::task::spawn_blocking(move || artifact::load_on(&model_dir, &device)).await??;
    let path = PathBuf::from(&args.dataset);
    let source = if path.exists() {
        Source::File(path)
    } else {
        let (db, d) = store_dataset(database_url, &args.dataset).await?;
        let raw = datasets::read_steps(&db, &d, 0, d.num_steps).await?;
        Source::Store(Box::new(d), Box::new(raw), db)
    };
    let extras = match &source {
        Source::Store(d, _, db) if minari => {
            let name = args
                .out
                .file_name()
                .map(|n| n.to_string_lossy().into_owned());
            Some(sets::minari_extras(db, d, name.as_deref().unwrap_or(&d.name)).await?)
        }
        _ => None,
    };
    let out = args.out.clone();
    let started = std::time::Instant::now();
    let (n, written) = tokio::task::spawn_blocking(move || -> anyhow::Result<_> {
        let model = art
            .model
            .as_reward()
            .ok_or_else(|| anyhow!("{}: not a reward model", args.model.display()))?;
        let rewards = match &source {
            Source::File(src) => sets::predict_file(model, src)?,
            Source::Store(d, raw, _) => sets::predict_store(model, d, raw)?,
        };
        let written = match source {
            Source::File(src) if minari => {
                let raw = read_dataset(&src)?;
                let name = out.file_name().map(|n| n.to_string_lossy().into_owned());
                let id = crate::dataset::relabel::minari_id(name.as_deref().unwrap_or("dataset"));
                Some(sets::write_raw_minari(&raw, &rewards, &out, &id)?)
            }
            Source::File(src) => {
                write_relabeled(&src, &out, &rewards)?;
                None
            }
            Source::Store(d, raw, _) => {
                sets::write_store_dataset(&d, &raw, &rewards, &out, extras.as_ref())?
            }
        };
        Ok((rewards.len(), written))
    })
    .await??;
    let secs = started.elapsed().as_secs_f64();
    println!(
        "wrote {} with {n} learned rewards in {secs:.2}s ({:.0} steps/s, peak memory {} MiB)",
        args.out.display(),
        n as f64 / secs.max(1e-9),
        crate::metrics::peak_rss_mib().map_or_else(|| "?".into(), |m| m.to_string())
    );
    if let Some(w) = written.filter(|w| w.repeated_finals > 0) {
        println!(
            "note: {} of {} episodes had no final observation in the source (D4RL files do \
             not keep it): their last observation is written again",
            w.repeated_finals, w.episodes
        );
    }
    Ok(())
}

pub async fn bench(args: BenchArgs) -> anyhow::Result<()> {
    let cfg = BenchConfig {
        skip_transformer: args.skip_transformer,
        skip_mlp: args.skip_mlp,
        pairs: args.pairs,
        relabel_steps: args.relabel_steps,
        relabel_steps_transformer: args.relabel_steps.min(100_000),
        candle_baseline: args.candle_baseline,
        cnn_pairs: args.cnn_pairs,
        seg_len: args.seg_len,
        obs_dim: args.obs_dim,
        act_dim: args.act_dim,
        ..BenchConfig::default()
    };
    let device = args.device.open()?;
    let report = tokio::task::spawn_blocking(move || {
        run_bench(&cfg, &device, &mut |line| println!("{line}"))
    })
    .await??;
    println!("{}", serde_json::to_string(&report)?);
    Ok(())
}
