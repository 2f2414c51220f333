//! Dataset formats from the ecosystem (#18) through the real upload and CLI: Minari files the
//! `minari` package writes, image layouts chosen or refused as ambiguous, and rendered frames
//! beside vector observations (in the file, or a side file).

use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::{Value, json};

/// The bytes of a segment's `frames` (base64 in the answer).
fn frame_bytes(seg: &Value) -> Vec<u8> {
    use base64::Engine as _;
    base64::engine::general_purpose::STANDARD
        .decode(seg["frames"].as_str().expect("frames"))
        .unwrap()
}

#[tokio::test]
async fn minari_datasets_upload_with_their_observation_keys() {
    let app = spawn(Backend::Sqlite).await;
    let root = app.dir.path().join("minari");
    python(&format!(
        r#"
import os, warnings
warnings.simplefilter("ignore")
os.environ["MINARI_DATASETS_PATH"] = r"{root}"
import numpy as np, minari
from gymnasium import spaces
from minari.data_collector.episode_buffer import EpisodeBuffer
rng = np.random.default_rng(1)
space = spaces.Dict({{"arm": spaces.Dict({{"joints": spaces.Box(-1, 1, (3,), np.float32)}}),
                      "target": spaces.Box(-1, 1, (2,), np.float32)}})
buffers = [EpisodeBuffer(
    observations={{"arm": {{"joints": rng.normal(size=(T + 1, 3)).astype(np.float32)}},
                  "target": rng.normal(size=(T + 1, 2)).astype(np.float32)}},
    actions=rng.normal(size=(T, 2)).astype(np.float32), rewards=list(rng.normal(size=T)),
    terminations=[False] * T, truncations=[False] * (T - 1) + [True], infos={{}})
    for T in (30, 25, 40)]
minari.create_dataset_from_buffers("arm/reach-v0", buffers, observation_space=space,
    action_space=spaces.Box(-1, 1, (2,), np.float32), algorithm_name="random", author="t",
    author_email="t@t.org", code_permalink="https://example.org")
"#,
        root = root.display()
    ));
    let file = root.join("arm/reach-v0/data/main_data.hdf5");
    let (s, d) = upload(&app, &file, "arm-reach").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    assert_eq!(d["num_steps"], 95);
    assert_eq!(d["num_episodes"], 3);
    assert_eq!(d["obs_shape"], json!([5]));
    assert_eq!(
        d["obs_keys"],
        json!([{"name": "arm/joints", "shape": [3]}, {"name": "target", "shape": [2]}])
    );
    // Each episode ends in a truncation: sampled segments leave its last step out.
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "arm", "dataset_id": d["id"], "segment_length": 24, "num_queries": 3}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
}

