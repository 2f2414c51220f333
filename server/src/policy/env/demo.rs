//! The built-in demo environment (the point mass of [`crate::dataset::demo`]) in this process:
//! episodes of [`demo::EPISODE_LEN`] steps from a seeded start, reward minus the distance to
//! the goal. Its score references are the returns of the demo data's own random and expert
//! behaviour policies over fixed seeds, so 0 is "wanders at random" and 100 "the PD expert".

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{Env, EnvSpec, StepOut};
use crate::dataset::demo::{self, PointMass, Policy};
use crate::policy::{PolicyError, Result};

pub struct DemoEnv {
    spec: EnvSpec,
    state: Option<PointMass>,
    t: usize,
}

/// Episodes each reference policy is averaged over.
const REFERENCE_EPISODES: u64 = 50;

/// Mean return of a behaviour policy of the demo data over the reference seeds.
fn reference_return(policy: Policy) -> f64 {
    let mut total = 0f64;
    for seed in 0..REFERENCE_EPISODES {
        let mut rng = ChaCha8Rng::seed_from_u64(1_000_000 + seed);
        let mut s = PointMass::reset(&mut rng);
        let mut wander = [0f32; 2];
        for _ in 0..demo::EPISODE_LEN {
            let a = policy.act(&s, &mut rng, &mut wander);
            total += f64::from(s.step([a[0].clamp(-1.0, 1.0), a[1].clamp(-1.0, 1.0)]));
        }
    }
    total / REFERENCE_EPISODES as f64
}

impl DemoEnv {
    pub fn new() -> Self {
        DemoEnv {
            spec: EnvSpec {
                name: "demo".into(),
                obs_dim: demo::OBS_DIM,
                act_dim: demo::ACT_DIM,
                act_low: vec![-1.0; demo::ACT_DIM],
                act_high: vec![1.0; demo::ACT_DIM],
                max_episode_steps: demo::EPISODE_LEN,
                discrete: false,
                image: None,
                family: None,
                ref_min: Some(reference_return(Policy::Random)),
                ref_max: Some(reference_return(Policy::Expert)),
            },
            state: None,
            t: 0,
        }
    }
}

impl Default for DemoEnv {
    fn default() -> Self {
        Self::new()
    }
}

impl Env for DemoEnv {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, seed: u64) -> Result<Vec<f32>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let s = PointMass::reset(&mut rng);
        self.t = 0;
        let obs = s.observation().to_vec();
        self.state = Some(s);
        Ok(obs)
    }

    fn step(&mut self, action: &[f32]) -> Result<StepOut> {
        let (Some(s), [a0, a1]) = (self.state.as_mut(), action) else {
            return Err(PolicyError::Env {
                env: "demo".into(),
                reason: if self.state.is_none() {
                    "step before reset".into()
                } else {
                    format!("{} action numbers, the demo takes 2", action.len())
                },
            });
        };
        let reward = f64::from(s.step([*a0, *a1]));
        self.t += 1;
        Ok(StepOut {
            obs: s.observation().to_vec(),
            reward,
            terminated: false,
            truncated: self.t >= demo::EPISODE_LEN,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::env::evaluate;

    #[test]
    fn expert_scores_100_and_random_0_by_construction() {
        let mut env = DemoEnv::new();
        let (lo, hi) = env.spec().references().expect("references");
        assert!(hi > lo + 10.0, "expert {hi} vs random {lo}");
        // The PD expert on other seeds lands near 100; doing nothing well below.
        let expert = evaluate(&mut env, 10, 7, |o: &[f32]| {
            Ok(vec![
                3.0 * (o[4] - o[0]) - 0.8 * o[2],
                3.0 * (o[5] - o[1]) - 0.8 * o[3],
            ])
        })
        .expect("expert");
        let idle = evaluate(&mut env, 10, 7, |_: &[f32]| Ok(vec![0.0, 0.0])).expect("idle");
        let (e, i) = (expert.normalized.expect("n"), idle.normalized.expect("n"));
        assert!((80.0..120.0).contains(&e), "expert {e}");
        assert!(i < e - 30.0, "idle {i} vs expert {e}");
        assert_eq!(expert.returns.len(), 10);
    }
}
