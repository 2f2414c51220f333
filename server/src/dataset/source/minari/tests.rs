//! Minari files written by the `minari` package itself (generated per test into a temporary
//! directory; the package comes from PyPI in the test set-up), read back and compared with what
//! Minari's own loader returns.

use crate::dataset::source::{ObsPart, Observations, read_dataset};
use serde_json::Value;

/// Writes three datasets and prints, per dataset, what the D4RL view of it must hold.
const SCRIPT: &str = r#"
import json, os, sys, warnings
warnings.simplefilter("ignore")
os.environ["MINARI_DATASETS_PATH"] = sys.argv[1]
import numpy as np, minari
from gymnasium import spaces
from minari.data_collector.episode_buffer import EpisodeBuffer

rng = np.random.default_rng(0)

def leaves(obs, space):
    # Minari's dict observations, flattened as the importer documents: sorted key paths.
    if isinstance(space, spaces.Dict):
        out = []
        for k in sorted(space.spaces):
            out += [(k + "/" + n if n else k, a) for n, a in leaves(obs[k], space.spaces[k])]
        return out
    return [("", obs)]

def make(name, space, act, lengths, make_obs):
    buffers = []
    for ep, T in enumerate(lengths):
        buffers.append(EpisodeBuffer(
            observations=make_obs(T + 1),
            actions=rng.uniform(-1, 1, (T, act)).astype(np.float32),
            rewards=list(rng.normal(size=T)),
            # Episode 0 terminates, 1 is truncated, the rest just stop.
            terminations=[False] * (T - 1) + [ep == 0],
            truncations=[False] * (T - 1) + [ep == 1],
            infos={}))
    ds = minari.create_dataset_from_buffers(name, buffers, observation_space=space,
        action_space=spaces.Box(-1, 1, (act,), np.float32), algorithm_name="random",
        author="t", author_email="t@t.org", code_permalink="https://example.org")
    obs, keys, a, r, term, tout = [], None, [], [], [], []
    for e in ds.iterate_episodes():
        parts = leaves(e.observations, space)
        keys = [{"name": n, "shape": list(x.shape[1:])} for n, x in parts]
        rows = np.concatenate([x.reshape(len(x), -1).astype(np.float64) for _, x in parts], 1)
        obs += rows[:-1].tolist()
        a += e.actions.tolist()
        r += e.rewards.tolist()
        t = e.terminations.tolist()
        u = e.truncations.tolist()
        u[-1] = u[-1] or not t[-1]
        term += t
        tout += u
    path = os.path.join(sys.argv[1], *name.split("/"), "data", "main_data.hdf5")
    return {"path": path, "episodes": len(lengths), "obs": obs, "keys": keys if len(parts) > 1 or parts[0][0] else [],
            "actions": a, "rewards": r, "terminals": term, "timeouts": tout}

nested = spaces.Dict({
    "position": spaces.Box(-10, 10, (2,), np.float32),
    "goal": spaces.Dict({"xy": spaces.Box(-10, 10, (2,), np.float32),
                         "radius": spaces.Box(0, 1, (1,), np.float32)}),
    "grid": spaces.Box(0, 1, (2, 2), np.float32)})
