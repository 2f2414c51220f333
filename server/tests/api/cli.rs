//! Running the `unirlhf` binary in tests: the command, its JSON answer, its errors, and a
//! scripted teacher's labels of the demo data.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

pub fn unirlhf(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(args)
        .current_dir(dir)
        .env(
            "DATABASE_URL",
            format!("sqlite://{}?mode=rwc", dir.join("cli.db").display()),
        )
        .output()
        .expect("run unirlhf")
}

/// The last line of a successful command's stdout, as JSON.
pub fn last_json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().last().unwrap_or_default();
    serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {text}"))
}

pub fn failed(out: &Output) -> String {
    assert!(
        !out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Writes `num` scripted-teacher labels of 10-step demo segments to `path`.
pub fn teacher_labels(path: &Path, num: usize, dir: &Path) {
    let num = num.to_string();
    let out = unirlhf(
        &[
            "labels",
            "generate",
            "--dataset",
            "demo",
            "--num",
            &num,
            "--length",
            "10",
            "--out",
            path.to_str().unwrap(),
        ],
        dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A D4RL-layout NPZ of `n` random steps (normal observations and rewards, uniform actions,
/// episodes of 100 steps ending in timeouts).
pub fn write_npz(path: &Path, n: usize, obs_dim: usize, act_dim: usize) {
    let code = format!(
        "import numpy as np; n = {n}; r = np.random.default_rng(0); \
         t = np.zeros(n, bool); t[99::100] = True; \
         np.savez(r'{}', observations=r.normal(size=(n, {obs_dim})).astype('f4'), \
         actions=r.uniform(-1, 1, (n, {act_dim})).astype('f4'), \
         rewards=r.normal(size=n).astype('f4'), terminals=np.zeros(n, bool), timeouts=t)",
        path.display()
    );
    let made = Command::new("python3")
        .args(["-c", &code])
        .status()
        .unwrap();
    assert!(made.success(), "cannot write {}", path.display());
}

/// The repository root (for `python/`).
pub fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// The NumPy-only loader (`python/unirlhf_policy.py`) acts as `policy` (loaded from `pol`)
/// does on the observations `obs` (rows of the policy's width), for `target` when given.
pub fn assert_numpy_acts_as(
    policy: &server::policy::artifact::Policy,
    pol: &Path,
    obs: &[f32],
    target: Option<&str>,
) {
    let d = policy.config.obs_dim;
    let ours = policy.act_batch(obs).unwrap();
    let rows: Vec<Vec<f32>> = obs.chunks(d).map(<[f32]>::to_vec).collect();
    let obs_file = pol.join("obs.json");
    std::fs::write(&obs_file, serde_json::to_vec(&rows).unwrap()).unwrap();
    let out = Command::new("python3")
        .arg(repo().join("python/unirlhf_policy.py"))
        .arg(pol)
        .arg(&obs_file)
        .args(target)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let theirs: Vec<Vec<f32>> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(theirs.len(), rows.len());
    for (a, b) in ours.iter().zip(theirs.iter().flatten()) {
        assert!((a - b).abs() < 1e-5, "{a} vs {b}");
    }
}
