//! `unirlhf loadtest` against the real server: simulated annotators fetch, read and label for a
//! bounded time; every acknowledged label is in the store exactly once, and the report's last
//! line has the fields other tools read.

use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::json;
use server::loadtest::{LoadArgs, run};

#[tokio::test]
async fn loadtest_acknowledged_labels_are_stored_once() {
    let app = spawn(Backend::Sqlite).await.unwrap();
    let (s, t) = post(
        &app.admin,
        app.at("/api/v1/tokens"),
        json!({"name": "load"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{t}");
    let report = run(LoadArgs {
        url: app.url.clone(),
        annotators: 8,
        seconds: 2.0,
        think_ms: 0,
        project: None,
        queries: 5000,
        token: t["token"].as_str().unwrap().to_owned(),
    })
    .await
    .unwrap();
    println!("{}", serde_json::to_string(&report).unwrap());
    assert!(report.labels_acked > 20, "{report:?}");
    assert_eq!(report.labels_stored, report.labels_acked, "{report:?}");
    assert_eq!(
        (report.duplicates, report.missing, report.errors),
        (0, 0, 0)
    );
    assert!(report.p99_ms_label > 0.0 && report.p99_ms_label >= report.p50_ms_label);
    let v = serde_json::to_value(&report).unwrap();
    for key in [
        "annotators",
        "seconds",
        "labels_acked",
        "labels_stored",
        "duplicates",
        "errors",
        "labels_per_s",
        "p99_ms_label",
    ] {
        assert!(v.get(key).is_some(), "{key} missing from {v}");
    }
    // The labels are the project's, one per annotator and query.
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{}/labels", report.project)),
    )
    .await;
    assert_eq!(labels.as_array().unwrap().len(), report.labels_stored);
}
