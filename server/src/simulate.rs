//! `unirlhf simulate-annotators`: script teachers standing in for a crowd. Each simulated
//! annotator is a real account that logs in and labels through the REST API like a browser
//! (next → segments → label) by the dataset's ground-truth return: comparative queries by the
//! larger return, evaluative ones by the return's quantile among random segments of the
//! dataset (so every rating level is used about equally), with a given share of wrong answers.
//! An admin API token creates the accounts and reads the true rewards, which annotators never
//! see. Used by CI for the online loop and by crowd tests.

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
    /// Share of wrong answers (comparative: the other side; evaluative: another level).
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

/// How a script teacher answers.
#[derive(Clone, Debug, PartialEq)]
pub enum Teacher {
    /// Comparative: the larger return ([`compare`]).
    Compare,
    /// Evaluative: the level is the number of `cuts` (ascending returns) at or below the
    /// segment's return.
    Rate { cuts: Vec<f64> },
}

impl Teacher {
    /// Rating cuts that split `returns` into `levels` groups of equal size (quantiles).
    pub fn rate_by_quantiles(mut returns: Vec<f64>, levels: usize) -> Teacher {
        returns.sort_by(f64::total_cmp);
        let n = returns.len();
        let cuts = (1..levels)
            .filter_map(|k| {
                returns
                    .get((k * n / levels).min(n.saturating_sub(1)))
                    .copied()
            })
            .collect();
        Teacher::Rate { cuts }
    }

    fn levels(&self) -> usize {
        match self {
            Teacher::Compare => 0,
            Teacher::Rate { cuts } => cuts.len() + 1,
        }
    }

    /// The true answer for the returns of the query's segments, or `None` when the query
    /// shows a different number of segments than this feedback type has.
    pub fn truth(&self, returns: &[f64]) -> Option<Value> {
        match (self, returns) {
            (Teacher::Compare, [a, b]) => Some(compare(*a, *b)),
            (Teacher::Rate { cuts }, [r]) => Some(json!(cuts.iter().filter(|&&c| c <= *r).count())),
            _ => None,
        }
    }

    /// A wrong answer instead of `truth`: the other side (a tie stays a tie), or another level.
    fn wrong(&self, truth: Value, rng: &mut impl Rng) -> Value {
        match self {
            Teacher::Compare => json!([truth[1], truth[0]]),
            Teacher::Rate { .. } => {
                let n = self.levels();
                let t = truth.as_u64().unwrap_or(0) as usize;
                if n < 2 {
                    return truth;
                }
                let other = rng.gen_range(0..n - 1);
                json!(if other >= t { other + 1 } else { other })
            }
        }
    }
}

/// Segments sampled to place an evaluative teacher's rating cuts.
const RATING_SAMPLE: usize = 200;

/// The teacher for project `p`: evaluative projects sample random segments of the dataset
/// (with the project's segment length) for their returns.
async fn teacher_for(
    admin: &reqwest::Client,
    base: &str,
    p: &Value,
    seed: u64,
) -> anyhow::Result<Teacher> {
    match p["feedback_type"].as_str().unwrap_or_default() {
        "comparative" => Ok(Teacher::Compare),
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
                returns.push(segment_return(&seg)?);
            }
            Ok(Teacher::rate_by_quantiles(returns, levels))
        }
        other => bail!(
            "simulate-annotators answers comparative and evaluative queries by return; project {} \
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
    let teacher = teacher_for(&admin, &base, &p, args.seed).await?;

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
        let returns: Vec<f64> = segs["segments"]
            .as_array()
            .map(|s| s.iter().map(segment_return).collect::<anyhow::Result<_>>())
            .transpose()?
            .unwrap_or_default();
        let Some(truth) = teacher.truth(&returns) else {
            bail!("query {q} shows {} segments", returns.len());
        };
        let wrong = rng.gen_bool(args.noise.clamp(0.0, 1.0));
        let label = if wrong {
            teacher.wrong(truth, &mut rng)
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

    #[test]
    fn raters_use_every_level_about_equally() {
        let t = Teacher::rate_by_quantiles((0..300).map(f64::from).collect(), 3);
        assert_eq!(
            t,
            Teacher::Rate {
                cuts: vec![100.0, 200.0]
            }
        );
        let counts = (0..300).fold([0; 3], |mut c, r| {
            c[t.truth(&[f64::from(r)]).unwrap().as_u64().unwrap() as usize] += 1;
            c
        });
        assert_eq!(counts, [100, 100, 100]);
        assert_eq!(t.truth(&[-5.0]), Some(json!(0)));
        assert_eq!(t.truth(&[1e9]), Some(json!(2)));
        assert_eq!(t.truth(&[1.0, 2.0]), None, "a rating shows one segment");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for truth in 0..3u64 {
            for _ in 0..20 {
                let w = t.wrong(json!(truth), &mut rng).as_u64().unwrap();
                assert!(w < 3 && w != truth);
            }
        }
    }
}
