//! Relabeling from the CLI: memory stays at the output array plus one bounded piece, whatever
//! the dataset's size (#19): transformer batches are bounded, and image files are read in
//! pieces instead of whole.

use crate::helpers::*;

/// Runs the CLI, asserting success; its stdout.
fn run(app: &TestApp, args: &[&str]) -> String {
    let o = app.cli(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).to_string()
}

/// The peak memory `relabel` reports, in MiB.
fn peak_of(said: &str) -> u64 {
    said.split("peak memory ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no peak in {said}"))
}

/// Relabeling with a transformer holds the output array and one bounded batch: a dataset many
/// batches long relabels within a small, fixed peak (an 8192-step batch attended over the
/// whole batch: 15 GB on 200k steps, #19).
#[tokio::test]
async fn transformer_relabel_memory_stays_at_one_bounded_batch() {
    let app = spawn(Backend::Sqlite).await;
    let dir = app.dir.path();
    let h5 = dir.join("long.hdf5");
    write_h5(&h5, &[1000; 40], "");
    let labels = dir.join("st.jsonl");
    let model = dir.join("pt");
    let run = |args: &[&str]| run(&app, args);
    let h5s = h5.to_str().unwrap();
    run(&[
        "labels",
        "generate",
        "--dataset",
        h5s,
        "--num",
        "16",
        "--length",
        "50",
        "--threshold",
        "0",
        "--out",
        labels.to_str().unwrap(),
    ]);
    let settings = r#"{"ensemble_size": 1, "batch_size": 16,
        "transformer": {"embd_dim": 32, "n_head": 1, "ff_dim": 64, "pref_attn_dim": 32}}"#;
    run(&[
        "train",
        "--model",
        "transformer",
        "--dataset",
        h5s,
        "--labels",
        labels.to_str().unwrap(),
        "--epochs",
        "1",
        "--settings",
        settings,
        "--out",
        model.to_str().unwrap(),
    ]);
    let out = dir.join("relabeled.hdf5");
    let said = run(&[
        "relabel",
        "--model",
        model.to_str().unwrap(),
        "--dataset",
        h5s,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(said.contains("with 40000 learned rewards"), "{said}");
    let peak = peak_of(&said);
    // The process itself (binary, dataset, model) is well under this; one 8192-step batch
    // alone was over a gigabyte here.
    assert!(peak < 300, "peak {peak} MiB: {said}");
}

/// Writes D4RL-Atari-style frame stacks `[N, 4, 84, 84]` (uint8, uncompressed) in episodes of
/// the given lengths: a bright square that moves, reward = how far right it is.
fn write_atari(path: &std::path::Path, episodes: &[usize]) {
    python(&format!(
        r#"
import h5py, numpy as np
lens = {episodes:?}
n = sum(lens)
obs = np.zeros((n, 4, 84, 84), np.uint8)
act = np.zeros((n, 1), np.float32)
rew = np.zeros(n, np.float32)
rng = np.random.default_rng(7)
i = 0
for T in lens:
    xs = rng.integers(0, 76, T)
    frames = np.zeros((T, 84, 84), np.uint8)
    for t, x in enumerate(xs):
        frames[t, 30:38, x:x + 8] = 200
    for t in range(T):
        obs[i + t] = frames[[max(0, t - 3 + j) for j in range(4)]]
    act[i:i + T, 0] = rng.integers(0, 4, T)
    rew[i:i + T] = xs / 76.0
    i += T
tmo = np.zeros(n, bool)
tmo[np.cumsum(lens) - 1] = True
with h5py.File(r"{path}", "w") as f:
    f["observations"] = obs
    f["actions"] = act
    f["rewards"] = rew
    f["terminals"] = np.zeros(n, bool)
    f["timeouts"] = tmo
"#,
        path = path.display()
    ));
}

/// Relabeling an image file reads it in pieces: 6000 steps of frame stacks (169 MB) relabel
/// within the peak of 1500 steps (42 MB, more than one 32 MB piece; read whole, the larger
/// file's stacks would add twice their size), and the rewards are those of the
/// whole-dataset path (the store's copy).
#[tokio::test]
async fn image_relabel_streams_from_the_file() {
    let app = spawn(Backend::Sqlite).await;
    let dir = app.dir.path();
    let small = dir.join("small.hdf5");
    let big = dir.join("big.hdf5");
    write_atari(&small, &[750, 750]);
    write_atari(&big, &[200; 30]);
    let (small_s, big_s) = (small.to_str().unwrap(), big.to_str().unwrap());
    let labels = dir.join("st.jsonl");
    let model = dir.join("cnn");
    run(
        &app,
        &[
            "labels",
            "generate",
            "--dataset",
            small_s,
            "--num",
            "16",
            "--length",
            "20",
            "--threshold",
            "0",
            "--out",
            labels.to_str().unwrap(),
        ],
    );
    let settings = r#"{"ensemble_size": 1, "batch_size": 8,
        "cnn": {"convs": [{"channels": 8, "kernel": 8, "stride": 4}], "hidden": [16]}}"#;
    run(
        &app,
        &[
            "train",
            "--model",
            "cnn",
            "--dataset",
            small_s,
            "--labels",
            labels.to_str().unwrap(),
            "--epochs",
            "1",
            "--settings",
            settings,
            "--out",
            model.to_str().unwrap(),
        ],
    );
    let relabel = |from: &str, out: &std::path::Path| {
        run(
            &app,
            &[
                "relabel",
                "--model",
                model.to_str().unwrap(),
                "--dataset",
                from,
                "--out",
                out.to_str().unwrap(),
            ],
        )
    };
    let small_out = dir.join("small_relabeled.hdf5");
    let said_small = relabel(small_s, &small_out);
    let said_big = relabel(big_s, &dir.join("big_relabeled.hdf5"));
    assert!(said_big.contains("with 6000 learned rewards"), "{said_big}");
    let (p_small, p_big) = (peak_of(&said_small), peak_of(&said_big));
    eprintln!("relabel peaks: {p_small} MiB (1500 steps), {p_big} MiB (6000 steps)");
    assert!(
        p_big < p_small + 40,
        "peak {p_big} MiB for 6000 steps of frames vs {p_small} MiB for 1500"
    );

    // The same rewards as the store's whole-dataset path.
    run(&app, &["dataset", "import", small_s, "--name", "small"]);
    let store_out = dir.join("store_relabeled.hdf5");
    relabel("small", &store_out);
    let same = python(&format!(
        "import h5py, numpy as np\na = h5py.File(r\"{}\")['rewards'][:]\n\
         b = h5py.File(r\"{}\")['rewards'][:]\nprint(len(a), np.abs(a - b).max() < 1e-5)",
        small_out.display(),
        store_out.display()
    ));
    assert_eq!(same.trim(), "1500 True");

    // Discrete CQL on the file's frame stacks with the CNN's rewards, predicted on the frames
    // already in memory.
    let said = run(
        &app,
        &[
            "policy",
            "train",
            "--algo",
            "discrete_cql",
            "--dataset",
            small_s,
            "--reward-model",
            model.to_str().unwrap(),
            "--steps",
            "2",
            "--settings",
            r#"{"batch_size": 4, "image_hidden": [8], "convs": [{"channels": 4, "kernel": 8, "stride": 4}]}"#,
            "--out",
            dir.join("pol").to_str().unwrap(),
        ],
    );
    assert!(said.contains(r#""steps":2"#), "{said}");
    let policy = server::policy::artifact::Policy::load(&dir.join("pol")).unwrap();
    assert_eq!(policy.config.obs_dim, 4 * 84 * 84);
    assert!(
        policy.config.reward.starts_with("model:"),
        "{}",
        policy.config.reward
    );
}
