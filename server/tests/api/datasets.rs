//! Dataset import through the REST API and the CLI, segment data, and the random sampler's
//! invariants on an imported dataset.

use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::{Value, json};
use std::collections::HashSet;

#[tokio::test]
async fn import_good_file_and_read_segments() {
    let app = spawn(Backend::Sqlite).await;
    let path = app.dir.path().join("hopper-medium-v2.hdf5");
    write_h5(&path, &[30, 12, 58], "");
    let (s, d) = upload(&app, &path, "hopper small").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    assert_eq!(d["num_steps"], 100);
    assert_eq!(d["num_episodes"], 3);
    assert_eq!(d["obs_shape"], json!([3]));
    assert_eq!(d["act_dim"], 2);
    assert_eq!(d["qpos_dim"], 2);
    assert_eq!(d["env"], "hopper");
    let id = d["id"].as_i64().unwrap();

    let (s, seg) = get(
        &app.admin,
        app.at(&format!("/api/v1/datasets/{id}/segments?start=28&length=5")),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{seg}");
    let obs = f32s(&seg["observations"]);
    assert_eq!(obs, (84..99).map(|v| v as f32).collect::<Vec<_>>());
    assert_eq!(f32s(&seg["rewards"]), vec![28.0, 29.0, 30.0, 31.0, 32.0]);
    assert_eq!(f32s(&seg["actions"])[0], -56.0);
    let (s, _) = get(
        &app.admin,
        app.at(&format!("/api/v1/datasets/{id}/segments?start=98&length=5")),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);

    // Sampler invariants on this dataset: inside one episode, no duplicate pairs.
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "h", "dataset_id": id, "segment_length": 10, "num_queries": 300, "seed": 5}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let episodes = [(0i64, 30i64), (30, 12), (42, 58)];
    let fits = |s: i64| episodes.iter().any(|&(a, l)| a <= s && s + 10 <= a + l);
    let mut pairs = HashSet::new();
    let mut seen = 0;
    let annotator = app.annotator("sampler-check", &[pid]).await;
    loop {
        let (_, next) = get(&annotator, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
        let Some(q) = next["query"].as_object().cloned() else {
            break;
        };
        let (a, b) = (
            q["segments"][0]["start"].as_i64().unwrap(),
            q["segments"][1]["start"].as_i64().unwrap(),
        );
        assert!(
            fits(a) && fits(b),
            "segment crosses an episode end: {a} {b}"
        );
        assert_ne!(a, b);
        assert!(pairs.insert((a.min(b), a.max(b))), "duplicate pair");
        let qid = q["id"].as_i64().unwrap();
        let r = annotator
            .post(app.at(&format!("/api/v1/queries/{qid}/skip")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::NO_CONTENT);
        seen += 1;
    }
    assert_eq!(seen, 300);
}

#[tokio::test]
async fn bad_files_are_refused_with_the_key_and_leave_nothing() {
    let app = spawn(Backend::Sqlite).await;
    let dir = app.dir.path();
    let cases: Vec<(&str, String, &str)> = vec![
        ("missing.h5", "    del f['actions']".into(), "actions"),
        ("mismatch.h5", "    del f['rewards']\n    f['rewards'] = np.zeros(n - 1, dtype=np.float32)".into(), "rewards"),
        ("nan.h5", "    o = f['observations'][:]\n    o[5, 1] = np.nan\n    del f['observations']\n    f['observations'] = o".into(), "observations"),
        ("strings.h5", "    del f['actions']\n    f['actions'] = np.array([b'x'] * n)".into(), "actions"),
    ];
    for (file, extra, key) in &cases {
        let path = dir.join(file);
        let script_extra = format!(
            "with h5py.File(r\"{}\", \"a\") as f:\n{extra}",
            path.display()
        );
        write_h5(&path, &[20], &script_extra);
        let (s, body) = upload(&app, &path, file).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{file}: {body}");
        let msg = body["error"].as_str().unwrap();
        assert!(msg.contains(key), "{file}: {msg}");
    }
    // A truncated file.
    let path = dir.join("truncated.h5");
    write_h5(&path, &[200], "");
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let (s, body) = upload(&app, &path, "truncated").await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body}");

    // Only the demo dataset exists: nothing half imported.
    let (_, list) = get(&app.admin, app.at("/api/v1/datasets")).await;
    assert_eq!(list.as_array().unwrap().len(), 1, "{list}");

    // A duplicate name is a conflict.
    let good = dir.join("good.h5");
    write_h5(&good, &[20], "");
    assert_eq!(upload(&app, &good, "g").await.0, StatusCode::CREATED);
    assert_eq!(upload(&app, &good, "g").await.0, StatusCode::CONFLICT);
}

#[tokio::test]
async fn npz_imports_too() {
    let app = spawn(Backend::Sqlite).await;
    let path = app.dir.path().join("walker.npz");
    python(&format!(
        r#"
import numpy as np
n = 40
np.savez_compressed(r"{}", observations=np.ones((n, 4), np.float32), actions=np.zeros((n, 2), np.float32),
    rewards=np.arange(n, dtype=np.float64), terminals=np.eye(1, n, 19, dtype=bool)[0], timeouts=np.zeros(n, bool))
"#,
        path.display()
    ));
    let (s, d) = upload(&app, &path, "walker").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    assert_eq!(d["num_episodes"], 2);
    assert_eq!(d["num_steps"], 40);
}

#[test]
fn cli_import_names_the_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.h5");
    write_h5(
        &path,
        &[10],
        &format!(
            "with h5py.File(r\"{}\", \"a\") as f:\n    del f['terminals']",
            path.display()
        ),
    );
    let db = format!("sqlite://{}?mode=rwc", dir.path().join("cli.db").display());
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(["dataset", "import"])
        .arg(&path)
        .args(["--name", "broken"])
        .env("DATABASE_URL", &db)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("broken.h5") && err.contains("terminals"),
        "{err}"
    );

    let good = dir.path().join("good.h5");
    write_h5(&good, &[10, 10], "");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(["dataset", "import"])
        .arg(&good)
        .args(["--name", "good"])
        .env("DATABASE_URL", &db)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("20 steps, 2 episodes"), "{text}");
    let _ = Value::Null;
}

/// HDF5 files that crash libhdf5 (found by the fuzz tests) are read in a child process: each
/// upload is a clear 422 naming the file, and the server goes on serving.
#[tokio::test]
async fn hdf5_files_that_crash_libhdf5_are_refused_not_fatal() {
    let app = spawn(Backend::Sqlite).await;
    let corpus =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/dataset/source/hdf5_crashes");
    let mut files: Vec<_> = std::fs::read_dir(&corpus)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "h5"))
        .collect();
    files.sort();
    assert!(files.len() >= 4, "{files:?}");
    for f in &files {
        let (s, body) = upload(&app, f, "crasher").await;
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        println!("{name}: {s} {body}");
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{name}: {body}");
        let e = body["error"].as_str().unwrap();
        assert!(
            e.starts_with(&format!("{name}: ")),
            "named by its upload: {e}"
        );
        assert!(e.contains("HDF5"), "{name}: {e}");
    }
    // Still serving, and a sound file still imports through the child.
    let good = app.dir.path().join("after.hdf5");
    write_h5(&good, &[20, 20], "");
    let (s, d) = upload(&app, &good, "after the crashes").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    assert_eq!(d["num_steps"], 40);
    let (_, list) = get(&app.admin, app.at("/api/v1/datasets")).await;
    assert_eq!(list.as_array().unwrap().len(), 2, "demo + the sound file");
}
