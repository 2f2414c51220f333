//! Gradient steps per second of the algorithms on synthetic transitions, the Rust side of
//! `scripts/bench_policy_pytorch.py` (`unirlhf policy bench`).

use std::time::Instant;

use candle_core::Device;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::conv::ImageInput;
use super::data::{Batch, ImageSteps, Transitions};
use super::run::Learner;
use super::{Algo, Hyper, Result};

/// `n` random transitions: normal observations and rewards, uniform actions, 1% terminals.
pub fn synthetic(n: usize, obs_dim: usize, act_dim: usize, seed: u64) -> Transitions {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut normal = |k: usize| -> Vec<f32> {
        (0..k)
            .map(|_| rand_distr::Distribution::<f32>::sample(&rand_distr::StandardNormal, &mut rng))
            .collect()
    };
    let obs = normal(n * obs_dim);
    let next_obs = normal(n * obs_dim);
    let rew = normal(n);
    let mut rng = ChaCha8Rng::seed_from_u64(seed + 1);
    Transitions {
        obs_dim,
        act_dim,
        obs,
        act: (0..n * act_dim).map(|_| rng.gen_range(-1.0..1.0)).collect(),
        rew,
        next_obs,
        done: (0..n)
            .map(|_| if rng.gen_bool(0.01) { 1.0 } else { 0.0 })
            .collect(),
        longest_episode: 1000,
        images: None,
    }
}

/// `n` steps of random frames of `image`'s shape, random action numbers below `n_actions`.
pub fn synthetic_images(
    n: usize,
    image: &ImageInput,
    n_actions: usize,
    seed: u64,
) -> Result<Transitions> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let chw = (0..n * image.pixels()).map(|_| rng.r#gen::<u8>()).collect();
    let act: Vec<f32> = (0..n).map(|_| rng.gen_range(0..n_actions) as f32).collect();
    let rew: Vec<f32> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let terminals: Vec<bool> = (0..n).map(|_| rng.gen_bool(0.01)).collect();
    let img = ImageSteps {
        channels: image.channels,
        height: image.height,
        width: image.width,
        chw,
        steps: Vec::new(),
    };
    Transitions::from_images(img, &act, 1, &terminals, &vec![false; n], &rew)
}

/// Steps per second of `algo` over `steps` timed steps after `warmup` untimed ones.
pub fn steps_per_s(
    algo: Algo,
    t: &Transitions,
    image: Option<&ImageInput>,
    hyper: &Hyper,
    warmup: usize,
    steps: usize,
    dev: &Device,
) -> Result<f64> {
    let total = warmup + steps;
    // A discrete learner gets as many actions as the continuous ones have dimensions (image
    // transitions hold action numbers already).
    let width = if image.is_some() {
        t.act.iter().fold(1f32, |m, &a| m.max(a)) as usize + 1
    } else if algo.is_discrete() {
        t.act_dim.max(2)
    } else {
        t.act_dim
    };
    let discrete = (algo.is_discrete() && image.is_none()).then(|| as_discrete(t, width));
    let t = discrete.as_ref().unwrap_or(t);
    let mut learner = Learner::new(algo, t.obs_dim, image, width, 1.0, hyper, total, 0, dev)?;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut b = Batch::default();
    let mut started = Instant::now();
    for i in 0..total {
        if i == warmup {
            started = Instant::now();
        }
        t.sample_into(&mut rng, hyper.batch_size, &mut b);
        learner.step(&b, i)?;
    }
    Ok(steps as f64 / started.elapsed().as_secs_f64().max(1e-9))
}

/// The transitions with one of `n` action numbers per step in place of each action (its first
/// number's place in [−1, 1] cut into `n` bins), for discrete learners.
fn as_discrete(t: &Transitions, n: usize) -> Transitions {
    let act = t
        .act
        .chunks_exact(t.act_dim.max(1))
        .map(|a| {
            ((a[0] + 1.0) * 0.5 * n as f32)
                .floor()
                .clamp(0.0, (n - 1) as f32)
        })
        .collect();
    Transitions {
        act_dim: 1,
        act,
        ..t.clone()
    }
}
