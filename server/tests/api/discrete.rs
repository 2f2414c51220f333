//! Discrete-action offline RL from the CLI: discrete CQL trained on a logged CartPole dataset
//! (written here with gymnasium, as the test set-up installs it), scored in the real
//! environment through the gymnasium adapter, read back by the NumPy loader; and the errors
//! that keep continuous and discrete algorithms, data and environments apart.

use super::cli::{assert_numpy_acts_as, failed, last_json, unirlhf};
use server::policy::artifact::Policy;
use std::path::Path;
use std::process::Command;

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
    let out = Command::new("python3")
        .args(["-c", &code])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "the test set-up installs gymnasium: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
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
