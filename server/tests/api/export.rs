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

#[tokio::test]
async fn clean_offline_rlhf_pickles_load_in_python() {
    let app = spawn(Backend::Sqlite).await;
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
    let zip_path = app.dir.path().join("labels.zip");
    std::fs::write(&zip_path, r.bytes().await.unwrap()).unwrap();
    let out = python(&format!(
        r#"
import pickle, zipfile, json, numpy as np
z = zipfile.ZipFile(r"{}")
names = sorted(z.namelist())
tail = "domain_demo_env_pointmass_num_3_len_50_{pid}.pkl"
assert names == sorted(["human_label_" + tail, "indices_1_" + tail, "indices_2_" + tail]), names
lab = pickle.loads(z.read("human_label_" + tail))
i1 = pickle.loads(z.read("indices_1_" + tail))
i2 = pickle.loads(z.read("indices_2_" + tail))
assert isinstance(lab, np.ndarray) and lab.dtype == np.int64 and lab.shape == (3,), (lab.dtype, lab.shape)
assert i1.dtype == np.int32 and i1.shape == (3,) and i2.dtype == np.int32 and i2.shape == (3,)
print(json.dumps({{"labels": lab.tolist(), "i1": i1.tolist(), "i2": i2.tolist()}}))
"#,
        zip_path.display()
    ));
    let got: Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(got["labels"], json!([0, -1, 1]));
    let i1: Vec<Value> = exported.iter().map(|l| l["start_0"].clone()).collect();
    let i2: Vec<Value> = exported.iter().map(|l| l["start_1"].clone()).collect();
    assert_eq!(got["i1"], Value::Array(i1));
    assert_eq!(got["i2"], Value::Array(i2));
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
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
            .args(args)
            .env("DATABASE_URL", &app.db_url)
            .output()
            .unwrap()
    };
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
        assert!(
            !n.contains(['/', '\\', ':', '\0']) && !n.contains("..") && !n.starts_with('.'),
            "{n}"
        );
        assert!(
            n.ends_with(&format!("_domain_a_b_env_C_x_num_1_len_10_{pid}.pkl")),
            "{n}"
        );
    }
}
