//! Minari files written by the `minari` package itself (generated per test into a temporary
//! directory; the package comes from PyPI in the test set-up), read back and compared with what
//! Minari's own loader returns.

use crate::dataset::source::{Observations, read_dataset};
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
        keys = [[n, int(np.prod(x.shape[1:]))] for n, x in parts]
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
    return {"path": path, "obs": obs, "keys": keys if len(parts) > 1 or parts[0][0] else [],
            "actions": a, "rewards": r, "terminals": term, "timeouts": tout}

nested = spaces.Dict({
    "position": spaces.Box(-10, 10, (2,), np.float32),
    "goal": spaces.Dict({"xy": spaces.Box(-10, 10, (2,), np.float32),
                         "radius": spaces.Box(0, 1, (1,), np.float32)})})
out = {
    "nested": make("reach/nested-v0", nested, 2, [7, 5, 9, 4], lambda n: {
        "position": rng.uniform(-1, 1, (n, 2)).astype(np.float32),
        "goal": {"xy": rng.uniform(-5, 5, (n, 2)).astype(np.float32),
                 "radius": rng.uniform(0, 1, (n, 1)).astype(np.float32)}}),
    "vector": make("reach/vector-v0", spaces.Box(-10, 10, (3,), np.float64), 1, [6, 3, 8],
                   lambda n: rng.normal(size=(n, 3))),
    "image": make("reach/image-v0", spaces.Box(0, 255, (6, 5, 3), np.uint8), 2, [4, 6, 3],
                  lambda n: rng.integers(0, 256, (n, 6, 5, 3), dtype=np.uint8)),
}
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
        let keys: Vec<(String, usize)> = serde_json::from_value(w["keys"].clone()).unwrap();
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
        serde_json::json!([["goal/radius", 1], ["goal/xy", 2], ["position", 2]])
    );
}
