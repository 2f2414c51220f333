//! Uniform random pairs of segments (the published platform's only sampler), seeded, without
//! duplicate pairs in either order.

use super::{EpisodeSpan, Sampler, SamplerError};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashSet;

pub struct RandomSampler;

/// Every valid segment start, as prefix sums over episodes so that a uniform index maps to a
/// start without listing them all (a 1M-step dataset has about a million).
struct Starts {
    spans: Vec<(i64, i64)>, // (first start, count)
    cumulative: Vec<u64>,
    total: u64,
}

impl Starts {
    fn new(episodes: &[EpisodeSpan], h: i64) -> Self {
        let mut spans = Vec::new();
        let mut cumulative = Vec::new();
        let mut total = 0u64;
        for e in episodes {
            let count = e.length - h + 1;
            if count > 0 {
                spans.push((e.start, count));
                total += count as u64;
                cumulative.push(total);
            }
        }
        Starts {
            spans,
            cumulative,
            total,
        }
    }

    fn get(&self, k: u64) -> i64 {
        let i = self.cumulative.partition_point(|&c| c <= k);
        let before = if i == 0 { 0 } else { self.cumulative[i - 1] };
        self.spans[i].0 + (k - before) as i64
    }
}

impl Sampler for RandomSampler {
    fn sample(
        &self,
        episodes: &[EpisodeSpan],
        h: i64,
        n: u64,
        seed: u64,
    ) -> Result<Vec<(i64, i64)>, SamplerError> {
        let starts = Starts::new(episodes, h);
        if starts.total == 0 {
            return Err(SamplerError::NoSegments(h));
        }
        let available = starts.total.saturating_mul(starts.total.saturating_sub(1)) / 2;
        if n > available {
            return Err(SamplerError::TooFewPairs {
                requested: n,
                available,
                length: h,
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // When most pairs are wanted, rejection sampling would stall: enumerate and shuffle.
        if available <= 200_000 && n * 2 > available {
            let mut all = Vec::with_capacity(available as usize);
            for a in 0..starts.total {
                for b in a + 1..starts.total {
                    all.push((a, b));
                }
            }
            all.shuffle(&mut rng);
            return Ok(all
                .into_iter()
                .take(n as usize)
                .map(|(a, b)| {
                    let (a, b) = if rng.gen_bool(0.5) { (a, b) } else { (b, a) };
                    (starts.get(a), starts.get(b))
                })
                .collect());
        }
        let mut seen = HashSet::with_capacity(n as usize);
        let mut out = Vec::with_capacity(n as usize);
        while (out.len() as u64) < n {
            let a = rng.gen_range(0..starts.total);
            let b = rng.gen_range(0..starts.total);
            if a == b || !seen.insert((a.min(b), a.max(b))) {
                continue;
            }
            out.push((starts.get(a), starts.get(b)));
        }
        Ok(out)
    }

    fn sample_single(
        &self,
        episodes: &[EpisodeSpan],
        h: i64,
        n: u64,
        seed: u64,
    ) -> Result<Vec<i64>, SamplerError> {
        let starts = Starts::new(episodes, h);
        if starts.total == 0 {
            return Err(SamplerError::NoSegments(h));
        }
        if n > starts.total {
            return Err(SamplerError::TooFewSegments {
                requested: n,
                available: starts.total,
                length: h,
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        if n * 2 > starts.total {
            let mut all: Vec<u64> = (0..starts.total).collect();
            all.shuffle(&mut rng);
            return Ok(all
                .into_iter()
                .take(n as usize)
                .map(|k| starts.get(k))
                .collect());
        }
        let mut seen = HashSet::with_capacity(n as usize);
        let mut out = Vec::with_capacity(n as usize);
        while (out.len() as u64) < n {
            let k = rng.gen_range(0..starts.total);
            if seen.insert(k) {
                out.push(starts.get(k));
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::segment_fits;

    fn eps() -> Vec<EpisodeSpan> {
        vec![
            EpisodeSpan {
                start: 0,
                length: 30,
            },
            EpisodeSpan {
                start: 30,
                length: 5,
            },
            EpisodeSpan {
                start: 35,
                length: 100,
            },
        ]
    }

    #[test]
    fn single_segments_are_valid_distinct_and_seeded() {
        let e = eps();
        let total = (30 - 10 + 1) + (100 - 10 + 1); // the 5-step episode has none
        for n in [20u64, total as u64] {
            let s = RandomSampler.sample_single(&e, 10, n, 3).unwrap();
            assert_eq!(s.len() as u64, n);
            assert!(s.iter().all(|&a| segment_fits(&e, a, 10)));
            assert_eq!(s.iter().collect::<HashSet<_>>().len() as u64, n);
            assert_eq!(s, RandomSampler.sample_single(&e, 10, n, 3).unwrap());
        }
        assert!(matches!(
            RandomSampler.sample_single(&e, 10, total as u64 + 1, 3),
            Err(SamplerError::TooFewSegments { .. })
        ));
    }

    #[test]
    fn pairs_are_valid_distinct_and_seeded() {
        let e = eps();
        let pairs = RandomSampler.sample(&e, 10, 500, 3).unwrap();
        assert_eq!(pairs.len(), 500);
        let mut seen = HashSet::new();
        for &(a, b) in &pairs {
            assert_ne!(a, b);
            assert!(
                segment_fits(&e, a, 10) && segment_fits(&e, b, 10),
                "{a} {b}"
            );
            assert!(seen.insert((a.min(b), a.max(b))), "duplicate pair {a} {b}");
        }
        assert_eq!(pairs, RandomSampler.sample(&e, 10, 500, 3).unwrap());
        assert_ne!(pairs, RandomSampler.sample(&e, 10, 500, 4).unwrap());
    }

    #[test]
    fn all_pairs_when_asked() {
        let e = vec![EpisodeSpan {
            start: 0,
            length: 12,
        }];
        // 3 starts of length 10 -> 3 pairs.
        let pairs = RandomSampler.sample(&e, 10, 3, 0).unwrap();
        assert_eq!(pairs.len(), 3);
        assert_eq!(
            RandomSampler.sample(&e, 10, 4, 0),
            Err(SamplerError::TooFewPairs {
                requested: 4,
                available: 3,
                length: 10
            })
        );
        assert_eq!(
            RandomSampler.sample(&e, 13, 1, 0),
            Err(SamplerError::NoSegments(13))
        );
    }

    #[test]
    fn fits_checks_episode_ends() {
        let e = eps();
        assert!(segment_fits(&e, 20, 10));
        assert!(!segment_fits(&e, 21, 10));
        assert!(!segment_fits(&e, 30, 10));
        assert!(segment_fits(&e, 125, 10));
        assert!(!segment_fits(&e, 126, 10));
        assert!(!segment_fits(&e, -1, 10));
    }
}
