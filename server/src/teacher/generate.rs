//! `unirlhf labels generate`: a scripted teacher's label set for a dataset, written as JSONL
//! (the import format, raw positions), so a researcher gets the paper's ST labels without a
//! crowd. Segments are drawn like the project samplers draw them: inside one episode, never
//! holding a step D4RL's `qlearning_dataset` drops, so the set also exports to the
//! Clean-Offline-RLHF files unchanged. Pairs are distinct, and so are single segments.

use super::{AttributeSignal, StepData, Teacher, compare};
use crate::dataset::source::{Observations, read_dataset};
use crate::export::jsonl::JsonlLabel;
use crate::sampler::{EpisodeSpan, Sampler, random::RandomSampler};
use crate::store::{datasets, projects};
use anyhow::{Context, anyhow};
use rand::{Rng, SeedableRng};
use std::path::PathBuf;

/// Feedback types a scripted rule exists for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ScriptedFeedback {
    /// The larger return wins, equal within `--threshold`.
    Comparative,
    /// The return's level among `--levels` quantiles of the drawn segments' returns.
    Evaluative,
    /// The steps where the reward rises by more than `--threshold`, else the best step.
    Keypoint,
    /// One comparison per `--attributes` entry: the segment with more of it wins.
    Attribute,
}

#[derive(Clone, Debug, clap::Args)]
pub struct GenerateArgs {
    /// An HDF5/NPZ file, `demo` (the built-in demo data), or the name of a dataset in the
    /// store.
    #[arg(long)]
    pub dataset: String,
    #[arg(long, value_enum, default_value_t = ScriptedFeedback::Comparative)]
    pub feedback: ScriptedFeedback,
    /// Labels to make.
    #[arg(long)]
    pub num: u64,
    /// Segment length in steps.
    #[arg(long)]
    pub length: i64,
    /// Comparative: returns this close are equal (the reference: 10 for MuJoCo locomotion, 0
    /// for sparse rewards); keypoint: the smallest reward rise that marks a step.
    #[arg(long, default_value_t = 0.0)]
    pub threshold: f64,
    /// Share of answers made wrong on purpose (comparative: the other side, a tie stays a tie;
    /// evaluative: another level; keypoint: another step).
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Evaluative: rating levels.
    #[arg(long, default_value_t = 3)]
    pub levels: usize,
    /// Attribute: what each attribute measures, comma-separated: `return` (the sum of the
    /// rewards; `--threshold` applies to it), `effort` (the mean action norm) or `obs:I` (the
    /// mean of observation dimension I).
    #[arg(long, value_delimiter = ',', default_value = "return,effort")]
    pub attributes: Vec<AttributeSignal>,
    /// The annotator name written on every line.
    #[arg(long, default_value = "scripted-teacher")]
    pub annotator: String,
    /// The JSONL file to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// What the teacher answered.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    pub lines: Vec<JsonlLabel>,
    /// Comparative answers that are ties.
    pub ties: usize,
    /// Answers made wrong on purpose.
    pub flipped: usize,
}

/// The settings of one generation, without the I/O.
#[derive(Debug, Clone)]
pub struct Plan {
    pub feedback: ScriptedFeedback,
    pub num: u64,
    pub length: i64,
    pub threshold: f64,
    pub noise: f64,
    pub seed: u64,
    pub levels: usize,
    pub attributes: Vec<AttributeSignal>,
    pub annotator: String,
}

