//! unirlhf server: the REST API, the leptos app's server side, the store, dataset import,
//! samplers, exports and the CLI. Tests start the real app through [`startup::Application`].

pub mod auth;
pub mod cli;
mod cli_benchmark;
mod cli_policy;
mod cli_reward;
pub mod config;
pub mod crowd;
pub mod dataset;
pub mod error;
pub mod export;
pub mod feedback;
#[cfg(test)]
mod fuzzing;
pub mod imports;
pub mod loadtest;
pub mod metrics;
pub mod policy;
pub mod reward;
pub mod routes;
pub mod sampler;
pub mod simulate;
pub mod startup;
pub mod state;
pub mod store;
pub mod teacher;
pub mod telemetry;
#[cfg(test)]
mod testing;
pub mod training;

/// Milliseconds since the Unix epoch: every timestamp in the store uses it.
pub fn now_ms() -> i64 {
    let since = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    i64::try_from(since.as_millis()).unwrap_or(i64::MAX)
}

/// Formats a store timestamp as RFC 3339 (UTC).
pub fn rfc3339(ms: i64) -> String {
    let nanos = i128::from(ms) * 1_000_000;
    time::OffsetDateTime::from_unix_timestamp_nanos(nanos)
        .ok()
        .and_then(|t| {
            t.format(&time::format_description::well_known::Rfc3339)
                .ok()
        })
        .unwrap_or_default()
}
