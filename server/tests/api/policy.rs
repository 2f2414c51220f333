//! Offline RL from the CLI: `policy train` / `policy evaluate` on the built-in demo data and
//! environment, the NumPy loader, environments in child processes (the JSON-lines protocol and
//! the gymnasium adapter), clear errors, and the whole loop from scripted-teacher labels
//! through a reward model to a policy that scores like the oracle reward's.

use super::cli::{assert_numpy_acts_as, failed, last_json, teacher_labels, unirlhf, write_npz};
use serde_json::Value;
use server::policy::artifact::Policy;
use server::policy::env;
use std::path::Path;
use std::process::Command;

#[test]
fn a_policy_trains_on_the_demo_and_numpy_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    let pol = dir.path().join("pol");
    let p = pol.to_str().unwrap();
    let report = last_json(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "td3bc",
            "--dataset",
            "demo",
            "--steps",
            "300",
            "--out",
            p,
            "--env",
            "demo",
            "--eval-every",
            "150",
            "--eval-episodes",
            "3",
            "--settings",
            r#"{"hidden": [32, 32]}"#,
        ],
        dir.path(),
    ));
    assert_eq!(report["algo"], "td3bc");
    assert_eq!(report["steps"], 300);
    assert!(report["steps_per_s"].as_f64().unwrap() > 0.0, "{report}");
    let evals = report["evaluations"].as_array().unwrap();
    assert_eq!(evals.len(), 2, "{report}");
    assert_eq!(evals[1]["step"], 300);
    assert!(report["normalized"].as_f64().is_some(), "{report}");

    let eval = last_json(&unirlhf(
        &[
            "policy",
            "evaluate",
            "--policy",
            p,
            "--env",
            "demo",
            "--episodes",
            "4",
            "--seed",
            "1",
        ],
        dir.path(),
    ));
    assert_eq!(eval["episodes"], 4);
    assert_eq!(eval["returns"].as_array().unwrap().len(), 4);
    let (mean, n) = (
        eval["return_mean"].as_f64().unwrap(),
        eval["normalized"].as_f64().unwrap(),
    );
    assert!(mean < 0.0 && n.is_finite(), "{eval}");

    // The NumPy-only loader gives the same actions as the server's.
    let policy = Policy::load(&pol).unwrap();
    assert_eq!(policy.config.obs_dim, 6);
    let raw = server::dataset::demo::generate(2, 5, 9);
    let server::dataset::source::Observations::Vector { data, .. } = &raw.observations else {
        unreachable!()
    };
    assert_numpy_acts_as(&policy, &pol, data, None);
}

#[test]
fn bad_input_gets_errors_that_name_it() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("pol");
    let p = p.to_str().unwrap();
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "iql",
            "--dataset",
            "demo",
            "--out",
            p,
            "--settings",
            r#"{"batch_size": 0}"#,
        ],
        dir.path(),
    ));
    assert!(err.contains("batch_size"), "{err}");
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "iql",
            "--dataset",
            "demo",
            "--out",
            p,
            "--settings",
            r#"{"gamma": 0.9}"#,
        ],
        dir.path(),
    ));
    assert!(err.contains("gamma"), "{err}");
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "iql",
            "--dataset",
            "demo",
            "--out",
            p,
            "--steps",
            "5",
            "--env",
            "NoSuchEnv",
        ],
        dir.path(),
    ));
    assert!(
        err.contains("NoSuchEnv") && err.contains("gymnasium id"),
        "{err}"
    );
    let err = failed(&unirlhf(
        &[
            "policy",
            "evaluate",
            "--policy",
            dir.path().to_str().unwrap(),
            "--env",
            "demo",
        ],
        dir.path(),
    ));
    assert!(
        err.contains("policy.json") && err.contains("policy folder"),
        "{err}"
    );
    // Rewards of another dataset (a relabeled file of a different length) are refused.
    let other = dir.path().join("other.npz");
    write_npz(&other, 7, 6, 2);
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "td3bc",
            "--dataset",
            "demo",
            "--out",
            p,
            "--rewards",
            other.to_str().unwrap(),
        ],
        dir.path(),
    ));
    assert!(
        err.contains("other.npz") && err.contains("7 steps"),
        "{err}"
    );
}

