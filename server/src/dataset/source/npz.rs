//! NPZ backend of the dataset reader (`np.savez` / `np.savez_compressed`).
//!
//! The archive is opened with the `zip` crate (v2, which has deflate here;
//! ndarray-npy's own `NpzReader` is built without it, so it cannot open
//! `savez_compressed` files). ndarray-npy only parses each member's `.npy`
//! header; the data is decoded here, element by element from a small
//! buffer into the final `Vec`, so that any stored dtype becomes f32 in one
//! pass and Fortran-order arrays come out row-major without a second copy.
//!
//! Every size from a header is checked against the sizes the zip directory
//! states, and those against the file's length, before anything is allocated.

use std::collections::HashMap;
use std::convert::Infallible;
use std::fs::File;
use std::io::{self, BufReader, Read};
use std::path::Path;

use ndarray_npy::npy::header::Header;
use zip::read::ZipFile;
use zip::{CompressionMethod, ZipArchive};

use super::{
    ArrayInfo, Backend, Dtype, ImportError, RawDataset, alloc_vec, bad_key, flag_value, not_boolean,
};

pub(in crate::dataset) const NPY_MAGIC: &[u8; 6] = b"\x93NUMPY";
/// numpy writes headers of a few hundred bytes and by default refuses to
/// load ones over 10 000; this bounds the header buffer.
const MAX_HEADER_LEN: usize = 1 << 16;
/// Deflate cannot expand data more than about 1032:1.
const MAX_DEFLATE_RATIO: u64 = 1100;
/// Elements decoded per read.
const BATCH: usize = 8192;

/// Reads a D4RL-layout `.npz` archive.
pub fn read_npz(path: &Path) -> Result<RawDataset, ImportError> {
    read_npz_capped(path, super::cap::DEFAULT_MAX_ARRAY_BYTES)
}

/// [`read_npz`] refusing any array larger than `max_array_bytes` once read.
pub fn read_npz_capped(path: &Path, max_array_bytes: u64) -> Result<RawDataset, ImportError> {
    read_npz_with(path, &super::ReadOptions::capped(max_array_bytes))
}

/// [`read_npz`] with every reading option. A zip of `.npz` files (a V-D4RL episode folder,
/// zipped for upload) is read as that folder.
pub(super) fn read_npz_with(
    path: &Path,
    opts: &super::ReadOptions,
) -> Result<RawDataset, ImportError> {
    let mut backend = open(path)?;
    if super::vd4rl::is_episode_zip(&backend.zip) {
        return super::vd4rl::read_zip(path, backend.zip, opts);
    }
    super::assemble(&mut backend, opts)
}

/// Opens an `.npz` archive for reading its arrays.
pub(super) fn open(path: &Path) -> Result<NpzBackend<'_>, ImportError> {
    let io_err = |source| ImportError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(path).map_err(io_err)?;
    let file_len = file.metadata().map_err(io_err)?.len();
    let zip = ZipArchive::new(BufReader::new(file)).map_err(|e| ImportError::Corrupt {
        path: path.to_path_buf(),
        format: "NPZ (zip)",
        reason: e.to_string(),
    })?;
    Ok(NpzBackend {
        path,
        zip,
        file_len,
        members: HashMap::new(),
    })
}

pub(super) type Archive = ZipArchive<BufReader<File>>;

pub(super) struct NpzBackend<'a> {
    path: &'a Path,
    pub(super) zip: Archive,
    file_len: u64,
    /// Filled by `info`, used by the reads.
    members: HashMap<String, Member>,
}

/// A parsed and size-checked `.npy` member.
struct Member {
    index: usize,
    /// Bytes of magic, version and header before the data.
    data_offset: u64,
    shape: Vec<usize>,
    dtype: Dtype,
    little_endian: bool,
    fortran: bool,
}

