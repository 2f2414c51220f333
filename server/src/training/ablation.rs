//! The paper's query-sampler ablation as a benchmark mode (Uni-RLHF §5, after PEBBLE's
//! comparison of selection schemes): at one label budget, a scripted teacher labels the pairs
//! that each way of choosing (random, disagreement, entropy) picks in rounds; then the final
//! reward model's agreement with the true order of held-out pairs, its Pearson r with the true
//! rewards and, when asked, the score of a policy trained on its rewards are compared over
//! seeds with 95% confidence intervals.
//!
//! Everything a seed decides is shared between the selections: the first random batch, and
//! each round's candidate pool (drawn with the seed and the round), so the selections differ
//! only in which candidates they keep. That pairing is why each active selection is also
//! compared with random by the per-seed difference, whose interval is the honest answer to
//! "does active selection help here?".
//!
//! Rounds work as a project's active rounds do ([`crate::store::rounds`]): an MLP ensemble is
//! trained on every label so far and the pool's most informative pairs are kept, each segment
//! once ([`super::sets::select_round`]).

use std::collections::HashSet;
use std::ops::ControlFlow;
use std::sync::atomic::AtomicBool;

use candle_core::Device;
use serde::Serialize;

use super::benchmark::{PolicySpec, score_policy};
use super::sets::{self, LabelSpec};
use crate::dataset::source::{Observations, RawDataset};
use crate::reward::config::{ModelKind, TrainConfig};
use crate::reward::data::Steps;
use crate::reward::predict::pearson;
use crate::reward::train::train_cancellable;
use crate::sampler::active::Criterion;
use crate::sampler::random::RandomSampler;
use crate::sampler::{EpisodeSpan, Sampler, SamplerError};
use crate::store::rounds::RoundPlan;

/// How a round's queries are chosen from its pool.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Selection {
    Random,
    Disagreement,
    Entropy,
}

impl Selection {
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "random" => Some(Selection::Random),
            "disagreement" => Some(Selection::Disagreement),
            "entropy" => Some(Selection::Entropy),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Selection::Random => "random",
            Selection::Disagreement => "disagreement",
            Selection::Entropy => "entropy",
        }
    }

    fn criterion(self) -> Option<Criterion> {
        match self {
            Selection::Random => None,
            Selection::Disagreement => Some(Criterion::Disagreement),
            Selection::Entropy => Some(Criterion::Entropy),
        }
    }
}

pub struct AblationSpec {
    pub dataset: String,
    pub selections: Vec<Selection>,
    /// Segment length in steps.
    pub seg_len: usize,
    /// Labels per seed and selection, the first batch included.
    pub budget: usize,
    /// The first batch, drawn at random (the same for every selection).
    pub initial: usize,
    pub per_round: usize,
    /// Candidates drawn per round.
    pub pool: usize,
    /// The teacher's tie threshold on segment returns.
    pub threshold: f64,
    pub seeds: Vec<u64>,
    /// MLP-ensemble settings over the kind's defaults, for the round models and the final one.
    pub reward_settings: serde_json::Value,
    /// Train and score a policy on each final model's rewards.
    pub policy: Option<PolicySpec>,
}

/// A mean with its two-sided 95% Student-t interval (bounds are null below two values).
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Interval {
    pub mean: f64,
    pub low: f64,
    pub high: f64,
    pub n: usize,
}

/// `t` with `df` degrees of freedom such that `P(|T| ≤ t) = 0.95`, from the standard tables;
/// beyond 30 interpolated in `1/df` towards the normal's 1.960.
fn t_975(df: usize) -> f64 {
    const T: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::NAN,
        1..=30 => T[df - 1],
        _ => 1.960 + (2.042 - 1.960) * 30.0 / df as f64,
    }
}

impl Interval {
    pub fn of(v: &[f64]) -> Interval {
        let (mean, std) = super::benchmark::mean_std(v);
        let half = t_975(v.len().saturating_sub(1)) * std / (v.len() as f64).sqrt();
        Interval {
            mean,
            low: mean - half,
            high: mean + half,
            n: v.len(),
        }
    }

    /// Whether the interval lies wholly above (1) or below (−1) zero, or holds it (0).
    pub fn sign(&self) -> i8 {
        if self.low > 0.0 {
            1
        } else if self.high < 0.0 {
            -1
        } else {
            0
        }
    }
}

