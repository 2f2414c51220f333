//! Reading offline-RL datasets in the D4RL layout from HDF5 or NPZ files.
//!
//! Both formats go through one validation path ([`assemble`]): a backend first
//! reports the shape and dtype of every key, all of that is checked, and only
//! then is data read, each array straight into the `Vec` that ends up in
//! [`RawDataset`]. So a malformed file is rejected before large reads, and the
//! two formats produce the same error messages. No array may be larger than a
//! cap once read ([`cap`]), also checked from the headers alone.

pub mod cap;
mod error;
#[cfg(test)]
mod fuzz;
mod hdf5;
mod images;
mod minari;
mod npz;
mod stream;
#[cfg(test)]
mod tests;
mod vd4rl;

use std::fmt;
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::Path;

pub use self::error::ImportError;
pub use self::hdf5::{read_hdf5, read_hdf5_capped};
pub use self::images::{
    FrameStack, ImageLayout, attach_frames, hwc_to_chw, restack, restack_range,
};
use self::images::{channels_first, chw_to_hwc, read_frames, unstack};
pub(super) use self::npz::{NPY_MAGIC, read_npy_header_bytes};
pub use self::npz::{read_npz, read_npz_capped};
pub use self::stream::{ObsRows, StepRows, StepShape, StreamObs, Streamed, stream_steps};
pub use app::wire::ObsPart;

/// A dataset as read from a file, validated, in memory once (no extra copies).
#[derive(Debug, Clone, PartialEq)]
pub struct RawDataset {
    pub num_steps: usize,
    pub observations: Observations,
    /// `num_steps * act_dim`, row-major.
    pub actions: Vec<f32>,
    pub act_dim: usize,
    /// `num_steps`
    pub rewards: Vec<f32>,
    /// `num_steps`
    pub terminals: Vec<bool>,
    /// `num_steps`; all false when the file has no `timeouts` key (see `warnings`).
    pub timeouts: Vec<bool>,
    /// From `infos/qpos` `[N, d]`, row-major.
    pub qpos: Option<Vec<f32>>,
    pub qpos_dim: usize,
    /// From `infos/qvel` `[N, d]`, row-major.
    pub qvel: Option<Vec<f32>>,
    pub qvel_dim: usize,
    /// Image observations that were frame stacks: the observations hold each step's newest
    /// frame, and this rebuilds the stacks ([`restack`]).
    pub frame_stack: Option<FrameStack>,
    /// Rendered frames beside vector observations (`infos/frames`, uint8 `[N, H, W, C]`), for
    /// annotators to watch while the reward model reads the states.
    pub frames: Option<Frames>,
    /// Names and shapes of the observation's parts in column order (Minari's dict
    /// observations, flattened by key path, e.g. `achieved_goal` or `arm/joints`); empty when
    /// the file does not name them.
    pub obs_keys: Vec<ObsPart>,
    /// The observation after each episode's last step (Minari's T+1-th), one row per episode
    /// of [`crate::dataset::split_episodes`], in the observations' own kind; `None` when the
    /// file does not hold them (D4RL) or its episodes do not line up with the flags.
    pub final_obs: Option<Observations>,
    pub warnings: Vec<String>,
}

impl RawDataset {
    /// Vector observations and the D4RL core arrays alone (no infos, frames or keys), as a
    /// store dataset or an online run holds them.
    pub fn vectors(
        observations: Vec<f32>,
        obs_dim: usize,
        actions: Vec<f32>,
        act_dim: usize,
        rewards: Vec<f32>,
        terminals: Vec<bool>,
        timeouts: Vec<bool>,
    ) -> RawDataset {
        RawDataset {
            num_steps: rewards.len(),
            observations: Observations::Vector {
                data: observations,
                dim: obs_dim,
            },
            actions,
            act_dim,
            rewards,
            terminals,
            timeouts,
            qpos: None,
            qpos_dim: 0,
            qvel: None,
            qvel_dim: 0,
            frame_stack: None,
            frames: None,
            obs_keys: Vec::new(),
            final_obs: None,
            warnings: Vec::new(),
        }
    }
}

