//! The index space of D4RL's `qlearning_dataset(env)` (the default `terminate_on_end=False`),
//! which the Clean-Offline-RLHF loaders index: it walks raw steps `0 .. N-1` (the last raw step
//! is dropped) and skips every step whose `timeouts[i]` is set; the kept steps are concatenated
//! in order. Label files from that ecosystem hold start positions in this sequence, so a raw
//! position must be mapped before it is written there, and back when it is read.
//!
//! A raw segment that contains a dropped step has no position in that sequence (the slice a
//! loader takes would show other steps), and a position whose slice spans a dropped step has
//! no raw segment: both are refused ([`QIndex::to_q`], [`QIndex::to_raw`]).

/// Which raw steps `qlearning_dataset` drops, for mapping positions both ways.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QIndex {
    num_steps: i64,
    /// Sorted raw positions that are dropped: every timeout, and the last step.
    dropped: Vec<i64>,
}

/// Why a position cannot be mapped.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Unmappable {
    #[error("steps {start}..{end} run past the end of the data ({len} steps)")]
    OutOfRange { start: i64, end: i64, len: i64 },
    #[error(
        "the segment at raw step {raw} spans raw step {dropped}, which qlearning_dataset drops \
         (a timeout or the last step)"
    )]
    SpansDropped { raw: i64, dropped: i64 },
}

impl QIndex {
    /// From the raw length and the raw positions whose `timeouts` flag is set (any order).
    pub fn new(num_steps: i64, timeouts: impl IntoIterator<Item = i64>) -> Self {
        let mut dropped: Vec<i64> = timeouts
            .into_iter()
            .filter(|&t| (0..num_steps).contains(&t))
            .collect();
        if num_steps > 0 {
            dropped.push(num_steps - 1);
        }
        dropped.sort_unstable();
        dropped.dedup();
        Self { num_steps, dropped }
    }

    /// Steps in the qlearning sequence.
    pub fn len(&self) -> i64 {
        self.num_steps - self.dropped.len() as i64
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The first dropped step in `[start, start + len)`, if any.
    fn dropped_in(&self, start: i64, len: i64) -> Option<i64> {
        let i = self.dropped.partition_point(|&d| d < start);
        self.dropped.get(i).copied().filter(|&d| d < start + len)
    }

    /// Whether the raw segment `[start, start + len)` keeps every step in `qlearning_dataset`.
    pub fn keeps(&self, start: i64, len: i64) -> bool {
        start >= 0 && start + len <= self.num_steps && self.dropped_in(start, len).is_none()
    }

    /// The qlearning position of the raw segment `[raw, raw + len)`.
    pub fn to_q(&self, raw: i64, len: i64) -> Result<i64, Unmappable> {
        if raw < 0 || raw + len > self.num_steps {
            return Err(Unmappable::OutOfRange {
                start: raw,
                end: raw + len,
                len: self.num_steps,
            });
        }
        if let Some(dropped) = self.dropped_in(raw, len) {
            return Err(Unmappable::SpansDropped { raw, dropped });
        }
        Ok(raw - self.dropped.partition_point(|&d| d < raw) as i64)
    }

    /// The raw segment behind qlearning position `q` of length `len`.
    pub fn to_raw(&self, q: i64, len: i64) -> Result<i64, Unmappable> {
        if q < 0 || q + len > self.len() {
            return Err(Unmappable::OutOfRange {
                start: q,
                end: q + len,
                len: self.len(),
            });
        }
        // The q-th kept step: each dropped step at or before it pushes it one further.
        let mut raw = q;
        for &d in &self.dropped {
            if d <= raw {
                raw += 1;
            } else {
                break;
            }
        }
        match self.dropped_in(raw, len) {
            Some(dropped) => Err(Unmappable::SpansDropped { raw, dropped }),
            None => Ok(raw),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kept raw steps, as `qlearning_dataset` walks them.
    fn kept(n: i64, timeouts: &[i64]) -> Vec<i64> {
        (0..n - 1).filter(|i| !timeouts.contains(i)).collect()
    }

    #[test]
    fn positions_follow_the_kept_steps() {
        let timeouts = [4, 9, 10, 15];
        let n = 20;
        let idx = QIndex::new(n, timeouts);
        let kept = kept(n, &timeouts);
        assert_eq!(idx.len(), kept.len() as i64);
        for (q, &raw) in kept.iter().enumerate() {
            assert_eq!(idx.to_q(raw, 1), Ok(q as i64));
            assert_eq!(idx.to_raw(q as i64, 1), Ok(raw));
        }
        // Segments map only where the raw steps are contiguous in both spaces.
        for len in 1..6 {
            for raw in 0..=n - len {
                let q = idx.to_q(raw, len);
                let contiguous = (raw..raw + len).all(|r| kept.contains(&r));
                assert_eq!(q.is_ok(), contiguous, "raw {raw} len {len}");
                assert_eq!(idx.keeps(raw, len), contiguous);
                if let Ok(q) = q {
                    assert_eq!(idx.to_raw(q, len), Ok(raw));
                }
            }
            for q in 0..=idx.len() - len {
                let slice = &kept[q as usize..(q + len) as usize];
                let contiguous = slice.windows(2).all(|w| w[1] == w[0] + 1);
                assert_eq!(idx.to_raw(q, len).is_ok(), contiguous, "q {q} len {len}");
            }
        }
    }

    #[test]
    fn the_last_step_and_out_of_range_are_refused() {
        let idx = QIndex::new(10, []);
        assert_eq!(idx.len(), 9);
        assert!(matches!(
            idx.to_q(5, 5),
            Err(Unmappable::SpansDropped { dropped: 9, .. })
        ));
        assert!(matches!(
            idx.to_raw(5, 5),
            Err(Unmappable::OutOfRange { .. })
        ));
        assert!(matches!(
            idx.to_q(-1, 2),
            Err(Unmappable::OutOfRange { .. })
        ));
        assert_eq!(idx.to_raw(4, 5), Ok(4));
        assert!(QIndex::new(0, []).is_empty());
    }
}