/// Decodes a member whose elements are the primitive `$src`, in the member's
/// byte order, mapping each through `$conv` (which returns a `Result`).
macro_rules! decode_prim {
    ($r:expr, $m:expr, $out:expr, $src:ty, $conv:expr) => {
        decode_prim!(decode, $r, $m, $out, $src, $conv)
    };
    ($dec:ident, $r:expr, $m:expr, $out:expr, $src:ty, $conv:expr) => {{
        const N: usize = std::mem::size_of::<$src>();
        let conv = $conv;
        if $m.little_endian {
            $dec::<N, _, _>($r, $m, $out, |b| conv(<$src>::from_le_bytes(b)))
        } else {
            $dec::<N, _, _>($r, $m, $out, |b| conv(<$src>::from_be_bytes(b)))
        }
    }};
}

/// Decodes a numeric member as f32 with `$dec` (`decode` or `decode_pieces`); `None` for a
/// dtype this reader cannot decode.
macro_rules! decode_f32 {
    ($dec:ident, $r:expr, $m:expr, $out:expr) => {
        match $m.dtype {
            Dtype::Float { bytes: 2 } => {
                Some(decode_prim!($dec, $r, $m, $out, u16, |v| ok(f16_to_f32(v))))
            }
            Dtype::Float { bytes: 4 } => Some(decode_prim!($dec, $r, $m, $out, f32, ok)),
            Dtype::Float { bytes: 8 } => {
                Some(decode_prim!($dec, $r, $m, $out, f64, |v| ok(v as f32)))
            }
            Dtype::Int {
                signed: true,
                bytes: 1,
            } => Some(decode_prim!($dec, $r, $m, $out, i8, |v| ok(f32::from(v)))),
            Dtype::Int {
                signed: true,
                bytes: 2,
            } => Some(decode_prim!($dec, $r, $m, $out, i16, |v| ok(f32::from(v)))),
            Dtype::Int {
                signed: true,
                bytes: 4,
            } => Some(decode_prim!($dec, $r, $m, $out, i32, |v| ok(v as f32))),
            Dtype::Int {
                signed: true,
                bytes: 8,
            } => Some(decode_prim!($dec, $r, $m, $out, i64, |v| ok(v as f32))),
            Dtype::Int {
                signed: false,
                bytes: 1,
            } => Some(decode_prim!($dec, $r, $m, $out, u8, |v| ok(f32::from(v)))),
            Dtype::Int {
                signed: false,
                bytes: 2,
            } => Some(decode_prim!($dec, $r, $m, $out, u16, |v| ok(f32::from(v)))),
            Dtype::Int {
                signed: false,
                bytes: 4,
            } => Some(decode_prim!($dec, $r, $m, $out, u32, |v| ok(v as f32))),
            Dtype::Int {
                signed: false,
                bytes: 8,
            } => Some(decode_prim!($dec, $r, $m, $out, u64, |v| ok(v as f32))),
            _ => None,
        }
    };
}

