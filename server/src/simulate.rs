//! `unirlhf simulate-annotators`: script teachers standing in for a crowd. Each simulated
//! annotator is a real account that logs in and labels through the REST API like a browser
//! (next → segments → label), answering comparative queries by the dataset's ground-truth
//! return with a given share of flipped answers. An admin API token creates the accounts and reads the true rewards, which
//! annotators never see. Used by CI for the online loop and by crowd tests.

use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use rand::{Rng, SeedableRng};
use serde_json::{Value, json};

/// What to simulate.
#[derive(Clone, Debug, clap::Args)]
pub struct SimulateArgs {
    /// The server, e.g. http://127.0.0.1:3000.
    #[arg(long)]
    pub url: String,
    /// The project's id.
    #[arg(long)]
    pub project: i32,
    /// How many annotators label in parallel.
    #[arg(long, default_value_t = 3)]
    pub count: usize,
    /// Share of answers flipped.
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Stop after this many labels per annotator (default: until the queue is empty).
    #[arg(long)]
    pub max_labels: Option<usize>,
    /// Keep polling for new queries this long after the queue runs dry (online runs).
    #[arg(long, default_value_t = 0)]
    pub wait_seconds: u64,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// An admin's API token (`POST /api/v1/tokens`).
    #[arg(long, env = "UNIRLHF_TOKEN", hide_env_values = true)]
    pub token: String,
}

/// What the simulated crowd did.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SimulateReport {
    pub annotators: usize,
    pub labels: usize,
    /// Answers deliberately made wrong.
    pub flipped: usize,
    pub errors: usize,
    pub seconds: f64,
}

/// The comparative answer of a script teacher: the segment with the larger return, equal
/// when the returns match to 1e-6.
pub fn compare(return_0: f64, return_1: f64) -> Value {
    if (return_0 - return_1).abs() <= 1e-6 * return_0.abs().max(return_1.abs()).max(1.0) {
        json!([0.5, 0.5])
    } else if return_0 > return_1 {
        json!([1, 0])
    } else {
        json!([0, 1])
    }
}

/// An HTTP client that sends `token` as its bearer token.
pub(crate) fn admin_client(token: &str) -> anyhow::Result<reqwest::Client> {
    let mut h = reqwest::header::HeaderMap::new();
    h.insert(
        reqwest::header::AUTHORIZATION,
        format!("Bearer {token}")
            .parse()
            .context("the token is not a valid header value")?,
    );
    Ok(reqwest::Client::builder().default_headers(h).build()?)
}

