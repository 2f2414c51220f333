//! The gold rules, as pure functions: how right an answer is against the expert's, where an
//! annotator stands on the gold set (qualified, flagged, paused), and which of their queries are
//! gold. The store gathers the answers; these decide.
//!
//! Gold is the paper's ex-ante filter, so it is built to resist a paid crowd that games it:
//! positions are keyed draws from a per-project secret (no rule such as "every 10th" to spot),
//! a skipped gold query scores as missed (skipping cannot dodge it), and an annotator's ordinary
//! labels count only once they have answered `min_gold` gold queries.

use app::wire::{FeedbackType, QualitySettings};
use hmac::{Hmac, Mac};
use serde_json::Value;
use sha2::Sha256;

/// How right `answer` is against `gold`, in `0..=1`: categorical types compare categories
/// (ties are a category of their own, so "equal" is right only where the expert said equal;
/// attribute labels score the share of attributes right); key points and boxes score the F1 of
/// matches (a key step within 2 steps; a box of the same frame and class with IoU ≥ 0.5).
pub fn score(kind: FeedbackType, answer: &Value, gold: &Value) -> Option<f64> {
    match kind {
        FeedbackType::Comparative | FeedbackType::Attribute | FeedbackType::Evaluative => {
            let (a, g) = (
                super::categories(kind, answer)?,
                super::categories(kind, gold)?,
            );
            if a.len() != g.len() || g.is_empty() {
                return None;
            }
            Some(a.iter().zip(&g).filter(|(x, y)| x == y).count() as f64 / g.len() as f64)
        }
        FeedbackType::Keypoint => {
            let steps = |v: &Value| -> Option<Vec<i64>> {
                v.as_array()?.iter().map(Value::as_i64).collect()
            };
            let (a, g) = (steps(answer)?, steps(gold)?);
            Some(f1(a.len(), g.len(), |used| {
                let mut used_g = vec![false; g.len()];
                let mut hits = 0;
                for x in &a {
                    if let Some(j) = (0..g.len()).find(|&j| !used_g[j] && (g[j] - x).abs() <= 2) {
                        used_g[j] = true;
                        hits += 1;
                    }
                }
                *used = hits;
            }))
        }
        FeedbackType::Visual => {
            let boxes = |v: &Value| -> Option<Vec<(i64, String, [f64; 4])>> {
                v.as_array()?
                    .iter()
                    .map(|b| {
                        let r = b.get("box")?.as_array()?;
                        let c = |i: usize| r.get(i).and_then(Value::as_f64);
                        Some((
                            b.get("t")?.as_i64()?,
                            b.get("class")?.as_str()?.to_owned(),
                            [c(0)?, c(1)?, c(2)?, c(3)?],
                        ))
                    })
                    .collect()
            };
            let (a, g) = (boxes(answer)?, boxes(gold)?);
            Some(f1(a.len(), g.len(), |used| {
                let mut used_g = vec![false; g.len()];
                let mut hits = 0;
                for (t, c, b) in &a {
                    if let Some(j) = (0..g.len()).find(|&j| {
                        !used_g[j] && g[j].0 == *t && g[j].1 == *c && iou(b, &g[j].2) >= 0.5
                    }) {
                        used_g[j] = true;
                        hits += 1;
                    }
                }
                *used = hits;
            }))
        }
    }
}

fn f1(answered: usize, expected: usize, count_hits: impl FnOnce(&mut usize)) -> f64 {
    if answered == 0 && expected == 0 {
        return 1.0;
    }
    let mut hits = 0;
    count_hits(&mut hits);
    2.0 * hits as f64 / (answered + expected) as f64
}

fn iou(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
    let inter = w * h;
    let union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter;
    if union > 0.0 { inter / union } else { 0.0 }
}

/// An annotator's record on a project's gold set.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Record {
    /// Gold queries answered or skipped (a skip scores 0).
    pub answered: usize,
    /// Sum of the answers' scores.
    pub correct: f64,
}

impl Record {
    pub fn add(&mut self, score: f64) {
        self.answered += 1;
        self.correct += score;
    }

    pub fn accuracy(&self) -> Option<f64> {
        (self.answered > 0).then(|| self.correct / self.answered as f64)
    }
}