impl Backend for NpzBackend<'_> {
    fn path(&self) -> &Path {
        self.path
    }

    fn key_names(&mut self) -> Vec<String> {
        self.zip
            .file_names()
            .map(|n| n.strip_suffix(".npy").unwrap_or(n).to_owned())
            .collect()
    }

    fn info(&mut self, key: &str) -> Result<Option<ArrayInfo>, ImportError> {
        // np.savez names members "<key>.npy"; accept the bare name as np.load does.
        let Some(index) = self
            .zip
            .index_for_name(&format!("{key}.npy"))
            .or_else(|| self.zip.index_for_name(key))
        else {
            return Ok(None);
        };
        let member = parse_member(&mut self.zip, self.path, self.file_len, key, index)?;
        let info = ArrayInfo {
            shape: member.shape.clone(),
            dtype: member.dtype.clone(),
        };
        self.members.insert(key.to_owned(), member);
        Ok(Some(info))
    }

    fn read_f32(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<f32>, ImportError> {
        let path = self.path;
        let m = member(&self.members, path, key)?;
        let out = alloc_vec(path, key, elements(path, key, info)?)?;
        let mut r = open_data(&mut self.zip, path, key, m)?;
        let result =
            decode_f32!(decode, &mut r, m, out).ok_or_else(|| unexpected_dtype(path, key, m))?;
        result.map_err(|e| e.into_import_error(path, key, |never| match never {}))
    }

    fn streams(&self, key: &str) -> bool {
        // A Fortran-order member does not store its rows one after another.
        self.members
            .get(key)
            .is_some_and(|m| !m.fortran || m.shape.len() <= 1)
    }

    fn stream_f32(
        &mut self,
        key: &str,
        info: &ArrayInfo,
        rows: usize,
        f: &mut dyn FnMut(usize, &[f32]) -> bool,
    ) -> Result<(), ImportError> {
        let path = self.path;
        let m = member(&self.members, path, key)?;
        let out = Pieces::for_rows(path, key, m, info, rows, f)?;
        let mut r = open_data(&mut self.zip, path, key, m)?;
        let result = decode_f32!(decode_pieces, &mut r, m, out)
            .ok_or_else(|| unexpected_dtype(path, key, m))?;
        result.map_err(|e| e.into_import_error(path, key, |never| match never {}))
    }

    fn stream_u8(
        &mut self,
        key: &str,
        info: &ArrayInfo,
        rows: usize,
        f: &mut dyn FnMut(usize, &[u8]) -> bool,
    ) -> Result<(), ImportError> {
        let path = self.path;
        let m = member(&self.members, path, key)?;
        if m.dtype != Dtype::UINT8 {
            return Err(unexpected_dtype(path, key, m));
        }
        let out = Pieces::for_rows(path, key, m, info, rows, f)?;
        let mut r = open_data(&mut self.zip, path, key, m)?;
        decode_pieces::<1, _, Infallible>(&mut r, m, out, |[b]| Ok(b))
            .map_err(|e| e.into_import_error(path, key, |never| match never {}))
    }

    fn read_u8(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<u8>, ImportError> {
        let path = self.path;
        let m = member(&self.members, path, key)?;
        if m.dtype != Dtype::UINT8 {
            return Err(unexpected_dtype(path, key, m));
        }
        let len = elements(path, key, info)?;
        let mut out = alloc_vec(path, key, len)?;
        let mut r = open_data(&mut self.zip, path, key, m)?;
        let result = if m.fortran {
            decode::<1, _, Infallible>(&mut r, m, out, |[b]| Ok(b))
        } else {
            // Bytes need no conversion: read them in place.
            out.resize(len, 0);
            r.read_exact(&mut out)
                .map_err(DecodeError::Io)
                .and_then(|()| expect_eof(&mut r).map_err(DecodeError::Io))
                .map(|()| out)
        };
        result.map_err(|e| e.into_import_error(path, key, |never| match never {}))
    }

    fn read_flags(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<bool>, ImportError> {
        let path = self.path;
        let m = member(&self.members, path, key)?;
        let out = alloc_vec(path, key, elements(path, key, info)?)?;
        let mut r = open_data(&mut self.zip, path, key, m)?;
        let result = match m.dtype {
            Dtype::Bool
            | Dtype::Int {
                signed: false,
                bytes: 1,
            } => {
                decode_prim!(&mut r, m, out, u8, |v| flag_value(v, 0, 1))
            }
            Dtype::Int {
                signed: true,
                bytes: 1,
            } => {
                decode_prim!(&mut r, m, out, i8, |v| flag_value(v, 0, 1))
            }
            Dtype::Int {
                signed: true,
                bytes: 2,
            } => {
                decode_prim!(&mut r, m, out, i16, |v| flag_value(v, 0, 1))
            }
            Dtype::Int {
                signed: true,
                bytes: 4,
            } => {
                decode_prim!(&mut r, m, out, i32, |v| flag_value(v, 0, 1))
            }
            Dtype::Int {
                signed: true,
                bytes: 8,
            } => {
                decode_prim!(&mut r, m, out, i64, |v| flag_value(v, 0, 1))
            }
            Dtype::Int {
                signed: false,
                bytes: 2,
            } => {
                decode_prim!(&mut r, m, out, u16, |v| flag_value(v, 0, 1))
            }
            Dtype::Int {
                signed: false,
                bytes: 4,
            } => {
                decode_prim!(&mut r, m, out, u32, |v| flag_value(v, 0, 1))
            }
            Dtype::Int {
                signed: false,
                bytes: 8,
            } => {
                decode_prim!(&mut r, m, out, u64, |v| flag_value(v, 0, 1))
            }
            Dtype::Float { bytes: 2 } => {
                decode_prim!(&mut r, m, out, u16, |v| flag_value(f16_to_f32(v), 0.0, 1.0))
            }
            Dtype::Float { bytes: 4 } => {
                decode_prim!(&mut r, m, out, f32, |v| flag_value(v, 0.0, 1.0))
            }
            Dtype::Float { bytes: 8 } => {
                decode_prim!(&mut r, m, out, f64, |v| flag_value(v, 0.0, 1.0))
            }
            _ => return Err(unexpected_dtype(path, key, m)),
        };
        result.map_err(|e| {
            e.into_import_error(path, key, |(index, value)| {
                not_boolean(path, key, index, value)
            })
        })
    }
}

fn ok<T>(v: T) -> Result<T, Infallible> {
    Ok(v)
}

fn member<'m>(
    members: &'m HashMap<String, Member>,
    path: &Path,
    key: &str,
) -> Result<&'m Member, ImportError> {
    members
        .get(key)
        .ok_or_else(|| bad_key(path, key, "read before its header was checked"))
}

