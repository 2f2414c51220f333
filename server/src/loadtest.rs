//! `unirlhf loadtest`: N simulated annotators against a running server for a bounded time —
//! fetch the next query, fetch its segments, post a label — with think time or none. Every
//! label post carries an idempotency key and is retried with the same key until the server
//! answers, so a label counts as acknowledged exactly when a 200/201 came back. At the end the
//! store's labels are read back: every acknowledged one must be there exactly once.
//!
//! Prints per-route latency percentiles and throughput, and as its last line one JSON object
//! (`LoadReport`) for other tools.

use std::collections::{HashMap, HashSet};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use rand::{Rng, SeedableRng};
use serde_json::{Value, json};

use crate::simulate::ok_json;

#[derive(Clone, Debug, clap::Args)]
pub struct LoadArgs {
    /// The server, e.g. http://127.0.0.1:3000.
    #[arg(long)]
    pub url: String,
    /// More servers on the same store (replicas, repeatable): the annotators are spread over
    /// `--url` and these in turn, as a load balancer with sticky sessions would; setup and the
    /// read-back go to `--url`.
    #[arg(long = "replica")]
    pub replicas: Vec<String>,
    #[arg(long, default_value_t = 100)]
    pub annotators: usize,
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Mean think time between an annotator's requests (exponential); 0 for none.
    #[arg(long, default_value_t = 0)]
    pub think_ms: u64,
    /// Label this project (comparative); default: a fresh one on the demo dataset.
    #[arg(long)]
    pub project: Option<i32>,
    /// Queries of the fresh project (enough for the run: labels/s × seconds).
    #[arg(long, default_value_t = 100_000)]
    pub queries: i32,
    /// An admin's API token (`POST /api/v1/tokens`).
    #[arg(long, env = "UNIRLHF_TOKEN", hide_env_values = true)]
    pub token: String,
}

/// The machine-readable summary (the last line printed).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadReport {
    pub annotators: usize,
    pub seconds: f64,
    pub project: i32,
    pub labels_acked: usize,
    pub labels_stored: usize,
    /// Acknowledged labels stored more than once.
    pub duplicates: usize,
    /// Acknowledged labels missing from the store.
    pub missing: usize,
    /// Requests that failed (transport errors or 5xx); label posts are retried.
    pub errors: usize,
    /// Label posts retried after a failure.
    pub retries: usize,
    pub labels_per_s: f64,
    pub requests_per_s: f64,
    pub p50_ms_label: f64,
    pub p95_ms_label: f64,
    pub p99_ms_label: f64,
    pub p99_ms_next: f64,
    pub p99_ms_segments: f64,
}

const ROUTES: [&str; 3] = ["next", "segments", "label"];

