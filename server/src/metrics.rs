//! Prometheus metrics (`GET /metrics`, admins' tokens): request counts and latencies per route
//! template (never the raw path, so ids do not explode the series), labels stored, and — read
//! from the store at scrape time, so every replica reports the shared truth — labels in the
//! store and training runs by status.

use prometheus::{
    Encoder, HistogramOpts, HistogramVec, IntCounter, IntCounterVec, IntGauge, IntGaugeVec, Opts,
    Registry, TextEncoder,
};

/// The app's metrics, in its own registry.
pub struct Metrics {
    registry: Registry,
    pub requests: IntCounterVec,
    pub latency: HistogramVec,
    pub labels_stored: IntCounter,
    pub password_checks: IntCounter,
    pub labels_in_store: IntGauge,
    pub training_runs: IntGaugeVec,
}

impl Metrics {
    pub fn new() -> prometheus::Result<Self> {
        let registry = Registry::new_custom(Some("unirlhf".into()), None)?;
        let requests = IntCounterVec::new(
            Opts::new(
                "http_requests_total",
                "HTTP requests by route, method and status",
            ),
            &["method", "route", "status"],
        )?;
        let latency = HistogramVec::new(
            HistogramOpts::new(
                "http_request_duration_seconds",
                "HTTP request latency by route and method",
            )
            .buckets(vec![
                0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 10.0,
            ]),
            &["method", "route"],
        )?;
        let labels_stored = IntCounter::new(
            "labels_stored_total",
            "Labels stored by this process (retries of a stored label not counted)",
        )?;
        let password_checks = IntCounter::new(
            "password_checks_total",
            "Password hashes verified by this process (logins, password changes)",
        )?;
        let labels_in_store = IntGauge::new("labels", "Labels in the store, all projects")?;
        let training_runs = IntGaugeVec::new(
            Opts::new(
                "training_runs",
                "Reward-model training runs in the store by status",
            ),
            &["status"],
        )?;
        registry.register(Box::new(requests.clone()))?;
        registry.register(Box::new(latency.clone()))?;
        registry.register(Box::new(labels_stored.clone()))?;
        registry.register(Box::new(password_checks.clone()))?;
        registry.register(Box::new(labels_in_store.clone()))?;
        registry.register(Box::new(training_runs.clone()))?;
        Ok(Metrics {
            registry,
            requests,
            latency,
            labels_stored,
            password_checks,
            labels_in_store,
            training_runs,
        })
    }

    /// The text exposition format.
    pub fn render(&self) -> Result<String, prometheus::Error> {
        let mut out = Vec::new();
        TextEncoder::new().encode(&self.registry.gather(), &mut out)?;
        Ok(String::from_utf8_lossy(&out).into_owned())
    }
}

/// Records every request under its route template.
pub async fn track(
    axum::extract::State(state): axum::extract::State<crate::state::AppState>,
    req: axum::extract::Request,
    next: axum::middleware::Next,
) -> axum::response::Response {
    let route = req
        .extensions()
        .get::<axum::extract::MatchedPath>()
        .map_or_else(|| "other".to_owned(), |p| p.as_str().to_owned());
    let method = req.method().as_str().to_owned();
    let started = std::time::Instant::now();
    let res = next.run(req).await;
    let m = &state.metrics;
    m.latency
        .with_label_values(&[method.as_str(), route.as_str()])
        .observe(started.elapsed().as_secs_f64());
    m.requests
        .with_label_values(&[method.as_str(), route.as_str(), res.status().as_str()])
        .inc();
    res
}

/// Peak resident memory of this process in MiB (Linux `VmHWM`), `None` where unknown: what the
/// CLI's relabel and import print, and what the memory tests read.
pub fn peak_rss_mib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .map(|kb| kb / 1024)
}
