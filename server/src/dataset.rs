//! Offline RL datasets: reading files (HDF5 / NPZ, D4RL layout), the built-in demo environment,
//! splitting into episodes, and the binary block layout the store keeps step data in.

pub mod blocks;
pub mod demo;
pub mod import;
pub mod isolated;
pub mod qlearning;
pub mod relabel;
pub mod segment;
pub mod source;

pub use source::{ImportError, ObsPart, Observations, RawDataset};

/// One episode of a raw dataset, as [`split_episodes`] finds it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EpisodeBounds {
    pub start: usize,
    pub length: usize,
    /// Its last step has `terminals` set.
    pub terminal: bool,
    /// Its last step has `timeouts` set (D4RL's `qlearning_dataset` drops that step).
    pub timeout: bool,
}

/// Where episodes end: at `terminals | timeouts`, and at the last step.
pub fn split_episodes(raw: &RawDataset) -> Vec<EpisodeBounds> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 0..raw.num_steps {
        let terminal = raw.terminals.get(i).copied().unwrap_or(false);
        let timeout = raw.timeouts.get(i).copied().unwrap_or(false);
        if terminal || timeout || i + 1 == raw.num_steps {
            out.push(EpisodeBounds {
                start,
                length: i + 1 - start,
                terminal,
                timeout,
            });
            start = i + 1;
        }
    }
    out
}

/// `raw.final_obs` as one row per episode, each encoded as a step's observation is in the
/// blocks (little-endian `f32`s, or the frame's bytes).
pub fn final_rows(raw: &RawDataset) -> Option<Vec<Vec<u8>>> {
    Some(match raw.final_obs.as_ref()? {
        Observations::Vector { data, dim } => data
            .chunks_exact((*dim).max(1))
            .map(|row| row.iter().flat_map(|x| x.to_le_bytes()).collect())
            .collect(),
        Observations::Image {
            data,
            height,
            width,
            channels,
        } => data
            .chunks_exact((height * width * channels).max(1))
            .map(<[u8]>::to_vec)
            .collect(),
    })
}

/// `[H, W, C]` when the observations are images.
pub fn frame_shape(raw: &RawDataset) -> Option<[usize; 3]> {
    match raw.observations {
        Observations::Image {
            height,
            width,
            channels,
            ..
        } => Some([height, width, channels]),
        Observations::Vector { .. } => raw.frames.as_ref().map(|f| [f.height, f.width, f.channels]),
    }
}

/// The shape of one observation.
pub fn obs_shape(raw: &RawDataset) -> Vec<usize> {
    match raw.observations {
        Observations::Vector { dim, .. } => vec![dim],
        Observations::Image {
            height,
            width,
            channels,
            ..
        } => vec![height, width, channels],
    }
}
