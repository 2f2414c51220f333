//! A segment decoded from the wire once, so drawing a frame is only indexing.

use base64::Engine;

use crate::wire::{ProposalBox, SegmentData, decode_f32};

/// Image observations: `length` frames of `height × width × channels` bytes, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Frames {
    pub height: usize,
    pub width: usize,
    pub channels: usize,
    pub data: Vec<u8>,
}

impl Frames {
    fn frame_len(&self) -> usize {
        self.height * self.width * self.channels
    }

    /// The bytes of frame `t`, if it exists.
    pub fn frame(&self, t: usize) -> Option<&[u8]> {
        let n = self.frame_len();
        self.data.get(t * n..(t + 1) * n)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct DecodedSegment {
    pub start: i64,
    pub length: usize,
    pub obs_dim: usize,
    /// Row-major `[length, obs_dim]`.
    pub obs: Vec<f32>,
    /// 0 when the dataset has no `infos/qpos`.
    pub qpos_dim: usize,
    /// Row-major `[length, qpos_dim]`.
    pub qpos: Vec<f32>,
    pub frames: Option<Frames>,
    /// Proposal boxes supplied with the dataset, by step within the segment.
    pub proposals: Vec<(usize, Vec<ProposalBox>)>,
}

impl DecodedSegment {
    pub fn decode(seg: &SegmentData) -> Result<Self, String> {
        let length = usize::try_from(seg.length)
            .map_err(|_| format!("negative segment length {}", seg.length))?;
        let obs = decode_f32(&seg.observations).map_err(|e| format!("observations: {e}"))?;
        if obs.len() != length * seg.obs_dim {
            return Err(format!(
                "observations hold {} values, expected {length} × {}",
                obs.len(),
                seg.obs_dim
            ));
        }
        let qpos = match &seg.qpos {
            Some(b64) if seg.qpos_dim > 0 => {
                let q = decode_f32(b64).map_err(|e| format!("qpos: {e}"))?;
                if q.len() != length * seg.qpos_dim {
                    return Err(format!(
                        "qpos holds {} values, expected {length} × {}",
                        q.len(),
                        seg.qpos_dim
                    ));
                }
                q
            }
            _ => Vec::new(),
        };
        let frames = match (&seg.frame_shape, &seg.frames) {
            (Some(shape), Some(b64)) => Some(decode_frames(shape, b64, length)?),
            _ => None,
        };
        Ok(Self {
            start: seg.start,
            length,
            obs_dim: seg.obs_dim,
            obs,
            qpos_dim: if qpos.is_empty() { 0 } else { seg.qpos_dim },
            qpos,
            frames,
            proposals: seg
                .proposals
                .iter()
                .filter_map(|f| {
                    let t = usize::try_from(f.step - seg.start).ok()?;
                    (t < length).then(|| (t, f.boxes.clone()))
                })
                .collect(),
        })
    }

    /// The qpos of step `t`, if the segment has qpos.
    pub fn qpos_row(&self, t: usize) -> Option<&[f32]> {
        if self.qpos_dim == 0 || t >= self.length {
            return None;
        }
        self.qpos.get(t * self.qpos_dim..(t + 1) * self.qpos_dim)
    }

    /// Observation dim `dim` at step `t`.
    pub fn obs(&self, t: usize, dim: usize) -> Option<f32> {
        if dim >= self.obs_dim || t >= self.length {
            return None;
        }
        self.obs.get(t * self.obs_dim + dim).copied()
    }
}

fn decode_frames(shape: &[usize], b64: &str, length: usize) -> Result<Frames, String> {
    let (height, width, channels) = match *shape {
        [h, w] => (h, w, 1),
        [h, w, c] if matches!(c, 1 | 3 | 4) => (h, w, c),
        _ => return Err(format!("unsupported frame shape {shape:?}")),
    };
    let data = base64::engine::general_purpose::STANDARD
        .decode(b64)
        .map_err(|e| format!("frames: {e}"))?;
    let frames = Frames {
        height,
        width,
        channels,
        data,
    };
    if frames.data.len() != length * frames.frame_len() {
        return Err(format!(
            "frames hold {} bytes, expected {length} × {height} × {width} × {channels}",
            frames.data.len()
        ));
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::encode_f32;

    fn data(length: i32, obs_dim: usize, obs: &[f32]) -> SegmentData {
        SegmentData {
            start: 10,
            length,
            encoding: "f32le-base64".into(),
            obs_dim,
            act_dim: 0,
            observations: encode_f32(obs),
            actions: String::new(),
            rewards: None,
            qpos_dim: 0,
            qpos: None,
            frame_shape: None,
            frames: None,
            proposals: Vec::new(),
        }
    }

    #[test]
    fn decodes_row_major_observations() {
        let seg = DecodedSegment::decode(&data(2, 3, &[0., 1., 2., 10., 11., 12.])).unwrap();
        assert_eq!(seg.obs(1, 2), Some(12.0));
        assert_eq!(seg.obs(0, 1), Some(1.0));
        assert_eq!(seg.obs(2, 0), None);
        assert_eq!(seg.obs(0, 3), None);
    }

    #[test]
    fn decodes_qpos_rows() {
        let mut d = data(2, 1, &[0., 1.]);
        d.qpos_dim = 2;
        d.qpos = Some(encode_f32(&[1., 2., 3., 4.]));
        let seg = DecodedSegment::decode(&d).unwrap();
        assert_eq!(seg.qpos_row(1), Some(&[3.0, 4.0][..]));
        assert_eq!(seg.qpos_row(2), None);
        d.qpos = Some(encode_f32(&[1., 2., 3.]));
        assert!(DecodedSegment::decode(&d).is_err());
    }

    #[test]
    fn rejects_wrong_sizes() {
        assert!(DecodedSegment::decode(&data(3, 3, &[0.; 6])).is_err());
        assert!(DecodedSegment::decode(&data(-1, 3, &[])).is_err());
    }

    #[test]
    fn decodes_frames() {
        let mut d = data(2, 1, &[0., 1.]);
        d.frame_shape = Some(vec![2, 2, 3]);
        d.frames =
            Some(base64::engine::general_purpose::STANDARD.encode((0u8..24).collect::<Vec<_>>()));
        let seg = DecodedSegment::decode(&d).unwrap();
        let frames = seg.frames.unwrap();
        assert_eq!(frames.frame(1).unwrap()[0], 12);
        assert!(frames.frame(2).is_none());
        d.frame_shape = Some(vec![2, 2, 2]);
        assert!(DecodedSegment::decode(&d).is_err());
    }
}
