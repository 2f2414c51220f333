//! Shared settings of the property-based fuzz tests (#7), which live next to the code they
//! test: `dataset::source::fuzz`, `feedback::fuzz`, `export::jsonl::fuzz`,
//! `routes::labels::import_fuzz`. Failures proptest finds are kept as seeds in
//! `server/proptest-regressions/` (committed; they replay first on every run).

use proptest::test_runner::{Config, RngSeed};

/// `default` cases per property, kept small so the suite stays fast in debug builds;
/// `PROPTEST_CASES=20000 cargo test -p server --lib fuzz` fuzzes longer.
pub(crate) fn cases(default: u32) -> Config {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok());
    Config::with_cases(n.unwrap_or(default))
}

/// Like [`cases`], with the same inputs on every run (`seed`) unless `PROPTEST_RNG_SEED`
/// is set: for inputs that a C library parses and might crash on.
pub(crate) fn fixed_seed(default: u32, seed: u64) -> Config {
    let mut config = cases(default);
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        config.rng_seed = RngSeed::Fixed(seed);
    }
    config
}
