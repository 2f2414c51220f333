//! Transitions as D4RL's `qlearning_dataset(env)` builds them (the default
//! `terminate_on_end=False`): raw steps `0 .. N-1` with the next step's observation, skipping
//! every step whose `timeouts` flag is set (its successor starts another episode) and the last
//! step (it has no successor); `done` is the step's `terminals` flag. This is the index space of
//! [`crate::dataset::qlearning::QIndex`], so rewards read from a relabeled file line up.

use rand::Rng;

use super::{Result, data_err};
use crate::dataset::source::{FrameStack, Observations, RawDataset, hwc_to_chw, restack};

/// Flat transition arrays, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Transitions {
    pub obs_dim: usize,
    pub act_dim: usize,
    pub obs: Vec<f32>,
    pub act: Vec<f32>,
    pub rew: Vec<f32>,
    pub next_obs: Vec<f32>,
    pub done: Vec<f32>,
    /// Raw steps of the longest episode (ended by a terminal, a timeout or the data's end):
    /// the `max_episode_steps` of reward scaling when the environment does not say.
    pub longest_episode: usize,
    /// Image observations: `obs` and `next_obs` are then empty and the pixels live here once
    /// per raw step (a transition's next observation is the step after it), so a million
    /// Atari steps hold one copy of their frames, as bytes; `obs_dim` is the pixel count.
    pub images: Option<ImageSteps>,
}

/// The pixels of image transitions.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageSteps {
    pub channels: usize,
    pub height: usize,
    pub width: usize,
    /// Every raw step's image `[C, H, W]`, row-major, frame stacks rebuilt as channels.
    pub chw: Vec<u8>,
    /// Each transition's raw step.
    pub steps: Vec<u32>,
}

impl ImageSteps {
    /// From a dataset's frames `[N, H, W, C]` (`shape` = `[H, W, C]`); with a frame stack, the
    /// frames are each step's newest and the stacks are rebuilt as the channels.
    pub fn of_frames(frames: &[u8], shape: [usize; 3], stack: Option<&FrameStack>) -> Self {
        let [height, width, channels] = shape;
        let (chw, channels) = match (stack, channels) {
            // Already channels first: the K frames of each stack.
            (Some(stack), 1) => (restack(frames, height * width, stack), stack.depth),
            _ => (hwc_to_chw(frames, height, width, channels), channels),
        };
        ImageSteps {
            channels,
            height,
            width,
            chw,
            steps: Vec::new(),
        }
    }
}

/// A dataset's per-step arrays, borrowed.
#[derive(Clone, Copy)]
pub struct Steps<'a> {
    pub obs: &'a [f32],
    pub obs_dim: usize,
    pub actions: &'a [f32],
    pub act_dim: usize,
    pub terminals: &'a [bool],
    pub timeouts: &'a [bool],
}

/// One minibatch, row-major, as the algorithms take it.
#[derive(Clone, Debug, Default)]
pub struct Batch {
    pub size: usize,
    pub obs: Vec<f32>,
    pub act: Vec<f32>,
    pub rew: Vec<f32>,
    pub next_obs: Vec<f32>,
    pub done: Vec<f32>,
}

/// Observation standardization: `(obs - mean) / std`, std with CORL's `eps = 1e-3` added.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ObsNorm {
    pub mean: Vec<f32>,
    pub std: Vec<f32>,
}

impl ObsNorm {
    pub fn identity(dim: usize) -> Self {
        ObsNorm {
            mean: vec![0.0; dim],
            std: vec![1.0; dim],
        }
    }

    /// From the dataset's observations (all raw steps, as CORL's `compute_mean_std` takes the
    /// `qlearning_dataset` observations; the dropped steps change it little).
    pub fn of(obs: &[f32], dim: usize) -> Self {
        let n = (obs.len() / dim.max(1)).max(1) as f64;
        let mut mean = vec![0f64; dim];
        for row in obs.chunks_exact(dim) {
            for (m, &x) in mean.iter_mut().zip(row) {
                *m += f64::from(x);
            }
        }
        mean.iter_mut().for_each(|m| *m /= n);
        let mut var = vec![0f64; dim];
        for row in obs.chunks_exact(dim) {
            for ((v, &x), m) in var.iter_mut().zip(row).zip(&mean) {
                *v += (f64::from(x) - m).powi(2);
            }
        }
        ObsNorm {
            mean: mean.iter().map(|&m| m as f32).collect(),
            std: var
                .iter()
                .map(|&v| ((v / n).sqrt() + 1e-3) as f32)
                .collect(),
        }
    }

