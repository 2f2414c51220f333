//! Query samplers: which pairs of segments annotators are shown. Each sampler is a module; the
//! project names one. Segments never cross an episode end.

pub mod active;
pub mod random;

/// An episode as the samplers see it: global start step and length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EpisodeSpan {
    pub start: i64,
    pub length: i64,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SamplerError {
    #[error(
        "no episode has {0} steps or more (not counting a last step that ends in a timeout or \
         ends the data: D4RL's qlearning_dataset drops those): choose a shorter segment length"
    )]
    NoSegments(i64),
    #[error(
        "{requested} queries asked for, but only {available} distinct pairs of segments of length {length} exist"
    )]
    TooFewPairs {
        requested: u64,
        available: u64,
        length: i64,
    },
    #[error(
        "{requested} queries asked for, but only {available} distinct segments of length {length} exist"
    )]
    TooFewSegments {
        requested: u64,
        available: u64,
        length: i64,
    },
    #[error("unknown sampler `{0}` (available: {NAMES})")]
    Unknown(String),
}

/// A sampler proposes `n` distinct pairs of segment starts of length `h` (comparative and
/// attribute feedback), or `n` distinct single segments (evaluative, visual, keypoint).
pub trait Sampler: Send + Sync {
    fn sample(
        &self,
        episodes: &[EpisodeSpan],
        h: i64,
        n: u64,
        seed: u64,
    ) -> Result<Vec<(i64, i64)>, SamplerError>;

    fn sample_single(
        &self,
        episodes: &[EpisodeSpan],
        h: i64,
        n: u64,
        seed: u64,
    ) -> Result<Vec<i64>, SamplerError>;
}

/// The samplers a project may name.
pub const NAMES: &str = "random, disagreement, entropy, custom";

/// The sampler that draws a project's queries up front. The active samplers draw their first
/// `initial` queries at random too; their later rounds are chosen by [`criterion`].
pub fn by_name(name: &str) -> Result<Box<dyn Sampler>, SamplerError> {
    match name {
        "random" | "disagreement" | "entropy" | "custom" => Ok(Box::new(random::RandomSampler)),
        other => Err(SamplerError::Unknown(other.to_owned())),
    }
}

/// The sampler whose later queries are chosen by scores a client posts
/// (`POST /projects/{id}/candidates`).
pub const CUSTOM: &str = "custom";

/// The active-selection criterion of a sampler that selects in rounds.
pub fn criterion(name: &str) -> Option<active::Criterion> {
    active::Criterion::parse(name)
}

/// The episodes as the samplers draw from them: each without a last step that D4RL's
/// `qlearning_dataset` drops (a timeout, or the dataset's last step, per `index`), so every
/// segment drawn has a position in the Clean-Offline-RLHF label files.
pub fn kept_spans(
    episodes: impl IntoIterator<Item = EpisodeSpan>,
    index: &crate::dataset::qlearning::QIndex,
) -> Vec<EpisodeSpan> {
    episodes
        .into_iter()
        .map(|e| EpisodeSpan {
            start: e.start,
            length: if index.keeps(e.start + e.length - 1, 1) {
                e.length
            } else {
                e.length - 1
            },
        })
        .filter(|e| e.length > 0)
        .collect()
}

/// [`kept_spans`] of a dataset read from a file (or the built-in demo data).
pub fn raw_spans(raw: &crate::dataset::source::RawDataset) -> Vec<EpisodeSpan> {
    let timeouts = raw
        .timeouts
        .iter()
        .enumerate()
        .filter(|(_, t)| **t)
        .map(|(i, _)| i as i64);
    let index = crate::dataset::qlearning::QIndex::new(raw.num_steps as i64, timeouts);
    kept_spans(
        crate::dataset::split_episodes(raw)
            .into_iter()
            .map(|e| EpisodeSpan {
                start: e.start as i64,
                length: e.length as i64,
            }),
        &index,
    )
}

/// True when `[start, start + h)` lies inside one episode.
pub fn segment_fits(episodes: &[EpisodeSpan], start: i64, h: i64) -> bool {
    let i = episodes.partition_point(|e| e.start + e.length <= start);
    episodes
        .get(i)
        .is_some_and(|e| e.start <= start && start + h <= e.start + e.length)
}
