//! Writing datasets back out in the D4RL layout.
//!
//! [`write_relabeled`] gives researchers their own file back with `rewards`
//! replaced by the learned per-step reward; everything else (other keys,
//! groups, attributes, dtypes, shapes, chunking, compression, key order) must
//! survive untouched, and the files are large (1M steps), so nothing but the
//! rewards is ever decoded:
//!
//! - HDF5: the source is copied byte for byte, then libhdf5 overwrites the
//!   `rewards` dataset in place, converting f32 to the stored type and
//!   re-running the dataset's own filters. The rest of the file is untouched
//!   by construction. (Rewritten chunks may not fit in their old place, so
//!   the copy can grow by up to the size of the `rewards` data.)
//! - NPZ: every other member is copied still compressed
//!   (`ZipWriter::raw_copy_file`), in the original order; a new `rewards.npy`
//!   is written at the original position, with the original `.npy` header
//!   bytes (same dtype, byte order, shape) and compression method.
//!
//! [`write_new`] writes a fresh file for datasets that exist only in the store, and
//! [`write_minari`] a Minari dataset folder from the same arrays ([`minari`]).
//!
//! Every write goes to a temporary file in the output's directory, which is
//! fsynced and then renamed over `out`: after a crash or an error, `out` is
//! either absent, its old self, or the complete new file, and no temporary
//! file is left behind on error (a crash can leave a `.<name>.*.tmp`).
//!
//! Errors start with the file's path and name the key, like the reader's
//! (`super::source`) messages.

pub mod minari;
#[cfg(test)]
mod tests;

pub use minari::{MinariLayout, MinariWritten, minari_id, write_minari};

use super::source::{NPY_MAGIC, read_npy_header_bytes};
use std::fs::{self, File};
use std::io::{self, BufReader, BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use ::hdf5::dataset::Layout;
use ::hdf5::plist::group_create::LinkCreationOrder;
use ::hdf5::types::TypeDescriptor;
use ::hdf5::{Group, H5Type, IndexType, IterationOrder, LinkType};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

/// Why a file could not be written. Every message starts with a file's path
/// (the source for problems found in it, otherwise `out`) and names the key.
#[derive(Debug, thiserror::Error)]
pub enum RelabelError {
    #[error("{}: {action}: {source}", .path.display())]
    Io {
        path: PathBuf,
        /// What was being done, e.g. "cannot read".
        action: &'static str,
        #[source]
        source: io::Error,
    },
    #[error("{}: file is empty (0 bytes)", .path.display())]
    EmptyFile { path: PathBuf },
    #[error(
        "{}: unrecognized file format: neither HDF5 nor NPZ (zip) content",
        .path.display()
    )]
    UnknownFormat { path: PathBuf },
    /// `out`'s extension does not match the format being written.
    #[error(
        "{}: the output is {format} (like its source), so its extension must be {expected}",
        .path.display()
    )]
    ExtensionMismatch {
        path: PathBuf,
        format: &'static str,
        expected: &'static str,
    },
    #[error(
        "{}: cannot tell the output format from the extension (expected .hdf5, .h5 or .npz)",
        .path.display()
    )]
    UnknownExtension { path: PathBuf },
    #[error("{}: not a readable {format} file (truncated or corrupt?): {reason}", .path.display())]
    Corrupt {
        path: PathBuf,
        format: &'static str,
        reason: String,
    },
    #[error("{}: required key `{key}` is missing (keys present: {present})", .path.display())]
    MissingKey {
        path: PathBuf,
        key: String,
        present: String,
    },
    #[error("{}: key `{key}`: unsupported dtype {dtype} (expected {expected})", .path.display())]
    UnsupportedDtype {
        path: PathBuf,
        key: String,
        dtype: String,
        expected: &'static str,
    },
    #[error("{}: key `{key}`: wrong shape {shape:?} (expected {expected})", .path.display())]
    BadShape {
        path: PathBuf,
        key: String,
        shape: Vec<usize>,
        expected: &'static str,
    },
    /// The number of rewards given differs from the steps in the source.
    #[error(
        "{}: key `{key}` has {expected} steps but {given} rewards were given",
        .path.display()
    )]
    LengthMismatch {
        path: PathBuf,
        key: String,
        given: usize,
        expected: usize,
    },
    /// A given value that cannot be stored (NaN, infinite, out of range).
    #[error("{}: key `{key}`: value at index {index} {reason}", .path.display())]
    BadValue {
        path: PathBuf,
        key: String,
        index: usize,
        reason: String,
    },
    /// The source's key exists but cannot be relabeled safely or at all.
    #[error("{}: key `{key}`: {reason}", .path.display())]
    BadKey {
        path: PathBuf,
        key: String,
        reason: String,
    },
    /// [`Arrays`] whose lengths or dimensions do not fit together.
    #[error("{}: key `{key}`: {reason}", .path.display())]
    BadArray {
        path: PathBuf,
        key: String,
        reason: String,
    },
    #[error("{}: cannot write key `{key}`: {reason}", .path.display())]
    WriteKey {
        path: PathBuf,
        key: String,
        reason: String,
    },
    #[error("{}: cannot write file: {reason}", .path.display())]
    WriteFile { path: PathBuf, reason: String },
}

/// Writes `out` = `src` with the `rewards` array replaced by `rewards`.
///
/// `rewards.len()` must equal the number of steps, the first dimension of
/// `rewards` in `src`. Its shape (`[N]` or `[N, 1]`) and float dtype are kept
/// (f32 stays f32, f64 stays f64, float16 stays float16); every other key,
/// group, attribute, dtype, shape, chunking/compression and the key order are
/// kept. The format comes from `src`'s content (HDF5 signature, also after a
/// user block, or zip), and `out`'s extension must match it (`.hdf5`/`.h5` or
/// `.npz`). Values must be finite, as the importer requires. `out` may be
/// `src`, which is then replaced atomically.
pub fn write_relabeled(src: &Path, out: &Path, rewards: &[f32]) -> Result<(), RelabelError> {
    if src.is_dir() {
        return relabel_vd4rl(src, out, rewards);
    }
    let format = sniff_format(src)?;
    if Format::from_extension(out) != Some(format) {
        return Err(RelabelError::ExtensionMismatch {
            path: out.to_path_buf(),
            format: format.name(),
            expected: format.extensions(),
        });
    }
    match format {
        Format::Hdf5 => relabel_hdf5(src, out, rewards),
        Format::Npz => relabel_npz(src, out, rewards),
    }
}