/// What a [`Record`] means under a project's settings with `gold_queries` gold queries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Standing {
    pub record: Record,
    /// Has answered the gold a verdict needs: `min_gold`, or all of it where there is less.
    pub qualified: bool,
    /// Qualified and below the accuracy threshold: no more ordinary queries, labels left out.
    pub flagged: bool,
    /// Flagged in a project that pauses: no queries at all.
    pub paused: bool,
    /// Gold queries the project has (none: no gold turn can find any).
    pub gold_queries: usize,
}

impl Standing {
    pub fn of(record: Record, settings: &QualitySettings, gold_queries: usize) -> Self {
        // Without gold turns (`gold_rate` 0) gold comes only once the rest is done, so it
        // cannot be a condition for labels to count; it still judges whoever answers it.
        let needed = if settings.gold_rate > 0.0 {
            (settings.min_gold as usize).min(gold_queries)
        } else {
            0
        };
        let qualified = record.answered >= needed;
        let flagged = qualified
            && record
                .accuracy()
                .is_some_and(|a| a < settings.accuracy_threshold);
        Standing {
            record,
            qualified,
            flagged,
            paused: flagged && settings.pause_below,
            gold_queries,
        }
    }

    /// Whether the annotator's ordinary labels count: toward overlap, exports and training.
    pub fn counts(&self) -> bool {
        self.qualified && !self.flagged
    }
}

/// Whether an annotator's `n`-th query (`n` = queries they answered or skipped so far) is gold.
/// A keyed draw (HMAC-SHA256 of project, user and `n` under the project's secret), so nobody
/// without the secret can tell gold from position, and asking again gives the same answer.
/// Until an annotator has qualified, gold comes at least every other query on average: their
/// ordinary labels count only from then on, so the sooner the better. A zero rate never draws
/// gold (it then fills in when the rest is done).
pub fn gold_turn(
    secret: &str,
    project_id: i32,
    user_id: i32,
    n: u64,
    settings: &QualitySettings,
    qualified: bool,
) -> bool {
    if settings.gold_rate <= 0.0 {
        return false;
    }
    let rate = if qualified {
        settings.gold_rate
    } else {
        settings.gold_rate.max(QUALIFYING_GOLD_RATE)
    };
    let Ok(mut mac) = Hmac::<Sha256>::new_from_slice(secret.as_bytes()) else {
        return false;
    };
    mac.update(b"unirlhf gold turn\0");
    mac.update(&project_id.to_le_bytes());
    mac.update(&user_id.to_le_bytes());
    mac.update(&n.to_le_bytes());
    let bytes = mac.finalize().into_bytes();
    let mut head = [0u8; 8];
    head.copy_from_slice(&bytes[..8]);
    // 53 bits: an exact uniform draw in [0, 1).
    let u = (u64::from_le_bytes(head) >> 11) as f64 / (1u64 << 53) as f64;
    u < rate
}

/// A new project's gold secret: derived from `key` and the project's (unique) name when a key
/// is configured, so that runs repeat exactly; else 256 random bits.
pub fn project_secret(key: Option<&str>, project_name: &str) -> String {
    match key.and_then(|k| Hmac::<Sha256>::new_from_slice(k.as_bytes()).ok()) {
        Some(mut mac) => {
            mac.update(b"unirlhf project gold secret\0");
            mac.update(project_name.as_bytes());
            hex::encode(mac.finalize().into_bytes())
        }
        None => crate::auth::token::generate(),
    }
}

/// The gold rate while an annotator is still qualifying.
pub const QUALIFYING_GOLD_RATE: f64 = 0.5;

#[cfg(test)]
mod tests {
    use super::*;
    use app::wire::QualitySettings;
    use serde_json::json;

