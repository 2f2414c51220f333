//! Known-answer tests of the algorithms: problems whose optimal values or actions are known in
//! closed form, and the demo environment, where offline RL must beat behaviour cloning.

use candle_core::{Device, Tensor};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::bc::Bc;
use super::data::{Batch, Transitions};
use super::iql::{Iql, expectile_loss};
use super::td3bc::Td3Bc;
use super::{Hyper, run};

fn small(lr: f64) -> Hyper {
    Hyper {
        hidden: vec![64, 64],
        batch_size: 64,
        actor_lr: lr,
        critic_lr: lr,
        normalize_states: false,
        normalize_reward: Some(false),
        ..Hyper::default()
    }
}

fn batches<'a>(t: &'a Transitions, h: &Hyper, seed: u64) -> impl FnMut() -> Batch + 'a {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let size = h.batch_size;
    move || {
        let mut b = Batch::default();
        t.sample_into(&mut rng, size, &mut b);
        b
    }
}

fn rows(v: &[f32], cols: usize) -> Tensor {
    Tensor::from_slice(v, (v.len() / cols, cols), &Device::Cpu).expect("tensor")
}

#[test]
fn expectile_loss_weights_each_side() {
    let u = Tensor::new(&[-1f32, 2.0], &Device::Cpu).expect("u");
    let l = expectile_loss(&u, 0.7)
        .and_then(|t| Ok(t.to_scalar::<f32>()?))
        .expect("loss");
    // (0.3 · 1 + 0.7 · 4) / 2
    assert!((l - 1.55).abs() < 1e-6, "{l}");
}

/// A chain of five one-hot states, one action each, rewards `r`, the last step terminal: the
/// in-sample value is the discounted return from each state, which IQL must find.
#[test]
fn iql_finds_the_exact_values_of_a_chain() {
    let r = [1.0f32, 0.0, 2.0, -1.0, 1.0];
    let gamma = 0.9f32;
    let mut obs = Vec::new();
    let mut next = Vec::new();
    for s in 0..5 {
        obs.extend((0..5).map(|j| if j == s { 1.0 } else { 0.0 }));
        next.extend((0..5).map(|j| if j == (s + 1).min(4) { 1.0 } else { 0.0 }));
    }
    let act: Vec<f32> = (0..5).map(|s| s as f32 * 0.4 - 0.8).collect();
    let t = Transitions {
        obs_dim: 5,
        act_dim: 1,
        obs: obs.clone(),
        act: act.clone(),
        rew: r.to_vec(),
        next_obs: next,
        done: vec![0.0, 0.0, 0.0, 0.0, 1.0],
        longest_episode: 5,
        images: None,
    };
    let mut exact = [0f32; 5];
    let mut g = 0f32;
    for s in (0..5).rev() {
        g = r[s] + if s == 4 { 0.0 } else { gamma * g };
        exact[s] = g;
    }
    let h = Hyper {
        discount: f64::from(gamma),
        tau: 0.05,
        ..small(1e-3)
    };
    let mut iql = Iql::new(5, 1, 1.0, &h, 3000, 1, &Device::Cpu).expect("iql");
    let mut next_batch = batches(&t, &h, 2);
    for _ in 0..3000 {
        iql.train_step(&next_batch()).expect("step");
    }
    let q = iql
        .q1(&rows(&obs, 5), &rows(&act, 1))
        .and_then(|q| Ok(q.to_vec1::<f32>()?))
        .expect("q");
    let v = iql
        .value(&rows(&obs, 5))
        .and_then(|v| Ok(v.to_vec1::<f32>()?))
        .expect("v");
    for s in 0..5 {
        assert!(
            (q[s] - exact[s]).abs() < 0.1,
            "Q({s}) = {} vs {}",
            q[s],
            exact[s]
        );
        assert!(
            (v[s] - exact[s]).abs() < 0.1,
            "V({s}) = {} vs {}",
            v[s],
            exact[s]
        );
    }
}

