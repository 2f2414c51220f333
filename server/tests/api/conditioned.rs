//! The paper's attribute-conditioned TD3+BC from the CLI: scripted attribute labels of the
//! demo data (return and effort) -> an attribute model -> a policy conditioned on target
//! strengths that acts for whichever target it is given, in Rust and in the NumPy loader; and
//! the keypoint-conditioned TD3+BC, whose policy carries its keypoint predictor as a subgoal net.

use super::cli::{assert_numpy_acts_as, failed, last_json, unirlhf};
use server::policy::artifact::Policy;
use std::path::Path;

fn evaluate(pol: &str, target: &str, dir: &Path) -> f64 {
    let report = last_json(&unirlhf(
        &[
            "policy",
            "evaluate",
            "--policy",
            pol,
            "--env",
            "demo",
            "--episodes",
            "20",
            "--target",
            target,
        ],
        dir,
    ));
    report["return_mean"].as_f64().unwrap()
}

/// The return attribute drives the policy: asked for a high return strength it reaches the
/// goal, asked for a low one it does not, with the effort target unchanged. The artifact
/// records the condition, and the NumPy loader acts as the server does for any target.
#[test]
fn an_attribute_conditioned_policy_acts_for_its_target() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let labels = d.join("attributes.jsonl");
    let out = unirlhf(
        &[
            "labels",
            "generate",
            "--dataset",
            "demo",
            "--feedback",
            "attribute",
            "--attributes",
            "return,effort",
            "--num",
            "1000",
            "--length",
            "10",
            "--out",
            labels.to_str().unwrap(),
        ],
        d,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&labels).unwrap();
    let first: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    assert_eq!(first["feedback"], "attribute");
    assert_eq!(first["label"].as_array().unwrap().len(), 2, "{first}");

    let model = d.join("attr");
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
            r#"{"ensemble_size": 2, "lr": 0.001, "mlp": {"hidden": [64, 64]},
                "attribute": {"zeta_epochs": 60, "zeta_hidden": [64, 64]}}"#,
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

    let pol = d.join("pol");
    let p = pol.to_str().unwrap();
    let trained = unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "td3bc",
            "--dataset",
            "demo",
            "--attribute-model",
            model.to_str().unwrap(),
            "--target",
            "1,0.5",
            "--steps",
            "3000",
            "--env",
            "demo",
            "--eval-every",
            "0",
            "--eval-episodes",
            "5",
            "--settings",
            r#"{"hidden": [64, 64]}"#,
            "--out",
            p,
        ],
        d,
    );
    let report = last_json(&trained);
    let report_err = trained.stderr;
    assert_eq!(report["steps"], 3000, "{report}");
    let high = evaluate(p, "1,0.5", d);
    let low = evaluate(p, "0,0.5", d);
    // Measured: -38.6 against -137.3 (the oracle-reward TD3+BC of this size: -18.9).
    assert!(
        high > low + 30.0,
        "return for target 1: {high:.1}, for 0: {low:.1}"
    );
    let progress = String::from_utf8_lossy(&report_err);
    assert!(progress.contains("attribute 1"), "{progress}");

    let policy = Policy::load(&pol).unwrap();
    let c = policy
        .config
        .condition
        .clone()
        .expect("a conditioned policy");
    assert_eq!(c.target, [1.0, 0.5]);
    assert_eq!(c.attributes.len(), 2);
    assert_eq!(policy.config.obs_dim, 6);
    assert_eq!(policy.config.obs_mean.len(), 8);
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(pol.join("policy.json")).unwrap()).unwrap();
    assert_eq!(json["version"], 2);

    // The NumPy loader, for another target than the default.
    let policy = policy.with_target(vec![0.0, 0.5]).unwrap();
    let obs: Vec<f32> = (0..18).map(|i| (i as f32 * 0.37).sin()).collect();
    assert_numpy_acts_as(&policy, &pol, &obs, Some("0,0.5"));

    // Errors name what is wrong.
    let err = failed(&unirlhf(
        &[
            "policy", "evaluate", "--policy", p, "--env", "demo", "--target", "1",
        ],
        d,
    ));
    assert!(err.contains("1 values for 2 attributes"), "{err}");
    let err = failed(&unirlhf(
        &[
            "policy", "evaluate", "--policy", p, "--env", "demo", "--target", "2,0",
        ],
        d,
    ));
    assert!(err.contains("outside [0, 1]"), "{err}");
    let plain = d.join("plain");
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "td3bc",
            "--dataset",
            "demo",
            "--attribute-model",
            d.join("nothing").to_str().unwrap(),
            "--target",
            "1,1",
            "--steps",
            "1",
            "--out",
            plain.to_str().unwrap(),
        ],
        d,
    ));
    assert!(err.contains("nothing"), "{err}");
}

/// The keypoint-conditioned TD3+BC: a keypoint predictor trained on scripted keypoint labels
/// becomes the policy's subgoal net; the policy reads `concat(obs, g(obs))`, still scores well
/// on the demo, carries g in its artifact, and the NumPy loader acts as the server does.
#[test]
fn a_keypoint_conditioned_policy_carries_its_subgoal_net() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let labels = d.join("keypoints.jsonl");
    let out = unirlhf(
        &[
            "labels",
            "generate",
            "--dataset",
            "demo",
            "--feedback",
            "keypoint",
            "--num",
            "300",
            "--length",
            "10",
            "--threshold",
            "0.02",
            "--out",
            labels.to_str().unwrap(),
        ],
        d,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let model = d.join("kp");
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
            "20",
            "--settings",
            r#"{"lr": 0.001, "mlp": {"hidden": [32, 32]}}"#,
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

    let pol = d.join("pol");
    let p = pol.to_str().unwrap();
    let report = last_json(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "td3bc",
            "--dataset",
            "demo",
            "--keypoint-model",
            model.to_str().unwrap(),
            "--steps",
            "3000",
            "--env",
            "demo",
            "--eval-every",
            "0",
            "--eval-episodes",
            "10",
            "--settings",
            r#"{"hidden": [64, 64]}"#,
            "--out",
            p,
        ],
        d,
    ));
    // Measured 83.0 (the same TD3+BC on the observation alone: 89.8; BC of the data: ~70).
    let score = report["normalized"].as_f64().unwrap();
    assert!(score > 60.0, "{report}");

    let policy = Policy::load(&pol).unwrap();
    let g = policy.config.subgoal.clone().expect("a subgoal net");
    assert_eq!(g.hidden, [32, 32]);
    assert!((g.slope - 0.01).abs() < 1e-6, "{g:?}");
    assert_eq!(policy.config.obs_dim, 6);
    assert_eq!(policy.config.obs_mean.len(), 12);
    assert!(policy.config.condition.is_none());
    let obs: Vec<f32> = (0..18).map(|i| (i as f32 * 0.29).cos()).collect();
    assert_numpy_acts_as(&policy, &pol, &obs, None);
    // A keypoint policy takes no target; a reward model is not a keypoint model.
    let err = failed(&unirlhf(
        &[
            "policy", "evaluate", "--policy", p, "--env", "demo", "--target", "1",
        ],
        d,
    ));
    assert!(err.contains("not conditioned on attributes"), "{err}");
    let err = failed(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "bc",
            "--dataset",
            "demo",
            "--keypoint-model",
            p,
            "--steps",
            "1",
            "--out",
            d.join("x").to_str().unwrap(),
        ],
        d,
    ));
    assert!(err.contains("pol"), "{err}");
}
