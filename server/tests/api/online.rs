//! Online runs against the real server: pushes append to the run's dataset across step blocks
//! and become queries served newest first, bad pushes are refused whole, labels come back in
//! the run's segment numbering, and `examples/online_client.py` runs its loop end to end while
//! simulated annotators label and the server retrains.

use crate::both_backends;
use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::{Value, json};
use server::simulate::{SimulateArgs, run};
use std::time::Duration;
use tokio::io::{AsyncBufReadExt, BufReader};

async fn admin_token(app: &TestApp) -> String {
    let (s, t) = post(
        &app.admin,
        app.at("/api/v1/tokens"),
        json!({"name": "online"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{t}");
    t["token"].as_str().unwrap().to_owned()
}

/// A segment whose values say where they belong: observation `[seg, t, 0, 0, …]`, action
/// `[t, -seg]`, reward `seg + t / 100`.
fn segment(seg: usize, h: usize, obs_dim: usize) -> Value {
    let obs: Vec<Vec<f32>> = (0..h)
        .map(|t| {
            let mut o = vec![0.0; obs_dim];
            o[0] = seg as f32;
            o[1] = t as f32;
            o
        })
        .collect();
    let act: Vec<[f32; 2]> = (0..h).map(|t| [t as f32, -(seg as f32)]).collect();
    let rew: Vec<f32> = (0..h).map(|t| seg as f32 + t as f32 / 100.0).collect();
    json!({"observations": obs, "actions": act, "rewards": rew})
}

async fn pushes_append_across_blocks_and_pair_newest_first_on(backend: Backend) {
    let app = spawn(backend).await;
    // 2048 observation dims make a step block hold 127 steps, so 25-step pushes cross one.
    let (obs_dim, h) = (2048usize, 25usize);
    let (s, run) = post(
        &app.admin,
        app.at("/api/v1/online-runs"),
        json!({"name": "buffer", "obs_dim": obs_dim, "act_dim": 2, "segment_length": h,
            "online": {"retrain_every": 50}}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{run}");
    let pid = run["project_id"].as_i64().unwrap();
    let did = run["dataset_id"].as_i64().unwrap();
    let push = |segs: Vec<Value>| {
        let app = &app;
        async move {
            post(
                &app.admin,
                app.at(&format!("/api/v1/online-runs/{pid}/segments")),
                json!({ "segments": segs }),
            )
            .await
        }
    };

    // Refused whole, with the faulty segment named.
    let mut short = segment(1, h, obs_dim);
    short["actions"] = json!(vec![[0.0, 0.0]; h - 1]);
    let mut nan = segment(1, h, obs_dim);
    nan["rewards"][3] = json!("NaN");
    let mut narrow = segment(1, h, obs_dim);
    narrow["observations"][2] = json!([1.0, 2.0]);
    for (segs, needle) in [
        (vec![segment(0, h, obs_dim), short], "segments[1]"),
        (vec![narrow], "segments[0].observations[2]"),
        (vec![], "1 to 1000"),
    ] {
        let (s, e) = push(segs).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
        assert!(e["error"].as_str().unwrap().contains(needle), "{e}");
    }
    let (s, _) = push(vec![nan]).await;
    assert_eq!(
        s,
        StatusCode::UNPROCESSABLE_ENTITY,
        "a string is not a reward"
    );
    let (_, info) = get(&app.admin, app.at(&format!("/api/v1/online-runs/{pid}"))).await;
    assert_eq!(info["num_segments"], 0, "nothing stored: {info}");

    // Seven segments in four pushes: 3 + 1 + 2 + 1 (175 steps, two step blocks).
    let mut added = Vec::new();
    let mut next_seg = 0;
    for n in [3usize, 1, 2, 1] {
        let (s, r) = push(
            (next_seg..next_seg + n)
                .map(|i| segment(i, h, obs_dim))
                .collect(),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED, "{r}");
        assert_eq!(
            r["segments"],
            json!((next_seg..next_seg + n).collect::<Vec<_>>())
        );
        next_seg += n;
        added.push(r["queries_added"].as_i64().unwrap());
    }
    // Pairs in push order: (0,1) | (2,3) | (4,5) | 6 waits for a partner.
    assert_eq!(added, vec![1, 1, 1, 0]);
    let (_, d) = get(&app.admin, app.at(&format!("/api/v1/datasets/{did}"))).await;
    assert_eq!(
        (d["num_steps"].clone(), d["num_episodes"].clone()),
        (json!(175), json!(7))
    );
    // Every step reads back as pushed, across the rewritten block boundary.
    for seg in 0..7usize {
        let (s, data) = get(
            &app.admin,
            app.at(&format!(
                "/api/v1/datasets/{did}/segments?start={}&length={h}",
                seg * h
            )),
        )
        .await;
        assert_eq!(s, StatusCode::OK, "{data}");
        let obs = f32s(&data["observations"]);
        let act = f32s(&data["actions"]);
        let rew = f32s(&data["rewards"]);
        for t in 0..h {
            assert_eq!(obs[t * obs_dim], seg as f32, "segment {seg} step {t}");
            assert_eq!(obs[t * obs_dim + 1], t as f32);
            assert_eq!(&act[t * 2..t * 2 + 2], &[t as f32, -(seg as f32)]);
            assert_eq!(rew[t], seg as f32 + t as f32 / 100.0);
        }
    }

    // An annotator gets the newest query first, and the label comes back in segment numbers.
    let ann = app.annotator("ann", &[pid]).await;
    let (_, next) = get(&ann, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    let q = next["query"]["id"].as_i64().unwrap();
    let starts: Vec<i64> = next["query"]["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["start"].as_i64().unwrap())
        .collect();
    assert_eq!(
        starts,
        vec![4 * h as i64, 5 * h as i64],
        "newest pair first"
    );
    // The annotator's segments come through the server's block cache; a push below replaces
    // the cached last block.
    let shows = |ann: reqwest::Client, q: i64, segs: [usize; 2]| {
        let app = &app;
        async move {
            let (s, data) = get(&ann, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
            assert_eq!(s, StatusCode::OK, "{data}");
            for (seg, shown) in segs.iter().zip(data["segments"].as_array().unwrap()) {
                let obs = f32s(&shown["observations"]);
                for t in 0..h {
                    assert_eq!(obs[t * obs_dim], *seg as f32, "segment {seg} step {t}");
                    assert_eq!(obs[t * obs_dim + 1], t as f32);
                }
            }
        }
    };
    shows(ann.clone(), q, [4, 5]).await;
    let (s, l) = post(
        &ann,
        app.at(&format!("/api/v1/queries/{q}/labels")),
        json!({"label": [0, 1]}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{l}");
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/online-runs/{pid}/labels?after=0")),
    )
    .await;
    assert_eq!(labels.as_array().unwrap().len(), 1, "{labels}");
    assert_eq!(labels[0]["segments"], json!([4, 5]));
    assert_eq!(labels[0]["label"], json!([0.0, 1.0]));
    let last = labels[0]["id"].as_i64().unwrap();
    let (_, none) = get(
        &app.admin,
        app.at(&format!("/api/v1/online-runs/{pid}/labels?after={last}")),
    )
    .await;
    assert_eq!(none, json!([]));

    // With the one query answered and segment 6 waiting for a partner, the page keeps asking.
    let (_, next) = get(&ann, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    assert!(next["query"].is_object(), "two older pairs remain: {next}");
    for _ in 0..2 {
        app.label_next(&ann, pid, json!([1, 0])).await;
    }
    let (_, idle) = get(&ann, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    assert_eq!(
        (idle["query"].clone(), idle["more_coming"].clone()),
        (Value::Null, json!(true))
    );
    // Segment 7 pairs with 6 and rewrites the last block, which the annotator's reads cached.
    let (s, r) = push(vec![segment(7, h, obs_dim)]).await;
    assert_eq!(
        (s, r["queries_added"].clone()),
        (StatusCode::CREATED, json!(1))
    );
    let (_, next) = get(&ann, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    let q = next["query"]["id"].as_i64().unwrap();
    shows(ann.clone(), q, [6, 7]).await;

    // Only admins, and only online runs.
    let (s, _) = get(&ann, app.at(&format!("/api/v1/online-runs/{pid}"))).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, _) = post(
        &ann,
        app.at(&format!("/api/v1/online-runs/{pid}/segments")),
        json!({"segments": [segment(9, h, obs_dim)]}),
    )
    .await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, e) = get(&app.admin, app.at("/api/v1/online-runs/1")).await;
    assert_eq!(
        s,
        StatusCode::NOT_FOUND,
        "the demo project is not an online run: {e}"
    );
}
both_backends!(
    pushes_append_across_blocks_and_pair_newest_first,
    pushes_append_across_blocks_and_pair_newest_first_on
);

async fn online_client_loop_with_simulated_annotators_on(backend: Backend) {
    let app = spawn(backend).await;
    let token = admin_token(&app).await;
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/online_client.py");
    let mut child = tokio::process::Command::new("python3")
        .args([
            script,
            "--url",
            &app.url,
            "--token",
            &token,
            "--timeout",
            "200",
            // Annotators watch rendered frames; the model learns from the states.
            "--frames",
        ])
        .stdout(std::process::Stdio::piped())
        .kill_on_drop(true)
        .spawn()
        .expect("python3 runs");
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let first: Value = serde_json::from_str(&lines.next_line().await.unwrap().unwrap()).unwrap();
    let pid = first["project_id"].as_i64().unwrap() as i32;

    // Two script teachers label as segments arrive, until the buffer stays empty for a while.
    let crowd = tokio::spawn(run(SimulateArgs {
        url: app.url.clone(),
        project: pid,
        count: 2,
        noise: 0.0,
        threshold: 0.0,
        max_labels: None,
        wait_seconds: 6,
        seed: 3,
        token: token.clone(),
    }));
    let mut out = Vec::new();
    let read = async {
        while let Some(line) = lines.next_line().await.unwrap() {
            println!("client: {line}");
            out.push(serde_json::from_str::<Value>(&line).unwrap());
        }
    };
    tokio::time::timeout(Duration::from_secs(240), read)
        .await
        .expect("the client finishes");
    let status = child.wait().await.unwrap();
    assert!(status.success(), "client exit {status}: {out:?}");
    let report = crowd.await.unwrap().unwrap();
    assert_eq!(report.errors, 0, "{report:?}");

    let summary = out.last().unwrap();
    assert_eq!(summary["done"], true, "{summary}");
    // 4 iterations × 8 segments → 16 queries, all labelled.
    assert_eq!(summary["segments"], 32, "{summary}");
    assert_eq!(summary["labels"], 16, "{summary}");
    assert_eq!(summary["predicted"], 32 * 20, "{summary}");
    // Retrained after 10 labels (not yet 20): one model, from the labels of the crowd.
    let (_, runs) = get(&app.admin, app.at("/api/v1/reward-models")).await;
    let mine: Vec<&Value> = runs
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["project_id"] == pid)
        .collect();
    assert_eq!(mine.len(), 1, "{runs}");
    assert_eq!(mine[0]["status"], "succeeded");
    assert_eq!(mine[0]["round"], 1);
    assert_eq!(summary["latest_model"], mine[0]["id"]);
    // The learned reward tracks the environment's: the client's replay-buffer correlation.
    let r = summary["pearson"].as_f64().unwrap();
    assert!(r > 0.3, "pearson {r}");
}
both_backends!(
    online_client_loop_with_simulated_annotators,
    online_client_loop_with_simulated_annotators_on
);

/// A frame whose bytes say where they belong: pixel byte `k` of step `t` of segment `seg`.
fn frame_bytes(seg: usize, h: usize, len: usize) -> Vec<u8> {
    (0..h * len).map(|k| ((seg * 31 + k) % 251) as u8).collect()
}

async fn frames_ride_with_the_states_on(backend: Backend) {
    use base64::Engine;
    let b64 = |b: &[u8]| base64::engine::general_purpose::STANDARD.encode(b);
    let app = spawn(backend).await;
    let (obs_dim, h, shape) = (3usize, 6usize, [4usize, 5, 3]);
    let len = shape.iter().product::<usize>();
    let create = |extra: Value| {
        let mut body = json!({"name": "frames", "obs_dim": obs_dim, "act_dim": 2,
            "segment_length": h, "online": {"retrain_every": 50}});
        body.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        let app = &app;
        async move { post(&app.admin, app.at("/api/v1/online-runs"), body).await }
    };
    for (extra, needle) in [
        (json!({"frame_shape": [4, 5, 2]}), "channels 1 or 3"),
        (json!({"frame_shape": [0, 5, 3]}), "1 to 512"),
        (json!({"render": {"kind": "frames"}}), "needs a frame_shape"),
    ] {
        let (s, e) = create(extra).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
        assert!(e["error"].as_str().unwrap().contains(needle), "{e}");
    }
    let (s, run) = create(json!({"frame_shape": shape})).await;
    assert_eq!(s, StatusCode::CREATED, "{run}");
    let pid = run["project_id"].as_i64().unwrap();
    let did = run["dataset_id"].as_i64().unwrap();
    let (_, d) = get(&app.admin, app.at(&format!("/api/v1/datasets/{did}"))).await;
    assert_eq!(d["obs_shape"], json!([obs_dim]), "{d}");
    assert_eq!(d["frame_shape"], json!(shape), "{d}");
    assert_eq!(d["render"]["kind"], "frames", "shown by default: {d}");

    let with_frames = |seg: usize| {
        let mut s = segment(seg, h, obs_dim);
        s["frames"] = json!(b64(&frame_bytes(seg, h, len)));
        s
    };
    let url = app.at(&format!("/api/v1/online-runs/{pid}/segments"));
    let mut short = with_frames(1);
    short["frames"] = json!(b64(&frame_bytes(1, h - 1, len)));
    let mut garbage = with_frames(1);
    garbage["frames"] = json!("!".repeat((h * len).div_ceil(3) * 4));
    for (segs, needle) in [
        (
            vec![with_frames(0), segment(1, h, obs_dim)],
            "segments[1].frames is missing",
        ),
        (vec![short], "segments[0].frames is"),
        (vec![garbage], "segments[0].frames"),
    ] {
        let (s, e) = post(&app.admin, url.clone(), json!({ "segments": segs })).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
        assert!(e["error"].as_str().unwrap().contains(needle), "{e}");
    }
    let (s, r) = post(
        &app.admin,
        url.clone(),
        json!({"segments": (0..4).map(with_frames).collect::<Vec<_>>()}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{r}");
    assert_eq!(r["queries_added"], 2);

    // The annotator's query shows the frames and the states, step for step.
    let ann = app.annotator("watcher", &[pid]).await;
    for _ in 0..2 {
        let (_, next) = get(&ann, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
        let q = next["query"]["id"].as_i64().unwrap();
        let (s, segs) = get(&ann, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
        assert_eq!(s, StatusCode::OK, "{segs}");
        for sd in segs["segments"].as_array().unwrap() {
            let seg = sd["start"].as_u64().unwrap() as usize / h;
            assert_eq!(sd["frame_shape"], json!(shape));
            let frames = base64::engine::general_purpose::STANDARD
                .decode(sd["frames"].as_str().unwrap())
                .unwrap();
            assert_eq!(frames, frame_bytes(seg, h, len), "segment {seg}");
            let obs = f32s(&sd["observations"]);
            assert_eq!(obs.len(), h * obs_dim);
            assert_eq!((obs[0], obs[obs_dim + 1]), (seg as f32, 1.0));
        }
        let (s, _) = post(
            &ann,
            app.at(&format!("/api/v1/queries/{q}/labels")),
            json!({"label": [1, 0]}),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED);
    }

    // The reward model learns from the states: an MLP, not the CNN.
    let (s, e) = post(
        &app.admin,
        app.at("/api/v1/reward-models"),
        json!({"project_id": pid, "kind": "cnn"}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    let (s, m) = post(
        &app.admin,
        app.at("/api/v1/reward-models"),
        json!({"project_id": pid, "kind": "mlp",
            "settings": {"epochs": 3, "ensemble_size": 1, "mlp": {"hidden": [8]}}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{m}");
    let m = crate::training::wait_for(
        &app,
        m["id"].as_i64().unwrap(),
        &["succeeded", "failed"],
        Duration::from_secs(60),
    )
    .await;
    assert_eq!(m["status"], "succeeded", "{m}");

    // A run without frames refuses them.
    let (_, plain) = post(
        &app.admin,
        app.at("/api/v1/online-runs"),
        json!({"name": "plain", "obs_dim": obs_dim, "act_dim": 2, "segment_length": h}),
    )
    .await;
    let (s, e) = post(
        &app.admin,
        app.at(&format!(
            "/api/v1/online-runs/{}/segments",
            plain["project_id"]
        )),
        json!({"segments": [with_frames(0)]}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    assert!(
        e["error"].as_str().unwrap().contains("no frame_shape"),
        "{e}"
    );
}
both_backends!(frames_ride_with_the_states, frames_ride_with_the_states_on);
