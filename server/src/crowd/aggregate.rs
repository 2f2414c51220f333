//! One answer per query from several annotators' answers: majority vote, and the Dawid–Skene
//! estimate (Dawid & Skene 1979: EM over each annotator's confusion matrix), which weighs a
//! careful annotator above a careless one instead of counting heads.

/// One annotator's answer on one item.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Vote {
    pub item: usize,
    pub worker: usize,
    pub category: usize,
}

/// The category with the most votes; `None` on a tie or no votes.
pub fn majority(counts: &[usize]) -> Option<usize> {
    let max = *counts.iter().max()?;
    if max == 0 {
        return None;
    }
    let mut winners = counts.iter().enumerate().filter(|(_, c)| **c == max);
    let (first, _) = winners.next()?;
    winners.next().is_none().then_some(first)
}

/// The Dawid–Skene fit: per-item category posteriors, per-annotator confusion matrices
/// (`confusion[w][true][answered]`) and the category priors.
#[derive(Clone, Debug)]
pub struct DawidSkene {
    pub posteriors: Vec<Vec<f64>>,
    pub confusion: Vec<Vec<Vec<f64>>>,
    pub priors: Vec<f64>,
}

impl DawidSkene {
    /// The most probable category of `item`.
    pub fn label(&self, item: usize) -> Option<usize> {
        let p = self.posteriors.get(item)?;
        p.iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(c, _)| c)
    }

    /// The chance that annotator `w` answers correctly (prior-weighted diagonal).
    pub fn accuracy(&self, w: usize) -> Option<f64> {
        let m = self.confusion.get(w)?;
        Some(
            self.priors
                .iter()
                .enumerate()
                .map(|(c, p)| p * m[c][c])
                .sum(),
        )
    }
}

/// Fits Dawid–Skene by EM, started from the vote shares (soft majority). A little additive
/// smoothing keeps an annotator with few answers from getting a degenerate matrix.
pub fn dawid_skene(
    votes: &[Vote],
    items: usize,
    workers: usize,
    k: usize,
    iterations: usize,
) -> DawidSkene {
    const SMOOTH: f64 = 0.01;
    let mut t = vec![vec![0.0f64; k]; items];
    for v in votes.iter().filter(|v| v.item < items && v.category < k) {
        t[v.item][v.category] += 1.0;
    }
    for row in &mut t {
        let s: f64 = row.iter().sum();
        if s > 0.0 {
            row.iter_mut().for_each(|x| *x /= s);
        } else {
            row.iter_mut().for_each(|x| *x = 1.0 / k as f64);
        }
    }
    let mut priors = vec![1.0 / k as f64; k];
    let mut confusion = vec![vec![vec![1.0 / k as f64; k]; k]; workers];
    for _ in 0..iterations {
        // M: priors and confusion matrices from the current posteriors.
        priors = (0..k)
            .map(|c| {
                (t.iter().map(|r| r[c]).sum::<f64>() + SMOOTH) / (items as f64 + k as f64 * SMOOTH)
            })
            .collect();
        let mut counts = vec![vec![vec![SMOOTH; k]; k]; workers];
        for v in votes
            .iter()
            .filter(|v| v.item < items && v.worker < workers && v.category < k)
        {
            for c in 0..k {
                counts[v.worker][c][v.category] += t[v.item][c];
            }
        }
        for (w, m) in counts.into_iter().enumerate() {
            confusion[w] = m
                .into_iter()
                .map(|row| {
                    let s: f64 = row.iter().sum();
                    row.into_iter().map(|x| x / s).collect()
                })
                .collect();
        }
        // E: posteriors from the priors and every answer, in log space.
        let mut log_t: Vec<Vec<f64>> = (0..items)
            .map(|_| priors.iter().map(|p| p.ln()).collect())
            .collect();
        for v in votes
            .iter()
            .filter(|v| v.item < items && v.worker < workers && v.category < k)
        {
            for c in 0..k {
                log_t[v.item][c] += confusion[v.worker][c][v.category].ln();
            }
        }
        for (row, logs) in t.iter_mut().zip(log_t) {
            let max = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let exp: Vec<f64> = logs.iter().map(|l| (l - max).exp()).collect();
            let s: f64 = exp.iter().sum();
            *row = exp.into_iter().map(|e| e / s).collect();
        }
    }
    DawidSkene {
        posteriors: t,
        confusion,
        priors,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn majority_needs_a_unique_winner() {
        assert_eq!(majority(&[1, 3, 0]), Some(1));
        assert_eq!(majority(&[2, 2, 0]), None);
        assert_eq!(majority(&[0, 0, 0]), None);
    }

    /// Three careful annotators (85 % right) and four careless ones (uniformly random) answer
    /// 300 three-way items, three answers each: Dawid–Skene recovers the truth better than a
    /// head count and ranks the annotators by care.
    #[test]
    fn dawid_skene_beats_majority_and_finds_the_careful() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (items, workers, k) = (300, 7, 3);
        let truth: Vec<usize> = (0..items).map(|_| rng.gen_range(0..k)).collect();
        let mut votes = Vec::new();
        for (i, &y) in truth.iter().enumerate() {
            let mut chosen = Vec::new();
            while chosen.len() < 3 {
                let w = rng.gen_range(0..workers);
                if !chosen.contains(&w) {
                    chosen.push(w);
                }
            }
            for w in chosen {
                let category = if w < 3 {
                    if rng.gen_bool(0.85) {
                        y
                    } else {
                        (y + rng.gen_range(1..k)) % k
                    }
                } else {
                    rng.gen_range(0..k)
                };
                votes.push(Vote {
                    item: i,
                    worker: w,
                    category,
                });
            }
        }
        let mut counts = vec![vec![0usize; k]; items];
        for v in &votes {
            counts[v.item][v.category] += 1;
        }
        let mv = (0..items)
            .filter(|&i| majority(&counts[i]) == Some(truth[i]))
            .count() as f64
            / items as f64;
        let fit = dawid_skene(&votes, items, workers, k, 50);
        let ds = (0..items)
            .filter(|&i| fit.label(i) == Some(truth[i]))
            .count() as f64
            / items as f64;
        assert!(ds > mv + 0.03, "Dawid–Skene {ds:.3} vs majority {mv:.3}");
        let acc: Vec<f64> = (0..workers).map(|w| fit.accuracy(w).unwrap()).collect();
        let worst_careful = acc[..3].iter().copied().fold(f64::INFINITY, f64::min);
        let best_careless = acc[3..].iter().copied().fold(0.0, f64::max);
        assert!(worst_careful > best_careless, "{acc:?}");
        assert!(acc[..3].iter().all(|a| (a - 0.85).abs() < 0.1), "{acc:?}");
    }
}
