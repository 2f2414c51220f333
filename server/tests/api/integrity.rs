//! Crowd integrity, tried as a paid annotator gaming the project would: labelling queries never
//! handed out, reading segments ahead, dodging gold by skipping it, spotting gold by its
//! position, and flagged annotators stalling the project with labels that cannot be used.
//! Every test runs on SQLite and PostgreSQL.

use crate::both_backends;
use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

const GOOD: [i32; 2] = [1, 0];
const BAD: [i32; 2] = [0, 1];

/// A comparative project on the demo dataset; returns its id.
async fn project(app: &TestApp, name: &str, num_queries: i64, quality: Value) -> i64 {
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": name, "dataset_id": 1, "segment_length": 10, "num_queries": num_queries,
            "overlap": 1, "quality": quality}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    p["id"].as_i64().unwrap()
}

/// The first `n` queries of the project in order, as the admin's expert queue walks them
/// (nothing is leased).
async fn first_queries(app: &TestApp, pid: i64, n: usize) -> Vec<i64> {
    let mut out = Vec::new();
    let mut after = String::new();
    while out.len() < n {
        let (s, q) = get(
            &app.admin,
            app.at(&format!("/api/v1/projects/{pid}/expert-queue{after}")),
        )
        .await;
        assert_eq!(s, StatusCode::OK, "{q}");
        let id = q["query"]["id"].as_i64().unwrap();
        out.push(id);
        after = format!("?after={id}");
    }
    out
}

/// Makes `ids` gold with the expert answer [`GOOD`].
async fn make_gold(app: &TestApp, pid: i64, ids: &[i64]) {
    let gold: Vec<Value> = ids
        .iter()
        .map(|q| json!({"query_id": q, "label": GOOD}))
        .collect();
    app.put_gold(pid, json!(gold)).await;
}

async fn next(app: &TestApp, c: &reqwest::Client, pid: i64) -> Value {
    let (s, n) = get(c, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    assert_eq!(s, StatusCode::OK, "{n}");
    n
}

async fn label(app: &TestApp, c: &reqwest::Client, q: i64, v: [i32; 2]) -> (StatusCode, Value) {
    post(
        c,
        app.at(&format!("/api/v1/queries/{q}/labels")),
        json!({ "label": v }),
    )
    .await
}

async fn skip(app: &TestApp, c: &reqwest::Client, q: i64) -> StatusCode {
    c.post(app.at(&format!("/api/v1/queries/{q}/skip")))
        .send()
        .await
        .unwrap()
        .status()
}

async fn quality_of(app: &TestApp, pid: i64, name: &str) -> Value {
    let (s, r) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/quality")),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{r}");
    r["annotators"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["name"] == name)
        .cloned()
        .unwrap_or(Value::Null)
}

