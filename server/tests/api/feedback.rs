//! The four feedback types beyond comparative, through the REST API: project settings, single-
//! and two-segment queries, validation of every encoding (422 with a reason), what is stored,
//! JSONL export (keypoints with global steps) and import, and training from each type's labels.

use crate::both_backends;
use crate::helpers::*;
use crate::training::wait_for;
use reqwest::StatusCode;
use serde_json::{Value, json};
use std::time::Duration;

async fn create(app: &TestApp, body: Value) -> (StatusCode, Value) {
    post(&app.admin, app.at("/api/v1/projects"), body).await
}

/// The caller's next query and its segments.
async fn next(app: &TestApp, c: &reqwest::Client, pid: i64) -> (Value, Value) {
    let (s, n) = get(c, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    assert_eq!(s, StatusCode::OK);
    let q = n["query"].clone();
    let (s, segs) = get(c, app.at(&format!("/api/v1/queries/{}/segments", q["id"]))).await;
    assert_eq!(s, StatusCode::OK);
    (q, segs)
}

async fn label(app: &TestApp, c: &reqwest::Client, q: &Value, v: Value) -> (StatusCode, Value) {
    post(
        c,
        app.at(&format!("/api/v1/queries/{}/labels", q["id"])),
        json!({"label": v}),
    )
    .await
}

async fn refused(app: &TestApp, c: &reqwest::Client, q: &Value, v: Value, needle: &str) {
    let (s, body) = label(app, c, q, v.clone()).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{v}: {body}");
    let e = body["error"].as_str().unwrap_or_default();
    assert!(e.contains(needle), "{v}: `{e}` lacks `{needle}`");
}

async fn export(app: &TestApp, pid: i64) -> Vec<Value> {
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
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

async fn feedback_types(backend: Backend) {
    let app = spawn(backend).await;
    let base = json!({"dataset_id": 1, "segment_length": 20, "num_queries": 5});
    let with = |extra: Value| {
        let mut b = base.clone();
        b.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        b
    };
    // Settings are checked per type.
    let (s, e) = create(
        &app,
        with(json!({"name": "a0", "feedback_type": "attribute"})),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(
        e["error"]
            .as_str()
            .unwrap()
            .contains("at least one attribute")
    );
    let (s, e) = create(&app, with(json!({"name": "v0", "feedback_type": "visual"}))).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    assert!(e["error"].as_str().unwrap().contains("image frames"), "{e}");
    let (s, e) = create(
        &app,
        with(json!({"name": "e0", "feedback_type": "evaluative",
        "feedback_config": {"rating_levels": ["bad", "bad"]}})),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(e["error"].as_str().unwrap().contains("twice"));

    let (s, attr) = create(&app, with(json!({"name": "attr", "feedback_type": "attribute",
        "feedback_config": {"attributes": [{"name": "speed", "description": "how fast"}, {"name": "height"}],
                            "rating_levels": ["ignored"]}}))).await;
    assert_eq!(s, StatusCode::CREATED, "{attr}");
    assert_eq!(
        attr["feedback_config"]["attributes"][0]["description"],
        "how fast"
    );
    assert_eq!(attr["feedback_config"]["rating_levels"], json!([]));
    let (_, eval) = create(
        &app,
        with(json!({"name": "eval", "feedback_type": "evaluative"})),
    )
    .await;
    assert_eq!(
        eval["feedback_config"]["rating_levels"],
        json!(["bad", "average", "good"])
    );
    let (_, key) = create(
        &app,
        with(json!({"name": "key", "feedback_type": "keypoint"})),
    )
    .await;
    let ids: Vec<i64> = [&attr, &eval, &key]
        .iter()
        .map(|p| p["id"].as_i64().unwrap())
        .collect();
    let a = app.annotator("ann", &ids).await;

    // Attribute: two segments, one pair per attribute.
    let (q, segs) = next(&app, &a, ids[0]).await;
    assert_eq!(q["segments"].as_array().unwrap().len(), 2);
    assert_eq!(segs["segments"].as_array().unwrap().len(), 2);
    refused(&app, &a, &q, json!([[1, 0]]), "2 attributes").await;
    refused(&app, &a, &q, json!([[1, 0], [0.7, 0.7]]), "attribute 2").await;
    let (s, l) = label(&app, &a, &q, json!([[1, 0], [0.5, 0.5]])).await;
    assert_eq!(s, StatusCode::CREATED, "{l}");
    assert_eq!(l["label"], json!([[1.0, 0.0], [0.5, 0.5]]));

    // Evaluative: one segment, a rating 0..2.
    let (q, segs) = next(&app, &a, ids[1]).await;
    assert_eq!(q["segments"].as_array().unwrap().len(), 1);
    assert_eq!(segs["segments"].as_array().unwrap().len(), 1);
    refused(&app, &a, &q, json!(3), "outside 0..2").await;
    refused(&app, &a, &q, json!("good"), "integer").await;
    let (s, l) = label(&app, &a, &q, json!(2)).await;
    assert_eq!((s, l["label"].clone()), (StatusCode::CREATED, json!(2)));

    // Keypoint: steps inside the segment, stored sorted and unique.
    let (q, _) = next(&app, &a, ids[2]).await;
    let start = q["segments"][0]["start"].as_i64().unwrap();
    refused(&app, &a, &q, json!([20]), "outside the segment").await;
    refused(&app, &a, &q, json!([]), "at least one").await;
    let (s, l) = label(&app, &a, &q, json!([12, 3, 12])).await;
    assert_eq!(
        (s, l["label"].clone()),
        (StatusCode::CREATED, json!([3, 12]))
    );

    // Exports: single-segment lines have no start_1; keypoints also as global steps.
    let lines = export(&app, ids[2]).await;
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0]["feedback"], "keypoint");
    assert!(lines[0].get("start_1").is_none(), "{}", lines[0]);
    assert_eq!(lines[0]["global_steps"], json!([start + 3, start + 12]));
    let attr_lines = export(&app, ids[0]).await;
    assert!(attr_lines[0]["start_1"].is_i64());

    // Import into another evaluative project: the line format round-trips; errors name lines.
    let (_, eval2) = create(
        &app,
        with(json!({"name": "eval2", "feedback_type": "evaluative"})),
    )
    .await;
    let import = |body: String| {
        let url = app.at(&format!("/api/v1/projects/{}/labels/import", eval2["id"]));
        let admin = app.admin.clone();
        async move {
            let r = admin.post(url).body(body).send().await.unwrap();
            let s = r.status();
            (s, r.json::<Value>().await.unwrap())
        }
    };
    let good = export(&app, ids[1]).await[0].to_string();
    let bad =
        json!({"feedback": "evaluative", "start_0": 0, "start_1": 40, "length": 20, "label": 1});
    let (s, e) = import(format!("{good}\n{bad}\n")).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(e["error"].as_str().unwrap().starts_with("line 2: "), "{e}");
    let (s, sum) = import(format!("{good}\n")).await;
    assert_eq!(s, StatusCode::OK, "{sum}");
    assert_eq!(sum["imported"], 1);
    assert_eq!(
        export(&app, eval2["id"].as_i64().unwrap()).await[0]["label"],
        json!(2)
    );
}

both_backends!(every_feedback_type, feedback_types);

/// Script-teacher ratings (tertiles of the true return) train an MLP with the RbRL loss on the
/// worker, and the run's report compares its rewards with the true ones.
#[tokio::test]
async fn evaluative_labels_train_a_reward_model() {
    let app = spawn(Backend::Sqlite).await;
    let (s, p) = create(
        &app,
        json!({"name": "rated", "dataset_id": 1, "segment_length": 50,
        "num_queries": 1, "feedback_type": "evaluative"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let raw = server::dataset::demo::generate(40, 100, 0);
    let ret = |s: usize| -> f32 { raw.rewards[s..s + 50].iter().sum() };
    let starts: Vec<usize> = (0..300)
        .map(|i| (i * 37) % 40 * 100 + (i * 13) % 51)
        .collect();
    let mut sorted: Vec<f32> = starts.iter().map(|&s| ret(s)).collect();
    sorted.sort_by(f32::total_cmp);
    let (t1, t2) = (sorted[100], sorted[200]);
    let body: String = starts
        .iter()
        .map(|&s| {
            let r = ret(s);
            let class = if r < t1 {
                0
            } else if r < t2 {
                1
            } else {
                2
            };
            format!(
                "{}\n",
                json!({"feedback": "evaluative", "start_0": s, "length": 50, "label": class})
            )
        })
        .collect();
    let pid = p["id"].as_i64().unwrap();
    let r = app
        .admin
        .post(app.at(&format!("/api/v1/projects/{pid}/labels/import")))
        .body(body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK, "{}", r.text().await.unwrap());
    let (s, run) = post(
        &app.admin,
        app.at("/api/v1/reward-models"),
        json!({"project_id": pid,
        "kind": "mlp", "settings": {"epochs": 15, "lr": 0.001, "mlp": {"hidden": [64, 64]}}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{run}");
    let done = wait_for(
        &app,
        run["id"].as_i64().unwrap(),
        &["succeeded", "failed"],
        Duration::from_secs(120),
    )
    .await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let pearson = done["report"]["pearson"].as_f64().unwrap_or(0.0);
    eprintln!(
        "evaluative run: val accuracy {} pearson {pearson}",
        done["report"]["val_accuracy"]
    );
    assert!(pearson > 0.5, "{done}");
}

/// Visual feedback on an image dataset: boxes are checked against the frame, stored in frame
/// pixels, and exported as PASCAL VOC with 1-based pixel boxes.
#[tokio::test]
async fn visual_boxes_validate_and_export_as_pascal_voc() {
    let app = spawn(Backend::Sqlite).await;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frames.hdf5");
    python(&format!(
        r#"
import h5py, numpy as np
n = 60
obs = (np.arange(n * 12 * 16 * 3) % 251).astype(np.uint8).reshape(n, 12, 16, 3)
tmo = np.zeros(n, dtype=bool); tmo[[19, 39, 59]] = True
with h5py.File(r"{}", "w") as f:
    f["observations"] = obs
    f["actions"] = np.zeros((n, 2), dtype=np.float32)
    f["rewards"] = np.arange(n, dtype=np.float32)
    f["terminals"] = np.zeros(n, dtype=bool)
    f["timeouts"] = tmo
"#,
        path.display()
    ));
    let (s, d) = upload(&app, &path, "frames").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    let (s, p) = create(&app, json!({"name": "boxes", "dataset_id": d["id"], "segment_length": 10,
        "num_queries": 3, "feedback_type": "visual", "feedback_config": {"box_classes": ["agent", "goal"]}})).await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let a = app.annotator("ann", &[pid]).await;
    let (q, segs) = next(&app, &a, pid).await;
    assert_eq!(segs["segments"].as_array().unwrap().len(), 1);
    assert_eq!(segs["segments"][0]["frame_shape"], json!([12, 16, 3]));
    let start = q["segments"][0]["start"].as_i64().unwrap();
    let one = |t: i64, class: &str, bx: Value| json!([{"t": t, "class": class, "box": bx}]);
    refused(
        &app,
        &a,
        &q,
        one(0, "agent", json!([0, 0, 17, 5])),
        "leaves the 16x12 image",
    )
    .await;
    refused(
        &app,
        &a,
        &q,
        one(0, "agent", json!([3, 3, 3, 5])),
        "positive area",
    )
    .await;
    refused(
        &app,
        &a,
        &q,
        one(0, "tree", json!([0, 0, 4, 4])),
        "not one of",
    )
    .await;
    refused(
        &app,
        &a,
        &q,
        one(10, "agent", json!([0, 0, 4, 4])),
        "outside the segment",
    )
    .await;
    let good = json!([
        {"t": 5, "class": "goal", "box": [0, 0, 16, 12]},
        {"t": 2, "class": "agent", "box": [1.5, 2, 6, 8]},
        {"t": 2, "class": "goal", "box": [10, 4, 12.5, 6]},
    ]);
    let (s, l) = label(&app, &a, &q, good).await;
    assert_eq!(s, StatusCode::CREATED, "{l}");
    assert_eq!(
        l["label"][0],
        json!({"t": 2, "class": "agent", "box": [1.5, 2.0, 6.0, 8.0]})
    );

    let r = app
        .admin
        .get(app.at(&format!("/api/v1/projects/{pid}/export?format=voc")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let bytes = r.bytes().await.unwrap();
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes.to_vec())).unwrap();
    let mut read = |n: &str| {
        let mut f = z.by_name(n).unwrap_or_else(|_| panic!("{n} missing"));
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut f, &mut v).unwrap();
        v
    };
    let (f2, f5) = (format!("{:08}", start + 2), format!("{:08}", start + 5));
    let xml = String::from_utf8(read(&format!("Annotations/{f2}.xml"))).unwrap();
    for field in [
        "<width>16</width>",
        "<height>12</height>",
        "<depth>3</depth>",
        "<name>agent</name>",
        "<xmin>2</xmin>",
        "<ymin>3</ymin>",
        "<xmax>6</xmax>",
        "<ymax>8</ymax>",
        "<xmin>11</xmin>",
        "<xmax>13</xmax>",
    ] {
        assert!(xml.contains(field), "{field} not in {xml}");
    }
    assert_eq!(xml.matches("<object>").count(), 2);
    let xml5 = String::from_utf8(read(&format!("Annotations/{f5}.xml"))).unwrap();
    assert!(
        xml5.contains("<xmin>1</xmin>")
            && xml5.contains("<xmax>16</xmax>")
            && xml5.contains("<ymax>12</ymax>")
    );
    assert_eq!(&read(&format!("JPEGImages/{f2}.jpg"))[..2], &[0xFF, 0xD8]);
    assert_eq!(
        String::from_utf8(read("ImageSets/Main/trainval.txt")).unwrap(),
        format!("{f2}\n{f5}\n")
    );
    assert_eq!(
        String::from_utf8(read("ImageSets/Main/agent_trainval.txt")).unwrap(),
        format!("{f2}  1\n{f5} -1\n")
    );
    // Other formats are refused for boxes, VOC for other projects.
    let r = app
        .admin
        .get(app.at("/api/v1/projects/1/export?format=voc"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
}

/// Proposal boxes supplied with a visual dataset: admins store them per frame (validated, all or
/// nothing), annotators receive them with the segment's data, datasets without frames refuse them.
#[tokio::test]
async fn proposal_boxes_are_validated_stored_and_served_with_segments() {
    let app = spawn(Backend::Sqlite).await;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frames.hdf5");
    python(&format!(
        r#"
import h5py, numpy as np
n = 40
tmo = np.zeros(n, dtype=bool); tmo[[19, 39]] = True
with h5py.File(r"{}", "w") as f:
    f["observations"] = np.zeros((n, 12, 16, 3), dtype=np.uint8)
    f["actions"] = np.zeros((n, 2), dtype=np.float32)
    f["rewards"] = np.zeros(n, dtype=np.float32)
    f["terminals"] = np.zeros(n, dtype=bool)
    f["timeouts"] = tmo
"#,
        path.display()
    ));
    let (s, d) = upload(&app, &path, "frames").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    let did = d["id"].as_i64().unwrap();
    let put = |c: &reqwest::Client, id: i64, body: Value| {
        let req = c
            .put(app.at(&format!("/api/v1/datasets/{id}/proposals")))
            .json(&body);
        async move {
            let r = req.send().await.unwrap();
            let s = r.status();
            (s, r.json::<Value>().await.unwrap_or(Value::Null))
        }
    };
    let frames = |boxes: Vec<(i64, Value)>| json!({"proposals": boxes.into_iter().map(|(step, b)| json!({"step": step, "boxes": b})).collect::<Vec<_>>()});
    for (body, needle) in [
        (
            frames(vec![(40, json!([{"box": [0, 0, 4, 4]}]))]),
            "outside the dataset",
        ),
        (
            frames(vec![(3, json!([{"box": [0, 0, 17, 4]}]))]),
            "inside the 16×12 frame",
        ),
        (
            frames(vec![(3, json!([{"box": [5, 0, 5, 4]}]))]),
            "xmin < xmax",
        ),
        (
            frames(vec![(3, json!([{"box": [0, 0, 4, 4], "score": 2}]))]),
            "between 0 and 1",
        ),
    ] {
        let (s, e) = put(&app.admin, did, body).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
        assert!(
            e["error"].as_str().unwrap().contains(needle),
            "{e} lacks {needle}"
        );
    }
    // One bad frame among good ones stores nothing.
    let (s, _) = put(
        &app.admin,
        did,
        frames(vec![
            (1, json!([{"box": [0, 0, 4, 4]}])),
            (99, json!([{"box": [0, 0, 4, 4]}])),
        ]),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    let (s, seg) = get(
        &app.admin,
        app.at(&format!(
            "/api/v1/datasets/{did}/segments?start=0&length=20"
        )),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    assert!(seg.get("proposals").is_none(), "{seg}");

    let (s, r) = put(
        &app.admin,
        did,
        frames(vec![
            (2, json!([{"box": [1, 2, 6, 8], "class": "agent", "score": 0.9}, {"box": [10, 4, 12.5, 6]}])),
            (25, json!([{"box": [0, 0, 16, 12]}])),
        ]),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{r}");
    assert_eq!(r["frames"], 2);
    // Replacing a frame's list, and clearing another's.
    let (s, _) = put(&app.admin, did, frames(vec![(25, json!([]))])).await;
    assert_eq!(s, StatusCode::OK);
    let (_, seg) = get(
        &app.admin,
        app.at(&format!(
            "/api/v1/datasets/{did}/segments?start=0&length=40"
        )),
    )
    .await;
    assert_eq!(
        seg["proposals"],
        json!([{"step": 2, "boxes": [{"box": [1.0, 2.0, 6.0, 8.0], "class": "agent", "score": 0.9}, {"box": [10.0, 4.0, 12.5, 6.0]}]}])
    );

    // Annotators see them with the query's segment; they may not change them.
    let (s, p) = create(&app, json!({"name": "boxes", "dataset_id": did, "segment_length": 10,
        "num_queries": 3, "feedback_type": "visual", "feedback_config": {"box_classes": ["agent", "goal"]}})).await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    let a = app.annotator("ann", &[pid]).await;
    let (s, _) = put(&a, did, frames(vec![(2, json!([]))])).await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    let (s, _) = get(
        &a,
        app.at(&format!(
            "/api/v1/datasets/{did}/segments?start=0&length=10"
        )),
    )
    .await;
    assert_eq!(s, StatusCode::FORBIDDEN, "dataset ranges are for admins");
    let (_, n) = get(&a, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    let q = n["query"]["id"].as_i64().unwrap();
    let (s, segs) = get(&a, app.at(&format!("/api/v1/queries/{q}/segments"))).await;
    assert_eq!(s, StatusCode::OK, "{segs}");
    for seg in segs["segments"].as_array().unwrap() {
        let start = seg["start"].as_i64().unwrap();
        let shown = seg["proposals"]
            .as_array()
            .is_some_and(|ps| ps.iter().any(|p| p["step"] == 2));
        assert_eq!(
            shown,
            (start..start + 10).contains(&2),
            "{start}: {}",
            seg["proposals"]
        );
    }

    // A dataset of vectors has no frames to put boxes on.
    let (s, e) = put(
        &app.admin,
        1,
        frames(vec![(0, json!([{"box": [0, 0, 1, 1]}]))]),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(e["error"].as_str().unwrap().contains("image frames"), "{e}");
}
