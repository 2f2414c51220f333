//! HDF5 backend of the dataset reader (files as written by h5py, e.g. D4RL).
//!
//! libhdf5 does dtype conversion, chunking and gzip itself, so every array is
//! read with one `H5Dread` straight into its final buffer. The importer runs
//! on uploaded files, so it refuses anything that would make libhdf5 read
//! other files: external/soft links, virtual datasets, external raw storage.

use std::collections::HashMap;
use std::path::Path;

use ::hdf5::dataset::Layout;
use ::hdf5::types::TypeDescriptor;
use ::hdf5::{
    Dataset, File, Group, H5Type, Hyperslab, IndexType, IterationOrder, LinkType, SliceOrIndex,
};
use ndarray::ArrayD;

use super::{ArrayInfo, Backend, Dtype, ImportError, RawDataset, alloc_vec, bad_key, flags_from};

/// Deflate cannot expand data more than about 1032:1, so a dataset whose
/// header claims more than this many bytes per stored byte is forged (or was
/// never written, which D4RL files never are). Checking that before
/// allocating keeps a tiny crafted file from requesting terabytes.
const MAX_EXPANSION: u64 = 1100;
/// Lets small datasets stored compactly or as fill values through.
const EXPANSION_SLACK: u64 = 1 << 20;

/// Reads a D4RL-layout HDF5 file.
pub fn read_hdf5(path: &Path) -> Result<RawDataset, ImportError> {
    read_hdf5_capped(path, super::cap::DEFAULT_MAX_ARRAY_BYTES)
}

/// [`read_hdf5`] refusing any array larger than `max_array_bytes` once read.
pub fn read_hdf5_capped(path: &Path, max_array_bytes: u64) -> Result<RawDataset, ImportError> {
    read_hdf5_with(path, &super::ReadOptions::capped(max_array_bytes))
}

/// [`read_hdf5`] with every reading option.
pub(super) fn read_hdf5_with(
    path: &Path,
    opts: &super::ReadOptions,
) -> Result<RawDataset, ImportError> {
    let mut backend = open(path)?;
    if super::minari::is_minari(&backend.file) {
        let mut m = super::minari::MinariBackend::new(backend)?;
        return super::assemble(&mut m, opts);
    }
    super::assemble(&mut backend, opts)
}

/// Opens an HDF5 file for reading its arrays.
pub(super) fn open(path: &Path) -> Result<Hdf5Backend<'_>, ImportError> {
    let file_len = std::fs::metadata(path)
        .map_err(|source| ImportError::Io {
            path: path.to_path_buf(),
            source,
        })?
        .len();
    // Read-only and nobody else's: no `flock` (libhdf5 1.10 takes one by default, and a
    // conflicting one fails the open with EAGAIN instead of reading).
    let file = File::with_options()
        .with_fapl(|p| p.file_locking(false))
        .open(path)
        .map_err(|e| ImportError::Corrupt {
            path: path.to_path_buf(),
            format: "HDF5",
            reason: e.to_string(),
        })?;
    Ok(Hdf5Backend {
        path,
        file,
        file_len,
        datasets: HashMap::new(),
    })
}

pub(super) struct Hdf5Backend<'a> {
    pub(super) path: &'a Path,
    pub(super) file: File,
    file_len: u64,
    /// Opened by `info`, read later.
    datasets: HashMap<String, Dataset>,
}

