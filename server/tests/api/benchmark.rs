//! `unirlhf benchmark`: the paper's result table from label files (cells against their runs,
//! the three output forms, errors), and its query-sampler ablation mode.

use super::cli::{failed, last_json, teacher_labels, unirlhf, write_npz};
use serde_json::Value;

/// `unirlhf benchmark` on the demo data with scripted-teacher labels: the table has the
/// paper's columns (Oracle, then a column per label set and reward model), every cell holds
/// one run per seed with its curve, the means and spreads are those of the runs, the oracle's
/// runs are exactly what `policy train` gives for the same seed, and the text, CSV and JSON
/// outputs agree.
#[test]
fn the_benchmark_prints_the_papers_table() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let labels = d.join("teacher.jsonl");
    teacher_labels(&labels, 200, d);
    let st = format!("ST={}", labels.display());
    let bench_dir = d.join("bench");
    let settings = r#"{"hidden": [32, 32]}"#;
    let out = unirlhf(
        &[
            "benchmark",
            "--dataset",
            "demo",
            "--labels",
            &st,
            "--models",
            "mlp,transformer",
            "--algo",
            "td3bc",
            "--seeds",
            "2",
            "--steps",
            "300",
            "--env",
            "demo",
            "--episodes",
            "2",
            "--eval-every",
            "100",
            "--settings",
            settings,
            "--reward-settings",
            r#"{"epochs": 2}"#,
            "--format",
            "json",
            "--out",
            bench_dir.to_str().unwrap(),
        ],
        d,
    );
    let table = last_json(&out);
    let progress = String::from_utf8_lossy(&out.stderr);
    assert!(progress.contains("ST-MLP seed 1"), "{progress}");
    assert_eq!(table["dataset"], "demo");
    assert_eq!(table["normalized"], true);
    let cells = table["cells"].as_array().unwrap();
    let columns: Vec<&str> = cells
        .iter()
        .map(|c| c["column"].as_str().unwrap())
        .collect();
    assert_eq!(columns, ["Oracle", "ST-MLP", "ST-TFM"]);
    for c in cells {
        let runs = c["runs"].as_array().unwrap();
        let seeds: Vec<u64> = runs.iter().map(|r| r["seed"].as_u64().unwrap()).collect();
        assert_eq!(seeds, [0, 1], "{c}");
        let scores: Vec<f64> = runs.iter().map(|r| r["score"].as_f64().unwrap()).collect();
        let mean = (scores[0] + scores[1]) / 2.0;
        let std = (scores[0] - scores[1]).abs() / 2f64.sqrt();
        assert!((c["mean"].as_f64().unwrap() - mean).abs() < 1e-9, "{c}");
        assert!((c["std"].as_f64().unwrap() - std).abs() < 1e-9, "{c}");
        for r in runs {
            let steps: Vec<u64> = r["curve"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p[0].as_u64().unwrap())
                .collect();
            assert_eq!(steps, [100, 200, 300], "{r}");
            // Learned rewards are compared with the dataset's; the oracle has nothing to compare.
            assert_eq!(
                r["reward_pearson"].is_null(),
                c["column"] == "Oracle",
                "{r}"
            );
        }
    }

    // The oracle column is a plain policy run of the same seed.
    let pol = d.join("pol");
    let plain = last_json(&unirlhf(
        &[
            "policy",
            "train",
            "--algo",
            "td3bc",
            "--dataset",
            "demo",
            "--steps",
            "300",
            "--seed",
            "1",
            "--env",
            "demo",
            "--eval-every",
            "100",
            "--eval-episodes",
            "2",
            "--settings",
            settings,
            "--out",
            pol.to_str().unwrap(),
        ],
        d,
    ));
    assert_eq!(plain["normalized"], cells[0]["runs"][1]["score"]);

    // The files hold the same table in three forms.
    let text = std::fs::read_to_string(bench_dir.join("table.txt")).unwrap();
    let csv = std::fs::read_to_string(bench_dir.join("table.csv")).unwrap();
    let json: Value =
        serde_json::from_slice(&std::fs::read(bench_dir.join("table.json")).unwrap()).unwrap();
    assert_eq!(json, table);
    let rows: Vec<&str> = text.lines().collect();
    assert!(
        rows[0].starts_with("demo · td3bc · 300 steps · 2 seeds"),
        "{text}"
    );
    assert!(
        rows[1]
            .split_whitespace()
            .eq(["dataset", "Oracle", "ST-MLP", "ST-TFM"]),
        "{text}"
    );
    for c in cells {
        let entry = format!(
            "{:.1} ± {:.1}",
            c["mean"].as_f64().unwrap(),
            c["std"].as_f64().unwrap()
        );
        assert!(rows[2].contains(&entry), "{entry} not in {text}");
    }
    let mut csv_rows = csv.lines();
    assert_eq!(
        csv_rows.next().unwrap(),
        "dataset,algo,Oracle mean,Oracle std,ST-MLP mean,ST-MLP std,ST-TFM mean,ST-TFM std"
    );
    let values: Vec<&str> = csv_rows.next().unwrap().split(',').collect();
    let oracle_mean: f64 = values[2].parse().unwrap();
    assert!(
        (oracle_mean - cells[0]["mean"].as_f64().unwrap()).abs() < 1e-3,
        "{csv}"
    );

    // Bad input names what is wrong.
    let missing = d.join("missing.jsonl");
    let missing = missing.to_str().unwrap();
    for (extra, says) in [
        (vec!["--labels", missing], vec!["missing.jsonl"]),
        (
            vec!["--labels", &st, "--models", "gru"],
            vec!["--models", "gru"],
        ),
        (
            vec![
                "--labels",
                &st,
                "--algo",
                "cql",
                "--settings",
                r#"{"cql_alpha": -1}"#,
            ],
            vec!["cql_alpha"],
        ),
        (
            vec!["--labels", &st, &format!("CS={missing}")],
            vec!["missing.jsonl"],
        ),
        (
            vec!["--labels", &st, &st],
            vec!["two label sets are named `ST`"],
        ),
    ] {
        let mut args = vec!["benchmark", "--dataset", "demo", "--env", "demo"];
        args.extend(extra.iter().copied());
        let err = failed(&unirlhf(&args, d));
        assert!(says.iter().all(|s| err.contains(s)), "{args:?}: {err}");
    }
}