/// One seed of one selection.
#[derive(Clone, Debug, Serialize)]
pub struct AblationRun {
    pub seed: u64,
    pub labels: usize,
    pub rounds: usize,
    /// Share of held-out segment pairs the final model orders as the true rewards do.
    pub accuracy: Option<f64>,
    pub pearson: Option<f64>,
    pub score: Option<f64>,
    pub seconds: f64,
    /// Every labelled pair (segment starts), in the order asked.
    pub pairs: Vec<(i64, i64)>,
}

/// Per-seed differences of an active selection from random.
#[derive(Clone, Debug, Serialize)]
pub struct VersusRandom {
    pub accuracy: Option<Interval>,
    pub pearson: Option<Interval>,
    pub score: Option<Interval>,
}

#[derive(Clone, Debug, Serialize)]
pub struct AblationRow {
    pub selection: Selection,
    pub accuracy: Option<Interval>,
    pub pearson: Option<Interval>,
    pub score: Option<Interval>,
    pub versus_random: Option<VersusRandom>,
    pub runs: Vec<AblationRun>,
}

#[derive(Clone, Debug, Serialize)]
pub struct AblationTable {
    pub dataset: String,
    pub seg_len: usize,
    pub budget: usize,
    pub initial: usize,
    pub per_round: usize,
    pub pool: usize,
    pub seeds: Vec<u64>,
    /// `{algo} {steps} steps in {env}` when policies were scored.
    pub policy: Option<String>,
    pub normalized: bool,
    pub rows: Vec<AblationRow>,
}

/// What the ablation reports as it goes (one line per finished seed of a selection).
pub type Progress<'a> = &'a mut dyn FnMut(Selection, &AblationRun);

/// A seed for one use within a seed's run, so that every draw is reproducible on its own.
fn mix(seed: u64, what: u64) -> u64 {
    seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ what.wrapping_mul(0xBF58_476D_1CE4_E5B9)
}

/// `n` random pairs, or as many as the dataset has.
fn draw(spans: &[EpisodeSpan], h: i64, n: usize, seed: u64) -> anyhow::Result<Vec<(i64, i64)>> {
    match RandomSampler.sample(spans, h, n as u64, seed) {
        Err(SamplerError::TooFewPairs { available, .. }) => {
            Ok(RandomSampler.sample(spans, h, available, seed)?)
        }
        other => Ok(other?),
    }
}

fn key((a, b): (i64, i64)) -> (i64, i64) {
    (a.min(b), a.max(b))
}

struct Context<'a> {
    raw: &'a RawDataset,
    steps: &'a Steps,
    spec: &'a AblationSpec,
    spans: Vec<EpisodeSpan>,
    truth: Vec<(i64, i64)>,
    dev: &'a Device,
}

