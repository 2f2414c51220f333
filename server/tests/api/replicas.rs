//! Several server processes on one store, and servers that die mid-work. Two real `unirlhf
//! serve` replicas start together on one fresh PostgreSQL database (migrations and bootstrap
//! take turns), share sessions, hand out queries to annotators on both without ever leasing a
//! query past its overlap, and claim each training run exactly once. A training run whose
//! server is killed ends failed once its heartbeat is stale, and leaves no model to load.

use crate::helpers::*;
use crate::load::{free_port, serve};
use crate::training::wait_for_url;
use reqwest::StatusCode;
use serde_json::json;
use server::loadtest::{LoadArgs, run};
use std::collections::{HashMap, HashSet};
use std::time::Duration;

async fn admin_token(admin: &reqwest::Client, url: &str) -> String {
    let (s, t) = post(
        admin,
        format!("{url}/api/v1/tokens"),
        json!({"name": "replicas"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{t}");
    t["token"].as_str().unwrap().to_owned()
}

#[tokio::test]
async fn two_replicas_share_one_postgresql_database() {
    let dir = tempfile::tempdir().unwrap();
    let db = fresh_database(Backend::Postgres, dir.path()).await;
    let ports = [free_port(), free_port()];
    // Started together on an empty database: one migrates and bootstraps, the other waits.
    let (_a, _b) = tokio::join!(
        serve(ports[0], &db, dir.path(), &[]),
        serve(ports[1], &db, dir.path(), &[])
    );
    let urls = ports.map(|p| format!("http://127.0.0.1:{p}"));

    // One admin and one demo dataset, whichever replica made them; a session made on one
    // replica works on the other.
    let admin = login(&urls[0], "admin", ADMIN_PASSWORD).await;
    for url in &urls {
        let (s, me) = get(&admin, format!("{url}/api/v1/me")).await;
        assert_eq!((s, me["name"].clone()), (StatusCode::OK, json!("admin")));
        let (_, ds) = get(&admin, format!("{url}/api/v1/datasets")).await;
        assert_eq!(ds.as_array().unwrap().len(), 1, "{ds}");
    }
    let token = admin_token(&admin, &urls[0]).await;

    // Annotators on both replicas label one project at full speed.
    let (s, p) = post(
        &admin,
        format!("{}/api/v1/projects", urls[1]),
        json!({"name": "shared", "dataset_id": 1, "segment_length": 20, "num_queries": 400,
            "overlap": 2}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap() as i32;
    // One client spreads its annotators over both replicas.
    let r = run(LoadArgs {
        url: urls[0].clone(),
        replicas: vec![urls[1].clone()],
        annotators: 12,
        seconds: 4.0,
        think_ms: 0,
        project: Some(pid),
        queries: 0,
        token: token.clone(),
    })
    .await
    .unwrap();
    println!("both replicas: {}", serde_json::to_string(&r).unwrap());
    // A query leased past its overlap would surface as a refused label (409): an error.
    assert!(r.labels_acked > 40, "{r:?}");
    assert_eq!((r.errors, r.missing, r.duplicates), (0, 0, 0), "{r:?}");
    let (_, labels) = get(&admin, format!("{}/api/v1/projects/{pid}/labels", urls[0])).await;
    let labels = labels.as_array().unwrap();
    assert_eq!(labels.len(), r.labels_acked);
    let mut per_query: HashMap<i64, usize> = HashMap::new();
    let mut pairs = HashSet::new();
    for l in labels {
        *per_query
            .entry(l["query_id"].as_i64().unwrap())
            .or_default() += 1;
        assert!(pairs.insert((l["query_id"].clone(), l["annotator"].clone())));
    }
    assert!(
        per_query.values().all(|&n| n <= 2),
        "a query got more labels than its overlap"
    );
    // The counters that labels committing side by side keep are the stored labels' count.
    let (_, project) = get(&admin, format!("{}/api/v1/projects/{pid}", urls[1])).await;
    assert_eq!(
        (
            project["progress"]["total_labels"].as_u64(),
            project["progress"]["complete_queries"].as_u64()
        ),
        (
            Some(labels.len() as u64),
            Some(per_query.values().filter(|&&n| n == 2).count() as u64)
        ),
        "{project}"
    );
    // Queries are filled in order, two annotators each, across both replicas.
    let full = per_query.values().filter(|&&n| n == 2).count();
    assert!(
        full * 2 + 12 >= labels.len(),
        "{full} full queries of {}",
        labels.len()
    );

    // Training runs queued on either replica are each trained once, by one of the workers.
    let mut ids = Vec::new();
    for (i, url) in urls.iter().cycle().take(4).enumerate() {
        let (s, m) = post(
            &admin,
            format!("{url}/api/v1/reward-models"),
            json!({"project_id": pid, "kind": "mlp",
                "settings": {"epochs": 4, "ensemble_size": 1, "seed": i, "mlp": {"hidden": [16]}}}),
        )
        .await;
        assert_eq!(s, StatusCode::ACCEPTED, "{m}");
        ids.push(m["id"].as_i64().unwrap());
    }
    for id in ids {
        let m = wait_for_url(
            &admin,
            &urls[0],
            id,
            &["succeeded", "failed"],
            Duration::from_secs(120),
        )
        .await;
        assert_eq!(m["status"], "succeeded", "{m}");
        let epochs: Vec<i64> = m["epochs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["epoch"].as_i64().unwrap())
            .collect();
        assert_eq!(epochs.len(), 4, "one worker's epochs, once each: {m}");
        let distinct: HashSet<i64> = epochs.iter().copied().collect();
        assert_eq!(distinct.len(), 4, "{m}");
    }
}

#[tokio::test]
async fn a_training_run_killed_with_its_server_ends_failed() {
    let dir = tempfile::tempdir().unwrap();
    let db = format!(
        "sqlite://{}?mode=rwc",
        dir.path().join("crash.db").display()
    );
    let port = free_port();
    let url = format!("http://127.0.0.1:{port}");
    let env = [("UNIRLHF_TRAINING_STALE_SECS", "3")];
    let mut server = serve(port, &db, dir.path(), &env).await;
    let admin = login(&url, "admin", ADMIN_PASSWORD).await;
    let token = admin_token(&admin, &url).await;
    let report = run(LoadArgs {
        url: url.clone(),
        replicas: Vec::new(),
        annotators: 2,
        seconds: 1.0,
        think_ms: 0,
        project: Some(1),
        queries: 0,
        token,
    })
    .await
    .unwrap();
    assert!(report.labels_acked >= 2, "{report:?}");
    // Far more epochs than it will get.
    let (s, m) = post(
        &admin,
        format!("{url}/api/v1/reward-models"),
        json!({"project_id": 1, "kind": "mlp", "settings": {"epochs": 100000, "ensemble_size": 1}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{m}");
    let id = m["id"].as_i64().unwrap();
    wait_for_url(&admin, &url, id, &["running"], Duration::from_secs(60)).await;
    // Once it has recorded an epoch, kill the process mid-training.
    let deadline = std::time::Instant::now() + Duration::from_secs(60);
    loop {
        let (_, m) = get(&admin, format!("{url}/api/v1/reward-models/{id}")).await;
        if m["epochs"].as_array().is_some_and(|e| !e.is_empty()) {
            break;
        }
        assert!(
            std::time::Instant::now() < deadline,
            "no epoch in 60 s: {m}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    server.kill().await.unwrap();

    let _server = serve(port, &db, dir.path(), &env).await;
    let admin = login(&url, "admin", ADMIN_PASSWORD).await;
    let m = wait_for_url(
        &admin,
        &url,
        id,
        &["failed", "succeeded"],
        Duration::from_secs(30),
    )
    .await;
    assert_eq!(m["status"], "failed", "{m}");
    assert!(
        m["error"]
            .as_str()
            .unwrap_or_default()
            .contains("interrupted"),
        "{m}"
    );
    let r = admin
        .get(format!("{url}/api/v1/reward-models/{id}/artifact"))
        .send()
        .await
        .unwrap();
    assert!(
        r.status().is_client_error(),
        "no half-written model to download: {}",
        r.status()
    );
    let (s, e) = post(
        &admin,
        format!("{url}/api/v1/reward-models/{id}/predict"),
        json!({"observations": [[0.0, 0.0, 0.0, 0.0]], "actions": [[0.0, 0.0]]}),
    )
    .await;
    assert!(s.is_client_error(), "{s} {e}");
    // The restarted server trains the next run as usual.
    let (s, m) = post(
        &admin,
        format!("{url}/api/v1/reward-models"),
        json!({"project_id": 1, "kind": "mlp",
            "settings": {"epochs": 2, "ensemble_size": 1, "mlp": {"hidden": [8]}}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{m}");
    let m = wait_for_url(
        &admin,
        &url,
        m["id"].as_i64().unwrap(),
        &["succeeded", "failed"],
        Duration::from_secs(60),
    )
    .await;
    assert_eq!(m["status"], "succeeded", "{m}");
}