def smooth(n, shape, step=7):
    # Gradients, as camera frames are: JPEG decoders agree on them to a level or two.
    y, x = np.mgrid[0:shape[0], 0:shape[1]]
    frames = []
    for i in range(n):
        base = (x * 3 + y * 2 + i * step) % 200
        img = np.stack([base, base // 2 + 40, 220 - base], -1) if len(shape) == 3 else base
        frames.append(img.astype(np.uint8))
    return np.array(frames)

out = {
    "nested": make("reach/nested-v0", nested, 2, [7, 5, 9, 4], lambda n: {
        "position": rng.uniform(-1, 1, (n, 2)).astype(np.float32),
        "goal": {"xy": rng.uniform(-5, 5, (n, 2)).astype(np.float32),
                 "radius": rng.uniform(0, 1, (n, 1)).astype(np.float32)},
        "grid": rng.uniform(0, 1, (n, 2, 2)).astype(np.float32)}),
    "vector": make("reach/vector-v0", spaces.Box(-10, 10, (3,), np.float64), 1, [6, 3, 8],
                   lambda n: rng.normal(size=(n, 3))),
    "image": make("reach/image-v0", spaces.Box(0, 255, (6, 5, 3), np.uint8), 2, [4, 6, 3],
                  lambda n: rng.integers(0, 256, (n, 6, 5, 3), dtype=np.uint8)),
    # Minari's default for image spaces (>= 32x32): one JPEG per row, variable-length...
    "jpeg": make("reach/jpeg-v0", spaces.Box(0, 255, (40, 36, 3), np.uint8), 2, [4, 3],
                 lambda n: smooth(n, (40, 36, 3))),
    # ... or, when every JPEG has the same length (still frames), a uint8 [T+1, B] array.
    "gray": make("reach/gray-v0", spaces.Box(0, 255, (40, 36), np.uint8), 2, [3, 5],
                 lambda n: smooth(n, (40, 36), step=0)),
}
import h5py
for name in ("jpeg", "gray"):
    with h5py.File(out[name]["path"]) as f:
        out[name]["stored"] = "vlen" if h5py.check_vlen_dtype(f["episode_0/observations"].dtype) else str(f["episode_0/observations"].shape)
print(json.dumps(out))
"#;

fn fixtures() -> (tempfile::TempDir, Value) {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = crate::testing::python(SCRIPT, dir.path(), "`minari[hdf5]`");
    let v = serde_json::from_slice(&out).expect("the script's JSON");
    (dir, v)
}

fn floats(v: &Value) -> Vec<f32> {
    let mut out = Vec::new();
    let mut todo = vec![v];
    while let Some(v) = todo.pop() {
        match v {
            Value::Array(a) => todo.extend(a.iter().rev()),
            x => out.push(x.as_f64().unwrap() as f32),
        }
    }
    out
}

fn flags(v: &Value) -> Vec<bool> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_bool().unwrap())
        .collect()
}

#[test]
fn minari_files_read_as_their_own_loader_sees_them() {
    let (_dir, want) = fixtures();
    for name in ["nested", "vector", "image"] {
        let w = &want[name];
        let raw = read_dataset(std::path::Path::new(w["path"].as_str().unwrap()))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let n = w["rewards"].as_array().unwrap().len();
        assert_eq!(raw.num_steps, n, "{name}");
        match (&raw.observations, name) {
            (
                Observations::Image {
                    data,
                    height,
                    width,
                    channels,
                },
                "image",
            ) => {
                assert_eq!((*height, *width, *channels), (6, 5, 3));
                let got: Vec<f32> = data.iter().map(|&b| f32::from(b)).collect();
                assert_eq!(got, floats(&w["obs"]), "{name}");
            }
            (Observations::Vector { data, dim }, _) => {
                assert_eq!(*dim * n, data.len());
                assert_eq!(*data, floats(&w["obs"]), "{name}");
            }
            other => panic!("{name}: {other:?}"),
        }
        assert_eq!(raw.actions, floats(&w["actions"]), "{name}");
        assert_eq!(raw.rewards, floats(&w["rewards"]), "{name}");
        assert_eq!(raw.terminals, flags(&w["terminals"]), "{name}");
        assert_eq!(raw.timeouts, flags(&w["timeouts"]), "{name}");
        let keys: Vec<ObsPart> = serde_json::from_value(w["keys"].clone()).unwrap();
        assert_eq!(raw.obs_keys, keys, "{name}");
        assert!(
            raw.warnings
                .iter()
                .any(|m| m.contains("neither a termination nor a truncation")),
            "{name}: {:?}",
            raw.warnings
        );
    }
    assert_eq!(
        want["nested"]["keys"],
        serde_json::json!([
            {"name": "goal/radius", "shape": [1]},
            {"name": "goal/xy", "shape": [2]},
            {"name": "grid", "shape": [2, 2]},
            {"name": "position", "shape": [2]}
        ])
    );
}

/// Compares a Minari export with the dataset it came from, both through Minari's own loader:
/// every episode's observations (dict leaves with their shapes, the final one included),
/// actions, terminations and truncations as float32, and the rewards given.
const COMPARE: &str = r#"
import json, sys, warnings
warnings.simplefilter("ignore")
import numpy as np, minari
src_path, out_path, rewards_path = sys.argv[2], sys.argv[3], sys.argv[4]
src, out = minari.MinariDataset(src_path), minari.MinariDataset(out_path)
rewards = json.load(open(rewards_path))
assert out.total_episodes == src.total_episodes, (out.total_episodes, src.total_episodes)
assert out.total_steps == src.total_steps
from gymnasium import spaces
def shapes(sp):
    if isinstance(sp, spaces.Dict):
        return {k: shapes(v) for k, v in sp.spaces.items()}
    return list(sp.shape)
