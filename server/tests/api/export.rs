//! Exports: JSONL round trip through import, and the Clean-Offline-RLHF pickles read by Python.

use crate::both_backends;
use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::{Value, json};

/// Labels three demo queries as left / equal / right and returns the project id.
async fn label_three(app: &TestApp) -> i64 {
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    for label in [json!([1, 0]), json!([0.5, 0.5]), json!([0, 1])] {
        let (_, next) = get(&app.admin, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
        let q = next["query"]["id"].as_i64().unwrap();
        let (s, _) = post(
            &app.admin,
            app.at(&format!("/api/v1/queries/{q}/labels")),
            json!({"label": label}),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED);
    }
    pid
}

fn lines(text: &str) -> Vec<Value> {
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

async fn round_trip(backend: Backend) {
    let app = spawn(backend).await;
    let pid = label_three(&app).await;
    let text = app
        .admin
        .get(app.at(&format!("/api/v1/projects/{pid}/export?format=jsonl")))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let exported = lines(&text);
    assert_eq!(exported.len(), 3);
    for l in &exported {
        assert_eq!(l["feedback"], "comparative");
        assert_eq!(l["annotator"], "admin");
        assert_eq!(l["length"], 50);
        assert!(
            l["start_0"].is_i64()
                && l["start_1"].is_i64()
                && l["created_at"].is_string()
                && l["query"].is_i64()
        );
    }
    assert_eq!(exported[1]["label"], json!([0.5, 0.5]));

    // Import into a fresh project on the same dataset; only the required fields for one line.
    let (s, p2) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "copy", "dataset_id": 1, "segment_length": 50, "num_queries": 1}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let p2 = p2["id"].as_i64().unwrap();
    let mut body = text.clone();
    let minimal = json!({"feedback": "comparative", "start_0": exported[0]["start_1"], "start_1": exported[0]["start_0"], "length": 50, "label": [0.7, 0.3]});
    body.push_str(&format!("{minimal}\n"));
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{p2}/labels/import")))
        .body(body.clone())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let summary: Value = r.json().await.unwrap();
    assert_eq!(summary["imported"], 4, "{summary}");
    // Importing again adds nothing.
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{p2}/labels/import")))
        .body(body)
        .send()
        .await
        .unwrap();
    let summary: Value = r.json().await.unwrap();
    assert_eq!(summary["imported"], 0);
    assert_eq!(summary["duplicates"], 4);

    let text2 = app
        .admin
        .get(app.at(&format!("/api/v1/projects/{p2}/export?format=jsonl")))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let again = lines(&text2);
    assert_eq!(again.len(), 4);
    for (a, b) in exported.iter().zip(&again) {
        for k in [
            "feedback",
            "annotator",
            "start_0",
            "start_1",
            "length",
            "label",
            "created_at",
        ] {
            assert_eq!(a[k], b[k], "{k}");
        }
    }
    assert_eq!(again[3]["annotator"], "admin");
    assert_eq!(again[3]["label"], json!([0.7, 0.3]));

    // Bad lines are refused with their line number, and nothing is imported.
    let bad = format!(
        "{minimal}\n{{\"feedback\":\"comparative\",\"start_0\":95,\"start_1\":0,\"length\":50,\"label\":[1,0]}}\n"
    );
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{p2}/labels/import")))
        .body(bad)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let err: Value = r.json().await.unwrap();
    assert!(
        err["error"].as_str().unwrap().starts_with("line 2"),
        "{err}"
    );
}
both_backends!(jsonl_export_import_round_trip, round_trip);

/// The Clean-Offline-RLHF export points its loader at the steps the annotator was shown. The
/// loader indexes D4RL's `qlearning_dataset` output (the last step dropped, every timeout step
/// skipped), not the raw file; an independent NumPy re-implementation of that function and of
/// `load_queries_with_indices` reads each exported label's observations, which must equal the
/// ones `/queries/{id}/segments` gave the annotator. A label of a raw segment holding a dropped
/// step has no position there: it is left out and counted.
#[tokio::test]
async fn clean_offline_rlhf_indices_point_where_the_annotator_looked() {
    let app = spawn(Backend::Sqlite).await;
    let h5 = app.dir.path().join("timeouts.hdf5");
    // Episodes ending in timeouts, one in a terminal (kept by qlearning_dataset).
    write_h5(
        &h5,
        &[37, 25, 60, 41, 30],
        r#"
with h5py.File(r"PATH", "r+") as f:
    f["timeouts"][61] = False
    f["terminals"][61] = True
"#
        .replace("PATH", &h5.display().to_string())
        .as_str(),
    );
    let (s, d) = upload(&app, &h5, "with-timeouts").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "indexed", "dataset_id": d["id"], "segment_length": 10,
            "num_queries": 30, "overlap": 1, "quality": {"gold_rate": 0.0}}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let a = app.annotator("looker", &[pid]).await;
    // What the annotator saw, label by label.
    let mut shown = Vec::new();
    let codes = [json!([1, 0]), json!([0, 1]), json!([0.5, 0.5])];
    for i in 0..30 {
        let (_, n) = get(&a, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
        let q = n["query"]["id"].as_i64().unwrap();
        let (s, segs) = get(&a, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
        assert_eq!(s, StatusCode::OK, "{segs}");
        let obs: Vec<Vec<f32>> = (0..2)
            .map(|k| f32s(&segs["segments"][k]["observations"]))
            .collect();
        let (s, l) = post(
            &a,
            app.at(&format!("/api/v1/queries/{q}/labels")),
            json!({ "label": codes[i % 3] }),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED, "{l}");
        shown.push((i % 3, obs));
    }
    // One more label, imported on raw steps 27..37: step 36 ends episode 0 in a timeout.
    let line = json!({"feedback": "comparative", "start_0": 27, "start_1": 40, "length": 10,
        "label": [1, 0]});
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{pid}/labels/import")))
        .body(format!("{line}\n"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK, "{}", r.text().await.unwrap());

    let r = app
        .admin
        .get(app.at(&format!(
            "/api/v1/projects/{pid}/export?format=clean-offline-rlhf"
        )))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(r.headers()["content-type"], "application/zip");
    // Only the imported one: the sampler draws no segment holding a dropped step.
    assert_eq!(r.headers()["x-unirlhf-left-out"], "1");
    let zip_path = app.dir.path().join("labels.zip");
    std::fs::write(&zip_path, r.bytes().await.unwrap()).unwrap();
    let out = python(&format!(
        r#"
import glob, json, os, pickle, zipfile
import h5py, numpy as np

def qlearning_dataset(f):
    # D4RL's qlearning_dataset with terminate_on_end=False, as Clean-Offline-RLHF calls it.
    n = f["rewards"].shape[0]
    obs = []
    for i in range(n - 1):
        if f["timeouts"][i]:
            continue
        obs.append(f["observations"][i].astype(np.float32))
    return {{"observations": np.array(obs)}}

def load_queries_with_indices(dataset, label_dir, env, length):
    # The released loader: files by pattern, label / indices_1 / indices_2 in sorted order.
    pattern = os.path.join(label_dir, env + "_human_labels", "*_len_" + str(length) + "_*")
    files = sorted(glob.glob(pattern))
    assert len(files) == 3, files
    lab, i1, i2 = (pickle.load(open(p, "rb")) for p in files)
    o1 = np.stack([dataset["observations"][s:s + length] for s in i1])
    o2 = np.stack([dataset["observations"][s:s + length] for s in i2])
    return lab, o1, o2

out = r"{dir}"
zipfile.ZipFile(r"{zip}").extractall(out)
env = [d[:-len("_human_labels")] for d in os.listdir(out) if d.endswith("_human_labels")]
assert len(env) == 1, os.listdir(out)
with h5py.File(r"{h5}", "r") as f:
    ds = qlearning_dataset(f)
lab, o1, o2 = load_queries_with_indices(ds, out, env[0], 10)
assert lab.dtype == np.int64 and lab.shape == (30,), (lab.dtype, lab.shape)
print(json.dumps({{"labels": lab.tolist(), "o1": o1.reshape(30, -1).tolist(),
    "o2": o2.reshape(30, -1).tolist()}}))
"#,
        dir = app.dir.path().join("unzipped").display(),
        zip = zip_path.display(),
        h5 = h5.display(),
    ));
    let got: Value = serde_json::from_str(out.trim()).unwrap();
    let as_f32 = |v: &Value| -> Vec<f32> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect()
    };
    // The export keeps the store's label order, which is the order they were given in.
    for (i, (code, obs)) in shown.iter().enumerate() {
        assert_eq!(got["labels"][i], json!([0, 1, -1][*code]), "label {i}");
        assert_eq!(as_f32(&got["o1"][i]), obs[0], "label {i}, first segment");
        assert_eq!(as_f32(&got["o2"][i]), obs[1], "label {i}, second segment");
    }
}

#[tokio::test]
async fn cli_imports_and_exports_labels() {
    let app = spawn(Backend::Sqlite).await;
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "scripted", "dataset_id": 1, "segment_length": 20, "num_queries": 1}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let pid = p["id"].as_i64().unwrap();
    // A script teacher's labels, made outside the platform.
    let file = app.dir.path().join("teacher.jsonl");
    std::fs::write(
        &file,
        "{\"feedback\":\"comparative\",\"start_0\":0,\"start_1\":100,\"length\":20,\"label\":[1,0],\"annotator\":\"script-teacher\"}\n\
         {\"feedback\":\"comparative\",\"start_0\":200,\"start_1\":300,\"length\":20,\"label\":[0.5,0.5],\"annotator\":\"script-teacher\"}\n",
    )
    .unwrap();
    let run = |args: &[&str]| app.cli(args);
    let out = run(&[
        "labels",
        "import",
        file.to_str().unwrap(),
        "--project",
        "scripted",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("imported 2 labels"));
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    assert_eq!(labels.as_array().unwrap().len(), 2);
    assert_eq!(labels[0]["annotator"], "script-teacher");

    let out_file = app.dir.path().join("out.jsonl");
    let out = run(&[
        "labels",
        "export",
        "--project",
        &pid.to_string(),
        "--out",
        out_file.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let exported = lines(&std::fs::read_to_string(&out_file).unwrap());
    assert_eq!(exported.len(), 2);
    assert_eq!(exported[1]["label"], json!([0.5, 0.5]));

    // A line that crosses an episode end (episodes are 100 steps) names its line and the file.
    std::fs::write(&file, "{\"feedback\":\"comparative\",\"start_0\":90,\"start_1\":0,\"length\":20,\"label\":[1,0]}\n").unwrap();
    let out = run(&[
        "labels",
        "import",
        file.to_str().unwrap(),
        "--project",
        "scripted",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("teacher.jsonl") && err.contains("line 1"),
        "{err}"
    );
}

/// A dataset and project with hostile names (path separators, `..`, a drive letter): every
/// entry of the Clean-Offline-RLHF zip is one plain file name, and the download's file name
/// header carries nothing of them.
#[tokio::test]
async fn hostile_names_cannot_escape_the_export_zip() {
    let app = spawn(Backend::Sqlite).await;
    let path = app.dir.path().join("small.hdf5");
    write_h5(&path, &[60, 60], "");
    let form = reqwest::multipart::Form::new()
        .text("name", "../../evil")
        .text("domain", "a/b")
        .text("env", "C:\\x\\..\\..")
        .part(
            "file",
            reqwest::multipart::Part::bytes(std::fs::read(&path).unwrap()).file_name("small.hdf5"),
        );
    let r = app
        .admin
        .post(app.at("/api/v1/datasets"))
        .multipart(form)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::CREATED);
    let d: Value = r.json().await.unwrap();
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "../\"x\r\ny", "dataset_id": d["id"], "segment_length": 10, "num_queries": 5}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    app.label_next(&app.admin, pid, json!([1, 0])).await;

    let r = app
        .admin
        .get(app.at(&format!(
            "/api/v1/projects/{pid}/export?format=clean-offline-rlhf"
        )))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(
        r.headers()["content-disposition"],
        format!("attachment; filename=\"project_{pid}_clean_offline_rlhf.zip\"").as_str()
    );
    let bytes = r.bytes().await.unwrap();
    let z = zip::ZipArchive::new(std::io::Cursor::new(bytes.to_vec())).unwrap();
    let names: Vec<String> = z.file_names().map(String::from).collect();
    assert_eq!(names.len(), 3, "{names:?}");
    for n in &names {
        // One folder, as the released loader expects (`{env}_human_labels/`), then the file.
        let (dir, file) = n.split_once('/').unwrap();
        assert_eq!(dir, "C_x_human_labels", "{n}");
        assert!(
            !file.contains(['/', '\\', ':', '\0'])
                && !file.contains("..")
                && !file.starts_with('.'),
            "{n}"
        );
        assert!(
            file.ends_with(&format!("_domain_a_b_env_C_x_num_1_len_10_{pid}.pkl")),
            "{n}"
        );
    }
}
