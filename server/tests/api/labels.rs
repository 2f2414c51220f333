//! The labelling loop: next query, label validation, idempotent retries, leases and overlap.

use crate::both_backends;
use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::json;

async fn label_flow(backend: Backend) {
    let app = spawn(backend).await;
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let a = app.annotator("ann", &[pid]).await;
    let next_url = app.at(&format!("/api/v1/projects/{pid}/next"));
    let (s, next) = get(&a, next_url.clone()).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(next["progress"]["total_queries"], 100);
    let q = next["query"]["id"].as_i64().unwrap();
    // Asking again before labelling gives the same (leased) query.
    let (_, again) = get(&a, next_url.clone()).await;
    assert_eq!(again["query"]["id"].as_i64().unwrap(), q);

    let url = app.at(&format!("/api/v1/queries/{q}/labels"));
    for bad in [
        json!([1, 1]),
        json!([0.2]),
        json!("left"),
        json!([0.5, -0.5]),
        json!({"a": 1}),
    ] {
        let (s, body) = post(&a, url.clone(), json!({"label": bad})).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{bad}");
        assert!(body["error"].is_string());
    }
    let r = a
        .post(url.clone())
        .header("content-type", "application/json")
        .body("{not json")
        .send()
        .await
        .unwrap();
    assert!(r.status().is_client_error());

    let (s, first) = post(
        &a,
        url.clone(),
        json!({"label": [0.5, 0.5], "idempotency_key": "try-1"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    assert_eq!(first["label"], json!([0.5, 0.5]));
    assert_eq!(first["created"], true);
    // A retry with the same key, a header key, or the same answer again: no new row.
    let (s, retry) = post(
        &a,
        url.clone(),
        json!({"label": [0.5, 0.5], "idempotency_key": "try-1"}),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(retry["id"], first["id"]);
    let r = a
        .post(url.clone())
        .header("Idempotency-Key", "try-2")
        .json(&json!({"label": [0.5, 0.5]}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    // A different answer to the same query is refused, not stored twice.
    let (s, _) = post(&a, url.clone(), json!({"label": [1, 0]})).await;
    assert_eq!(s, StatusCode::CONFLICT);

    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    assert_eq!(labels.as_array().unwrap().len(), 1);

    // Concurrent retries of one submission still store one label.
    let (_, next) = get(&a, next_url.clone()).await;
    let q2 = next["query"]["id"].as_i64().unwrap();
    assert_ne!(q2, q);
    let url2 = app.at(&format!("/api/v1/queries/{q2}/labels"));
    let tasks: Vec<_> = (0..8)
        .map(|_| {
            let (a, url2) = (a.clone(), url2.clone());
            tokio::spawn(async move {
                post(
                    &a,
                    url2,
                    json!({"label": [0, 1], "idempotency_key": "same"}),
                )
                .await
                .0
            })
        })
        .collect();
    let mut created = 0;
    for t in tasks {
        let s = t.await.unwrap();
        assert!(s == StatusCode::CREATED || s == StatusCode::OK, "{s}");
        created += usize::from(s == StatusCode::CREATED);
    }
    assert_eq!(created, 1);
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    assert_eq!(labels.as_array().unwrap().len(), 2);
    let (_, next) = get(&a, next_url).await;
    assert_eq!(next["progress"]["labelled_by_me"], 2);
}
both_backends!(label_flow_and_idempotency, label_flow);

#[tokio::test]
async fn leases_keep_annotators_apart_and_skips_count() {
    let app = spawn(Backend::Sqlite).await;
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let a = app.annotator("a1", &[pid]).await;
    let b = app.annotator("b1", &[pid]).await;
    let next = |c: reqwest::Client| {
        let url = app.at(&format!("/api/v1/projects/{pid}/next"));
        async move { get(&c, url).await.1["query"]["id"].as_i64().unwrap() }
    };
    let qa = next(a.clone()).await;
    let qb = next(b.clone()).await;
    assert_ne!(
        qa, qb,
        "overlap 1: a leased query is not handed to someone else"
    );
    let r = a
        .post(app.at(&format!("/api/v1/queries/{qa}/skip")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);
    let qa2 = next(a.clone()).await;
    assert_ne!(qa2, qa, "a skipped query is not offered again");
    assert_ne!(qa2, qb);
    let (s, _) = post(
        &a,
        app.at(&format!("/api/v1/queries/{qa2}/labels")),
        serde_json::json!({"label": [1, 0]}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let r = a
        .post(app.at(&format!("/api/v1/queries/{qa2}/skip")))
        .send()
        .await
        .unwrap();
    assert_eq!(
        r.status(),
        StatusCode::CONFLICT,
        "an answered query is not skipped"
    );
    let (_, mine) = get(&a, app.at(&format!("/api/v1/projects/{pid}/labels"))).await;
    assert_eq!(mine.as_array().unwrap().len(), 1, "the label stays");
}

/// `next?after=Q` (the browser's prefetch) gives the query after the one on screen, the same one
/// on every call, and that one becomes the caller's current query once Q is labelled.
#[tokio::test]
async fn next_after_prefetches_the_following_query() {
    let app = spawn(Backend::Sqlite).await;
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let a = app.annotator("a1", &[pid]).await;
    let b = app.annotator("b1", &[pid]).await;
    let next = |c: &reqwest::Client, after: Option<i64>| {
        let url = app.at(&match after {
            Some(q) => format!("/api/v1/projects/{pid}/next?after={q}"),
            None => format!("/api/v1/projects/{pid}/next"),
        });
        let c = c.clone();
        async move { get(&c, url).await.1["query"]["id"].as_i64().unwrap() }
    };
    let q1 = next(&a, None).await;
    assert_eq!(next(&a, None).await, q1, "the current query stays current");
    let q2 = next(&a, Some(q1)).await;
    assert_ne!(q2, q1);
    assert_eq!(
        next(&a, Some(q1)).await,
        q2,
        "prefetching twice gives the same query"
    );
    assert_eq!(
        next(&a, None).await,
        q1,
        "prefetching does not change the current query"
    );
    // Both are held by a, so b gets neither.
    let qb = next(&b, None).await;
    assert!(qb != q1 && qb != q2);
    let (s, _) = post(
        &a,
        app.at(&format!("/api/v1/queries/{q1}/labels")),
        serde_json::json!({"label": [1, 0]}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    assert_eq!(next(&a, None).await, q2, "the prefetched query comes next");
    let (s, e) = get(&a, app.at(&format!("/api/v1/projects/{pid}/next?after=x"))).await;
    assert_eq!(s, StatusCode::BAD_REQUEST, "{e}");
}

/// An annotator withdraws their own recent label (undo of an instant answer): the query comes
/// back to them, can be answered again, and nobody else can withdraw it.
#[tokio::test]
async fn annotators_withdraw_their_own_recent_labels() {
    let app = spawn(Backend::Sqlite).await;
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let a = app.annotator("a1", &[pid]).await;
    let b = app.annotator("b1", &[pid]).await;
    let next = |c: &reqwest::Client| {
        let (c, url) = (c.clone(), app.at(&format!("/api/v1/projects/{pid}/next")));
        async move { get(&c, url).await.1["query"]["id"].as_i64().unwrap() }
    };
    let q1 = next(&a).await;
    let (s, l) = post(
        &a,
        app.at(&format!("/api/v1/queries/{q1}/labels")),
        serde_json::json!({"label": [1, 0]}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let lid = l["id"].as_i64().unwrap();
    assert_ne!(next(&a).await, q1);
    let del = |c: &reqwest::Client, id: i64| {
        let req = c.delete(app.at(&format!("/api/v1/labels/{id}")));
        async move { req.send().await.unwrap().status() }
    };
    assert_eq!(del(&b, lid).await, StatusCode::NOT_FOUND, "not b's label");
    assert_eq!(
        client()
            .delete(app.at(&format!("/api/v1/labels/{lid}")))
            .send()
            .await
            .unwrap()
            .status(),
        StatusCode::UNAUTHORIZED
    );
    assert_eq!(del(&a, lid).await, StatusCode::NO_CONTENT);
    assert_eq!(del(&a, lid).await, StatusCode::NOT_FOUND, "gone");
    // Taken off the project, b may no longer withdraw even their own fresh label.
    let qb = next(&b).await;
    let (s, l) = post(
        &b,
        app.at(&format!("/api/v1/queries/{qb}/labels")),
        serde_json::json!({"label": [0, 1]}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let bid = l["id"].as_i64().unwrap();
    let b_id = get(&b, app.at("/api/v1/me")).await.1["id"]
        .as_i64()
        .unwrap();
    let r = app
        .admin
        .delete(app.at(&format!("/api/v1/projects/{pid}/members/{b_id}")))
        .send()
        .await
        .unwrap();
    assert!(r.status().is_success(), "{}", r.status());
    assert_eq!(
        del(&b, bid).await,
        StatusCode::FORBIDDEN,
        "no longer a member"
    );
    let (_, mine) = get(&a, app.at(&format!("/api/v1/projects/{pid}/labels"))).await;
    assert_eq!(mine.as_array().unwrap().len(), 0);
    assert_eq!(
        next(&a).await,
        q1,
        "the withdrawn query is a's current one again"
    );
    let (s, l) = post(
        &a,
        app.at(&format!("/api/v1/queries/{q1}/labels")),
        serde_json::json!({"label": [0, 1]}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{l}");
    assert_eq!(l["label"], serde_json::json!([0.0, 1.0]));
}

#[tokio::test]
async fn projects_validate_their_settings() {
    let app = spawn(Backend::Sqlite).await;
    let base = json!({"name": "p", "dataset_id": 1, "segment_length": 50, "num_queries": 10});
    for (field, value) in [
        ("segment_length", json!(0)),
        ("segment_length", json!(101)),
        ("num_queries", json!(0)),
        ("feedback_type", json!("visual")),
        ("sampler", json!("magic")),
        ("dataset_id", json!(99)),
    ] {
        let mut body = base.clone();
        body[field] = value.clone();
        let (s, err) = post(&app.admin, app.at("/api/v1/projects"), body).await;
        assert_eq!(
            s,
            StatusCode::UNPROCESSABLE_ENTITY,
            "{field}={value}: {err}"
        );
    }
    // The demo's episodes have 100 steps, the last a timeout that no segment may hold.
    let mut body = base.clone();
    body["segment_length"] = json!(100);
    let (s, err) = post(&app.admin, app.at("/api/v1/projects"), body).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(err["error"].as_str().unwrap().contains("timeout"), "{err}");
    // More queries than distinct pairs exist (80 segments of 99 steps: 3160 pairs).
    let mut body = base.clone();
    body["segment_length"] = json!(99);
    body["num_queries"] = json!(4000);
    let (s, err) = post(&app.admin, app.at("/api/v1/projects"), body).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(
        err["error"].as_str().unwrap().contains("distinct pairs"),
        "{err}"
    );
    let (s, p) = post(&app.admin, app.at("/api/v1/projects"), base.clone()).await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let (s, _) = post(&app.admin, app.at("/api/v1/projects"), base).await;
    assert_eq!(s, StatusCode::CONFLICT);
}

/// Three annotators answer the same four queries (overlap 3): two always agree, the third
/// always takes the other side. The agreement report says so; annotators may not read it.
#[tokio::test]
async fn agreement_report_measures_annotators() {
    let app = spawn(Backend::Sqlite).await;
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        serde_json::json!({"name": "triple", "dataset_id": 1, "segment_length": 20,
            "num_queries": 10, "overlap": 3}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let people = [
        app.annotator("ann-a", &[pid]).await,
        app.annotator("ann-b", &[pid]).await,
        app.annotator("ann-c", &[pid]).await,
    ];
    let (left, right, equal) = (
        serde_json::json!([1, 0]),
        serde_json::json!([0, 1]),
        serde_json::json!([0.5, 0.5]),
    );
    for (ab, c) in [
        (&left, &right),
        (&right, &left),
        (&left, &right),
        (&equal, &equal),
    ] {
        let mut shown = Vec::new();
        for (who, v) in people.iter().zip([ab, ab, c]) {
            let (_, n) = get(who, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
            let q = n["query"]["id"].as_i64().unwrap();
            shown.push(app.real_id(who, q).await);
            let (s, l) = post(
                who,
                app.at(&format!("/api/v1/queries/{q}/labels")),
                serde_json::json!({"label": v}),
            )
            .await;
            assert_eq!(s, StatusCode::CREATED, "{l}");
        }
        assert!(
            shown.windows(2).all(|w| w[0] == w[1]),
            "overlap 3: the same query for all"
        );
    }
    let url = app.at(&format!("/api/v1/projects/{pid}/agreement"));
    let (s, _) = get(&people[0], url.clone()).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, r) = get(&app.admin, url).await;
    assert_eq!(s, StatusCode::OK, "{r}");
    assert_eq!(r["labels"], 12);
    assert_eq!(r["units"], 4);
    assert_eq!(r["percent_agreement"], 0.5);
    assert_eq!(
        r["categories"],
        serde_json::json!(["left", "equal", "right"])
    );
    let pair = |a: &str, b: &str| {
        r["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["a"] == a && p["b"] == b)
            .cloned()
            .unwrap()
    };
    assert_eq!(pair("ann-a", "ann-b")["cohen_kappa"], 1.0);
    assert!(pair("ann-a", "ann-c")["cohen_kappa"].as_f64().unwrap() < 0.0);
    let c = r["annotators"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["name"] == "ann-c")
        .unwrap();
    assert_eq!(c["with_others_majority"], 0.25);
    assert!(r["fleiss_kappa"].is_number() && r["krippendorff_alpha"].is_number());

    // Aggregated exports: one line per query.
    for method in ["majority", "dawid-skene"] {
        let r = app
            .admin
            .get(app.at(&format!(
                "/api/v1/projects/{pid}/export?format=jsonl&aggregate={method}"
            )))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::OK);
        let lines: Vec<serde_json::Value> = r
            .text()
            .await
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines.len(), 4, "{lines:?}");
        let want = [[1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.5, 0.5]];
        for (l, w) in lines.iter().zip(want) {
            assert_eq!(l["label"], serde_json::json!(w), "{method}: {l}");
            assert_eq!(l["votes"], 3);
            assert_eq!(l["aggregate"], method);
            assert!(l["start_1"].is_number());
        }
        assert_eq!(lines[0]["agreement"], 0.667);
        assert_eq!(lines[3]["agreement"], 1.0);
    }
    let r = app
        .admin
        .get(app.at(&format!(
            "/api/v1/projects/{pid}/export?format=jsonl&aggregate=mean"
        )))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
}

// Twelve annotators work a project of 20 queries with overlap 2 at the same time against the
// real server: every query ends with exactly 2 labels, from 2 different annotators (on
// PostgreSQL the hand-outs and labels run side by side under row locks).
both_backends!(
    concurrent_annotators_never_push_a_query_past_its_overlap,
    concurrent_annotators
);
async fn concurrent_annotators(backend: Backend) {
    let app = spawn(backend).await;
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        serde_json::json!({"name": "crowd", "dataset_id": 1, "segment_length": 10,
            "num_queries": 20, "overlap": 2}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let mut workers = Vec::new();
    for i in 0..12 {
        let c = app.annotator(&format!("w{i}"), &[pid]).await;
        let (handles, user) = (app.handles.clone(), app.user_id(&c).await);
        let base = app.at("");
        workers.push(tokio::spawn(async move {
            let mut done = Vec::new();
            loop {
                let (s, n) = get(&c, format!("{base}/api/v1/projects/{pid}/next")).await;
                assert_eq!(s, StatusCode::OK);
                let Some(q) = n["query"]["id"].as_i64() else {
                    break;
                };
                let (s, l) = post(
                    &c,
                    format!("{base}/api/v1/queries/{q}/labels"),
                    serde_json::json!({"label": [1, 0]}),
                )
                .await;
                assert_eq!(s, StatusCode::CREATED, "{l}");
                done.push(handles.open(user, q as i32).unwrap());
            }
            done
        }));
    }
    let mut per_query = std::collections::HashMap::<i32, usize>::new();
    for w in workers {
        let done = w.await.unwrap();
        let unique: std::collections::HashSet<_> = done.iter().collect();
        assert_eq!(unique.len(), done.len(), "an annotator saw a query twice");
        for q in done {
            *per_query.entry(q).or_default() += 1;
        }
    }
    assert_eq!(per_query.len(), 20);
    assert!(per_query.values().all(|&n| n == 2), "{per_query:?}");
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    assert_eq!(labels.as_array().unwrap().len(), 40);
}

/// A lease that runs out gives the query back: someone else gets it, and the one who abandoned
/// it cannot push it past its overlap afterwards.
#[tokio::test]
async fn expired_leases_return_abandoned_queries() {
    let app = spawn_with(Backend::Sqlite, |s| {
        s.lease_ttl = std::time::Duration::from_millis(1500)
    })
    .await;
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let next = |c: &reqwest::Client| {
        let (c, url) = (c.clone(), app.at(&format!("/api/v1/projects/{pid}/next")));
        async move { get(&c, url).await.1["query"]["id"].as_i64().unwrap() }
    };
    let (a, b, c) = (
        app.annotator("a1", &[pid]).await,
        app.annotator("b1", &[pid]).await,
        app.annotator("c1", &[pid]).await,
    );
    // Deadlines from the lease's start, so a slow step does not shift the ones after it.
    let t0 = tokio::time::Instant::now();
    let q = next(&a).await;
    // b's later lease lapses later: the server's fresh-lease frontier must still come back
    // for a's query when a's runs out.
    tokio::time::sleep_until(t0 + std::time::Duration::from_millis(700)).await;
    let (ua, ub, uc) = (
        app.user_id(&a).await,
        app.user_id(&b).await,
        app.user_id(&c).await,
    );
    let real = |user: i32, q: i64| app.handles.open(user, q as i32).unwrap();
    assert_ne!(real(ub, next(&b).await), real(ua, q), "held by a");
    // Until a's lease has run out (1500 ms), and while b's still holds (1500 ms after 700).
    tokio::time::sleep_until(t0 + std::time::Duration::from_millis(1700)).await;
    let qc = next(&c).await;
    assert_eq!(
        real(uc, qc),
        real(ua, q),
        "a's lease ran out: the query is back"
    );
    let (s, _) = post(
        &c,
        app.at(&format!("/api/v1/queries/{qc}/labels")),
        serde_json::json!({"label": [1, 0]}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let (s, e) = post(
        &a,
        app.at(&format!("/api/v1/queries/{q}/labels")),
        serde_json::json!({"label": [0, 1]}),
    )
    .await;
    assert_eq!(s, StatusCode::CONFLICT, "{e}");
}

// The project's counters (`progress.total_labels`, `complete_queries`) are kept by each label,
// withdrawal, import and overlap change; they must equal a count of the stored labels.
both_backends!(
    progress_counters_follow_labels_withdrawals_imports_and_overlap,
    progress_counters
);
async fn progress_counters(backend: Backend) {
    let app = spawn(backend).await;
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        serde_json::json!({"name": "counted", "dataset_id": 1, "segment_length": 20,
            "num_queries": 6, "overlap": 2}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    // What the labels say, counted from the export.
    let truth = || async {
        let (_, labels) = get(
            &app.admin,
            app.at(&format!("/api/v1/projects/{pid}/labels")),
        )
        .await;
        let (_, p) = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}"))).await;
        let mut per: std::collections::HashMap<i64, i64> = Default::default();
        for l in labels.as_array().unwrap() {
            *per.entry(l["query_id"].as_i64().unwrap()).or_default() += 1;
        }
        let overlap = p["overlap"].as_i64().unwrap();
        let counted = (
            labels.as_array().unwrap().len() as i64,
            per.values().filter(|&&n| n >= overlap).count() as i64,
        );
        let kept = (
            p["progress"]["total_labels"].as_i64().unwrap(),
            p["progress"]["complete_queries"].as_i64().unwrap(),
        );
        (kept, counted)
    };
    let ann: Vec<reqwest::Client> = two_annotators(&app, pid).await;
    let mut given = Vec::new();
    for (i, a) in ann.iter().enumerate() {
        for _ in 0..3 {
            let (_, n) = get(a, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
            let q = n["query"]["id"].as_i64().unwrap();
            let (s, l) = post(
                a,
                app.at(&format!("/api/v1/queries/{q}/labels")),
                serde_json::json!({"label": [1, 0], "idempotency_key": format!("k{i}-{q}")}),
            )
            .await;
            assert_eq!(s, StatusCode::CREATED, "{l}");
            // A retry changes nothing.
            let (s, _) = post(
                a,
                app.at(&format!("/api/v1/queries/{q}/labels")),
                serde_json::json!({"label": [1, 0], "idempotency_key": format!("k{i}-{q}")}),
            )
            .await;
            assert_eq!(s, StatusCode::OK);
            given.push((i, l["id"].as_i64().unwrap()));
        }
    }
    let (kept, counted) = truth().await;
    assert_eq!(kept, counted);
    assert_eq!(kept, (6, 3), "three queries with both labels");

    // Withdrawing one label makes its query incomplete again.
    let (who, lid) = given[0];
    let r = ann[who]
        .delete(app.at(&format!("/api/v1/labels/{lid}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);
    let (kept, counted) = truth().await;
    assert_eq!((kept, counted), ((5, 2), (5, 2)));

    // An overlap of 1 completes every labelled query (3); back to 2 restores the count.
    for (overlap, want) in [(1, (5, 3)), (2, (5, 2))] {
        let r = app
            .admin
            .patch(app.at(&format!("/api/v1/projects/{pid}")))
            .json(&serde_json::json!({"overlap": overlap}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::OK);
        let (kept, counted) = truth().await;
        assert_eq!((kept, counted), (want, want), "overlap {overlap}");
    }

    // Imported labels count too (a line for a labelled query by a new annotator).
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    let one = &labels[0];
    let (_, q) = get(
        &app.admin,
        app.at(&format!("/api/v1/queries/{}", one["query_id"])),
    )
    .await;
    let line = serde_json::json!({"feedback": "comparative", "annotator": "imported",
        "start_0": q["segments"][0]["start"], "start_1": q["segments"][1]["start"],
        "length": 20, "label": [0, 1]});
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{pid}/labels/import")))
        .body(format!("{line}\n"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK, "{}", r.text().await.unwrap());
    let (kept, counted) = truth().await;
    assert_eq!(kept, counted);
    assert_eq!(kept.0, 6);
}

/// Two annotators of project `pid`.
async fn two_annotators(app: &TestApp, pid: i64) -> Vec<reqwest::Client> {
    vec![
        app.annotator("count-a", &[pid]).await,
        app.annotator("count-b", &[pid]).await,
    ]
}
