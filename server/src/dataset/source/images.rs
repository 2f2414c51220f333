//! Image arrays: which axis holds the channels (NHWC or NCHW, chosen or detected), and
//! rendered frames beside vector observations, from the file (`infos/frames`) or a side file.

use std::path::Path;

use super::{
    ArrayInfo, Backend, Dtype, Format, Frames, ImportError, ObsLayout, Observations, RawDataset,
    ReadOptions, bad_dtype, bad_key, bad_shape, cap, check_len, hdf5, npz, sniff_format,
};

/// How uint8 observations with a channel axis are laid out: `[N, H, W, C]` (NHWC, as D4RL and
/// gymnasium render), `[N, C, H, W]` (NCHW, as PyTorch pipelines store them) or `[N, K, H, W]`
/// frame stacks (D4RL-Atari: the last K frames, oldest first). `auto` tells NHWC from NCHW by
/// which axis has 1, 3 or 4 entries, refuses to guess when both could, and reads channels-
/// first data whose step `t` repeats step `t-1`'s newer frames as a frame stack.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum ImageLayout {
    #[default]
    Auto,
    Nhwc,
    Nchw,
    Stack,
}

impl ImageLayout {
    pub fn as_str(self) -> &'static str {
        match self {
            ImageLayout::Auto => "auto",
            ImageLayout::Nhwc => "nhwc",
            ImageLayout::Nchw => "nchw",
            ImageLayout::Stack => "stack",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "auto" | "" => Some(ImageLayout::Auto),
            "nhwc" => Some(ImageLayout::Nhwc),
            "nchw" => Some(ImageLayout::Nchw),
            "stack" => Some(ImageLayout::Stack),
            _ => None,
        }
    }
}

/// Whether 4-D uint8 observations `[N, a, b, c]` are channels-first, under `layout`.
pub(super) fn channels_first(
    path: &Path,
    key: &str,
    obs: &ArrayInfo,
    layout: ImageLayout,
) -> Result<bool, ImportError> {
    let like = |d: usize| matches!(d, 1 | 3 | 4);
    let (a, c) = (obs.shape[1], obs.shape[3]);
    match layout {
        ImageLayout::Nhwc => Ok(false),
        ImageLayout::Nchw | ImageLayout::Stack => Ok(true),
        ImageLayout::Auto => match (like(a), like(c)) {
            (true, false) => Ok(true),
            (false, _) => Ok(false),
            (true, true) => Err(bad_key(
                path,
                key,
                format_args!(
                    "uint8 images of shape {:?} could be NHWC or NCHW (both axes \
                     could be channels): choose the image layout (`nhwc` or `nchw`)",
                    obs.shape
                ),
            )),
        },
    }
}

/// Reads `infos/frames`: uint8 `[N, H, W]` or `[N, H, W, C]` (or channels first, as the
/// observations' layout option says), beside vector observations only.
pub(super) fn read_frames<B: Backend>(
    b: &mut B,
    key: &str,
    info: &ArrayInfo,
    n: usize,
    obs: &ObsLayout,
    layout: ImageLayout,
) -> Result<Frames, ImportError> {
    let path = b.path().to_path_buf();
    if matches!(obs, ObsLayout::Image { .. }) {
        return Err(bad_key(
            &path,
            key,
            "the observations are images already; frames go beside vector observations",
        ));
    }
    if info.dtype != Dtype::UINT8 {
        return Err(bad_dtype(&path, key, &info.dtype, "uint8"));
    }
    let (height, width, channels, first) = match info.shape[..] {
        [_, h, w] => (h, w, 1, false),
        [_, a, bb, c] => {
            let first = channels_first(&path, key, info, layout)?;
            if first {
                (bb, c, a, true)
            } else {
                (a, bb, c, false)
            }
        }
        _ => {
            return Err(bad_shape(
                &path,
                key,
                info,
                "uint8 [N, H, W] or [N, H, W, C]",
            ));
        }
    };
    check_len(&path, key, info.shape[0], n)?;
    if height * width * channels == 0 {
        return Err(bad_shape(&path, key, info, "no zero-sized dimension"));
    }
    let mut data = b.read_u8(key, info)?;
    if first {
        data = chw_to_hwc(&data, height, width, channels);
    }
    Ok(Frames {
        data,
        height,
        width,
        channels,
    })
}

