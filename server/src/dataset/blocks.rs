//! The binary layout of step data in the store. A dataset's steps are cut into fixed-size
//! blocks of about 1 MiB; a block holds, for its `n` steps and in this order, little-endian
//! `f32` observations `[n, obs_dim]`, actions `[n, act_dim]`, rewards `[n]`, qpos `[n, qpos_dim]`,
//! qvel `[n, qvel_dim]`, then `u8` terminals `[n]`, timeouts `[n]`, frames `[n, H*W*C]`.
//! Blocks keep a 1M-step dataset to about a hundred rows, and a segment read to one or two.

use super::{Observations, RawDataset};
use std::ops::Range;

const TARGET_BLOCK_BYTES: usize = 1 << 20;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    pub obs_dim: usize,
    pub act_dim: usize,
    pub qpos_dim: usize,
    pub qvel_dim: usize,
    /// Bytes of one frame (`H*W*C`), 0 without images.
    pub frame_len: usize,
}

/// Step data of a range of steps, decoded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Steps {
    pub observations: Vec<f32>,
    pub actions: Vec<f32>,
    pub rewards: Vec<f32>,
    pub qpos: Vec<f32>,
    pub qvel: Vec<f32>,
    pub terminals: Vec<bool>,
    pub timeouts: Vec<bool>,
    pub frames: Vec<u8>,
}

impl Layout {
    pub fn of(raw: &RawDataset) -> Self {
        let (obs_dim, frame_len) = match &raw.observations {
            Observations::Vector { dim, .. } => (
                *dim,
                raw.frames
                    .as_ref()
                    .map_or(0, |f| f.height * f.width * f.channels),
            ),
            Observations::Image {
                height,
                width,
                channels,
                ..
            } => (0, height * width * channels),
        };
        Layout {
            obs_dim,
            act_dim: raw.act_dim,
            qpos_dim: if raw.qpos.is_some() { raw.qpos_dim } else { 0 },
            qvel_dim: if raw.qvel.is_some() { raw.qvel_dim } else { 0 },
            frame_len,
        }
    }

    fn floats_per_step(&self) -> usize {
        self.obs_dim + self.act_dim + 1 + self.qpos_dim + self.qvel_dim
    }

    pub fn bytes_per_step(&self) -> usize {
        4 * self.floats_per_step() + 2 + self.frame_len
    }

    /// Steps per block for this layout.
    pub fn block_steps(&self) -> usize {
        (TARGET_BLOCK_BYTES / self.bytes_per_step().max(1)).clamp(1, 65_536)
    }

    /// Encodes steps `range` of `raw` as one block.
    pub fn encode(&self, raw: &RawDataset, range: Range<usize>) -> Vec<u8> {
        let n = range.len();
        let mut out = Vec::with_capacity(n * self.bytes_per_step());
        let put = |out: &mut Vec<u8>, data: &[f32], dim: usize| {
            for v in &data[range.start * dim..range.end * dim] {
                out.extend_from_slice(&v.to_le_bytes());
            }
        };
        if let Observations::Vector { data, dim } = &raw.observations {
            put(&mut out, data, *dim);
        }
        put(&mut out, &raw.actions, self.act_dim);
        put(&mut out, &raw.rewards, 1);
        if let Some(q) = &raw.qpos {
            put(&mut out, q, self.qpos_dim);
        }
        if let Some(q) = &raw.qvel {
            put(&mut out, q, self.qvel_dim);
        }
        out.extend(raw.terminals[range.clone()].iter().map(|&b| u8::from(b)));
        out.extend(raw.timeouts[range.clone()].iter().map(|&b| u8::from(b)));
        let frames = match &raw.observations {
            Observations::Image { data, .. } => Some(data),
            Observations::Vector { .. } => raw.frames.as_ref().map(|f| &f.data),
        };
        if let Some(data) = frames {
            out.extend_from_slice(&data[range.start * self.frame_len..range.end * self.frame_len]);
        }
        out
    }

    /// Encodes steps `range` of decoded step data as one block. Unlike [`Layout::encode`] the
    /// steps may carry vector observations and frames together (an online run's renders).
    pub fn encode_steps(&self, s: &Steps, range: Range<usize>) -> Vec<u8> {
        let mut out = Vec::with_capacity(range.len() * self.bytes_per_step());
        let put = |out: &mut Vec<u8>, data: &[f32], dim: usize| {
            for v in &data[range.start * dim..range.end * dim] {
                out.extend_from_slice(&v.to_le_bytes());
            }
        };
        put(&mut out, &s.observations, self.obs_dim);
        put(&mut out, &s.actions, self.act_dim);
        put(&mut out, &s.rewards, 1);
        put(&mut out, &s.qpos, self.qpos_dim);
        put(&mut out, &s.qvel, self.qvel_dim);
        out.extend(s.terminals[range.clone()].iter().map(|&b| u8::from(b)));
        out.extend(s.timeouts[range.clone()].iter().map(|&b| u8::from(b)));
        out.extend_from_slice(&s.frames[range.start * self.frame_len..range.end * self.frame_len]);
        out
    }