    pub fn apply(&self, obs: &mut [f32]) {
        let dim = self.mean.len();
        if dim == 0 {
            // No standardization (image policies).
            return;
        }
        for row in obs.chunks_exact_mut(dim) {
            for ((x, m), s) in row.iter_mut().zip(&self.mean).zip(&self.std) {
                *x = (*x - m) / s;
            }
        }
    }
}

impl Transitions {
    /// From a dataset with vector observations and one reward per raw step (the file's own,
    /// a relabeled array or a reward model's predictions).
    pub fn from_raw(d: &RawDataset, rewards: &[f32]) -> Result<Self> {
        let (data, dim) = match &d.observations {
            Observations::Vector { data, dim } => (data, *dim),
            Observations::Image {
                data,
                height,
                width,
                channels,
            } => {
                let img = ImageSteps::of_frames(
                    data,
                    [*height, *width, *channels],
                    d.frame_stack.as_ref(),
                );
                return Self::from_images(
                    img,
                    &d.actions,
                    d.act_dim,
                    &d.terminals,
                    &d.timeouts,
                    rewards,
                );
            }
        };
        Self::from_parts(
            Steps {
                obs: data,
                obs_dim: dim,
                actions: &d.actions,
                act_dim: d.act_dim,
                terminals: &d.terminals,
                timeouts: &d.timeouts,
            },
            rewards,
        )
    }

    /// From a dataset's per-step arrays (a file's or the store's).
    pub fn from_parts(s: Steps, rewards: &[f32]) -> Result<Self> {
        let (data, dim, act_dim) = (s.obs, s.obs_dim, s.act_dim);
        let n = s.terminals.len();
        if dim == 0 || data.len() != n * dim || s.timeouts.len() != n {
            return Err(data_err(format!(
                "observations of {} numbers and {} timeouts for {n} steps of {dim} numbers",
                data.len(),
                s.timeouts.len()
            )));
        }
        if rewards.len() != n {
            return Err(data_err(format!(
                "{} rewards for {n} steps: the rewards must come from this dataset",
                rewards.len()
            )));
        }
        if act_dim == 0 || s.actions.len() != n * act_dim {
            return Err(data_err("the dataset has no actions for its steps"));
        }
        let mut t = Transitions {
            obs_dim: dim,
            act_dim,
            obs: Vec::with_capacity(n * dim),
            act: Vec::with_capacity(n * act_dim),
            rew: Vec::with_capacity(n),
            next_obs: Vec::with_capacity(n * dim),
            done: Vec::with_capacity(n),
            longest_episode: longest_episode(s.terminals, s.timeouts),
            images: None,
        };
        for i in kept_steps(s.timeouts) {
            t.obs.extend_from_slice(&data[i * dim..(i + 1) * dim]);
            t.next_obs
                .extend_from_slice(&data[(i + 1) * dim..(i + 2) * dim]);
            t.push(i, s.actions, s.terminals, rewards);
        }
        if t.rew.is_empty() {
            return Err(data_err(
                "the dataset has no transitions (fewer than 2 steps)",
            ));
        }
        if let Some(i) = t
            .rew
            .iter()
            .chain(&t.obs)
            .chain(&t.act)
            .position(|x| !x.is_finite())
        {
            return Err(data_err(format!(
                "a reward, observation or action is not finite (value {i} of the transitions)"
            )));
        }
        Ok(t)
    }

