//! API tests: the real router on a random port, a fresh database per test (SQLite file, and
//! PostgreSQL where a server answers on 127.0.0.1:5432), run through the real migrations.

mod active;
mod auth;
mod authz;
mod benchmark;
mod cli;
mod conditioned;
mod crowd;
mod datasets;
mod discrete;
mod export;
mod feedback;
mod formats;
mod helpers;
mod integrity;
mod interop;
mod labels;
mod load;
mod online;
mod openapi;
mod policy;
mod policy_runs;
mod relabel;
mod replicas;
mod simulate;
mod store;
mod training;