fn elements(path: &Path, key: &str, info: &ArrayInfo) -> Result<usize, ImportError> {
    info.len()
        .ok_or_else(|| bad_key(path, key, "shape overflows"))
}

fn unexpected_dtype(path: &Path, key: &str, m: &Member) -> ImportError {
    bad_key(
        path,
        key,
        format_args!("cannot decode dtype {} here", m.dtype),
    )
}

/// Opens member `index`, checks its sizes, and parses its `.npy` header.
fn parse_member(
    zip: &mut Archive,
    path: &Path,
    file_len: u64,
    key: &str,
    index: usize,
) -> Result<Member, ImportError> {
    let err = |reason: &dyn std::fmt::Display| bad_key(path, key, reason);
    let mut entry = zip
        .by_index(index)
        .map_err(|e| err(&format_args!("cannot open archive member: {e}")))?;
    let size = entry.size();
    let stored = entry.compressed_size();
    if entry
        .data_start()
        .checked_add(stored)
        .is_none_or(|end| end > file_len)
    {
        return Err(err(
            &"archive member runs past the end of the file (truncated?)",
        ));
    }
    let plausible = match entry.compression() {
        CompressionMethod::Stored => size == stored,
        CompressionMethod::Deflated => {
            size <= stored
                .saturating_mul(MAX_DEFLATE_RATIO)
                .saturating_add(1024)
        }
        other => return Err(err(&format_args!("unsupported zip compression {other:?}"))),
    };
    if !plausible {
        return Err(err(&format_args!(
            "zip directory claims {size} bytes from {stored} stored bytes (corrupt archive)"
        )));
    }

    let (header, data_offset) = read_npy_header(&mut entry).map_err(|e| err(&e))?;
    let (dtype, little_endian) = parse_descr(&header);
    let member = Member {
        index,
        data_offset,
        shape: header.shape,
        dtype,
        little_endian,
        fortran: header.layout.is_fortran(),
    };
    if let Some(item) = item_size(&member.dtype) {
        let data_bytes = member
            .shape
            .iter()
            .try_fold(item as u64, |acc, &d| acc.checked_mul(d as u64));
        if data_bytes.and_then(|b| b.checked_add(data_offset)) != Some(size) {
            return Err(err(&format_args!(
                "npy header describes {} {:?} but the member holds {} bytes of data \
                 (truncated or corrupt)",
                member.dtype,
                member.shape,
                size.saturating_sub(data_offset)
            )));
        }
    }
    Ok(member)
}