impl Hdf5Backend<'_> {
    /// Follows `key` ("a" or "a/b") through hard links only.
    fn open(&self, key: &str) -> Result<Option<Dataset>, ImportError> {
        let hdf5_err = |e: ::hdf5::Error| bad_key(self.path, key, e);
        let mut group = self.file.group("/").map_err(hdf5_err)?;
        let mut parts = key.split('/').peekable();
        while let Some(part) = parts.next() {
            match link_type(&group, part).map_err(hdf5_err)? {
                None => return Ok(None),
                Some(LinkType::Hard) => {}
                Some(other) => {
                    let kind = if other == LinkType::Soft {
                        "a soft link"
                    } else {
                        "an external link to another file"
                    };
                    return Err(bad_key(
                        self.path,
                        key,
                        format_args!("`{part}` is {kind}; only data stored in this file is read"),
                    ));
                }
            }
            if parts.peek().is_none() {
                return match group.dataset(part) {
                    Ok(ds) => Ok(Some(ds)),
                    Err(e) => Err(bad_key(
                        self.path,
                        key,
                        format_args!("is not a readable dataset: {e}"),
                    )),
                };
            }
            match group.group(part) {
                Ok(g) => group = g,
                // `infos` being something else just means there is no qpos/qvel.
                Err(_) => return Ok(None),
            }
        }
        Ok(None)
    }

    fn dataset(&self, key: &str) -> Result<&Dataset, ImportError> {
        self.datasets
            .get(key)
            .ok_or_else(|| bad_key(self.path, key, "read before its shape was checked"))
    }

    /// One `H5Dread` into a buffer sized from the (already checked) shape,
    /// converting from the stored type to `T` in libhdf5.
    pub(super) fn read_as<T: H5Type + Copy + Default>(
        &self,
        key: &str,
        info: &ArrayInfo,
    ) -> Result<Vec<T>, ImportError> {
        let ds = self.dataset(key)?;
        let len = info
            .len()
            .ok_or_else(|| bad_key(self.path, key, "shape overflows"))?;
        let mut buf = alloc_vec::<T>(self.path, key, len)?;
        buf.resize(len, T::default());
        let read = ds
            .read_into_raw(&mut buf)
            .map_err(|e| bad_key(self.path, key, format_args!("cannot read data: {e}")))?;
        if read != len {
            return Err(bad_key(
                self.path,
                key,
                format_args!("read {read} values, expected {len}"),
            ));
        }
        Ok(buf)
    }

    /// `key` (already checked) `rows` first-axis rows at a time, each piece one hyperslab read
    /// converted to `T` by libhdf5.
    fn stream_as<T: H5Type + Copy>(
        &self,
        key: &str,
        info: &ArrayInfo,
        rows: usize,
        f: &mut dyn FnMut(usize, &[T]) -> bool,
    ) -> Result<(), ImportError> {
        let ds = self.dataset(key)?;
        let Some((&n, rest)) = info.shape.split_first() else {
            return Err(bad_key(self.path, key, "a scalar has no rows"));
        };
        let row: usize = rest.iter().product();
        let mut start = 0;
        while start < n {
            let end = start.saturating_add(rows.max(1)).min(n);
            let mut dims = vec![SliceOrIndex::from(start..end)];
            dims.extend(rest.iter().map(|_| SliceOrIndex::from(..)));
            let piece: ArrayD<T> = ds.read_slice(Hyperslab::from(dims)).map_err(|e| {
                bad_key(
                    self.path,
                    key,
                    format_args!("cannot read rows {start}..{end}: {e}"),
                )
            })?;
            let (values, _) = piece.into_raw_vec_and_offset();
            if values.len() != (end - start) * row {
                return Err(bad_key(
                    self.path,
                    key,
                    format_args!("rows {start}..{end} came back with {} values", values.len()),
                ));
            }
            if !f(start, &values) {
                break;
            }
            start = end;
        }
        Ok(())
    }
}

impl Hdf5Backend<'_> {
    /// Whether `key` (already checked by `info`) holds one variable-length byte string per
    /// row, as h5py writes `vlen_dtype(np.uint8)` (Minari's JPEG-encoded frames).
    pub(super) fn is_byte_strings(&self, key: &str) -> bool {
        let Ok(ds) = self.dataset(key) else {
            return false;
        };
        matches!(
            ds.dtype().and_then(|t| t.to_descriptor()),
            Ok(TypeDescriptor::VarLenArray(inner))
                if matches!(*inner, TypeDescriptor::Unsigned(::hdf5::types::IntSize::U1))
        )
    }

    /// The rows of `key` as byte strings: a `[T]` array of variable-length byte strings, or
    /// the rows of a uint8 `[T, B]` array.
    pub(super) fn read_byte_rows(
        &self,
        key: &str,
        info: &ArrayInfo,
    ) -> Result<Vec<Vec<u8>>, ImportError> {
        if self.is_byte_strings(key) {
            let rows: Vec<::hdf5::types::VarLenArray<u8>> = self
                .dataset(key)?
                .read_raw()
                .map_err(|e| bad_key(self.path, key, format_args!("cannot read data: {e}")))?;
            return Ok(rows.iter().map(|r| r.as_slice().to_vec()).collect());
        }
        let width = match info.shape[..] {
            [_, b] if b > 0 => b,
            _ => return Err(bad_key(self.path, key, "is not one byte string per row")),
        };
        let flat = self.read_as::<u8>(key, info)?;
        Ok(flat.chunks(width).map(<[u8]>::to_vec).collect())
    }
}