/// Adds rendered frames from a side file (`frames` in an NPZ or HDF5 file, uint8 `[N, H, W]`
/// or `[N, H, W, C]`, one per step) to vector observations read from another file.
pub fn attach_frames(
    raw: &mut RawDataset,
    frames_file: &Path,
    opts: &ReadOptions,
) -> Result<(), ImportError> {
    const KEY: &str = "frames";
    let obs = match &raw.observations {
        Observations::Vector { dim, .. } => ObsLayout::Vector { dim: *dim },
        Observations::Image { .. } => ObsLayout::Image {
            height: 0,
            width: 0,
            channels: 0,
            channels_first: false,
        },
    };
    if raw.frames.is_some() {
        return Err(bad_key(
            frames_file,
            KEY,
            "the dataset has `infos/frames` already; give one source of frames",
        ));
    }
    let n = raw.num_steps;
    let frames = match sniff_format(frames_file)? {
        Format::Hdf5 => side(&mut hdf5::open(frames_file)?, KEY, n, &obs, opts)?,
        Format::Npz => side(&mut npz::open(frames_file)?, KEY, n, &obs, opts)?,
    };
    raw.frames = Some(frames);
    Ok(())
}

fn side<B: Backend>(
    b: &mut B,
    key: &str,
    n: usize,
    obs: &ObsLayout,
    opts: &ReadOptions,
) -> Result<Frames, ImportError> {
    let Some(info) = b.info(key)? else {
        return Err(ImportError::MissingKey {
            path: b.path().to_path_buf(),
            key: key.to_owned(),
            present: b.key_names().join(", "),
        });
    };
    cap::check(b.path(), key, &info, 1, opts.max_array_bytes)?;
    read_frames(b, key, &info, n, obs, opts.image_layout)
}

/// `[N, C, H, W]` as `[N, H, W, C]`.
pub(super) fn chw_to_hwc(data: &[u8], h: usize, w: usize, c: usize) -> Vec<u8> {
    let frame = h * w * c;
    let mut out = vec![0u8; data.len()];
    for (src, dst) in data.chunks_exact(frame).zip(out.chunks_exact_mut(frame)) {
        for ch in 0..c {
            for p in 0..h * w {
                dst[p * c + ch] = src[ch * h * w + p];
            }
        }
    }
    out
}

/// Reorders `[N, H, W, C]` frames into `[N, C, H, W]` (the CNN's layout).
pub fn hwc_to_chw(data: &[u8], h: usize, w: usize, c: usize) -> Vec<u8> {
    let frame = h * w * c;
    let mut out = vec![0u8; data.len()];
    for (src, dst) in data.chunks_exact(frame).zip(out.chunks_exact_mut(frame)) {
        for (p, pixel) in src.chunks_exact(c).enumerate() {
            for (ch, &v) in pixel.iter().enumerate() {
                dst[ch * h * w + p] = v;
            }
        }
    }
    out
}

/// Frame stacks stored once: each step's newest frame is kept as the observation, and the
/// stack is rebuilt from the frames before it. Where a step's older frames are not the
/// previous step's newer ones (episode starts, or any other break), they are kept here.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameStack {
    /// Frames per stack (K).
    pub depth: usize,
    /// `(step, its K-1 older frames, oldest first)`, steps ascending.
    pub breaks: Vec<(usize, Vec<u8>)>,
}

/// Splits `[N, K, H*W]` stacks into the newest frames (`[N, H*W]`) and the breaks.
pub(super) fn unstack(data: &[u8], k: usize, frame: usize) -> (Vec<u8>, FrameStack) {
    let stack = k * frame;
    let older = (k - 1) * frame;
    let n = data.len().checked_div(stack).unwrap_or(0);
    let mut newest = Vec::with_capacity(n * frame);
    let mut breaks = Vec::new();
    for t in 0..n {
        let cur = &data[t * stack..(t + 1) * stack];
        newest.extend_from_slice(&cur[older..]);
        let continues = t > 0 && cur[..older] == data[(t - 1) * stack + frame..t * stack];
        if !continues {
            breaks.push((t, cur[..older].to_vec()));
        }
    }
    (newest, FrameStack { depth: k, breaks })
}

/// The `[N, K, H*W]` stacks of `newest` (`[N, H*W]`) frames: [`unstack`] undone exactly.
pub fn restack(newest: &[u8], frame: usize, stack: &FrameStack) -> Vec<u8> {
    let n = newest.len().checked_div(frame).unwrap_or(0);
    restack_range(newest, frame, stack, 0, n)
}

