//! Server settings, from the command line and environment variables (see the README).

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use crate::dataset::isolated::ReaderLimits;
use crate::reward::device::{DeviceError, TrainingDevice};

/// A setting from the environment that is present but not valid. Settings whose bad values
/// were always ignored stay so; new ones fail startup, naming the variable.
#[derive(Debug, thiserror::Error)]
pub enum SettingsError {
    #[error("UNIRLHF_TRAINING_DEVICE: {0}")]
    TrainingDevice(DeviceError),
    #[error("UNIRLHF_DB_POOL: {0:?} is not a number of connections from 1 to 1000")]
    DbPool(String),
}

/// Everything the running server needs to know. Built by the CLI or by tests.
#[derive(Clone, Debug)]
pub struct Settings {
    pub addr: SocketAddr,
    /// `sqlite://FILE?mode=rwc` or `postgres://...`.
    pub database_url: String,
    /// Where the compiled site (`pkg/unirlhf.js`, `pkg/unirlhf_bg.wasm`, CSS, public files) lives.
    pub site_root: PathBuf,
    /// Admin created on first start when the store has no users.
    pub admin_name: String,
    pub admin_password: Option<String>,
    pub session_ttl: Duration,
    /// How long a query handed out by `next` stays reserved for its annotator.
    pub lease_ttl: Duration,
    /// Bytes of step blocks each process keeps in memory for the annotators' segments
    /// (`store::datasets::BlockCache`).
    pub block_cache_bytes: u64,
    /// Mark cookies `Secure` (set when served behind HTTPS).
    pub secure_cookies: bool,
    /// Create the demo dataset and project when the store has no dataset.
    pub demo: bool,
    /// Largest accepted upload (dataset files), bytes.
    pub max_upload_bytes: usize,
    /// Run a training worker in this process (off for API-only replicas).
    pub training_worker: bool,
    /// A running training run whose worker has not beaten for this long is failed (its
    /// process died); at least 3 s, as workers beat every second.
    pub training_stale: Duration,
    /// Where this process's training worker trains (`UNIRLHF_TRAINING_DEVICE`); opened once at
    /// startup when the worker runs. Server-side prediction stays on the CPU.
    pub training_device: TrainingDevice,
    /// The `unirlhf` binary that reads HDF5 uploads in a child process (libhdf5 can crash on
    /// malformed files); `None` reads them in this process. This binary by default.
    pub dataset_reader: Option<PathBuf>,
    /// Derives each new project's gold secret from this key and the project's name
    /// (`UNIRLHF_GOLD_KEY`), so that runs are reproducible (tests, published experiments);
    /// unset, every project draws a random one. Keep it as secret as a password.
    pub gold_key: Option<String>,
    /// Login attempts on an account without a delay since its last success (K); after the
    /// n-th, it waits `login_base_delay · 2^(n-K)`, at most `login_max_delay`.
    pub login_free_failures: u32,
    pub login_base_delay: Duration,
    pub login_max_delay: Duration,
    /// Password hashes checked or computed at once (argon2 takes ~20 MB and a core each).
    pub password_checks: usize,
    /// How long a login waits for one of those before it is answered 429.
    pub password_check_wait: Duration,
    /// Array cap, memory and time of a dataset read (`UNIRLHF_DATASET_*`).
    pub dataset_limits: ReaderLimits,
    /// Connections to PostgreSQL (`UNIRLHF_DB_POOL`; [`crate::store::DEFAULT_PG_POOL`] when
    /// unset). Size it to the database's cores, not to the number of annotators.
    pub db_pool: Option<u32>,
}

pub const DEFAULT_DATABASE_URL: &str = "sqlite://unirlhf.db?mode=rwc";

impl Settings {
    /// Defaults for a local run; `database_url` as given.
    pub fn new(database_url: impl Into<String>) -> Self {
        Settings {
            addr: SocketAddr::from(([127, 0, 0, 1], 3000)),
            database_url: database_url.into(),
            site_root: default_site_root(),
            admin_name: "admin".to_string(),
            admin_password: None,
            session_ttl: Duration::from_secs(7 * 24 * 3600),
            lease_ttl: Duration::from_secs(15 * 60),
            block_cache_bytes: 256 << 20,
            secure_cookies: false,
            demo: true,
            max_upload_bytes: 2 << 30,
            training_worker: true,
            training_stale: Duration::from_secs(60),
            training_device: TrainingDevice::Cpu,
            dataset_reader: std::env::current_exe()
                .ok()
                .filter(|p| p.file_stem().is_some_and(|s| s == "unirlhf")),
            gold_key: None,
            login_free_failures: 5,
            login_base_delay: Duration::from_secs(1),
            login_max_delay: Duration::from_secs(15 * 60),
            password_checks: std::thread::available_parallelism().map_or(2, |n| 2 * n.get()),
            password_check_wait: Duration::from_secs(2),
            dataset_limits: ReaderLimits::default(),
            db_pool: None,
        }
    }

