//! Dataset import through the REST API and the CLI, segment data, and the random sampler's
//! invariants on an imported dataset.

use crate::both_backends;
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

/// Deleting a dataset whose projects hold labels needs `?force=true`; without it nothing goes.
async fn delete_needs_force_when_labels_would_go(backend: Backend) {
    let app = spawn(backend).await;
    let project = app.demo_project().await;
    let (pid, did) = (
        project["id"].as_i64().unwrap(),
        project["dataset_id"].as_i64().unwrap(),
    );
    let delete = |query: &'static str| {
        let url = app.at(&format!("/api/v1/datasets/{did}{query}"));
        let c = app.admin.clone();
        async move { c.delete(url).send().await.unwrap() }
    };
    // No labels yet: deleting needs no force (a second, label-free dataset).
    let path = app.dir.path().join("spare.hdf5");
    write_h5(&path, &[20], "");
    let (s, spare) = upload(&app, &path, "spare").await;
    assert_eq!(s, StatusCode::CREATED, "{spare}");
    let r = app
        .admin
        .delete(app.at(&format!("/api/v1/datasets/{}", spare["id"])))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::NO_CONTENT);

    app.label_next(&app.admin, pid, json!([1, 0])).await;
    app.label_next(&app.admin, pid, json!([0, 1])).await;
    for query in ["", "?force=false"] {
        let r = delete(query).await;
        assert_eq!(r.status(), StatusCode::CONFLICT, "{query}");
        let body: Value = r.json().await.unwrap();
        let msg = body["error"].as_str().unwrap();
        assert!(
            msg.contains("2 labels") && msg.contains("1 project") && msg.contains("?force=true"),
            "{msg}"
        );
    }
    let (s, _) = get(&app.admin, app.at(&format!("/api/v1/datasets/{did}"))).await;
    assert_eq!(s, StatusCode::OK, "still there");
    let text = get_text(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/export?format=jsonl")),
    )
    .await;
    assert_eq!(text.lines().count(), 2, "both labels kept: {text}");

    assert_eq!(
        delete("?force=maybe").await.status(),
        StatusCode::BAD_REQUEST
    );
    assert_eq!(delete("?force=true").await.status(), StatusCode::NO_CONTENT);
    let (s, _) = get(&app.admin, app.at(&format!("/api/v1/datasets/{did}"))).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
    let (s, _) = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}"))).await;
    assert_eq!(s, StatusCode::NOT_FOUND, "its project went with it");
    assert_eq!(delete("?force=true").await.status(), StatusCode::NOT_FOUND);
}
both_backends!(
    delete_with_labels_needs_force,
    delete_needs_force_when_labels_would_go
);

/// An NPZ "zip bomb": 12.8 MB of zero observations deflated to a few KB. With a 1 MiB cap per
/// array it is refused from the member's header, naming the array, and nothing is stored.
#[tokio::test]
async fn npz_arrays_past_the_cap_are_refused_before_reading() {
    let app = spawn_with(Backend::Sqlite, |s| {
        s.dataset_limits.max_array_bytes = 1 << 20;
    })
    .await;
    let path = app.dir.path().join("bomb.npz");
    python(&format!(
        r#"
import numpy as np
n = 200_000
np.savez_compressed(r"{}", observations=np.zeros((n, 16), np.float32), actions=np.zeros((n, 1), np.float32),
    rewards=np.zeros(n, np.float32), terminals=np.zeros(n, bool), timeouts=np.zeros(n, bool))
"#,
        path.display()
    ));
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size < 64 << 10, "a few KB: {size}");
    let (s, body) = upload(&app, &path, "bomb").await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    let e = body["error"].as_str().unwrap();
    assert!(
        e.starts_with("bomb.npz: key `observations`: shape [200000, 16]")
            && e.contains("over the limit of 1 MiB per array"),
        "{e}"
    );
    let (_, list) = get(&app.admin, app.at("/api/v1/datasets")).await;
    assert_eq!(list.as_array().unwrap().len(), 1, "only the demo: {list}");
}

fn write_npz(path: &std::path::Path, n: usize) {
    python(&format!(
        r#"
import numpy as np
n = {n}
np.savez_compressed(r"{}", observations=np.ones((n, 4), np.float32), actions=np.zeros((n, 2), np.float32),
    rewards=np.arange(n, dtype=np.float64), terminals=np.zeros(n, bool), timeouts=np.zeros(n, bool))
"#,
        path.display()
    ));
}

/// The reader child runs under a wall-clock limit: past it the child is killed, the upload is
/// a 422 saying it took too long, and nothing is stored. NPZ and HDF5 alike go through it.
#[tokio::test]
async fn a_reader_past_its_time_limit_is_killed() {
    let app = spawn_with(Backend::Sqlite, |s| {
        // Less than starting the process takes.
        s.dataset_limits.timeout = std::time::Duration::from_millis(1);
    })
    .await;
    let npz = app.dir.path().join("slow.npz");
    write_npz(&npz, 40);
    let h5 = app.dir.path().join("slow.hdf5");
    write_h5(&h5, &[20], "");
    for (path, name) in [(&npz, "slow.npz"), (&h5, "slow.hdf5")] {
        let (s, body) = upload(&app, path, name).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
        let e = body["error"].as_str().unwrap();
        assert!(
            e.starts_with(&format!("{name}: ")) && e.contains("took too long"),
            "{e}"
        );
    }
    let (_, list) = get(&app.admin, app.at("/api/v1/datasets")).await;
    assert_eq!(list.as_array().unwrap().len(), 1, "only the demo: {list}");
}

/// The child's address space is limited: one too small for even the binary fails the upload
/// with a 422 about memory (with no limit the same file imports: `npz_imports_too`).
#[tokio::test]
async fn a_reader_past_its_memory_limit_fails_alone() {
    let app = spawn_with(Backend::Sqlite, |s| {
        s.dataset_limits.memory_bytes = Some(16 << 20);
    })
    .await;
    let npz = app.dir.path().join("small.npz");
    write_npz(&npz, 40);
    let (s, body) = upload(&app, &npz, "small").await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    let e = body["error"].as_str().unwrap();
    assert!(e.starts_with("small.npz: ") && e.contains("memory"), "{e}");
    let (_, list) = get(&app.admin, app.at("/api/v1/datasets")).await;
    assert_eq!(list.as_array().unwrap().len(), 1, "only the demo: {list}");
}
