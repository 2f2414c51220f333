//! Store-level checks on both backends: migrations run up, down and up again, the app starts
//! on the result with the demo project, and the label counters are backfilled from the labels.

use crate::both_backends;
use crate::helpers::*;
use migrations::{Migrator, MigratorTrait};
use reqwest::StatusCode;

async fn migrations_round_trip(backend: Backend) {
    let dir = tempfile::tempdir().unwrap();
    let url = fresh_database(backend, dir.path()).await;
    // One connection: the round trip checks the migrations, and on SQLite a pool can run a
    // `DROP` on one connection while another still holds the schema it read (seen once in CI:
    // "index idx_sessions_user_id already exists" on the second `up`).
    let mut opts = sea_orm::ConnectOptions::new(url.clone());
    opts.max_connections(1).sqlx_logging(false);
    let db = sea_orm::Database::connect(opts).await.unwrap();
    Migrator::up(&db, None).await.unwrap();
    Migrator::down(&db, None).await.unwrap();
    Migrator::up(&db, None).await.unwrap();
    drop(db);
    let app = spawn(backend).await;
    let r = client().get(app.at("/healthz")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let r = client().get(app.at("/readyz")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    // Every answer, page or API, error or not, carries the security headers.
    for path in ["/", "/api/v1/me", "/login"] {
        let r = client().get(app.at(path)).send().await.unwrap();
        let h = r.headers();
        assert_eq!(h["x-content-type-options"], "nosniff", "{path}");
        assert_eq!(h["x-frame-options"], "DENY", "{path}");
        assert_eq!(h["referrer-policy"], "same-origin", "{path}");
    }
    // Two labels, so that the last migration's backfill has something to count.
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let ann = app.annotator("counted", &[pid]).await;
    for _ in 0..2 {
        app.label_next(&ann, pid, serde_json::json!([1, 0])).await;
    }
    // A store that is one migration behind is not ready.
    let db = server::store::connect(&app.db_url, None).await.unwrap();
    Migrator::down(&db, Some(1)).await.unwrap();
    let r = client().get(app.at("/readyz")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::SERVICE_UNAVAILABLE);
    let body: serde_json::Value = r.json().await.unwrap();
    assert!(
        body["error"].as_str().unwrap().contains("pending"),
        "{body}"
    );
    Migrator::up(&db, None).await.unwrap();
    let demo = app.demo_project().await;
    assert_eq!(demo["progress"]["total_queries"], 100);
    // The label counters were counted from the labels when their columns came back.
    assert_eq!(demo["progress"]["total_labels"], 2, "{demo}");
    assert_eq!(demo["progress"]["complete_queries"], 2, "{demo}");
    assert!(app.db_url.starts_with(match backend {
        Backend::Sqlite => "sqlite:",
        Backend::Postgres => "postgres:",
    }));
}
both_backends!(migrations_up_down_up, migrations_round_trip);

#[tokio::test]
async fn metrics_count_requests_labels_and_runs() {
    let app = spawn(Backend::Sqlite).await;
    let r = client().get(app.at("/metrics")).send().await.unwrap();
    assert_eq!(
        r.status(),
        StatusCode::UNAUTHORIZED,
        "metrics are for admins"
    );
    let ann = app.annotator("ann", &[1]).await;
    let r = ann.get(app.at("/metrics")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::FORBIDDEN);
    for _ in 0..3 {
        app.label_next(&ann, 1, serde_json::json!([1, 0])).await;
    }
    let r = app.admin.get(app.at("/metrics")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    assert!(
        r.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/plain")
    );
    let text = r.text().await.unwrap();
    let line = |prefix: &str| -> f64 {
        text.lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no `{prefix}` in\n{text}"))
            .rsplit(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    // Route templates, not raw paths.
    assert_eq!(
        line(
            r#"unirlhf_http_requests_total{method="POST",route="/api/v1/queries/{id}/labels",status="201"}"#
        ),
        3.0
    );
    assert_eq!(
        line(
            r#"unirlhf_http_request_duration_seconds_count{method="GET",route="/api/v1/projects/{id}/next"}"#
        ),
        3.0
    );
    assert_eq!(line("unirlhf_labels_stored_total"), 3.0);
    assert_eq!(line("unirlhf_labels "), 3.0);
    assert_eq!(line(r#"unirlhf_training_runs{status="queued"}"#), 0.0);
}

/// On PostgreSQL, leases (`Hot::begin_yielding_write`) may hold at most the pool less its
/// reserve: with every lease place taken, another lease waits, while a label's transaction
/// (`begin_write`) still gets a connection at once; a lease that ends lets the next one in.
#[tokio::test]
async fn leases_leave_pool_connections_for_labels() {
    use server::store::{self, Hot};
    use std::time::Duration;
    let dir = tempfile::tempdir().unwrap();
    let url = fresh_database(Backend::Postgres, dir.path()).await;
    let pool = store::connect(&url, Some(4)).await.unwrap();
    store::migrate(&pool).await.unwrap();
    let hot = Hot::new(pool, &url, 4).unwrap();
    let places = 4 - store::lease_reserve(4);
    assert_eq!(places, 3);
    let mut leases = Vec::new();
    for _ in 0..places {
        leases.push(hot.begin_yielding_write().await.unwrap());
    }
    let waiting =
        tokio::time::timeout(Duration::from_millis(300), hot.begin_yielding_write()).await;
    assert!(waiting.is_err(), "a fourth lease got in past the gate");
    let label = tokio::time::timeout(Duration::from_secs(5), hot.begin_write())
        .await
        .expect("a label waited behind the leases")
        .unwrap();
    label.rollback().await.unwrap();
    leases.pop().unwrap().commit().await.unwrap();
    let next = tokio::time::timeout(Duration::from_secs(5), hot.begin_yielding_write())
        .await
        .expect("the lease gate did not reopen")
        .unwrap();
    next.rollback().await.unwrap();
    for l in leases {
        l.rollback().await.unwrap();
    }
}
