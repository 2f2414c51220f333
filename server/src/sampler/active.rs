//! Active query selection (the paper's disagreement and entropy sampling, after PEBBLE, Lee et
//! al. 2021): score candidate pairs by what a reward ensemble predicts about them and keep the
//! best. The ensemble's per-member segment returns come in; which pairs to ask next come out.
//!
//! With member `m`'s predicted returns `R_m(σ0)`, `R_m(σ1)`, the Bradley–Terry preference is
//! `P_m = sigmoid(R_m(σ1) − R_m(σ0))`. *Disagreement* is the variance of `P_m` across members;
//! *entropy* is the binary entropy of the members' mean `P̄`. *Schedule* prefers the newest
//! segments of an online buffer, and *custom* takes a score per candidate from outside.

/// How candidates are ranked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criterion {
    Disagreement,
    Entropy,
}

impl Criterion {
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "disagreement" => Some(Criterion::Disagreement),
            "entropy" => Some(Criterion::Entropy),
            _ => None,
        }
    }
}

fn sigmoid(x: f64) -> f64 {
    if x >= 0.0 {
        1.0 / (1.0 + (-x).exp())
    } else {
        let e = x.exp();
        e / (1.0 + e)
    }
}

/// `P[σ1 ≻ σ0]` per member for one pair; `returns[m] = (R_m(σ0), R_m(σ1))`.
pub fn preferences(returns: &[(f64, f64)]) -> Vec<f64> {
    returns.iter().map(|&(r0, r1)| sigmoid(r1 - r0)).collect()
}

/// The score of one pair under `criterion`; larger is more informative.
pub fn score(criterion: Criterion, returns: &[(f64, f64)]) -> f64 {
    let p = preferences(returns);
    if p.is_empty() {
        return 0.0;
    }
    let n = p.len() as f64;
    let mean = p.iter().sum::<f64>() / n;
    match criterion {
        Criterion::Disagreement => p.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n,
        Criterion::Entropy => {
            let h = |q: f64| if q <= 0.0 { 0.0 } else { -q * q.ln() };
            h(mean) + h(1.0 - mean)
        }
    }
}

/// Indices of the `k` largest scores, best first; equal scores keep their order, and
/// non-finite scores rank last.
pub fn top_k(scores: &[f64], k: usize) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..scores.len()).collect();
    let key = |i: usize| {
        let s = scores[i];
        if s.is_finite() { s } else { f64::NEG_INFINITY }
    };
    idx.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
    idx.truncate(k);
    idx
}

/// The `k` best pairs of a candidate pool. `returns[m][j]` is member `m`'s return of
/// segment `segments[j]`; every start in `pool` must be among `segments`.
///
/// A segment the members dispute makes every pair it is in score high; taking the top `k`
/// blindly would spend a whole round on that one segment. So a round uses each segment once
/// while the pool allows (greedy, best first), and only then repeats one.
pub fn best_pairs(
    criterion: Criterion,
    pool: &[(i64, i64)],
    segments: &[i64],
    returns: &[Vec<f32>],
    k: usize,
) -> Vec<(i64, i64)> {
    let at: std::collections::HashMap<i64, usize> =
        segments.iter().enumerate().map(|(j, &s)| (s, j)).collect();
    let scores: Vec<f64> = pool
        .iter()
        .map(|(a, b)| match (at.get(a), at.get(b)) {
            (Some(&i), Some(&j)) => {
                let r: Vec<(f64, f64)> = returns
                    .iter()
                    .map(|m| (f64::from(m[i]), f64::from(m[j])))
                    .collect();
                score(criterion, &r)
            }
            _ => f64::NAN,
        })
        .collect();
    pick_diverse(pool, &scores, k)
}

/// The `k` best pairs by `scores` (higher first), each segment used once while the pool
/// allows; non-finite scores only fill up what is left.
pub fn pick_diverse(pool: &[(i64, i64)], scores: &[f64], k: usize) -> Vec<(i64, i64)> {
    let ranked = top_k(scores, scores.len());
    let mut used = std::collections::HashSet::new();
    let mut taken = vec![false; pool.len()];
    let mut out = Vec::with_capacity(k.min(pool.len()));
    for &i in &ranked {
        if out.len() == k {
            break;
        }
        let (a, b) = pool[i];
        if scores[i].is_finite() && !used.contains(&a) && !used.contains(&b) {
            used.extend([a, b]);
            taken[i] = true;
            out.push(pool[i]);
        }
    }
    for &i in &ranked {
        if out.len() == k {
            break;
        }
        if !taken[i] {
            taken[i] = true;
            out.push(pool[i]);
        }
    }
    out
}

