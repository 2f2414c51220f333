//! Known answers of CQL's parts (the tempered logsumexp, the tanh-Gaussian density, the
//! orthogonal init) and of the whole on a bandit whose data shows which action is better.

use candle_core::{Device, Tensor, Var};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{Cql, TanhGaussianActor, soft_max};
use crate::policy::Hyper;
use crate::policy::data::{Batch, Transitions};
use crate::policy::nets::{Dense, Mlp};

fn vec1(t: &Tensor) -> Vec<f32> {
    t.flatten_all()
        .and_then(|t| t.to_vec1::<f32>())
        .expect("values")
}

#[test]
fn soft_max_is_the_tempered_logsumexp_and_its_gradient_the_softmax() {
    let rows = [[1.0f32, 2.0, -3.0], [50.0, 49.0, 48.5]];
    let x = Var::from_tensor(&Tensor::new(&rows, &Device::Cpu).expect("x")).expect("var");
    for temp in [1.0f64, 0.5, 3.0] {
        let y = soft_max(x.as_tensor(), temp).expect("soft max");
        let got = vec1(&y);
        let grad = vec1(
            y.sum_all()
                .and_then(|s| s.backward())
                .expect("backward")
                .get(x.as_tensor())
                .expect("gradient"),
        );
        for (r, row) in rows.iter().enumerate() {
            let e: Vec<f64> = row.iter().map(|v| (f64::from(*v) / temp).exp()).collect();
            let sum: f64 = e.iter().sum();
            let want = temp * sum.ln();
            assert!(
                (f64::from(got[r]) - want).abs() < 1e-4,
                "{} vs {want}",
                got[r]
            );
            for (j, ej) in e.iter().enumerate() {
                let g = f64::from(grad[r * 3 + j]);
                assert!((g - ej / sum).abs() < 1e-5, "row {r} col {j}: {g}");
            }
        }
    }
}

/// The sample's log density is the normal's at `u` minus `log(1 − tanh(u)²)`, summed over the
/// action's dimensions, with the log-std scaled, shifted and clamped as CORL does.
#[test]
fn tanh_gaussian_log_prob_is_the_transformed_density() {
    let dev = Device::Cpu;
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let scalar = |v: f32| Var::from_tensor(&Tensor::new(&[v], &dev).expect("t")).expect("var");
    let actor = TanhGaussianActor {
        net: Mlp::new(&mut rng, &[3, 8, 4], &dev).expect("net"),
        log_std_multiplier: scalar(1.5),
        log_std_offset: scalar(-0.5),
        max_action: 2.0,
        act_dim: 2,
    };
    let obs = Tensor::new(&[[0.2f32, -1.0, 0.5], [1.5, 0.3, -0.7]], &dev).expect("obs");
    let eps = Tensor::new(&[[0.3f32, -1.2], [2.0, 0.1]], &dev).expect("eps");
    let (act, log_p) = actor.sample(&obs, &eps).expect("sample");
    let (act, log_p) = (vec1(&act), vec1(&log_p));
    let out = vec1(&actor.net.forward(&obs).expect("forward"));
    let eps = [[0.3f64, -1.2], [2.0, 0.1]];
    for b in 0..2 {
        let mut want = 0f64;
        for j in 0..2 {
            let mean = f64::from(out[b * 4 + j]);
            let log_std = (1.5 * f64::from(out[b * 4 + 2 + j]) - 0.5).clamp(-20.0, 2.0);
            let u = mean + log_std.exp() * eps[b][j];
            let z = (u - mean) / log_std.exp();
            want += -0.5 * z * z
                - log_std
                - 0.5 * (2.0 * std::f64::consts::PI).ln()
                - (1.0 - u.tanh().powi(2)).ln();
            let a = 2.0 * u.tanh();
            assert!((f64::from(act[b * 2 + j]) - a).abs() < 1e-5);
        }
        assert!(
            (f64::from(log_p[b]) - want).abs() < 1e-4,
            "{} vs {want}",
            log_p[b]
        );
    }
    // The artifact's net gives the mean alone: max_action · tanh(mean) is the deterministic act.
    let det = vec1(&actor.act(&obs).expect("act"));
    let mean_net = actor.mean_net().expect("mean net");
    let from_mean =
        vec1(&(mean_net.forward(&obs).expect("f").tanh().expect("tanh") * 2.0).expect("s"));
    assert_eq!(det, from_mean);
}

