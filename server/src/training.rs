//! Training runs: turning labels (from the store, or a JSONL file for the CLI) and a dataset
//! into the in-memory training sets of [`crate::reward`], running them on the blocking pool
//! (never on a tokio worker thread), and reporting on the result; offline RL policy runs on the
//! same worker ([`policies`]).

pub mod ablation;
pub mod benchmark;
pub mod conditioned;
pub mod policies;
pub mod sets;
pub mod worker;

pub use worker::spawn_worker;
