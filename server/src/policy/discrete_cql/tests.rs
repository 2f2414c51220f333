//! Known answers of discrete CQL: on a tabular MDP whose every state-action pair is in the
//! data once, the learned Q-values are the exact fixed points, computed here in f64 —
//! `Q* = r + γ·max Q*(s')` without the conservative term, and CQL(H)'s
//! `Q = r + γ·max Q(s') − α·(|A|·softmax(Q(s))(a) − 1)` with it (Kumar et al., 2020, eq. 2's
//! tabular solution for uniform data); the Huber loss and its gradient; the action checks;
//! and the whole run: train, save, load, act by argmax.

use candle_core::{Device, Tensor, Var};

use super::{DiscreteCql, action_indices, huber};
use crate::policy::artifact::Policy;
use crate::policy::conv::ImageInput;
use crate::policy::data::{Batch, Transitions};
use crate::policy::run::{self, RunSpec};
use crate::policy::{Algo, Hyper};
use crate::reward::config::ConvLayer;

const S: usize = 4;
const A: usize = 2;
const GAMMA: f64 = 0.9;

/// A ring of 4 states: action 1 moves on, action 0 stays. Moving on from state 3 pays 1,
/// staying in state 1 pays 0.3, everything else 0.
fn next(s: usize, a: usize) -> usize {
    if a == 1 { (s + 1) % S } else { s }
}

fn reward(s: usize, a: usize) -> f64 {
    match (s, a) {
        (3, 1) => 1.0,
        (1, 0) => 0.3,
        _ => 0.0,
    }
}

fn one_hot(s: usize) -> Vec<f32> {
    (0..S).map(|i| if i == s { 1.0 } else { 0.0 }).collect()
}

/// Every state-action pair once.
fn full_batch() -> Batch {
    let mut b = Batch::default();
    for s in 0..S {
        for a in 0..A {
            b.obs.extend(one_hot(s));
            b.next_obs.extend(one_hot(next(s, a)));
            b.act.push(a as f32);
            b.rew.push(reward(s, a) as f32);
            b.done.push(0.0);
        }
    }
    b.size = S * A;
    b
}

/// The fixed point of `Q = r + γ·max Q(s') − α·(|A|·softmax(Q(s))(a) − 1)`, by damped
/// iteration to a residual below 1e-10.
fn fixed_point(alpha: f64) -> [[f64; A]; S] {
    let mut q = [[0f64; A]; S];
    for _ in 0..200_000 {
        let mut residual = 0f64;
        let mut new = q;
        for s in 0..S {
            let m = q[s].iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let z: f64 = q[s].iter().map(|v| (v - m).exp()).sum();
            for a in 0..A {
                let pi = (q[s][a] - m).exp() / z;
                let s2 = next(s, a);
                let best = q[s2].iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                let f = reward(s, a) + GAMMA * best - alpha * (A as f64 * pi - 1.0);
                residual = residual.max((f - q[s][a]).abs());
                new[s][a] = 0.8 * q[s][a] + 0.2 * f;
            }
        }
        q = new;
        if residual < 1e-10 {
            return q;
        }
    }
    panic!("the fixed point iteration did not converge");
}

fn hyper(alpha: f64) -> Hyper {
    Hyper {
        hidden: vec![64],
        batch_size: S * A,
        discount: GAMMA,
        tau: 0.05,
        critic_lr: 3e-3,
        cql_alpha: alpha,
        target_update_interval: 0,
        ..Hyper::defaults_for(Algo::DiscreteCql)
    }
}

fn learned_q(alpha: f64, steps: usize) -> Vec<f32> {
    let dev = Device::Cpu;
    let mut learner = DiscreteCql::new(S, None, A, &hyper(alpha), 3, &dev).expect("learner");
    let b = full_batch();
    for _ in 0..steps {
        learner.train_step(&b).expect("step");
    }
    let obs: Vec<f32> = (0..S).flat_map(one_hot).collect();
    let obs = Tensor::from_vec(obs, (S, S), &dev).expect("obs");
    learner
        .q_values(&obs)
        .and_then(|q| Ok(q.flatten_all()?.to_vec1::<f32>()?))
        .expect("q")
}

