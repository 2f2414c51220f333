//! Discrete-action offline RL from the CLI: discrete CQL trained on a logged CartPole dataset
//! (written here with gymnasium, as the test set-up installs it), scored in the real
//! environment through the gymnasium adapter, read back by the NumPy loader; and the errors
//! that keep continuous and discrete algorithms, data and environments apart.

use super::cli::{assert_numpy_acts_as, failed, last_json, unirlhf};
use super::helpers::{Backend, post, python, spawn, upload};
use super::policy_runs::{policy_bytes, wait_status};
use reqwest::StatusCode;
use serde_json::json;
use server::policy::artifact::Policy;
use std::path::Path;
use std::time::Duration;

/// Logged CartPole-v1 episodes (D4RL layout, `actions` as `[N]` int64): a pole-balancing
/// rule that takes a random action with probability ε, ε from 1 (a random policy) down to
/// 0.1. Prints the mean return of each ε.
fn write_cartpole(path: &Path) -> serde_json::Value {
    let code = format!(
        r#"
import json, numpy as np, gymnasium as gym
env = gym.make("CartPole-v1"); rng = np.random.default_rng(0)
O, A, R, T, TO, rets = [], [], [], [], [], {{}}
for ep, eps in enumerate([1.0, 0.6, 0.4, 0.25, 0.1] * 4):
    o, _ = env.reset(seed=ep); ret = 0.0
    while True:
        rule = int(o[2] + 0.5 * o[3] > 0)
        a = int(rng.integers(2)) if rng.random() < eps else rule
        o2, r, term, trunc, _ = env.step(a)
        O.append(o); A.append(a); R.append(r); T.append(term); TO.append(trunc and not term)
        o = o2; ret += r
        if term or trunc: break
    rets.setdefault(str(eps), []).append(ret)
np.savez(r"{}", observations=np.array(O, "f4"), actions=np.array(A, "i8"),
         rewards=np.array(R, "f4"), terminals=np.array(T), timeouts=np.array(TO))
print(json.dumps({{k: float(np.mean(v)) for k, v in rets.items()}} | {{"steps": len(A)}}))
"#,
        path.display()
    );
    serde_json::from_str(&python(&code)).unwrap()
}

#[test]
fn discrete_cql_learns_cartpole_from_logged_episodes() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("cartpole.npz");
    let logged = write_cartpole(&data);
    let random = logged["1.0"].as_f64().unwrap();
    let best = logged["0.1"].as_f64().unwrap();
    assert!(random < 40.0 && best > 150.0, "{logged}");
    let mean_logged = ["1.0", "0.6", "0.4", "0.25", "0.1"]
        .iter()
        .map(|k| logged[*k].as_f64().unwrap())
        .sum::<f64>()
        / 5.0;

    let pol = dir.path().join("pol");
    let p = pol.to_str().unwrap();
    let d = data.to_str().unwrap();
    let report = last_json(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "discrete_cql",
            "--dataset",
            d,
            "--steps",
            "3000",
            "--out",
            p,
            "--env",
            "CartPole-v1",
            "--eval-every",
            "1500",
            "--eval-episodes",
            "5",
            "--settings",
            r#"{"hidden": [64, 64], "batch_size": 64, "critic_lr": 1e-3, "target_update_interval": 250}"#,
        ],
        dir.path(),
    ));
    assert_eq!(report["algo"], "discrete_cql");
    assert_eq!(report["steps"], 3000);
    // CartPole has no D4RL references: the score is its return.
    assert!(report["normalized"].is_null(), "{report}");
    let policy = Policy::load(&pol).unwrap();
    assert_eq!(policy.config.discrete, Some(2));
    assert_eq!(policy.config.act_dim, 1);

    let eval = last_json(&unirlhf(
        &[
            "policy",
            "evaluate",
            "--policy",
            p,
            "--env",
            "CartPole-v1",
            "--episodes",
            "10",
        ],
        dir.path(),
    ));
    let ret = eval["return_mean"].as_f64().unwrap();
    eprintln!("discrete CQL on CartPole: {ret:.1} (logged: {logged})");
    // Better than the data on average and far better than its random episodes.
    assert!(
        ret > mean_logged && ret > 4.0 * random,
        "discrete CQL {ret:.1} against the logged mean {mean_logged:.1}: {logged}"
    );

    // The NumPy loader takes the same actions.
    let obs: Vec<f32> = (0..40)
        .map(|i| ((i * 7 % 11) as f32 - 5.0) * 0.05)
        .collect();
    assert_numpy_acts_as(&policy, &pol, &obs, None);
}