impl Context<'_> {
    fn segment_return(&self, start: i64) -> f64 {
        let s = start as usize;
        self.raw.rewards[s..s + self.spec.seg_len]
            .iter()
            .map(|&r| f64::from(r))
            .sum()
    }

    /// The scripted teacher's answers for `pairs`.
    fn labels(&self, pairs: &[(i64, i64)]) -> Vec<LabelSpec> {
        pairs
            .iter()
            .map(|&(a, b)| LabelSpec {
                start_0: a,
                start_1: Some(b),
                value: crate::teacher::compare(
                    self.segment_return(a),
                    self.segment_return(b),
                    self.spec.threshold,
                ),
            })
            .collect()
    }

    fn train(
        &self,
        pairs: &[(i64, i64)],
        seed: u64,
    ) -> anyhow::Result<crate::reward::train::Trained> {
        let labels = self.labels(pairs);
        let set = sets::training_set(
            app::wire::FeedbackType::Comparative,
            &Default::default(),
            self.steps.clone(),
            self.spec.seg_len,
            &labels,
        )
        .map_err(anyhow::Error::msg)?;
        let mut overrides = self.spec.reward_settings.clone();
        if let Some(o) = overrides.as_object_mut() {
            o.insert("seed".into(), seed.into());
            // A fixed budget: every label trains the model.
            o.insert("val_fraction".into(), 0.0.into());
        }
        let cfg = TrainConfig::with_overrides(ModelKind::Mlp, &overrides)?;
        let never = AtomicBool::new(false);
        Ok(train_cancellable(
            set.as_training(),
            &cfg,
            self.dev,
            &mut |_| ControlFlow::Continue(()),
            &never,
        )?)
    }

    /// One selection's labels for `seed`, from the shared first batch to the budget.
    fn select(
        &self,
        selection: Selection,
        seed: u64,
        initial: &[(i64, i64)],
    ) -> anyhow::Result<(Vec<(i64, i64)>, usize)> {
        let spec = self.spec;
        let h = spec.seg_len as i64;
        let mut pairs = initial.to_vec();
        let mut asked: HashSet<(i64, i64)> = pairs.iter().copied().map(key).collect();
        let mut rounds = 0;
        while pairs.len() < spec.budget {
            rounds += 1;
            let take = spec.per_round.min(spec.budget - pairs.len());
            let pool: Vec<(i64, i64)> = draw(
                &self.spans,
                h,
                spec.pool + pairs.len(),
                mix(seed, rounds as u64),
            )?
            .into_iter()
            .filter(|&p| !asked.contains(&key(p)))
            .take(spec.pool)
            .collect();
            let chosen = match selection.criterion() {
                None => pool.into_iter().take(take).collect(),
                Some(criterion) => {
                    let trained = self.train(&pairs, mix(seed, 1000 + rounds as u64))?;
                    let model = trained
                        .model
                        .as_reward()
                        .ok_or_else(|| anyhow::anyhow!("the round model gives no rewards"))?;
                    let plan = RoundPlan {
                        criterion,
                        pool,
                        take,
                    };
                    sets::select_round(model, self.steps, &plan, spec.seg_len)?
                }
            };
            if chosen.is_empty() {
                // The dataset has no fresh pair left.
                break;
            }
            asked.extend(chosen.iter().copied().map(key));
            pairs.extend(chosen);
        }
        Ok((pairs, rounds))
    }

    fn run_seed(
        &self,
        selection: Selection,
        seed: u64,
        initial: &[(i64, i64)],
    ) -> anyhow::Result<(AblationRun, bool)> {
        let started = std::time::Instant::now();
        let (pairs, rounds) = self.select(selection, seed, initial)?;
        // The final model's seed is the seed's, whatever the selection: only labels differ.
        let trained = self.train(&pairs, mix(seed, 2000))?;
        let model = trained
            .model
            .as_reward()
            .ok_or_else(|| anyhow::anyhow!("the final model gives no rewards"))?;
        let learned = sets::predict_raw(model, self.raw)?;
        let accuracy =
            sets::pair_agreement(&self.raw.rewards, &learned, &self.truth, self.spec.seg_len);
        let (score, normalized) = match &self.spec.policy {
            Some(p) => {
                let label = format!("ablation-{}", selection.name());
                let r = score_policy(
                    self.raw,
                    &learned,
                    p,
                    &self.spec.dataset,
                    seed,
                    &label,
                    self.dev,
                )?;
                (Some(r.score), r.normalized)
            }
            None => (None, false),
        };
        Ok((
            AblationRun {
                seed,
                labels: pairs.len(),
                rounds,
                accuracy,
                pearson: pearson(&self.raw.rewards, &learned),
                score,
                seconds: started.elapsed().as_secs_f64(),
                pairs,
            },
            normalized,
        ))
    }
}

fn check(spec: &AblationSpec) -> anyhow::Result<()> {
    if spec.seeds.is_empty() {
        anyhow::bail!("no seeds");
    }
    if spec.selections.is_empty() {
        anyhow::bail!("no samplers to compare");
    }
    if spec.seg_len == 0 {
        anyhow::bail!("the segment length must be above 0");
    }
    if spec.initial == 0 || spec.initial > spec.budget {
        anyhow::bail!(
            "the first batch ({}) must be from 1 to the budget ({})",
            spec.initial,
            spec.budget
        );
    }
    if spec.per_round == 0 || spec.pool < spec.per_round {
        anyhow::bail!(
            "each round needs at least 1 query and a pool at least that large (per round {}, \
             pool {})",
            spec.per_round,
            spec.pool
        );
    }
    Ok(())
}

