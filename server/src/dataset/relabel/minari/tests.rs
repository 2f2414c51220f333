//! The Minari writer on arrays as the store holds them, checked through Minari's own loader.

use super::*;

/// Two episodes of 3 and 2 steps, observations `[5, 2]` (row t = [t, -t]).
fn arrays<'a>(
    obs: &'a [f32],
    act: &'a [f32],
    rewards: &'a [f32],
    flags: &'a [[bool; 5]; 2],
) -> Arrays<'a> {
    Arrays {
        observations: obs,
        obs_shape: &[2],
        frames_u8: None,
        actions: act,
        act_dim: 1,
        rewards,
        terminals: &flags[0],
        timeouts: &flags[1],
        qpos: None,
        qvel: None,
    }
}

const LOAD: &str = r#"
import json, sys, warnings
warnings.simplefilter("ignore")
import numpy as np, minari
ds = minari.MinariDataset(sys.argv[2])
out = {"episodes": []}
for e in ds.iterate_episodes():
    out["episodes"].append({"obs": e.observations.tolist(), "actions": e.actions.tolist(),
        "rewards": e.rewards.tolist(), "terminations": e.terminations.tolist(),
        "truncations": e.truncations.tolist()})
out["space"] = str(ds.observation_space)
out["total_steps"] = ds.total_steps
print(json.dumps(out))
"#;

fn load(dir: &Path, data: &Path) -> serde_json::Value {
    let out = std::process::Command::new("python3")
        .arg("-c")
        .arg(LOAD)
        .arg(dir)
        .arg(data)
        .output()
        .expect("python3");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the loader's JSON")
}

#[test]
fn store_arrays_load_in_minari_with_known_and_repeated_final_observations() {
    let dir = tempfile::tempdir().unwrap();
    let obs: Vec<f32> = (0..5).flat_map(|t| [t as f32, -(t as f32)]).collect();
    let act = [0.1, 0.2, 0.3, 0.4, 0.5];
    let rewards = [1.0, 2.0, 3.0, 4.0, 5.0];
    let flags = [
        [false, false, true, false, false],
        [false, false, false, false, true],
    ];
    // Episode 0 knows its final observation, episode 1 (a D4RL timeout) does not.
    let finals = [
        Some(
            [7.5f32, -7.5]
                .iter()
                .flat_map(|x| x.to_le_bytes())
                .collect(),
        ),
        None,
    ];
    let out = dir.path().join("hopper-relabeled");
    let written = write_minari(
        &out,
        &arrays(&obs, &act, &rewards, &flags),
        &MinariLayout {
            episodes: &[(0, 3), (3, 2)],
            finals: &finals,
            parts: &[],
            dataset_id: &minari_id("hopper-relabeled"),
        },
    )
    .unwrap();
    assert_eq!(
        written,
        MinariWritten {
            episodes: 2,
            repeated_finals: 1
        }
    );
    let v = load(dir.path(), &out.join("data"));
    assert_eq!(v["total_steps"], 5);
    let eps = v["episodes"].as_array().unwrap();
    assert_eq!(
        eps[0]["obs"],
        serde_json::json!([[0.0, -0.0], [1.0, -1.0], [2.0, -2.0], [7.5, -7.5]])
    );
    assert_eq!(
        eps[1]["obs"],
        serde_json::json!([[3.0, -3.0], [4.0, -4.0], [4.0, -4.0]]),
        "the unknown final observation repeats the last"
    );
    assert_eq!(eps[1]["rewards"], serde_json::json!([4.0, 5.0]));
    assert_eq!(
        eps[0]["terminations"],
        serde_json::json!([false, false, true])
    );
    assert_eq!(eps[1]["truncations"], serde_json::json!([false, true]));
    assert!(
        v["space"].as_str().unwrap().contains("(2,)"),
        "{}",
        v["space"]
    );
    // Nothing but the dataset folder was left beside it.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("hopper-relabeled")]);
}

#[test]
fn bad_layouts_and_occupied_folders_are_refused_and_leave_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let obs = vec![0.0f32; 10];
    let act = [0.0; 5];
    let rewards = [0.0; 5];
    let flags = [[false; 5], [false; 5]];
    let a = arrays(&obs, &act, &rewards, &flags);
    let out = dir.path().join("x");
    let layout = |episodes, finals| MinariLayout {
        episodes,
        finals,
        parts: &[],
        dataset_id: "unirlhf/x-v0",
    };
    let gap = write_minari(&out, &a, &layout(&[(0, 2), (3, 2)], &[None, None])).unwrap_err();
    assert!(gap.to_string().contains("does not follow step 2"), "{gap}");
    let short = write_minari(&out, &a, &layout(&[(0, 4)], &[None])).unwrap_err();
    assert!(short.to_string().contains("cover 4 steps of 5"), "{short}");
    let three = [Some(vec![0; 3])];
    let finals = write_minari(&out, &a, &layout(&[(0, 5)], &three)).unwrap_err();
    assert!(finals.to_string().contains("not 8 bytes"), "{finals}");
    assert!(!out.exists());

    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("keep.txt"), "mine").unwrap();
    let taken = write_minari(&out, &a, &layout(&[(0, 5)], &[None])).unwrap_err();
    assert!(taken.to_string().contains("not empty"), "{taken}");
    assert_eq!(
        std::fs::read_to_string(out.join("keep.txt")).unwrap(),
        "mine"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary folder left"
    );
}

#[test]
fn dataset_ids_are_what_minari_accepts() {
    assert_eq!(minari_id("hopper medium"), "unirlhf/hopper_medium-v0");
    assert_eq!(minari_id("walker-v2"), "unirlhf/walker-v2");
    assert_eq!(minari_id("../x"), "unirlhf/___x-v0");
    assert_eq!(minari_id(""), "unirlhf/dataset-v0");
}