#[test]
fn orthogonal_init_gives_orthonormal_rows_or_columns_times_the_gain() {
    let dev = Device::Cpu;
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for (fan_in, out) in [(6usize, 4usize), (4, 6), (5, 5)] {
        let l = Dense::orthogonal(&mut rng, fan_in, out, 2.0, &dev).expect("dense");
        let w = l.w.as_tensor().to_vec2::<f32>().expect("w");
        // The shorter side's vectors are orthogonal with norm `gain`.
        let (n, dot): (usize, Box<dyn Fn(usize, usize) -> f64>) = if out <= fan_in {
            (
                out,
                Box::new(|a, b| (0..fan_in).map(|i| f64::from(w[a][i] * w[b][i])).sum()),
            )
        } else {
            (
                fan_in,
                Box::new(|a, b| (0..out).map(|o| f64::from(w[o][a] * w[o][b])).sum()),
            )
        };
        for a in 0..n {
            for b in 0..n {
                let want = if a == b { 4.0 } else { 0.0 };
                assert!((dot(a, b) - want).abs() < 1e-4, "{fan_in}x{out} ({a},{b})");
            }
        }
        assert!(vec1(l.b.as_tensor()).iter().all(|b| *b == 0.0));
    }
}

/// A one-state bandit (discount 0) whose data holds two actions: +0.6 paid 1, −0.6 paid 0.
/// CQL's critic must rank the data's actions by their reward and hold actions the data never
/// took below the good one, and the policy must take the paid action.
#[test]
fn cql_takes_the_paid_data_action_and_holds_unseen_actions_down() {
    let n = 200;
    let t = Transitions {
        obs_dim: 1,
        act_dim: 1,
        obs: vec![1.0; n],
        act: (0..n)
            .map(|i| if i % 2 == 0 { 0.6 } else { -0.6 })
            .collect(),
        rew: (0..n).map(|i| if i % 2 == 0 { 1.0 } else { 0.0 }).collect(),
        next_obs: vec![1.0; n],
        done: vec![1.0; n],
        longest_episode: 1,
        images: None,
    };
    let h = Hyper {
        hidden: vec![32, 32],
        batch_size: 64,
        actor_lr: 1e-3,
        critic_lr: 1e-3,
        cql_alpha: 1.0,
        normalize_states: false,
        normalize_reward: Some(false),
        ..Hyper::default()
    };
    let mut cql = Cql::new(1, 1, 1.0, &h, 4, &Device::Cpu).expect("cql");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut b = Batch::default();
    let mut gaps = Vec::new();
    for _ in 0..600 {
        t.sample_into(&mut rng, h.batch_size, &mut b);
        gaps.push(cql.train_step(&b).expect("step").cql_gap);
    }
    let q = |a: f32| {
        let obs = Tensor::new(&[[1.0f32]], &Device::Cpu).expect("obs");
        let act = Tensor::new(&[[a]], &Device::Cpu).expect("act");
        vec1(&cql.q1(&obs, &act).expect("q"))[0]
    };
    let (good, bad) = (q(0.6), q(-0.6));
    assert!(good > bad + 0.5, "Q(+0.6) {good}, Q(-0.6) {bad}");
    for unseen in [-1.0f32, -0.2, 0.1, 1.0] {
        assert!(
            q(unseen) < good,
            "Q({unseen}) {} >= Q(+0.6) {good}",
            q(unseen)
        );
    }
    let obs = Tensor::new(&[[1.0f32]], &Device::Cpu).expect("obs");
    let pi = vec1(&cql.actor.act(&obs).expect("act"))[0];
    assert!((pi - 0.6).abs() < 0.25, "policy action {pi}");
    // The conservative gap shrinks as the critic learns where the data is.
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    assert!(
        mean(&gaps[500..]) < mean(&gaps[..50]),
        "gaps did not shrink"
    );
    assert!(cql.alpha().expect("alpha") > 0.0);
}
