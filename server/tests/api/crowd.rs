//! The paper's ex-ante filter end to end: gold queries with expert (script teacher) answers are
//! mixed into the queues; careful and careless simulated annotators label; the careless ones fall
//! under the accuracy threshold, are paused, and their labels leave the export, so agreement
//! with gold rises — printed as the paper's naive / +filter comparison.

use crate::both_backends;
use crate::helpers::*;
use rand::{Rng, SeedableRng};
use reqwest::StatusCode;
use serde_json::{Value, json};

/// The script teacher: the segment with the larger true return is better.
async fn teacher(app: &TestApp, q: i64) -> Value {
    let (s, segs) = get(&app.admin, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
    assert_eq!(s, StatusCode::OK);
    let ret = |i: usize| -> f64 {
        f32s(&segs["segments"][i]["rewards"])
            .iter()
            .map(|&r| f64::from(r))
            .sum()
    };
    server::teacher::compare(ret(0), ret(1), 0.0)
}

fn flip(v: &Value) -> Value {
    if v == &json!([1, 0]) {
        json!([0, 1])
    } else {
        json!([1, 0])
    }
}

async fn gold_filter_flags_careless_annotators_and_cleans_the_export_on(backend: Backend) {
    let app = spawn(backend).await;
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "filtered", "dataset_id": 1, "segment_length": 25, "num_queries": 40,
            "overlap": 2, "quality": {"gold_rate": 0.25, "accuracy_threshold": 0.7,
            "min_gold": 5, "pause_below": true}}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    assert_eq!(p["quality"]["min_gold"], 5);
    let (s, e) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "bad", "dataset_id": 1, "segment_length": 25, "num_queries": 4,
            "quality": {"gold_rate": 2.0}}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");

    // Ten gold queries answered by the teacher, the expert stand-in.
    let first = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}/next")))
        .await
        .1["query"]["id"]
        .as_i64()
        .unwrap();
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/queries/{first}/skip")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);
    let mut gold = Vec::new();
    for q in first..first + 10 {
        gold.push(json!({"query_id": q, "label": teacher(&app, q).await}));
    }
    let put = |body: Value| {
        let req = app
            .admin
            .put(app.at(&format!("/api/v1/projects/{pid}/gold")))
            .json(&body);
        async move {
            let r = req.send().await.unwrap();
            (r.status(), r.json::<Value>().await.unwrap_or(Value::Null))
        }
    };
    let (s, e) = put(json!({"gold": [{"query_id": first, "label": [2, 0]}]})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    let (s, r) = put(json!({"gold": gold})).await;
    assert_eq!(s, StatusCode::OK, "{r}");
    assert_eq!(r["stored"], 10);
    // One more by JSONL import, then taken out again.
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{pid}/gold/import")))
        .body(format!(
            "{{\"query_id\": {}, \"label\": [1, 0]}}\n",
            first + 10
        ))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let (s, _) = put(json!({"gold": [{"query_id": first + 10, "label": null}]})).await;
    assert_eq!(s, StatusCode::OK);
    let (_, list) = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}/gold"))).await;
    assert_eq!(list.as_array().unwrap().len(), 10);

    // Three careful annotators (10 % wrong) and two careless ones (60 % wrong).
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let crowd: Vec<(String, f64)> = [
        ("careful-1", 0.1),
        ("careful-2", 0.1),
        ("careful-3", 0.1),
        ("careless-1", 0.6),
        ("careless-2", 0.6),
    ]
    .iter()
    .map(|(n, e)| (n.to_string(), *e))
    .collect();
    let mut gold_seen = std::collections::HashMap::<String, usize>::new();
    let gold_ids: std::collections::HashSet<i64> = (first..first + 10).collect();
    let mut paused = std::collections::HashMap::<String, bool>::new();
    for (name, noise) in &crowd {
        let c = app.annotator(name, &[pid]).await;
        loop {
            let (s, n) = get(&c, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
            assert_eq!(s, StatusCode::OK);
            if n["paused"] == true {
                paused.insert(name.clone(), true);
                break;
            }
            let Some(q) = n["query"]["id"].as_i64() else {
                break;
            };
            let real = app.real_id(&c, q).await;
            *gold_seen.entry(name.clone()).or_default() += usize::from(gold_ids.contains(&real));
            let truth = teacher(&app, real).await;
            let answer = if rng.gen_bool(*noise) {
                flip(&truth)
            } else {
                truth
            };
            let (s, l) = post(
                &c,
                app.at(&format!("/api/v1/queries/{q}/labels")),
                json!({"label": answer}),
            )
            .await;
            assert_eq!(s, StatusCode::CREATED, "{l}");
        }
    }
    // Every careful annotator met all of the gold, mixed in along the way.
    for n in ["careful-1", "careful-2", "careful-3"] {
        assert_eq!(gold_seen[n], 10, "{n}: {gold_seen:?}");
    }

    let (s, report) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/quality")),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{report}");
    let by = |n: &str| {
        report["annotators"]
            .as_array()
            .unwrap()
            .iter()
            .find(|a| a["name"] == n)
            .cloned()
            .unwrap()
    };
    for (name, noise) in &crowd {
        let a = by(name);
        let careless = *noise > 0.5;
        assert_eq!(a["flagged"], careless, "{a}");
        assert_eq!(a["paused"], careless, "{a}");
        assert_eq!(
            paused.get(name).copied().unwrap_or(false),
            careless,
            "{name}"
        );
    }
    let (all, kept) = (
        report["accuracy_all"].as_f64().unwrap(),
        report["accuracy_kept"].as_f64().unwrap(),
    );
    println!(
        "agreement with gold (script teacher): naive {:.1} % → with the ex-ante filter {:.1} %",
        100.0 * all,
        100.0 * kept
    );
    assert!(
        kept > all + 0.1,
        "filtering must raise agreement: {all} → {kept}"
    );

    // The export leaves the flagged annotators out unless asked for them.
    let export = |q: &str| {
        let req = app
            .admin
            .get(app.at(&format!("/api/v1/projects/{pid}/export?format=jsonl{q}")));
        async move { req.send().await.unwrap().text().await.unwrap() }
    };
    let clean = export("").await;
    assert!(
        !clean.contains("careless"),
        "flagged labels left in the export"
    );
    assert!(clean.contains("careful-1"));
    let everything = export("&include_flagged=true").await;
    assert!(everything.contains("careless-1") && everything.contains("careless-2"));
    // Annotators may not read the gold set or the report.
    let c = app.annotator("peeker", &[pid]).await;
    let (s, _) = get(&c, app.at(&format!("/api/v1/projects/{pid}/gold"))).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, _) = get(&c, app.at(&format!("/api/v1/projects/{pid}/quality"))).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
}
both_backends!(
    gold_filter_flags_careless_annotators_and_cleans_the_export,
    gold_filter_flags_careless_annotators_and_cleans_the_export_on
);

