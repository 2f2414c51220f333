//! Policy runs on the server's training worker (`/api/v1/policies`): queued by an admin,
//! trained on a store dataset with its own rewards, scored in the demo environment while they
//! train, their curves and trained policy served; a run whose server is killed resumes from
//! its checkpoint in the restarted server and ends with the very policy an uninterrupted run
//! of the same settings trains.

use crate::helpers::*;
use crate::load::{free_port, serve};
use reqwest::StatusCode;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

pub async fn wait_status(
    c: &reqwest::Client,
    url: &str,
    id: i64,
    done: &[&str],
    limit: Duration,
) -> Value {
    let start = Instant::now();
    loop {
        let (s, r) = get(c, format!("{url}/api/v1/policies/{id}")).await;
        assert_eq!(s, StatusCode::OK, "{r}");
        if done.contains(&r["status"].as_str().unwrap_or_default()) {
            return r;
        }
        assert!(start.elapsed() < limit, "run {id} after {limit:?}: {r}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

pub async fn policy_bytes(
    c: &reqwest::Client,
    url: &str,
    id: i64,
    dir: &std::path::Path,
) -> (Value, Vec<u8>) {
    let r = c
        .get(format!("{url}/api/v1/policies/{id}/artifact"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let zip = dir.join(format!("policy_{id}.zip"));
    std::fs::write(&zip, r.bytes().await.unwrap()).unwrap();
    let out = dir.join(format!("policy_{id}"));
    unzip(&zip, &out);
    let config: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("policy.json")).unwrap()).unwrap();
    (
        config,
        std::fs::read(out.join("policy.safetensors")).unwrap(),
    )
}

async fn runs_train_on_the_worker(backend: Backend) {
    let app = spawn(backend).await;
    let dataset = app.demo_project().await["dataset_id"].as_i64().unwrap();
    let url = app.url.clone();

    // Bad requests name what is wrong and queue nothing.
    for (body, says) in [
        (json!({"dataset_id": dataset, "algo": "sac"}), "algo"),
        (
            json!({"dataset_id": dataset, "algo": "iql", "steps": 0}),
            "steps",
        ),
        (
            json!({"dataset_id": dataset, "algo": "iql", "env": "exec:rm -rf /"}),
            "CLI",
        ),
        (
            json!({"dataset_id": dataset, "algo": "iql", "env": "demo; ls"}),
            "env",
        ),
        (json!({"dataset_id": 9999, "algo": "iql"}), "dataset"),
        (
            json!({"dataset_id": dataset, "algo": "iql", "reward_model_id": 9999}),
            "reward model",
        ),
        (
            json!({"dataset_id": dataset, "algo": "iql", "settings": {"hidden": "wide"}}),
            "settings",
        ),
        (
            json!({"dataset_id": dataset, "algo": "iql", "settings": {"batch_size": 0}}),
            "batch",
        ),
        (
            json!({"dataset_id": dataset, "algo": "cql", "settings": {"cql_n_actions": 0}}),
            "cql_n_actions",
        ),
    ] {
        let (s, e) = post(&app.admin, app.at("/api/v1/policies"), body.clone()).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body}: {e}");
        assert!(
            e["error"].as_str().unwrap_or_default().contains(says),
            "{body}: {e}"
        );
    }
    let (_, list) = get(&app.admin, app.at("/api/v1/policies")).await;
    assert_eq!(list.as_array().map(Vec::len), Some(0), "{list}");

    let (s, run) = post(
        &app.admin,
        app.at("/api/v1/policies"),
        json!({"dataset_id": dataset, "algo": "td3bc", "steps": 300, "seed": 1, "env": "demo",
            "eval_every": 100, "eval_episodes": 2, "checkpoint_every": 100,
            "settings": {"hidden": [32, 32], "batch_size": 64}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{run}");
    assert_eq!(run["status"], "queued");
    assert_eq!(run["steps"], 300);
    let id = run["id"].as_i64().unwrap();
    let r = wait_status(
        &app.admin,
        &url,
        id,
        &["succeeded", "failed", "cancelled"],
        Duration::from_secs(300),
    )
    .await;
    assert_eq!(r["status"], "succeeded", "{r}");
    assert_eq!(r["step"], 300);
    assert_eq!(
        r["checkpoint_step"],
        Value::Null,
        "the policy is kept, not the checkpoint"
    );
    assert_eq!(r["report"]["steps"], 300, "{r}");
    let curves = r["curves"].as_array().unwrap();
    let evals: Vec<i64> = curves
        .iter()
        .filter(|p| p["kind"] == "eval")
        .map(|p| {
            assert!(
                p["normalized"].is_number() && p["return_mean"].is_number(),
                "{p}"
            );
            p["step"].as_i64().unwrap()
        })
        .collect();
    assert_eq!(evals, [100, 200, 300], "{r}");
    let train: Vec<&Value> = curves.iter().filter(|p| p["kind"] == "train").collect();
    assert!(
        train.len() >= 100,
        "a loss point every step or so: {}",
        train.len()
    );
    assert!(
        train
            .iter()
            .all(|p| p["critic_loss"].is_number() && p["q_mean"].is_number())
    );
    let (config, weights) = policy_bytes(&app.admin, &url, id, app.dir.path()).await;
    assert_eq!(config["algo"], "td3bc", "{config}");
    assert_eq!(config["steps"], 300, "{config}");
    assert!(!weights.is_empty());

    // A long run cancels; a second cancel is a conflict.
    let (s, long) = post(
        &app.admin,
        app.at("/api/v1/policies"),
        json!({"dataset_id": dataset, "algo": "bc", "steps": 5_000_000,
            "settings": {"hidden": [8], "batch_size": 8}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{long}");
    let long = long["id"].as_i64().unwrap();
    wait_status(
        &app.admin,
        &url,
        long,
        &["running"],
        Duration::from_secs(60),
    )
    .await;
    let (s, _) = post(
        &app.admin,
        app.at(&format!("/api/v1/policies/{long}/cancel")),
        json!({}),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    let r = wait_status(
        &app.admin,
        &url,
        long,
        &["cancelled", "failed", "succeeded"],
        Duration::from_secs(30),
    )
    .await;
    assert_eq!(r["status"], "cancelled", "{r}");
    let (s, e) = post(
        &app.admin,
        app.at(&format!("/api/v1/policies/{long}/cancel")),
        json!({}),
    )
    .await;
    assert_eq!(s, StatusCode::CONFLICT, "{e}");
    let r = app
        .admin
        .get(app.at(&format!("/api/v1/policies/{long}/artifact")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn sqlite_policy_runs_train_on_the_worker() {
    runs_train_on_the_worker(Backend::Sqlite).await;
}

#[tokio::test]
async fn postgres_policy_runs_train_on_the_worker() {
    runs_train_on_the_worker(Backend::Postgres).await;
}

/// A project of `feedback` on the demo data with scripted-teacher labels (`labels generate
/// ARGS`) and a small model trained on them: (project id, model id).
async fn taught_model(app: &TestApp, feedback: Value, args: &[&str]) -> (i64, i64) {
    let mut body = json!({"name": format!("{}", feedback["feedback_type"]), "dataset_id": 1,
        "segment_length": 10, "num_queries": 1});
    for (k, v) in feedback.as_object().unwrap() {
        body[k] = v.clone();
    }
    let (s, p) = post(&app.admin, app.at("/api/v1/projects"), body).await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let labels = app.dir.path().join(format!("labels_{pid}.jsonl"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args([
            "labels",
            "generate",
            "--dataset",
            "demo",
            "--length",
            "10",
            "--num",
            "300",
        ])
        .args(args)
        .arg("--out")
        .arg(&labels)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{pid}/labels/import")))
        .body(std::fs::read_to_string(&labels).unwrap())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK, "{}", r.text().await.unwrap());
    let (s, m) = post(
        &app.admin,
        app.at("/api/v1/reward-models"),
        json!({"project_id": pid, "kind": "mlp", "settings": {"epochs": 3, "ensemble_size": 1,
            "mlp": {"hidden": [16]}, "attribute": {"zeta_epochs": 3, "zeta_hidden": [16]}}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{m}");
    let model = m["id"].as_i64().unwrap();
    let m = crate::training::wait_for(
        app,
        model,
        &["succeeded", "failed", "cancelled"],
        Duration::from_secs(300),
    )
    .await;
    assert_eq!(m["status"], "succeeded", "{m}");
    (pid, model)
}

/// The paper's conditioned policies on the worker. An attribute project's model trains the
/// attribute-conditioned policy: the run needs a target of one strength per attribute (and
/// only such a model takes one), and its policy keeps the project's attribute names and the
/// target it acts for. A keypoint project's model trains the keypoint-conditioned policy,
/// which carries the predictor as its subgoal net; other models are refused as keypoint
/// models.
#[tokio::test]
async fn conditioned_policies_train_on_the_worker() {
    let app = spawn(Backend::Sqlite).await;
    let dataset = app.demo_project().await["dataset_id"].as_i64().unwrap();
    let url = app.url.clone();
    let (_, model) = taught_model(
        &app,
        json!({"feedback_type": "attribute",
            "feedback_config": {"attributes": [{"name": "return"}, {"name": "effort"}]}}),
        &["--feedback", "attribute", "--attributes", "return,effort"],
    )
    .await;
    let (_, keypoints) = taught_model(
        &app,
        json!({"feedback_type": "keypoint"}),
        &["--feedback", "keypoint", "--threshold", "0.02"],
    )
    .await;

    let run = |extra: Value| {
        let mut body = json!({"dataset_id": dataset, "algo": "td3bc", "steps": 200,
            "env": "demo", "eval_every": 100, "eval_episodes": 2,
            "settings": {"hidden": [16, 16], "batch_size": 32}});
        for (k, v) in extra.as_object().unwrap() {
            body[k] = v.clone();
        }
        body
    };
    for (extra, says) in [
        (json!({"reward_model_id": model}), "give the 2 strengths"),
        (
            json!({"reward_model_id": model, "target": [1.0]}),
            "1 values for 2 attributes",
        ),
        (
            json!({"reward_model_id": model, "target": [1.0, 3.0]}),
            "outside [0, 1]",
        ),
        (
            json!({"target": [1.0, 0.0]}),
            "only a run with an attribute model",
        ),
        (
            json!({"keypoint_model_id": model}),
            "is not a keypoint model",
        ),
        (json!({"keypoint_model_id": 999}), "no model 999"),
        (
            json!({"reward_model_id": model, "target": [1.0, 0.0], "keypoint_model_id": keypoints}),
            "not both",
        ),
    ] {
        let (s, e) = post(&app.admin, app.at("/api/v1/policies"), run(extra.clone())).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{extra}: {e}");
        assert!(e["error"].as_str().unwrap().contains(says), "{extra}: {e}");
    }
    let (s, r) = post(
        &app.admin,
        app.at("/api/v1/policies"),
        run(json!({"reward_model_id": model, "target": [1.0, 0.25]})),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{r}");
    let id = r["id"].as_i64().unwrap();
    let r = wait_status(
        &app.admin,
        &url,
        id,
        &["succeeded", "failed", "cancelled"],
        Duration::from_secs(300),
    )
    .await;
    assert_eq!(r["status"], "succeeded", "{r}");
    let evals = r["curves"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["kind"] == "eval" && p["return_mean"].is_number())
        .count();
    assert_eq!(evals, 2, "{r}");
    let (config, _) = policy_bytes(&app.admin, &url, id, app.dir.path()).await;
    assert_eq!(config["version"], 2, "{config}");
    assert_eq!(config["obs_dim"], 6, "{config}");
    assert_eq!(config["obs_mean"].as_array().unwrap().len(), 8, "{config}");
    assert_eq!(
        config["condition"],
        json!({"attributes": ["return", "effort"], "target": [1.0, 0.25]}),
        "{config}"
    );

    let (s, r) = post(
        &app.admin,
        app.at("/api/v1/policies"),
        run(json!({"keypoint_model_id": keypoints})),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{r}");
    assert_eq!(r["settings"]["keypoint_model_id"], keypoints, "{r}");
    let id = r["id"].as_i64().unwrap();
    let r = wait_status(
        &app.admin,
        &url,
        id,
        &["succeeded", "failed", "cancelled"],
        Duration::from_secs(300),
    )
    .await;
    assert_eq!(r["status"], "succeeded", "{r}");
    let (config, weights) = policy_bytes(&app.admin, &url, id, app.dir.path()).await;
    assert_eq!(
        config["subgoal"],
        json!({"hidden": [16], "slope": 0.01}),
        "{config}"
    );
    assert_eq!(config["obs_mean"].as_array().unwrap().len(), 12, "{config}");
    let names = String::from_utf8_lossy(&weights[..weights.len().min(4096)]).into_owned();
    assert!(names.contains("subgoal.l1.weight"), "{names}");
}

#[tokio::test]
async fn a_policy_run_killed_with_its_server_resumes_from_its_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let db = format!(
        "sqlite://{}?mode=rwc",
        dir.path().join("resume.db").display()
    );
    let port = free_port();
    let url = format!("http://127.0.0.1:{port}");
    let env = [("UNIRLHF_TRAINING_STALE_SECS", "3")];
    let mut server = serve(port, &db, dir.path(), &env).await;
    let admin = login(&url, "admin", ADMIN_PASSWORD).await;
    // Loss points are means over steps/200 = 30 steps: checkpoints fall on their boundaries
    // (the means restart at a resume), so the resumed curves can equal the straight ones.
    let body = json!({"dataset_id": 1, "algo": "iql", "steps": 6000, "seed": 7, "env": "demo",
        "eval_every": 3000, "eval_episodes": 1, "checkpoint_every": 1200,
        "settings": {"hidden": [16, 16], "batch_size": 32}});
    let (s, run) = post(&admin, format!("{url}/api/v1/policies"), body.clone()).await;
    assert_eq!(s, StatusCode::ACCEPTED, "{run}");
    let id = run["id"].as_i64().unwrap();
    // Kill -9 once a checkpoint is stored, well before the end.
    let deadline = Instant::now() + Duration::from_secs(120);
    let at_kill = loop {
        let (_, r) = get(&admin, format!("{url}/api/v1/policies/{id}")).await;
        assert_ne!(
            r["status"], "succeeded",
            "the run ended before the kill: make it longer"
        );
        if r["checkpoint_step"].as_i64().is_some_and(|s| s >= 1200) {
            break r;
        }
        assert!(Instant::now() < deadline, "no checkpoint in 120 s: {r}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    server.kill().await.unwrap();
    let checkpoint = at_kill["checkpoint_step"].as_i64().unwrap();

    let _server = serve(port, &db, dir.path(), &env).await;
    let admin = login(&url, "admin", ADMIN_PASSWORD).await;
    let resumed = wait_status(
        &admin,
        &url,
        id,
        &["succeeded", "failed", "cancelled"],
        Duration::from_secs(600),
    )
    .await;
    assert_eq!(resumed["status"], "succeeded", "{resumed}");
    assert_eq!(resumed["resumes"], 1, "{resumed}");
    assert_eq!(resumed["step"], 6000);
    println!("killed with a checkpoint at step {checkpoint}");

    // The same settings, never interrupted, train the very same policy and curves.
    let (s, run) = post(&admin, format!("{url}/api/v1/policies"), body).await;
    assert_eq!(s, StatusCode::ACCEPTED, "{run}");
    let straight_id = run["id"].as_i64().unwrap();
    let straight = wait_status(
        &admin,
        &url,
        straight_id,
        &["succeeded", "failed", "cancelled"],
        Duration::from_secs(600),
    )
    .await;
    assert_eq!(straight["status"], "succeeded", "{straight}");
    assert_eq!(straight["resumes"], 0);
    assert_eq!(straight["curves"], resumed["curves"]);
    let (_, a) = policy_bytes(&admin, &url, id, dir.path()).await;
    let (_, b) = policy_bytes(&admin, &url, straight_id, dir.path()).await;
    assert_eq!(
        a, b,
        "the resumed run's policy differs from the uninterrupted one's"
    );
}
