//! Shared settings of the property-based fuzz tests (#7), which live next to the code they
//! test: `dataset::source::fuzz`, `feedback::fuzz`, `export::jsonl::fuzz`,
//! `imports::fuzz`. Failures proptest finds are kept as seeds in
//! `server/proptest-regressions/` (committed; they replay first on every run).

use proptest::test_runner::{Config, RngSeed};

/// `default` cases per property, kept small so the suite stays fast in debug builds, drawn from
/// a fixed seed so that CI runs the same inputs every time (a red build is reproducible, and
/// never a new input's luck). A longer run on fresh inputs is one command:
/// `PROPTEST_CASES=20000 PROPTEST_RNG_SEED=$RANDOM cargo test -p server --lib fuzz`
/// (failures are written to `server/proptest-regressions/`; commit them).
pub(crate) fn cases(default: u32) -> Config {
    fixed_seed(default, 0x0075_6e69_726c_6866)
}

/// Like [`cases`], with this property's own fixed `seed` unless `PROPTEST_RNG_SEED` is set:
/// for inputs that a C library parses and might crash on.
pub(crate) fn fixed_seed(default: u32, seed: u64) -> Config {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok());
    let mut config = Config::with_cases(n.unwrap_or(default));
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        config.rng_seed = RngSeed::Fixed(seed);
    }
    config
}