/// A dataset held only in the store, for [`write_new`]. All arrays are
/// row-major, `N` = `rewards.len()` steps.
#[derive(Debug, Clone, Copy)]
pub struct Arrays<'a> {
    /// `N * prod(obs_shape)` floats; ignored when `frames_u8` is given.
    pub observations: &'a [f32],
    /// Per-step shape, e.g. `[17]`, or `[84, 84, 3]` for images.
    pub obs_shape: &'a [usize],
    /// Image observations, `N * prod(obs_shape)` bytes: written as uint8
    /// `observations` `[N, *obs_shape]` instead of the floats.
    pub frames_u8: Option<&'a [u8]>,
    /// `N * act_dim`.
    pub actions: &'a [f32],
    pub act_dim: usize,
    /// `N`; its length defines the number of steps.
    pub rewards: &'a [f32],
    pub terminals: &'a [bool],
    pub timeouts: &'a [bool],
    /// `(data, dim)`: `N * dim` values, written as `infos/qpos` `[N, dim]`.
    pub qpos: Option<(&'a [f32], usize)>,
    /// `(data, dim)`: `N * dim` values, written as `infos/qvel` `[N, dim]`.
    pub qvel: Option<(&'a [f32], usize)>,
}

/// Writes a new D4RL-layout file from arrays: HDF5 (gzip, chunked) for
/// `.hdf5`/`.h5`, NPZ (deflated, like `np.savez_compressed`) for `.npz`.
///
/// Keys, in this order: `observations` (float32, or uint8 frames),
/// `actions`, `rewards` (float32 `[N]`), `terminals`, `timeouts` (bool `[N]`),
/// then `infos/qpos`, `infos/qvel` (float32 `[N, d]`) when given. HDF5 groups
/// track link creation order, so h5py lists the keys in that order too.
pub fn write_new(out: &Path, a: &Arrays) -> Result<(), RelabelError> {
    let format = Format::from_extension(out).ok_or_else(|| RelabelError::UnknownExtension {
        path: out.to_path_buf(),
    })?;
    let columns = plan_columns(out, a)?;
    match format {
        Format::Hdf5 => new_hdf5(out, &columns),
        Format::Npz => new_npz(out, &columns),
    }
}

const REWARDS: &str = "rewards";
const FLOAT_DTYPES: &str = "float16, float32 or float64";
const COLUMN_SHAPES: &str = "[N] or [N, 1]";

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Hdf5,
    Npz,
}

impl Format {
    fn name(self) -> &'static str {
        match self {
            Format::Hdf5 => "HDF5",
            Format::Npz => "NPZ",
        }
    }

    fn extensions(self) -> &'static str {
        match self {
            Format::Hdf5 => ".hdf5 or .h5",
            Format::Npz => ".npz",
        }
    }

    fn from_extension(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "hdf5" | "h5" => Some(Format::Hdf5),
            "npz" => Some(Format::Npz),
            _ => None,
        }
    }
}

const HDF5_SIGNATURE: &[u8; 8] = b"\x89HDF\r\n\x1a\n";

/// The format from the content alone: the extension of a source says
/// nothing about what a user uploaded.
fn sniff_format(path: &Path) -> Result<Format, RelabelError> {
    let io_err = |source| RelabelError::Io {
        path: path.to_path_buf(),
        action: "cannot read",
        source,
    };
    let mut file = File::open(path).map_err(io_err)?;
    let file_len = file.metadata().map_err(io_err)?.len();
    if file_len == 0 {
        return Err(RelabelError::EmptyFile {
            path: path.to_path_buf(),
        });
    }
    let head = read_prefix(&mut file, 0).map_err(io_err)?;
    if head.starts_with(HDF5_SIGNATURE) {
        return Ok(Format::Hdf5);
    }
    // An empty archive has only an end-of-central-directory record; it then
    // fails as "no `rewards`", which is the useful message.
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
    Err(RelabelError::UnknownFormat {
        path: path.to_path_buf(),
    })
}

/// Up to 8 bytes at `offset`; fewer near the end of the file.
fn read_prefix(file: &mut File, offset: u64) -> io::Result<Vec<u8>> {
    file.seek(SeekFrom::Start(offset))?;
    let mut buf = Vec::with_capacity(8);
    file.take(8).read_to_end(&mut buf)?;
    Ok(buf)
}

// ---------------------------------------------------------------------------
// Shared checks and the atomic write.

fn check_len(src: &Path, steps: usize, given: usize) -> Result<(), RelabelError> {
    if steps == given {
        Ok(())
    } else {
        Err(RelabelError::LengthMismatch {
            path: src.to_path_buf(),
            key: REWARDS.to_owned(),
            given,
            expected: steps,
        })
    }
}

/// Rejects values the stored type cannot hold, before anything is written.
/// NaN and infinities are refused for every dtype because the importer
/// refuses them: a relabeled file must be importable again.
fn check_values(
    out: &Path,
    key: &str,
    values: &[f32],
    float_bytes: usize,
) -> Result<(), RelabelError> {
    let bad = |index: usize, reason: String| RelabelError::BadValue {
        path: out.to_path_buf(),
        key: key.to_owned(),
        index,
        reason,
    };
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        let v = values.get(index).copied().unwrap_or(f32::NAN);
        return Err(bad(index, format!("is {v} (all values must be finite)")));
    }
    if float_bytes == 2 {
        // Beyond ±65504 (after rounding) float16 has only infinities.
        if let Some(index) = values
            .iter()
            .position(|&v| f32_to_f16(v) & 0x7fff == 0x7c00)
        {
            let v = values.get(index).copied().unwrap_or_default();
            return Err(bad(
                index,
                format!("is {v}, beyond the range of the stored float16 dtype (±65504)"),
            ));
        }
    }
    Ok(())
}

