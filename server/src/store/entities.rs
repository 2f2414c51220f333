//! sea-orm entities, one module per table (see `migrations/` for the schema).

pub mod api_token;
pub mod assignment;
pub mod dataset;
pub mod dataset_block;
pub mod dataset_proposal;
pub mod episode;
pub mod episode_final;
pub mod expert_example;
pub mod gold_answer;
pub mod label;
pub mod policy_artifact;
pub mod policy_checkpoint;
pub mod policy_point;
pub mod policy_run;
pub mod project;
pub mod project_member;
pub mod query;
pub mod reward_artifact;
pub mod reward_epoch;
pub mod reward_model;
pub mod session;
pub mod user;
