//! The built-in demo environment, so a first run works with no download: a planar point mass
//! (position, velocity, damped force control) that should reach and hold a goal. The demo
//! dataset mixes policies of different quality (expert, sluggish, noisy, random), so comparing
//! segments is meaningful, and its ground-truth reward (minus the distance to the goal) lets a
//! script teacher and reward-model reports check themselves.

use super::{Observations, RawDataset};
use app::wire::RenderHint;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub const OBS_DIM: usize = 6;
pub const ACT_DIM: usize = 2;
pub const DOMAIN: &str = "demo";
pub const ENV: &str = "pointmass";
/// Episodes of the built-in demo dataset, and their length (the demo environment truncates
/// episodes there too).
pub const EPISODES: usize = 40;
pub const EPISODE_LEN: usize = 100;
const DT: f32 = 0.1;
const FORCE: f32 = 2.0;
const DAMPING: f32 = 1.0;

/// State of the point mass; observation = `[x, y, vx, vy, goal_x, goal_y]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMass {
    pub pos: [f32; 2],
    pub vel: [f32; 2],
    pub goal: [f32; 2],
}

impl PointMass {
    pub fn reset(rng: &mut impl Rng) -> Self {
        let mut u = || rng.gen_range(-0.9f32..0.9);
        PointMass {
            pos: [u(), u()],
            vel: [0.0, 0.0],
            goal: [u(), u()],
        }
    }

    pub fn observation(&self) -> [f32; OBS_DIM] {
        [
            self.pos[0],
            self.pos[1],
            self.vel[0],
            self.vel[1],
            self.goal[0],
            self.goal[1],
        ]
    }

    pub fn distance(&self) -> f32 {
        ((self.pos[0] - self.goal[0]).powi(2) + (self.pos[1] - self.goal[1]).powi(2)).sqrt()
    }

    /// Applies a force (clipped to [-1, 1] per axis); walls at ±1 stop the mass.
    /// Returns the reward of the transition: minus the distance to the goal afterwards.
    pub fn step(&mut self, action: [f32; 2]) -> f32 {
        for (i, a) in action.iter().enumerate() {
            let a = a.clamp(-1.0, 1.0);
            self.vel[i] += DT * (FORCE * a - DAMPING * self.vel[i]);
            self.pos[i] += DT * self.vel[i];
            if self.pos[i].abs() > 1.0 {
                self.pos[i] = self.pos[i].clamp(-1.0, 1.0);
                self.vel[i] = 0.0;
            }
        }
        -self.distance()
    }
}

/// The behaviour policies the dataset mixes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Policy {
    /// PD controller towards the goal.
    Expert,
    /// PD controller with a weak gain: gets there, slowly.
    Sluggish,
    /// Expert plus large Gaussian-ish noise.
    Noisy,
    /// Smoothly wandering random forces.
    Random,
}

impl Policy {
    pub fn act(self, s: &PointMass, rng: &mut impl Rng, wander: &mut [f32; 2]) -> [f32; 2] {
        let pd = |gain: f32| {
            [
                gain * (s.goal[0] - s.pos[0]) - 0.8 * s.vel[0],
                gain * (s.goal[1] - s.pos[1]) - 0.8 * s.vel[1],
            ]
        };
        match self {
            Policy::Expert => pd(3.0),
            Policy::Sluggish => pd(0.6),
            Policy::Noisy => {
                let a = pd(3.0);
                [
                    a[0] + rng.gen_range(-1.2f32..1.2),
                    a[1] + rng.gen_range(-1.2f32..1.2),
                ]
            }
            Policy::Random => {
                for w in wander.iter_mut() {
                    *w = (0.8 * *w + rng.gen_range(-0.5f32..0.5)).clamp(-1.0, 1.0);
                }
                *wander
            }
        }
    }
}