fn assert_close(got: &[f32], want: &[[f64; A]; S], tol: f64) {
    for s in 0..S {
        for a in 0..A {
            let g = f64::from(got[s * A + a]);
            assert!(
                (g - want[s][a]).abs() < tol,
                "Q({s}, {a}) = {g:.4}, the fixed point {:.4}\nlearned {got:?}\nwant {want:?}",
                want[s][a]
            );
        }
    }
}

#[test]
fn without_the_conservative_term_q_is_the_optimal_q() {
    let want = fixed_point(0.0);
    // Staying in state 1 forever is worth 0.3 / (1 − γ) = 3, more than moving on (γ·V(2) =
    // γ²·(1 + γ²·3) ≈ 2.78), and state 3 moves on into it: 1 + γ²·3.
    assert!((want[1][0] - 3.0).abs() < 1e-6, "{want:?}");
    assert!(
        (want[3][1] - (1.0 + GAMMA * GAMMA * 3.0)).abs() < 1e-6,
        "{want:?}"
    );
    assert_close(&learned_q(0.0, 4000), &want, 0.03);
}

#[test]
fn the_conservative_term_gives_cqls_tabular_solution() {
    let alpha = 0.4;
    let want = fixed_point(alpha);
    let plain = fixed_point(0.0);
    // Every value lies below the optimal one, and the gap is not a constant shift: the
    // softmax penalizes the preferred action more.
    for s in 0..S {
        assert!(
            want[s].iter().zip(&plain[s]).all(|(c, p)| c < p),
            "{want:?}"
        );
    }
    assert_close(&learned_q(alpha, 4000), &want, 0.03);
}

#[test]
fn huber_is_quadratic_inside_one_and_linear_outside() {
    let x = Var::from_tensor(&Tensor::new(&[0.5f32, -2.0, 3.0, -0.1], &Device::Cpu).expect("x"))
        .expect("var");
    let loss = huber(x.as_tensor()).expect("huber");
    let want = (0.125 + 1.5 + 2.5 + 0.005) / 4.0;
    let got = loss.to_scalar::<f32>().expect("value");
    assert!((f64::from(got) - want).abs() < 1e-6, "{got} vs {want}");
    let grad = loss
        .backward()
        .expect("backward")
        .get(x.as_tensor())
        .expect("gradient")
        .to_vec1::<f32>()
        .expect("values");
    let want = [0.5f32 / 4.0, -1.0 / 4.0, 1.0 / 4.0, -0.1 / 4.0];
    for (g, w) in grad.iter().zip(want) {
        assert!((g - w).abs() < 1e-6, "{grad:?}");
    }
}

#[test]
fn actions_must_be_whole_numbers_below_n() {
    assert_eq!(
        action_indices(&[0.0, 2.0, 1.0], 3).expect("ok"),
        vec![0, 2, 1]
    );
    for bad in [3.0, -1.0, 0.5, f32::NAN] {
        let e = action_indices(&[0.0, bad], 3).expect_err("bad action");
        assert!(e.to_string().contains("3 discrete actions"), "{e}");
    }
}

/// 400 logged steps of the ring in episodes of 50: stay, move, stay, move, ..., so every
/// state sees both actions equally often.
struct Log {
    states: Vec<usize>,
    actions: Vec<f32>,
    rewards: Vec<f32>,
    terminals: Vec<bool>,
    timeouts: Vec<bool>,
}

fn logged_ring() -> Log {
    let mut log = Log {
        states: Vec::new(),
        actions: Vec::new(),
        rewards: Vec::new(),
        terminals: Vec::new(),
        timeouts: Vec::new(),
    };
    let mut s = 0usize;
    for i in 0..400 {
        let a = i % 2;
        log.states.push(s);
        log.actions.push(a as f32);
        log.rewards.push(reward(s, a) as f32);
        log.terminals.push(false);
        log.timeouts.push(i % 50 == 49);
        s = next(s, a);
    }
    log
}