/// uint8 frames `[N, H, W, C]`, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Frames {
    pub data: Vec<u8>,
    pub height: usize,
    pub width: usize,
    pub channels: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Observations {
    /// `[N, d]` (a `[N]` array counts as `d = 1`) floats, row-major.
    Vector { data: Vec<f32>, dim: usize },
    /// uint8 images `[N, H, W, C]` or `[N, H, W]` (then `C = 1`), row-major.
    Image {
        data: Vec<u8>,
        height: usize,
        width: usize,
        channels: usize,
    },
}

/// How a file is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReadOptions {
    /// No array may be larger once read ([`cap`]).
    pub max_array_bytes: u64,
    pub image_layout: ImageLayout,
}

impl ReadOptions {
    pub fn capped(max_array_bytes: u64) -> Self {
        ReadOptions {
            max_array_bytes,
            image_layout: ImageLayout::Auto,
        }
    }
}

/// Reads a dataset, choosing the format from the file's first bytes, or from
/// its extension when the content is not recognized.
pub fn read_dataset(path: &Path) -> Result<RawDataset, ImportError> {
    read_dataset_capped(path, cap::DEFAULT_MAX_ARRAY_BYTES)
}

/// [`read_dataset`] refusing any array larger than `max_array_bytes` once read.
pub fn read_dataset_capped(path: &Path, max_array_bytes: u64) -> Result<RawDataset, ImportError> {
    read_dataset_with(path, &ReadOptions::capped(max_array_bytes))
}

/// [`read_dataset`] with every reading option.
pub fn read_dataset_with(path: &Path, opts: &ReadOptions) -> Result<RawDataset, ImportError> {
    if path.is_dir() {
        return vd4rl::read_folder(path, opts);
    }
    match sniff_format(path)? {
        Format::Hdf5 => hdf5::read_hdf5_with(path, opts),
        Format::Npz => npz::read_npz_with(path, opts),
    }
}

const OBSERVATIONS: &str = "observations";
const ACTIONS: &str = "actions";
const REWARDS: &str = "rewards";
const TERMINALS: &str = "terminals";
const TIMEOUTS: &str = "timeouts";
const QPOS: &str = "infos/qpos";
const QVEL: &str = "infos/qvel";
const FRAMES: &str = "infos/frames";

/// Element type of a stored array, as far as validation cares.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Dtype {
    Bool,
    Int {
        signed: bool,
        bytes: usize,
    },
    Float {
        bytes: usize,
    },
    /// Anything else; the text is the format's own name for it.
    Other(String),
}

impl Dtype {
    const UINT8: Dtype = Dtype::Int {
        signed: false,
        bytes: 1,
    };

    fn is_numeric(&self) -> bool {
        matches!(self, Dtype::Int { .. } | Dtype::Float { .. })
    }
}

impl fmt::Display for Dtype {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Dtype::Bool => f.write_str("bool"),
            Dtype::Int { signed, bytes } => {
                let prefix = if *signed { "int" } else { "uint" };
                write!(f, "{prefix}{}", bytes * 8)
            }
            Dtype::Float { bytes } => write!(f, "float{}", bytes * 8),
            Dtype::Other(name) => f.write_str(name),
        }
    }
}

/// Shape and dtype of one key, known before any of its data is read.
#[derive(Debug, Clone)]
struct ArrayInfo {
    shape: Vec<usize>,
    dtype: Dtype,
}

impl ArrayInfo {
    /// Element count; `None` when the shape's product overflows, which only a
    /// corrupt header can produce.
    fn len(&self) -> Option<usize> {
        self.shape
            .iter()
            .try_fold(1usize, |acc, &d| acc.checked_mul(d))
    }
}