/// What a simulated annotator can judge a segment by, from what the page shows (observations
/// `[x, y, vx, vy, goal_x, goal_y]`; no rewards): closeness to the goal over the segment (what
/// the experts mean), or how much the dot moves (what a naive annotator may think counts).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Criterion {
    Closeness,
    Motion,
}

fn score(obs: &[f32], c: Criterion) -> f32 {
    let steps: Vec<&[f32]> = obs.chunks(6).collect();
    match c {
        Criterion::Closeness => steps
            .iter()
            .map(|o| -((o[0] - o[4]).powi(2) + (o[1] - o[5]).powi(2)).sqrt())
            .sum(),
        Criterion::Motion => steps
            .windows(2)
            .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
            .sum(),
    }
}

/// The comparative answer by `c` on query `q`, as annotator `client` sees it.
async fn judge(app: &TestApp, client: &reqwest::Client, q: i64, c: Criterion) -> Value {
    let (s, segs) = get(client, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
    assert_eq!(s, StatusCode::OK, "{segs}");
    assert!(
        segs["segments"][0]["rewards"].is_null(),
        "annotators never see rewards"
    );
    let v = |i: usize| score(&f32s(&segs["segments"][i]["observations"]), c);
    if v(0) >= v(1) {
        json!([1, 0])
    } else {
        json!([0, 1])
    }
}

/// The paper's naive / +example / +filter comparison with simulated annotators. Naive ones
/// judge by the criterion they guess (half of them: motion); with the expert examples each
/// picks the criterion that agrees with most of the experts' answers there; with the ex-ante
/// filter the careless ones (60 % noise) are also dropped. Each step must raise agreement with
/// the experts' gold answers.
async fn examples_then_the_filter_raise_agreement_with_experts_on(backend: Backend) {
    let app = spawn(backend).await;
    let crowd = [
        ("guess-closeness", Criterion::Closeness, 0.1),
        ("guess-motion-1", Criterion::Motion, 0.1),
        ("guess-motion-2", Criterion::Motion, 0.1),
        ("careless-closeness", Criterion::Closeness, 0.6),
        ("careless-motion", Criterion::Motion, 0.6),
    ];
    let mut figures = Vec::new();
    for (stage, with_examples, threshold) in [
        ("naive", false, 0.0),
        ("+example", true, 0.0),
        ("+filter", true, 0.7),
    ] {
        let (s, p) = post(
            &app.admin,
            app.at("/api/v1/projects"),
            json!({"name": stage, "dataset_id": 1, "segment_length": 25, "num_queries": 40,
                "seed": 5, "quality": {"gold_rate": 0.25, "accuracy_threshold": threshold,
                "min_gold": 4}}),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED, "{p}");
        let pid = p["id"].as_i64().unwrap();
        // The expert (script teacher) answers five examples and ten gold queries.
        let (_, n) = get(
            &app.admin,
            app.at(&format!("/api/v1/projects/{pid}/expert-queue")),
        )
        .await;
        let first = n["query"]["id"].as_i64().unwrap();
        if with_examples {
            for q in first..first + 5 {
                let label = teacher(&app, q).await;
                let (s, r) = post(
                    &app.admin,
                    app.at(&format!("/api/v1/projects/{pid}/examples")),
                    json!({"query_id": q, "label": label, "analysis": "Closer to the ring is better."}),
                )
                .await;
                assert_eq!(s, StatusCode::CREATED, "{r}");
            }
        }
        let mut gold = Vec::new();
        for q in first + 5..first + 15 {
            gold.push(json!({"query_id": q, "label": teacher(&app, q).await}));
        }
        app.put_gold(pid, json!(gold)).await;

        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for (name, guess, noise) in crowd {
            let c = app.annotator(&format!("p{pid}-{name}"), &[pid]).await;
            let mut criterion = guess;
            if with_examples {
                // Read the examples and adopt the criterion that explains them best.
                let (_, ex) = get(&c, app.at(&format!("/api/v1/projects/{pid}/examples"))).await;
                let ex = ex.as_array().unwrap().clone();
                assert_eq!(ex.len(), 5);
                let mut best = (0, guess);
                for cand in [Criterion::Closeness, Criterion::Motion] {
                    let mut agree = 0;
                    for e in &ex {
                        let q = e["query"]["id"].as_i64().unwrap();
                        let mine = judge(&app, &c, q, cand).await;
                        agree += usize::from(mine[0].as_f64() == e["label"][0].as_f64());
                    }
                    if agree > best.0 {
                        best = (agree, cand);
                    }
                }
                criterion = best.1;
            }
            loop {
                let (_, n) = get(&c, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
                let Some(q) = n["query"]["id"].as_i64() else {
                    break;
                };
                let mut answer = judge(&app, &c, q, criterion).await;
                if rng.gen_bool(noise) {
                    answer = flip(&answer);
                }
                let (s, l) = post(
                    &c,
                    app.at(&format!("/api/v1/queries/{q}/labels")),
                    json!({ "label": answer }),
                )
                .await;
                assert_eq!(s, StatusCode::CREATED, "{l}");
            }
        }
        let (_, report) = get(
            &app.admin,
            app.at(&format!("/api/v1/projects/{pid}/quality")),
        )
        .await;
        let key = if threshold > 0.0 {
            "accuracy_kept"
        } else {
            "accuracy_all"
        };
        figures.push((stage, report[key].as_f64().unwrap()));
    }
    println!(
        "agreement with the experts' gold answers (simulated crowd): {}",
        figures
            .iter()
            .map(|(s, a)| format!("{s} {:.1} %", 100.0 * a))
            .collect::<Vec<_>>()
            .join(" → ")
    );
    assert!(
        figures.windows(2).all(|w| w[1].1 > w[0].1 + 0.05),
        "each step must raise agreement: {figures:?}"
    );
}
both_backends!(
    examples_then_the_filter_raise_agreement_with_experts,
    examples_then_the_filter_raise_agreement_with_experts_on
);

/// Expert examples: the admin answers and explains two queries; annotators read them (analysis
/// rendered safely) and never get them to label.
async fn expert_examples_are_shown_and_kept_out_of_queues_on(backend: Backend) {
    let app = spawn(backend).await;
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "taught", "dataset_id": 1, "segment_length": 20, "num_queries": 5}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let (_, n) = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    let first = n["query"]["id"].as_i64().unwrap();
    let put = |c: &reqwest::Client, body: Value| {
        let req = c
            .put(app.at(&format!("/api/v1/projects/{pid}/examples")))
            .json(&body);
        async move {
            let r = req.send().await.unwrap();
            (r.status(), r.json::<Value>().await.unwrap_or(Value::Null))
        }
    };
    let (s, e) = put(
        &app.admin,
        json!({"examples": [{"query_id": first, "label": [3, 0]}]}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    let (s, r) = put(
        &app.admin,
        json!({"examples": [
            {"query_id": first, "label": [1, 0], "analysis": "The **left** dot reaches the ring. <script>x()</script>"},
            {"query_id": first + 1, "label": [0.5, 0.5], "analysis": "Both stop short: *equal*."},
        ]}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{r}");
    let a = app.annotator("learner", &[pid]).await;
    let (s, _) = put(&a, json!({"examples": []})).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, list) = get(&a, app.at(&format!("/api/v1/projects/{pid}/examples"))).await;
    assert_eq!(s, StatusCode::OK);
    let list = list.as_array().unwrap();
    assert_eq!(list.len(), 2);
    assert_eq!(
        app.real_id(&a, list[0]["query"]["id"].as_i64().unwrap())
            .await,
        first
    );
    assert_eq!(list[0]["label"], json!([1.0, 0.0]));
    let html = list[0]["analysis_html"].as_str().unwrap();
    assert!(
        html.contains("<strong>left</strong>") && !html.contains("<script>"),
        "{html}"
    );
    let mut seen = Vec::new();
    loop {
        let (_, n) = get(&a, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
        let Some(q) = n["query"]["id"].as_i64() else {
            break;
        };
        seen.push(app.real_id(&a, q).await);
        let (s, _) = post(
            &a,
            app.at(&format!("/api/v1/queries/{q}/labels")),
            json!({"label": [1, 0]}),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED);
    }
    assert_eq!(seen.len(), 3, "{seen:?}");
    assert!(!seen.contains(&first) && !seen.contains(&(first + 1)));
}
both_backends!(
    expert_examples_are_shown_and_kept_out_of_queues,
    expert_examples_are_shown_and_kept_out_of_queues_on
);

/// People: the admin sees each member's progress, deactivates an account (logged out at once,
/// login refused, back when reactivated) and takes someone off a project.
async fn admins_manage_people_and_see_their_progress_on(backend: Backend) {
    let app = spawn(backend).await;
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let a = app.annotator("worker-a", &[pid]).await;
    let _b = app.annotator("worker-b", &[pid]).await;
    for _ in 0..2 {
        let (_, n) = get(&a, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
        let q = n["query"]["id"].as_i64().unwrap();
        let (s, _) = post(
            &a,
            app.at(&format!("/api/v1/queries/{q}/labels")),
            json!({"label": [1, 0]}),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED);
    }
    let (_, n) = get(&a, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    let q = n["query"]["id"].as_i64().unwrap();
    let r = a
        .post(app.at(&format!("/api/v1/queries/{q}/skip")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);

    let people_url = app.at(&format!("/api/v1/projects/{pid}/people"));
    let (s, _) = get(&a, people_url.clone()).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, people) = get(&app.admin, people_url.clone()).await;
    assert_eq!(s, StatusCode::OK, "{people}");
    let find = |p: &Value, n: &str| {
        p.as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == n)
            .cloned()
            .unwrap()
    };
    let wa = find(&people, "worker-a");
    assert_eq!(
        (wa["labels"].as_i64(), wa["skipped"].as_i64()),
        (Some(2), Some(1))
    );
    assert!(wa["last_label_at"].is_string() && wa["member"] == true && wa["active"] == true);
    assert_eq!(find(&people, "worker-b")["labels"], 0);

    // Deactivate: the session dies, login is refused; reactivate: login works again.
    let uid = wa["user_id"].as_i64().unwrap();
    let patch = |id: i64, body: Value| {
        let req = app
            .admin
            .patch(app.at(&format!("/api/v1/users/{id}")))
            .json(&body);
        async move {
            let r = req.send().await.unwrap();
            (r.status(), r.json::<Value>().await.unwrap_or(Value::Null))
        }
    };
    let (s, u) = patch(uid, json!({"active": false})).await;
    assert_eq!((s, u["active"].as_bool()), (StatusCode::OK, Some(false)));
    let (s, _) = get(&a, app.at("/api/v1/me")).await;
    assert_eq!(s, StatusCode::UNAUTHORIZED);
    let r = client()
        .post(app.at("/api/v1/auth/login"))
        .json(&json!({"name": "worker-a", "password": "annotator-pw"}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    let (s, _) = patch(uid, json!({"active": true})).await;
    assert_eq!(s, StatusCode::OK);
    let again = login(&app.url, "worker-a", "annotator-pw").await;
    let (s, _) = get(&again, app.at("/api/v1/me")).await;
    assert_eq!(s, StatusCode::OK);
    let (_, me) = get(&app.admin, app.at("/api/v1/me")).await;
    let (s, e) = patch(me["id"].as_i64().unwrap(), json!({"active": false})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");

    // Off the project: no more access, labels stay in the people list.
    let r = app
        .admin
        .delete(app.at(&format!("/api/v1/projects/{pid}/members/{uid}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);
    let (s, _) = get(&again, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (_, people) = get(&app.admin, people_url).await;
    let wa = find(&people, "worker-a");
    assert_eq!(
        (wa["member"].as_bool(), wa["labels"].as_i64()),
        (Some(false), Some(2))
    );
}
both_backends!(
    admins_manage_people_and_see_their_progress,
    admins_manage_people_and_see_their_progress_on
);

/// Editing a project: settings change, bad values are refused with reasons and change nothing,
/// archiving hides it from annotators.
async fn admins_edit_and_archive_projects_on(backend: Backend) {
    let app = spawn(backend).await;
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let a = app.annotator("member", &[pid]).await;
    let url = app.at(&format!("/api/v1/projects/{pid}"));
    let patch = |c: &reqwest::Client, body: Value| {
        let req = c.patch(url.clone()).json(&body);
        async move {
            let r = req.send().await.unwrap();
            (r.status(), r.json::<Value>().await.unwrap_or(Value::Null))
        }
    };
    let (s, _) = patch(&a, json!({"name": "mine"})).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, p) = patch(
        &app.admin,
        json!({"name": "Reaching, round 2", "instructions": "# New\\n\\nRead *this*.", "fps": 30,
            "overlap": 3, "due": "2027-01-31T18:00:00Z",
            "quality": {"gold_rate": 0.2, "accuracy_threshold": 0.8, "min_gold": 4, "pause_below": true}}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{p}");
    assert_eq!(p["name"], "Reaching, round 2");
    assert_eq!(
        (p["fps"].as_i64(), p["overlap"].as_i64()),
        (Some(30), Some(3))
    );
    assert!(
        p["instructions_html"]
            .as_str()
            .unwrap()
            .contains("<em>this</em>")
    );
    assert_eq!(p["due"], "2027-01-31T18:00:00Z");
    assert_eq!(p["quality"]["min_gold"], 4);
    for (body, needle) in [
        (json!({"fps": 0}), "fps"),
        (json!({"due": "tomorrow"}), "RFC 3339"),
        (json!({"quality": {"gold_rate": 3}}), "gold_rate"),
        (json!({"name": "  "}), "name"),
    ] {
        let (s, e) = patch(&app.admin, body).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
        assert!(e["error"].as_str().unwrap().contains(needle), "{e}");
    }
    let (_, p) = get(&app.admin, url.clone()).await;
    assert_eq!(p["fps"], 30, "a refused edit changes nothing");
    let (s, _) = patch(&app.admin, json!({"due": ""})).await;
    assert_eq!(s, StatusCode::OK);
    let (_, p) = get(&a, url.clone()).await;
    assert!(p["due"].is_null());
    let (s, _) = patch(&app.admin, json!({"archived": true})).await;
    assert_eq!(s, StatusCode::OK);
    let (s, _) = get(&a, url.clone()).await;
    assert_eq!(s, StatusCode::FORBIDDEN, "archived: gone for annotators");
    let (_, list) = get(&a, app.at("/api/v1/projects")).await;
    assert!(list.as_array().unwrap().iter().all(|p| p["id"] != pid));
    let (s, p) = patch(&app.admin, json!({"archived": false})).await;
    assert_eq!((s, p["archived"].as_bool()), (StatusCode::OK, Some(false)));
}
both_backends!(
    admins_edit_and_archive_projects,
    admins_edit_and_archive_projects_on
);

/// What the admin pages need: a project created with a due date and attribute definitions,
/// whose feedback settings change only while nothing is encoded against them; the expert queue
/// (neither gold nor example, in order, nothing leased); examples added one at a time; the
/// timeline; the Markdown preview. None of it is open to annotators.
async fn admin_pages_create_vet_and_chart_a_project_on(backend: Backend) {
    let app = spawn(backend).await;
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "gait", "dataset_id": 1, "feedback_type": "attribute",
            "feedback_config": {"attributes": [{"name": "speed", "description": "how fast"}]},
            "segment_length": 20, "num_queries": 12, "overlap": 2,
            // No gold turns: the timeline below counts the annotators' first queries.
            "quality": {"gold_rate": 0.0},
            "due": "2027-02-01T12:00:00Z", "instructions": "Compare *speed*."}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    assert_eq!(p["due"], "2027-02-01T12:00:00Z");
    let pid = p["id"].as_i64().unwrap();
    let (s, e) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "late", "dataset_id": 1, "segment_length": 20, "num_queries": 2,
            "due": "next week"}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    assert!(e["error"].as_str().unwrap().contains("due"), "{e}");

    let url = app.at(&format!("/api/v1/projects/{pid}"));
    let patch = |body: Value| {
        let req = app.admin.patch(url.clone()).json(&body);
        async move {
            let r = req.send().await.unwrap();
            (r.status(), r.json::<Value>().await.unwrap_or(Value::Null))
        }
    };
    let two = json!({"attributes": [{"name": "speed", "description": "how fast"},
        {"name": "height", "description": "torso height"}]});
    let (s, p) = patch(json!({"feedback_config": two})).await;
    assert_eq!(s, StatusCode::OK, "{p}");
    assert_eq!(p["feedback_config"]["attributes"][1]["name"], "height");
    let (s, e) = patch(json!({"feedback_config": {"attributes": []}})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");

    // The expert queue walks the project in order and skips gold and examples.
    let queue = |after: Option<i64>| {
        let q = after.map_or(String::new(), |a| format!("?after={a}"));
        let url = app.at(&format!("/api/v1/projects/{pid}/expert-queue{q}"));
        let c = app.admin.clone();
        async move { get(&c, url).await }
    };
    let (s, n) = queue(None).await;
    assert_eq!(s, StatusCode::OK, "{n}");
    let q0 = n["query"]["id"].as_i64().unwrap();
    let label = json!([[1, 0], [0.5, 0.5]]);
    let (s, r) = post(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/examples")),
        json!({"query_id": q0, "label": label, "analysis": "Faster, same height."}),
    )
    .await;
    assert_eq!(
        (s, r["stored"].as_i64()),
        (StatusCode::CREATED, Some(1)),
        "{r}"
    );
    app.put_gold(
        pid,
        json!([{"query_id": q0 + 1, "label": [[0, 1], [1, 0]]}]),
    )
    .await;
    let (_, n) = queue(None).await;
    assert_eq!(
        n["query"]["id"].as_i64(),
        Some(q0 + 2),
        "gold and examples are vetted"
    );
    let (_, n) = queue(Some(q0 + 2)).await;
    assert_eq!(n["query"]["id"].as_i64(), Some(q0 + 3));
    let (_, n) = queue(Some(q0 + 11)).await;
    assert!(n["query"].is_null(), "{n}");
    // A second answer for the same example replaces it; a wrong-shaped one is refused.
    let (s, r) = post(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/examples")),
        json!({"query_id": q0, "label": [[0, 1], [0.5, 0.5]], "analysis": "Slower."}),
    )
    .await;
    assert_eq!(
        (s, r["stored"].as_i64()),
        (StatusCode::CREATED, Some(1)),
        "{r}"
    );
    let (s, e) = post(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/examples")),
        json!({"query_id": q0 + 3, "label": [1, 0]}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    let (_, ex) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/examples")),
    )
    .await;
    assert_eq!(ex.as_array().unwrap().len(), 1);
    assert_eq!(ex[0]["analysis"], "Slower.");
    // Now that answers exist the attributes are fixed.
    let (s, e) = patch(json!({"feedback_config": {"attributes": [{"name": "grace"}]}})).await;
    assert_eq!(s, StatusCode::CONFLICT, "{e}");
    let (s, _) = patch(json!({"feedback_config": two})).await;
    assert_eq!(s, StatusCode::OK, "the same settings again are no change");

    // Two annotators label; the timeline counts labels and completed queries (overlap 2).
    let (_, t) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/timeline")),
    )
    .await;
    assert_eq!(t["points"].as_array().unwrap().len(), 0);
    for name in ["ann-1", "ann-2"] {
        let c = app.annotator(name, &[pid]).await;
        for _ in 0..3 {
            let (_, n) = get(&c, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
            let q = n["query"]["id"].as_i64().unwrap();
            let (s, l) = post(
                &c,
                app.at(&format!("/api/v1/queries/{q}/labels")),
                json!({"label": [[1, 0], [0, 1]]}),
            )
            .await;
            assert_eq!(s, StatusCode::CREATED, "{l}");
        }
    }
    let (s, t) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/timeline")),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{t}");
    let last = t["points"].as_array().unwrap().last().unwrap().clone();
    assert_eq!(last["labels"], 6);
    assert_eq!(last["complete"], 3, "{t}");
    assert_eq!(t["total_queries"], 12);

    let (s, m) = post(
        &app.admin,
        app.at("/api/v1/markdown"),
        json!({"markdown": "**bold** <script>alert(1)</script>"}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{m}");
    let html = m["html"].as_str().unwrap();
    assert!(
        html.contains("<strong>bold</strong>") && !html.contains("<script"),
        "{html}"
    );

    let c = app.annotator("nosy", &[pid]).await;
    for path in [
        format!("/api/v1/projects/{pid}/timeline"),
        format!("/api/v1/projects/{pid}/expert-queue"),
    ] {
        let (s, _) = get(&c, app.at(&path)).await;
        assert_eq!(s, StatusCode::FORBIDDEN, "{path}");
    }
    for (path, body) in [
        ("/api/v1/markdown".to_string(), json!({"markdown": "x"})),
        (
            format!("/api/v1/projects/{pid}/examples"),
            json!({"query_id": q0 + 4, "label": label}),
        ),
    ] {
        let (s, _) = post(&c, app.at(&path), body).await;
        assert_eq!(s, StatusCode::FORBIDDEN, "{path}");
    }
    let (s, _) = get(
        &client(),
        app.at(&format!("/api/v1/projects/{pid}/timeline")),
    )
    .await;
    assert_eq!(s, StatusCode::UNAUTHORIZED);
}
both_backends!(
    admin_pages_create_vet_and_chart_a_project,
    admin_pages_create_vet_and_chart_a_project_on
);