impl Backend for Hdf5Backend<'_> {
    fn path(&self) -> &Path {
        self.path
    }

    fn key_names(&mut self) -> Vec<String> {
        self.file.member_names().unwrap_or_default()
    }

    fn info(&mut self, key: &str) -> Result<Option<ArrayInfo>, ImportError> {
        let Some(ds) = self.open(key)? else {
            return Ok(None);
        };
        let dcpl = ds.dcpl().map_err(|e| bad_key(self.path, key, e))?;
        if !matches!(
            dcpl.layout(),
            Layout::Compact | Layout::Contiguous | Layout::Chunked
        ) {
            return Err(bad_key(
                self.path,
                key,
                "is a virtual dataset mapping other files; not read",
            ));
        }
        if !dcpl.external().is_empty() {
            return Err(bad_key(
                self.path,
                key,
                "keeps its data in external files; not read",
            ));
        }
        let shape = ds.get_shape().map_err(|e| bad_key(self.path, key, e))?;
        let dtype_handle = ds.dtype().map_err(|e| bad_key(self.path, key, e))?;
        let info = ArrayInfo {
            shape,
            dtype: dtype_of(&dtype_handle),
        };

        let claimed = info
            .len()
            .and_then(|n| u64::try_from(n).ok())
            .and_then(|n| n.checked_mul(dtype_handle.size() as u64));
        let stored = ds.storage_size().min(self.file_len);
        let limit = stored
            .saturating_mul(MAX_EXPANSION)
            .saturating_add(EXPANSION_SLACK);
        match claimed {
            Some(bytes) if bytes <= limit => {}
            _ => {
                return Err(bad_key(
                    self.path,
                    key,
                    format_args!(
                        "header claims shape {:?} of {} but only {stored} bytes are stored \
                         (corrupt or forged header)",
                        info.shape, info.dtype
                    ),
                ));
            }
        }
        self.datasets.insert(key.to_owned(), ds);
        Ok(Some(info))
    }

    fn read_f32(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<f32>, ImportError> {
        self.read_as::<f32>(key, info)
    }

    fn read_u8(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<u8>, ImportError> {
        self.read_as::<u8>(key, info)
    }

    fn streams(&self, _key: &str) -> bool {
        true
    }

    fn stream_f32(
        &mut self,
        key: &str,
        info: &ArrayInfo,
        rows: usize,
        f: &mut dyn FnMut(usize, &[f32]) -> bool,
    ) -> Result<(), ImportError> {
        self.stream_as(key, info, rows, f)
    }

    fn stream_u8(
        &mut self,
        key: &str,
        info: &ArrayInfo,
        rows: usize,
        f: &mut dyn FnMut(usize, &[u8]) -> bool,
    ) -> Result<(), ImportError> {
        self.stream_as(key, info, rows, f)
    }

    fn read_flags(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<bool>, ImportError> {
        // Never read into Rust `bool`: libhdf5 fills unmatched enum values
        // with 0xff, which is not a valid bool. Integers (and h5py's bool enum)
        // go to i64, where only u64 values beyond i64::MAX clamp (and stay
        // invalid); floats go to f64, exactly.
        if let Dtype::Float { .. } = info.dtype {
            let values = self.read_as::<f64>(key, info)?;
            flags_from(self.path, key, &values, 0.0, 1.0)
        } else {
            let values = self.read_as::<i64>(key, info)?;
            flags_from(self.path, key, &values, 0, 1)
        }
    }
}

fn link_type(group: &Group, name: &str) -> ::hdf5::Result<Option<LinkType>> {
    group.find_link(IndexType::Name, IterationOrder::Native, |n, info| {
        Ok((n == name).then_some(info.link_type))
    })
}

fn dtype_of(dt: &::hdf5::Datatype) -> Dtype {
    // Sizes come from the datatype itself rather than the descriptor's size
    // enums, whose variants depend on hdf5-metno features (`f16`).
    let bytes = dt.size();
    match dt.to_descriptor() {
        Ok(TypeDescriptor::Integer(_)) => Dtype::Int {
            signed: true,
            bytes,
        },
        Ok(TypeDescriptor::Unsigned(_)) => Dtype::Int {
            signed: false,
            bytes,
        },
        Ok(TypeDescriptor::Float(_)) => Dtype::Float { bytes },
        Ok(TypeDescriptor::Boolean) => Dtype::Bool,
        Ok(other) => Dtype::Other(other.to_string()),
        // Without hdf5-metno's `f16` feature float16 has no descriptor, but
        // libhdf5 converts it to f32 fine; a 2-byte type with a conversion
        // path to f32 can only be a float.
        Err(_) if bytes == 2 && dt.conv_to::<f32>().is_some() => Dtype::Float { bytes },
        Err(e) => Dtype::Other(format!("({e})")),
    }
}