/// Schedule sampling: candidates ranked by how recent their newer segment is (an online
/// buffer's steps grow with time), so annotators see near on-policy behaviour first.
pub fn schedule_scores(pairs: &[(i64, i64)]) -> Vec<f64> {
    pairs.iter().map(|&(a, b)| a.max(b) as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disagreement_picks_the_pairs_the_members_disagree_on() {
        // Three members; pair 1 splits them (one says strongly σ0, two strongly σ1), pair 0
        // they agree on, pair 2 they all find even.
        let pairs = [
            vec![(0.0, 3.0), (0.0, 3.1), (0.0, 2.9)],
            vec![(4.0, 0.0), (0.0, 4.0), (0.0, 4.0)],
            vec![(1.0, 1.0), (2.0, 2.0), (0.5, 0.5)],
        ];
        let s: Vec<f64> = pairs
            .iter()
            .map(|r| score(Criterion::Disagreement, r))
            .collect();
        assert_eq!(top_k(&s, 1), vec![1]);
        assert!(s[2].abs() < 1e-12, "no disagreement on an even pair: {s:?}");
        assert!(s[1] > 10.0 * s[0], "{s:?}");
    }

    #[test]
    fn entropy_picks_the_pairs_the_model_is_unsure_of() {
        let sure = [(0.0, 6.0), (0.0, 5.0)];
        let unsure = [(1.0, 1.1), (2.0, 1.9)];
        let s = [
            score(Criterion::Entropy, &sure),
            score(Criterion::Entropy, &unsure),
        ];
        assert_eq!(top_k(&s, 2), vec![1, 0]);
        assert!((s[1] - std::f64::consts::LN_2).abs() < 1e-3, "{s:?}");
        // Disagreement and entropy differ: members that disagree strongly average to 0.5.
        let split = [(0.0, 8.0), (8.0, 0.0)];
        assert!(score(Criterion::Entropy, &split) > 0.69);
        assert!(score(Criterion::Disagreement, &split) > 0.24);
    }

    #[test]
    fn preferences_follow_bradley_terry_without_overflow() {
        let p = preferences(&[(0.0, 0.0), (0.0, 1000.0), (1000.0, 0.0)]);
        assert_eq!(p[0], 0.5);
        assert_eq!(p[1], 1.0);
        assert_eq!(p[2], 0.0);
        assert!(p.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn top_k_is_stable_and_puts_nan_last() {
        assert_eq!(top_k(&[1.0, f64::NAN, 3.0, 3.0, 0.5], 4), vec![2, 3, 0, 4]);
        assert_eq!(top_k(&[1.0], 5), vec![0]);
        assert!(top_k(&[], 3).is_empty());
    }

    #[test]
    fn best_pairs_maps_segments_to_their_members_returns() {
        // Two members agree on every segment except 30.
        let segments = [0, 10, 20, 30, 40];
        let returns = vec![
            vec![1.0, 2.0, 3.0, 9.0, 5.0],
            vec![1.0, 2.0, 3.0, -9.0, 5.0],
        ];
        let pool = [(0, 10), (10, 30), (20, 30), (0, 40), (20, 99)];
        let best = best_pairs(Criterion::Disagreement, &pool, &segments, &returns, 2);
        assert_eq!(
            best,
            vec![(10, 30), (0, 40)],
            "the disputed pair first; (20, 30) scores next but repeats segment 30"
        );
        let all = best_pairs(Criterion::Disagreement, &pool, &segments, &returns, 9);
        assert_eq!(
            all,
            vec![(10, 30), (0, 40), (20, 30), (0, 10), (20, 99)],
            "then the rest by score, the unscored pair last"
        );
    }

    #[test]
    fn schedule_prefers_the_newest_segments() {
        let pairs = [(0, 50), (900, 100), (300, 200)];
        assert_eq!(top_k(&schedule_scores(&pairs), 3), vec![1, 2, 0]);
    }

    #[test]
    fn criteria_have_names() {
        assert_eq!(Criterion::parse("entropy"), Some(Criterion::Entropy));
        assert_eq!(
            Criterion::parse("disagreement"),
            Some(Criterion::Disagreement)
        );
        assert_eq!(Criterion::parse("random"), None);
    }
}