/// Reads an .npy member's magic, version, header length and header dict (bounded in size),
/// returning those bytes. The relabel writer uses it too.
pub(in crate::dataset) fn read_npy_header_bytes(r: &mut impl Read) -> Result<Vec<u8>, String> {
    let mut raw = vec![0u8; 8];
    r.read_exact(&mut raw)
        .map_err(|e| format!("not an .npy member: {e}"))?;
    if !raw.starts_with(NPY_MAGIC) {
        return Err("not an .npy member (bad magic)".to_owned());
    }
    let len_bytes = match raw.get(6) {
        Some(1) => 2,
        Some(2 | 3) => 4,
        _ => return Err("unsupported .npy format version".to_owned()),
    };
    let mut len_buf = [0u8; 4];
    let len_field = len_buf.get_mut(..len_bytes).unwrap_or_default();
    r.read_exact(len_field)
        .map_err(|e| format!("truncated .npy header: {e}"))?;
    raw.extend_from_slice(len_field);
    let header_len = u32::from_le_bytes(len_buf) as usize;
    if header_len > MAX_HEADER_LEN {
        return Err(format!(
            ".npy header of {header_len} bytes is implausibly large"
        ));
    }
    let prefix = raw.len();
    raw.resize(prefix + header_len, 0);
    let dict = raw.get_mut(prefix..).unwrap_or_default();
    r.read_exact(dict)
        .map_err(|e| format!("truncated .npy header: {e}"))?;
    Ok(raw)
}

/// Reads magic, version and header dict, returning the header and how many
/// bytes they took.
fn read_npy_header(r: &mut impl Read) -> Result<(Header, u64), String> {
    let raw = read_npy_header_bytes(r)?;
    // The parser's errors quote the whole header, which can be 64 KiB.
    let header = Header::from_reader(&mut raw.as_slice())
        .map_err(|e| format!("bad .npy header: {}", brief(&e.to_string())))?;
    Ok((header, raw.len() as u64))
}

/// The first line of `text`, at most 200 characters.
fn brief(text: &str) -> String {
    let line = text.lines().next().unwrap_or_default();
    match line.char_indices().nth(200) {
        Some((cut, _)) => format!("{}...", &line[..cut]),
        None => line.to_owned(),
    }
}

/// Maps a numpy type string like `<f4` to a dtype and byte order.
fn parse_descr(header: &Header) -> (Dtype, bool) {
    let native_le = cfg!(target_endian = "little");
    let Some(descr) = header.type_descriptor.as_string() else {
        return (
            Dtype::Other(format!("{} (structured)", header.type_descriptor)),
            native_le,
        );
    };
    let mut chars = descr.chars();
    let little_endian = match chars.next() {
        Some('<') => true,
        Some('>') => false,
        _ => native_le,
    };
    let rest = descr.trim_start_matches(['<', '>', '|', '=']);
    let kind = rest.chars().next();
    let bytes: Option<usize> = rest.get(1..).and_then(|s| s.parse().ok());
    let dtype = match (kind, bytes) {
        (Some('b'), Some(1)) => Dtype::Bool,
        (Some('i'), Some(b @ (1 | 2 | 4 | 8))) => Dtype::Int {
            signed: true,
            bytes: b,
        },
        (Some('u'), Some(b @ (1 | 2 | 4 | 8))) => Dtype::Int {
            signed: false,
            bytes: b,
        },
        (Some('f'), Some(b @ (2 | 4 | 8))) => Dtype::Float { bytes: b },
        _ => {
            let what = match kind {
                Some('U' | 'S' | 'a') => " (string)",
                Some('O') => " (Python objects)",
                Some('V') => " (structured)",
                Some('c') => " (complex)",
                Some('M' | 'm') => " (datetime)",
                _ => "",
            };
            Dtype::Other(format!("'{descr}'{what}"))
        }
    };
    (dtype, little_endian)
}