    #[test]
    fn scores_handle_ties_attributes_keys_and_boxes() {
        let c = FeedbackType::Comparative;
        assert_eq!(score(c, &json!([1, 0]), &json!([1, 0])), Some(1.0));
        assert_eq!(
            score(c, &json!([0.5, 0.5]), &json!([1, 0])),
            Some(0.0),
            "a tie is not a side"
        );
        assert_eq!(score(c, &json!([0.5, 0.5]), &json!([0.5, 0.5])), Some(1.0));
        let a = FeedbackType::Attribute;
        assert_eq!(
            score(a, &json!([[1, 0], [0, 1]]), &json!([[1, 0], [1, 0]])),
            Some(0.5)
        );
        assert_eq!(
            score(FeedbackType::Evaluative, &json!(2), &json!(1)),
            Some(0.0)
        );
        let k = FeedbackType::Keypoint;
        assert_eq!(score(k, &json!([3, 20]), &json!([4, 40])), Some(0.5));
        assert_eq!(score(k, &json!([]), &json!([])), Some(1.0));
        let v = FeedbackType::Visual;
        let b =
            |x0: f64, class: &str| json!({"t": 1, "class": class, "box": [x0, 0.0, x0 + 4.0, 4.0]});
        assert_eq!(
            score(v, &json!([b(0.0, "a")]), &json!([b(0.5, "a")])),
            Some(1.0)
        );
        assert_eq!(
            score(v, &json!([b(0.0, "a")]), &json!([b(3.0, "a")])),
            Some(0.0)
        );
        assert_eq!(
            score(v, &json!([b(0.0, "b")]), &json!([b(0.0, "a")])),
            Some(0.0)
        );
    }

    fn settings(min_gold: u32, threshold: f64, pause: bool) -> QualitySettings {
        QualitySettings {
            gold_rate: 0.1,
            accuracy_threshold: threshold,
            min_gold,
            pause_below: pause,
        }
    }

    #[test]
    fn standing_needs_min_gold_then_judges() {
        let s = settings(3, 0.7, false);
        let mut r = Record::default();
        r.add(1.0);
        r.add(0.0);
        let st = Standing::of(r, &s, 10);
        assert!(
            !st.qualified && !st.flagged && !st.counts(),
            "2 of 3 gold answered"
        );
        r.add(0.0);
        let st = Standing::of(r, &s, 10);
        assert!(st.qualified && st.flagged && !st.paused && !st.counts());
        assert!(Standing::of(r, &settings(3, 0.7, true), 10).paused);
        let mut good = Record::default();
        (0..3).for_each(|_| good.add(1.0));
        assert!(Standing::of(good, &s, 10).counts());
        // Fewer gold queries than min_gold: all of them is enough; no gold at all, nothing is.
        let mut one = Record::default();
        one.add(1.0);
        assert!(Standing::of(one, &s, 1).counts());
        assert!(Standing::of(Record::default(), &s, 0).counts());
        // Without gold turns gold gates nothing, but still judges.
        let no_turns = QualitySettings {
            gold_rate: 0.0,
            ..s.clone()
        };
        assert!(Standing::of(Record::default(), &no_turns, 10).counts());
        assert!(Standing::of(r, &no_turns, 10).flagged);
    }

    #[test]
    fn gold_turns_are_keyed_draws_at_the_rate() {
        let s = QualitySettings {
            gold_rate: 0.2,
            ..settings(3, 0.7, false)
        };
        let turns = |secret: &str, user: i32| -> Vec<bool> {
            (0..2000)
                .map(|n| gold_turn(secret, 1, user, n, &s, true))
                .collect()
        };
        let a = turns("secret-a", 7);
        assert_eq!(a, turns("secret-a", 7), "the same draw every time");
        let share = a.iter().filter(|&&g| g).count() as f64 / a.len() as f64;
        assert!((share - 0.2).abs() < 0.03, "share {share}");
        // No period: the gaps between gold turns vary, and another secret or user draws others.
        let gaps: std::collections::HashSet<usize> = a
            .iter()
            .enumerate()
            .filter(|(_, g)| **g)
            .map(|(i, _)| i)
            .collect::<Vec<_>>()
            .windows(2)
            .map(|w| w[1] - w[0])
            .collect();
        assert!(gaps.len() > 5, "gaps {gaps:?}");
        assert_ne!(a, turns("secret-b", 7));
        assert_ne!(a, turns("secret-a", 8));
        // Qualifying annotators meet gold at least half the time; a zero rate never.
        let q = (0..2000)
            .filter(|&n| gold_turn("k", 1, 7, n, &s, false))
            .count();
        assert!((q as f64 / 2000.0 - 0.5).abs() < 0.04, "{q}");
        let none = QualitySettings {
            gold_rate: 0.0,
            ..s
        };
        assert!((0..100).all(|n| !gold_turn("k", 1, 7, n, &none, true)));
        assert!((0..100).all(|n| !gold_turn("k", 1, 7, n, &none, false)));
    }
}