/// The stacks of steps `lo..hi` only (what [`restack`] gives there), for passes that go
/// through a long dataset a range at a time.
pub fn restack_range(
    newest: &[u8],
    frame: usize,
    stack: &FrameStack,
    lo: usize,
    hi: usize,
) -> Vec<u8> {
    let k = stack.depth.max(1);
    let (size, older) = (k * frame, (k - 1) * frame);
    let hi = hi.min(newest.len().checked_div(frame).unwrap_or(0));
    if hi <= lo {
        return Vec::new();
    }
    let mut out = vec![0u8; (hi - lo) * size];
    let first = stack.breaks.partition_point(|(s, _)| *s < lo);
    let is_break = |b: &&(usize, Vec<u8>), t: usize| b.0 == t && b.1.len() == older;
    let mut breaks = stack.breaks[first..].iter().peekable();
    // Step `lo` from scratch: older slot `i` holds the newest frame of step `lo - (k-1-i)`,
    // or, after a break at `b` in between, the break's slot `i + (lo - b)`.
    {
        let cur = &mut out[..size];
        if let Some((_, frames)) = breaks.next_if(|b| is_break(b, lo)) {
            cur[..older].copy_from_slice(frames);
        } else {
            let before = first
                .checked_sub(1)
                .and_then(|j| stack.breaks.get(j))
                .filter(|b| b.1.len() == older);
            for i in 0..k - 1 {
                let back = k - 1 - i;
                let src = match before {
                    Some((b, frames)) if b + back > lo => {
                        let slot = i + (lo - b);
                        Some(&frames[slot * frame..(slot + 1) * frame])
                    }
                    _ if lo >= back => Some(&newest[(lo - back) * frame..(lo - back + 1) * frame]),
                    // Before step 0 with no break there: blank frames, as `restack` leaves them.
                    _ => None,
                };
                if let Some(src) = src {
                    cur[i * frame..(i + 1) * frame].copy_from_slice(src);
                }
            }
        }
        cur[older..].copy_from_slice(&newest[lo * frame..(lo + 1) * frame]);
    }
    for t in lo + 1..hi {
        let (done, rest) = out.split_at_mut((t - lo) * size);
        let cur = &mut rest[..size];
        match breaks.next_if(|b| is_break(b, t)) {
            Some((_, frames)) => cur[..older].copy_from_slice(frames),
            None => cur[..older].copy_from_slice(&done[(t - lo - 1) * size + frame..]),
        }
        cur[older..].copy_from_slice(&newest[t * frame..(t + 1) * frame]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_reordered_channel_first() {
        // Two 1x2 RGB frames: pixels (1,2,3) and (4,5,6), then the same plus 10.
        let chw = hwc_to_chw(&[1, 2, 3, 4, 5, 6, 11, 12, 13, 14, 15, 16], 1, 2, 3);
        assert_eq!(chw, vec![1, 4, 2, 5, 3, 6, 11, 14, 12, 15, 13, 16]);
        assert_eq!(
            chw_to_hwc(&chw, 1, 2, 3),
            [1, 2, 3, 4, 5, 6, 11, 12, 13, 14, 15, 16]
        );
    }

    /// Stacks of 3 frames of 2 pixels over 7 steps: a break at 0, a continuous run, a break
    /// at 4 (an episode start that repeats its first frame), and a run again.
    #[test]
    fn stacks_come_back_exactly_from_their_newest_frames() {
        let frame = |v: u8| vec![v, v.wrapping_add(100)];
        let mut data = Vec::new();
        let seq = [1u8, 2, 3, 4];
        for t in 0..4 {
            for j in 0..3 {
                // Oldest first; before the episode, zeros.
                let i = t + j - 2;
                data.extend(frame(if i < 0 { 0 } else { seq[i as usize] }));
            }
        }
        for t in 0..3 {
            for j in 0..3 {
                let i = (t + j - 2).max(0);
                data.extend(frame(50 + i as u8));
            }
        }
        let (newest, stack) = unstack(&data, 3, 2);
        assert_eq!(newest.len(), 7 * 2);
        assert_eq!(
            stack.breaks.iter().map(|b| b.0).collect::<Vec<_>>(),
            vec![0, 4]
        );
        assert_eq!(restack(&newest, 2, &stack), data);
    }

    /// Every range comes out as that range of the whole: right after a break, within a
    /// stack's reach of one, far from any, and with no break at step 0 (blank frames).
    #[test]
    fn a_range_of_stacks_is_that_range_of_the_whole() {
        let (k, frame, n) = (4, 3, 23);
        let newest: Vec<u8> = (0..n * frame).map(|i| (i * 7 % 251) as u8).collect();
        let brk = |t: usize, v: u8| (t, vec![v; (k - 1) * frame]);
        for breaks in [
            vec![brk(0, 1), brk(6, 2), brk(8, 3), brk(20, 4)],
            vec![brk(5, 9), brk(6, 8)],
            vec![],
        ] {
            let stack = FrameStack { depth: k, breaks };
            let whole = restack(&newest, frame, &stack);
            let size = k * frame;
            for lo in 0..n {
                for hi in lo + 1..=n {
                    assert_eq!(
                        restack_range(&newest, frame, &stack, lo, hi),
                        whole[lo * size..hi * size],
                        "{lo}..{hi} with breaks at {:?}",
                        stack.breaks.iter().map(|b| b.0).collect::<Vec<_>>()
                    );
                }
            }
        }
    }
}
