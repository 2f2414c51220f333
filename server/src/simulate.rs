//! `unirlhf simulate-annotators`: scripted teachers ([`crate::teacher`]) standing in for a
//! crowd. Each simulated annotator is a real account that logs in and labels through the REST
//! API like a browser (next → segments → label) by the dataset's ground truth: comparative
//! queries by the larger return (ties within `--threshold`), evaluative ones by the return's
//! quantile among random segments of the dataset (so every rating level is used about
//! equally), keypoint ones by reward rises, with a given share of wrong answers.
//! An admin API token creates the accounts and reads the true rewards, which annotators never
//! see. Used by CI for the online loop and by crowd tests.

use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use rand::{Rng, SeedableRng};
use serde_json::{Value, json};

use crate::teacher::Teacher;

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
    /// Share of wrong answers (comparative: the other side; evaluative: another level).
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Comparative: returns this close count as equal (the reference: 10 for MuJoCo
    /// locomotion, 0 for sparse rewards).
    #[arg(long, default_value_t = 0.0)]
    pub threshold: f64,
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

/// Segments sampled to place an evaluative teacher's rating cuts.
const RATING_SAMPLE: usize = 200;

/// The teacher for project `p`: evaluative projects sample random segments of the dataset
/// (with the project's segment length) for their returns.
async fn teacher_for(
    admin: &reqwest::Client,
    base: &str,
    p: &Value,
    args: &SimulateArgs,
) -> anyhow::Result<Teacher> {
    let seed = args.seed;
    match p["feedback_type"].as_str().unwrap_or_default() {
        "comparative" => Ok(Teacher::Compare {
            threshold: args.threshold,
        }),
        "evaluative" => {
            let levels = p["feedback_config"]["rating_levels"]
                .as_array()
                .map_or(0, Vec::len);
            // An empty list means the default bad / average / good.
            let levels = if levels == 0 { 3 } else { levels };
            let length = p["segment_length"].as_i64().unwrap_or(0).max(1);
            let d: Value = ok_json(
                admin
                    .get(format!("{base}/api/v1/datasets/{}", p["dataset_id"]))
                    .send()
                    .await?,
            )
            .await
            .context("reading the project's dataset")?;
            let steps = d["num_steps"].as_i64().unwrap_or(0);
            if steps < length {
                bail!("the dataset has fewer steps than one segment");
            }
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
            let mut returns = Vec::with_capacity(RATING_SAMPLE);
            for _ in 0..RATING_SAMPLE {
                let start = rng.gen_range(0..=steps - length);
                let seg: Value = ok_json(
                    admin
                        .get(format!(
                            "{base}/api/v1/datasets/{}/segments?start={start}&length={length}",
                            p["dataset_id"]
                        ))
                        .send()
                        .await?,
                )
                .await
                .context("sampling segments for the rating cuts")?;
                returns.push(segment_rewards(&seg)?.iter().sum());
            }
            Ok(Teacher::rate_by_quantiles(returns, levels))
        }
        "keypoint" => Ok(Teacher::Keypoints {
            threshold: args.threshold,
        }),
        other => bail!(
            "simulate-annotators answers comparative, evaluative and keypoint queries; project {} \
             is {other}",
            p["id"]
        ),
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
) -> anyhow::Result<(reqwest::Client, i64)> {
    let password = format!("{:032x}", rand::thread_rng().r#gen::<u128>());
    let created = ok_json(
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
    let id = created["id"]
        .as_i64()
        .with_context(|| format!("the server gave {name} no id"))?;
    Ok((me, id))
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
    let teacher = teacher_for(&admin, &base, &p, &args).await?;

    // Fresh accounts per run, so runs never share a queue position.
    let run_tag: u32 = rand::thread_rng().r#gen();
    let mut tasks = Vec::new();
    for i in 0..args.count {
        let name = format!("sim-{}-{run_tag:08x}-{i}", args.project);
        let (me, user_id) = fresh_annotator(&admin, &base, args.project, &name).await?;
        let (admin, base, args, teacher) =
            (admin.clone(), base.clone(), args.clone(), teacher.clone());
        tasks.push(tokio::spawn(async move {
            annotate(admin, (me, user_id), base, args, teacher, i, name).await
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
    (me, user_id): (reqwest::Client, i64),
    base: String,
    args: SimulateArgs,
    teacher: Teacher,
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
        // The true rewards, which only an admin may read, of the query behind the
        // annotator's own number for it.
        let real: Value = ok_json(
            admin
                .get(format!("{base}/api/v1/users/{user_id}/queries/{q}"))
                .send()
                .await?,
        )
        .await
        .with_context(|| format!("resolving query number {q}"))?;
        let real = real["id"].as_i64().context("a query without an id")?;
        let segs: Value = ok_json(
            admin
                .get(format!("{base}/api/v1/queries/{real}/segments"))
                .send()
                .await?,
        )
        .await
        .with_context(|| format!("reading query {q}"))?;
        let rewards: Vec<Vec<f64>> = segs["segments"]
            .as_array()
            .map(|s| s.iter().map(segment_rewards).collect::<anyhow::Result<_>>())
            .transpose()?
            .unwrap_or_default();
        let shown: Vec<&[f64]> = rewards.iter().map(Vec::as_slice).collect();
        let Some(truth) = teacher.truth(&shown) else {
            bail!("query {q} shows {} segments", rewards.len());
        };
        let length = rewards.first().map_or(0, |r| r.len() as i64);
        let wrong = rng.gen_bool(args.noise.clamp(0.0, 1.0));
        let label = if wrong {
            teacher.wrong(truth, length, &mut rng)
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

/// A segment's per-step `rewards`.
fn segment_rewards(s: &Value) -> anyhow::Result<Vec<f64>> {
    let b64 = s["rewards"]
        .as_str()
        .context("the segment has no rewards: is the token an admin's?")?;
    let r = app::wire::decode_f32(b64).map_err(anyhow::Error::msg)?;
    Ok(r.iter().map(|&x| f64::from(x)).collect())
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