assert shapes(out.observation_space) == shapes(src.observation_space), (
    shapes(out.observation_space), shapes(src.observation_space))
def same(a, b, what):
    if isinstance(a, dict):
        assert sorted(a) == sorted(b), (what, sorted(a), sorted(b))
        for k in a:
            same(a[k], b[k], what + "/" + k)
        return
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, (what, a.shape, b.shape)
    assert np.array_equal(a.astype(np.float32), b.astype(np.float32)), what
at = 0
for e, f in zip(src.iterate_episodes(), out.iterate_episodes()):
    same(e.observations, f.observations, f"episode {e.id} observations")
    same(e.actions, f.actions, f"episode {e.id} actions")
    t = len(e.rewards)
    assert np.array_equal(f.rewards, np.float32(rewards[at:at + t])), e.id
    at += t
    assert np.array_equal(e.terminations, f.terminations), e.id
    trunc = e.truncations.copy()
    trunc[-1] = trunc[-1] or not e.terminations[-1]
    assert np.array_equal(trunc, f.truncations), e.id
print(json.dumps({"episodes": out.total_episodes, "space": str(out.observation_space)}))
"#;

#[test]
fn minari_files_come_back_whole_from_a_minari_export() {
    let (dir, want) = fixtures();
    for name in ["nested", "vector", "image"] {
        let src = std::path::PathBuf::from(want[name]["path"].as_str().unwrap());
        let raw = read_dataset(&src).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(raw.final_obs.is_some(), "{name}: final observations kept");
        let rewards: Vec<f32> = raw.rewards.iter().map(|r| r * 2.0 + 1.0).collect();
        let out = dir.path().join(format!("{name}-relabeled"));
        let id = crate::dataset::relabel::minari_id(&format!("{name}-relabeled"));
        let written = crate::training::sets::write_raw_minari(&raw, &rewards, &out, &id)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(written.repeated_finals, 0, "{name}");
        let rewards_file = dir.path().join(format!("{name}-rewards.json"));
        std::fs::write(&rewards_file, serde_json::to_vec(&rewards).unwrap()).unwrap();
        let report = std::process::Command::new("python3")
            .arg("-c")
            .arg(COMPARE)
            .arg(dir.path())
            .arg(src.parent().unwrap())
            .arg(out.join("data"))
            .arg(&rewards_file)
            .output()
            .expect("python3");
        assert!(
            report.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&report.stderr)
        );
        let v: Value = serde_json::from_slice(&report.stdout).unwrap();
        assert_eq!(v["episodes"], want[name]["episodes"], "{name}");
    }
}

#[test]
fn jpeg_encoded_minari_images_decode_to_what_minari_shows() {
    let (_dir, want) = fixtures();
    assert_eq!(want["jpeg"]["stored"], "vlen");
    let fixed = want["gray"]["stored"].as_str().unwrap();
    assert!(
        fixed.starts_with("(4, "),
        "still frames: fixed-length rows, {fixed}"
    );
    for (name, channels) in [("jpeg", 3), ("gray", 1)] {
        let w = &want[name];
        let raw = read_dataset(std::path::Path::new(w["path"].as_str().unwrap()))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let Observations::Image {
            data,
            height,
            width,
            channels: c,
        } = &raw.observations
        else {
            panic!("{name}: {:?}", raw.observations)
        };
        assert_eq!((*height, *width, *c), (40, 36, channels), "{name}");
        // Minari decodes with PIL (libjpeg-turbo); decoders round IDCTs a level apart and
        // upsample colour differently at sharp colour edges (the gradients' wrap-around).
        let expect = floats(&w["obs"]);
        assert_eq!(data.len(), expect.len(), "{name}");
        let mut diffs: Vec<f32> = data
            .iter()
            .zip(&expect)
            .map(|(&a, &b)| (f32::from(a) - b).abs())
            .collect();
        diffs.sort_by(f32::total_cmp);
        let p99 = diffs[diffs.len() * 99 / 100];
        let mean = diffs.iter().sum::<f32>() / diffs.len() as f32;
        assert!(p99 <= 4.0 && mean < 1.0, "{name}: p99 {p99}, mean {mean}");
        assert_eq!(raw.actions, floats(&w["actions"]), "{name}");
        assert_eq!(raw.rewards, floats(&w["rewards"]), "{name}");
        assert!(raw.final_obs.is_some(), "{name}");
    }
}