/// The folder `out` goes into, and the name prefix of a temporary file or folder beside it: a
/// dot keeps the half-written one out of plain `ls` and of globs like `*.h5`; the name part
/// is bounded to stay under NAME_MAX.
fn temp_beside(out: &Path) -> (&Path, String) {
    let dir = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name: String = out
        .file_name()
        .map(|n| n.to_string_lossy().chars().take(64).collect())
        .unwrap_or_default();
    (dir, format!(".{name}."))
}

/// Runs `write` on a fresh temporary file next to `out` (given by path, for
/// libhdf5, and as an open file), then fsyncs and renames it to `out`. On
/// any error the temporary file is removed and `out` is left as it was.
fn atomic_write(
    out: &Path,
    write: impl FnOnce(&Path, &mut File) -> Result<(), RelabelError>,
) -> Result<(), RelabelError> {
    let (dir, prefix) = temp_beside(out);
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // tempfile's default 0600 would make the result private; 0666 (less
    // the umask) is what `File::create` gives.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(|source| RelabelError::Io {
            path: dir.to_path_buf(),
            action: "cannot create a temporary file in this directory",
            source,
        })?;
    let tmp_path = tmp.path().to_path_buf();
    write(&tmp_path, tmp.as_file_mut())?;
    // Syncing through this descriptor also covers what libhdf5 wrote through
    // its own: fsync applies to the file, not the descriptor.
    tmp.as_file()
        .sync_all()
        .map_err(|source| RelabelError::Io {
            path: out.to_path_buf(),
            action: "cannot sync the written data to disk",
            source,
        })?;
    tmp.persist(out).map_err(|e| RelabelError::Io {
        path: out.to_path_buf(),
        action: "cannot rename the finished temporary file to this path",
        source: e.error,
    })?;
    // Makes the rename itself durable. Best effort: the data is already
    // synced and in place, and reporting an error now would claim a failure
    // while the complete new file sits at `out` (some filesystems cannot
    // fsync a directory at all).
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

fn io_err(path: &Path, action: &'static str) -> impl FnOnce(io::Error) -> RelabelError {
    let path = path.to_path_buf();
    move |source| RelabelError::Io {
        path,
        action,
        source,
    }
}

fn bad_key(path: &Path, key: &str, reason: impl std::fmt::Display) -> RelabelError {
    RelabelError::BadKey {
        path: path.to_path_buf(),
        key: key.to_owned(),
        reason: reason.to_string(),
    }
}

fn write_key_err(path: &Path, key: &str, reason: impl std::fmt::Display) -> RelabelError {
    RelabelError::WriteKey {
        path: path.to_path_buf(),
        key: key.to_owned(),
        reason: reason.to_string(),
    }
}

fn write_file_err(path: &Path, reason: impl std::fmt::Display) -> RelabelError {
    RelabelError::WriteFile {
        path: path.to_path_buf(),
        reason: reason.to_string(),
    }
}

fn present_keys(names: Vec<String>) -> String {
    if names.is_empty() {
        "none".to_owned()
    } else {
        names.join(", ")
    }
}

// ---------------------------------------------------------------------------
// HDF5 relabel.

/// What the source's `rewards` datasets allow: D4RL's one, or a Minari file's one per
/// episode (`episode_{i}/rewards` in id order, empty episodes left out, as the reader
/// concatenates them), each with its steps.
struct Hdf5Rewards {
    keys: Vec<(String, usize)>,
    steps: usize,
    /// The narrowest float type among them.
    float_bytes: usize,
}

fn relabel_hdf5(src: &Path, out: &Path, rewards: &[f32]) -> Result<(), RelabelError> {
    // Everything that can be checked on the source is, so that bad input
    // fails before a possibly large copy.
    let info = inspect_hdf5(src)?;
    check_len(src, info.steps, rewards.len())?;
    check_values(out, REWARDS, rewards, info.float_bytes)?;
    atomic_write(out, |tmp_path, tmp| {
        let mut source = File::open(src).map_err(io_err(src, "cannot read"))?;
        // On Linux this is copy_file_range: no user-space buffer, and a
        // reflink where the filesystem can.
        io::copy(&mut source, tmp)
            .map_err(io_err(out, "cannot copy the source into a temporary file"))?;
        let file = ::hdf5::File::with_options()
            .with_fapl(|p| p.file_locking(false))
            .open_rw(tmp_path)
            .map_err(|e| write_file_err(out, format_args!("cannot reopen the copy: {e}")))?;
        // The dataset handles must be gone before the file is closed, or
        // libhdf5 (weak close degree) would keep the file open past close.
        let mut written = Ok(());
        let mut at = 0;
        for (key, steps) in &info.keys {
            let part = &rewards[at..at + steps];
            at += steps;
            if let Err(e) = file.dataset(key).and_then(|ds| ds.write_raw(part)) {
                written = Err(write_key_err(out, key, e));
                break;
            }
        }
        let closed = file.close();
        written?;
        closed.map_err(|e| write_file_err(out, format_args!("cannot close: {e}")))
    })
}