/// A dataset in the store (imported from the CLI) trains a policy by its name, with its own
/// rewards or a relabeled file's.
#[test]
fn a_store_dataset_trains_a_policy_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("pm.npz");
    write_npz(&data, 300, 6, 2);
    let out = unirlhf(
        &[
            "dataset",
            "import",
            data.to_str().unwrap(),
            "--name",
            "pm-store",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let pol = dir.path().join("pol");
    let report = last_json(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "iql",
            "--dataset",
            "pm-store",
            "--steps",
            "20",
            "--settings",
            r#"{"hidden": [16, 16], "batch_size": 32}"#,
            "--out",
            pol.to_str().unwrap(),
        ],
        dir.path(),
    ));
    assert_eq!(report["steps"], 20);
    let policy = Policy::load(&pol).unwrap();
    assert_eq!((policy.config.obs_dim, policy.config.act_dim), (6, 2));
    assert_eq!(policy.config.dataset, "pm-store");
    let report = last_json(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "td3bc",
            "--dataset",
            "pm-store",
            "--steps",
            "4",
            "--rewards",
            data.to_str().unwrap(),
            "--settings",
            r#"{"hidden": [16]}"#,
            "--out",
            pol.to_str().unwrap(),
        ],
        dir.path(),
    ));
    assert_eq!(report["steps"], 4);
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "bc",
            "--dataset",
            "no-such-dataset",
            "--out",
            pol.to_str().unwrap(),
        ],
        dir.path(),
    ));
    assert!(err.contains("no-such-dataset"), "{err}");
}

/// An environment in a child process: a script speaking the protocol, its action bounds
/// clipping the policy, its own score references, and a crash reported with its stderr.
#[test]
fn an_environment_in_a_child_process_speaks_json_lines() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("env.py");
    std::fs::write(
        &script,
        r#"
import json, sys
t = 0
for line in sys.stdin:
    req = json.loads(line)
    cmd = req["cmd"]
    if cmd == "spec":
        print(json.dumps({"name": "five", "obs_dim": 3, "act_dim": 2, "act_low": [-1, -1],
                          "act_high": [1, 1], "max_episode_steps": 5,
                          "ref_min": 0, "ref_max": 10}), flush=True)
    elif cmd == "reset":
        t = 0
        print(json.dumps({"obs": [req["seed"], 0, 0]}), flush=True)
    elif cmd == "step":
        t += 1
        if req["action"][1] > 0.5:
            sys.stderr.write("Traceback: the simulator blew up\n"); sys.stderr.flush(); sys.exit(3)
        print(json.dumps({"obs": [0, t, 0], "reward": req["action"][0] + 1,
                          "terminated": False, "truncated": t >= 5}), flush=True)
    elif cmd == "close":
        break
"#,
    )
    .unwrap();
    let name = format!("exec:python3 {}", script.display());
    let mut e = env::open(&name).unwrap();
    assert_eq!(e.spec().obs_dim, 3);
    let seen = std::cell::RefCell::new(Vec::new());
    let r = env::evaluate(e.as_mut(), 2, 40, |o| {
        seen.borrow_mut().push(o[0]);
        Ok(vec![0.5, 0.0])
    })
    .unwrap();
    // 5 steps of reward 1.5; episodes reset with seeds 40 and 41.
    assert_eq!(r.returns, vec![7.5, 7.5]);
    assert_eq!(r.normalized, Some(75.0));
    assert!(seen.borrow().contains(&40.0) && seen.borrow().contains(&41.0));
    // Actions beyond the bounds are clipped to them.
    let r = env::evaluate(e.as_mut(), 1, 0, |_| Ok(vec![3.0, -9.0])).unwrap();
    assert_eq!(r.returns, vec![10.0]);
    let err = env::evaluate(e.as_mut(), 1, 0, |_| Ok(vec![0.0, 1.0]))
        .unwrap_err()
        .to_string();
    assert!(err.contains("exited") && err.contains("blew up"), "{err}");
    let err = env::open("exec:/no/such/program")
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("cannot start"), "{err}");
}

