//! Reward-model training through the REST API on the demo dataset with script-teacher labels:
//! the run trains on the worker, records its epochs, ends succeeded with a report, and its model
//! predicts, downloads, relabels; runs can be cancelled; bad requests are refused.

use crate::both_backends;
use crate::helpers::*;
use rand::{Rng, SeedableRng};
use reqwest::StatusCode;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// A project on the demo dataset with `n` script-teacher labels (prefers the larger true return).
async fn taught_project(app: &TestApp, n: usize) -> i64 {
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "taught", "dataset_id": 1, "segment_length": 50, "num_queries": 1}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let pid = p["id"].as_i64().unwrap();
    // The demo dataset is generated deterministically; recompute its rewards here.
    let raw = server::dataset::demo::generate(40, 100, 0);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut body = String::new();
    for _ in 0..n {
        let s0 = rng.gen_range(0..40) * 100 + rng.gen_range(0..=50);
        let s1 = rng.gen_range(0..40) * 100 + rng.gen_range(0..=50);
        let ret = |s: usize| -> f32 { raw.rewards[s..s + 50].iter().sum() };
        let label = if ret(s0) > ret(s1) {
            json!([1, 0])
        } else {
            json!([0, 1])
        };
        body.push_str(&format!("{}\n", json!({"feedback": "comparative", "start_0": s0, "start_1": s1, "length": 50, "label": label, "annotator": "teacher"})));
    }
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{pid}/labels/import")))
        .body(body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK, "{}", r.text().await.unwrap());
    pid
}

pub(crate) async fn wait_for(app: &TestApp, id: i64, done: &[&str], limit: Duration) -> Value {
    wait_for_url(&app.admin, &app.url, id, done, limit).await
}