    /// From image steps (`img.steps` is filled here) with their per-step arrays.
    pub fn from_images(
        mut img: ImageSteps,
        actions: &[f32],
        act_dim: usize,
        terminals: &[bool],
        timeouts: &[bool],
        rewards: &[f32],
    ) -> Result<Self> {
        let n = terminals.len();
        let dim = img.channels * img.height * img.width;
        if dim == 0 || img.chw.len() != n * dim || timeouts.len() != n {
            return Err(data_err(format!(
                "images of {} bytes and {} timeouts for {n} steps of {}x{}x{}",
                img.chw.len(),
                timeouts.len(),
                img.channels,
                img.height,
                img.width
            )));
        }
        if rewards.len() != n {
            return Err(data_err(format!(
                "{} rewards for {n} steps: the rewards must come from this dataset",
                rewards.len()
            )));
        }
        if act_dim == 0 || actions.len() != n * act_dim {
            return Err(data_err("the dataset has no actions for its steps"));
        }
        if n > u32::MAX as usize {
            return Err(data_err("more than 4 billion image steps"));
        }
        let mut t = Transitions {
            obs_dim: dim,
            act_dim,
            obs: Vec::new(),
            act: Vec::with_capacity(n * act_dim),
            rew: Vec::with_capacity(n),
            next_obs: Vec::new(),
            done: Vec::with_capacity(n),
            longest_episode: longest_episode(terminals, timeouts),
            images: None,
        };
        img.steps.clear();
        for i in kept_steps(timeouts) {
            img.steps.push(i as u32);
            t.push(i, actions, terminals, rewards);
        }
        if t.rew.is_empty() {
            return Err(data_err(
                "the dataset has no transitions (fewer than 2 steps)",
            ));
        }
        if let Some(i) = t.rew.iter().chain(&t.act).position(|x| !x.is_finite()) {
            return Err(data_err(format!(
                "a reward or action is not finite (value {i} of the transitions)"
            )));
        }
        t.images = Some(img);
        Ok(t)
    }

    /// From a store dataset's decoded image steps (`shape` = `[H, W, C]` of its frames).
    pub fn from_stored_images(
        s: &crate::dataset::blocks::Steps,
        shape: [usize; 3],
        stack: Option<&FrameStack>,
        act_dim: usize,
        rewards: &[f32],
    ) -> Result<Self> {
        let img = ImageSteps::of_frames(&s.frames, shape, stack);
        Self::from_images(img, &s.actions, act_dim, &s.terminals, &s.timeouts, rewards)
    }

    /// Appends raw step `i`'s action, reward and terminal flag.
    fn push(&mut self, i: usize, actions: &[f32], terminals: &[bool], rewards: &[f32]) {
        let ad = self.act_dim;
        self.act.extend_from_slice(&actions[i * ad..(i + 1) * ad]);
        self.rew.push(rewards[i]);
        self.done.push(if terminals[i] { 1.0 } else { 0.0 });
    }

    pub fn len(&self) -> usize {
        self.rew.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rew.is_empty()
    }

    /// The largest absolute action, which the actor's `tanh` is scaled to (1 for D4RL).
    pub fn max_action(&self) -> f32 {
        let m = self.act.iter().fold(0f32, |m, a| m.max(a.abs()));
        if m > 0.0 { m.max(1e-3) } else { 1.0 }
    }

    /// Standardizes observations and next observations in place.
    pub fn normalize_states(&mut self, norm: &ObsNorm) {
        norm.apply(&mut self.obs);
        norm.apply(&mut self.next_obs);
    }

    /// CORL's `modify_reward` for locomotion: rewards times `max_episode_steps / (max - min)`
    /// of the episode returns, where episodes end at a terminal or after `max_episode_steps`
    /// transitions (CORL's `return_range`). Returns the factor.
    pub fn scale_rewards(&mut self, max_episode_steps: usize) -> f32 {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut ret, mut len) = (0f64, 0usize);
        for (r, d) in self.rew.iter().zip(&self.done) {
            ret += f64::from(*r);
            len += 1;
            if *d > 0.5 || len >= max_episode_steps {
                lo = lo.min(ret);
                hi = hi.max(ret);
                ret = 0.0;
                len = 0;
            }
        }
        if len > 0 {
            lo = lo.min(ret);
            hi = hi.max(ret);
        }
        let range = hi - lo;
        let factor = if range > 1e-9 {
            (max_episode_steps as f64 / range) as f32
        } else {
            1.0
        };
        self.rew.iter_mut().for_each(|r| *r *= factor);
        factor
    }

    /// Rewards become `reward · scale + bias` (CORL `cql.py`'s `reward_scale` and
    /// `reward_bias`, after the return-range normalization).
    pub fn shift_rewards(&mut self, scale: f32, bias: f32) {
        if (scale, bias) != (1.0, 0.0) {
            self.rew.iter_mut().for_each(|r| *r = *r * scale + bias);
        }
    }

    /// A minibatch of `size` transitions drawn uniformly with replacement (as CORL's
    /// `ReplayBuffer.sample`), into `b`'s buffers.
    pub fn sample_into(&self, rng: &mut impl Rng, size: usize, b: &mut Batch) {
        let (od, ad) = (self.obs_dim, self.act_dim);
        b.size = size;
        for v in [
            &mut b.obs,
            &mut b.act,
            &mut b.rew,
            &mut b.next_obs,
            &mut b.done,
        ] {
            v.clear();
        }
        for _ in 0..size {
            let i = rng.gen_range(0..self.len());
            if let Some(img) = &self.images {
                // Pixels as their byte values: the Q-network's trunk scales them.
                let step = img.steps[i] as usize;
                let px = |j: usize| img.chw[j * od..(j + 1) * od].iter().map(|&p| f32::from(p));
                b.obs.extend(px(step));
                b.next_obs.extend(px(step + 1));
            } else {
                b.obs.extend_from_slice(&self.obs[i * od..(i + 1) * od]);
                b.next_obs
                    .extend_from_slice(&self.next_obs[i * od..(i + 1) * od]);
            }
            b.act.extend_from_slice(&self.act[i * ad..(i + 1) * ad]);
            b.rew.push(self.rew[i]);
            b.done.push(self.done[i]);
        }
    }
}