fn inspect_hdf5(src: &Path) -> Result<Hdf5Rewards, RelabelError> {
    let file = ::hdf5::File::with_options()
        .with_fapl(|p| p.file_locking(false))
        .open(src)
        .map_err(|e| RelabelError::Corrupt {
            path: src.to_path_buf(),
            format: "HDF5",
            reason: e.to_string(),
        })?;
    let names = file.member_names().unwrap_or_default();
    let episode = |n: &str| {
        n.strip_prefix("episode_")
            .and_then(|i| i.parse::<u64>().ok())
    };
    if !names.iter().any(|n| n == REWARDS) && names.iter().any(|n| episode(n).is_some()) {
        let mut eps: Vec<(u64, String)> = names
            .iter()
            .filter_map(|n| episode(n).map(|i| (i, n.clone())))
            .collect();
        eps.sort();
        let (mut keys, mut float_bytes, mut steps) = (Vec::new(), 8, 0);
        for (_, ep) in eps {
            let key = format!("{ep}/{REWARDS}");
            if link_type(&file, &ep).map_err(|e| bad_key(src, &key, e))? != Some(LinkType::Hard) {
                return Err(bad_key(
                    src,
                    &key,
                    "its episode is a link; writing through it would change another key or file",
                ));
            }
            let group = file.group(&ep).map_err(|e| bad_key(src, &key, e))?;
            let (n, bytes) = inspect_rewards(src, &group, REWARDS, &key)?;
            float_bytes = float_bytes.min(bytes);
            if n > 0 {
                keys.push((key, n));
                steps += n;
            }
        }
        return Ok(Hdf5Rewards {
            keys,
            steps,
            float_bytes,
        });
    }
    let (steps, float_bytes) = inspect_rewards(src, &file, REWARDS, REWARDS)?;
    Ok(Hdf5Rewards {
        keys: vec![(REWARDS.to_owned(), steps)],
        steps,
        float_bytes,
    })
}

/// Checks that `name` in `group` (`key` in the file) is a float rewards column that can be
/// overwritten in place; returns its steps and float size.
fn inspect_rewards(
    src: &Path,
    group: &Group,
    name: &str,
    key: &str,
) -> Result<(usize, usize), RelabelError> {
    let key_err = |e: ::hdf5::Error| bad_key(src, key, e);
    // Writing goes through links, so only a hard link is safe: a soft link
    // would rewrite another key, an external link another file.
    match link_type(group, name).map_err(key_err)? {
        None => {
            return Err(RelabelError::MissingKey {
                path: src.to_path_buf(),
                key: key.to_owned(),
                present: present_keys(group.member_names().unwrap_or_default()),
            });
        }
        Some(LinkType::Hard) => {}
        Some(LinkType::Soft) => {
            return Err(bad_key(
                src,
                key,
                "is a soft link to another key; writing through it would change that key",
            ));
        }
        Some(_) => {
            return Err(bad_key(
                src,
                key,
                "is an external link; writing through it would change another file",
            ));
        }
    }
    let ds = group
        .dataset(name)
        .map_err(|e| bad_key(src, key, format_args!("is not a dataset: {e}")))?;
    let dcpl = ds.dcpl().map_err(key_err)?;
    if !matches!(
        dcpl.layout(),
        Layout::Compact | Layout::Contiguous | Layout::Chunked
    ) {
        return Err(bad_key(
            src,
            key,
            "is a virtual dataset mapping other files; writing it would change them",
        ));
    }
    if !dcpl.external().is_empty() {
        return Err(bad_key(
            src,
            key,
            "keeps its data in external files; writing it would change them",
        ));
    }
    let links = ds.loc_info().map_err(key_err)?.num_links;
    if links > 1 {
        return Err(bad_key(
            src,
            key,
            format_args!(
                "its data is also linked under {} other name(s); writing it would change those keys too",
                links - 1
            ),
        ));
    }
    let dtype = ds.dtype().map_err(key_err)?;
    let float_bytes = dtype.size();
    let is_float = match dtype.to_descriptor() {
        Ok(TypeDescriptor::Float(_)) => true,
        // Without hdf5-metno's `f16` feature float16 has no descriptor, but
        // libhdf5 converts it fine; a 2-byte type with a conversion path
        // from f32 can only be a float.
        Err(_) => float_bytes == 2 && dtype.conv_from::<f32>().is_some(),
        Ok(_) => false,
    };
    if !is_float {
        return Err(RelabelError::UnsupportedDtype {
            path: src.to_path_buf(),
            key: key.to_owned(),
            dtype: describe_h5_dtype(&dtype),
            expected: FLOAT_DTYPES,
        });
    }
    let shape = ds.get_shape().map_err(key_err)?;
    let steps = match *shape.as_slice() {
        [n] | [n, 1] => n,
        _ => {
            return Err(RelabelError::BadShape {
                path: src.to_path_buf(),
                key: key.to_owned(),
                shape,
                expected: COLUMN_SHAPES,
            });
        }
    };
    Ok((steps, float_bytes))
}

fn link_type(group: &Group, name: &str) -> ::hdf5::Result<Option<LinkType>> {
    group.find_link(IndexType::Name, IterationOrder::Native, |n, info| {
        Ok((n == name).then_some(info.link_type))
    })
}

/// numpy-style names for messages.
fn describe_h5_dtype(dt: &::hdf5::Datatype) -> String {
    let bits = dt.size() * 8;
    match dt.to_descriptor() {
        Ok(TypeDescriptor::Integer(_)) => format!("int{bits}"),
        Ok(TypeDescriptor::Unsigned(_)) => format!("uint{bits}"),
        Ok(TypeDescriptor::Boolean) => "bool".to_owned(),
        Ok(other) => other.to_string(),
        Err(e) => format!("({e})"),
    }
}

// ---------------------------------------------------------------------------
// NPZ relabel.

type Archive = ZipArchive<BufReader<File>>;

/// The source's `rewards.npy` member, as far as rewriting it needs.
struct NpyRewards {
    index: usize,
    /// The zip member name, kept exactly.
    name: String,
    /// Magic, version, length and header dict, copied verbatim into the new
    /// member: the same dtype, byte order and shape, by construction.
    header: Vec<u8>,
    steps: usize,
    codec: FloatCodec,
}

/// A float element as stored in an `.npy`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct FloatCodec {
    bytes: usize,
    little_endian: bool,
}