async fn labels_only_on_queries_handed_out(backend: Backend) {
    let app = spawn(backend).await;
    let pid = project(&app, "handed", 12, json!({"gold_rate": 0.0})).await;
    let qs = first_queries(&app, pid, 6).await;
    let a = app.annotator("ann-a", &[pid]).await;
    let b = app.annotator("ann-b", &[pid]).await;

    // Never handed out: refused, with a clear error, and nothing stored. (An annotator knows
    // queries only by the numbers they are given; the attacker here even knows the number
    // they would be given.)
    let unseen = app.handle_for(&a, qs[5]).await;
    let (s, e) = label(&app, &a, unseen, GOOD).await;
    assert_eq!(s, StatusCode::FORBIDDEN, "{e}");
    assert!(
        e["error"].as_str().unwrap().contains("not handed to you"),
        "{e}"
    );
    for path in [
        format!("/api/v1/queries/{unseen}/segments"),
        format!("/api/v1/queries/{unseen}"),
    ] {
        let (s, e) = get(&a, app.at(&path)).await;
        assert_eq!(s, StatusCode::FORBIDDEN, "{path}: {e}");
    }
    assert_eq!(skip(&app, &a, unseen).await, StatusCode::FORBIDDEN);
    // Arbitrary dataset ranges are for admins.
    let (s, _) = get(&a, app.at("/api/v1/datasets/1/segments?start=0&length=10")).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, _) = get(
        &app.admin,
        app.at("/api/v1/datasets/1/segments?start=0&length=10"),
    )
    .await;
    assert_eq!(s, StatusCode::OK);

    // Handed out: a sees and answers it; b may not touch a's query.
    let qa = next(&app, &a, pid).await["query"]["id"].as_i64().unwrap();
    let (s, segs) = get(&a, app.at(&format!("/api/v1/queries/{qa}/segments"))).await;
    assert_eq!(s, StatusCode::OK, "{segs}");
    let qa_for_b = app.handle_for(&b, app.real_id(&a, qa).await).await;
    let (s, e) = label(&app, &b, qa_for_b, BAD).await;
    assert_eq!(s, StatusCode::FORBIDDEN, "{e}");
    let (s, e) = get(&b, app.at(&format!("/api/v1/queries/{qa_for_b}/segments"))).await;
    assert_eq!(s, StatusCode::FORBIDDEN, "{e}");
    let (s, l) = label(&app, &a, qa, GOOD).await;
    assert_eq!(s, StatusCode::CREATED, "{l}");
    // What a has answered it may still look at (the undo of an instant answer shows it).
    let (s, _) = get(&a, app.at(&format!("/api/v1/queries/{qa}/segments"))).await;
    assert_eq!(s, StatusCode::OK);

    // A skipped query cannot be labelled afterwards.
    let q2 = next(&app, &a, pid).await["query"]["id"].as_i64().unwrap();
    assert_eq!(skip(&app, &a, q2).await, StatusCode::NO_CONTENT);
    let (s, e) = label(&app, &a, q2, GOOD).await;
    assert_eq!(s, StatusCode::CONFLICT, "{e}");

    // Expert examples are shown to every member.
    let r = app
        .admin
        .put(app.at(&format!("/api/v1/projects/{pid}/examples")))
        .json(&json!({"examples": [{"query_id": qs[4], "label": GOOD, "analysis": "left"}]}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let (s, listed) = get(&b, app.at(&format!("/api/v1/projects/{pid}/examples"))).await;
    assert_eq!(s, StatusCode::OK, "{listed}");
    let example = listed[0]["query"]["id"].as_i64().unwrap();
    assert_eq!(app.real_id(&b, example).await, qs[4]);
    let (s, _) = get(&b, app.at(&format!("/api/v1/queries/{example}/segments"))).await;
    assert_eq!(s, StatusCode::OK);
    let (s, _) = label(&app, &b, example, GOOD).await;
    assert_eq!(
        s,
        StatusCode::FORBIDDEN,
        "examples are not labelled by the crowd"
    );

    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    assert_eq!(labels.as_array().unwrap().len(), 1, "{labels}");
}
both_backends!(
    labels_only_on_handed_out_queries,
    labels_only_on_queries_handed_out
);

/// A label after the lease ran out is kept for one more lease period (slow work is not lost),
/// then refused.
async fn lease_window(backend: Backend) {
    // Long enough that a loaded CI machine answers well inside each window.
    let ttl = Duration::from_millis(1500);
    let app = spawn_with(backend, |s| s.lease_ttl = ttl).await;
    let pid = project(&app, "window", 6, json!({"gold_rate": 0.0})).await;
    let a = app.annotator("slow", &[pid]).await;
    let t0 = Instant::now();
    let q1 = next(&app, &a, pid).await["query"]["id"].as_i64().unwrap();
    let q2 = next(&app, &a, pid).await;
    assert_eq!(q2["query"]["id"].as_i64(), Some(q1), "the same lease");
    // Past the lease, inside the window.
    tokio::time::sleep((ttl + ttl / 3).saturating_sub(t0.elapsed())).await;
    let (s, l) = label(&app, &a, q1, GOOD).await;
    assert_eq!(s, StatusCode::CREATED, "{l}");
    // A second lease, answered long after the window.
    let t1 = Instant::now();
    let q3 = next(&app, &a, pid).await["query"]["id"].as_i64().unwrap();
    tokio::time::sleep((2 * ttl + ttl / 2).saturating_sub(t1.elapsed())).await;
    let (s, e) = label(&app, &a, q3, GOOD).await;
    assert_eq!(s, StatusCode::CONFLICT, "{e}");
    assert!(e["error"].as_str().unwrap().contains("lease"), "{e}");
}
both_backends!(labels_within_the_lease_window, lease_window);

/// Annotators never learn the gold rate, threshold or query positions; admins do.
async fn nothing_gives_gold_away(backend: Backend) {
    let app = spawn(backend).await;
    let pid = project(&app, "hidden", 10, json!({"gold_rate": 0.3})).await;
    let a = app.annotator("curious", &[pid]).await;
    let (s, p) = get(&a, app.at(&format!("/api/v1/projects/{pid}"))).await;
    assert_eq!(s, StatusCode::OK);
    assert!(p["quality"].is_null(), "{}", p["quality"]);
    let n = next(&app, &a, pid).await;
    assert!(n["query"]["index"].is_null(), "{n}");
    let (_, p) = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}"))).await;
    assert_eq!(p["quality"]["gold_rate"], 0.3);
    let n = next(&app, &app.admin, pid).await;
    assert!(n["query"]["index"].is_i64(), "{n}");
}
both_backends!(annotators_do_not_see_gold_settings, nothing_gives_gold_away);