/// A gymnasium id goes to the shipped adapter: a real environment when its simulator is
/// installed, else an error naming what to install; a missing interpreter is named too.
#[test]
fn gymnasium_ids_go_to_the_adapter() {
    let has = |module: &str| {
        Command::new("python3")
            .args(["-c", &format!("import {module}")])
            .status()
            .is_ok_and(|s| s.success())
    };
    // Classic control ships with gymnasium itself.
    match env::open("CartPole-v1") {
        Ok(e) => {
            assert!(has("gymnasium"));
            let s = e.spec();
            assert_eq!((s.obs_dim, s.act_dim, s.max_episode_steps), (4, 1, 500));
        }
        Err(err) => {
            assert!(!has("gymnasium"));
            assert!(
                err.to_string().contains("gymnasium is not installed"),
                "{err}"
            );
        }
    }
    match env::open("Hopper-v5") {
        Ok(mut e) => {
            assert!(has("mujoco"));
            assert_eq!((e.spec().obs_dim, e.spec().act_dim), (11, 3));
            assert_eq!(e.spec().references(), Some((-20.272305, 3234.3)));
            let r = env::evaluate(e.as_mut(), 1, 0, |_| Ok(vec![0.0; 3])).unwrap();
            assert!(r.normalized.is_some());
            // A policy trained on hopper-shaped data is scored in the real simulator.
            let dir = tempfile::tempdir().unwrap();
            let data = dir.path().join("hopper.npz");
            write_npz(&data, 200, 11, 3);
            let pol = dir.path().join("pol");
            let report = last_json(&unirlhf(
                &[
                    "policy",
                    "train",
                    "--algo",
                    "bc",
                    "--dataset",
                    data.to_str().unwrap(),
                    "--steps",
                    "20",
                    "--env",
                    "Hopper-v5",
                    "--eval-every",
                    "0",
                    "--eval-episodes",
                    "2",
                    "--out",
                    pol.to_str().unwrap(),
                ],
                dir.path(),
            ));
            let n = report["normalized"].as_f64().unwrap();
            assert!(n.is_finite() && n < 50.0, "{report}");
        }
        Err(err) => {
            let err = err.to_string();
            assert!(!has("mujoco"), "{err}");
            assert!(
                err.contains("Hopper-v5") && err.to_lowercase().contains("mujoco"),
                "{err}"
            );
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let pol = dir.path().join("pol");
    std::fs::create_dir_all(&pol).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args([
            "policy",
            "train",
            "--algo",
            "bc",
            "--dataset",
            "demo",
            "--steps",
            "5",
        ])
        .arg("--out")
        .arg(&pol)
        .args(["--env", "Hopper-v5"])
        .env("UNIRLHF_PYTHON", "/no/such/python3")
        .output()
        .unwrap();
    let err = failed(&out);
    assert!(
        err.contains("Hopper-v5") && err.contains("/no/such/python3"),
        "{err}"
    );
}

/// The loop the paper closes: scripted-teacher labels on the demo data, an MLP reward model,
/// and IQL on its rewards, scored in the demo environment against IQL on the oracle reward
/// over 3 seeds. The learned reward lands within noise of the oracle: the 95% Student-t
/// interval of (learned − oracle), paired by seed, reaches 0. The MLP has no tanh head here:
/// exact teacher labels drive Bradley–Terry logits apart without bound and a tanh head then
/// piles the step rewards up at ±1 (reward r 0.85 with it, 0.95 without; longer runs in NOTES).
#[test]
fn a_reward_model_from_teacher_labels_trains_a_policy() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let labels = d.join("labels.jsonl");
    let model = d.join("model");
    teacher_labels(&labels, 1000, d);
    let out = unirlhf(
        &[
            "train",
            "--dataset",
            "demo",
            "--labels",
            labels.to_str().unwrap(),
            "--model",
            "mlp",
            "--holdout",
            "none",
            "--epochs",
            "30",
            "--settings",
            r#"{"mlp": {"output_tanh": false}}"#,
            "--out",
            model.to_str().unwrap(),
        ],
        d,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let score = |algo: &str, reward: Option<&Path>, seed: u64| -> f64 {
        let pol = d.join(format!("pol-{algo}-{}-{seed}", reward.is_some()));
        let seed = seed.to_string();
        let mut args = vec![
            "policy",
            "train",
            "--algo",
            algo,
            "--dataset",
            "demo",
            "--steps",
            "2000",
            "--seed",
            &seed,
            "--env",
            "demo",
            "--eval-every",
            "0",
            "--eval-episodes",
            "20",
            "--settings",
            r#"{"hidden": [128, 128]}"#,
            "--out",
            pol.to_str().unwrap(),
        ];
        if let Some(m) = reward {
            args.extend(["--reward-model", m.to_str().unwrap()]);
        }
        let report = last_json(&unirlhf(&args, d));
        // The artifact says where its rewards came from.
        let cfg: Value =
            serde_json::from_slice(&std::fs::read(pol.join("policy.json")).unwrap()).unwrap();
        let source = cfg["reward"].as_str().unwrap().to_owned();
        assert_eq!(source.starts_with("model:"), reward.is_some(), "{source}");
        report["normalized"].as_f64().unwrap()
    };
    let learned: Vec<f64> = (0..3).map(|s| score("iql", Some(&model), s)).collect();
    let oracle: Vec<f64> = (0..3).map(|s| score("iql", None, s)).collect();
    let diff: Vec<f64> = learned.iter().zip(&oracle).map(|(l, o)| l - o).collect();
    let mean = diff.iter().sum::<f64>() / 3.0;
    let sd = (diff.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    // t(0.975, 2 degrees of freedom).
    let upper = mean + 4.303 * sd / 3f64.sqrt();
    assert!(
        upper >= 0.0,
        "learned {learned:.1?} vs oracle {oracle:.1?}: the oracle is clearly better"
    );
    assert!(
        learned.iter().all(|&l| l > 50.0),
        "learned-reward IQL scores {learned:.1?}"
    );
}
