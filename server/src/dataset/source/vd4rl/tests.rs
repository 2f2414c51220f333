//! V-D4RL episode folders written with numpy in DreamerV2's replay format, read as a folder and
//! as a zip of it, against the pairing DrQ+BC's replay buffer makes (observation `t` with the
//! action and reward of entry `t+1`).

use crate::dataset::source::{Observations, read_dataset};
use serde_json::Value;

const SCRIPT: &str = r#"
import json, os, sys, zipfile
import numpy as np
out = sys.argv[1]
os.makedirs(os.path.join(out, "eps"))
rng = np.random.default_rng(5)
want = {"obs": [], "finals": [], "actions": [], "rewards": [], "terminals": [], "timeouts": []}
# Episode 0 ends by termination, the others by the time limit; episode 2 is an older file
# without `is_terminal` (its discount says it).
for i, (n, terminal) in enumerate([(6, True), (9, False), (4, False)]):
    e = {
        "image": rng.integers(0, 256, (n + 1, 8, 7, 3), dtype=np.uint8),
        "action": rng.uniform(-1, 1, (n + 1, 2)).astype(np.float32),
        "reward": rng.normal(size=n + 1).astype(np.float32),
        "discount": np.ones(n + 1, np.float32),
        "is_first": np.arange(n + 1) == 0,
        "is_last": np.arange(n + 1) == n,
        "is_terminal": np.zeros(n + 1, bool),
    }
    e["action"][0] = 0
    e["reward"][0] = 0
    if terminal:
        e["is_terminal"][n] = True
        e["discount"][n] = 0
    if i == 2:
        del e["is_terminal"]
    np.savez(os.path.join(out, "eps", f"20220101T00000{i}-abcdef{i}-{n + 1}.npz"), **e)
    want["obs"] += e["image"][:-1].reshape(n, -1).tolist()
    want["finals"] += e["image"][-1].reshape(-1).tolist()
    want["actions"] += e["action"][1:].tolist()
    want["rewards"] += e["reward"][1:].tolist()
    term = [bool(x) for x in (e["discount"][1:] == 0)]
    want["terminals"] += term
    want["timeouts"] += [t == n - 1 and not term[t] for t in range(n)]
with zipfile.ZipFile(os.path.join(out, "eps.zip"), "w") as z:
    for name in sorted(os.listdir(os.path.join(out, "eps"))):
        z.write(os.path.join(out, "eps", name), "walker_walk_medium/" + name)
print(json.dumps(want))
"#;

fn flat(v: &Value) -> Vec<f64> {
    let mut out = Vec::new();
    let mut todo = vec![v];
    while let Some(v) = todo.pop() {
        match v {
            Value::Array(a) => todo.extend(a.iter().rev()),
            x => out.push(x.as_f64().unwrap()),
        }
    }
    out
}

#[test]
fn episode_folders_and_their_zips_read_as_drq_bc_pairs_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = crate::testing::python(SCRIPT, dir.path(), "numpy");
    let want: Value = serde_json::from_slice(&out).unwrap();
    for path in [dir.path().join("eps"), dir.path().join("eps.zip")] {
        let raw = read_dataset(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(raw.num_steps, 19);
        let Observations::Image {
            data,
            height,
            width,
            channels,
        } = &raw.observations
        else {
            panic!("images expected");
        };
        assert_eq!((*height, *width, *channels), (8, 7, 3));
        let got: Vec<f64> = data.iter().map(|&b| f64::from(b)).collect();
        assert_eq!(got, flat(&want["obs"]));
        let f32s = |v: &Value| -> Vec<f32> { flat(v).iter().map(|&x| x as f32).collect() };
        assert_eq!(raw.actions, f32s(&want["actions"]));
        assert_eq!(raw.rewards, f32s(&want["rewards"]));
        let flags = |v: &Value| -> Vec<bool> {
            v.as_array()
                .unwrap()
                .iter()
                .map(|b| b.as_bool().unwrap())
                .collect()
        };
        assert_eq!(
            raw.terminals,
            flags(&want["terminals"]),
            "{}",
            path.display()
        );
        assert_eq!(raw.timeouts, flags(&want["timeouts"]), "{}", path.display());
        assert_eq!(crate::dataset::split_episodes(&raw).len(), 3);
        // Each file's last image is the observation after its last step.
        match &raw.final_obs {
            Some(Observations::Image { data, .. }) => {
                let got: Vec<f64> = data.iter().map(|&b| f64::from(b)).collect();
                assert_eq!(got, flat(&want["finals"]));
            }
            other => panic!("final observations: {other:?}"),
        }
    }
    // A folder without episode files says what it expected.
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let e = read_dataset(&empty).unwrap_err().to_string();
    assert!(e.contains("no .npz episode files"), "{e}");
}

#[test]
fn relabeled_folders_stay_episode_folders_with_nothing_else_changed() {
    let dir = tempfile::tempdir().unwrap();
    crate::testing::python(SCRIPT, dir.path(), "numpy");
    let src = dir.path().join("eps");
    let before = read_dataset(&src).unwrap();
    let rewards: Vec<f32> = (0..before.num_steps)
        .map(|i| i as f32 * 0.5 - 3.0)
        .collect();
    let out = dir.path().join("relabeled");
    crate::dataset::relabel::write_relabeled(&src, &out, &rewards).unwrap();
    let after = read_dataset(&out).unwrap();
    assert_eq!(after.rewards, rewards);
    assert_eq!(
        crate::dataset::source::RawDataset {
            rewards: before.rewards.clone(),
            warnings: before.warnings.clone(),
            ..after
        },
        before
    );
    // numpy sees every other array, and each reset's placeholder reward, unchanged.
    let check = r#"
import os, sys
import numpy as np
d = sys.argv[1]
for name in sorted(os.listdir(os.path.join(d, "eps"))):
    a = np.load(os.path.join(d, "eps", name))
    b = np.load(os.path.join(d, "relabeled", name))
    assert sorted(a.files) == sorted(b.files), name
    for k in a.files:
        if k != "reward":
            assert np.array_equal(a[k], b[k]) and a[k].dtype == b[k].dtype, (name, k)
    assert b["reward"][0] == a["reward"][0] and b["reward"].dtype == a["reward"].dtype
"#;
    crate::testing::python(check, dir.path(), "numpy");
    // Too few rewards: nothing is written.
    let e = crate::dataset::relabel::write_relabeled(&src, &dir.path().join("no"), &rewards[1..])
        .unwrap_err()
        .to_string();
    assert!(e.contains("19") && e.contains("18"), "{e}");
    assert!(!dir.path().join("no").exists());
}
