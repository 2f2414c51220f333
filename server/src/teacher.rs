//! Scripted teachers (the paper's ST labels): answers computed from a dataset's ground-truth
//! rewards instead of a person. Comparative: the segment with the larger return, equal when
//! the returns differ by at most a threshold (the reference uses 10 for MuJoCo locomotion, 0
//! for sparse-reward tasks). Evaluative: the level of the return among quantile cuts of random
//! segments' returns, so every level is used about equally. Keypoint: the steps where the
//! reward rises by more than the threshold (the moment a sparse reward is earned), else the
//! step of the largest reward. A share of answers may be made wrong on purpose (noise).
//!
//! Attribute: one comparison per attribute of what the segments measure (their return, their
//! effort, the mean of an observation dimension, see [`AttributeSignal`]), as the paper's
//! walker attributes (speed, torso height, ...) are measurable quantities of a segment.
//!
//! One teacher serves `unirlhf labels generate` (offline, [`generate`]) and the simulated
//! crowd of `simulate-annotators` (through the REST API).

pub mod generate;

use rand::Rng;
use serde_json::{Value, json};

/// The comparative answer for two returns: the larger wins; equal when they differ by at most
/// `threshold` (0: equal only when they match, to a relative 1e-6).
pub fn compare(return_0: f64, return_1: f64, threshold: f64) -> Value {
    let tie = threshold.max(1e-6 * return_0.abs().max(return_1.abs()).max(1.0));
    if (return_0 - return_1).abs() <= tie {
        json!([0.5, 0.5])
    } else if return_0 > return_1 {
        json!([1, 0])
    } else {
        json!([0, 1])
    }
}

/// The key steps of a segment's `rewards` (offsets from its start): every step whose reward
/// exceeds the previous step's by more than `threshold`, or, when there is none, the first
/// step of the largest reward.
pub fn key_steps(rewards: &[f64], threshold: f64) -> Vec<i64> {
    let rises: Vec<i64> = (1..rewards.len())
        .filter(|&t| rewards[t] - rewards[t - 1] > threshold)
        .map(|t| t as i64)
        .collect();
    if !rises.is_empty() {
        return rises;
    }
    let best = rewards
        .iter()
        .enumerate()
        .fold(None::<(usize, f64)>, |best, (t, &r)| match best {
            Some((_, b)) if b >= r => best,
            _ => Some((t, r)),
        });
    best.map(|(t, _)| vec![t as i64]).unwrap_or_default()
}

/// What an attribute teacher measures on a segment (the larger value has more of it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AttributeSignal {
    /// The sum of the rewards.
    Return,
    /// The mean Euclidean norm of the actions.
    Effort,
    /// The mean of observation dimension `i` (0-based), e.g. a torso height or a velocity.
    Obs(usize),
}

impl std::str::FromStr for AttributeSignal {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "return" => Ok(AttributeSignal::Return),
            "effort" => Ok(AttributeSignal::Effort),
            other => other
                .strip_prefix("obs:")
                .and_then(|i| i.parse().ok())
                .map(AttributeSignal::Obs)
                .ok_or_else(|| {
                    format!(
                        "unknown attribute `{other}`: `return`, `effort` or `obs:I` (the mean \
                         of observation dimension I)"
                    )
                }),
        }
    }
}

impl std::fmt::Display for AttributeSignal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AttributeSignal::Return => f.write_str("return"),
            AttributeSignal::Effort => f.write_str("effort"),
            AttributeSignal::Obs(i) => write!(f, "obs:{i}"),
        }
    }
}

/// A dataset's per-step arrays as a teacher reads them (row-major; `obs_dim` 0 for images).
#[derive(Clone, Debug, Default)]
pub struct StepData {
    pub rewards: Vec<f32>,
    pub obs: Vec<f32>,
    pub obs_dim: usize,
    pub actions: Vec<f32>,
    pub act_dim: usize,
}

impl StepData {
    /// The value of `signal` on the segment `[start, start + len)`.
    pub fn measure(
        &self,
        signal: AttributeSignal,
        start: usize,
        len: usize,
    ) -> Result<f64, String> {
        let steps = start..start + len;
        let mean = |v: f64| v / len.max(1) as f64;
        Ok(match signal {
            AttributeSignal::Return => steps.map(|t| f64::from(self.rewards[t])).sum(),
            AttributeSignal::Effort => {
                let ad = self.act_dim;
                if ad == 0 {
                    return Err("the dataset has no actions to measure the effort of".into());
                }
                mean(
                    steps
                        .map(|t| {
                            let a = &self.actions[t * ad..(t + 1) * ad];
                            a.iter().map(|&x| f64::from(x).powi(2)).sum::<f64>().sqrt()
                        })
                        .sum(),
                )
            }
            AttributeSignal::Obs(i) => {
                let d = self.obs_dim;
                if i >= d {
                    return Err(format!(
                        "attribute obs:{i}: the observations have {d} dimensions{}",
                        if d == 0 { " (images)" } else { "" }
                    ));
                }
                mean(steps.map(|t| f64::from(self.obs[t * d + i])).sum())
            }
        })
    }
}

/// How a scripted teacher answers.
#[derive(Clone, Debug, PartialEq)]
pub enum Teacher {
    /// Comparative: the larger return ([`compare`]).
    Compare { threshold: f64 },
    /// Evaluative: the level is the number of `cuts` (ascending returns) at or below the
    /// segment's return.
    Rate { cuts: Vec<f64> },
    /// Keypoint: [`key_steps`].
    Keypoints { threshold: f64 },
}