    /// Appends steps `local` (indices within the block) of a block holding `n` steps to `out`.
    /// Fails on a block whose size does not match the layout (a corrupt store).
    pub fn decode_into(
        &self,
        block: &[u8],
        n: usize,
        local: Range<usize>,
        out: &mut Steps,
    ) -> Result<(), String> {
        if block.len() != n * self.bytes_per_step() || local.end > n || local.start > local.end {
            return Err(format!(
                "block of {} bytes does not hold {n} steps of {} bytes",
                block.len(),
                self.bytes_per_step()
            ));
        }
        let mut offset = 0;
        let mut floats = |dim: usize, dst: &mut Vec<f32>| {
            let section = &block[offset..offset + 4 * n * dim];
            offset += 4 * n * dim;
            let bytes = &section[4 * local.start * dim..4 * local.end * dim];
            dst.extend(
                bytes
                    .chunks_exact(4)
                    .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
            );
        };
        floats(self.obs_dim, &mut out.observations);
        floats(self.act_dim, &mut out.actions);
        floats(1, &mut out.rewards);
        floats(self.qpos_dim, &mut out.qpos);
        floats(self.qvel_dim, &mut out.qvel);
        let flags = &block[offset..];
        out.terminals
            .extend(flags[local.clone()].iter().map(|&b| b != 0));
        out.timeouts.extend(
            flags[n + local.start..n + local.end]
                .iter()
                .map(|&b| b != 0),
        );
        let frames = &flags[2 * n..];
        out.frames
            .extend_from_slice(&frames[local.start * self.frame_len..local.end * self.frame_len]);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(n: usize, image: bool) -> RawDataset {
        let observations = if image {
            Observations::Image {
                data: (0..n * 12).map(|i| (i % 251) as u8).collect(),
                height: 2,
                width: 2,
                channels: 3,
            }
        } else {
            Observations::Vector {
                data: (0..n * 3).map(|i| i as f32).collect(),
                dim: 3,
            }
        };
        RawDataset {
            num_steps: n,
            observations,
            actions: (0..n * 2).map(|i| -(i as f32)).collect(),
            act_dim: 2,
            rewards: (0..n).map(|i| i as f32 * 0.5).collect(),
            terminals: (0..n).map(|i| i % 7 == 6).collect(),
            timeouts: (0..n).map(|i| i % 5 == 4).collect(),
            qpos: Some((0..n).map(|i| i as f32 + 0.25).collect()),
            qpos_dim: 1,
            qvel: None,
            qvel_dim: 0,
            frame_stack: None,
            frames: None,
            obs_keys: Vec::new(),
            final_obs: None,
            warnings: vec![],
        }
    }

    #[test]
    fn round_trip_any_range() {
        for image in [false, true] {
            let r = raw(20, image);
            let layout = Layout::of(&r);
            let block = layout.encode(&r, 5..17);
            let mut steps = Steps::default();
            layout.decode_into(&block, 12, 3..9, &mut steps).unwrap();
            assert_eq!(steps.actions, r.actions[16..28].to_vec());
            assert_eq!(steps.rewards, r.rewards[8..14].to_vec());
            assert_eq!(steps.qpos, r.qpos.as_ref().unwrap()[8..14].to_vec());
            assert_eq!(steps.terminals, r.terminals[8..14].to_vec());
            assert_eq!(steps.timeouts, r.timeouts[8..14].to_vec());
            match &r.observations {
                Observations::Vector { data, .. } => {
                    assert_eq!(steps.observations, data[24..42].to_vec())
                }
                Observations::Image { data, .. } => {
                    assert_eq!(steps.frames, data[96..168].to_vec())
                }
            }
        }
    }

    #[test]
    fn steps_with_observations_and_frames_round_trip() {
        let layout = Layout {
            obs_dim: 3,
            act_dim: 2,
            qpos_dim: 0,
            qvel_dim: 0,
            frame_len: 4,
        };
        let n = 9;
        let steps = Steps {
            observations: (0..n * 3).map(|i| i as f32 * 0.5).collect(),
            actions: (0..n * 2).map(|i| -(i as f32)).collect(),
            rewards: (0..n).map(|i| i as f32).collect(),
            terminals: (0..n).map(|i| i == 8).collect(),
            timeouts: (0..n).map(|i| i % 3 == 2).collect(),
            frames: (0..n * 4).map(|i| (i * 7 % 256) as u8).collect(),
            ..Default::default()
        };
        let block = layout.encode_steps(&steps, 2..8);
        assert_eq!(block.len(), 6 * layout.bytes_per_step());
        let mut back = Steps::default();
        layout.decode_into(&block, 6, 1..5, &mut back).unwrap();
        assert_eq!(back.observations, steps.observations[9..21].to_vec());
        assert_eq!(back.actions, steps.actions[6..14].to_vec());
        assert_eq!(back.rewards, steps.rewards[3..7].to_vec());
        assert_eq!(back.timeouts, steps.timeouts[3..7].to_vec());
        assert_eq!(back.frames, steps.frames[12..28].to_vec());
    }

    #[test]
    fn corrupt_block_is_an_error() {
        let r = raw(4, false);
        let layout = Layout::of(&r);
        let block = layout.encode(&r, 0..4);
        let mut steps = Steps::default();
        assert!(
            layout
                .decode_into(&block[..block.len() - 1], 4, 0..4, &mut steps)
                .is_err()
        );
        assert!(layout.decode_into(&block, 4, 0..5, &mut steps).is_err());
    }
}