/// One annotator's record.
#[derive(Default)]
struct Tally {
    /// Latency in ms per route.
    latency: HashMap<&'static str, Vec<f64>>,
    /// Ids of acknowledged labels.
    acked: Vec<i64>,
    errors: usize,
    retries: usize,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((p / 100.0) * (sorted.len() - 1) as f64).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

pub async fn run(args: LoadArgs) -> anyhow::Result<LoadReport> {
    if args.annotators == 0 || !args.seconds.is_finite() || args.seconds <= 0.0 {
        bail!("--annotators and --seconds must be positive");
    }
    let base = args.url.trim_end_matches('/').to_string();
    let admin = crate::simulate::admin_client(&args.token)?;
    let project = match args.project {
        Some(p) => p,
        None => {
            let name = format!("loadtest-{:08x}", rand::thread_rng().r#gen::<u32>());
            let p = ok_json(
                admin
                    .post(format!("{base}/api/v1/projects"))
                    .json(&json!({"name": name, "dataset_id": 1, "segment_length": 20,
                        "num_queries": args.queries, "overlap": 1}))
                    .send()
                    .await?,
            )
            .await
            .context("creating the load-test project on the demo dataset (id 1)")?;
            p["id"].as_i64().context("no project id")? as i32
        }
    };
    let run_tag: u32 = rand::thread_rng().r#gen();
    let mut clients = Vec::with_capacity(args.annotators);
    for i in 0..args.annotators {
        let name = format!("load-{project}-{run_tag:08x}-{i}");
        let (me, _) = crate::simulate::fresh_annotator(&admin, &base, project, &name).await?;
        clients.push(me);
    }

    let started = Instant::now();
    let deadline = started + Duration::from_secs_f64(args.seconds);
    let servers: Vec<String> = std::iter::once(base.clone())
        .chain(
            args.replicas
                .iter()
                .map(|u| u.trim_end_matches('/').to_string()),
        )
        .collect();
    let tasks: Vec<_> = clients
        .into_iter()
        .enumerate()
        .map(|(i, me)| {
            let (base, think) = (servers[i % servers.len()].clone(), args.think_ms);
            tokio::spawn(
                async move { annotate(me, base, project, i as u64, think, deadline).await },
            )
        })
        .collect();
    let mut all = Tally::default();
    for t in tasks {
        let tally = t.await?;
        for (route, l) in tally.latency {
            all.latency.entry(route).or_default().extend(l);
        }
        all.acked.extend(tally.acked);
        all.errors += tally.errors;
        all.retries += tally.retries;
    }
    let elapsed = started.elapsed().as_secs_f64();

    // Read the store back.
    let stored: Value = ok_json(
        admin
            .get(format!("{base}/api/v1/projects/{project}/labels"))
            .send()
            .await?,
    )
    .await
    .context("reading the labels back")?;
    let mut counts: HashMap<i64, usize> = HashMap::new();
    let mut pairs = HashSet::new();
    let mut stored_n = 0;
    for l in stored.as_array().map(Vec::as_slice).unwrap_or_default() {
        stored_n += 1;
        if let Some(id) = l["id"].as_i64() {
            *counts.entry(id).or_default() += 1;
        }
        pairs.insert((
            l["query_id"].as_i64(),
            l["annotator"].as_str().map(str::to_owned),
        ));
    }
    let acked: HashSet<i64> = all.acked.iter().copied().collect();
    let missing = acked.iter().filter(|id| !counts.contains_key(id)).count();
    // A label acknowledged twice under two ids, or one annotator's two labels of a query.
    let duplicates = (all.acked.len() - acked.len()) + (stored_n - pairs.len());

    let mut lat: HashMap<&str, Vec<f64>> = HashMap::new();
    for route in ROUTES {
        let mut v = all.latency.remove(route).unwrap_or_default();
        v.sort_by(f64::total_cmp);
        lat.insert(route, v);
    }
    let requests: usize = lat.values().map(Vec::len).sum();
    println!("route      count     p50 ms   p95 ms   p99 ms   max ms");
    for route in ROUTES {
        let v = &lat[route];
        println!(
            "{route:<9} {:>6} {:>10.2} {:>8.2} {:>8.2} {:>8.2}",
            v.len(),
            percentile(v, 50.0),
            percentile(v, 95.0),
            percentile(v, 99.0),
            v.last().copied().unwrap_or(0.0)
        );
    }
    let report = LoadReport {
        annotators: args.annotators,
        seconds: elapsed,
        project,
        labels_acked: acked.len(),
        labels_stored: stored_n,
        duplicates,
        missing,
        errors: all.errors,
        retries: all.retries,
        labels_per_s: acked.len() as f64 / elapsed,
        requests_per_s: requests as f64 / elapsed,
        p50_ms_label: percentile(&lat["label"], 50.0),
        p95_ms_label: percentile(&lat["label"], 95.0),
        p99_ms_label: percentile(&lat["label"], 99.0),
        p99_ms_next: percentile(&lat["next"], 99.0),
        p99_ms_segments: percentile(&lat["segments"], 99.0),
    };
    println!(
        "{} labels in {:.1} s ({:.0}/s), {} requests/s, {} errors",
        report.labels_acked,
        elapsed,
        report.labels_per_s,
        report.requests_per_s as u64,
        report.errors
    );
    Ok(report)
}

/// Reads a whole answer without decoding it: a browser's decoding happens on its own machine,
/// while this tool shares the server's cores, so it checks only that the data came.
async fn fully_read(r: reqwest::Response) -> bool {
    let status = r.status();
    matches!(r.bytes().await, Ok(b) if status.is_success() && !b.is_empty())
}

/// Think time: exponential with mean `ms` (none for 0).
async fn think(rng: &mut impl Rng, ms: u64) {
    if ms > 0 {
        let u: f64 = rng.gen_range(f64::EPSILON..1.0);
        let wait = -(ms as f64) * u.ln();
        tokio::time::sleep(Duration::from_secs_f64(wait.min(ms as f64 * 10.0) / 1000.0)).await;
    }
}

async fn annotate(
    me: reqwest::Client,
    base: String,
    project: i32,
    index: u64,
    think_ms: u64,
    deadline: Instant,
) -> Tally {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(index);
    let mut tally = Tally::default();
    let timed = |tally: &mut Tally, route: &'static str, t: Instant| {
        tally
            .latency
            .entry(route)
            .or_default()
            .push(t.elapsed().as_secs_f64() * 1000.0);
    };
    while Instant::now() < deadline {
        let t = Instant::now();
        let next = me
            .get(format!("{base}/api/v1/projects/{project}/next"))
            .send()
            .await;
        let next = match next {
            Ok(r) => ok_json(r).await,
            Err(e) => Err(e.into()),
        };
        timed(&mut tally, "next", t);
        let Ok(next) = next else {
            tally.errors += 1;
            // A server that is down (restarting) refuses at once: do not spin.
            tokio::time::sleep(Duration::from_millis(100)).await;
            continue;
        };
        let Some(q) = next["query"]["id"].as_i64() else {
            break; // the project is done
        };
        let t = Instant::now();
        let segs = me
            .get(format!("{base}/api/v1/queries/{q}/segments"))
            .send()
            .await;
        let ok = match segs {
            Ok(r) => fully_read(r).await,
            Err(_) => false,
        };
        timed(&mut tally, "segments", t);
        if !ok {
            tally.errors += 1;
            tokio::time::sleep(Duration::from_millis(100)).await;
            continue;
        }
        think(&mut rng, think_ms).await;
        let label = match rng.gen_range(0..3) {
            0 => json!([1, 0]),
            1 => json!([0, 1]),
            _ => json!([0.5, 0.5]),
        };
        let key = format!("load-{project}-{index}-{q}-{:016x}", rng.r#gen::<u64>());
        // Until the server answers: a lost answer is retried under the same key, and the store
        // returns the label it already has instead of making a second one.
        for attempt in 0..20 {
            let t = Instant::now();
            let r = me
                .post(format!("{base}/api/v1/queries/{q}/labels"))
                .json(&json!({"label": label, "idempotency_key": key}))
                .send()
                .await;
            let r = match r {
                Ok(r) => ok_json(r).await,
                Err(e) => Err(e.into()),
            };
            timed(&mut tally, "label", t);
            match r {
                Ok(v) => {
                    if let Some(id) = v["id"].as_i64() {
                        tally.acked.push(id);
                    }
                    break;
                }
                Err(_) => {
                    tally.errors += 1;
                    tally.retries += 1;
                    tokio::time::sleep(Duration::from_millis(50 << attempt.min(5))).await;
                }
            }
        }
        think(&mut rng, think_ms).await;
    }
    tally
}
