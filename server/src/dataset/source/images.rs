//! Image arrays: which axis holds the channels (NHWC or NCHW, chosen or detected), and
//! rendered frames beside vector observations, from the file (`infos/frames`) or a side file.

use std::path::Path;

use super::{
    ArrayInfo, Backend, Dtype, Format, Frames, ImportError, ObsLayout, Observations, RawDataset,
    ReadOptions, bad_dtype, bad_key, bad_shape, cap, check_len, hdf5, npz, sniff_format,
};

/// How uint8 observations with a channel axis are laid out: `[N, H, W, C]` (NHWC, as D4RL and
/// gymnasium render) or `[N, C, H, W]` (NCHW, as PyTorch pipelines store them); `auto` tells
/// them apart by which axis has 1, 3 or 4 entries and refuses to guess when both could.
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
}

impl ImageLayout {
    pub fn as_str(self) -> &'static str {
        match self {
            ImageLayout::Auto => "auto",
            ImageLayout::Nhwc => "nhwc",
            ImageLayout::Nchw => "nchw",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "auto" | "" => Some(ImageLayout::Auto),
            "nhwc" => Some(ImageLayout::Nhwc),
            "nchw" => Some(ImageLayout::Nchw),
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
        ImageLayout::Nchw => Ok(true),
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