/// Elements encoded per write.
const BATCH: usize = 8192;

fn relabel_npz(src: &Path, out: &Path, rewards: &[f32]) -> Result<(), RelabelError> {
    rewrite_npz(src, out, REWARDS, rewards, false)
}

/// Rewrites member `key` of `src` with `values` into `out`; with `keep_first`, its first
/// element stays as it was (byte for byte) and `values` are the rest.
fn rewrite_npz(
    src: &Path,
    out: &Path,
    key: &str,
    values: &[f32],
    keep_first: bool,
) -> Result<(), RelabelError> {
    let rewards = values;
    let file = File::open(src).map_err(io_err(src, "cannot read"))?;
    let mut zip = ZipArchive::new(BufReader::new(file)).map_err(|e| RelabelError::Corrupt {
        path: src.to_path_buf(),
        format: "NPZ (zip)",
        reason: e.to_string(),
    })?;
    let member = inspect_npz(src, &mut zip, key)?;
    let kept = usize::from(keep_first);
    check_len(src, member.steps.saturating_sub(kept), rewards.len())?;
    check_values(out, key, rewards, member.codec.bytes)?;
    let first = if keep_first {
        let mut entry = zip
            .by_index(member.index)
            .map_err(|e| bad_key(src, key, format_args!("cannot open archive member: {e}")))?;
        let mut head = vec![0u8; member.header.len() + member.codec.bytes];
        entry
            .read_exact(&mut head)
            .map_err(|e| bad_key(src, key, format_args!("cannot read: {e}")))?;
        head.split_off(member.header.len())
    } else {
        Vec::new()
    };
    atomic_write(out, |_, tmp| {
        let mut w = ZipWriter::new(BufWriter::new(tmp));
        for index in 0..zip.len() {
            let entry = zip.by_index_raw(index).map_err(|e| {
                bad_key(
                    src,
                    &format!("#{index}"),
                    format_args!("cannot open archive member: {e}"),
                )
            })?;
            if index != member.index {
                let key = npz_key(entry.name()).to_owned();
                w.raw_copy_file(entry).map_err(|e| {
                    write_key_err(out, &key, format_args!("copying the member: {e}"))
                })?;
                continue;
            }
            // Same method, timestamp and permissions as the original member.
            let total = member.header.len() as u64 + (member.steps * member.codec.bytes) as u64;
            let options = entry.options().large_file(needs_zip64(total));
            drop(entry);
            let err = |e: &dyn std::fmt::Display| write_key_err(out, key, e);
            w.start_file(member.name.as_str(), options)
                .map_err(|e| err(&e))?;
            w.write_all(&member.header).map_err(|e| err(&e))?;
            w.write_all(&first).map_err(|e| err(&e))?;
            write_floats(&mut w, member.codec, rewards).map_err(|e| err(&e))?;
        }
        w.set_raw_comment(zip.comment().into());
        let mut buf = w
            .finish()
            .map_err(|e| write_file_err(out, format_args!("finishing the archive: {e}")))?;
        buf.flush()
            .map_err(io_err(out, "cannot write the temporary file"))
    })
}

/// A V-D4RL episode folder (`super::source` reads it as one dataset): each episode file is
/// written to the folder `out` with its `reward` entries 1..=T replaced, in the reader's order
/// (file names sorted), entry 0 (the reset's placeholder) and every other member kept as they
/// were. Each file is replaced atomically; the lengths are checked before any is written.
fn relabel_vd4rl(src: &Path, out: &Path, rewards: &[f32]) -> Result<(), RelabelError> {
    let mut files: Vec<PathBuf> = fs::read_dir(src)
        .map_err(io_err(src, "cannot list the folder"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "npz") && p.is_file())
        .collect();
    files.sort();
    let mut steps = Vec::with_capacity(files.len());
    for f in &files {
        let file = File::open(f).map_err(io_err(f, "cannot read"))?;
        let mut zip = ZipArchive::new(BufReader::new(file)).map_err(|e| RelabelError::Corrupt {
            path: f.clone(),
            format: "NPZ (zip)",
            reason: e.to_string(),
        })?;
        steps.push(inspect_npz(f, &mut zip, "reward")?.steps.saturating_sub(1));
    }
    check_len(src, steps.iter().sum(), rewards.len())?;
    fs::create_dir_all(out).map_err(io_err(out, "cannot create the folder"))?;
    let mut at = 0;
    for (f, n) in files.iter().zip(steps) {
        let name = f.file_name().unwrap_or_default();
        rewrite_npz(f, &out.join(name), "reward", &rewards[at..at + n], true)?;
        at += n;
    }
    Ok(())
}

/// Whether a member of about `size` bytes needs zip64 records. Deflate can
/// expand incompressible data slightly, hence the margin.
fn needs_zip64(size: u64) -> bool {
    size.saturating_add(size / 64).saturating_add(1 << 16) >= u64::from(u32::MAX)
}

/// np.load's key for a member: the name without `.npy`.
fn npz_key(name: &str) -> &str {
    name.strip_suffix(".npy").unwrap_or(name)
}

