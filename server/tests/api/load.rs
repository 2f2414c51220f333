//! `unirlhf loadtest` against the real server: simulated annotators fetch, read and label for a
//! bounded time; every acknowledged label is in the store exactly once, and the report's last
//! line has the fields other tools read.

use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::json;
use server::loadtest::{LoadArgs, run};

#[tokio::test]
async fn loadtest_acknowledged_labels_are_stored_once() {
    let app = spawn(Backend::Sqlite).await;
    let (s, t) = post(
        &app.admin,
        app.at("/api/v1/tokens"),
        json!({"name": "load"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{t}");
    let report = run(LoadArgs {
        url: app.url.clone(),
        replicas: Vec::new(),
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

/// The real binary on a fixed port and database, with extra environment `env`; returns once
/// it listens.
pub(crate) async fn serve(
    port: u16,
    db: &str,
    dir: &std::path::Path,
    env: &[(&str, &str)],
) -> tokio::process::Child {
    use tokio::io::{AsyncBufReadExt, BufReader};
    let mut child = tokio::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(["serve", "--addr", &format!("127.0.0.1:{port}")])
        .envs(env.iter().copied())
        .env("DATABASE_URL", db)
        .env("UNIRLHF_ADMIN_PASSWORD", ADMIN_PASSWORD)
        .env("UNIRLHF_SITE_ROOT", dir.join("site"))
        .env("RUST_LOG", "error")
        .stdout(std::process::Stdio::piped())
        .kill_on_drop(true)
        .spawn()
        .expect("the unirlhf binary starts");
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let listening = async {
        while let Some(l) = lines.next_line().await.unwrap() {
            if l.contains("listening on") {
                return;
            }
        }
        panic!("the server exited before listening");
    };
    tokio::time::timeout(std::time::Duration::from_secs(60), listening)
        .await
        .expect("the server listens within a minute");
    // Keep draining its output so it never blocks on a full pipe.
    tokio::spawn(async move { while let Ok(Some(_)) = lines.next_line().await {} });
    child
}

/// A port nothing listens on now.
pub(crate) fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[tokio::test]
async fn kill_9_during_load_loses_no_acknowledged_label() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("fault.db");
    let db = format!("sqlite://{}?mode=rwc", file.display());
    let port = free_port();
    let url = format!("http://127.0.0.1:{port}");
    let mut server = serve(port, &db, dir.path(), &[]).await;
    let admin = login(&url, "admin", ADMIN_PASSWORD).await;
    let (s, t) = post(
        &admin,
        format!("{url}/api/v1/tokens"),
        json!({"name": "fault"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{t}");
    let load = tokio::spawn(run(LoadArgs {
        url: url.clone(),
        replicas: Vec::new(),
        annotators: 8,
        seconds: 7.0,
        think_ms: 5,
        project: None,
        queries: 5000,
        token: t["token"].as_str().unwrap().to_owned(),
    }));
    // Kill once labels are flowing (not after a guessed time: a slow machine may still be
    // creating the load's project then).
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    loop {
        let (_, projects) = get(&admin, format!("{url}/api/v1/projects")).await;
        let labels: i64 = projects
            .as_array()
            .map(|ps| {
                ps.iter()
                    .filter_map(|p| p["progress"]["total_labels"].as_i64())
                    .sum()
            })
            .unwrap_or(0);
        if labels >= 40 {
            break;
        }
        assert!(
            std::time::Instant::now() < deadline,
            "no labels under load in 60 s"
        );
        tokio::time::sleep(std::time::Duration::from_millis(50)).await;
    }
    server.kill().await.unwrap(); // SIGKILL: no shutdown, no flush
    let _server = serve(port, &db, dir.path(), &[]).await;
    let report = load.await.unwrap().unwrap();
    println!("{}", serde_json::to_string(&report).unwrap());
    assert!(report.errors > 0, "the clients saw the outage: {report:?}");
    assert!(report.labels_acked > 20, "{report:?}");
    assert_eq!(
        (report.missing, report.duplicates),
        (0, 0),
        "every acknowledged label survives, once: {report:?}"
    );
    assert_eq!(report.labels_stored, report.labels_acked, "{report:?}");
    let check = python(&format!(
        "import sqlite3; print(sqlite3.connect({:?}).execute('PRAGMA integrity_check').fetchone()[0])",
        file.display().to_string()
    ));
    assert_eq!(check.trim(), "ok");
}