/// Skipping gold scores as a miss, so skipping every query that looks like gold flags the
/// annotator instead of keeping their record clean.
async fn gold_skips_are_misses(backend: Backend) {
    let app = spawn(backend).await;
    let pid = project(
        &app,
        "dodge",
        12,
        json!({"gold_rate": 0.5, "min_gold": 2, "accuracy_threshold": 0.7}),
    )
    .await;
    let qs = first_queries(&app, pid, 12).await;
    make_gold(&app, pid, &qs[..4]).await;
    let a = app.annotator("dodger", &[pid]).await;
    let mut skipped = 0;
    for _ in 0..20 {
        let n = next(&app, &a, pid).await;
        let Some(q) = n["query"]["id"].as_i64() else {
            break;
        };
        // The test knows what no annotator can: which number is gold.
        if qs[..4].contains(&app.real_id(&a, q).await) {
            assert_eq!(skip(&app, &a, q).await, StatusCode::NO_CONTENT);
            skipped += 1;
        } else {
            let (s, l) = label(&app, &a, q, GOOD).await;
            if s == StatusCode::FORBIDDEN {
                break;
            }
            assert_eq!(s, StatusCode::CREATED, "{l}");
        }
    }
    assert!(skipped >= 2, "skipped {skipped}");
    let r = quality_of(&app, pid, "dodger").await;
    assert_eq!(r["gold_answered"], skipped, "{r}");
    assert_eq!(r["flagged"], true, "{r}");
    assert_eq!(r["counted"], false, "{r}");
}
both_backends!(skipping_gold_counts_as_missed, gold_skips_are_misses);

/// Labels count only once their annotator has answered `min_gold` gold queries; a flagged
/// annotator can post no ordinary label, and their labels do not hold queries: the project is
/// finished by the others.
async fn flagged_labels_do_not_stall(backend: Backend) {
    let app = spawn(backend).await;
    let pid = project(
        &app,
        "stall",
        14,
        json!({"gold_rate": 0.3, "min_gold": 2, "accuracy_threshold": 0.7}),
    )
    .await;
    let qs = first_queries(&app, pid, 14).await;
    let gold = &qs[..3];
    make_gold(&app, pid, gold).await;
    let ordinary = qs.len() - gold.len();

    // The cheat answers every query wrong; ordinary labels given before the verdict never
    // count, and once flagged no ordinary label is taken at all.
    let cheat = app.annotator("cheat", &[pid]).await;
    let mut held_ordinary = None;
    let mut cheat_labels = 0;
    for _ in 0..40 {
        let n = next(&app, &cheat, pid).await;
        let Some(q) = n["query"]["id"].as_i64() else {
            assert_eq!(n["paused"], true, "a flagged annotator out of gold: {n}");
            break;
        };
        let (s, e) = label(&app, &cheat, q, BAD).await;
        if s == StatusCode::FORBIDDEN {
            assert!(e["error"].as_str().unwrap().contains("threshold"), "{e}");
            held_ordinary = Some(app.real_id(&cheat, q).await);
            break;
        }
        assert_eq!(s, StatusCode::CREATED, "{e}");
        cheat_labels += 1;
        let r = quality_of(&app, pid, "cheat").await;
        let q = app.real_id(&cheat, q).await;
        if !gold.contains(&q) {
            assert_eq!(r["counted"], false, "not qualified yet: {r}");
        }
    }
    let r = quality_of(&app, pid, "cheat").await;
    assert_eq!(r["flagged"], true, "{r}");
    assert!(cheat_labels > 0);
    if let Some(q) = held_ordinary {
        assert!(!gold.contains(&q));
    }
    let (_, p) = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}"))).await;
    assert_eq!(p["progress"]["complete_queries"], 0, "{}", p["progress"]);

    // An honest annotator finishes every ordinary query, the cheat's included.
    let honest = app.annotator("honest", &[pid]).await;
    let mut answered = std::collections::HashSet::new();
    for _ in 0..40 {
        let n = next(&app, &honest, pid).await;
        let Some(q) = n["query"]["id"].as_i64() else {
            break;
        };
        let (s, l) = label(&app, &honest, q, GOOD).await;
        assert_eq!(s, StatusCode::CREATED, "{l}");
        let q = app.real_id(&honest, q).await;
        if !gold.contains(&q) {
            answered.insert(q);
        }
    }
    assert_eq!(
        answered.len(),
        ordinary,
        "every ordinary query reached the honest annotator"
    );
    let (_, p) = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}"))).await;
    // Gold queries complete with the honest answers too.
    assert_eq!(
        p["progress"]["complete_queries"],
        qs.len(),
        "{}",
        p["progress"]
    );
    let r = quality_of(&app, pid, "honest").await;
    assert_eq!(
        (r["qualified"].clone(), r["counted"].clone()),
        (json!(true), json!(true))
    );
    let export = get_text(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/export?format=jsonl")),
    )
    .await;
    assert!(!export.contains("\"cheat\""), "{export}");
    assert_eq!(export.lines().count(), ordinary + gold.len());
}
both_backends!(
    flagged_annotators_do_not_stall_the_project,
    flagged_labels_do_not_stall
);