fn item_size(dtype: &Dtype) -> Option<usize> {
    match *dtype {
        Dtype::Bool => Some(1),
        Dtype::Int { bytes, .. } | Dtype::Float { bytes } => Some(bytes),
        Dtype::Other(_) => None,
    }
}

/// Reopens a member positioned at its first data byte.
fn open_data<'z>(
    zip: &'z mut Archive,
    path: &Path,
    key: &str,
    m: &Member,
) -> Result<ZipFile<'z, BufReader<File>>, ImportError> {
    let mut entry = zip
        .by_index(m.index)
        .map_err(|e| bad_key(path, key, format_args!("cannot open archive member: {e}")))?;
    let skipped = io::copy(&mut (&mut entry).take(m.data_offset), &mut io::sink())
        .map_err(|e| bad_key(path, key, format_args!("cannot read data: {e}")))?;
    if skipped != m.data_offset {
        return Err(bad_key(path, key, "member ended inside its header"));
    }
    Ok(entry)
}

enum DecodeError<E> {
    Io(io::Error),
    /// A value `conv` rejected, at its row-major flat index.
    Value(usize, E),
}

impl<E> DecodeError<E> {
    fn into_import_error(
        self,
        path: &Path,
        key: &str,
        value_error: impl FnOnce((usize, E)) -> ImportError,
    ) -> ImportError {
        match self {
            DecodeError::Io(e) => bad_key(
                path,
                key,
                format_args!("cannot read data (truncated or corrupt?): {e}"),
            ),
            DecodeError::Value(index, e) => value_error((index, e)),
        }
    }
}

/// Decodes all elements of `m` (each `N` bytes) into `out`, which has room
/// for them, in row-major order.
fn decode<const N: usize, T: Copy + Default, E>(
    r: &mut impl Read,
    m: &Member,
    mut out: Vec<T>,
    mut conv: impl FnMut([u8; N]) -> Result<T, E>,
) -> Result<Vec<T>, DecodeError<E>> {
    let len = out.capacity();
    let mut fortran = (m.fortran && m.shape.len() > 1).then(|| FortranOrder::new(&m.shape));
    if fortran.is_some() {
        out.resize(len, T::default());
    }
    let mut buf = vec![0u8; N * BATCH.min(len.max(1))];
    let mut done = 0;
    while done < len {
        let count = (len - done).min(BATCH);
        let bytes = buf.get_mut(..count * N).unwrap_or_default();
        r.read_exact(bytes).map_err(DecodeError::Io)?;
        let (items, _) = bytes.as_chunks::<N>();
        for (i, &item) in items.iter().enumerate() {
            match &mut fortran {
                None => {
                    let v = conv(item).map_err(|e| DecodeError::Value(done + i, e))?;
                    out.push(v);
                }
                Some(order) => {
                    let pos = order.next_offset();
                    let v = conv(item).map_err(|e| DecodeError::Value(pos, e))?;
                    let slot = out.get_mut(pos).ok_or_else(|| {
                        DecodeError::Io(io::Error::other("Fortran-order index out of range"))
                    })?;
                    *slot = v;
                }
            }
        }
        done += count;
    }
    expect_eof(r).map_err(DecodeError::Io)?;
    Ok(out)
}

/// Where [`decode_pieces`] hands its values: `piece` at a time (whole rows of `row` values),
/// to `f` with the index of the piece's first row.
struct Pieces<'f, T> {
    len: usize,
    piece: usize,
    row: usize,
    f: &'f mut dyn FnMut(usize, &[T]) -> bool,
}

impl<'f, T> Pieces<'f, T> {
    /// `rows` rows of `m` per piece (a C-order member: [`Backend::streams`]).
    fn for_rows(
        path: &Path,
        key: &str,
        m: &Member,
        info: &ArrayInfo,
        rows: usize,
        f: &'f mut dyn FnMut(usize, &[T]) -> bool,
    ) -> Result<Self, ImportError> {
        if m.fortran && m.shape.len() > 1 {
            return Err(bad_key(
                path,
                key,
                "Fortran-order rows cannot be read in pieces",
            ));
        }
        let row: usize = info.shape.iter().skip(1).product();
        Ok(Pieces {
            len: elements(path, key, info)?,
            piece: row.max(1).saturating_mul(rows.max(1)),
            row: row.max(1),
            f,
        })
    }
}