/// Runs the ablation on `raw` (blocking: call it off the async executor).
pub fn run(
    raw: &RawDataset,
    spec: &AblationSpec,
    dev: &Device,
    progress: Progress,
) -> anyhow::Result<AblationTable> {
    check(spec)?;
    let Observations::Vector { .. } = &raw.observations else {
        anyhow::bail!(
            "{}: image observations: policies need vectors",
            spec.dataset
        );
    };
    let has_truth = raw.rewards.iter().any(|&r| r != raw.rewards[0]);
    if !has_truth {
        anyhow::bail!(
            "{}: every reward is the same, so the teacher has nothing to go by",
            spec.dataset
        );
    }
    let (steps, _) = sets::steps_from_raw(raw.clone()).map_err(anyhow::Error::msg)?;
    let spans = crate::sampler::raw_spans(raw);
    let h = spec.seg_len as i64;
    let cx = Context {
        raw,
        steps: &steps,
        spec,
        truth: sets::truth_pairs(&spans, h),
        spans,
        dev,
    };
    let mut normalized = true;
    let mut rows: Vec<AblationRow> = Vec::new();
    let initial: Vec<Vec<(i64, i64)>> = spec
        .seeds
        .iter()
        .map(|&seed| draw(&cx.spans, h, spec.initial, mix(seed, 0)))
        .collect::<anyhow::Result<_>>()?;
    for &selection in &spec.selections {
        let mut runs = Vec::new();
        for (&seed, first) in spec.seeds.iter().zip(&initial) {
            let (r, norm) = cx.run_seed(selection, seed, first)?;
            normalized &= norm;
            progress(selection, &r);
            runs.push(r);
        }
        rows.push(row(selection, runs));
    }
    if let Some(random) = rows.iter().position(|r| r.selection == Selection::Random) {
        let base = rows[random].runs.clone();
        for r in rows.iter_mut().filter(|r| r.selection != Selection::Random) {
            r.versus_random = Some(versus(&r.runs, &base));
        }
    }
    Ok(AblationTable {
        dataset: spec.dataset.clone(),
        seg_len: spec.seg_len,
        budget: spec.budget,
        initial: spec.initial,
        per_round: spec.per_round,
        pool: spec.pool,
        seeds: spec.seeds.clone(),
        policy: spec
            .policy
            .as_ref()
            .map(|p| format!("{} {} steps in {}", p.algo.name(), p.steps, p.env)),
        normalized: normalized && spec.policy.is_some(),
        rows,
    })
}

/// The interval of one figure over runs; none when a run lacks it.
fn interval(runs: &[AblationRun], f: impl Fn(&AblationRun) -> Option<f64>) -> Option<Interval> {
    let v: Option<Vec<f64>> = runs.iter().map(f).collect();
    v.filter(|v| !v.is_empty()).map(|v| Interval::of(&v))
}

fn row(selection: Selection, runs: Vec<AblationRun>) -> AblationRow {
    AblationRow {
        selection,
        accuracy: interval(&runs, |r| r.accuracy),
        pearson: interval(&runs, |r| r.pearson),
        score: interval(&runs, |r| r.score),
        versus_random: None,
        runs,
    }
}

/// Per-seed differences `runs − base` (the runs are in the same seed order).
fn versus(runs: &[AblationRun], base: &[AblationRun]) -> VersusRandom {
    let diff = |f: &dyn Fn(&AblationRun) -> Option<f64>| -> Option<Interval> {
        let d: Option<Vec<f64>> = runs
            .iter()
            .zip(base)
            .map(|(a, b)| Some(f(a)? - f(b)?))
            .collect();
        d.filter(|d| !d.is_empty()).map(|d| Interval::of(&d))
    };
    VersusRandom {
        accuracy: diff(&|r| r.accuracy),
        pearson: diff(&|r| r.pearson),
        score: diff(&|r| r.score),
    }
}

fn show(i: &Option<Interval>, digits: usize, signed: bool) -> String {
    match i {
        None => "-".into(),
        Some(i) if i.n < 2 => format!("{:.digits$}", i.mean),
        Some(i) if signed => format!(
            "{:+.digits$} [{:+.digits$}, {:+.digits$}]",
            i.mean, i.low, i.high
        ),
        Some(i) => format!(
            "{:.digits$} [{:.digits$}, {:.digits$}]",
            i.mean, i.low, i.high
        ),
    }
}

/// What the paired interval says, in words.
fn verdict(i: &Option<Interval>) -> &'static str {
    match i {
        Some(i) if i.n >= 2 => match i.sign() {
            1 => "better than random",
            -1 => "worse than random",
            _ => "no clear difference",
        },
        _ => "too few seeds to tell",
    }
}