/// One state, actions uniform in [−1, 1], reward `3 − 4(a − 0.5)²`, every step terminal: Q is
/// the reward itself, and the actor minimizes `−λ·Q(π) + E(π − a)²` with `λ = α / |Q(π)|`. With
/// E a = 0 that is stationary where `8λ(π − 0.5) + 2π = 0`, λ taken at π: the trade-off
/// between the critic and behaviour cloning that TD3+BC makes, in closed form.
#[test]
fn td3bc_fits_q_and_takes_its_closed_form_trade_off() {
    let q_true = |a: f32| 3.0 - 4.0 * (a - 0.5) * (a - 0.5);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let n = 1024;
    let act: Vec<f32> = (0..n).map(|_| rng.gen_range(-1.0f32..1.0)).collect();
    let mean_act = act.iter().sum::<f32>() / n as f32;
    let t = Transitions {
        obs_dim: 1,
        act_dim: 1,
        obs: vec![1.0; n],
        act: act.clone(),
        rew: act.iter().map(|&a| q_true(a)).collect(),
        next_obs: vec![1.0; n],
        done: vec![1.0; n],
        longest_episode: 1,
        images: None,
    };
    let h = small(3e-4);
    let mut td3 = Td3Bc::new(1, 1, 1.0, &h, 3, &Device::Cpu).expect("td3bc");
    let mut next_batch = batches(&t, &h, 4);
    for _ in 0..3000 {
        td3.train_step(&next_batch()).expect("step");
    }
    let probe = [-0.8f32, -0.2, 0.3, 0.5, 0.9];
    let q = td3
        .q1(&rows(&[1.0; 5], 1), &rows(&probe, 1))
        .and_then(|q| Ok(q.to_vec1::<f32>()?))
        .expect("q");
    for (&a, q) in probe.iter().zip(&q) {
        assert!((q - q_true(a)).abs() < 0.1, "Q({a}) = {q} vs {}", q_true(a));
    }
    let alpha = h.alpha as f32;
    let mut want = 0.5f32;
    for _ in 0..100 {
        let lambda = alpha / q_true(want).abs();
        want = (8.0 * lambda * 0.5 + 2.0 * mean_act) / (8.0 * lambda + 2.0);
    }
    let pi = td3
        .actor
        .forward(&rows(&[1.0], 1))
        .and_then(|p| Ok(p.flatten_all()?.to_vec1::<f32>()?))
        .expect("pi")[0];
    assert!((pi - want).abs() < 0.05, "π = {pi}, closed form {want}");
}

/// Behaviour cloning regresses each state's mean action.
#[test]
fn bc_regresses_the_mean_action() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let (mut obs, mut act) = (Vec::new(), Vec::new());
    for i in 0..400 {
        let s = i % 2;
        obs.extend([s as f32, 1.0 - s as f32]);
        let mean = if s == 0 { -0.4 } else { 0.6 };
        act.push(mean + rng.gen_range(-0.2f32..0.2));
    }
    let t = Transitions {
        obs_dim: 2,
        act_dim: 1,
        obs: obs.clone(),
        act,
        rew: vec![0.0; 400],
        next_obs: obs,
        done: vec![0.0; 400],
        longest_episode: 400,
        images: None,
    };
    let h = small(1e-3);
    let mut bc = Bc::new(2, 1, 1.0, &h, 7, &Device::Cpu).expect("bc");
    let mut next_batch = batches(&t, &h, 8);
    for _ in 0..800 {
        bc.train_step(&next_batch()).expect("step");
    }
    let pi = bc
        .actor
        .forward(&rows(&[0.0, 1.0, 1.0, 0.0], 2))
        .and_then(|p| Ok(p.flatten_all()?.to_vec1::<f32>()?))
        .expect("pi");
    assert!(
        (pi[0] + 0.4).abs() < 0.05 && (pi[1] - 0.6).abs() < 0.05,
        "{pi:?}"
    );
}

