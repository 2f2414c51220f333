//! Reading a dataset's steps in pieces, for passes that look at every step once (relabeling):
//! memory holds one piece of observations, not the file's (a million Atari frame stacks are
//! 28 GB; a piece is [`PIECE_BYTES`]).
//!
//! D4RL-layout HDF5 and NPZ files stream their observations; actions and episode flags (a few
//! bytes per step) are read whole. The headers go through the whole reader's checks
//! ([`super::plan`]), so a file either streams or fails with the same message it would give
//! there, except that the size cap does not apply to the streamed observations.
//!
//! Images come out channels first per step, the layout the CNN reads: stored `[N, C, H, W]`
//! rows pass as they are (frame stacks too: they are exactly the stacks the whole reader
//! rebuilds from its newest frames), `[N, H, W]` rows are one channel, `[N, H, W, C]` rows
//! are reordered piece by piece. Minari files, V-D4RL episode folders and Fortran-order
//! members do not stream: [`stream_steps`] says so ([`Streamed::Whole`]) and the caller reads
//! them whole.

use std::path::Path;

use super::{
    ACTIONS, ArrayInfo, Backend, Format, ImportError, OBSERVATIONS, ObsLayout, ReadOptions,
    TERMINALS, TIMEOUTS, check_finite_from, hdf5, hwc_to_chw, minari, npz, plan, read_checked_f32,
    sniff_format, vd4rl,
};

/// Observation bytes per piece (as stored after conversion: f32 or u8).
const PIECE_BYTES: usize = 32 << 20;

/// A streamed file's steps, known before the first piece.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StepShape {
    pub num_steps: usize,
    pub obs: StreamObs,
    pub act_dim: usize,
}

/// What one step's observation is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StreamObs {
    Vector {
        dim: usize,
    },
    /// uint8 `[channels, height, width]` per step.
    Image {
        channels: usize,
        height: usize,
        width: usize,
    },
}

/// One piece's observations, row-major per step.
#[derive(Clone, Copy, Debug)]
pub enum ObsRows<'a> {
    Vector(&'a [f32]),
    Image(&'a [u8]),
}

/// Consecutive steps `start..start + episode_ends.len()`.
#[derive(Clone, Copy, Debug)]
pub struct StepRows<'a> {
    pub shape: &'a StepShape,
    pub start: usize,
    pub obs: ObsRows<'a>,
    /// `len * act_dim`, row-major.
    pub actions: &'a [f32],
    /// `terminals | timeouts` of each step.
    pub episode_ends: &'a [bool],
}

/// How [`stream_steps`] went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Streamed {
    /// Every step went to the callback (or the callback failed, which is an `Err`).
    Done { steps: usize },
    /// This file is not read in pieces, for the reason given; nothing went to the callback.
    Whole(&'static str),
}

/// Reads the D4RL-layout file at `path` in pieces of consecutive steps, handing each to `f`
/// in order. Reading errors are the whole reader's [`ImportError`]s; `f`'s errors end the read
/// and come back as they are.
pub fn stream_steps<E: From<ImportError>>(
    path: &Path,
    opts: &ReadOptions,
    f: impl FnMut(StepRows) -> Result<(), E>,
) -> Result<Streamed, E> {
    stream_pieces(path, opts, PIECE_BYTES, f)
}

/// [`stream_steps`] with pieces of at most `piece_bytes` of observations (at least one row).
pub(super) fn stream_pieces<E: From<ImportError>>(
    path: &Path,
    opts: &ReadOptions,
    piece_bytes: usize,
    mut f: impl FnMut(StepRows) -> Result<(), E>,
) -> Result<Streamed, E> {
    if path.is_dir() {
        return Ok(Streamed::Whole("a V-D4RL episode folder is read whole"));
    }
    match sniff_format(path)? {
        Format::Hdf5 => {
            let mut b = hdf5::open(path)?;
            if minari::is_minari(&b.file) {
                return Ok(Streamed::Whole("a Minari dataset is read whole"));
            }
            stream_backend(&mut b, opts, piece_bytes, &mut f)
        }
        Format::Npz => {
            let mut b = npz::open(path)?;
            if vd4rl::is_episode_zip(&b.zip) {
                return Ok(Streamed::Whole("a zip of V-D4RL episodes is read whole"));
            }
            stream_backend(&mut b, opts, piece_bytes, &mut f)
        }
    }
}

fn stream_backend<B: Backend, E: From<ImportError>>(
    b: &mut B,
    opts: &ReadOptions,
    piece_bytes: usize,
    f: &mut impl FnMut(StepRows) -> Result<(), E>,
) -> Result<Streamed, E> {
    let plan = plan(b, opts, false)?;
    if !b.streams(OBSERVATIONS) {
        return Ok(Streamed::Whole(
            "Fortran-order observations are not stored row by row and are read whole",
        ));
    }
    let n = plan.n;
    let act_dim = plan.act_dim;
    let actions = read_checked_f32(b, ACTIONS, &plan.act)?;
    let mut episode_ends = b.read_flags(TERMINALS, &plan.term)?;
    if let Some(t) = &plan.tout {
        for (end, timeout) in episode_ends.iter_mut().zip(b.read_flags(TIMEOUTS, t)?) {
            *end |= timeout;
        }
    }
    let (obs, row_bytes) = match plan.obs_layout {
        ObsLayout::Vector { dim } => (StreamObs::Vector { dim }, dim * 4),
        ObsLayout::Image {
            height,
            width,
            channels,
            ..
        } => (
            StreamObs::Image {
                channels,
                height,
                width,
            },
            height * width * channels,
        ),
    };
    let shape = StepShape {
        num_steps: n,
        obs,
        act_dim,
    };
    let rows = (piece_bytes / row_bytes.max(1)).max(1);
    let mut failed: Option<E> = None;
    let mut hand = |start: usize, obs: ObsRows, count: usize| -> bool {
        let piece = StepRows {
            shape: &shape,
            start,
            obs,
            actions: &actions[start * act_dim..(start + count) * act_dim],
            episode_ends: &episode_ends[start..start + count],
        };
        match f(piece) {
            Ok(()) => true,
            Err(e) => {
                failed = Some(e);
                false
            }
        }
    };
    let path = plan.path.clone();
    let info: &ArrayInfo = &plan.obs;
    match plan.obs_layout {
        ObsLayout::Vector { dim } => {
            let mut bad = None;
            b.stream_f32(OBSERVATIONS, info, rows, &mut |start, values| {
                if let Err(e) = check_finite_from(&path, OBSERVATIONS, values, info, start * dim) {
                    bad = Some(e);
                    return false;
                }
                hand(start, ObsRows::Vector(values), values.len() / dim.max(1))
            })?;
            if let Some(e) = bad {
                return Err(e.into());
            }
        }
        ObsLayout::Image {
            height,
            width,
            channels,
            channels_first,
        } => {
            let step = height * width * channels;
            b.stream_u8(OBSERVATIONS, info, rows, &mut |start, values| {
                let count = values.len() / step.max(1);
                if channels_first || channels == 1 {
                    hand(start, ObsRows::Image(values), count)
                } else {
                    let chw = hwc_to_chw(values, height, width, channels);
                    hand(start, ObsRows::Image(&chw), count)
                }
            })?;
        }
    }
    if let Some(e) = failed {
        return Err(e);
    }
    Ok(Streamed::Done { steps: n })
}