/// Generates `episodes` episodes of `episode_len` steps (ending by timeout), cycling through
/// the policies. Deterministic for a seed.
pub fn generate(episodes: usize, episode_len: usize, seed: u64) -> RawDataset {
    const POLICIES: [Policy; 4] = [
        Policy::Expert,
        Policy::Noisy,
        Policy::Sluggish,
        Policy::Random,
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = episodes * episode_len;
    let mut obs = Vec::with_capacity(n * OBS_DIM);
    let mut actions = Vec::with_capacity(n * ACT_DIM);
    let mut rewards = Vec::with_capacity(n);
    let mut qpos = Vec::with_capacity(n * 2);
    let mut qvel = Vec::with_capacity(n * 2);
    let mut timeouts = Vec::with_capacity(n);
    let mut finals = Vec::with_capacity(episodes * OBS_DIM);
    for e in 0..episodes {
        let policy = POLICIES[e % POLICIES.len()];
        let mut s = PointMass::reset(&mut rng);
        let mut wander = [0.0f32; 2];
        for t in 0..episode_len {
            obs.extend_from_slice(&s.observation());
            qpos.extend_from_slice(&s.pos);
            qvel.extend_from_slice(&s.vel);
            let a = policy.act(&s, &mut rng, &mut wander);
            let a = [a[0].clamp(-1.0, 1.0), a[1].clamp(-1.0, 1.0)];
            actions.extend_from_slice(&a);
            rewards.push(s.step(a));
            timeouts.push(t + 1 == episode_len);
        }
        // The observation after the last step, which a Minari export writes as the T+1-th.
        finals.extend_from_slice(&s.observation());
    }
    RawDataset {
        num_steps: n,
        observations: Observations::Vector {
            data: obs,
            dim: OBS_DIM,
        },
        actions,
        act_dim: ACT_DIM,
        rewards,
        terminals: vec![false; n],
        timeouts,
        qpos: Some(qpos),
        qpos_dim: 2,
        qvel: Some(qvel),
        qvel_dim: 2,
        frame_stack: None,
        frames: None,
        obs_keys: Vec::new(),
        final_obs: (episode_len > 0).then_some(Observations::Vector {
            data: finals,
            dim: OBS_DIM,
        }),
        warnings: vec![],
    }
}

/// What the CLI's `--dataset` takes for the built-in demo data (the store's demo dataset,
/// without a store or a file): a first run needs no download.
pub const BUILTIN_KEY: &str = "demo";

/// The built-in demo data when `key` asks for it and no file of that name exists.
pub fn builtin(key: &str) -> Option<RawDataset> {
    (key == BUILTIN_KEY && !std::path::Path::new(key).exists())
        .then(|| generate(EPISODES, EPISODE_LEN, 0))
}

pub fn render_hint() -> RenderHint {
    RenderHint::Point2d {
        x: 0,
        y: 1,
        goal: Some([4, 5]),
        bounds: [-1.0, -1.0, 1.0, 1.0],
    }
}

pub const INSTRUCTIONS: &str = "\
## Task: reach the goal

A small **dot** (the agent) moves in a square arena and should get to the **ring** (the goal) \
quickly and then stay there.

Watch both clips, then choose:

* **Left is better** (key `←` or `1`, or swipe left) when the left dot gets closer to its goal \
  faster and stays there,
* **Right is better** (key `→` or `3`, or swipe right) for the right one,
* **Equal** (key `↓`, `2` or space, or swipe down) when you cannot tell them apart.

Judge only how close the dot is to *its own* goal over the clip, not how far it travels.
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_and_shaped() {
        let a = generate(8, 50, 7);
        let b = generate(8, 50, 7);
        assert_eq!(a.rewards, b.rewards);
        assert_eq!(a.num_steps, 400);
        assert_eq!(a.actions.len(), 800);
        assert_eq!(a.timeouts.iter().filter(|&&t| t).count(), 8);
        assert!(a.rewards.iter().all(|r| r.is_finite() && *r <= 0.0));
        // One observation after each episode's last step, where the step moved the mass to.
        let Some(Observations::Vector { data, dim }) = &a.final_obs else {
            panic!("final observations")
        };
        let Observations::Vector { data: obs, .. } = &a.observations else {
            panic!("vectors")
        };
        assert_eq!(data.len(), 8 * dim);
        let last = &obs[49 * dim..50 * dim];
        assert_ne!(&data[..*dim], last, "a step later");
        assert_eq!(data[4..6], last[4..6], "the same goal");
    }

    #[test]
    fn expert_beats_random() {
        let d = generate(40, 100, 1);
        let ret = |e: usize| -> f32 { d.rewards[e * 100..(e + 1) * 100].iter().sum() };
        let mean = |k: usize| (0..10).map(|i| ret(i * 4 + k)).sum::<f32>() / 10.0;
        // Expert, noisy, sluggish, random: the expert must be clearly the best and random the worst.
        assert!(mean(0) > mean(1), "expert {} noisy {}", mean(0), mean(1));
        assert!(
            mean(0) > mean(3) + 20.0,
            "expert {} random {}",
            mean(0),
            mean(3)
        );
    }
}