/// On the demo data (expert, noisy, sluggish and random behaviour mixed), TD3+BC and IQL with
/// the oracle reward beat behaviour cloning of the whole dataset by a clear margin. Sized for
/// CI: narrower networks and a few thousand steps (the full figures are in NOTES).
#[test]
fn offline_rl_beats_behaviour_cloning_on_the_demo_data() {
    use crate::dataset::demo;
    let raw = demo::generate(demo::EPISODES, demo::EPISODE_LEN, 0);
    let t = Transitions::from_raw(&raw, &raw.rewards).expect("transitions");
    let score = |algo: super::Algo| {
        let spec = run::RunSpec {
            algo,
            hyper: Hyper {
                hidden: vec![128, 128],
                ..Hyper::default()
            },
            steps: 2500,
            seed: 0,
            eval: Some(run::EvalSpec {
                env: "demo".into(),
                every: 0,
                episodes: 20,
            }),
            max_episode_steps: None,
            reward: "oracle".into(),
            dataset: "demo".into(),
            condition: None,
            subgoal: None,
        };
        let (_, report) = run::train(t.clone(), &spec, &Device::Cpu, |_| {
            std::ops::ControlFlow::Continue(())
        })
        .expect("run");
        report
            .evaluations
            .last()
            .and_then(|(_, r)| r.normalized)
            .expect("score")
    };
    let bc = score(super::Algo::Bc);
    let td3 = score(super::Algo::Td3Bc);
    let iql = score(super::Algo::Iql);
    assert!(
        td3 > bc + 10.0 && iql > bc + 10.0,
        "bc {bc:.1}, td3bc {td3:.1}, iql {iql:.1}"
    );
    assert!(
        td3 > 80.0 && iql > 80.0,
        "bc {bc:.1}, td3bc {td3:.1}, iql {iql:.1}"
    );
}