fn inspect_npz(src: &Path, zip: &mut Archive, key: &str) -> Result<NpyRewards, RelabelError> {
    // np.savez names members "<key>.npy"; np.load also accepts a bare name.
    let Some(index) = zip
        .index_for_name(&format!("{key}.npy"))
        .or_else(|| zip.index_for_name(key))
    else {
        let names = zip.file_names().map(|n| npz_key(n).to_owned()).collect();
        return Err(RelabelError::MissingKey {
            path: src.to_path_buf(),
            key: key.to_owned(),
            present: present_keys(names),
        });
    };
    let err = |reason: &dyn std::fmt::Display| bad_key(src, key, reason);
    let mut entry = zip
        .by_index(index)
        .map_err(|e| err(&format_args!("cannot open archive member: {e}")))?;
    let compression = entry.compression();
    if !matches!(
        compression,
        CompressionMethod::Stored | CompressionMethod::Deflated
    ) {
        return Err(err(&format_args!(
            "member uses zip compression {compression:?}; only stored and deflated members can be rewritten"
        )));
    }
    let name = entry.name().to_owned();
    let size = entry.size();
    let header = read_npy_header_bytes(&mut entry).map_err(|e| err(&e))?;
    drop(entry);
    let dict = header_dict(&header).map_err(|e| err(&e))?;
    let descr = dict_value(dict, "descr").ok_or_else(|| err(&"npy header has no 'descr'"))?;
    let descr = match quoted(descr) {
        Some(d) => d,
        None => {
            return Err(RelabelError::UnsupportedDtype {
                path: src.to_path_buf(),
                key: key.to_owned(),
                dtype: "a structured dtype".to_owned(),
                expected: FLOAT_DTYPES,
            });
        }
    };
    let codec = float_codec(descr).ok_or_else(|| RelabelError::UnsupportedDtype {
        path: src.to_path_buf(),
        key: key.to_owned(),
        dtype: format!("'{descr}'"),
        expected: FLOAT_DTYPES,
    })?;
    let shape = dict_value(dict, "shape")
        .and_then(parse_shape)
        .ok_or_else(|| err(&"npy header has no readable 'shape'"))?;
    // Fortran order is irrelevant here: [N] and [N, 1] have one element order.
    let steps = match *shape.as_slice() {
        [n] | [n, 1] => n,
        _ => {
            return Err(RelabelError::BadShape {
                path: src.to_path_buf(),
                key: key.to_owned(),
                shape,
                expected: COLUMN_SHAPES,
            });
        }
    };
    let expected = steps
        .checked_mul(codec.bytes)
        .and_then(|b| u64::try_from(b).ok())
        .and_then(|b| b.checked_add(header.len() as u64));
    if expected != Some(size) {
        return Err(err(&format_args!(
            "npy header describes {steps} values of '{descr}' but the member holds {} bytes of data \
             (truncated or corrupt)",
            size.saturating_sub(header.len() as u64)
        )));
    }
    Ok(NpyRewards {
        index,
        name,
        header,
        steps,
        codec,
    })
}

/// The header dict's text (after magic, version and length).
fn header_dict(header: &[u8]) -> Result<&str, String> {
    let start = match header.get(6) {
        Some(1) => 10,
        _ => 12,
    };
    let bytes = header.get(start..).unwrap_or_default();
    std::str::from_utf8(bytes).map_err(|_| "npy header is not text".to_owned())
}

/// The text after `'key':` in a header dict (numpy writes a Python dict
/// literal with single quotes; double quotes are accepted too).
fn dict_value<'h>(dict: &'h str, key: &str) -> Option<&'h str> {
    for quote in ['\'', '"'] {
        let pattern = format!("{quote}{key}{quote}");
        if let Some(pos) = dict.find(&pattern) {
            let rest = dict.get(pos + pattern.len()..)?.trim_start();
            return rest.strip_prefix(':').map(str::trim_start);
        }
    }
    None
}

/// A leading quoted string; `None` for anything else (a structured dtype's list).
fn quoted(text: &str) -> Option<&str> {
    let quote = text.chars().next().filter(|c| *c == '\'' || *c == '"')?;
    let rest = text.get(1..)?;
    let end = rest.find(quote)?;
    rest.get(..end)
}

/// A leading Python tuple of integers, like `(1000,)` or `(1000, 1)`.
fn parse_shape(text: &str) -> Option<Vec<usize>> {
    let inner = text.strip_prefix('(')?;
    let inner = inner.get(..inner.find(')')?)?;
    inner
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.trim_end_matches('L').parse().ok())
        .collect()
}

/// Maps a float type string like `<f4` to its codec.
fn float_codec(descr: &str) -> Option<FloatCodec> {
    let native_le = cfg!(target_endian = "little");
    let (little_endian, rest) = match descr.chars().next() {
        Some('<') => (true, descr.get(1..)?),
        Some('>') => (false, descr.get(1..)?),
        Some('=' | '|') => (native_le, descr.get(1..)?),
        _ => (native_le, descr),
    };
    let bytes = match rest {
        "f2" | "e" => 2,
        "f4" | "f" => 4,
        "f8" | "d" => 8,
        _ => return None,
    };
    Some(FloatCodec {
        bytes,
        little_endian,
    })
}

/// Encodes `values` in batches, so memory stays small for any length.
fn write_floats(w: &mut impl Write, codec: FloatCodec, values: &[f32]) -> io::Result<()> {
    let mut buf = Vec::with_capacity(BATCH * codec.bytes);
    for batch in values.chunks(BATCH) {
        buf.clear();
        for &v in batch {
            match (codec.bytes, codec.little_endian) {
                (2, true) => buf.extend_from_slice(&f32_to_f16(v).to_le_bytes()),
                (2, false) => buf.extend_from_slice(&f32_to_f16(v).to_be_bytes()),
                (8, true) => buf.extend_from_slice(&f64::from(v).to_le_bytes()),
                (8, false) => buf.extend_from_slice(&f64::from(v).to_be_bytes()),
                (_, true) => buf.extend_from_slice(&v.to_le_bytes()),
                (_, false) => buf.extend_from_slice(&v.to_be_bytes()),
            }
        }
        w.write_all(&buf)?;
    }
    Ok(())
}

