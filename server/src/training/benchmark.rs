//! The paper's offline RLHF benchmark (Uni-RLHF, section 5 and its result tables): for every
//! label set and reward-model kind, train the reward model, relabel the dataset with it, train
//! a policy per seed and score it in the environment; beside them the same policy trained on
//! the dataset's own rewards (the oracle). Cells hold mean ± std of the per-seed scores, and
//! every seed keeps its learning curve.
//!
//! Each seed runs the whole pipeline: the reward model is trained with the seed too, so a
//! cell's spread includes the reward model's, as a user repeating the experiment would see.

use std::ops::ControlFlow;
use std::sync::atomic::AtomicBool;

use candle_core::Device;
use serde::Serialize;

use super::sets::{self, LabelSpec};
use crate::dataset::source::{Observations, RawDataset};
use crate::policy::data::Transitions;
use crate::policy::run::{self, EvalSpec, RunSpec};
use crate::policy::{Algo, Hyper};
use crate::reward::config::{ModelKind, TrainConfig};
use crate::reward::predict::pearson;
use crate::reward::train::train_cancellable;

/// Labels of one source (e.g. `ST`, the scripted teacher; `CS`, the crowd).
pub struct LabelSet {
    pub name: String,
    pub feedback: app::wire::FeedbackType,
    pub seg_len: usize,
    pub labels: Vec<LabelSpec>,
}

/// How each seed's policy is trained and scored.
#[derive(Clone, Debug)]
pub struct PolicySpec {
    pub algo: Algo,
    pub hyper: Hyper,
    pub steps: usize,
    pub env: String,
    pub episodes: usize,
    /// Evaluate every this many steps for the curves (and at the end).
    pub eval_every: usize,
}

pub struct BenchmarkSpec {
    pub dataset: String,
    pub policy: PolicySpec,
    pub seeds: Vec<u64>,
    pub models: Vec<ModelKind>,
    /// Reward-model settings over each kind's defaults (as `train --settings`).
    pub reward_settings: serde_json::Value,
}

/// One seed of one cell.
#[derive(Clone, Debug, Serialize)]
pub struct SeedRun {
    pub seed: u64,
    /// The normalized score where the environment has references, else the mean return.
    pub score: f64,
    pub return_mean: f64,
    /// `(step, score)` of every evaluation.
    pub curve: Vec<(usize, f64)>,
    /// Pearson r of the learned rewards with the dataset's (none for the oracle).
    pub reward_pearson: Option<f64>,
    pub seconds: f64,
    /// Whether `score` is normalized (the environment has references).
    #[serde(skip)]
    pub normalized: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    /// `Oracle` or `{label set}-{MLP|TFM|CNN}`, the paper's column names.
    pub column: String,
    pub label_set: Option<String>,
    pub model: Option<String>,
    pub mean: f64,
    /// Sample standard deviation over seeds (0 for one seed).
    pub std: f64,
    pub runs: Vec<SeedRun>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Table {
    pub dataset: String,
    pub algo: Algo,
    pub env: String,
    pub steps: usize,
    pub episodes: usize,
    pub seeds: Vec<u64>,
    /// Whether scores are normalized (the environment has references) or raw returns.
    pub normalized: bool,
    pub cells: Vec<Cell>,
}

/// What the benchmark reports as it goes (one line per finished run).
pub type Progress<'a> = &'a mut dyn FnMut(&str, &SeedRun);

fn column_model(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::Mlp => "MLP",
        ModelKind::Transformer => "TFM",
        ModelKind::Cnn => "CNN",
    }
}