/// Raw steps of the longest episode, ended by a terminal, a timeout or the data's end.
fn longest_episode(terminals: &[bool], timeouts: &[bool]) -> usize {
    let n = terminals.len();
    let (mut longest, mut run) = (0, 0);
    for i in 0..n {
        run += 1;
        if terminals[i] || timeouts[i] || i + 1 == n {
            longest = longest.max(run);
            run = 0;
        }
    }
    longest
}

/// The raw steps that make transitions: all but the last and those with a timeout.
fn kept_steps(timeouts: &[bool]) -> impl Iterator<Item = usize> + '_ {
    (0..timeouts.len().saturating_sub(1)).filter(|&i| !timeouts[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::demo;

    #[test]
    fn transitions_follow_qlearning_dataset() {
        // 2 episodes of 3 steps ending in timeouts; a terminal inside the second.
        let mut d = demo::generate(2, 3, 1);
        d.terminals[4] = true;
        let rewards: Vec<f32> = (0..6).map(|i| i as f32).collect();
        let t = Transitions::from_raw(&d, &rewards).expect("transitions");
        // Step 2 is a timeout, step 5 the last: kept 0, 1, 3, 4.
        assert_eq!(t.rew, vec![0.0, 1.0, 3.0, 4.0]);
        assert_eq!(t.done, vec![0.0, 0.0, 0.0, 1.0]);
        let Observations::Vector { data, dim } = &d.observations else {
            unreachable!()
        };
        assert_eq!(&t.next_obs[..*dim], &data[*dim..2 * dim]);
        assert_eq!(&t.obs[2 * dim..3 * dim], &data[3 * dim..4 * dim]);
        assert_eq!(&t.next_obs[3 * dim..], &data[5 * dim..6 * dim]);
        assert_eq!(&t.act[..2], &d.actions[..2]);
        assert_eq!(t.longest_episode, 3);
        let wrong = Transitions::from_raw(&d, &rewards[..5]).expect_err("length");
        assert!(
            wrong.to_string().contains("5 rewards for 6 steps"),
            "{wrong}"
        );
    }

    #[test]
    fn reward_scale_is_corls_return_range() {
        let mut t = Transitions {
            obs_dim: 1,
            act_dim: 1,
            obs: vec![0.0; 5],
            act: vec![0.0; 5],
            rew: vec![1.0, 1.0, 3.0, 0.5, 0.5],
            next_obs: vec![0.0; 5],
            done: vec![0.0, 1.0, 0.0, 0.0, 0.0],
            longest_episode: 2,
            images: None,
        };
        // Episodes: [1, 1] (terminal) = 2, [3, 0.5] (2 steps = max) = 3.5, [0.5] = 0.5.
        let f = t.scale_rewards(2);
        assert!((f - 2.0 / 3.0).abs() < 1e-6, "{f}");
        assert!((t.rew[2] - 2.0).abs() < 1e-6);
        // CQL's scale and bias come after.
        t.shift_rewards(5.0, -1.0);
        assert!((t.rew[2] - 9.0).abs() < 1e-5);
    }

    #[test]
    fn obs_norm_standardizes() {
        let obs = [1.0, 10.0, 3.0, 10.0];
        let n = ObsNorm::of(&obs, 2);
        assert_eq!(n.mean, vec![2.0, 10.0]);
        assert!((n.std[0] - 1.001).abs() < 1e-6 && (n.std[1] - 1e-3).abs() < 1e-9);
        let mut x = obs;
        n.apply(&mut x);
        assert!((x[0] + 1.0 / 1.001).abs() < 1e-6 && x[1].abs() < 1e-6);
    }
}