impl AblationTable {
    pub fn text(&self) -> String {
        let score_name = if self.normalized { "score" } else { "return" };
        let mut out = format!(
            "{} · comparative pairs of {} steps · {} labels ({} first, {} per round from {} \
             candidates) · {} seed{}{} · mean [95% CI]\n",
            self.dataset,
            self.seg_len,
            self.budget,
            self.initial,
            self.per_round,
            self.pool,
            self.seeds.len(),
            if self.seeds.len() == 1 { "" } else { "s" },
            self.policy
                .as_ref()
                .map(|p| format!(" · {p}"))
                .unwrap_or_default(),
        );
        let table = |rows: Vec<[String; 4]>| -> String {
            let mut w = [0usize; 4];
            for r in &rows {
                for (k, c) in r.iter().enumerate() {
                    w[k] = w[k].max(c.chars().count());
                }
            }
            rows.iter()
                .map(|r| {
                    format!(
                        "{:<a$}  {:>b$}  {:>c$}  {:>d$}\n",
                        r[0],
                        r[1],
                        r[2],
                        r[3],
                        a = w[0],
                        b = w[1],
                        c = w[2],
                        d = w[3]
                    )
                })
                .collect()
        };
        let mut rows = vec![[
            "sampler".to_string(),
            "pair accuracy".into(),
            "reward r".into(),
            score_name.into(),
        ]];
        for r in &self.rows {
            rows.push([
                r.selection.name().into(),
                show(&r.accuracy, 3, false),
                show(&r.pearson, 3, false),
                show(&r.score, 1, false),
            ]);
        }
        out.push_str(&table(rows));
        let active: Vec<&AblationRow> = self
            .rows
            .iter()
            .filter(|r| r.versus_random.is_some())
            .collect();
        if !active.is_empty() {
            out.push_str("\nminus random, paired by seed:\n");
            let mut rows = vec![[
                "sampler".to_string(),
                "pair accuracy".into(),
                "reward r".into(),
                score_name.into(),
            ]];
            let mut words = Vec::new();
            for r in active {
                let v = r.versus_random.as_ref().expect("filtered");
                rows.push([
                    r.selection.name().into(),
                    show(&v.accuracy, 3, true),
                    show(&v.pearson, 3, true),
                    show(&v.score, 1, true),
                ]);
                let score = if v.score.is_some() {
                    format!("; policy {}", verdict(&v.score))
                } else {
                    String::new()
                };
                words.push(format!(
                    "{}: reward accuracy {}{score}\n",
                    r.selection.name(),
                    verdict(&v.accuracy)
                ));
            }
            out.push_str(&table(rows));
            out.push_str(&words.concat());
        }
        out
    }

    /// One row per sampler: mean and interval bounds of each figure.
    pub fn csv(&self) -> String {
        let mut out = String::from(
            "sampler,accuracy,accuracy_low,accuracy_high,pearson,pearson_low,pearson_high,\
             score,score_low,score_high,seeds\n",
        );
        let cells = |i: &Option<Interval>| match i {
            Some(i) => format!("{:.6},{:.6},{:.6}", i.mean, i.low, i.high),
            None => ",,".into(),
        };
        for r in &self.rows {
            out.push_str(&format!(
                "{},{},{},{},{}\n",
                r.selection.name(),
                cells(&r.accuracy),
                cells(&r.pearson),
                cells(&r.score),
                r.runs.len()
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_use_students_t() {
        // Mean 3, sample std √(14/3), n 4: half-width t(3) · s / 2.
        let i = Interval::of(&[1.0, 2.0, 3.0, 6.0]);
        let half = 3.182 * (14.0f64 / 3.0).sqrt() / 2.0;
        assert!((i.mean - 3.0).abs() < 1e-12);
        assert!((i.low - (3.0 - half)).abs() < 1e-9 && (i.high - (3.0 + half)).abs() < 1e-9);
        // The interval reaches below zero (3 − 3.44), so it cannot tell the sign.
        assert_eq!(i.sign(), 0);
        assert_eq!(Interval::of(&[4.0, 5.0, 6.0]).sign(), 1);
        assert_eq!(Interval::of(&[-3.0, -2.0, -2.5]).sign(), -1);
        // One value: no interval.
        let one = Interval::of(&[2.0]);
        assert!(one.low.is_nan() && one.high.is_nan());
        // Beyond the table: within 1e-3 of the tabled 2.000 (60), 1.980 (120), 1.962 (1000).
        for (df, t) in [(60, 2.000), (120, 1.980), (1000, 1.962)] {
            assert!((t_975(df) - t).abs() < 1e-3, "t({df}) = {}", t_975(df));
        }
        assert!(t_975(31) < t_975(30));
    }

    #[test]
    fn selections_parse_by_name() {
        for s in [
            Selection::Random,
            Selection::Disagreement,
            Selection::Entropy,
        ] {
            assert_eq!(Selection::parse(s.name()), Some(s));
        }
        assert_eq!(Selection::parse("schedule"), None);
    }
}