/// Mean and sample standard deviation.
pub fn mean_std(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (mean, 0.0);
    }
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// Runs the whole benchmark on `raw` (blocking: call it off the async executor).
pub fn run(
    raw: &RawDataset,
    sets: &[LabelSet],
    spec: &BenchmarkSpec,
    dev: &Device,
    progress: Progress,
) -> anyhow::Result<Table> {
    let Observations::Vector { .. } = &raw.observations else {
        anyhow::bail!(
            "{}: image observations: policies need vectors",
            spec.dataset
        );
    };
    if spec.seeds.is_empty() {
        anyhow::bail!("no seeds");
    }
    let (steps, _) = sets::steps_from_raw(raw.clone()).map_err(anyhow::Error::msg)?;
    let mut normalized = true;
    let mut policy = |rewards: &[f32], seed: u64, label: &str| -> anyhow::Result<SeedRun> {
        let r = score_policy(raw, rewards, &spec.policy, &spec.dataset, seed, label, dev)?;
        normalized &= r.normalized;
        Ok(r)
    };

    let mut cells = Vec::new();
    let mut oracle = Vec::new();
    for &seed in &spec.seeds {
        let r = policy(&raw.rewards, seed, "oracle")?;
        progress("Oracle", &r);
        oracle.push(r);
    }
    cells.push(cell("Oracle".into(), None, None, oracle));

    let never = AtomicBool::new(false);
    for set in sets {
        // The labels' training set is the same for every model and seed.
        let training = sets::training_set(
            set.feedback,
            &Default::default(),
            steps.clone(),
            set.seg_len,
            &set.labels,
        )
        .map_err(|e| anyhow::anyhow!("label set {}: {e}", set.name))?;
        for &kind in &spec.models {
            let column = format!("{}-{}", set.name, column_model(kind));
            let mut runs = Vec::new();
            for &seed in &spec.seeds {
                let mut overrides = spec.reward_settings.clone();
                if let Some(o) = overrides.as_object_mut() {
                    o.insert("seed".into(), seed.into());
                    // A fixed label budget: every label trains the model that relabels.
                    o.insert("val_fraction".into(), 0.0.into());
                }
                let cfg = TrainConfig::with_overrides(kind, &overrides)
                    .map_err(|e| anyhow::anyhow!("{column}: {e}"))?;
                let started = std::time::Instant::now();
                let trained = train_cancellable(
                    training.as_training(),
                    &cfg,
                    dev,
                    &mut |_| ControlFlow::Continue(()),
                    &never,
                )?;
                let model = trained.model.as_reward().ok_or_else(|| {
                    anyhow::anyhow!("{column}: the {} model does not predict rewards", set.name)
                })?;
                let rewards = sets::predict_raw(model, raw)?;
                let mut r = policy(&rewards, seed, &column)?;
                r.reward_pearson = pearson(&raw.rewards, &rewards);
                // The cell's time: reward model, relabel and policy.
                r.seconds = started.elapsed().as_secs_f64();
                progress(&column, &r);
                runs.push(r);
            }
            cells.push(cell(
                column,
                Some(set.name.clone()),
                Some(kind.as_str().to_string()),
                runs,
            ));
        }
    }
    Ok(Table {
        dataset: spec.dataset.clone(),
        algo: spec.policy.algo,
        env: spec.policy.env.clone(),
        steps: spec.policy.steps,
        episodes: spec.policy.episodes,
        seeds: spec.seeds.clone(),
        normalized,
        cells,
    })
}