/// IEEE 754 single to half precision, rounding to nearest, ties to even
/// (as numpy's `astype(np.float16)`); overflow gives infinity.
fn f32_to_f16(x: f32) -> u16 {
    let bits = x.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    let exp = (bits >> 23) & 0xff;
    let mant = bits & 0x7f_ffff;
    if exp == 0xff {
        let nan = if mant != 0 { 0x200 } else { 0 };
        return sign | 0x7c00 | nan;
    }
    if exp >= 143 {
        // 2^16 and up: beyond the largest half exponent.
        return sign | 0x7c00;
    }
    if exp >= 113 {
        // Normal half: rebias the exponent, keep 10 mantissa bits. A carry
        // out of the mantissa correctly bumps the exponent (up to infinity).
        let half = ((exp - 112) << 10) | (mant >> 13);
        let rest = mant & 0x1fff;
        let round_up = rest > 0x1000 || (rest == 0x1000 && half & 1 == 1);
        return sign | (half + u32::from(round_up)) as u16;
    }
    // Subnormal half (or zero): the value in units of 2^-24.
    let shift = 126 - exp;
    if shift >= 25 {
        // Below 2^-25, or exactly half of the smallest subnormal with an
        // even (zero) result: rounds to zero.
        return sign;
    }
    let full = mant | 0x80_0000;
    let half = full >> shift;
    let rest = full & ((1 << shift) - 1);
    let halfway = 1 << (shift - 1);
    let round_up = rest > halfway || (rest == halfway && half & 1 == 1);
    sign | (half + u32::from(round_up)) as u16
}

// ---------------------------------------------------------------------------
// New files.

/// One key of a new file, validated.
struct Column<'a> {
    /// Full key, `infos/qpos` for nested ones.
    key: &'static str,
    /// Including the step dimension.
    shape: Vec<usize>,
    data: ColumnData<'a>,
}

enum ColumnData<'a> {
    F32(&'a [f32]),
    U8(&'a [u8]),
    Bool(&'a [bool]),
}

impl ColumnData<'_> {
    fn len(&self) -> usize {
        match self {
            ColumnData::F32(d) => d.len(),
            ColumnData::U8(d) => d.len(),
            ColumnData::Bool(d) => d.len(),
        }
    }

    fn item_bytes(&self) -> usize {
        match self {
            ColumnData::F32(_) => 4,
            ColumnData::U8(_) | ColumnData::Bool(_) => 1,
        }
    }

    fn npy_descr(&self) -> &'static str {
        match self {
            ColumnData::F32(_) => "<f4",
            ColumnData::U8(_) => "|u1",
            ColumnData::Bool(_) => "|b1",
        }
    }
}

/// Checks every length and dimension against the steps and lays the keys
/// out in D4RL order.
fn plan_columns<'a>(out: &Path, a: &Arrays<'a>) -> Result<Vec<Column<'a>>, RelabelError> {
    let bad = |key: &str, reason: String| RelabelError::BadArray {
        path: out.to_path_buf(),
        key: key.to_owned(),
        reason,
    };
    let n = a.rewards.len();
    if n == 0 {
        // The importer refuses empty datasets; a file it cannot read back
        // is of no use.
        return Err(bad(REWARDS, "no steps (0 rewards given)".to_owned()));
    }
    check_values(out, REWARDS, a.rewards, 4)?;
    if a.obs_shape.is_empty() || a.obs_shape.contains(&0) {
        return Err(bad(
            "observations",
            format!(
                "per-step shape {:?} must have at least one dimension and no zeros",
                a.obs_shape
            ),
        ));
    }
    let per_step = a
        .obs_shape
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d));
    let need_len = |key: &str, len: usize, per: Option<usize>, what: &str| {
        let needed = per.and_then(|p| p.checked_mul(n));
        if needed == Some(len) {
            Ok(())
        } else {
            let needed =
                needed.map_or_else(|| "more than fit in memory".to_owned(), |v| v.to_string());
            Err(bad(
                key,
                format!("{len} values given, but {n} steps × {what} needs {needed}"),
            ))
        }
    };
    let mut shape = vec![n];
    shape.extend_from_slice(a.obs_shape);
    let obs_what = format!("per-step shape {:?}", a.obs_shape);
    let observations = match a.frames_u8 {
        Some(frames) => {
            need_len("observations", frames.len(), per_step, &obs_what)?;
            ColumnData::U8(frames)
        }
        None => {
            need_len("observations", a.observations.len(), per_step, &obs_what)?;
            check_values(out, "observations", a.observations, 4)?;
            ColumnData::F32(a.observations)
        }
    };
    let mut columns = vec![Column {
        key: "observations",
        shape,
        data: observations,
    }];

    let matrix = |key: &'static str, data: &'a [f32], dim: usize| {
        if dim == 0 {
            return Err(bad(key, "dimension must be at least 1".to_owned()));
        }
        need_len(key, data.len(), Some(dim), &format!("dim {dim}"))?;
        check_values(out, key, data, 4)?;
        Ok(Column {
            key,
            shape: vec![n, dim],
            data: ColumnData::F32(data),
        })
    };
    columns.push(matrix("actions", a.actions, a.act_dim)?);
    columns.push(Column {
        key: REWARDS,
        shape: vec![n],
        data: ColumnData::F32(a.rewards),
    });
    for (key, flags) in [("terminals", a.terminals), ("timeouts", a.timeouts)] {
        need_len(key, flags.len(), Some(1), "1 flag")?;
        columns.push(Column {
            key,
            shape: vec![n],
            data: ColumnData::Bool(flags),
        });
    }
    if let Some((data, dim)) = a.qpos {
        columns.push(matrix("infos/qpos", data, dim)?);
    }
    if let Some((data, dim)) = a.qvel {
        columns.push(matrix("infos/qvel", data, dim)?);
    }
    Ok(columns)
}

/// gzip level, as h5py's `compression="gzip"` default.
const GZIP_LEVEL: u8 = 4;
/// Bytes per chunk: large enough for gzip to work well and for few chunk
/// index entries, small enough that reading a few steps stays cheap.
const CHUNK_BYTES: usize = 256 << 10;