/// Logged episodes of the ring (a behaviour policy that stays half the time) through the
/// whole run: the saved policy, loaded back, takes the optimal action in every state.
#[test]
fn a_run_on_logged_episodes_acts_optimally_after_a_round_trip() {
    let log = logged_ring();
    let obs: Vec<f32> = log.states.iter().flat_map(|&s| one_hot(s)).collect();
    let (act, rew, terminals, timeouts) = (log.actions, log.rewards, log.terminals, log.timeouts);
    let steps = crate::policy::data::Steps {
        obs: &obs,
        obs_dim: S,
        actions: &act,
        act_dim: 1,
        terminals: &terminals,
        timeouts: &timeouts,
    };
    let t = Transitions::from_parts(steps, &rew).expect("transitions");
    let spec = RunSpec {
        algo: Algo::DiscreteCql,
        hyper: Hyper {
            batch_size: 64,
            normalize_states: false,
            ..hyper(0.1)
        },
        steps: 1500,
        seed: 1,
        eval: None,
        max_episode_steps: None,
        reward: "oracle".into(),
        dataset: "ring".into(),
        condition: None,
        subgoal: None,
    };
    let (policy, report) = run::train(t, &spec, &Device::Cpu, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .expect("run");
    assert_eq!(report.steps, 1500);
    assert_eq!(policy.config.discrete, Some(2));
    assert_eq!(policy.config.min_version(), 3);
    let dir = tempfile::tempdir().expect("dir");
    policy.save(dir.path()).expect("save");
    let loaded = Policy::load(dir.path()).expect("load");
    assert_eq!(loaded.config.version, 3);
    // Optimal: move on everywhere but in state 1, which stays.
    let q = fixed_point(0.0);
    assert!(q[1][0] > q[1][1] && (0..S).all(|s| s == 1 || q[s][1] > q[s][0]));
    for s in 0..S {
        let best = if q[s][1] > q[s][0] { 1.0 } else { 0.0 };
        assert_eq!(
            loaded.act(&one_hot(s)).expect("act"),
            vec![best],
            "state {s}: {q:?}"
        );
    }
    let batch: Vec<f32> = (0..S).flat_map(one_hot).collect();
    assert_eq!(
        loaded.act_batch(&batch).expect("batch"),
        (0..S)
            .map(|s| if q[s][1] > q[s][0] { 1.0 } else { 0.0 })
            .collect::<Vec<_>>()
    );
}

/// A continuous dataset (actions of several numbers, or fractions) is refused by name.
#[test]
fn discrete_cql_refuses_continuous_actions() {
    let d = crate::dataset::demo::generate(2, 20, 1);
    let rewards = vec![0f32; d.terminals.len()];
    let t = Transitions::from_raw(&d, &rewards).expect("transitions");
    let spec = RunSpec {
        algo: Algo::DiscreteCql,
        hyper: hyper(1.0),
        steps: 10,
        seed: 1,
        eval: None,
        max_episode_steps: None,
        reward: "oracle".into(),
        dataset: "demo".into(),
        condition: None,
        subgoal: None,
    };
    let e = run::train(t, &spec, &Device::Cpu, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .err()
    .expect("refused");
    assert!(e.to_string().contains("one action number per step"), "{e}");
}

/// The ring drawn as 1×8×8 images: state s lights the 4×4 quadrant s, pixel value 255.
fn picture(s: usize) -> Vec<f32> {
    let (r0, c0) = ((s / 2) * 4, (s % 2) * 4);
    (0..64)
        .map(|p| {
            let (r, c) = (p / 8, p % 8);
            if (r0..r0 + 4).contains(&r) && (c0..c0 + 4).contains(&c) {
                255.0
            } else {
                0.0
            }
        })
        .collect()
}

fn ring_images() -> ImageInput {
    ImageInput {
        channels: 1,
        height: 8,
        width: 8,
        convs: vec![ConvLayer {
            channels: 8,
            kernel: 4,
            stride: 4,
        }],
    }
}

/// With a convolution trunk in front, Q on the ring's pictures is still the exact fixed point.
#[test]
fn on_images_the_conv_q_network_learns_the_optimal_q() {
    let dev = Device::Cpu;
    let hyper = Hyper {
        image_hidden: vec![64],
        ..hyper(0.0)
    };
    let mut learner =
        DiscreteCql::new(64, Some(&ring_images()), A, &hyper, 3, &dev).expect("learner");
    let one_hot_batch = full_batch();
    let mut b = one_hot_batch.clone();
    b.obs = b
        .obs
        .chunks_exact(S)
        .flat_map(|o| picture(state_of(o)))
        .collect();
    b.next_obs = b
        .next_obs
        .chunks_exact(S)
        .flat_map(|o| picture(state_of(o)))
        .collect();
    for _ in 0..4000 {
        learner.train_step(&b).expect("step");
    }
    let obs: Vec<f32> = (0..S).flat_map(picture).collect();
    let q = learner
        .q_values(&Tensor::from_vec(obs, (S, 64), &dev).expect("obs"))
        .and_then(|q| Ok(q.flatten_all()?.to_vec1::<f32>()?))
        .expect("q");
    assert_close(&q, &fixed_point(0.0), 0.05);
}

fn state_of(one_hot: &[f32]) -> usize {
    one_hot.iter().position(|&x| x > 0.5).expect("a state")
}

/// An image dataset (uint8 `[N, H, W, 1]` frames, as a file holds them) through the whole
/// run: the saved policy holds its convolutions, and loaded back acts optimally on pictures.
#[test]
fn an_image_run_saves_a_conv_policy_that_acts_optimally() {
    let log = logged_ring();
    let frames: Vec<u8> = log
        .states
        .iter()
        .flat_map(|&s| picture(s).into_iter().map(|p| p as u8))
        .collect();
    let (act, rew, terminals, timeouts) = (log.actions, log.rewards, log.terminals, log.timeouts);
    let base = crate::dataset::demo::generate(1, 400, 1);
    let raw = crate::dataset::source::RawDataset {
        num_steps: 400,
        observations: crate::dataset::source::Observations::Image {
            data: frames,
            height: 8,
            width: 8,
            channels: 1,
        },
        actions: act,
        act_dim: 1,
        rewards: rew.clone(),
        terminals,
        timeouts,
        ..base
    };
    let t = Transitions::from_raw(&raw, &rew).expect("transitions");
    assert!(t.obs.is_empty() && t.images.as_ref().is_some_and(|i| i.steps.len() == 392));
    let spec = RunSpec {
        algo: Algo::DiscreteCql,
        hyper: Hyper {
            batch_size: 64,
            image_hidden: vec![64],
            convs: ring_images().convs,
            ..hyper(0.1)
        },
        steps: 1500,
        seed: 1,
        eval: None,
        max_episode_steps: None,
        reward: "oracle".into(),
        dataset: "ring-images".into(),
        condition: None,
        subgoal: None,
    };
    let (policy, _) = run::train(t.clone(), &spec, &Device::Cpu, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .expect("run");
    assert_eq!(policy.config.image, Some(ring_images()));
    assert!(policy.config.obs_mean.is_empty() && policy.config.hidden == vec![64]);
    let dir = tempfile::tempdir().expect("dir");
    policy.save(dir.path()).expect("save");
    let loaded = Policy::load(dir.path()).expect("load");
    for (s, q) in fixed_point(0.0).iter().enumerate() {
        let best = if q[1] > q[0] { 1.0 } else { 0.0 };
        assert_eq!(
            loaded.act(&picture(s)).expect("act"),
            vec![best],
            "state {s}"
        );
    }
    // The continuous algorithms refuse images by name.
    let td3 = RunSpec {
        algo: Algo::Td3Bc,
        ..spec
    };
    let e = run::train(t, &td3, &Device::Cpu, |_| {
        std::ops::ControlFlow::Continue(())
    })
    .err()
    .expect("refused");
    assert!(
        e.to_string().contains("1x8x8 images") && e.to_string().contains("discrete_cql"),
        "{e}"
    );
}