/// One file format. The reads are only called after [`assemble`] validated
/// the key's [`ArrayInfo`], with that same info.
trait Backend {
    fn path(&self) -> &Path;
    /// Names of the arrays in the file, for "missing key" messages.
    fn key_names(&mut self) -> Vec<String>;
    /// `Ok(None)` when the key is absent.
    fn info(&mut self, key: &str) -> Result<Option<ArrayInfo>, ImportError>;
    /// Any numeric dtype, converted to f32.
    fn read_f32(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<f32>, ImportError>;
    /// Only called for uint8 arrays.
    fn read_u8(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<u8>, ImportError>;
    /// Whether `key` (already checked) can be read in pieces of rows ([`Backend::stream_f32`]).
    fn streams(&self, _key: &str) -> bool {
        false
    }
    /// Reads `key` (already checked, [`Backend::streams`]) `rows` first-axis rows at a time,
    /// row-major, handing each piece with the index of its first row to `f`, which returns
    /// false to stop.
    fn stream_f32(
        &mut self,
        key: &str,
        _info: &ArrayInfo,
        _rows: usize,
        _f: &mut dyn FnMut(usize, &[f32]) -> bool,
    ) -> Result<(), ImportError> {
        Err(bad_key(self.path(), key, "cannot be read in pieces"))
    }
    /// [`Backend::stream_f32`] for uint8 arrays.
    fn stream_u8(
        &mut self,
        key: &str,
        _info: &ArrayInfo,
        _rows: usize,
        _f: &mut dyn FnMut(usize, &[u8]) -> bool,
    ) -> Result<(), ImportError> {
        Err(bad_key(self.path(), key, "cannot be read in pieces"))
    }
    /// Bool, integer or float arrays whose every value must be 0 or 1.
    fn read_flags(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<bool>, ImportError>;
    /// Names and shapes of the observation's parts, in column order, where the file names
    /// them (Minari's dict observations); empty otherwise.
    fn obs_keys(&self) -> Vec<ObsPart> {
        Vec::new()
    }
    /// The observation after each episode's last step, as the file's episodes give them,
    /// once `observations` has been read; `None` when the format has no such row.
    fn final_rows(&mut self) -> Option<FinalRows> {
        None
    }
    /// Messages about how the file was read, for the import's warnings.
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
}

/// One observation row per episode of the file, in the dtype the observations were read as.
pub(super) enum FinalRows {
    F32(Vec<f32>),
    U8(Vec<u8>),
}

const NUMERIC: &str = "a float or integer type";
const FLAG: &str = "bool, or integers/floats that are 0 or 1";

enum ObsLayout {
    Vector {
        dim: usize,
    },
    Image {
        height: usize,
        width: usize,
        channels: usize,
        /// Stored `[N, C, H, W]`: turned into `[N, H, W, C]` once read.
        channels_first: bool,
    },
}

/// What [`plan`] found out about a file from its headers alone: every key checked, nothing
/// read yet.
struct Plan {
    path: std::path::PathBuf,
    n: usize,
    obs: ArrayInfo,
    obs_layout: ObsLayout,
    act: ArrayInfo,
    act_dim: usize,
    rew: ArrayInfo,
    term: ArrayInfo,
    tout: Option<ArrayInfo>,
    qpos: Option<ArrayInfo>,
    qpos_dim: usize,
    qvel: Option<ArrayInfo>,
    qvel_dim: usize,
    frames: Option<ArrayInfo>,
    warnings: Vec<String>,
}

/// Validates every key's shape and dtype, then reads the data.
fn assemble<B: Backend>(b: &mut B, opts: &ReadOptions) -> Result<RawDataset, ImportError> {
    let plan = plan(b, opts, true)?;
    read_planned(b, opts, plan)
}

/// Checks every key's shape and dtype from the headers. `obs_whole`: the observations will be
/// held whole, so the size cap applies to them too (a streamed read holds one piece).
fn plan<B: Backend>(b: &mut B, opts: &ReadOptions, obs_whole: bool) -> Result<Plan, ImportError> {
    let max_array_bytes = opts.max_array_bytes;
    let path = b.path().to_path_buf();
    let mut warnings = Vec::new();

    let obs = require(b, OBSERVATIONS)?;
    let act = require(b, ACTIONS)?;
    let rew = require(b, REWARDS)?;
    let term = require(b, TERMINALS)?;
    let tout = b.info(TIMEOUTS)?;
    let qpos = b.info(QPOS)?;
    let qvel = b.info(QVEL)?;
    let frames = b.info(FRAMES)?;
    // Before any other check, so that no message depends on a bomb's other arrays.
    let image = obs.dtype == Dtype::UINT8 && obs.shape.len() > 2;
    let sizes = [
        (OBSERVATIONS, Some(&obs), if image { 1 } else { 4 }),
        (ACTIONS, Some(&act), 4),
        (REWARDS, Some(&rew), 4),
        (TERMINALS, Some(&term), 1),
        (TIMEOUTS, tout.as_ref(), 1),
        (QPOS, qpos.as_ref(), 4),
        (QVEL, qvel.as_ref(), 4),
        (FRAMES, frames.as_ref(), 1),
    ];
    for (key, info, out_bytes) in sizes {
        if key == OBSERVATIONS && !obs_whole {
            continue;
        }
        if let Some(info) = info {
            cap::check(&path, key, info, out_bytes, max_array_bytes)?;
        }
    }

    let obs_layout = match (&obs.dtype, obs.shape.as_slice()) {
        (&Dtype::UINT8, &[_, height, width]) => ObsLayout::Image {
            height,
            width,
            channels: 1,
            channels_first: false,
        },
        (&Dtype::UINT8, &[_, a, b, c]) => {
            let channels_first = channels_first(&path, OBSERVATIONS, &obs, opts.image_layout)?;
            let (height, width, channels) = if channels_first { (b, c, a) } else { (a, b, c) };
            ObsLayout::Image {
                height,
                width,
                channels,
                channels_first,
            }
        }
        (dtype, _) if !dtype.is_numeric() => {
            return Err(bad_dtype(&path, OBSERVATIONS, dtype, NUMERIC));
        }
        (_, &[_]) => ObsLayout::Vector { dim: 1 },
        (_, &[_, dim]) => ObsLayout::Vector { dim },
        _ => {
            return Err(bad_shape(
                &path,
                OBSERVATIONS,
                &obs,
                "[N, d], [N], or uint8 images [N, H, W] / [N, H, W, C]",
            ));
        }
    };
    let has_zero_dim = obs.shape.iter().skip(1).any(|&d| d == 0);
    if has_zero_dim {
        return Err(bad_shape(
            &path,
            OBSERVATIONS,
            &obs,
            "no zero-sized dimension after the first",
        ));
    }
    let n = obs.shape.first().copied().unwrap_or(0);
    if n == 0 {
        return Err(ImportError::NoSteps { path });
    }

    let act_dim = feature_dim(&path, ACTIONS, &act, n)?;
    check_column(&path, REWARDS, &rew, n, false)?;
    check_column(&path, TERMINALS, &term, n, true)?;
    if let Some(t) = &tout {
        check_column(&path, TIMEOUTS, t, n, true)?;
    } else {
        warnings.push(format!(
            "no `{TIMEOUTS}` key: every step's timeout is set to false"
        ));
    }
    let qpos_dim = qpos
        .as_ref()
        .map(|i| feature_dim(&path, QPOS, i, n))
        .transpose()?
        .unwrap_or(0);
    let qvel_dim = qvel
        .as_ref()
        .map(|i| feature_dim(&path, QVEL, i, n))
        .transpose()?
        .unwrap_or(0);
    Ok(Plan {
        path,
        n,
        obs,
        obs_layout,
        act,
        act_dim,
        rew,
        term,
        tout,
        qpos,
        qpos_dim,
        qvel,
        qvel_dim,
        frames,
        warnings,
    })
}

/// Reads every array of a checked file.
fn read_planned<B: Backend>(
    b: &mut B,
    opts: &ReadOptions,
    plan: Plan,
) -> Result<RawDataset, ImportError> {
    let Plan {
        path,
        n,
        obs,
        obs_layout,
        act,
        act_dim,
        rew,
        term,
        tout,
        qpos,
        qpos_dim,
        qvel,
        qvel_dim,
        frames,
        mut warnings,
    } = plan;
    let mut frame_stack = None;
    let observations = match obs_layout {
        ObsLayout::Vector { dim } => {
            let data = b.read_f32(OBSERVATIONS, &obs)?;
            check_finite(&path, OBSERVATIONS, &data, &obs)?;
            Observations::Vector { data, dim }
        }
        ObsLayout::Image {
            height,
            width,
            channels,
            channels_first,
        } => {
            let mut data = b.read_u8(OBSERVATIONS, &obs)?;
            let mut channels = channels;
            if channels_first && channels > 1 && opts.image_layout != ImageLayout::Nchw {
                let (newest, stack) = unstack(&data, channels, height * width);
                // A frame stack breaks rarely (episode starts); colour channels nearly always.
                let chosen = opts.image_layout == ImageLayout::Stack;
                if chosen || stack.breaks.len() * 4 <= n {
                    warnings.push(format!(
                        "`{OBSERVATIONS}` holds stacks of {channels} frames: each step's newest \
                         frame is stored, and the stacks are rebuilt from it ({} breaks)",
                        stack.breaks.len()
                    ));
                    data = newest;
                    channels = 1;
                    frame_stack = Some(stack);
                }
            }
            if channels_first && channels > 1 {
                data = chw_to_hwc(&data, height, width, channels);
            }
            Observations::Image {
                data,
                height,
                width,
                channels,
            }
        }
    };
    let actions = read_checked_f32(b, ACTIONS, &act)?;
    let rewards = read_checked_f32(b, REWARDS, &rew)?;
    let terminals = b.read_flags(TERMINALS, &term)?;
    let timeouts = match &tout {
        Some(t) => b.read_flags(TIMEOUTS, t)?,
        None => vec![false; n],
    };
    let qpos = qpos.map(|i| read_checked_f32(b, QPOS, &i)).transpose()?;
    let qvel = qvel.map(|i| read_checked_f32(b, QVEL, &i)).transpose()?;
    let frames = frames
        .map(|info| read_frames(b, FRAMES, &info, n, &obs_layout, opts.image_layout))
        .transpose()?;
    let rows = b.final_rows();
    let had_rows = rows.is_some();
    let final_obs = final_obs(
        rows,
        &observations,
        frame_stack.is_some(),
        &terminals,
        &timeouts,
    );
    if had_rows && final_obs.is_none() {
        warnings.push(
            "the episodes' final observations do not line up with the episode flags: not kept \
             (an export writes each episode's last observation again)"
                .into(),
        );
    }
    warnings.extend(b.notes());

    Ok(RawDataset {
        num_steps: n,
        observations,
        actions,
        act_dim,
        rewards,
        terminals,
        timeouts,
        qpos,
        qpos_dim,
        qvel,
        qvel_dim,
        frame_stack,
        frames,
        obs_keys: b.obs_keys(),
        final_obs,
        warnings,
    })
}

/// The file's final rows as [`RawDataset::final_obs`]: kept when there is one per episode of
/// the flags and the observations were stored as read (an unstacked or reordered image's row
/// would need the same treatment, which no format that has final rows needs).
fn final_obs(
    rows: Option<FinalRows>,
    obs: &Observations,
    stacked: bool,
    terminals: &[bool],
    timeouts: &[bool],
) -> Option<Observations> {
    let n = terminals.len();
    let episodes = (0..n)
        .filter(|&i| terminals[i] || timeouts[i] || i + 1 == n)
        .count();
    match (rows?, obs) {
        (FinalRows::F32(data), Observations::Vector { dim, .. })
            if data.len() == episodes * dim =>
        {
            Some(Observations::Vector { data, dim: *dim })
        }
        (
            FinalRows::U8(data),
            &Observations::Image {
                height,
                width,
                channels,
                ..
            },
        ) if !stacked && data.len() == episodes * height * width * channels => {
            Some(Observations::Image {
                data,
                height,
                width,
                channels,
            })
        }
        _ => None,
    }
}

fn require<B: Backend>(b: &mut B, key: &str) -> Result<ArrayInfo, ImportError> {
    match b.info(key)? {
        Some(info) => Ok(info),
        None => {
            let names = b.key_names();
            let present = if names.is_empty() {
                "none".to_owned()
            } else {
                names.join(", ")
            };
            Err(ImportError::MissingKey {
                path: b.path().to_path_buf(),
                key: key.to_owned(),
                present,
            })
        }
    }
}

/// Checks a numeric `[N, d]` or `[N]` array and returns `d`.
fn feature_dim(path: &Path, key: &str, info: &ArrayInfo, n: usize) -> Result<usize, ImportError> {
    if !info.dtype.is_numeric() {
        return Err(bad_dtype(path, key, &info.dtype, NUMERIC));
    }
    let (len, dim) = match *info.shape.as_slice() {
        [len] => (len, 1),
        [len, dim] if dim > 0 => (len, dim),
        _ => return Err(bad_shape(path, key, info, "[N, d] with d >= 1, or [N]")),
    };
    check_len(path, key, len, n)?;
    Ok(dim)
}

/// Checks a per-step scalar, `[N]` or `[N, 1]`.
fn check_column(
    path: &Path,
    key: &str,
    info: &ArrayInfo,
    n: usize,
    flags: bool,
) -> Result<(), ImportError> {
    if flags && !(info.dtype.is_numeric() || info.dtype == Dtype::Bool) {
        return Err(bad_dtype(path, key, &info.dtype, FLAG));
    }
    if !flags && !info.dtype.is_numeric() {
        return Err(bad_dtype(path, key, &info.dtype, NUMERIC));
    }
    let len = match *info.shape.as_slice() {
        [len] | [len, 1] => len,
        _ => return Err(bad_shape(path, key, info, "[N] or [N, 1]")),
    };
    check_len(path, key, len, n)
}

fn check_len(path: &Path, key: &str, len: usize, n: usize) -> Result<(), ImportError> {
    if len == n {
        Ok(())
    } else {
        Err(ImportError::LengthMismatch {
            path: path.to_path_buf(),
            key: key.to_owned(),
            len,
            expected: n,
        })
    }
}

fn read_checked_f32<B: Backend>(
    b: &mut B,
    key: &str,
    info: &ArrayInfo,
) -> Result<Vec<f32>, ImportError> {
    let data = b.read_f32(key, info)?;
    check_finite(b.path(), key, &data, info)?;
    Ok(data)
}

/// Rejects NaN and infinities. Float64 values beyond the f32 range were turned
/// into infinities by the conversion, so they are caught here too.
fn check_finite(path: &Path, key: &str, data: &[f32], info: &ArrayInfo) -> Result<(), ImportError> {
    check_finite_from(path, key, data, info, 0)
}

/// [`check_finite`] of a piece of the array that starts at flat index `first`.
fn check_finite_from(
    path: &Path,
    key: &str,
    data: &[f32],
    info: &ArrayInfo,
    first: usize,
) -> Result<(), ImportError> {
    let Some(at) = data.iter().position(|v| !v.is_finite()) else {
        return Ok(());
    };
    let flat = first + at;
    let value = match data.get(at) {
        Some(v) if v.is_nan() => "NaN",
        Some(v) if *v < 0.0 => "-inf",
        _ => "inf",
    };
    Err(ImportError::NonFinite {
        path: path.to_path_buf(),
        key: key.to_owned(),
        value,
        index: numpy_index(flat, &info.shape),
    })
}

/// Formats a row-major flat index as numpy would print the multi-index.
fn numpy_index(mut flat: usize, shape: &[usize]) -> String {
    let mut parts = vec![0usize; shape.len()];
    for (part, &dim) in parts.iter_mut().zip(shape).rev() {
        if dim > 0 {
            *part = flat % dim;
            flat /= dim;
        }
    }
    let parts: Vec<String> = parts.iter().map(ToString::to_string).collect();
    format!("[{}]", parts.join(", "))
}

/// Reads one stored flag: only 0 and 1 are booleans. The error is the
/// offending value, formatted for the message.
fn flag_value<T: PartialEq + fmt::Display>(value: T, zero: T, one: T) -> Result<bool, String> {
    if value == zero {
        Ok(false)
    } else if value == one {
        Ok(true)
    } else {
        Err(value.to_string())
    }
}

/// `index` is the flat index, which for `[N]` and `[N, 1]` is the step.
fn not_boolean(path: &Path, key: &str, index: usize, value: String) -> ImportError {
    ImportError::NotBoolean {
        path: path.to_path_buf(),
        key: key.to_owned(),
        value,
        index,
    }
}

fn flags_from<T: Copy + PartialEq + fmt::Display>(
    path: &Path,
    key: &str,
    values: &[T],
    zero: T,
    one: T,
) -> Result<Vec<bool>, ImportError> {
    values
        .iter()
        .enumerate()
        .map(|(i, &v)| flag_value(v, zero, one).map_err(|s| not_boolean(path, key, i, s)))
        .collect()
}

fn bad_dtype(path: &Path, key: &str, dtype: &Dtype, expected: &'static str) -> ImportError {
    ImportError::UnsupportedDtype {
        path: path.to_path_buf(),
        key: key.to_owned(),
        dtype: dtype.to_string(),
        expected,
    }
}

fn bad_shape(path: &Path, key: &str, info: &ArrayInfo, expected: &'static str) -> ImportError {
    ImportError::BadShape {
        path: path.to_path_buf(),
        key: key.to_owned(),
        shape: info.shape.clone(),
        expected,
    }
}

fn bad_key(path: &Path, key: &str, reason: impl fmt::Display) -> ImportError {
    ImportError::BadKey {
        path: path.to_path_buf(),
        key: key.to_owned(),
        reason: reason.to_string(),
    }
}

/// Allocates an exactly sized buffer, reporting failure instead of aborting:
/// sizes come from file headers, and even validated ones can exceed memory.
fn alloc_vec<T>(path: &Path, key: &str, len: usize) -> Result<Vec<T>, ImportError> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        bad_key(
            path,
            key,
            format_args!("not enough memory for {len} elements"),
        )
    })?;
    Ok(v)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Format {
    Hdf5,
    Npz,
}

const HDF5_SIGNATURE: &[u8; 8] = b"\x89HDF\r\n\x1a\n";

pub(crate) fn sniff_format(path: &Path) -> Result<Format, ImportError> {
    let io_err = |source| ImportError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut file = File::open(path).map_err(io_err)?;
    let file_len = file.metadata().map_err(io_err)?.len();
    if file_len == 0 {
        return Err(ImportError::EmptyFile {
            path: path.to_path_buf(),
        });
    }
    let head = read_prefix(&mut file, 0).map_err(io_err)?;
    if head.starts_with(HDF5_SIGNATURE) {
        return Ok(Format::Hdf5);
    }
    // An empty archive has only an end-of-central-directory record.
    if head.starts_with(b"PK\x03\x04") || head.starts_with(b"PK\x05\x06") {
        return Ok(Format::Npz);
    }
    // HDF5 allows a user block before the superblock, whose size is a power
    // of two from 512 bytes on.
    let mut offset = 512u64;
    while offset < file_len && offset <= 1 << 30 {
        if read_prefix(&mut file, offset).map_err(io_err)? == HDF5_SIGNATURE {
            return Ok(Format::Hdf5);
        }
        offset *= 2;
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("h5" | "hdf5" | "hdf" | "he5") => Ok(Format::Hdf5),
        Some("npz") => Ok(Format::Npz),
        _ => Err(ImportError::UnknownFormat {
            path: path.to_path_buf(),
        }),
    }
}

/// Up to 8 bytes at `offset`; fewer near the end of the file.
fn read_prefix(file: &mut File, offset: u64) -> io::Result<Vec<u8>> {
    file.seek(SeekFrom::Start(offset))?;
    let mut buf = Vec::with_capacity(8);
    file.take(8).read_to_end(&mut buf)?;
    Ok(buf)
}