/// CQL on the demo data improves as it trains with its default reward normalization. Without
/// it (rewards of minus a distance, a unit or less per step) the entropy bonus of its starting
/// temperature outweighs every Q difference and the score falls instead: 48, 44, 16 at steps
/// 1k, 2k, 3k with these settings, against 37, 61, 68 with it (release build, s21).
#[test]
fn cql_improves_as_it_trains_on_the_demo_data() {
    use crate::dataset::demo;
    let raw = demo::generate(demo::EPISODES, demo::EPISODE_LEN, 0);
    let t = Transitions::from_raw(&raw, &raw.rewards).expect("transitions");
    let hyper = Hyper::from_settings(
        super::Algo::Cql,
        &serde_json::json!({"hidden": [64, 64], "cql_n_actions": 4}),
    )
    .expect("settings");
    let spec = run::RunSpec {
        algo: super::Algo::Cql,
        hyper,
        steps: 3000,
        seed: 0,
        eval: Some(run::EvalSpec {
            env: "demo".into(),
            every: 1000,
            episodes: 20,
        }),
        max_episode_steps: None,
        reward: "oracle".into(),
        dataset: "demo".into(),
        condition: None,
        subgoal: None,
    };
    let (_, report) = run::train(t, &spec, &Device::Cpu, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .expect("run");
    let scores: Vec<f64> = report
        .evaluations
        .iter()
        .filter_map(|(_, r)| r.normalized)
        .collect();
    assert_eq!(scores.len(), 3, "{scores:?}");
    assert!(
        scores[2] > scores[0] + 10.0 && scores[2] > 55.0,
        "CQL scores by 1k steps: {scores:?}"
    );
}

/// A run stopped at a checkpoint and resumed from it (through the stored form) takes exactly
/// the steps of the uninterrupted run: same losses, same evaluations, same actions.
#[test]
fn a_resumed_run_takes_the_steps_of_the_uninterrupted_one() {
    use super::checkpoint::Checkpoint;
    use crate::dataset::demo;
    use std::ops::ControlFlow;
    let raw = demo::generate(8, 50, 3);
    let t = Transitions::from_raw(&raw, &raw.rewards).expect("transitions");
    let d = t.obs_dim;
    let probe: Vec<Vec<f32>> = (0..5)
        .map(|i| t.obs[i * 37 * d..(i * 37 + 1) * d].to_vec())
        .collect();
    for algo in [
        super::Algo::Td3Bc,
        super::Algo::Iql,
        super::Algo::Cql,
        super::Algo::Bc,
    ] {
        let spec = run::RunSpec {
            algo,
            hyper: Hyper {
                hidden: vec![32, 32],
                batch_size: 32,
                ..Hyper::default()
            },
            steps: 30,
            seed: 5,
            eval: Some(run::EvalSpec {
                env: "demo".into(),
                every: 10,
                episodes: 2,
            }),
            max_episode_steps: None,
            reward: "oracle".into(),
            dataset: "demo".into(),
            condition: None,
            subgoal: None,
        };
        let go = |_: run::Progress| ControlFlow::Continue(());
        let (straight, straight_report) =
            run::train(t.clone(), &spec, &Device::Cpu, go).expect("run");

        let mut first = run::Trainer::new(t.clone(), &spec, &Device::Cpu).expect("trainer");
        assert!(
            !first
                .run_to(13, &mut |_| ControlFlow::Continue(()))
                .expect("run")
        );
        assert_eq!(first.step(), 13);
        let cp = first.checkpoint().expect("checkpoint");
        drop(first);
        let stored = Checkpoint::from_parts(&cp.meta_json().expect("json"), cp.tensors.clone())
            .expect("read back");
        let mut second =
            run::Trainer::resume(t.clone(), &spec, &Device::Cpu, &stored).expect("resume");
        second
            .run_to(spec.steps, &mut |_| ControlFlow::Continue(()))
            .expect("run");
        let (resumed, resumed_report) = second
            .finish(&mut |_| ControlFlow::Continue(()))
            .expect("finish");

        let json = |v: &run::StepLosses| serde_json::to_string(v).expect("json");
        assert_eq!(
            json(&straight_report.last),
            json(&resumed_report.last),
            "{algo:?}"
        );
        assert_eq!(
            straight_report.evaluations, resumed_report.evaluations,
            "{algo:?}"
        );
        assert_eq!(resumed_report.steps, 30);
        for o in &probe {
            assert_eq!(
                straight.act(o).expect("act"),
                resumed.act(o).expect("act"),
                "{algo:?}"
            );
        }

        // A checkpoint resumes only the run it was taken from.
        let other = run::RunSpec {
            seed: 6,
            ..spec.clone()
        };
        assert!(run::Trainer::resume(t.clone(), &other, &Device::Cpu, &stored).is_err());
    }
}

/// `settings` go over the defaults of the algorithm asked for: CQL's are CORL's `cql.py` (three
/// hidden layers, a policy learning rate of 3e-5), the others share one set.
#[test]
fn settings_override_the_algorithms_own_defaults() {
    use super::Algo;
    use serde_json::json;
    let cql = Hyper::from_settings(Algo::Cql, &json!({"batch_size": 32})).expect("cql");
    assert_eq!(cql.hidden, [256, 256, 256]);
    assert_eq!(cql.actor_lr, 3e-5);
    assert_eq!(cql.batch_size, 32);
    assert_eq!((cql.cql_alpha, cql.cql_n_actions), (10.0, 10));
    assert!(cql.scales_reward(Algo::Cql));
    assert_eq!((cql.reward_scale, cql.reward_bias), (5.0, -1.0));
    let cql = Hyper::from_settings(Algo::Cql, &json!({"hidden": [64, 64]})).expect("cql");
    assert_eq!(cql.hidden, [64, 64]);
    for algo in [Algo::Iql, Algo::Td3Bc, Algo::Bc] {
        let h = Hyper::from_settings(algo, &serde_json::Value::Null).expect("defaults");
        assert_eq!(h, Hyper::default());
    }
    let e = Hyper::from_settings(Algo::Iql, &json!({"expectle": 0.8})).unwrap_err();
    assert!(e.to_string().contains("expectle"), "{e}");
    let e = Hyper::from_settings(Algo::Iql, &json!([1, 2])).unwrap_err();
    assert!(e.to_string().contains("JSON object"), "{e}");
    let e = Hyper::from_settings(Algo::Cql, &json!({"cql_temp": 0})).unwrap_err();
    assert!(e.to_string().contains("cql_temp"), "{e}");
    let bad = Hyper {
        reward_scale: f64::INFINITY,
        ..Hyper::default()
    };
    let e = bad.validate().unwrap_err();
    assert!(e.to_string().contains("reward_scale"), "{e}");
}