/// Creates annotator `name` (random password) as a member of `project` and returns a client
/// logged in as it, holding its session cookie.
pub(crate) async fn fresh_annotator(
    admin: &reqwest::Client,
    base: &str,
    project: i32,
    name: &str,
) -> anyhow::Result<reqwest::Client> {
    let password = format!("{:032x}", rand::thread_rng().r#gen::<u128>());
    ok_json(
        admin
            .post(format!("{base}/api/v1/users"))
            .json(
                &json!({"name": name, "password": password, "role": "annotator",
                "projects": [project]}),
            )
            .send()
            .await?,
    )
    .await
    .with_context(|| format!("creating {name}"))?;
    let me = reqwest::Client::builder()
        .cookie_store(true)
        .pool_max_idle_per_host(4)
        .build()?;
    ok_json(
        me.post(format!("{base}/api/v1/auth/login"))
            .json(&json!({"name": name, "password": password}))
            .send()
            .await?,
    )
    .await
    .with_context(|| format!("logging in as {name}"))?;
    Ok(me)
}

pub async fn run(args: SimulateArgs) -> anyhow::Result<SimulateReport> {
    let started = Instant::now();
    let base = args.url.trim_end_matches('/').to_string();
    let admin = admin_client(&args.token)?;
    let p: Value = ok_json(
        admin
            .get(format!("{base}/api/v1/projects/{}", args.project))
            .send()
            .await?,
    )
    .await
    .context("reading the project")?;
    let kind = p["feedback_type"].as_str().unwrap_or_default();
    if kind != "comparative" {
        bail!(
            "simulate-annotators answers comparative queries by return; project {} is {kind}",
            args.project
        );
    }

    // Fresh accounts per run, so runs never share a queue position.
    let run_tag: u32 = rand::thread_rng().r#gen();
    let mut tasks = Vec::new();
    for i in 0..args.count {
        let name = format!("sim-{}-{run_tag:08x}-{i}", args.project);
        let me = fresh_annotator(&admin, &base, args.project, &name).await?;
        let (admin, base, args) = (admin.clone(), base.clone(), args.clone());
        tasks.push(tokio::spawn(async move {
            annotate(admin, me, base, args, i, name).await
        }));
    }
    let mut report = SimulateReport {
        annotators: args.count,
        labels: 0,
        flipped: 0,
        errors: 0,
        seconds: 0.0,
    };
    for t in tasks {
        let (labels, flipped, errors) = t.await??;
        report.labels += labels;
        report.flipped += flipped;
        report.errors += errors;
    }
    report.seconds = started.elapsed().as_secs_f64();
    Ok(report)
}

/// One annotator's session: labels until the queue is empty (and stays empty for
/// `wait_seconds`) or `max_labels` is reached. Returns (labels, flipped, errors).
async fn annotate(
    admin: reqwest::Client,
    me: reqwest::Client,
    base: String,
    args: SimulateArgs,
    index: usize,
    name: String,
) -> anyhow::Result<(usize, usize, usize)> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.seed.wrapping_add(index as u64));
    let (mut labels, mut flipped, mut errors) = (0, 0, 0);
    let mut idle_since: Option<Instant> = None;
    while args.max_labels.is_none_or(|m| labels < m) {
        if errors > 100 {
            bail!("{name}: more than 100 failed requests");
        }
        let next: Value = match ok_json(
            me.get(format!("{base}/api/v1/projects/{}/next", args.project))
                .send()
                .await?,
        )
        .await
        {
            Ok(v) => v,
            Err(_) => {
                errors += 1;
                tokio::time::sleep(Duration::from_millis(100)).await;
                continue;
            }
        };
        let Some(q) = next["query"]["id"].as_i64() else {
            let since = *idle_since.get_or_insert_with(Instant::now);
            if since.elapsed() >= Duration::from_secs(args.wait_seconds) {
                break;
            }
            tokio::time::sleep(Duration::from_millis(250)).await;
            continue;
        };
        idle_since = None;
        // The true rewards, which only an admin may read.
        let segs: Value = ok_json(
            admin
                .get(format!("{base}/api/v1/queries/{q}/segments"))
                .send()
                .await?,
        )
        .await
        .with_context(|| format!("reading query {q}"))?;
        let returns: Vec<f64> = segs["segments"]
            .as_array()
            .map(|s| s.iter().map(segment_return).collect::<anyhow::Result<_>>())
            .transpose()?
            .unwrap_or_default();
        let [a, b] = returns[..] else {
            bail!("query {q} does not show two segments");
        };
        let truth = compare(a, b);
        let wrong = rng.gen_bool(args.noise.clamp(0.0, 1.0));
        let label = if wrong {
            json!([truth[1], truth[0]])
        } else {
            truth
        };
        flipped += usize::from(wrong);
        let key = format!("sim-{name}-{q}");
        let r = me
            .post(format!("{base}/api/v1/queries/{q}/labels"))
            .json(&json!({"label": label, "idempotency_key": key}))
            .send()
            .await?;
        match ok_json(r).await {
            Ok(_) => labels += 1,
            Err(_) => errors += 1,
        }
    }
    Ok((labels, flipped, errors))
}

/// The sum of a segment's `rewards`.
fn segment_return(s: &Value) -> anyhow::Result<f64> {
    let b64 = s["rewards"]
        .as_str()
        .context("the segment has no rewards: is the token an admin's?")?;
    let r = app::wire::decode_f32(b64).map_err(anyhow::Error::msg)?;
    Ok(r.iter().map(|&x| f64::from(x)).sum())
}

/// The JSON body of a 2xx answer (`null` when empty), else an error with the server's reason.
pub(crate) async fn ok_json(r: reqwest::Response) -> anyhow::Result<Value> {
    let status = r.status();
    let text = r.text().await?;
    if !status.is_success() {
        let reason = serde_json::from_str::<Value>(&text)
            .ok()
            .and_then(|v| v["error"].as_str().map(str::to_string))
            .unwrap_or(text);
        bail!("the server answered {status}: {reason}");
    }
    Ok(if text.is_empty() {
        Value::Null
    } else {
        serde_json::from_str(&text)?
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn teachers_answer_by_return() {
        assert_eq!(compare(-1.0, -2.0), json!([1, 0]));
        assert_eq!(compare(0.5, 3.0), json!([0, 1]));
        assert_eq!(compare(2.0, 2.0), json!([0.5, 0.5]));
    }
}