/// [`decode`] of a C-order member, handing the values to `out.f` a piece at a time, until
/// every value went out or `f` stopped the read.
fn decode_pieces<const N: usize, T: Copy, E>(
    r: &mut impl Read,
    _m: &Member,
    out: Pieces<'_, T>,
    mut conv: impl FnMut([u8; N]) -> Result<T, E>,
) -> Result<(), DecodeError<E>> {
    let Pieces { len, piece, row, f } = out;
    let mut values = Vec::with_capacity(piece.min(len));
    let mut buf = vec![0u8; N * BATCH.min(len.max(1))];
    let mut done = 0;
    while done < len {
        let count = (len - done).min(BATCH).min(piece - values.len());
        let bytes = buf.get_mut(..count * N).unwrap_or_default();
        r.read_exact(bytes).map_err(DecodeError::Io)?;
        let (items, _) = bytes.as_chunks::<N>();
        for (i, &item) in items.iter().enumerate() {
            values.push(conv(item).map_err(|e| DecodeError::Value(done + i, e))?);
        }
        done += count;
        if values.len() == piece || done == len {
            if !f((done - values.len()) / row, &values) {
                return Ok(());
            }
            values.clear();
        }
    }
    expect_eof(r).map_err(DecodeError::Io)
}

/// Reading to the end makes the zip reader verify the member's CRC.
fn expect_eof(r: &mut impl Read) -> io::Result<()> {
    let mut probe = [0u8; 1];
    match r.read(&mut probe)? {
        0 => Ok(()),
        _ => Err(io::Error::other("extra bytes after the array data")),
    }
}

/// Walks the row-major offsets of an array's elements in Fortran order.
struct FortranOrder {
    shape: Vec<usize>,
    strides: Vec<usize>,
    index: Vec<usize>,
    offset: usize,
}

impl FortranOrder {
    fn new(shape: &[usize]) -> Self {
        let mut strides = vec![1usize; shape.len()];
        for d in (0..shape.len().saturating_sub(1)).rev() {
            let next = strides.get(d + 1).copied().unwrap_or(1);
            let dim = shape.get(d + 1).copied().unwrap_or(1);
            if let Some(s) = strides.get_mut(d) {
                *s = next.saturating_mul(dim);
            }
        }
        FortranOrder {
            shape: shape.to_vec(),
            index: vec![0; shape.len()],
            strides,
            offset: 0,
        }
    }

    /// The current element's offset; then steps to the next element, first
    /// axis fastest.
    fn next_offset(&mut self) -> usize {
        let current = self.offset;
        for ((i, &dim), &stride) in self.index.iter_mut().zip(&self.shape).zip(&self.strides) {
            *i += 1;
            self.offset = self.offset.wrapping_add(stride);
            if *i < dim {
                break;
            }
            *i = 0;
            self.offset = self.offset.wrapping_sub(stride.wrapping_mul(dim));
        }
        current
    }
}

/// IEEE 754 half precision to single; exact for every input.
pub(super) fn f16_to_f32(h: u16) -> f32 {
    let negative = h & 0x8000 != 0;
    let exp = u32::from((h >> 10) & 0x1f);
    let mant = u32::from(h & 0x3ff);
    let magnitude = match exp {
        // Zero and subnormals: mant * 2^-24, exact in f32.
        0 => mant as f32 / 16_777_216.0,
        0x1f if mant == 0 => f32::INFINITY,
        0x1f => f32::NAN,
        _ => f32::from_bits(((exp + 112) << 23) | (mant << 13)),
    };
    if negative { -magnitude } else { magnitude }
}