#[test]
fn continuous_and_discrete_do_not_mix() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("cartpole.npz");
    write_cartpole(&data);
    let d = data.to_str().unwrap();
    let out = dir.path().join("pol");
    let o = out.to_str().unwrap();
    let train = |algo: &str, dataset: &str, env: &str| {
        failed(&unirlhf(
            &[
                "policy",
                "train",
                "--algo",
                algo,
                "--dataset",
                dataset,
                "--steps",
                "5",
                "--out",
                o,
                "--env",
                env,
            ],
            dir.path(),
        ))
    };
    let err = train("td3bc", d, "CartPole-v1");
    assert!(
        err.contains("CartPole-v1 has discrete actions") && err.contains("discrete_cql"),
        "{err}"
    );
    let err = train("discrete_cql", "demo", "demo");
    assert!(err.contains("continuous actions"), "{err}");
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "discrete_cql",
            "--dataset",
            "demo",
            "--steps",
            "5",
            "--out",
            o,
        ],
        dir.path(),
    ));
    assert!(err.contains("one action number per step"), "{err}");
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "discrete_cql",
            "--dataset",
            d,
            "--steps",
            "5",
            "--out",
            o,
            "--settings",
            r#"{"n_actions": 1}"#,
        ],
        dir.path(),
    ));
    assert!(err.contains("n_actions: 2 to 65536"), "{err}");
    assert!(!out.join("policy.json").exists());
}

/// A gymnasium environment with image observations, importable as `ringimg:RingImages-v0`
/// from the test's folder: a ring of 4 states drawn as 8x8x1 pictures (state s lights the 4x4
/// quadrant s), action 1 moves on, 0 stays; moving on from state 3 pays 1, staying in state 1
/// pays 0.3. Episodes start in state 0 and last 50 steps.
const RING_ENV: &str = r#"
import gymnasium as gym, numpy as np

def picture(s):
    img = np.zeros((8, 8, 1), np.uint8)
    r, c = (s // 2) * 4, (s % 2) * 4
    img[r:r + 4, c:c + 4, 0] = 255
    return img

class RingImages(gym.Env):
    observation_space = gym.spaces.Box(0, 255, (8, 8, 1), np.uint8)
    action_space = gym.spaces.Discrete(2)

    def __init__(self, render_mode=None):
        self.render_mode = render_mode

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.s = 0
        return picture(self.s), {}

    def step(self, a):
        r = 1.0 if (self.s, a) == (3, 1) else 0.3 if (self.s, a) == (1, 0) else 0.0
        self.s = (self.s + 1) % 4 if a == 1 else self.s
        return picture(self.s), r, False, False, {}

gym.register("RingImages-v0", entry_point=RingImages, max_episode_steps=50)
"#;

/// Logged ring episodes as an image dataset (`observations` uint8 `[N, 8, 8, 1]`): a behaviour
/// that stays and moves by turns, so every state sees both actions.
fn write_ring_images(dir: &Path) -> std::path::PathBuf {
    std::fs::write(dir.join("ringimg.py"), RING_ENV).unwrap();
    let path = dir.join("ring.npz");
    let code = format!(
        r#"
import sys; sys.path.insert(0, r"{}")
import numpy as np, ringimg
env = ringimg.RingImages(); O, A, R, T, TO = [], [], [], [], []
for ep in range(8):
    o, _ = env.reset(seed=ep)
    for t in range(50):
        a = t % 2
        o2, r, _, _, _ = env.step(a)
        O.append(o); A.append(a); R.append(r); T.append(False); TO.append(t == 49)
        o = o2
np.savez(r"{}", observations=np.array(O), actions=np.array(A, "i8"),
         rewards=np.array(R, "f4"), terminals=np.array(T), timeouts=np.array(TO))
"#,
        dir.display(),
        path.display()
    );
    python(&code);
    path
}

/// Discrete CQL on images from the CLI: an image dataset, the convolution trunk, scored in a
/// gymnasium environment whose observations are images (the adapter sends them channels
/// first); the NumPy loader runs the convolutions and takes the same actions.
#[test]
fn discrete_cql_learns_from_image_observations() {
    let dir = tempfile::tempdir().unwrap();
    let data = write_ring_images(dir.path());
    let pol = dir.path().join("pol");
    let p = pol.to_str().unwrap();
    let settings = r#"{"batch_size": 64, "image_hidden": [64], "convs": [{"channels": 8, "kernel": 4, "stride": 4}], "tau": 0.05, "critic_lr": 3e-3, "target_update_interval": 0, "cql_alpha": 0.1, "discount": 0.9}"#;
    let report = last_json(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "discrete_cql",
            "--dataset",
            data.to_str().unwrap(),
            "--steps",
            "1500",
            "--out",
            p,
            "--env",
            "ringimg:RingImages-v0",
            "--eval-episodes",
            "2",
            "--settings",
            settings,
        ],
        dir.path(),
    ));
    assert_eq!(report["steps"], 1500);
    let policy = Policy::load(&pol).unwrap();
    let image = policy.config.image.clone().unwrap();
    assert_eq!(
        (image.channels, image.height, image.width),
        (1, 8, 8),
        "{report}"
    );
    assert!(policy.config.obs_mean.is_empty());
    // The optimal return: move on to state 1, then stay there, 0.3 for each of 49 steps.
    let ret = report["return_mean"].as_f64().unwrap();
    assert!((ret - 14.7).abs() < 1e-6, "{report}");
    // Staying and moving by turns earns 1.3 every 8 steps: 7.8 in 50.
    let logged = 6.0 * 1.3;
    assert!(ret > logged, "{ret} against the logged {logged}");

    // The NumPy loader on the four pictures and on noise.
    let mut obs: Vec<f32> = Vec::new();
    for s in 0..4 {
        let (r0, c0) = ((s / 2) * 4, (s % 2) * 4);
        obs.extend((0..64).map(|i| {
            let (r, c) = (i / 8, i % 8);
            if (r0..r0 + 4).contains(&r) && (c0..c0 + 4).contains(&c) {
                255.0
            } else {
                0.0
            }
        }));
    }
    obs.extend((0..4 * 64).map(|i| ((i * 97) % 256) as f32));
    assert_eq!(
        policy.act_batch(&obs[..256]).unwrap(),
        vec![1.0, 0.0, 1.0, 1.0]
    );
    assert_numpy_acts_as(&policy, &pol, &obs, None);

    // Images are discrete CQL's alone, and an environment must give the same images.
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "iql",
            "--dataset",
            data.to_str().unwrap(),
            "--steps",
            "5",
            "--out",
            dir.path().join("iql").to_str().unwrap(),
        ],
        dir.path(),
    ));
    assert!(
        err.contains("1x8x8 images") && err.contains("discrete_cql"),
        "{err}"
    );
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "discrete_cql",
            "--dataset",
            data.to_str().unwrap(),
            "--steps",
            "5",
            "--out",
            dir.path().join("cp").to_str().unwrap(),
            "--env",
            "CartPole-v1",
        ],
        dir.path(),
    ));
    assert!(err.contains("gives vector observations"), "{err}");
}