impl Teacher {
    /// Rating cuts that split `returns` into `levels` groups of equal size (quantiles).
    pub fn rate_by_quantiles(mut returns: Vec<f64>, levels: usize) -> Teacher {
        returns.sort_by(f64::total_cmp);
        let n = returns.len();
        let cuts = (1..levels)
            .filter_map(|k| {
                returns
                    .get((k * n / levels).min(n.saturating_sub(1)))
                    .copied()
            })
            .collect();
        Teacher::Rate { cuts }
    }

    fn levels(&self) -> usize {
        match self {
            Teacher::Rate { cuts } => cuts.len() + 1,
            _ => 0,
        }
    }

    /// The true answer for the per-step rewards of the query's segments, or `None` when the
    /// query shows a different number of segments than this feedback type has.
    pub fn truth(&self, rewards: &[&[f64]]) -> Option<Value> {
        let ret = |r: &[f64]| r.iter().sum::<f64>();
        match (self, rewards) {
            (Teacher::Compare { threshold }, [a, b]) => Some(compare(ret(a), ret(b), *threshold)),
            (Teacher::Rate { cuts }, [r]) => {
                let r = ret(r);
                Some(json!(cuts.iter().filter(|&&c| c <= r).count()))
            }
            (Teacher::Keypoints { threshold }, [r]) => Some(json!(key_steps(r, *threshold))),
            _ => None,
        }
    }

    /// A wrong answer instead of `truth`: the other side (a tie stays a tie), another level,
    /// or another step (of a segment of `length` steps).
    pub fn wrong(&self, truth: Value, length: i64, rng: &mut impl Rng) -> Value {
        match self {
            Teacher::Compare { .. } => json!([truth[1], truth[0]]),
            Teacher::Rate { .. } => {
                let n = self.levels();
                let t = truth.as_u64().unwrap_or(0) as usize;
                if n < 2 {
                    return truth;
                }
                let other = rng.gen_range(0..n - 1);
                json!(if other >= t { other + 1 } else { other })
            }
            Teacher::Keypoints { .. } => {
                if length < 2 {
                    return truth;
                }
                let first = truth[0].as_i64().unwrap_or(0);
                let other = rng.gen_range(0..length - 1);
                json!([if other >= first { other + 1 } else { other }])
            }
        }
    }

    /// Whether an answer is a tie (comparative only).
    pub fn is_tie(answer: &Value) -> bool {
        answer[0].as_f64() == Some(0.5) && answer[1].as_f64() == Some(0.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn teachers_answer_by_return_within_the_threshold() {
        assert_eq!(compare(-1.0, -2.0, 0.0), json!([1, 0]));
        assert_eq!(compare(0.5, 3.0, 0.0), json!([0, 1]));
        assert_eq!(compare(2.0, 2.0, 0.0), json!([0.5, 0.5]));
        assert_eq!(compare(100.0, 109.5, 10.0), json!([0.5, 0.5]));
        assert_eq!(compare(100.0, 110.0, 10.0), json!([0.5, 0.5]));
        assert_eq!(compare(100.0, 110.5, 10.0), json!([0, 1]));
        let t = Teacher::Compare { threshold: 10.0 };
        assert_eq!(t.truth(&[&[50.0, 60.0], &[1.0]]), Some(json!([1, 0])));
        assert_eq!(t.truth(&[&[1.0]]), None, "a comparison shows two segments");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        assert_eq!(t.wrong(json!([1, 0]), 10, &mut rng), json!([0, 1]));
        assert_eq!(t.wrong(json!([0.5, 0.5]), 10, &mut rng), json!([0.5, 0.5]));
    }

    #[test]
    fn raters_use_every_level_about_equally() {
        let t = Teacher::rate_by_quantiles((0..300).map(f64::from).collect(), 3);
        assert_eq!(
            t,
            Teacher::Rate {
                cuts: vec![100.0, 200.0]
            }
        );
        let counts = (0..300).fold([0; 3], |mut c, r| {
            c[t.truth(&[&[f64::from(r)]]).unwrap().as_u64().unwrap() as usize] += 1;
            c
        });
        assert_eq!(counts, [100, 100, 100]);
        assert_eq!(t.truth(&[&[-5.0]]), Some(json!(0)));
        assert_eq!(t.truth(&[&[1e9]]), Some(json!(2)));
        assert_eq!(
            t.truth(&[&[1.0], &[2.0]]),
            None,
            "a rating shows one segment"
        );
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for truth in 0..3u64 {
            for _ in 0..20 {
                let w = t.wrong(json!(truth), 10, &mut rng).as_u64().unwrap();
                assert!(w < 3 && w != truth);
            }
        }
    }

    #[test]
    fn key_steps_are_where_a_sparse_reward_is_earned() {
        assert_eq!(key_steps(&[0.0, 0.0, 1.0, 1.0, 0.0, 1.0], 0.5), vec![2, 5]);
        assert_eq!(
            key_steps(&[0.1, 0.3, 0.2], 0.5),
            vec![1],
            "no rise: the best step"
        );
        assert_eq!(key_steps(&[0.0, 0.0], 0.0), vec![0]);
        let t = Teacher::Keypoints { threshold: 0.5 };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20 {
            let w = t.wrong(json!([2]), 5, &mut rng);
            let s = w[0].as_i64().unwrap();
            assert!((0..5).contains(&s) && s != 2);
        }
    }
}
