//! Reward learning from human feedback (Uni-RLHF, ICLR 2024, appendix "Reward Model Structure and
//! Learning Details" and "Details of Standardized Feedback Encoding Format").
//!
//! Everything here is independent of the database and the web server: training sets are plain
//! in-memory arrays ([`data`]), training is synchronous ([`train`]) on the CPU or a CUDA GPU
//! ([`device`]), and trained models are written to a directory of `model.safetensors` +
//! `config.json` ([`artifact`]).
//!
//! Devices: the CPU runs fused kernels ([`fused`], [`attention`], [`ops`]) that candle has no
//! GPU version of; every fused op's entry point checks the tensor's device and runs the same
//! math composed from candle ops elsewhere (the `fused_cpu` settings force the composed path on
//! the CPU, which is how the tests check that both agree).
//! The server is expected to run [`train::train`] on a worker thread and forward the per-epoch
//! reports.
//!
//! Models: MLP ensemble ([`mlp`]), CNN for image observations ([`cnn`]) and the Preference
//! Transformer ([`transformer`]). Learners, one per feedback type, live in [`losses`] (the loss
//! functions) and [`train`] (the loops).

pub mod artifact;
pub mod attention;
pub mod bench;
pub mod cnn;
pub mod config;
pub mod conv;
pub mod data;
pub mod device;
pub mod error;
pub mod fused;
pub mod losses;
pub mod mlp;
pub mod model;
pub mod nn;
pub mod normalize;
pub mod ops;
pub mod predict;
mod simd;
pub mod train;
pub mod transformer;

#[cfg(test)]
mod composed_tests;
#[cfg(test)]
mod tests;

pub use self::artifact::{Artifact, ArtifactMeta, load, save};
pub use self::config::{ModelKind, TrainConfig};
pub use self::data::{
    AttributePair, AttributeSet, BoxPx, KeypointSegment, KeypointSet, ObsSpec, Observations, Pair,
    PairSet, Rating, RatingSet, Steps, VisualFrame, VisualSet,
};
pub use self::error::{Result, RewardError};
pub use self::model::{Model, RewardEnsemble};
pub use self::predict::{ObsChunk, Relabeler, pearson, predict_rewards};
pub use self::train::{
    EpochReport, Task, TrainReport, Trained, TrainingSet, train, train_cancellable,
};
