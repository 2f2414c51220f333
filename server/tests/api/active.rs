//! Active query selection in rounds against the real server: a simulated crowd labels the
//! demo project by the true return, each completed round trains an ensemble on the worker and
//! appends the pairs it disagrees on, and — after the same number of labels — the reward model
//! of the actively chosen queries orders held-out segment pairs better than random ones do.

use crate::helpers::*;
use crate::training::wait_for;
use reqwest::StatusCode;
use serde_json::{Value, json};
use server::simulate::{SimulateArgs, run};
use std::collections::HashSet;
use std::time::Duration;

const BUDGET: i64 = 60;
const SEGMENT: i64 = 25;

async fn admin_token(app: &TestApp) -> String {
    let (s, t) = post(
        &app.admin,
        app.at("/api/v1/tokens"),
        json!({"name": "active"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{t}");
    t["token"].as_str().unwrap().to_owned()
}

async fn create(app: &TestApp, body: Value) -> (StatusCode, Value) {
    post(&app.admin, app.at("/api/v1/projects"), body).await
}

fn project_body(name: &str, sampler: &str, seed: i64) -> Value {
    let mut body = json!({"name": name, "dataset_id": 1, "sampler": sampler,
        "segment_length": SEGMENT, "num_queries": BUDGET, "overlap": 1, "seed": seed});
    if sampler != "random" {
        body["active"] = json!({"initial": 20, "per_round": 10, "pool": 100,
            "training": {"ensemble_size": 5, "epochs": 300, "lr": 1e-3, "mlp": {"hidden": [64, 64]}}});
    }
    body
}

/// Labels the project to its budget with one exact script teacher, who waits out the rounds.
async fn label_all(app: &TestApp, token: &str, project: i32, seed: u64) {
    let report = run(SimulateArgs {
        url: app.url.clone(),
        project,
        count: 1,
        noise: 0.0,
        threshold: 0.0,
        max_labels: Some(BUDGET as usize),
        // Generous: rounds train while the rest of the suite (both stores) shares the cores.
        wait_seconds: 600,
        seed,
        token: token.to_owned(),
    })
    .await
    .unwrap();
    assert_eq!(
        (report.labels, report.errors),
        (BUDGET as usize, 0),
        "{report:?}"
    );
}

/// What the final model of a project's labels learned about the true reward.
struct Quality {
    /// Held-out random segment pairs ordered as the true return orders them.
    pair_accuracy: f64,
    /// Pearson correlation of learned and true per-step rewards over the whole dataset.
    pearson: f64,
}

type Metric = fn(&Quality) -> f64;

/// Trains the same final model on a project's labels and reads its report.
async fn final_quality(app: &TestApp, project: i32, seed: i64) -> Quality {
    let (s, run) = post(
        &app.admin,
        app.at("/api/v1/reward-models"),
        json!({"project_id": project, "kind": "mlp",
            "settings": {"ensemble_size": 3, "epochs": 300, "lr": 1e-3, "seed": seed, "val_fraction": 0.0,
                "mlp": {"hidden": [64, 64]}}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{run}");
    let done = wait_for(
        app,
        run["id"].as_i64().unwrap(),
        &["succeeded", "failed"],
        Duration::from_secs(600),
    )
    .await;
    assert_eq!(done["status"], "succeeded", "{done}");
    assert_eq!(
        done["round"],
        Value::Null,
        "a run started by hand has no round"
    );
    Quality {
        pair_accuracy: done["report"]["truth_accuracy"].as_f64().unwrap(),
        pearson: done["report"]["pearson"].as_f64().unwrap(),
    }
}

async fn pairs(app: &TestApp, project: i32) -> Vec<(i64, i64)> {
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{project}/labels")),
    )
    .await;
    let mut out = Vec::new();
    for l in labels.as_array().unwrap() {
        let q = l["query_id"].as_i64().unwrap();
        let (_, info) = get(&app.admin, app.at(&format!("/api/v1/queries/{q}"))).await;
        let starts: Vec<i64> = info["segments"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v["start"].as_i64().unwrap())
            .collect();
        out.push((starts[0], starts[1]));
    }
    out
}

#[tokio::test]
async fn active_rounds_beat_random_with_a_script_teacher() {
    let app = spawn(Backend::Sqlite).await;
    let token = admin_token(&app).await;
    let (mut random, mut active) = (Vec::new(), Vec::new());
    for seed in [1i64, 2, 3] {
        let (s, r) = create(
            &app,
            project_body(&format!("random-{seed}"), "random", seed),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED, "{r}");
        let (s, a) = create(
            &app,
            project_body(&format!("active-{seed}"), "disagreement", seed),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED, "{a}");
        assert_eq!(a["active"]["initial"], 20);
        assert_eq!(
            a["progress"]["total_queries"], 20,
            "only the random first round"
        );
        let (rid, aid) = (
            r["id"].as_i64().unwrap() as i32,
            a["id"].as_i64().unwrap() as i32,
        );

        label_all(&app, &token, rid, seed as u64).await;
        label_all(&app, &token, aid, seed as u64).await;

        // Four rounds of ten after the first twenty, each trained once and finished.
        let (_, runs) = get(&app.admin, app.at("/api/v1/reward-models")).await;
        let rounds: Vec<&Value> = runs
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| m["project_id"] == aid)
            .collect();
        let mut numbers: Vec<i64> = rounds
            .iter()
            .map(|m| m["round"].as_i64().unwrap())
            .collect();
        numbers.sort_unstable();
        assert_eq!(numbers, vec![1, 2, 3, 4], "{runs}");
        assert!(rounds.iter().all(|m| m["status"] == "succeeded"), "{runs}");
        let (_, p) = get(&app.admin, app.at(&format!("/api/v1/projects/{aid}"))).await;
        assert_eq!(p["progress"]["total_queries"], BUDGET, "{p}");
        assert_eq!(p["progress"]["complete_queries"], BUDGET, "{p}");
        let chosen = pairs(&app, aid).await;
        let distinct: HashSet<(i64, i64)> =
            chosen.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
        assert_eq!(distinct.len(), BUDGET as usize, "no pair asked twice");
        // The annotator is told when a round is still choosing queries, not that all is done.
        let (_, next) = get(&app.admin, app.at(&format!("/api/v1/projects/{aid}/next"))).await;
        assert_eq!(
            (next["query"].clone(), next["more_coming"].clone()),
            (Value::Null, json!(false))
        );

        random.push(final_quality(&app, rid, seed).await);
        active.push(final_quality(&app, aid, seed).await);
    }
    let mean = |v: &[Quality], f: Metric| v.iter().map(f).sum::<f64>() / v.len() as f64;
    let each = |v: &[Quality], f: Metric| {
        v.iter()
            .map(|q| format!("{:.3}", f(q)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let acc: Metric = |q| q.pair_accuracy;
    let r: Metric = |q| q.pearson;
    println!(
        "after {BUDGET} labels, seeds 1-3: held-out pair accuracy random {:.1} % [{}], \
         disagreement {:.1} % [{}]; reward correlation random {:.3} [{}], disagreement {:.3} [{}]",
        100.0 * mean(&random, acc),
        each(&random, acc),
        100.0 * mean(&active, acc),
        each(&active, acc),
        mean(&random, r),
        each(&random, r),
        mean(&active, r),
        each(&active, r),
    );
    // Rounds and the final model train enough to use their few labels (with ≤ 64 labels an
    // epoch is one batch: 300 Adam steps at 1e-3, not 60 at 3e-4). Then the actively chosen
    // labels order held-out random pairs better than as many random labels do, on average
    // over the seeds, and teach the reward's shape about as well.
    assert!(
        mean(&active, acc) > mean(&random, acc),
        "pair accuracy: active [{}] vs random [{}]",
        each(&active, acc),
        each(&random, acc)
    );
    assert!(
        mean(&active, r) > mean(&random, r) - 0.05,
        "correlation: active [{}] vs random [{}]",
        each(&active, r),
        each(&random, r)
    );
}

#[tokio::test]
async fn active_settings_are_checked() {
    let app = spawn(Backend::Sqlite).await;
    let bad = [
        (
            json!({"name": "x", "dataset_id": 1, "sampler": "entropy", "segment_length": 20,
                "num_queries": 30, "feedback_type": "evaluative"}),
            "comparative",
        ),
        (
            json!({"name": "x", "dataset_id": 1, "sampler": "random", "segment_length": 20,
                "num_queries": 30, "active": {"initial": 5}}),
            "apply to",
        ),
        (
            json!({"name": "x", "dataset_id": 1, "sampler": "entropy", "segment_length": 20,
                "num_queries": 30, "active": {"initial": 1}}),
            "initial",
        ),
        (
            json!({"name": "x", "dataset_id": 1, "sampler": "entropy", "segment_length": 20,
                "num_queries": 30, "active": {"per_round": 10, "pool": 5}}),
            "pool",
        ),
        (
            json!({"name": "x", "dataset_id": 1, "sampler": "entropy", "segment_length": 20,
                "num_queries": 30, "active": {"training": {"epochs": "many"}}}),
            "active.training",
        ),
        (
            json!({"name": "x", "dataset_id": 1, "sampler": "bald", "segment_length": 20,
                "num_queries": 30}),
            "disagreement",
        ),
    ];
    for (body, needle) in bad {
        let (s, e) = create(&app, body.clone()).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body} → {e}");
        let msg = e["error"].as_str().unwrap();
        assert!(msg.contains(needle), "{msg} should mention {needle}");
    }
    let (_, list) = get(&app.admin, app.at("/api/v1/projects")).await;
    assert_eq!(
        list.as_array().unwrap().len(),
        1,
        "only the demo project: {list}"
    );
    // Defaults fill in; a budget below `initial` caps the first round.
    let (s, p) = create(
        &app,
        json!({"name": "small", "dataset_id": 1, "sampler": "entropy", "segment_length": 20,
            "num_queries": 8}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    assert_eq!(p["active"]["initial"], 8);
    assert_eq!(p["active"]["per_round"], 10);
    assert_eq!(p["progress"]["total_queries"], 8);
}

#[tokio::test]
async fn custom_scores_choose_the_queries() {
    let app = spawn(Backend::Sqlite).await;
    let (s, p) = create(
        &app,
        json!({"name": "custom", "dataset_id": 1, "sampler": "custom", "segment_length": 20,
            "num_queries": 8, "active": {"initial": 2}, "seed": 5}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap() as i32;
    let url = app.at(&format!("/api/v1/projects/{pid}/candidates"));
    let first = pairs_of_queries(&app, pid).await;
    assert_eq!(first.len(), 2, "the random first queries");
    // Episodes are 100 steps: starts 0..=80 fit. Scores name the order; (300, 400) shares
    // segment 300 with the best pair, and one candidate repeats an existing query.
    let (a, b) = first[0];
    let body = json!({"take": 3, "candidates": [
        {"starts": [100, 200], "score": 0.1},
        {"starts": [300, 500], "score": 0.9},
        {"starts": [300, 400], "score": 0.8},
        {"starts": [600, 700], "score": 0.5},
        {"starts": [b, a], "score": 99.0},
    ]});
    let (s, added) = post(&app.admin, url.clone(), body).await;
    assert_eq!(s, StatusCode::CREATED, "{added}");
    assert_eq!(
        added["added"],
        json!([[300, 500], [600, 700], [100, 200]]),
        "{added}"
    );
    assert_eq!(added["remaining"], 3);
    assert_eq!(pairs_of_queries(&app, pid).await.len(), 5);

    // The budget caps a post; bad candidates fail it whole, named by index.
    for (body, needle) in [
        (
            json!({"take": 1, "candidates": [{"starts": [0, 90], "score": 1.0}]}),
            "candidates[0]",
        ),
        (
            json!({"take": 1, "candidates": [{"starts": [0, 100], "score": 1.0},
            {"starts": [5, 5], "score": 1.0}]}),
            "candidates[1]",
        ),
        (
            json!({"take": 0, "candidates": [{"starts": [0, 100], "score": 1.0}]}),
            "take",
        ),
        (json!({"take": 1, "candidates": []}), "1 to 100000"),
    ] {
        let (s, e) = post(&app.admin, url.clone(), body).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
        assert!(e["error"].as_str().unwrap().contains(needle), "{e}");
    }
    let many: Vec<Value> = (0..10)
        .map(|i| json!({"starts": [1000 + i * 100, 2000 + i * 100], "score": f64::from(i)}))
        .collect();
    let (s, added) = post(
        &app.admin,
        url.clone(),
        json!({"take": 10, "candidates": many}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{added}");
    assert_eq!(
        added["added"],
        json!([[1900, 2900], [1800, 2800], [1700, 2700]]),
        "the three best fill the budget"
    );
    assert_eq!(added["remaining"], 0);

    // Admins only; other samplers have no candidates.
    let ann = app.annotator("ann", &[i64::from(pid)]).await;
    let (s, _) = post(
        &ann,
        url,
        json!({"take": 1, "candidates": [{"starts": [0, 100], "score": 1.0}]}),
    )
    .await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, e) = post(
        &app.admin,
        app.at("/api/v1/projects/1/candidates"),
        json!({"take": 1, "candidates": [{"starts": [0, 100], "score": 1.0}]}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    assert!(
        e["error"].as_str().unwrap().contains("custom sampler"),
        "{e}"
    );
}

/// Every query's pair of starts, in ordinal order (read as the admin's expert queue does).
async fn pairs_of_queries(app: &TestApp, pid: i32) -> Vec<(i64, i64)> {
    let mut out = Vec::new();
    let mut after: Option<i64> = None;
    loop {
        let url = match after {
            Some(q) => format!("/api/v1/projects/{pid}/expert-queue?after={q}"),
            None => format!("/api/v1/projects/{pid}/expert-queue"),
        };
        let (_, next) = get(&app.admin, app.at(&url)).await;
        let Some(q) = next["query"]["id"].as_i64() else {
            return out;
        };
        let s = &next["query"]["segments"];
        out.push((
            s[0]["start"].as_i64().unwrap(),
            s[1]["start"].as_i64().unwrap(),
        ));
        after = Some(q);
    }
}