/// The numbers annotators see for queries say nothing: not the order queries were made in (so
/// gold made of early queries does not stand out among later ones), and not which query two
/// annotators share (so colluders cannot find the gold everyone is given). Admins see ids.
async fn query_numbers_are_opaque(backend: Backend) {
    let app = spawn(backend).await;
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "opaque", "dataset_id": 1, "segment_length": 10, "num_queries": 12,
            "overlap": 2, "quality": {"gold_rate": 0.3, "min_gold": 1}}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let qs = first_queries(&app, pid, 12).await;
    make_gold(&app, pid, &qs[..2]).await;
    let a = app.annotator("pal-a", &[pid]).await;
    let b = app.annotator("pal-b", &[pid]).await;
    let mut seen = Vec::new();
    for c in [&a, &b] {
        let mut mine = std::collections::BTreeMap::new();
        for _ in 0..30 {
            let Some(q) = next(&app, c, pid).await["query"]["id"].as_i64() else {
                break;
            };
            let real = app.real_id(c, q).await;
            assert!(qs.contains(&real), "{q} opens to {real}");
            mine.insert(real, q);
            let (s, l) = label(&app, c, q, GOOD).await;
            assert_eq!(s, StatusCode::CREATED, "{l}");
            // What the annotator is told about their label uses their number too.
            assert_eq!(l["query_id"], q, "{l}");
            let (s, segs) = get(c, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
            assert_eq!(s, StatusCode::OK, "{segs}");
            assert_eq!(segs["query_id"], q);
        }
        assert_eq!(
            mine.len(),
            qs.len(),
            "everyone answers every query at overlap 2"
        );
        let handles: Vec<i64> = mine.values().copied().collect();
        assert!(
            handles.iter().zip(&qs).filter(|(h, id)| h == id).count() <= 1,
            "numbers are not the ids: {handles:?} vs {qs:?}"
        );
        let rising = handles.windows(2).filter(|w| w[1] > w[0]).count();
        assert!(
            rising < handles.len() - 1,
            "numbers follow the ids: {handles:?}"
        );
        let (_, own) = get(c, app.at(&format!("/api/v1/projects/{pid}/labels"))).await;
        let mut listed: Vec<i64> = own
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l["query_id"].as_i64().unwrap())
            .collect();
        listed.sort_unstable();
        let mut expected = handles.clone();
        expected.sort_unstable();
        assert_eq!(
            listed, expected,
            "an annotator's own labels list their numbers"
        );
        seen.push(mine);
    }
    // The same query has different numbers for the two annotators.
    for (real, qa) in &seen[0] {
        assert_ne!(seen[1][real], *qa, "query {real}");
    }
    // Another annotator's number is nothing to this one, and real ids are no way in either.
    let qa = seen[0][&qs[5]];
    let (s, e) = get(&b, app.at(&format!("/api/v1/queries/{qa}"))).await;
    assert!(
        s == StatusCode::FORBIDDEN || s == StatusCode::NOT_FOUND,
        "{s} {e}"
    );
    // The admin's view and the export use real ids.
    let (_, all) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    let mut ids: Vec<i64> = all
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["query_id"].as_i64().unwrap())
        .collect();
    ids.sort_unstable();
    ids.dedup();
    let mut want = qs.clone();
    want.sort_unstable();
    assert_eq!(ids, want);
}
both_backends!(
    annotators_see_opaque_query_numbers,
    query_numbers_are_opaque
);
