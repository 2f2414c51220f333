//! `simulate-annotators` against the real server: fresh accounts label a comparative project by
//! the true return until every query has its overlap, noise flips that share of answers, an
//! evaluative project gets ratings ordered by return, and other feedback types are refused with
//! a reason.

use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::json;
use server::simulate::{SimulateArgs, run};
use server::teacher::compare;

async fn admin_token(app: &TestApp) -> String {
    let (s, t) = post(&app.admin, app.at("/api/v1/tokens"), json!({"name": "sim"})).await;
    assert_eq!(s, StatusCode::CREATED, "{t}");
    t["token"].as_str().unwrap().to_owned()
}

async fn project(app: &TestApp, name: &str, kind: &str, overlap: i64) -> i32 {
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": name, "dataset_id": 1, "feedback_type": kind, "segment_length": 20,
            "num_queries": 15, "overlap": overlap}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    p["id"].as_i64().unwrap() as i32
}

/// How many of the project's labels differ from the script teacher's answer.
async fn wrong_labels(app: &TestApp, pid: i32) -> (usize, usize) {
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    let labels = labels.as_array().unwrap().clone();
    let mut wrong = 0;
    for l in &labels {
        let q = l["query_id"].as_i64().unwrap();
        let (_, segs) = get(&app.admin, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
        let ret = |i: usize| -> f64 {
            f32s(&segs["segments"][i]["rewards"])
                .iter()
                .map(|&r| f64::from(r))
                .sum()
        };
        let truth = compare(ret(0), ret(1), 0.0);
        wrong += usize::from(truth[0].as_f64() != l["label"][0].as_f64());
    }
    (labels.len(), wrong)
}

#[tokio::test]
async fn simulated_annotators_label_by_the_true_return() {
    let app = spawn(Backend::Sqlite).await;
    let token = admin_token(&app).await;
    let args = |project: i32, noise: f64| SimulateArgs {
        url: app.url.clone(),
        project,
        count: 3,
        noise,
        threshold: 0.0,
        max_labels: None,
        wait_seconds: 0,
        seed: 7,
        token: token.clone(),
    };

    let exact = project(&app, "exact", "comparative", 2).await;
    let report = run(args(exact, 0.0)).await.unwrap();
    assert_eq!(
        (report.annotators, report.labels, report.errors),
        (3, 30, 0),
        "{report:?}"
    );
    assert_eq!(report.flipped, 0);
    assert_eq!(wrong_labels(&app, exact).await, (30, 0));
    let (_, p) = get(&app.admin, app.at(&format!("/api/v1/projects/{exact}"))).await;
    assert_eq!(
        p["progress"]["complete_queries"], 15,
        "every query has its overlap"
    );

    let noisy = project(&app, "noisy", "comparative", 1).await;
    let report = run(args(noisy, 0.5)).await.unwrap();
    assert_eq!(report.labels, 15);
    let (n, wrong) = wrong_labels(&app, noisy).await;
    assert_eq!(n, 15);
    // A flipped tie stays a tie, so wrong answers are at most the flipped ones.
    assert!(
        wrong <= report.flipped && report.flipped > 0,
        "{wrong} {report:?}"
    );

    // Ratings by return quantile: a higher level never has a lower return, and each level is used.
    let ratings = project(&app, "ratings", "evaluative", 1).await;
    let report = run(args(ratings, 0.0)).await.unwrap();
    assert_eq!((report.labels, report.errors), (15, 0), "{report:?}");
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{ratings}/labels")),
    )
    .await;
    let mut by_level: Vec<(u64, f64)> = Vec::new();
    for l in labels.as_array().unwrap() {
        let q = l["query_id"].as_i64().unwrap();
        let (_, segs) = get(&app.admin, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
        let ret: f64 = f32s(&segs["segments"][0]["rewards"])
            .iter()
            .map(|&r| f64::from(r))
            .sum();
        by_level.push((l["label"].as_u64().expect("a level index"), ret));
    }
    by_level.sort_by(|a, b| a.1.total_cmp(&b.1));
    assert!(
        by_level.windows(2).all(|w| w[0].0 <= w[1].0),
        "levels follow returns: {by_level:?}"
    );
    let used: std::collections::BTreeSet<u64> = by_level.iter().map(|l| l.0).collect();
    assert!(
        used.len() >= 2 && used.iter().all(|&l| l < 3),
        "{by_level:?}"
    );

    // Key steps where the reward rises by more than the threshold, as the offline teacher.
    let keys = project(&app, "keys", "keypoint", 1).await;
    let mut keyed = args(keys, 0.0);
    keyed.threshold = 0.05;
    let report = run(keyed).await.unwrap();
    assert_eq!((report.labels, report.errors), (15, 0), "{report:?}");
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{keys}/labels")),
    )
    .await;
    for l in labels.as_array().unwrap() {
        let q = l["query_id"].as_i64().unwrap();
        let (_, segs) = get(&app.admin, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
        let rewards: Vec<f64> = f32s(&segs["segments"][0]["rewards"])
            .iter()
            .map(|&r| f64::from(r))
            .collect();
        assert_eq!(
            l["label"],
            json!(server::teacher::key_steps(&rewards, 0.05))
        );
    }
    // No rule for attribute strengths (the dataset has no attribute ground truth).
    let (s, attrs) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "attrs", "dataset_id": 1, "feedback_type": "attribute",
            "feedback_config": {"attributes": [{"name": "speed", "description": "how fast"}]},
            "segment_length": 20, "num_queries": 3}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{attrs}");
    let e = run(args(attrs["id"].as_i64().unwrap() as i32, 0.0))
        .await
        .unwrap_err();
    assert!(
        format!("{e:#}").contains("comparative, evaluative and keypoint"),
        "{e:#}"
    );
    let mut bad = args(exact, 0.0);
    bad.token = "not-a-token".into();
    let e = run(bad).await.unwrap_err();
    assert!(format!("{e:#}").contains("401"), "{e:#}");
}
