//! Label sets from the RLHF ecosystem (#18): the released Uni-RLHF / Clean-Offline-RLHF pickles
//! go in through the CLI and the API, land on the raw steps their `qlearning_dataset` positions
//! name (worked out independently in NumPy), and come out of our export with the same values.

use crate::both_backends;
use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::{Value, json};
use std::path::Path;

/// Episodes ending in timeouts, except the third, which ends in a terminal (kept by
/// `qlearning_dataset`, so a segment may not cross from it into the fourth).
const EPISODES: [usize; 5] = [37, 25, 60, 41, 30];
const LEN: usize = 10;

/// A dataset with timeouts and a comparative project on it; returns (dataset, project) ids.
async fn setup(app: &TestApp, project: &str) -> (Value, i64) {
    let h5 = app.dir.path().join("timeouts.hdf5");
    if !h5.exists() {
        write_h5(
            &h5,
            &EPISODES,
            &r#"
with h5py.File(r"PATH", "r+") as f:
    f["timeouts"][121] = False
    f["terminals"][121] = True
"#
            .replace("PATH", &h5.display().to_string()),
        );
    }
    let (_, list) = get(&app.admin, app.at("/api/v1/datasets")).await;
    let d = match list
        .as_array()
        .and_then(|l| l.iter().find(|d| d["name"] == "with-timeouts"))
    {
        Some(d) => d.clone(),
        None => {
            let (s, d) = upload(app, &h5, "with-timeouts").await;
            assert_eq!(s, StatusCode::CREATED, "{d}");
            d
        }
    };
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": project, "dataset_id": d["id"], "segment_length": LEN,
            "num_queries": 1, "overlap": 1, "quality": {"gold_rate": 0.0}}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    (d, p["id"].as_i64().unwrap())
}

/// Writes released-style label sets under `out` with NumPy and returns, per set, the raw
/// `(start_0, start_1, label)` each label must land on, worked out from `qlearning_dataset`.
fn released_sets(h5: &Path, out: &Path, env: &str) -> Value {
    let script = r#"
import json, os, pickle, zipfile
import h5py, numpy as np

H5, OUT, ENV, L = r"{h5}", r"{out}", "{env}", {len}
with h5py.File(H5, "r") as f:
    timeouts = f["timeouts"][:]
    terminals = f["terminals"][:]
n = len(timeouts)
# D4RL's qlearning_dataset (terminate_on_end=False): raw steps 0..n-2 minus timeouts.
kept = [i for i in range(n - 1) if not timeouts[i]]
episode = np.cumsum(np.concatenate([[0], (timeouts | terminals)[:-1]]))
# Positions whose slice is one stretch of raw steps inside one episode.
valid = [q for q in range(len(kept) - L + 1)
         if kept[q + L - 1] - kept[q] == L - 1 and episode[kept[q]] == episode[kept[q + L - 1]]]
rng = np.random.default_rng(7)

def write_set(folder, num, suffix, st, protocol, task=ENV):
    i1 = rng.choice(valid, num)
    i2 = rng.choice(valid, num)
    codes = rng.choice([0, 1, -1], num)
    if st:
        labels = np.array([[1.0, 0.0] if c == 0 else [0.0, 1.0] if c == 1 else [0.5, 0.5]
                           for c in codes], dtype=np.float32)
    else:
        labels = codes.astype(np.int64)
    d = os.path.join(OUT, folder, task + "_human_labels")
    os.makedirs(d, exist_ok=True)
    tail = f"domain_d4rl_env_{task}_num_{num}_len_{L}_{suffix}"
    for kind, arr in (("human_label", labels), ("indices_1", i1), ("indices_2", i2)):
        with open(os.path.join(d, f"{kind}_{tail}"), "wb") as fp:
            pickle.dump(arr, fp, protocol=protocol)
    return [[int(kept[a]), int(kept[b]), [[1, 0], [0, 1], [0.5, 0.5]][[0, 1, -1].index(int(c))]]
            for a, b, c in zip(i1, i2, codes)]

human = write_set("human", 40, "1677849011", False, 4)
# A second task beside it, as in the released collection: not this project's.
write_set("human", 5, "1677849012", False, 4, task="walker2d-medium-replay-v2")
scripted = write_set("scripted", 30, "st", True, 5)
with zipfile.ZipFile(os.path.join(OUT, "scripted.zip"), "w") as z:
    for root, _, files in os.walk(os.path.join(OUT, "scripted")):
        for name in files:
            path = os.path.join(root, name)
            z.write(path, os.path.relpath(path, os.path.join(OUT, "scripted")))
print(json.dumps({"human": human, "scripted": scripted}))
"#;
    let out_s = python(
        &script
            .replace("{h5}", &h5.display().to_string())
            .replace("{out}", &out.display().to_string())
            .replace("{env}", env)
            .replace("{len}", &LEN.to_string()),
    );
    serde_json::from_str(out_s.trim()).unwrap()
}