/// The server trains discrete CQL on an uploaded image dataset: the worker reads the frames
/// from the store, and the artifact is a convolution policy that acts optimally; continuous
/// algorithms are refused up front.
#[tokio::test]
async fn the_server_trains_discrete_cql_on_an_image_dataset() {
    let app = spawn(Backend::Sqlite).await;
    let dir = tempfile::tempdir().unwrap();
    let data = write_ring_images(dir.path());
    let (s, d) = upload(&app, &data, "ring-images").await;
    assert_eq!(s, StatusCode::CREATED, "{d}");
    let dataset = d["id"].as_i64().unwrap();
    let (s, e) = post(
        &app.admin,
        app.at("/api/v1/policies"),
        json!({"dataset_id": dataset, "algo": "td3bc"}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    assert!(e["error"].as_str().unwrap().contains("discrete_cql"), "{e}");
    let (s, run) = post(
        &app.admin,
        app.at("/api/v1/policies"),
        json!({"dataset_id": dataset, "algo": "discrete_cql", "steps": 1500, "seed": 1,
            "settings": {"batch_size": 64, "image_hidden": [64], "tau": 0.05,
                "convs": [{"channels": 8, "kernel": 4, "stride": 4}], "critic_lr": 3e-3,
                "target_update_interval": 0, "cql_alpha": 0.1, "discount": 0.9}}),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{run}");
    let id = run["id"].as_i64().unwrap();
    let done = wait_status(
        &app.admin,
        &app.url,
        id,
        &["succeeded", "failed", "cancelled"],
        Duration::from_secs(300),
    )
    .await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let (config, _) = policy_bytes(&app.admin, &app.url, id, dir.path()).await;
    assert_eq!(config["image"]["height"], 8, "{config}");
    assert_eq!(config["discrete"], 2, "{config}");
    let policy = Policy::load(&dir.path().join(format!("policy_{id}"))).unwrap();
    let pictures: Vec<f32> = (0..4)
        .flat_map(|s: usize| {
            let (r0, c0) = ((s / 2) * 4, (s % 2) * 4);
            (0..64).map(move |i| {
                let (r, c) = (i / 8, i % 8);
                if (r0..r0 + 4).contains(&r) && (c0..c0 + 4).contains(&c) {
                    255.0
                } else {
                    0.0
                }
            })
        })
        .collect();
    assert_eq!(
        policy.act_batch(&pictures).unwrap(),
        vec![1.0, 0.0, 1.0, 1.0]
    );
}