fn new_hdf5(out: &Path, columns: &[Column]) -> Result<(), RelabelError> {
    atomic_write(out, |tmp_path, _| {
        // Creation order is tracked so that h5py lists keys in D4RL order
        // rather than alphabetically.
        // No `flock`: the temporary file is nobody else's, and a child process forked
        // meanwhile (the dataset reader, a test's Python) would inherit the descriptor and
        // keep the lock after close, failing the next opener with EAGAIN.
        let file = ::hdf5::File::with_options()
            .with_fapl(|p| p.file_locking(false))
            .with_fcpl(|p| p.link_creation_order(LinkCreationOrder::Indexed))
            .create(tmp_path)
            .map_err(|e| write_file_err(out, format_args!("cannot create: {e}")))?;
        let written = write_h5_columns(out, &file, columns);
        let closed = file.close();
        written?;
        closed.map_err(|e| write_file_err(out, format_args!("cannot close: {e}")))
    })
}

fn write_h5_columns(
    out: &Path,
    file: &::hdf5::File,
    columns: &[Column],
) -> Result<(), RelabelError> {
    let mut infos: Option<Group> = None;
    for col in columns {
        let err = |e: ::hdf5::Error| write_key_err(out, col.key, e);
        let (group, name) = match col.key.split_once('/') {
            Some((group_name, name)) => {
                if infos.is_none() {
                    let g = file
                        .create_group_builder()
                        .with_gcpl(|p| p.link_creation_order(LinkCreationOrder::Indexed))
                        .create(group_name)
                        .map_err(err)?;
                    infos = Some(g);
                }
                match &infos {
                    Some(g) => (g, name),
                    None => return Err(write_key_err(out, col.key, "group was not created")),
                }
            }
            None => (&**file, col.key),
        };
        let chunk = chunk_shape(&col.shape, col.data.item_bytes());
        match col.data {
            ColumnData::F32(d) => h5_dataset(group, name, &col.shape, chunk, d),
            ColumnData::U8(d) => h5_dataset(group, name, &col.shape, chunk, d),
            ColumnData::Bool(d) => h5_dataset(group, name, &col.shape, chunk, d),
        }
        .map_err(err)?;
    }
    Ok(())
}

fn h5_dataset<T: H5Type>(
    group: &Group,
    name: &str,
    shape: &[usize],
    chunk: Vec<usize>,
    data: &[T],
) -> ::hdf5::Result<()> {
    let ds = group
        .new_dataset::<T>()
        .chunk(chunk)
        .deflate(GZIP_LEVEL)
        // h5py's default: no timestamps, so equal data gives equal files.
        .obj_track_times(false)
        .shape(shape)
        .create(name)?;
    ds.write_raw(data)
}

/// Whole rows, about [`CHUNK_BYTES`] per chunk.
fn chunk_shape(shape: &[usize], item_bytes: usize) -> Vec<usize> {
    let row_bytes = shape
        .iter()
        .skip(1)
        .fold(item_bytes, |acc, &d| acc.saturating_mul(d))
        .max(1);
    let steps = shape.first().copied().unwrap_or(1);
    let rows = (CHUNK_BYTES / row_bytes).clamp(1, steps.max(1));
    let mut chunk = shape.to_vec();
    if let Some(first) = chunk.first_mut() {
        *first = rows;
    }
    chunk
}

fn new_npz(out: &Path, columns: &[Column]) -> Result<(), RelabelError> {
    atomic_write(out, |_, tmp| {
        let mut w = ZipWriter::new(BufWriter::new(tmp));
        for col in columns {
            let err = |e: &dyn std::fmt::Display| write_key_err(out, col.key, e);
            let header = npy_header(col.data.npy_descr(), &col.shape).map_err(|e| err(&e))?;
            let total = header.len() as u64 + (col.data.len() * col.data.item_bytes()) as u64;
            let options = SimpleFileOptions::default()
                .compression_method(CompressionMethod::Deflated)
                .large_file(needs_zip64(total));
            w.start_file(format!("{}.npy", col.key), options)
                .map_err(|e| err(&e))?;
            w.write_all(&header).map_err(|e| err(&e))?;
            match col.data {
                ColumnData::F32(d) => write_floats(
                    &mut w,
                    FloatCodec {
                        bytes: 4,
                        little_endian: true,
                    },
                    d,
                ),
                ColumnData::U8(d) => w.write_all(d),
                ColumnData::Bool(d) => write_bools(&mut w, d),
            }
            .map_err(|e| err(&e))?;
        }
        let mut buf = w
            .finish()
            .map_err(|e| write_file_err(out, format_args!("finishing the archive: {e}")))?;
        buf.flush()
            .map_err(io_err(out, "cannot write the temporary file"))
    })
}

fn write_bools(w: &mut impl Write, flags: &[bool]) -> io::Result<()> {
    let mut buf = Vec::with_capacity(BATCH);
    for batch in flags.chunks(BATCH) {
        buf.clear();
        buf.extend(batch.iter().map(|&b| u8::from(b)));
        w.write_all(&buf)?;
    }
    Ok(())
}

/// A version 1.0 `.npy` header as numpy writes it: C order, padded with
/// spaces and a newline so the data starts at a multiple of 64 bytes.
fn npy_header(descr: &str, shape: &[usize]) -> Result<Vec<u8>, String> {
    let dims: Vec<String> = shape.iter().map(ToString::to_string).collect();
    let shape_text = match dims.as_slice() {
        [one] => format!("({one},)"),
        _ => format!("({})", dims.join(", ")),
    };
    let dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_text}, }}");
    let unpadded = NPY_MAGIC.len() + 2 + 2 + dict.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    let header_len = u16::try_from(dict.len() + pad + 1)
        .map_err(|_| format!("npy header for shape {shape:?} is too long"))?;
    let mut header = Vec::with_capacity(unpadded + pad);
    header.extend_from_slice(NPY_MAGIC);
    header.extend_from_slice(&[1, 0]);
    header.extend_from_slice(&header_len.to_le_bytes());
    header.extend_from_slice(dict.as_bytes());
    header.resize(header.len() + pad, b' ');
    header.push(b'\n');
    Ok(header)
}