    /// Reads the `UNIRLHF_*` environment variables on top of [`Settings::new`].
    pub fn from_env() -> Result<Self, SettingsError> {
        let url = std::env::var("DATABASE_URL").unwrap_or_else(|_| DEFAULT_DATABASE_URL.into());
        let mut s = Settings::new(url);
        s.gold_key = std::env::var("UNIRLHF_GOLD_KEY")
            .ok()
            .filter(|k| !k.is_empty());
        if let Ok(v) = std::env::var("UNIRLHF_SITE_ROOT") {
            s.site_root = v.into();
        }
        if let Ok(v) = std::env::var("UNIRLHF_ADMIN_NAME") {
            s.admin_name = v;
        }
        s.admin_password = std::env::var("UNIRLHF_ADMIN_PASSWORD")
            .ok()
            .filter(|p| !p.is_empty());
        if let Ok(v) = std::env::var("UNIRLHF_SECURE_COOKIES") {
            s.secure_cookies = matches!(v.as_str(), "1" | "true" | "yes");
        }
        if let Ok(v) = std::env::var("UNIRLHF_DEMO") {
            s.demo = !matches!(v.as_str(), "0" | "false" | "no");
        }
        if let Ok(v) = std::env::var("UNIRLHF_TRAINING_WORKER") {
            s.training_worker = !matches!(v.as_str(), "0" | "false" | "no");
        }
        if let Some(secs) = std::env::var("UNIRLHF_LEASE_SECS")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            s.lease_ttl = Duration::from_secs(secs);
        }
        if let Some(mb) = std::env::var("UNIRLHF_BLOCK_CACHE_MB")
            .ok()
            .and_then(|v| v.parse::<u64>().ok())
        {
            s.block_cache_bytes = mb.saturating_mul(1 << 20);
        }
        if let Some(secs) = std::env::var("UNIRLHF_TRAINING_STALE_SECS")
            .ok()
            .and_then(|v| v.parse::<u64>().ok())
        {
            s.training_stale = Duration::from_secs(secs.max(3));
        }
        if let Some(secs) = std::env::var("UNIRLHF_SESSION_SECS")
            .ok()
            .and_then(|v| v.parse().ok())
        {
            s.session_ttl = Duration::from_secs(secs);
        }
        if let Some(n) = env_number::<u32>("UNIRLHF_LOGIN_FREE_FAILURES") {
            s.login_free_failures = n;
        }
        if let Some(secs) = env_number::<u64>("UNIRLHF_LOGIN_DELAY_SECS") {
            s.login_base_delay = Duration::from_secs(secs);
        }
        if let Some(secs) = env_number::<u64>("UNIRLHF_LOGIN_MAX_DELAY_SECS") {
            s.login_max_delay = Duration::from_secs(secs);
        }
        if let Some(n) = env_number::<usize>("UNIRLHF_PASSWORD_CHECKS") {
            s.password_checks = n.max(1);
        }
        if let Some(b) = env_number::<u64>("UNIRLHF_DATASET_MAX_ARRAY_BYTES") {
            s.dataset_limits.max_array_bytes = b;
        }
        if let Some(b) = env_number::<u64>("UNIRLHF_DATASET_READER_MEMORY_BYTES") {
            s.dataset_limits.memory_bytes = (b > 0).then_some(b);
        }
        if let Some(secs) = env_number::<u64>("UNIRLHF_DATASET_READER_SECS") {
            s.dataset_limits.timeout = Duration::from_secs(secs.max(1));
        }
        if let Ok(v) = std::env::var("UNIRLHF_TRAINING_DEVICE") {
            s.training_device = parse_training_device(&v)?;
        }
        if let Ok(v) = std::env::var("UNIRLHF_DB_POOL") {
            s.db_pool = Some(parse_db_pool(&v)?);
        }
        Ok(s)
    }
}

/// A numeric variable; one that does not parse leaves the default, as the others do.
fn env_number<T: std::str::FromStr>(name: &str) -> Option<T> {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok())
}

impl Settings {
    /// The login throttle's policy.
    pub fn login_policy(&self) -> crate::auth::throttle::Policy {
        crate::auth::throttle::Policy {
            free_failures: self.login_free_failures,
            base_delay: self.login_base_delay,
            max_delay: self.login_max_delay.max(self.login_base_delay),
        }
    }
}

/// `UNIRLHF_TRAINING_DEVICE`'s value; empty means the default (the CPU).
fn parse_training_device(v: &str) -> Result<TrainingDevice, SettingsError> {
    if v.trim().is_empty() {
        return Ok(TrainingDevice::Cpu);
    }
    v.parse().map_err(SettingsError::TrainingDevice)
}

fn parse_db_pool(v: &str) -> Result<u32, SettingsError> {
    v.trim()
        .parse::<u32>()
        .ok()
        .filter(|n| (1..=1000).contains(n))
        .ok_or_else(|| SettingsError::DbPool(v.to_owned()))
}

/// `target/site` of this checkout when it exists (a development run), else `./site`.
fn default_site_root() -> PathBuf {
    let dev = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../target/site"));
    if dev.is_dir() {
        dev
    } else {
        PathBuf::from("site")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn training_device_values_and_errors() {
        assert_eq!(parse_training_device("").ok(), Some(TrainingDevice::Cpu));
        assert_eq!(parse_training_device("cpu").ok(), Some(TrainingDevice::Cpu));
        assert_eq!(
            parse_training_device("cuda").ok(),
            Some(TrainingDevice::Cuda(0))
        );
        assert_eq!(
            parse_training_device("cuda:2").ok(),
            Some(TrainingDevice::Cuda(2))
        );
        let err = parse_training_device("tpu")
            .expect_err("invalid")
            .to_string();
        assert!(
            err.starts_with("UNIRLHF_TRAINING_DEVICE: ") && err.contains("cuda:N"),
            "{err}"
        );
        assert_eq!(
            Settings::new("sqlite::memory:").training_device,
            TrainingDevice::Cpu
        );
    }

    #[test]
    fn db_pool_values_and_errors() {
        assert_eq!(parse_db_pool(" 8 ").ok(), Some(8));
        for bad in ["0", "1001", "-1", "eight", ""] {
            let err = parse_db_pool(bad).expect_err(bad).to_string();
            assert!(err.starts_with("UNIRLHF_DB_POOL: "), "{err}");
        }
    }
}