/// Trains one policy on `raw` with `rewards` in place of its own and scores it: the last
/// evaluation, with the curve of all of them (blocking).
pub fn score_policy(
    raw: &RawDataset,
    rewards: &[f32],
    p: &PolicySpec,
    dataset: &str,
    seed: u64,
    label: &str,
    dev: &Device,
) -> anyhow::Result<SeedRun> {
    let t = Transitions::from_raw(raw, rewards)?;
    let run_spec = RunSpec {
        algo: p.algo,
        hyper: p.hyper.clone(),
        steps: p.steps,
        seed,
        eval: Some(EvalSpec {
            env: p.env.clone(),
            every: p.eval_every,
            episodes: p.episodes,
        }),
        max_episode_steps: None,
        reward: label.to_string(),
        dataset: dataset.to_string(),
        condition: None,
        subgoal: None,
    };
    let (_, report) = run::train(t, &run_spec, dev, |_| ControlFlow::Continue(()))?;
    let score = |e: &crate::policy::env::EvalReport| e.normalized.unwrap_or(e.return_mean);
    let (_, last) = report
        .evaluations
        .last()
        .ok_or_else(|| anyhow::anyhow!("the run made no evaluation"))?;
    Ok(SeedRun {
        seed,
        score: score(last),
        return_mean: last.return_mean,
        curve: report
            .evaluations
            .iter()
            .map(|(s, e)| (*s, score(e)))
            .collect(),
        reward_pearson: None,
        seconds: report.seconds,
        normalized: last.normalized.is_some(),
    })
}

fn cell(
    column: String,
    label_set: Option<String>,
    model: Option<String>,
    runs: Vec<SeedRun>,
) -> Cell {
    let scores: Vec<f64> = runs.iter().map(|r| r.score).collect();
    let (mean, std) = mean_std(&scores);
    Cell {
        column,
        label_set,
        model,
        mean,
        std,
        runs,
    }
}

impl Table {
    /// The paper's layout: one row for the dataset, a column per cell, `mean ± std`.
    pub fn text(&self) -> String {
        let what = if self.normalized {
            "normalized score"
        } else {
            "return"
        };
        let mut out = format!(
            "{} · {} · {} steps · {} seed{} · {} episodes in {} · {what}, mean ± std\n",
            self.dataset,
            self.algo.name(),
            self.steps,
            self.seeds.len(),
            if self.seeds.len() == 1 { "" } else { "s" },
            self.episodes,
            self.env,
        );
        let entries: Vec<String> = self
            .cells
            .iter()
            .map(|c| format!("{:.1} ± {:.1}", c.mean, c.std))
            .collect();
        let widths: Vec<usize> = self
            .cells
            .iter()
            .zip(&entries)
            .map(|(c, e)| c.column.chars().count().max(e.chars().count()))
            .collect();
        let first = self.dataset.chars().count().max("dataset".len());
        out.push_str(&format!("{:<first$}", "dataset"));
        for (c, w) in self.cells.iter().zip(&widths) {
            out.push_str(&format!("  {:>w$}", c.column));
        }
        out.push('\n');
        out.push_str(&format!("{:<first$}", self.dataset));
        for (e, w) in entries.iter().zip(&widths) {
            out.push_str(&format!("  {e:>w$}"));
        }
        out.push('\n');
        out
    }

    /// One row per dataset, a mean and a std column per cell (numbers, for spreadsheets).
    pub fn csv(&self) -> String {
        let quote = |s: &str| {
            if s.contains([',', '"', '\n']) {
                format!("\"{}\"", s.replace('"', "\"\""))
            } else {
                s.to_string()
            }
        };
        let mut head = vec!["dataset".to_string(), "algo".into()];
        let mut row = vec![quote(&self.dataset), self.algo.name().into()];
        for c in &self.cells {
            head.push(quote(&format!("{} mean", c.column)));
            head.push(quote(&format!("{} std", c.column)));
            row.push(format!("{:.4}", c.mean));
            row.push(format!("{:.4}", c.std));
        }
        format!("{}\n{}\n", head.join(","), row.join(","))
    }
}

#[cfg(test)]
mod tests {
    use super::mean_std;

    #[test]
    fn mean_and_sample_std() {
        let (m, s) = mean_std(&[1.0, 2.0, 3.0, 6.0]);
        assert!((m - 3.0).abs() < 1e-12);
        // Σ(x − 3)² = 4 + 1 + 0 + 9 = 14, over n − 1 = 3.
        assert!((s - (14.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(mean_std(&[4.0]), (4.0, 0.0));
        assert!(mean_std(&[]).0.is_nan());
    }
}