/// [`wait_for`] as `client`, on the server at `url`.
pub(crate) async fn wait_for_url(
    client: &reqwest::Client,
    url: &str,
    id: i64,
    done: &[&str],
    limit: Duration,
) -> Value {
    let start = Instant::now();
    loop {
        let (s, m) = get(client, format!("{url}/api/v1/reward-models/{id}")).await;
        assert_eq!(s, StatusCode::OK);
        if done.contains(&m["status"].as_str().unwrap()) {
            return m;
        }
        assert!(
            start.elapsed() < limit,
            "run {id} still {} after {limit:?}: {m}",
            m["status"]
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
}

async fn an_mlp_learns_the_script_teacher_and_serves_its_model_on(backend: Backend) {
    let app = spawn(backend).await;
    let pid = taught_project(&app, 400).await;
    let (s, run) = post(&app.admin, app.at("/api/v1/reward-models"), json!({"project_id": pid, "kind": "mlp", "settings": {"epochs": 25, "ensemble_size": 2, "seed": 3}})).await;
    assert_eq!(s, StatusCode::ACCEPTED, "{run}");
    let id = run["id"].as_i64().unwrap();
    let m = wait_for(
        &app,
        id,
        &["succeeded", "failed", "cancelled"],
        Duration::from_secs(300),
    )
    .await;
    assert_eq!(m["status"], "succeeded", "{m}");
    assert_eq!(m["epochs"].as_array().unwrap().len(), 25);
    let report = &m["report"];
    assert_eq!(
        report["train_labels"].as_u64().unwrap() + report["val_labels"].as_u64().unwrap(),
        400
    );
    assert!(report["val_accuracy"].as_f64().unwrap() > 0.8, "{report}");
    assert!(report["pearson"].as_f64().unwrap() > 0.3, "{report}");
    assert!(!report["scatter"].as_array().unwrap().is_empty());

    // Predict rewards for posted transitions: closer to the goal must score higher.
    let near = vec![0.5, 0.5, 0.0, 0.0, 0.5, 0.52];
    let far = vec![-0.9, -0.9, 0.0, 0.0, 0.9, 0.9];
    let (s, pred) = post(
        &app.admin,
        app.at(&format!("/api/v1/reward-models/{id}/predict")),
        json!({"observations": [near, far], "actions": [[0.0, 0.0], [0.0, 0.0]]}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{pred}");
    let r = pred["rewards"].as_array().unwrap();
    assert!(r[0].as_f64().unwrap() > r[1].as_f64().unwrap(), "{pred}");
    let (s, _) = post(
        &app.admin,
        app.at(&format!("/api/v1/reward-models/{id}/predict")),
        json!({"observations": [[1.0, 2.0], [1.0]]}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);

    // The artifact and the relabeled dataset download; Python reads the relabeled HDF5.
    let r = app
        .admin
        .get(app.at(&format!("/api/v1/reward-models/{id}/artifact")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let zip_path = app.dir.path().join("model.zip");
    std::fs::write(&zip_path, r.bytes().await.unwrap()).unwrap();
    let r = app
        .admin
        .get(app.at(&format!("/api/v1/reward-models/{id}/relabel?format=hdf5")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let h5 = app.dir.path().join("relabeled.hdf5");
    std::fs::write(&h5, r.bytes().await.unwrap()).unwrap();
    let out = python(&format!(
        r#"
import h5py, zipfile, numpy as np
print(sorted(zipfile.ZipFile(r"{zip}").namelist()))
with h5py.File(r"{h5}") as f:
    print(list(f.keys()), f["rewards"].shape, f["observations"].shape)
    # The learned reward should track the true one (minus the distance to the goal).
    obs = f["observations"][:]
    dist = np.linalg.norm(obs[:, :2] - obs[:, 4:6], axis=1)
    print(np.corrcoef(f["rewards"][:], -dist)[0, 1] > 0.3)
"#,
        zip = zip_path.display(),
        h5 = h5.display()
    ));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "['config.json', 'model.safetensors']");
    assert_eq!(
        lines[1],
        "['observations', 'actions', 'rewards', 'terminals', 'timeouts', 'infos'] (4000,) (4000, 6)"
    );
    assert_eq!(lines[2], "True", "{out}");

    // The CLI loads the same model and relabels a file.
    let model_dir = app.dir.path().join("model");
    unzip(&zip_path, &model_dir);
    let out_npz = app.dir.path().join("again.npz");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(["relabel", "--model"])
        .arg(&model_dir)
        .arg("--dataset")
        .arg(&h5)
        .arg("--out")
        .arg(&out_npz)
        .output()
        .unwrap();
    assert!(
        !out.status.success(),
        "an .npz output for an HDF5 source is refused"
    );
    let out_h5 = app.dir.path().join("again.hdf5");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(["relabel", "--model"])
        .arg(&model_dir)
        .arg("--dataset")
        .arg(&h5)
        .arg("--out")
        .arg(&out_h5)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let same = python(&format!(
        "import h5py, numpy as np\na = h5py.File(r\"{}\")['rewards'][:]\nb = h5py.File(r\"{}\")['rewards'][:]\nprint(np.allclose(a, b, atol=1e-5))",
        h5.display(),
        out_h5.display()
    ));
    assert_eq!(same.trim(), "True");
}
both_backends!(
    an_mlp_learns_the_script_teacher_and_serves_its_model,
    an_mlp_learns_the_script_teacher_and_serves_its_model_on
);

async fn runs_can_be_cancelled_and_bad_requests_are_refused_on(backend: Backend) {
    let app = spawn(backend).await;
    let pid = taught_project(&app, 100).await;
    for (body, what) in [
        (json!({"project_id": pid, "kind": "svm"}), "kind"),
        (
            json!({"project_id": pid, "kind": "mlp", "settings": {"lr": -1.0}}),
            "lr",
        ),
        (
            json!({"project_id": pid, "kind": "mlp", "settings": {"no_such_setting": 1}}),
            "unknown key",
        ),
        (json!({"project_id": pid, "kind": "cnn"}), "cnn on vectors"),
        (json!({"project_id": 1, "kind": "mlp"}), "no labels"),
        (json!({"project_id": 99, "kind": "mlp"}), "no project"),
    ] {
        let (s, body) = post(&app.admin, app.at("/api/v1/reward-models"), body).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{what}: {body}");
        assert!(body["error"].is_string());
    }
    let annotator = app.annotator("nosy", &[pid]).await;
    let (s, _) = post(
        &annotator,
        app.at("/api/v1/reward-models"),
        json!({"project_id": pid, "kind": "mlp"}),
    )
    .await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, _) = get(&annotator, app.at("/api/v1/reward-models")).await;
    assert_eq!(s, StatusCode::FORBIDDEN);

    let (s, run) = post(
        &app.admin,
        app.at("/api/v1/reward-models"),
        json!({"project_id": pid, "kind": "mlp", "settings": {"epochs": 100000}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED);
    let id = run["id"].as_i64().unwrap();
    wait_for(&app, id, &["running"], Duration::from_secs(60)).await;
    let (s, _) = post(
        &app.admin,
        app.at(&format!("/api/v1/reward-models/{id}/cancel")),
        json!({}),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    let m = wait_for(
        &app,
        id,
        &["cancelled", "failed", "succeeded"],
        Duration::from_secs(60),
    )
    .await;
    assert_eq!(m["status"], "cancelled", "{m}");
    let r = app
        .admin
        .get(app.at(&format!("/api/v1/reward-models/{id}/artifact")))
        .send()
        .await
        .unwrap();
    assert_eq!(
        r.status(),
        StatusCode::NOT_FOUND,
        "a cancelled run has no model"
    );
    let (s, _) = post(
        &app.admin,
        app.at(&format!("/api/v1/reward-models/{id}/cancel")),
        json!({}),
    )
    .await;
    assert_eq!(s, StatusCode::CONFLICT);
}
both_backends!(
    runs_can_be_cancelled_and_bad_requests_are_refused,
    runs_can_be_cancelled_and_bad_requests_are_refused_on
);

#[test]
fn cli_trains_from_files_without_a_server() {
    let dir = tempfile::tempdir().unwrap();
    let h5 = dir.path().join("walk.hdf5");
    // Reward = global step index: later segments are better.
    write_h5(&h5, &[100, 100, 100], "");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let mut jsonl = String::new();
    for _ in 0..120 {
        let s0 = rng.gen_range(0..3) * 100 + rng.gen_range(0..=80);
        let s1 = rng.gen_range(0..3) * 100 + rng.gen_range(0..=80);
        let label = if s0 > s1 {
            json!([1, 0])
        } else if s0 < s1 {
            json!([0, 1])
        } else {
            json!([0.5, 0.5])
        };
        jsonl.push_str(&format!("{}\n", json!({"feedback": "comparative", "start_0": s0, "start_1": s1, "length": 20, "label": label})));
    }
    let labels = dir.path().join("teacher.jsonl");
    std::fs::write(&labels, jsonl).unwrap();
    let out_dir = dir.path().join("model");
    let db = format!(
        "sqlite://{}?mode=rwc",
        dir.path().join("unused.db").display()
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(["train", "--dataset"])
        .arg(&h5)
        .arg("--labels")
        .arg(&labels)
        .args([
            "--model",
            "mlp",
            "--epochs",
            "4",
            "--settings",
            r#"{"ensemble_size": 1}"#,
            "--out",
        ])
        .arg(&out_dir)
        .env("DATABASE_URL", &db)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("epoch    4") && stdout.contains("validation accuracy"),
        "{stdout}"
    );
    assert!(out_dir.join("model.safetensors").is_file() && out_dir.join("config.json").is_file());
    // By default the validation figure comes from a split, and the model written is a refit
    // on every label; `--holdout keep` writes the split's model, `none` splits nothing.
    let trained_on = |dir: &std::path::Path| {
        let cfg: Value =
            serde_json::from_slice(&std::fs::read(dir.join("config.json")).unwrap()).unwrap();
        (
            cfg["report"]["train_count"].as_u64(),
            cfg["report"]["val_count"].as_u64(),
        )
    };
    assert!(
        stdout.contains("96 train / 24 validation labels")
            && stdout.contains("refit epoch    4")
            && stdout.contains("refit on all 120 labels"),
        "{stdout}"
    );
    assert_eq!(trained_on(&out_dir), (Some(120), Some(0)));
    for (holdout, want, says) in [
        ("keep", (Some(96), Some(24)), "96 train / 24 validation"),
        ("none", (Some(120), Some(0)), "120 train / 0 validation"),
    ] {
        let m = dir.path().join(holdout);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
            .args(["train", "--dataset"])
            .arg(&h5)
            .arg("--labels")
            .arg(&labels)
            .args(["--epochs", "2", "--settings", r#"{"ensemble_size": 1}"#])
            .args(["--holdout", holdout, "--out"])
            .arg(&m)
            .env("DATABASE_URL", &db)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{holdout}: {stdout}");
        assert!(
            stdout.contains(says) && !stdout.contains("refit"),
            "{holdout}: {stdout}"
        );
        assert_eq!(trained_on(&m), want, "{holdout}");
    }

    // Bad labels name the file and the line.
    std::fs::write(&labels, "{\"feedback\":\"comparative\",\"start_0\":95,\"start_1\":0,\"length\":20,\"label\":[1,0]}\n").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(["train", "--dataset"])
        .arg(&h5)
        .arg("--labels")
        .arg(&labels)
        .args(["--epochs", "1", "--out"])
        .arg(dir.path().join("m2"))
        .env("DATABASE_URL", &db)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("teacher.jsonl"), "{err}");
}