/// The ablation's figures for one selection: each run's field `name`.
fn figures(row: &Value, name: &str) -> Vec<f64> {
    row["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r[name].as_f64().unwrap_or_else(|| panic!("{name} in {r}")))
        .collect()
}

/// Checks a 95% interval against the values it summarizes (t with n − 1 = 1 degree of
/// freedom: 12.706).
fn check_interval(i: &Value, values: &[f64]) {
    assert_eq!(values.len(), 2);
    let mean = (values[0] + values[1]) / 2.0;
    let half = 12.706 * ((values[0] - values[1]).abs() / 2f64.sqrt()) / 2f64.sqrt();
    assert!((i["mean"].as_f64().unwrap() - mean).abs() < 1e-9, "{i}");
    assert!(
        (i["low"].as_f64().unwrap() - (mean - half)).abs() < 1e-9,
        "{i}"
    );
    assert!(
        (i["high"].as_f64().unwrap() - (mean + half)).abs() < 1e-9,
        "{i}"
    );
    assert_eq!(i["n"], 2);
}

#[test]
fn the_sampler_ablation_compares_selections_at_one_budget() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out_dir = d.join("ablation");
    let out = unirlhf(
        &[
            "benchmark",
            "--dataset",
            "demo",
            "--samplers",
            "random,disagreement,entropy",
            "--budget",
            "40",
            "--initial",
            "10",
            "--per-round",
            "10",
            "--pool",
            "40",
            "--seeds",
            "2",
            "--algo",
            "td3bc",
            "--steps",
            "200",
            "--env",
            "demo",
            "--episodes",
            "2",
            "--settings",
            r#"{"hidden": [32, 32]}"#,
            "--reward-settings",
            r#"{"epochs": 20, "ensemble_size": 3}"#,
            "--format",
            "json",
            "--out",
            out_dir.to_str().unwrap(),
        ],
        d,
    );
    let table = last_json(&out);
    let progress = String::from_utf8_lossy(&out.stderr);
    assert!(
        progress.contains("disagreement seed 1: 40 labels in 3 rounds"),
        "{progress}"
    );
    assert_eq!(table["budget"], 40);
    assert_eq!(table["normalized"], true);
    let rows = table["rows"].as_array().unwrap();
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["selection"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["random", "disagreement", "entropy"]);

    let pairs = |row: &Value, seed: usize| -> Vec<(i64, i64)> {
        row["runs"][seed]["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_i64().unwrap(), p[1].as_i64().unwrap()))
            .collect()
    };
    for seed in 0..2 {
        let random = pairs(&rows[0], seed);
        for row in rows {
            let run = &row["runs"][seed];
            assert_eq!(run["seed"], seed as u64);
            assert_eq!(
                (run["labels"].as_u64(), run["rounds"].as_u64()),
                (Some(40), Some(3))
            );
            let p = pairs(row, seed);
            assert_eq!(p.len(), 40);
            // Every selection starts from the seed's same random batch ...
            assert_eq!(p[..10], random[..10], "{}", row["selection"]);
            // ... asks no pair twice, and only segments inside one demo episode of 100 steps
            // that avoid its last step (dropped by qlearning_dataset).
            let mut seen = std::collections::HashSet::new();
            for &(a, b) in &p {
                assert!(seen.insert((a.min(b), a.max(b))), "{a},{b} twice");
                for s in [a, b] {
                    assert!(s % 100 + 10 <= 99, "segment at {s}");
                }
            }
            // Exact teacher labels: the final model orders held-out pairs better than chance.
            let acc = run["accuracy"].as_f64().unwrap();
            assert!(acc > 0.55 && acc <= 1.0, "{run}");
        }
        // The active selections keep other candidates than random does.
        for row in &rows[1..] {
            assert_ne!(pairs(row, seed)[10..], random[10..], "{}", row["selection"]);
        }
        assert_ne!(pairs(&rows[0], 0), pairs(&rows[0], 1), "seeds draw apart");
    }
    for row in rows {
        for name in ["accuracy", "pearson", "score"] {
            check_interval(&row[name], &figures(row, name));
        }
    }
    assert!(rows[0]["versus_random"].is_null());
    for row in &rows[1..] {
        let v = &row["versus_random"];
        for name in ["accuracy", "pearson", "score"] {
            let (mine, base) = (figures(row, name), figures(&rows[0], name));
            let diff: Vec<f64> = mine.iter().zip(&base).map(|(a, b)| a - b).collect();
            check_interval(&v[name], &diff);
        }
    }

    // The files hold the same table; the text says what the paired intervals mean.
    let json: Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("ablation.json")).unwrap()).unwrap();
    assert_eq!(json, table);
    let text = std::fs::read_to_string(out_dir.join("ablation.txt")).unwrap();
    assert!(
        text.starts_with("demo · comparative pairs of 10 steps · 40 labels"),
        "{text}"
    );
    assert!(text.contains("minus random, paired by seed"), "{text}");
    for name in ["disagreement", "entropy"] {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{name}: reward accuracy")))
            .unwrap_or_else(|| panic!("no verdict for {name}: {text}"));
        assert!(
            [
                "better than random",
                "worse than random",
                "no clear difference"
            ]
            .iter()
            .any(|w| line.contains(w)),
            "{line}"
        );
    }
    let csv = std::fs::read_to_string(out_dir.join("ablation.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "{csv}");
    assert!(
        lines[0].starts_with("sampler,accuracy,accuracy_low"),
        "{csv}"
    );
    let first: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(first[0], "random");
    let acc: f64 = first[1].parse().unwrap();
    assert!((acc - rows[0]["accuracy"]["mean"].as_f64().unwrap()).abs() < 1e-5);

    // Reward models only (no policy), one seed: no score, and no verdict from one seed.
    let out = unirlhf(
        &[
            "benchmark",
            "--dataset",
            "demo",
            "--samplers",
            "random,entropy",
            "--budget",
            "20",
            "--initial",
            "10",
            "--pool",
            "20",
            "--seeds",
            "1",
            "--steps",
            "0",
            "--env",
            "demo",
            "--reward-settings",
            r#"{"epochs": 5, "ensemble_size": 2}"#,
        ],
        d,
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("entropy: reward accuracy too few seeds to tell"),
        "{text}"
    );
    assert!(!text.contains(" in demo"), "no policy was trained: {text}");

    // A dataset of the store, by name (random steps, episodes of 100 ending in timeouts).
    let data = d.join("pm.npz");
    write_npz(&data, 300, 6, 2);
    let out = unirlhf(
        &[
            "dataset",
            "import",
            data.to_str().unwrap(),
            "--name",
            "pm-store",
        ],
        d,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = last_json(&unirlhf(
        &[
            "benchmark",
            "--dataset",
            "pm-store",
            "--samplers",
            "random",
            "--budget",
            "12",
            "--initial",
            "6",
            "--per-round",
            "3",
            "--pool",
            "6",
            "--seeds",
            "1",
            "--steps",
            "0",
            "--env",
            "demo",
            "--reward-settings",
            r#"{"epochs": 2, "ensemble_size": 1}"#,
            "--format",
            "json",
        ],
        d,
    ));
    assert_eq!(table["dataset"], "pm-store");
    let run = &table["rows"][0]["runs"][0];
    assert_eq!(
        (run["labels"].as_u64(), run["rounds"].as_u64()),
        (Some(12), Some(2))
    );
    assert!(run["score"].is_null(), "{run}");
    let err = failed(&unirlhf(
        &[
            "benchmark",
            "--dataset",
            "nowhere",
            "--samplers",
            "random",
            "--env",
            "demo",
        ],
        d,
    ));
    assert!(err.contains("no file or dataset named `nowhere`"), "{err}");

    // Bad settings name what is wrong.
    for (extra, says) in [
        (vec!["--samplers", "schedule"], "`schedule` is not random"),
        (
            vec!["--samplers", "random", "--initial", "0"],
            "first batch",
        ),
        (vec!["--samplers", "random", "--pool", "5"], "pool"),
        (
            vec!["--samplers", "random", "--labels", "x.jsonl"],
            "cannot be used with",
        ),
    ] {
        let mut args = vec!["benchmark", "--dataset", "demo", "--env", "demo"];
        args.extend(extra.iter().copied());
        let err = failed(&unirlhf(&args, d));
        assert!(err.contains(says), "{args:?}: {err}");
    }
}