/// A project's labels as `[start_0, start_1, label]`, from its JSONL export (raw positions).
async fn stored(app: &TestApp, pid: i64) -> Vec<Value> {
    let r = app
        .admin
        .get(app.at(&format!("/api/v1/projects/{pid}/export?format=jsonl")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    r.text()
        .await
        .unwrap()
        .lines()
        .map(|l| {
            let v: Value = serde_json::from_str(l).unwrap();
            let label: Vec<f64> = v["label"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            json!([v["start_0"], v["start_1"], label])
        })
        .collect()
}

fn as_floats(expected: &Value) -> Vec<Value> {
    expected
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            let label: Vec<f64> = e[2]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            json!([e[0], e[1], label])
        })
        .collect()
}

async fn import_zip(app: &TestApp, pid: i64, zip: Vec<u8>) -> (StatusCode, Value) {
    let r = app
        .admin
        .post(app.at(&format!(
            "/api/v1/projects/{pid}/labels/import?format=clean-offline-rlhf"
        )))
        .header("content-type", "application/zip")
        .body(zip)
        .send()
        .await
        .unwrap();
    let s = r.status();
    (s, r.json().await.unwrap_or(Value::Null))
}

async fn export_zip(app: &TestApp, pid: i64) -> Vec<u8> {
    let r = app
        .admin
        .get(app.at(&format!(
            "/api/v1/projects/{pid}/export?format=clean-offline-rlhf"
        )))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(r.headers()["x-unirlhf-left-out"], "0");
    r.bytes().await.unwrap().to_vec()
}

both_backends!(
    released_label_sets_go_in_and_come_out_the_same,
    released_sets_round_trip
);

async fn released_sets_round_trip(backend: Backend) {
    let app = spawn(backend).await;
    let (d, human_p) = setup(&app, "human").await;
    let env = d["env"].as_str().unwrap().to_string();
    let h5 = app.dir.path().join("timeouts.hdf5");
    let sets_dir = app.dir.path().join("released");
    let expected = released_sets(&h5, &sets_dir, &env);

    // The CLI, on the released folder (two tasks side by side: this project's env is taken).
    let human = sets_dir.join("human");
    let out = app.cli(&[
        "labels",
        "import",
        "--format",
        "clean-offline-rlhf",
        human.to_str().unwrap(),
        "--project",
        "human",
        "--annotator",
        "uni-rlhf-crowd",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("imported 40 labels"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(stored(&app, human_p).await, as_floats(&expected["human"]));
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{human_p}/labels")),
    )
    .await;
    assert_eq!(labels[0]["annotator"], "uni-rlhf-crowd");

    // The API, on a zip of a scripted teacher's float (N, 2) labels.
    let (_, st_p) = setup(&app, "scripted").await;
    let zip = std::fs::read(sets_dir.join("scripted.zip")).unwrap();
    let (s, summary) = import_zip(&app, st_p, zip).await;
    assert_eq!(s, StatusCode::OK, "{summary}");
    assert_eq!(summary["imported"], 30);
    assert_eq!(stored(&app, st_p).await, as_floats(&expected["scripted"]));

    // Our export holds the very arrays that went in, and imports back the same.
    let ours = export_zip(&app, human_p).await;
    let ours_path = app.dir.path().join("ours.zip");
    std::fs::write(&ours_path, &ours).unwrap();
    let same = python(&format!(
        r#"
import glob, os, pickle, zipfile
import numpy as np
z = zipfile.ZipFile(r"{ours}")
mine = sorted(n for n in z.namelist())
theirs = sorted(glob.glob(os.path.join(r"{src}", "{env}_human_labels", "*")))
for m, t in zip(mine, theirs):
    a = pickle.loads(z.read(m))
    b = pickle.load(open(t, "rb"))
    assert np.array_equal(a, b), (m, t, a, b)
print(len(mine))
"#,
        ours = ours_path.display(),
        src = sets_dir.join("human").display(),
    ));
    assert_eq!(same.trim(), "3");
    let (_, again_p) = setup(&app, "again").await;
    let (s, summary) = import_zip(&app, again_p, ours).await;
    assert_eq!(s, StatusCode::OK, "{summary}");
    assert_eq!(
        stored(&app, again_p).await,
        stored(&app, human_p).await,
        "our export imports back unchanged"
    );
}

#[tokio::test]
async fn bad_label_sets_are_refused_naming_the_file_and_store_nothing() {
    let app = spawn(Backend::Sqlite).await;
    let (d, pid) = setup(&app, "guarded").await;
    let env = d["env"].as_str().unwrap().to_string();
    let work = app.dir.path().join("bad");
    std::fs::create_dir_all(&work).unwrap();
    // Each case: a zip of three files, one of them wrong.
    let zip_of = |label: &str, i1: &str, i2: &str| -> Vec<u8> {
        let path = work.join("set.zip");
        python(&format!(
            r#"
import os, pickle, zipfile
import numpy as np
class Evil:
    def __reduce__(self):
        return (os.system, ("touch " + r"{work}/pwned",))
parts = {{"human_label": {label}, "indices_1": {i1}, "indices_2": {i2}}}
with zipfile.ZipFile(r"{path}", "w") as z:
    for kind, value in parts.items():
        z.writestr(f"{env}_human_labels/{{kind}}_domain_d4rl_env_{env}_num_2_len_{len}_1", pickle.dumps(value))
"#,
            work = work.display(),
            path = path.display(),
            len = LEN,
        ));
        std::fs::read(&path).unwrap()
    };
    let cases = [
        (
            zip_of("Evil()", "np.array([0, 50])", "np.array([60, 70])"),
            vec!["human_label_domain_d4rl", "`posix.system`"],
        ),
        (
            // q 30 .. 40 runs over raw step 36, the first episode's timeout.
            zip_of(
                "np.array([0, 1])",
                "np.array([0, 30])",
                "np.array([60, 70])",
            ),
            vec!["indices_1_domain_d4rl", "index 1", "start 30", "drops"],
        ),
        (
            // q 111 .. 121 is raw 113 .. 123: across the terminal at raw 121.
            zip_of(
                "np.array([0, 1])",
                "np.array([0, 1])",
                "np.array([111, 70])",
            ),
            vec!["index 0", "inside one episode"],
        ),
        (
            zip_of("np.array([0, 3])", "np.array([0, 1])", "np.array([60, 70])"),
            vec!["human_label_domain_d4rl", "index 1", "label 3"],
        ),
        (
            zip_of("np.array([0])", "np.array([0, 1])", "np.array([60, 70])"),
            vec!["different numbers of labels"],
        ),
        (b"not a zip".to_vec(), vec!["not a zip archive"]),
    ];
    for (zip, says) in cases {
        let (s, body) = import_zip(&app, pid, zip).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
        let msg = body["error"].as_str().unwrap();
        for part in says {
            assert!(msg.contains(part), "`{part}` missing from: {msg}");
        }
    }
    assert!(!work.join("pwned").exists(), "nothing in a pickle runs");
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    assert_eq!(labels.as_array().unwrap().len(), 0, "nothing was stored");

    // A format the server does not know, and a project of another feedback type.
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{pid}/labels/import?format=csv")))
        .body("x")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "ratings", "dataset_id": d["id"], "segment_length": LEN,
            "num_queries": 1, "feedback_type": "evaluative"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let good = zip_of("np.array([0, 1])", "np.array([0, 1])", "np.array([60, 70])");
    let (s, body) = import_zip(&app, p["id"].as_i64().unwrap(), good.clone()).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(
        body["error"].as_str().unwrap().contains("comparative"),
        "{body}"
    );
    // The same good set goes in where it fits.
    let (s, body) = import_zip(&app, pid, good).await;
    assert_eq!(s, StatusCode::OK, "{body}");
    assert_eq!(body["imported"], 2);
}

#[tokio::test]
async fn scripted_teacher_labels_follow_the_returns_and_the_index_rules() {
    let app = spawn(Backend::Sqlite).await;
    let (_, pid) = setup(&app, "st").await;
    let h5 = app.dir.path().join("timeouts.hdf5");
    let out = app.dir.path().join("st.jsonl");
    let run = |args: &[&str]| app.cli(args);
    // Every drawable pair of the file, at threshold 10 (the reference's MuJoCo setting).
    let o = run(&[
        "labels",
        "generate",
        "--dataset",
        h5.to_str().unwrap(),
        "--num",
        "400",
        "--length",
        "10",
        "--threshold",
        "10",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("wrote 400 Comparative labels"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let lines: Vec<Value> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 400);
    // Reward = global step: a segment at s returns 10 s + 45, so pairs one step apart tie.
    for l in &lines {
        let (a, b) = (
            l["start_0"].as_i64().unwrap(),
            l["start_1"].as_i64().unwrap(),
        );
        let want = match (a - b).abs() {
            0 | 1 => json!([0.5, 0.5]),
            _ if a > b => json!([1, 0]),
            _ => json!([0, 1]),
        };
        assert_eq!(l["label"], want, "{a} vs {b}");
        assert_eq!(l["annotator"], "scripted-teacher");
    }
    // They import into the project and export as Clean-Offline-RLHF with nothing left out.
    let o = run(&["labels", "import", out.to_str().unwrap(), "--project", "st"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    export_zip(&app, pid).await;
    // The same from the stored dataset, by name, with noise: as many answers changed as said.
    let noisy_path = app.dir.path().join("noisy.jsonl");
    let o = run(&[
        "labels",
        "generate",
        "--dataset",
        "with-timeouts",
        "--num",
        "400",
        "--length",
        "10",
        "--threshold",
        "10",
        "--seed",
        "3",
        "--noise",
        "0.25",
        "--out",
        noisy_path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stdout).to_string();
    let noisy: Vec<Value> = std::fs::read_to_string(&noisy_path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let changed = lines
        .iter()
        .zip(&noisy)
        .filter(|(a, b)| a["label"] != b["label"])
        .count();
    let ties = lines
        .iter()
        .filter(|l| l["label"] == json!([0.5, 0.5]))
        .count();
    assert!(said.contains(&format!("{ties} ties")), "{said}");
    assert!(
        (60..140).contains(&changed),
        "{changed} of 400 changed: {said}"
    );
    // A bad request names the problem.
    let o = run(&[
        "labels",
        "generate",
        "--dataset",
        h5.to_str().unwrap(),
        "--num",
        "10",
        "--length",
        "100",
        "--out",
        noisy_path.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no episode has 100 steps"));
}
