//! Why a dataset file could not be read: one variant per kind of problem, every message
//! starting with the file's path and naming the key.

use std::io;
use std::path::PathBuf;

/// Why a file could not be imported. Every message starts with the file's path.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("{}: cannot read file: {source}", .path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    #[error("{}: file is empty (0 bytes)", .path.display())]
    EmptyFile { path: PathBuf },
    #[error(
        "{}: unrecognized file format: neither HDF5 nor NPZ (zip) content, \
         and the extension is not .h5/.hdf5/.npz",
        .path.display()
    )]
    UnknownFormat { path: PathBuf },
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
    #[error(
        "{}: key `{key}` has {len} steps but `observations` has {expected}",
        .path.display()
    )]
    LengthMismatch {
        path: PathBuf,
        key: String,
        len: usize,
        expected: usize,
    },
    #[error("{}: key `{key}`: {value} at index {index} (all values must be finite)", .path.display())]
    NonFinite {
        path: PathBuf,
        key: String,
        /// `NaN`, `inf` or `-inf`.
        value: &'static str,
        /// numpy-style, e.g. `[3, 5]`.
        index: String,
    },
    #[error("{}: key `{key}`: value {value} at index {index} is not a boolean (0 or 1)", .path.display())]
    NotBoolean {
        path: PathBuf,
        key: String,
        value: String,
        index: usize,
    },
    #[error("{}: dataset is empty (`observations` has 0 steps)", .path.display())]
    NoSteps { path: PathBuf },
    /// What the reader in a child process (`dataset::isolated`) said; it starts with the path.
    #[error("{0}")]
    Reported(String),
    /// The reader child ran past its time limit and was killed.
    #[error(
        "{}: reading the file took too long (over the limit of {:?}); it was stopped",
        .path.display(),
        .limit
    )]
    TooSlow {
        path: PathBuf,
        limit: std::time::Duration,
    },
    /// The key exists but its data cannot be used: unreadable, inconsistent
    /// sizes, or stored where this importer deliberately does not look.
    #[error("{}: key `{key}`: {reason}", .path.display())]
    BadKey {
        path: PathBuf,
        key: String,
        reason: String,
    },
}