#[tokio::test]
async fn image_layouts_are_chosen_at_upload_when_ambiguous() {
    let app = spawn(Backend::Sqlite).await;
    let file = app.dir.path().join("either.hdf5");
    write_h5(
        &file,
        &[20, 20],
        &format!(
            r#"
with h5py.File(r"{}", "r+") as f:
    del f["observations"]
    f["observations"] = (np.arange(40 * 3 * 6 * 4) % 251).astype(np.uint8).reshape(40, 3, 6, 4)
"#,
            file.display()
        ),
    );
    let send = |layout: Option<&str>, name: &str| {
        let mut form = reqwest::multipart::Form::new()
            .text("name", name.to_owned())
            .part(
                "file",
                reqwest::multipart::Part::bytes(std::fs::read(&file).unwrap())
                    .file_name("either.hdf5"),
            );
        if let Some(l) = layout {
            form = form.text("image_layout", l.to_owned());
        }
        app.post_form("/api/v1/datasets", form)
    };
    let (s, body) = send(None, "auto").await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(
        body["error"]
            .as_str()
            .unwrap()
            .contains("could be NHWC or NCHW"),
        "{body}"
    );
    let (s, _) = send(Some("sideways"), "bad").await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    let (s, d) = send(Some("nchw"), "chosen").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    assert_eq!(d["frame_shape"], json!([6, 4, 3]));
    // The first frame, channels last: pixel (y, x), channel c was [c, y, x] in the file.
    let (s, seg) = get(
        &app.admin,
        app.at(&format!(
            "/api/v1/datasets/{}/segments?start=0&length=1",
            d["id"]
        )),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{seg}");
    let px = frame_bytes(&seg);
    let want: Vec<u8> = (0..6 * 4)
        .flat_map(|p| (0..3).map(move |c| ((c * 24 + p) % 251) as u8))
        .collect();
    assert_eq!(px, want);
}

#[tokio::test]
async fn rendered_frames_beside_vector_observations_reach_the_player() {
    let app = spawn(Backend::Sqlite).await;
    let dir = app.dir.path();
    python(&format!(
        r#"
import h5py, numpy as np
n = 40
d = {{
    "observations": np.arange(n * 3, dtype=np.float32).reshape(n, 3),
    "actions": np.zeros((n, 2), np.float32),
    "rewards": np.arange(n, dtype=np.float32),
    "terminals": np.zeros(n, bool),
    "timeouts": np.arange(n) % 20 == 19,
    "infos/frames": (np.arange(n * 8 * 6 * 3) % 251).astype(np.uint8).reshape(n, 8, 6, 3),
}}
with h5py.File(r"{dir}/framed.hdf5", "w") as f:
    for k, v in d.items():
        f[k] = v
np.savez(r"{dir}/framed.npz", **d)
d["infos/frames"] = d["infos/frames"][:-1]
np.savez(r"{dir}/short.npz", **d)
"#,
        dir = dir.display()
    ));
    for file in ["framed.hdf5", "framed.npz"] {
        let (s, d) = upload(&app, &dir.join(file), file).await;
        assert_eq!(s, StatusCode::CREATED, "{d}");
        assert_eq!(
            d["obs_shape"],
            json!([3]),
            "{file}: the states stay the observations"
        );
        assert_eq!(d["frame_shape"], json!([8, 6, 3]), "{file}");
        assert_eq!(d["render"]["kind"], "frames", "{file}: {d}");
        let (s, seg) = get(
            &app.admin,
            app.at(&format!(
                "/api/v1/datasets/{}/segments?start=5&length=2",
                d["id"]
            )),
        )
        .await;
        assert_eq!(s, StatusCode::OK, "{seg}");
        let px = frame_bytes(&seg);
        let want: Vec<u8> = (5 * 144..7 * 144).map(|i| (i % 251) as u8).collect();
        assert_eq!(px, want, "{file}");
        assert_eq!(
            f32s(&seg["observations"]),
            (15..21).map(|i| i as f32).collect::<Vec<_>>()
        );
    }
    let (s, body) = upload(&app, &dir.join("short.npz"), "short").await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(
        body["error"].as_str().unwrap().contains("infos/frames"),
        "{body}"
    );
}

#[tokio::test]
async fn frames_from_a_side_file_go_with_the_upload_and_the_cli() {
    let app = spawn(Backend::Sqlite).await;
    let dir = app.dir.path();
    let h5 = dir.join("states.hdf5");
    write_h5(&h5, &[25, 15], "");
    python(&format!(
        r#"
import numpy as np
frames = (np.arange(40 * 6 * 5 * 3) % 253).astype(np.uint8).reshape(40, 6, 5, 3)
np.savez(r"{d}/frames.npz", frames=frames)
np.savez(r"{d}/short.npz", frames=frames[:39])
np.savez(r"{d}/other.npz", pictures=frames)
"#,
        d = dir.display()
    ));
    let send = |frames: &str, name: &str| {
        let form = reqwest::multipart::Form::new()
            .text("name", name.to_owned())
            .part(
                "file",
                reqwest::multipart::Part::bytes(std::fs::read(&h5).unwrap())
                    .file_name("states.hdf5"),
            )
            .part(
                "frames",
                reqwest::multipart::Part::bytes(std::fs::read(dir.join(frames)).unwrap())
                    .file_name(frames.to_owned()),
            );
        app.post_form("/api/v1/datasets", form)
    };
    let (st, d) = send("frames.npz", "with-frames").await;
    assert_eq!(st, StatusCode::CREATED, "{d}");
    assert_eq!(
        (d["obs_shape"].clone(), d["frame_shape"].clone()),
        (json!([3]), json!([6, 5, 3]))
    );
    let (_, seg) = get(
        &app.admin,
        app.at(&format!(
            "/api/v1/datasets/{}/segments?start=39&length=1",
            d["id"]
        )),
    )
    .await;
    let px = frame_bytes(&seg);
    assert_eq!(
        px,
        (39 * 90..40 * 90)
            .map(|i| (i % 253) as u8)
            .collect::<Vec<_>>()
    );
    for (file, says) in [
        ("short.npz", "39 steps"),
        ("other.npz", "`frames` is missing"),
    ] {
        let (s, body) = send(file, file).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
        let msg = body["error"].as_str().unwrap();
        assert!(msg.starts_with(file) && msg.contains(says), "{msg}");
    }
    // The CLI, in process.
    let frames = dir.join("frames.npz");
    let out = app.cli(&[
        "dataset",
        "import",
        h5.to_str().unwrap(),
        "--name",
        "cli-frames",
        "--frames",
        frames.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (_, list) = get(&app.admin, app.at("/api/v1/datasets")).await;
    let cli = list
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["name"] == "cli-frames")
        .unwrap();
    assert_eq!(cli["frame_shape"], json!([6, 5, 3]));
}

#[tokio::test]
async fn frame_stacks_upload_once_and_train_and_relabel_as_stacks() {
    let app = spawn(Backend::Sqlite).await;
    let dir = app.dir.path();
    python(&format!(
        r#"
import h5py, numpy as np
rng = np.random.default_rng(8)
out = []
for T in (20, 25, 15):
    frames = rng.integers(0, 256, (T, 10, 12), dtype=np.uint8)
    for t in range(T):
        out.append(frames[[max(0, t - 3 + j) for j in range(4)]])
obs = np.array(out)
n = len(obs)
with h5py.File(r"{d}/atari.hdf5", "w") as f:
    f["observations"] = obs
    f["actions"] = rng.integers(0, 4, (n, 1)).astype(np.float32)
    f["rewards"] = rng.normal(size=n).astype(np.float32)
    f["terminals"] = np.isin(np.arange(n), [19, 44, 59])
np.save(r"{d}/atari_obs.npy", obs)
"#,
        d = dir.display()
    ));
    let (s, d) = upload(&app, &dir.join("atari.hdf5"), "atari").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    assert_eq!(
        d["frame_shape"],
        json!([10, 12, 1]),
        "the newest frame, once"
    );
    assert_eq!(d["frame_stack"], 4);
    let original = {
        let bytes = std::fs::read(dir.join("atari_obs.npy")).unwrap();
        let header = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        bytes[10 + header..].to_vec()
    };
    // Annotators see each step's newest frame.
    let (_, seg) = get(
        &app.admin,
        app.at(&format!(
            "/api/v1/datasets/{}/segments?start=30&length=2",
            d["id"]
        )),
    )
    .await;
    let want: Vec<u8> = (30..32)
        .flat_map(|t| original[t * 480 + 360..(t + 1) * 480].to_vec())
        .collect();
    assert_eq!(frame_bytes(&seg), want);
    // The reward model reads the stacks, rebuilt exactly.
    let db = server::store::connect(&app.db_url, None).await.unwrap();
    let model = server::store::datasets::by_id(&db, d["id"].as_i64().unwrap() as i32)
        .await
        .unwrap();
    let raw = server::store::datasets::read_steps(&db, &model, 0, model.num_steps)
        .await
        .unwrap();
    let (steps, _) = server::training::sets::steps_from_store(&model, raw.clone()).unwrap();
    match &steps.obs {
        server::reward::data::Observations::Image { data, channels, .. } => {
            assert_eq!(*channels, 4);
            assert_eq!(*data, original, "[N, K, H, W] as the file had it");
        }
        other => panic!("{other:?}"),
    }
    // A relabeled copy of the stored dataset has the stacks again.
    let out = dir.join("relabeled.hdf5");
    let rewards = vec![0.5f32; 60];
    server::training::sets::write_store_dataset(&model, &raw, &rewards, &out, None).unwrap();
    let same = python(&format!(
        r#"
import h5py, numpy as np
with h5py.File(r"{out}", "r") as f:
    print(np.array_equal(f["observations"][()], np.load(r"{d}/atari_obs.npy")))
"#,
        out = out.display(),
        d = dir.display()
    ));
    assert_eq!(same.trim(), "True");
}

/// Loads two Minari datasets with Minari's own loader and checks the second is the first with
/// other rewards: every episode's observations (dict leaves with their shapes, the final one
/// included), actions, terminations and truncations.
fn same_minari(src: &std::path::Path, out: &std::path::Path) -> String {
    python(&format!(
        r#"
import warnings
warnings.simplefilter("ignore")
import numpy as np, minari
src, out = minari.MinariDataset(r"{src}"), minari.MinariDataset(r"{out}")
assert (src.total_episodes, src.total_steps) == (out.total_episodes, out.total_steps)
def same(a, b):
    if isinstance(a, dict):
        assert sorted(a) == sorted(b), (sorted(a), sorted(b))
        return all(same(a[k], b[k]) for k in a)
    return a.shape == b.shape and np.array_equal(np.float32(a), b)
for e, f in zip(src.iterate_episodes(), out.iterate_episodes()):
    assert same(e.observations, f.observations), e.id
    assert np.array_equal(np.float32(e.actions), f.actions), e.id
    assert np.array_equal(e.terminations, f.terminations), e.id
    assert np.array_equal(e.truncations, f.truncations), e.id
    assert len(f.rewards) == len(e.rewards) and not np.array_equal(np.float32(e.rewards), f.rewards)
print("same", out.total_episodes, out.observation_space["arm"]["grip"].shape)
"#,
        src = src.display(),
        out = out.display()
    ))
}

#[tokio::test]
async fn minari_datasets_come_back_as_minari_after_training_from_the_api_and_the_cli() {
    let app = spawn(Backend::Sqlite).await;
    let root = app.dir.path().join("minari");
    python(&format!(
        r#"
import os, warnings
warnings.simplefilter("ignore")
os.environ["MINARI_DATASETS_PATH"] = r"{root}"
import numpy as np, minari
from gymnasium import spaces
from minari.data_collector.episode_buffer import EpisodeBuffer
rng = np.random.default_rng(2)
space = spaces.Dict({{"arm": spaces.Dict({{"grip": spaces.Box(-1, 1, (2, 2), np.float32)}}),
                      "target": spaces.Box(-1, 1, (2,), np.float64)}})
buffers = []
for ep, T in enumerate((40, 35, 45)):
    target = rng.normal(size=(T + 1, 2))
    buffers.append(EpisodeBuffer(
        observations={{"arm": {{"grip": rng.normal(size=(T + 1, 2, 2)).astype(np.float32)}},
                      "target": target}},
        actions=rng.normal(size=(T, 2)).astype(np.float32), rewards=list(target[:-1, 0]),
        terminations=[False] * (T - 1) + [ep == 0], truncations=[False] * (T - 1) + [ep != 0],
        infos={{}}))
minari.create_dataset_from_buffers("arm/grip-v0", buffers, observation_space=space,
    action_space=spaces.Box(-1, 1, (2,), np.float32), algorithm_name="random", author="t",
    author_email="t@t.org", code_permalink="https://example.org")
"#,
        root = root.display()
    ));
    let src = root.join("arm/grip-v0/data");
    let (s, d) = upload(&app, &src.join("main_data.hdf5"), "arm-grip").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    let (s, p) = post(
        &app.admin,
        app.at("/api/v1/projects"),
        json!({"name": "grip", "dataset_id": d["id"], "segment_length": 10, "num_queries": 5}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{p}");
    let pid = p["id"].as_i64().unwrap();
    // Scripted-teacher labels, imported, train a small model.
    let labels = app.dir.path().join("st.jsonl");
    let o = app.cli(&[
        "labels",
        "generate",
        "--dataset",
        "arm-grip",
        "--num",
        "60",
        "--length",
        "10",
        "--threshold",
        "0",
        "--seed",
        "1",
        "--out",
        labels.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = app.cli(&[
        "labels",
        "import",
        labels.to_str().unwrap(),
        "--project",
        "grip",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (s, run) = post(
        &app.admin,
        app.at("/api/v1/reward-models"),
        json!({"project_id": pid, "kind": "mlp",
               "settings": {"epochs": 3, "ensemble_size": 1, "mlp": {"hidden": [16, 16]}}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{run}");
    let id = run["id"].as_i64().unwrap();
    let m = crate::training::wait_for(
        &app,
        id,
        &["succeeded", "failed", "cancelled"],
        std::time::Duration::from_secs(120),
    )
    .await;
    assert_eq!(m["status"], "succeeded", "{m}");

    // The API: a zip of the Minari folder, which Minari loads as the source with new rewards.
    let r = app
        .admin
        .get(app.at(&format!("/api/v1/reward-models/{id}/relabel?format=minari")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let disposition = r.headers()["content-disposition"]
        .to_str()
        .unwrap()
        .to_owned();
    assert!(
        disposition.contains(&format!("arm-grip_relabeled_{id}_minari.zip")),
        "{disposition}"
    );
    let note = r.headers()["x-unirlhf-note"].to_str().unwrap().to_owned();
    assert!(note.starts_with("0 of 3 episodes"), "{note}");
    let zip = app.dir.path().join("relabeled.zip");
    std::fs::write(&zip, r.bytes().await.unwrap()).unwrap();
    let unzipped = app.dir.path().join("unzipped");
    unzip(&zip, &unzipped);
    let folder = unzipped.join(format!("arm-grip_relabeled_{id}/data"));
    assert_eq!(same_minari(&src, &folder).trim(), "same 3 (2, 2)");

    // The CLI, with the downloaded model, from the store by name.
    let r = app
        .admin
        .get(app.at(&format!("/api/v1/reward-models/{id}/artifact")))
        .send()
        .await
        .unwrap();
    let model_zip = app.dir.path().join("model.zip");
    std::fs::write(&model_zip, r.bytes().await.unwrap()).unwrap();
    let model = app.dir.path().join("model");
    unzip(&model_zip, &model);
    let out = app.dir.path().join("grip-relabeled-v0");
    let o = app.cli(&[
        "relabel",
        "--model",
        model.to_str().unwrap(),
        "--dataset",
        "arm-grip",
        "--format",
        "minari",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(same_minari(&src, &out.join("data")).trim(), "same 3 (2, 2)");
    // The folder now exists: a second run refuses to write over it.
    let o = app.cli(&[
        "relabel",
        "--model",
        model.to_str().unwrap(),
        "--dataset",
        "arm-grip",
        "--format",
        "minari",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("not empty"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // Without --format, a folder name is not a format.
    let o = app.cli(&[
        "relabel",
        "--model",
        model.to_str().unwrap(),
        "--dataset",
        "arm-grip",
        "--out",
        app.dir.path().join("plain").to_str().unwrap(),
    ]);
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("give --format minari"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