/// Labels `plan.num` segments (or pairs) drawn from `spans` by the data's rewards (and, for
/// attributes, what the attributes measure).
pub fn generate(data: &StepData, spans: &[EpisodeSpan], plan: &Plan) -> Result<Generated, String> {
    let rewards = &data.rewards[..];
    if !(0.0..=1.0).contains(&plan.noise) {
        return Err(format!(
            "--noise {} is not a share between 0 and 1",
            plan.noise
        ));
    }
    if plan.length < 1 {
        return Err("--length must be at least 1".into());
    }
    if plan.feedback == ScriptedFeedback::Evaluative && plan.levels < 2 {
        return Err("--levels must be at least 2".into());
    }
    if plan.feedback == ScriptedFeedback::Attribute && plan.attributes.is_empty() {
        return Err("--attributes: name at least one".into());
    }
    let h = plan.length;
    let segment = |s: i64| -> Vec<f64> {
        rewards[s as usize..(s + h) as usize]
            .iter()
            .map(|&r| f64::from(r))
            .collect()
    };
    let sampler = RandomSampler;
    let pairs = matches!(
        plan.feedback,
        ScriptedFeedback::Comparative | ScriptedFeedback::Attribute
    );
    let starts: Vec<Vec<i64>> = if pairs {
        sampler
            .sample(spans, h, plan.num, plan.seed)
            .map_err(|e| e.to_string())?
            .into_iter()
            .map(|(a, b)| vec![a, b])
            .collect()
    } else {
        sampler
            .sample_single(spans, h, plan.num, plan.seed)
            .map_err(|e| e.to_string())?
            .into_iter()
            .map(|a| vec![a])
            .collect()
    };
    let teacher = match plan.feedback {
        ScriptedFeedback::Comparative => Teacher::Compare {
            threshold: plan.threshold,
        },
        ScriptedFeedback::Keypoint => Teacher::Keypoints {
            threshold: plan.threshold,
        },
        ScriptedFeedback::Evaluative => Teacher::rate_by_quantiles(
            starts.iter().map(|s| segment(s[0]).iter().sum()).collect(),
            plan.levels,
        ),
        // Any teacher: attribute answers are made below.
        ScriptedFeedback::Attribute => Teacher::Compare {
            threshold: plan.threshold,
        },
    };
    let attribute_answer = |s: &[i64], rng: &mut rand_chacha::ChaCha8Rng, wrong: bool| {
        let mut answer = Vec::with_capacity(plan.attributes.len());
        for &signal in &plan.attributes {
            let v0 = data.measure(signal, s[0] as usize, h as usize)?;
            let v1 = data.measure(signal, s[1] as usize, h as usize)?;
            let threshold = if signal == AttributeSignal::Return {
                plan.threshold
            } else {
                0.0
            };
            answer.push(compare(v0, v1, threshold));
        }
        if wrong {
            let i = rng.gen_range(0..answer.len());
            answer[i] = serde_json::json!([answer[i][1], answer[i][0]]);
        }
        Ok::<_, String>(serde_json::Value::Array(answer))
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(plan.seed ^ 0x7eac_4e55);
    let mut out = Generated {
        lines: Vec::with_capacity(starts.len()),
        ties: 0,
        flipped: 0,
    };
    let feedback = match plan.feedback {
        ScriptedFeedback::Comparative => "comparative",
        ScriptedFeedback::Evaluative => "evaluative",
        ScriptedFeedback::Keypoint => "keypoint",
        ScriptedFeedback::Attribute => "attribute",
    };
    for s in starts {
        if plan.feedback == ScriptedFeedback::Attribute {
            let wrong = plan.noise > 0.0 && rng.gen_bool(plan.noise);
            let label = attribute_answer(&s, &mut rng, wrong)?;
            out.flipped += usize::from(wrong);
            out.lines.push(line(feedback, plan, &s, h, label)?);
            continue;
        }
        let shown: Vec<Vec<f64>> = s.iter().map(|&a| segment(a)).collect();
        let views: Vec<&[f64]> = shown.iter().map(Vec::as_slice).collect();
        let truth = teacher
            .truth(&views)
            .ok_or("the teacher got the wrong number of segments")?;
        let wrong = plan.noise > 0.0 && rng.gen_bool(plan.noise);
        let label = if wrong {
            teacher.wrong(truth, h, &mut rng)
        } else {
            truth
        };
        out.flipped += usize::from(wrong);
        out.ties +=
            usize::from(plan.feedback == ScriptedFeedback::Comparative && Teacher::is_tie(&label));
        out.lines.push(line(feedback, plan, &s, h, label)?);
    }
    Ok(out)
}

fn line(
    feedback: &str,
    plan: &Plan,
    s: &[i64],
    h: i64,
    label: serde_json::Value,
) -> Result<JsonlLabel, String> {
    Ok(JsonlLabel {
        feedback: feedback.into(),
        query: None,
        annotator: Some(plan.annotator.clone()),
        start_0: s[0],
        start_1: s.get(1).copied(),
        length: i32::try_from(h).map_err(|_| "--length is too large")?,
        label,
        global_steps: None,
        created_at: None,
    })
}

/// Step arrays and sampling spans of a dataset file or a stored dataset.
async fn load(database_url: &str, key: &str) -> anyhow::Result<(StepData, Vec<EpisodeSpan>)> {
    let path = PathBuf::from(key);
    let builtin = crate::dataset::demo::builtin(key);
    if path.exists() || builtin.is_some() {
        let p = path.clone();
        let raw = match builtin {
            Some(raw) => raw,
            None => tokio::task::spawn_blocking(move || read_dataset(&p))
                .await?
                .map_err(|e| anyhow!("{}: {e}", path.display()))?,
        };
        let spans = crate::sampler::raw_spans(&raw);
        let (obs, obs_dim) = match raw.observations {
            Observations::Vector { data, dim } => (data, dim),
            Observations::Image { .. } => (Vec::new(), 0),
        };
        let data = StepData {
            rewards: raw.rewards,
            obs,
            obs_dim,
            actions: raw.actions,
            act_dim: raw.act_dim,
        };
        return Ok((data, spans));
    }
    let (db, d) = crate::cli_reward::store_dataset(database_url, key).await?;
    let steps = datasets::read_steps(&db, &d, 0, d.num_steps).await?;
    let spans = projects::sampling_spans(&db, &d).await?;
    let layout = datasets::layout(&d);
    let images = datasets::image_shape(&d).is_some();
    let data = StepData {
        rewards: steps.rewards,
        obs: if images {
            Vec::new()
        } else {
            steps.observations
        },
        obs_dim: if images { 0 } else { layout.obs_dim },
        actions: steps.actions,
        act_dim: layout.act_dim,
    };
    Ok((data, spans))
}

/// `unirlhf labels generate`.
pub async fn run(database_url: &str, args: GenerateArgs) -> anyhow::Result<()> {
    let (data, spans) = load(database_url, &args.dataset).await?;
    let plan = Plan {
        feedback: args.feedback,
        num: args.num,
        length: args.length,
        threshold: args.threshold,
        noise: args.noise,
        seed: args.seed,
        levels: args.levels,
        attributes: args.attributes.clone(),
        annotator: args.annotator.clone(),
    };
    let g = generate(&data, &spans, &plan).map_err(|e| anyhow!("{}: {e}", args.dataset))?;
    let mut text = String::new();
    for line in &g.lines {
        text.push_str(&serde_json::to_string(line)?);
        text.push('\n');
    }
    std::fs::write(&args.out, text)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    println!(
        "wrote {} {:?} labels to {} ({} ties, {} made wrong by --noise)",
        g.lines.len(),
        args.feedback,
        args.out.display(),
        g.ties,
        g.flipped
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::segment_fits;
    use serde_json::json;

    fn plan(feedback: ScriptedFeedback, num: u64, threshold: f64, noise: f64) -> Plan {
        Plan {
            feedback,
            num,
            length: 10,
            threshold,
            noise,
            seed: 4,
            levels: 3,
            attributes: vec![AttributeSignal::Return, AttributeSignal::Effort],
            annotator: "st".into(),
        }
    }

    /// Reward = global step, so a segment at `s` returns `10 s + 45`.
    fn data() -> (StepData, Vec<EpisodeSpan>) {
        let rewards = (0..400).map(|i| i as f32).collect();
        let spans = (0..4)
            .map(|e| EpisodeSpan {
                start: e * 100,
                length: 99,
            })
            .collect();
        (rewards_only(rewards), spans)
    }

    fn rewards_only(rewards: Vec<f32>) -> StepData {
        StepData {
            rewards,
            ..StepData::default()
        }
    }

    #[test]
    fn comparisons_follow_the_returns_within_the_threshold() {
        let (rewards, spans) = data();
        let g = generate(
            &rewards,
            &spans,
            &plan(ScriptedFeedback::Comparative, 300, 10.0, 0.0),
        )
        .unwrap();
        assert_eq!(g.lines.len(), 300);
        assert_eq!(g.flipped, 0);
        let mut ties = 0;
        for l in &g.lines {
            let (a, b) = (l.start_0, l.start_1.unwrap());
            assert!(segment_fits(&spans, a, 10) && segment_fits(&spans, b, 10));
            // Returns differ by 10 (b - a): within the threshold only when one step apart.
            let want = match (a - b).abs() {
                0 | 1 => serde_json::json!([0.5, 0.5]),
                _ if a > b => serde_json::json!([1, 0]),
                _ => serde_json::json!([0, 1]),
            };
            ties += usize::from((a - b).abs() <= 1);
            assert_eq!(l.label, want, "{a} vs {b}");
        }
        assert_eq!(g.ties, ties);
    }

    #[test]
    fn noise_flips_about_that_share() {
        let (rewards, spans) = data();
        let clean = generate(
            &rewards,
            &spans,
            &plan(ScriptedFeedback::Comparative, 1000, 0.0, 0.0),
        )
        .unwrap();
        let noisy = generate(
            &rewards,
            &spans,
            &plan(ScriptedFeedback::Comparative, 1000, 0.0, 0.2),
        )
        .unwrap();
        let differ = clean
            .lines
            .iter()
            .zip(&noisy.lines)
            .filter(|(a, b)| a.label != b.label)
            .count();
        assert_eq!(
            differ, noisy.flipped,
            "no ties at threshold 0, so every flip shows"
        );
        assert!((150..250).contains(&differ), "{differ} of 1000");
    }

    #[test]
    fn ratings_use_every_level_and_keypoints_mark_rises() {
        let (rewards, spans) = data();
        let g = generate(
            &rewards,
            &spans,
            &plan(ScriptedFeedback::Evaluative, 300, 0.0, 0.0),
        )
        .unwrap();
        let mut counts = [0; 3];
        for l in &g.lines {
            assert_eq!(l.start_1, None);
            counts[l.label.as_u64().unwrap() as usize] += 1;
        }
        assert!(
            counts.iter().all(|&c| (90..=110).contains(&c)),
            "{counts:?}"
        );
        // Sparse rewards: 1 on every 25th step.
        let sparse: Vec<f32> = (0..400).map(|i| f32::from(i % 25 == 24)).collect();
        let g = generate(
            &rewards_only(sparse),
            &spans,
            &plan(ScriptedFeedback::Keypoint, 50, 0.5, 0.0),
        )
        .unwrap();
        for l in &g.lines {
            let s = l.start_0;
            let marks: Vec<i64> = (1..10).filter(|t| (s + t) % 25 == 24).collect();
            // No rise inside: the best step, the first (all equal, or step 0 is the reward).
            let want = if marks.is_empty() { vec![0] } else { marks };
            assert_eq!(l.label, serde_json::json!(want), "segment at {s}");
        }
    }

    /// Return grows with the start, effort shrinks with it, and observation 0 alternates 0 / 1
    /// so every 10-step segment has the same mean: one comparison per attribute, each as it
    /// measures; noise flips one attribute of an answer.
    #[test]
    fn attributes_compare_what_each_measures() {
        let (mut data, spans) = data();
        data.act_dim = 1;
        data.actions = (0..400).map(|i| 400.0 - i as f32).collect();
        data.obs_dim = 2;
        data.obs = (0..400).flat_map(|i| [(i % 2) as f32, 0.0]).collect();
        let mut p = plan(ScriptedFeedback::Attribute, 200, 0.0, 0.0);
        p.attributes = vec![
            AttributeSignal::Return,
            AttributeSignal::Effort,
            AttributeSignal::Obs(0),
        ];
        let g = generate(&data, &spans, &p).unwrap();
        assert_eq!(g.lines.len(), 200);
        for l in &g.lines {
            assert_eq!(l.feedback, "attribute");
            let (a, b) = (l.start_0, l.start_1.unwrap());
            let later = if a > b { json!([1, 0]) } else { json!([0, 1]) };
            let earlier = json!([later[1], later[0]]);
            assert_eq!(l.label, json!([later, earlier, [0.5, 0.5]]), "{a} vs {b}");
        }
        p.noise = 1.0;
        let noisy = generate(&data, &spans, &p).unwrap();
        assert_eq!(noisy.flipped, 200);
        for (clean, noisy) in g.lines.iter().zip(&noisy.lines) {
            let changed = (0..2).filter(|&i| clean.label[i] != noisy.label[i]).count();
            // A flipped tie stays a tie, so a flip of attribute 3 shows nowhere.
            assert!(changed <= 1, "{:?} vs {:?}", clean.label, noisy.label);
        }
        p.attributes = vec![AttributeSignal::Obs(5)];
        let e = generate(&data, &spans, &p).unwrap_err();
        assert!(e.contains("obs:5") && e.contains("2 dimensions"), "{e}");
        assert_eq!(
            "effort,obs:3"
                .split(',')
                .map(|a| a.parse::<AttributeSignal>().unwrap())
                .collect::<Vec<_>>(),
            [AttributeSignal::Effort, AttributeSignal::Obs(3)]
        );
        assert!(
            "speed"
                .parse::<AttributeSignal>()
                .unwrap_err()
                .contains("obs:I")
        );
    }

    #[test]
    fn impossible_requests_say_why() {
        let (rewards, spans) = data();
        let e = generate(
            &rewards,
            &spans,
            &plan(ScriptedFeedback::Comparative, 10, 0.0, 1.5),
        )
        .unwrap_err();
        assert!(e.contains("--noise"), "{e}");
        let mut p = plan(ScriptedFeedback::Evaluative, 10_000, 0.0, 0.0);
        let e = generate(&rewards, &spans, &p).unwrap_err();
        assert!(e.contains("distinct segments"), "{e}");
        p.length = 200;
        let e = generate(&rewards, &spans, &p).unwrap_err();
        assert!(e.contains("no episode has 200 steps"), "{e}");
    }
}
