//! Property-based fuzz tests of the dataset importers (#7).
//!
//! Files are built here, without Python: NPZ archives from hand-made `.npy` members (any
//! dtype, byte order, Fortran order, stored or deflated), HDF5 files with the `hdf5` crate.
//! Three families of inputs:
//!
//! - arbitrary bytes, behind the prefixes that steer format detection;
//! - valid files with damaged bytes (flips, cuts, insertions, overwrites) and, for NPZ,
//!   damaged `.npy` headers (shape, dtype, order, version, length fields) inside an
//!   otherwise sound archive (so the zip CRCs pass and the header parser is reached);
//! - valid files with one semantic defect (lengths that disagree, zero steps, NaN/inf,
//!   flags that are not 0/1, extra or zero dimensions, a missing key, unsupported dtypes),
//!   where the exact error is known.
//!
//! Properties: never a panic; `Ok` data is consistent (every length matches the steps, all
//! values finite); every error message starts with `<path>: ` (the `ImportError` contract);
//! undamaged files read back exactly and each defect gives its own error, naming the key.
//!
//! HDF5 is parsed by libhdf5 (C), and libhdf5 1.10.8 is not memory-safe on damaged
//! files: flipping a few bytes of a valid file crashed the whole test process (SIGSEGV,
//! SIGBUS, stack-smashing abort) within a few thousand cases. Rust cannot catch that, so
//! the HDF5 properties stay within what the Rust side controls: files libhdf5 itself wrote
//! (with semantic defects for the validation in `assemble`), damage confined to the raw
//! data bytes (values libhdf5 hands back unchecked), and garbage behind the signature from
//! a fixed seed. Byte damage anywhere is fuzzed for NPZ only; the HDF5 files that crashed
//! are kept in `hdf5_crashes/`: the server reads HDF5 uploads in a child process
//! (`dataset::isolated`), and `tests/api/datasets.rs` uploads each of them; the ignored test
//! [`hdf5_crash_corpus`] tells when a libhdf5 no longer crashes on them.

use super::*;
use proptest::prelude::*;
use std::io::{Cursor, Write as _};
use zip::write::SimpleFileOptions;

// ---------------------------------------------------------------------------
// Arrays and their encodings.

/// Element types a file can store (numpy kind letter and size).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ty {
    F2,
    F4,
    F8,
    I1,
    I2,
    I4,
    I8,
    U1,
    U2,
    U4,
    U8,
    B1,
}

impl Ty {
    fn size(self) -> usize {
        match self {
            Ty::I1 | Ty::U1 | Ty::B1 => 1,
            Ty::F2 | Ty::I2 | Ty::U2 => 2,
            Ty::F4 | Ty::I4 | Ty::U4 => 4,
            Ty::F8 | Ty::I8 | Ty::U8 => 8,
        }
    }

    fn is_float(self) -> bool {
        matches!(self, Ty::F2 | Ty::F4 | Ty::F8)
    }

    fn is_signed(self) -> bool {
        matches!(self, Ty::I1 | Ty::I2 | Ty::I4 | Ty::I8) || self.is_float()
    }

    fn descr(self, big: bool) -> String {
        let (kind, size) = match self {
            Ty::F2 | Ty::F4 | Ty::F8 => ('f', self.size()),
            Ty::I1 | Ty::I2 | Ty::I4 | Ty::I8 => ('i', self.size()),
            Ty::U1 | Ty::U2 | Ty::U4 | Ty::U8 => ('u', self.size()),
            Ty::B1 => ('b', 1),
        };
        let order = if size == 1 {
            '|'
        } else if big {
            '>'
        } else {
            '<'
        };
        format!("{order}{kind}{size}")
    }

    /// Appends `v` (exactly representable in this type, or NaN/inf/huge for floats).
    fn encode(self, big: bool, v: f64, out: &mut Vec<u8>) {
        macro_rules! put {
            ($x:expr) => {{
                let x = $x;
                out.extend_from_slice(&if big {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                });
            }};
        }
        match self {
            Ty::F2 => put!(f16_bits(v as f32)),
            Ty::F4 => put!(v as f32),
            Ty::F8 => put!(v),
            Ty::I1 => put!(v as i8),
            Ty::I2 => put!(v as i16),
            Ty::I4 => put!(v as i32),
            Ty::I8 => put!(v as i64),
            Ty::U1 => put!(v as u8),
            Ty::U2 => put!(v as u16),
            Ty::U4 => put!(v as u32),
            Ty::U8 => put!(v as u64),
            Ty::B1 => put!(u8::from(v != 0.0)),
        }
    }
}

/// f32 to IEEE half for the values used here: NaN, infinities, zero, and normal halves
/// (multiples of 1/2 up to 64); anything beyond the half range becomes infinity.
fn f16_bits(x: f32) -> u16 {
    let sign = if x.is_sign_negative() { 0x8000 } else { 0 };
    if x.is_nan() {
        return 0x7e00;
    }
    if x.abs() > 65504.0 {
        return sign | 0x7c00;
    }
    if x == 0.0 {
        return sign;
    }
    let bits = x.to_bits();
    let exp = ((bits >> 23) & 0xff) as i32 - 127 + 15;
    let mant = (bits >> 13) & 0x3ff;
    sign | ((exp as u16) << 10) | mant as u16
}

/// One key of a file being built.
#[derive(Clone, Debug)]
struct Col {
    key: &'static str,
    ty: Ty,
    big: bool,
    fortran: bool,
    shape: Vec<usize>,
    /// Row-major.
    values: Vec<f64>,
}

impl Col {
    fn len(&self) -> usize {
        self.shape.iter().product()
    }

    /// Data bytes as numpy stores them (Fortran order walks the first axis fastest).
    fn data(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.len() * self.ty.size());
        for i in self.order() {
            self.ty.encode(self.big, self.values[i], &mut out);
        }
        out
    }

    /// Row-major offsets in storage order.
    fn order(&self) -> Vec<usize> {
        let n = self.len();
        if !self.fortran || self.shape.len() < 2 {
            return (0..n).collect();
        }
        let rank = self.shape.len();
        let mut idx = vec![0usize; rank];
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            out.push(
                idx.iter()
                    .zip(&self.shape)
                    .fold(0, |acc, (&i, &d)| acc * d + i),
            );
            for (i, &d) in idx.iter_mut().zip(&self.shape) {
                *i += 1;
                if *i < d {
                    break;
                }
                *i = 0;
            }
        }
        out
    }

    fn f32s(&self) -> Vec<f32> {
        self.values.iter().map(|&v| v as f32).collect()
    }
}

/// Deterministic values for a column: `seed` picks them, the type bounds them, and flag
/// keys get 0 and 1 only.
fn values(key: &str, ty: Ty, count: usize, seed: u64) -> Vec<f64> {
    let flag = [TERMINALS, TIMEOUTS].contains(&key);
    let mut s = seed | 1;
    (0..count)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            match ty {
                _ if flag => (s % 2) as f64,
                Ty::B1 => (s % 2) as f64,
                Ty::U1 | Ty::U2 | Ty::U4 | Ty::U8 => (s % 100) as f64,
                Ty::I1 | Ty::I2 | Ty::I4 | Ty::I8 => (s % 100) as f64 - 50.0,
                // Multiples of 1/2 in [-32, 32): exact in every float type.
                Ty::F2 | Ty::F4 | Ty::F8 => (s % 128) as f64 * 0.5 - 32.0,
            }
        })
        .collect()
}

fn flags(values: &[f64]) -> Vec<bool> {
    values.iter().map(|&v| v != 0.0).collect()
}

// ---------------------------------------------------------------------------
// Valid datasets.

#[derive(Clone, Debug)]
struct Spec {
    n: usize,
    cols: Vec<Col>,
    /// NPZ only: deflate members, drop the `.npy` suffix of some names, add a stray member.
    deflate: bool,
    bare_names: bool,
    extra_member: bool,
}

impl Spec {
    fn col(&self, key: &str) -> Option<&Col> {
        self.cols.iter().find(|c| c.key == key)
    }

    /// What the reader must return for this file.
    fn expected(&self) -> RawDataset {
        let get = |k| self.col(k);
        let obs = get(OBSERVATIONS)
            .cloned()
            .unwrap_or_else(|| empty(OBSERVATIONS));
        let observations = match (obs.ty, obs.shape.as_slice()) {
            (Ty::U1, &[_, height, width]) => Observations::Image {
                data: obs.values.iter().map(|&v| v as u8).collect(),
                height,
                width,
                channels: 1,
            },
            (Ty::U1, &[_, height, width, channels]) => Observations::Image {
                data: obs.values.iter().map(|&v| v as u8).collect(),
                height,
                width,
                channels,
            },
            (_, shape) => Observations::Vector {
                data: obs.f32s(),
                dim: shape.get(1).copied().unwrap_or(1),
            },
        };
        let dim = |c: &Col| c.shape.get(1).copied().unwrap_or(1);
        let act = get(ACTIONS).cloned().unwrap_or_else(|| empty(ACTIONS));
        let timeouts = get(TIMEOUTS);
        RawDataset {
            num_steps: self.n,
            observations,
            actions: act.f32s(),
            act_dim: dim(&act),
            rewards: get(REWARDS).map(Col::f32s).unwrap_or_default(),
            terminals: get(TERMINALS).map(|c| flags(&c.values)).unwrap_or_default(),
            timeouts: timeouts.map_or_else(|| vec![false; self.n], |c| flags(&c.values)),
            qpos: get(QPOS).map(Col::f32s),
            qpos_dim: get(QPOS).map_or(0, dim),
            qvel: get(QVEL).map(Col::f32s),
            qvel_dim: get(QVEL).map_or(0, dim),
            frame_stack: None,
            frames: None,
            obs_keys: Vec::new(),
            final_obs: None,
            warnings: if timeouts.is_some() {
                Vec::new()
            } else {
                vec![format!(
                    "no `{TIMEOUTS}` key: every step's timeout is set to false"
                )]
            },
        }
    }
}

fn empty(key: &'static str) -> Col {
    Col {
        key,
        ty: Ty::F4,
        big: false,
        fortran: false,
        shape: vec![0],
        values: Vec::new(),
    }
}

const FLOATS: [Ty; 3] = [Ty::F2, Ty::F4, Ty::F8];
const NUMBERS: [Ty; 11] = [
    Ty::F2,
    Ty::F4,
    Ty::F8,
    Ty::I1,
    Ty::I2,
    Ty::I4,
    Ty::I8,
    Ty::U1,
    Ty::U2,
    Ty::U4,
    Ty::U8,
];
const FLAGS: [Ty; 6] = [Ty::B1, Ty::U1, Ty::I1, Ty::I8, Ty::F4, Ty::F8];

/// Storage details of one column: type from `types`, byte order, Fortran order, and
/// whether a `[N, 1]`/`[N, d]` key with d = 1 is stored as `[N]`.
fn col(
    key: &'static str,
    types: &'static [Ty],
    per_step: impl Strategy<Value = Vec<usize>>,
) -> impl Strategy<Value = (&'static str, Ty, bool, bool, Vec<usize>, u64)> {
    (
        prop::sample::select(types),
        any::<bool>(),
        any::<bool>(),
        per_step,
        any::<u64>(),
    )
        .prop_map(move |(ty, big, fortran, per, seed)| (key, ty, big, fortran, per, seed))
}

fn make(n: usize, c: (&'static str, Ty, bool, bool, Vec<usize>, u64)) -> Col {
    let (key, ty, big, fortran, per, seed) = c;
    let mut shape = vec![n];
    shape.extend(per);
    let count = shape.iter().product();
    Col {
        key,
        ty,
        big,
        fortran,
        values: values(key, ty, count, seed),
        shape,
    }
}

/// Per-step shape of a `[N, d]` key: `[d]`, or nothing (`[N]`, d = 1).
fn matrix() -> impl Strategy<Value = Vec<usize>> {
    prop_oneof![(1usize..4).prop_map(|d| vec![d]), Just(vec![])]
}

/// `[N]` or `[N, 1]`.
fn column() -> impl Strategy<Value = Vec<usize>> {
    prop_oneof![Just(vec![]), Just(vec![1])]
}

fn spec() -> impl Strategy<Value = Spec> {
    let image = (
        1usize..4,
        1usize..4,
        prop_oneof![Just(None), (1usize..4).prop_map(Some)],
    )
        .prop_map(|(h, w, c)| {
            let mut s = vec![h, w];
            s.extend(c);
            s
        });
    let obs = prop_oneof![
        3 => col(OBSERVATIONS, &NUMBERS, matrix()),
        1 => col(OBSERVATIONS, &[Ty::U1], image),
    ];
    (
        1usize..7,
        obs,
        col(ACTIONS, &NUMBERS, matrix()),
        col(REWARDS, &NUMBERS, column()),
        col(TERMINALS, &FLAGS, column()),
        prop::option::of(col(TIMEOUTS, &FLAGS, column())),
        prop::option::of(col(QPOS, &NUMBERS, matrix())),
        prop::option::of(col(QVEL, &NUMBERS, matrix())),
        (any::<bool>(), any::<bool>(), any::<bool>()),
    )
        .prop_map(
            |(n, obs, act, rew, term, tout, qpos, qvel, (deflate, bare_names, extra_member))| {
                let mut cols = vec![make(n, obs), make(n, act), make(n, rew), make(n, term)];
                cols.extend([tout, qpos, qvel].into_iter().flatten().map(|c| make(n, c)));
                Spec {
                    n,
                    cols,
                    deflate,
                    bare_names,
                    extra_member,
                }
            },
        )
}

// ---------------------------------------------------------------------------
// Writing files.

/// A version 1.0 `.npy` header as numpy writes it (dict padded to a multiple of 64).
fn npy_header(descr: &str, fortran: bool, shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(ToString::to_string).collect();
    let shape_text = match dims.as_slice() {
        [one] => format!("({one},)"),
        _ => format!("({})", dims.join(", ")),
    };
    let order = if fortran { "True" } else { "False" };
    let dict = format!("{{'descr': '{descr}', 'fortran_order': {order}, 'shape': {shape_text}, }}");
    raw_npy_header(1, &dict, None)
}

/// `version`, the dict text, and the length field (`None`: the true length).
fn raw_npy_header(version: u8, dict: &str, len_field: Option<u32>) -> Vec<u8> {
    let wide = version >= 2;
    let prefix = NPY_MAGIC.len() + 2 + if wide { 4 } else { 2 };
    let unpadded = prefix + dict.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    let len = dict.len() + pad + 1;
    let mut h = Vec::with_capacity(unpadded + pad);
    h.extend_from_slice(NPY_MAGIC);
    h.extend_from_slice(&[version, 0]);
    let field = len_field.unwrap_or(len as u32);
    if wide {
        h.extend_from_slice(&field.to_le_bytes());
    } else {
        h.extend_from_slice(&(field as u16).to_le_bytes());
    }
    h.extend_from_slice(dict.as_bytes());
    h.resize(h.len() + pad, b' ');
    h.push(b'\n');
    h
}

/// The members of an NPZ file: name and full `.npy` bytes.
fn npz_members(spec: &Spec) -> Vec<(String, Vec<u8>)> {
    let mut members: Vec<(String, Vec<u8>)> = spec
        .cols
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mut bytes = npy_header(&c.ty.descr(c.big), c.fortran, &c.shape);
            bytes.extend(c.data());
            let bare = spec.bare_names && i % 2 == 1;
            let name = if bare {
                c.key.to_owned()
            } else {
                format!("{}.npy", c.key)
            };
            (name, bytes)
        })
        .collect();
    if spec.extra_member {
        members.insert(1, ("notes.txt".to_owned(), b"not an array".to_vec()));
    }
    members
}

fn zip_bytes(members: &[(String, Vec<u8>)], deflate: bool) -> Vec<u8> {
    let mut w = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let method = if deflate {
        zip::CompressionMethod::Deflated
    } else {
        zip::CompressionMethod::Stored
    };
    for (name, bytes) in members {
        w.start_file(
            name.as_str(),
            SimpleFileOptions::default().compression_method(method),
        )
        .expect("start zip member");
        w.write_all(bytes).expect("write zip member");
    }
    w.finish().expect("finish zip").into_inner()
}

fn npz_bytes(spec: &Spec) -> Vec<u8> {
    zip_bytes(&npz_members(spec), spec.deflate)
}

/// A stored element from a spec's value (which fits the type).
trait FromValue {
    fn from_value(v: f64) -> Self;
}

macro_rules! from_value {
    ($($t:ty),*) => {$(
        impl FromValue for $t {
            fn from_value(v: f64) -> Self {
                v as $t
            }
        }
    )*};
}
from_value!(f32, f64, i8, i16, i32, i64, u8, u16, u32, u64);

impl FromValue for bool {
    fn from_value(v: f64) -> Self {
        v != 0.0
    }
}

/// Writes `spec` as HDF5 with libhdf5. HDF5 has no float16 here (hdf5-metno's `f16`
/// feature is off) and stores native byte order, so F2 is written as f32 and `big` and
/// `fortran` are ignored: the values, shapes and integer/float/bool types are the same.
///
/// Returns where each dataset's raw data lies in the file (`(offset, bytes)`, contiguous
/// layout, empty datasets left out).
fn write_hdf5(path: &Path, spec: &Spec) -> Vec<(u64, u64)> {
    let file = ::hdf5::File::with_options()
        .with_fapl(|p| p.file_locking(false))
        .create(path)
        .expect("create HDF5 file");
    let mut data_ranges = Vec::new();
    for c in &spec.cols {
        let (group, name) = match c.key.split_once('/') {
            Some((g, name)) => {
                let group = file.group(g).or_else(|_| file.create_group(g));
                (group.expect("create group"), name)
            }
            None => (file.group("/").expect("root group"), c.key),
        };
        macro_rules! put_ds {
            ($t:ty) => {{
                let data: Vec<$t> = c.values.iter().map(|&v| <$t>::from_value(v)).collect();
                let ds = group
                    .new_dataset::<$t>()
                    .shape(c.shape.clone())
                    .create(name)
                    .expect("create dataset");
                if !data.is_empty() {
                    ds.write_raw(&data).expect("write dataset");
                }
                ds
            }};
        }
        let ds = match c.ty {
            Ty::F2 | Ty::F4 => put_ds!(f32),
            Ty::F8 => put_ds!(f64),
            Ty::I1 => put_ds!(i8),
            Ty::I2 => put_ds!(i16),
            Ty::I4 => put_ds!(i32),
            Ty::I8 => put_ds!(i64),
            Ty::U1 => put_ds!(u8),
            Ty::U2 => put_ds!(u16),
            Ty::U4 => put_ds!(u32),
            Ty::U8 => put_ds!(u64),
            Ty::B1 => put_ds!(bool),
        };
        if let (Some(offset), size @ 1..) = (ds.offset(), ds.storage_size()) {
            data_ranges.push((offset, size));
        }
    }
    file.close().expect("close HDF5 file");
    data_ranges
}

/// A fresh, closed, empty file with this extension, removed on drop.
fn scratch(ext: &str) -> tempfile::TempPath {
    tempfile::Builder::new()
        .prefix("fuzz-")
        .suffix(&format!(".{ext}"))
        .tempfile()
        .expect("create temp file")
        .into_temp_path()
}

// ---------------------------------------------------------------------------
// The properties.

/// Reads `bytes` from a file named `*.ext`; checks the result's consistency and the
/// message contract, and returns it.
fn read_bytes(bytes: &[u8], ext: &str) -> Result<Result<RawDataset, ImportError>, TestCaseError> {
    let tmp = scratch(ext);
    std::fs::write(&tmp, bytes).map_err(|e| TestCaseError::fail(e.to_string()))?;
    read_checked(&tmp)
}

fn read_checked(path: &Path) -> Result<Result<RawDataset, ImportError>, TestCaseError> {
    // The specs lay images out NHWC, tiny ones included ([N, 1, 1, 1] is ambiguous to `auto`,
    // which `image_layouts_nhwc_nchw_and_the_ambiguous_case` covers).
    let opts = ReadOptions {
        max_array_bytes: cap::DEFAULT_MAX_ARRAY_BYTES,
        image_layout: ImageLayout::Nhwc,
    };
    let result = read_dataset_with(path, &opts);
    match &result {
        Ok(ds) => consistent(ds)?,
        Err(e) => {
            let msg = e.to_string();
            let prefix = format!("{}: ", path.display());
            prop_assert!(
                msg.starts_with(&prefix),
                "{msg:?} does not start with the path"
            );
            prop_assert!(msg.len() > prefix.len());
            prop_assert!(msg.len() < 4000, "{}-byte message: {msg:.300}", msg.len());
        }
    }
    Ok(result)
}

/// Everything `RawDataset` promises its users.
fn consistent(ds: &RawDataset) -> Result<(), TestCaseError> {
    let n = ds.num_steps;
    prop_assert!(n > 0);
    match &ds.observations {
        Observations::Vector { data, dim } => {
            prop_assert!(*dim > 0);
            prop_assert_eq!(Some(data.len()), n.checked_mul(*dim));
            prop_assert!(data.iter().all(|v| v.is_finite()));
        }
        Observations::Image {
            data,
            height,
            width,
            channels,
        } => {
            prop_assert!(*height > 0 && *width > 0 && *channels > 0);
            prop_assert_eq!(data.len(), n * height * width * channels);
        }
    }
    prop_assert!(ds.act_dim > 0);
    prop_assert_eq!(ds.actions.len(), n * ds.act_dim);
    prop_assert_eq!(ds.rewards.len(), n);
    prop_assert_eq!(ds.terminals.len(), n);
    prop_assert_eq!(ds.timeouts.len(), n);
    for (data, dim) in [(&ds.qpos, ds.qpos_dim), (&ds.qvel, ds.qvel_dim)] {
        match data {
            Some(d) => {
                prop_assert!(dim > 0);
                prop_assert_eq!(d.len(), n * dim);
                prop_assert!(d.iter().all(|v| v.is_finite()));
            }
            None => prop_assert_eq!(dim, 0),
        }
    }
    let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
    prop_assert!(finite(&ds.actions) && finite(&ds.rewards));
    Ok(())
}

/// Byte-level damage to a file.
#[derive(Clone, Debug)]
enum Damage {
    /// Bit `1` of the byte at fraction `0` of the length.
    Flip(f64, u8),
    Truncate(f64),
    Insert(f64, Vec<u8>),
    Overwrite(f64, Vec<u8>),
    /// A run of zeros (lengths, offsets and CRCs become 0).
    Zero(f64, usize),
}

fn damage() -> impl Strategy<Value = Damage> {
    let at = 0.0..1.0f64;
    prop_oneof![
        4 => (at.clone(), 0u8..8).prop_map(|(a, b)| Damage::Flip(a, b)),
        1 => at.clone().prop_map(Damage::Truncate),
        1 => (at.clone(), prop::collection::vec(any::<u8>(), 1..16)).prop_map(|(a, b)| Damage::Insert(a, b)),
        2 => (at.clone(), prop::collection::vec(any::<u8>(), 1..9)).prop_map(|(a, b)| Damage::Overwrite(a, b)),
        1 => (at, 1usize..9).prop_map(|(a, n)| Damage::Zero(a, n)),
    ]
}

fn apply(bytes: &mut Vec<u8>, d: &Damage) {
    let pos = |f: f64, len: usize| ((len as f64 * f) as usize).min(len.saturating_sub(1));
    match d {
        Damage::Flip(f, bit) => {
            if !bytes.is_empty() {
                let i = pos(*f, bytes.len());
                bytes[i] ^= 1 << bit;
            }
        }
        Damage::Truncate(f) => bytes.truncate((bytes.len() as f64 * f) as usize),
        Damage::Insert(f, b) => {
            let i = pos(*f, bytes.len() + 1);
            bytes.splice(i..i, b.iter().copied());
        }
        Damage::Overwrite(..) | Damage::Zero(..) if bytes.is_empty() => {}
        Damage::Overwrite(f, b) => {
            let i = pos(*f, bytes.len());
            for (dst, &src) in bytes[i..].iter_mut().zip(b) {
                *dst = src;
            }
        }
        Damage::Zero(f, n) => {
            let i = pos(*f, bytes.len());
            let end = (i + n).min(bytes.len());
            bytes[i..end].fill(0);
        }
    }
}

/// Damage to one `.npy` header inside a sound archive.
#[derive(Clone, Debug)]
enum HeaderDamage {
    /// Any shape tuple text, e.g. huge, negative, empty, not a tuple.
    Shape(String),
    Descr(String),
    Fortran(String),
    /// The whole dict replaced.
    Dict(String),
    Version(u8),
    /// The length field set to this.
    LenField(u32),
    /// The magic's byte at this index flipped.
    Magic(usize),
    /// The member ends inside its header.
    Cut(usize),
}

fn shape_text() -> impl Strategy<Value = String> {
    let dim = prop_oneof![
        4 => (0u64..8).prop_map(|d| d.to_string()),
        1 => any::<u64>().prop_map(|d| d.to_string()),
        1 => Just("18446744073709551616".to_owned()),
        1 => Just("-1".to_owned()),
        1 => Just("4611686018427387904".to_owned()),
        1 => Just("1.5".to_owned()),
        1 => Just("'3'".to_owned()),
    ];
    prop_oneof![
        6 => prop::collection::vec(dim, 0..5).prop_map(|d| match d.as_slice() {
            [one] => format!("({one},)"),
            _ => format!("({})", d.join(", ")),
        }),
        1 => Just("[5, 3]".to_owned()),
        1 => Just("None".to_owned()),
        1 => Just("(".to_owned()),
        1 => "[ -~]{0,12}",
    ]
}

fn header_damage() -> impl Strategy<Value = HeaderDamage> {
    prop_oneof![
        4 => shape_text().prop_map(HeaderDamage::Shape),
        3 => prop_oneof![
            prop::sample::select(vec![
                "'<f4'", "'>f8'", "'|b1'", "'<U3'", "'|O'", "'<c8'", "'|V4'", "'<M8[s]'",
                "'<f16'", "'<f0'", "'f4'", "'=i4'", "'<i3'", "''", "[('a', '<f4')]", "'?'",
                "'<u8'", "'|S1'", "3", "None",
            ])
            .prop_map(str::to_owned),
            "'[ -~]{0,6}'",
        ]
        .prop_map(HeaderDamage::Descr),
        1 => prop::sample::select(vec!["True", "False", "1", "None", "'no'"])
            .prop_map(|s| HeaderDamage::Fortran(s.to_owned())),
        1 => prop_oneof![
            "[ -~]{0,80}",
            any::<String>(),
            Just("{'descr': '<f4', 'shape': (5, 3), }".to_owned()),
            Just("{'descr': '<f4', 'fortran_order': False, 'shape': (5, 3), 'x': 1, }".to_owned()),
        ]
        .prop_map(HeaderDamage::Dict),
        1 => prop::sample::select(vec![0u8, 2, 3, 4, 255]).prop_map(HeaderDamage::Version),
        1 => prop_oneof![0u32..200, Just(u32::from(u16::MAX)), Just(70_000), Just(u32::MAX)]
            .prop_map(HeaderDamage::LenField),
        1 => (0usize..8).prop_map(HeaderDamage::Magic),
        1 => (0usize..80).prop_map(HeaderDamage::Cut),
    ]
}

/// Rebuilds `c`'s member bytes with damaged header (the data is kept).
fn damaged_member(c: &Col, d: &HeaderDamage) -> Vec<u8> {
    let dims: Vec<String> = c.shape.iter().map(ToString::to_string).collect();
    let shape = match dims.as_slice() {
        [one] => format!("({one},)"),
        _ => format!("({})", dims.join(", ")),
    };
    let mut descr = format!("'{}'", c.ty.descr(c.big));
    let mut order = if c.fortran { "True" } else { "False" }.to_owned();
    let mut shape_text = shape;
    let mut version = 1;
    let mut len_field = None;
    let mut dict = None;
    match d {
        HeaderDamage::Shape(s) => shape_text.clone_from(s),
        HeaderDamage::Descr(s) => descr.clone_from(s),
        HeaderDamage::Fortran(s) => order.clone_from(s),
        HeaderDamage::Dict(s) => dict = Some(s.clone()),
        HeaderDamage::Version(v) => version = *v,
        HeaderDamage::LenField(n) => len_field = Some(*n),
        HeaderDamage::Magic(_) | HeaderDamage::Cut(_) => {}
    }
    let dict = dict.unwrap_or_else(|| {
        format!("{{'descr': {descr}, 'fortran_order': {order}, 'shape': {shape_text}, }}")
    });
    let mut bytes = raw_npy_header(version, &dict, len_field);
    match d {
        HeaderDamage::Magic(i) => bytes[*i % NPY_MAGIC.len()] ^= 0x20,
        HeaderDamage::Cut(n) => bytes.truncate(*n),
        _ => {}
    }
    if !matches!(d, HeaderDamage::Cut(_)) {
        bytes.extend(c.data());
    }
    bytes
}

/// One semantic defect of an otherwise valid file, and the error it must give.
#[derive(Clone, Debug)]
enum Defect {
    None,
    /// The key's step count differs by `delta` from `observations`'.
    Length(&'static str, i64),
    /// Every key has 0 steps.
    NoSteps,
    /// A float key holds this value at this (row-major) position.
    NonFinite(&'static str, f64, usize),
    /// A flag key holds this value at this position.
    NotBool(&'static str, f64, usize),
    /// The key gets an extra dimension of 2 (a shape no layout allows).
    ExtraDim(&'static str),
    /// `observations` has a zero-sized feature dimension.
    ZeroDim,
    Missing(&'static str),
    /// NPZ only: a dtype the importer does not read.
    Dtype(&'static str, &'static str),
}

fn defect(spec: &Spec, hdf5: bool) -> impl Strategy<Value = Defect> + use<> {
    let keys: Vec<&'static str> = spec.cols.iter().map(|c| c.key).collect();
    let others: Vec<&'static str> = keys
        .iter()
        .copied()
        .filter(|k| *k != OBSERVATIONS)
        .collect();
    let vector_obs = spec
        .col(OBSERVATIONS)
        .is_some_and(|c| !(c.ty == Ty::U1 && c.shape.len() >= 3));
    let floats: Vec<&'static str> = others
        .iter()
        .copied()
        .filter(|k| ![TERMINALS, TIMEOUTS].contains(k))
        .chain(vector_obs.then_some(OBSERVATIONS))
        .collect();
    let flag_keys: Vec<&'static str> = others
        .iter()
        .copied()
        .filter(|k| [TERMINALS, TIMEOUTS].contains(k))
        .collect();
    let at = any::<usize>();
    let mut options: Vec<(u32, BoxedStrategy<Defect>)> = vec![
        (3, Just(Defect::None).boxed()),
        (
            3,
            (
                prop::sample::select(others.clone()),
                prop::sample::select(vec![-1i64, 1, 3]),
            )
                .prop_map(|(k, d)| Defect::Length(k, d))
                .boxed(),
        ),
        (1, Just(Defect::NoSteps).boxed()),
        (
            3,
            (
                prop::sample::select(floats),
                prop::sample::select(vec![
                    f64::NAN,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    1e300,
                    -1e300,
                ]),
                at,
            )
                .prop_map(|(k, v, i)| Defect::NonFinite(k, v, i))
                .boxed(),
        ),
        (
            2,
            (
                prop::sample::select(flag_keys),
                prop::sample::select(vec![2.0, -1.0, 0.5, 100.0]),
                at,
            )
                .prop_map(|(k, v, i)| Defect::NotBool(k, v, i))
                .boxed(),
        ),
        (
            2,
            prop::sample::select(keys.clone())
                .prop_map(Defect::ExtraDim)
                .boxed(),
        ),
        (1, Just(Defect::ZeroDim).boxed()),
        (
            2,
            prop::sample::select(keys.clone())
                .prop_map(Defect::Missing)
                .boxed(),
        ),
    ];
    if !hdf5 {
        options.push((
            2,
            (
                prop::sample::select(keys),
                prop::sample::select(vec!["<U3", "|O", "<c8", "|V4", "<M8[s]", "<f16", "|S2"]),
            )
                .prop_map(|(k, d)| Defect::Dtype(k, d))
                .boxed(),
        ));
    }
    prop::strategy::Union::new_weighted(options)
}

/// What reading a file must give.
enum Expect {
    Data(Box<RawDataset>),
    /// The `ImportError` variant (its `Debug` name) and texts its message contains.
    Error(&'static str, Vec<String>),
}

fn numpy_index_of(flat: usize, shape: &[usize]) -> String {
    let mut rest = flat;
    let mut parts = vec![0; shape.len()];
    for (p, &d) in parts.iter_mut().zip(shape).rev() {
        *p = rest % d;
        rest /= d;
    }
    let parts: Vec<String> = parts.iter().map(ToString::to_string).collect();
    format!("[{}]", parts.join(", "))
}

/// Applies `d` to `spec`; returns the damaged spec and what reading it must give.
fn with_defect(mut spec: Spec, d: &Defect, hdf5: bool) -> (Spec, Expect) {
    let quoted = |k: &str| format!("`{k}`");
    let reshape = |c: &mut Col, shape: Vec<usize>| {
        c.shape = shape;
        c.values = values(c.key, c.ty, c.len(), c.len() as u64 + 7);
    };
    let expect = match d {
        Defect::None => Expect::Data(Box::new(spec.expected())),
        Defect::Length(key, delta) => {
            let n = spec.n;
            let len = (n as i64 + delta).max(0) as usize;
            if let Some(c) = spec.cols.iter_mut().find(|c| c.key == *key) {
                let mut shape = c.shape.clone();
                shape[0] = len;
                reshape(c, shape);
            }
            Expect::Error(
                "LengthMismatch",
                vec![format!(
                    "key `{key}` has {len} steps but `observations` has {n}"
                )],
            )
        }
        Defect::NoSteps => {
            spec.n = 0;
            for c in &mut spec.cols {
                let mut shape = c.shape.clone();
                shape[0] = 0;
                reshape(c, shape);
            }
            Expect::Error("NoSteps", vec!["0 steps".to_owned()])
        }
        Defect::NonFinite(key, v, at) => {
            let c = spec.cols.iter_mut().find(|c| c.key == *key);
            let c = c.expect("defect on a present key");
            if !c.ty.is_float() {
                c.ty = if hdf5 { Ty::F8 } else { FLOATS[at % 3] };
            }
            let i = at % c.len();
            c.values[i] = *v;
            let shown = if v.is_nan() {
                "NaN"
            } else if *v < 0.0 {
                "-inf"
            } else {
                "inf"
            };
            Expect::Error(
                "NonFinite",
                vec![format!(
                    "key `{key}`: {shown} at index {}",
                    numpy_index_of(i, &c.shape)
                )],
            )
        }
        Defect::NotBool(key, v, at) => {
            let c = spec.cols.iter_mut().find(|c| c.key == *key);
            let c = c.expect("defect on a present key");
            let fits = |t: Ty| {
                t != Ty::B1 && (v.fract() == 0.0 || t.is_float()) && (*v >= 0.0 || t.is_signed())
            };
            if !fits(c.ty) {
                c.ty = [Ty::F4, Ty::F8, Ty::I8, Ty::I1, Ty::U1]
                    .into_iter()
                    .find(|&t| fits(t))
                    .unwrap_or(Ty::F8);
            }
            let i = at % c.len();
            c.values[i] = *v;
            Expect::Error(
                "NotBoolean",
                vec![format!(
                    "key `{key}`: value {v} at index {i} is not a boolean"
                )],
            )
        }
        Defect::ExtraDim(key) => {
            let c = spec.cols.iter_mut().find(|c| c.key == *key);
            let c = c.expect("defect on a present key");
            // The rank that no layout of this key accepts.
            let bad_rank = match *key {
                OBSERVATIONS if c.ty == Ty::U1 => 5,
                OBSERVATIONS | ACTIONS | QPOS | QVEL => 3,
                _ => c.shape.len() + 1,
            };
            let mut shape = c.shape.clone();
            while shape.len() < bad_rank {
                shape.push(2);
            }
            reshape(c, shape);
            Expect::Error(
                "BadShape",
                vec![format!("key {}: wrong shape", quoted(key))],
            )
        }
        Defect::ZeroDim => {
            let c = spec.cols.iter_mut().find(|c| c.key == OBSERVATIONS);
            let c = c.expect("observations");
            let mut shape = c.shape.clone();
            if shape.len() < 2 {
                shape.push(0);
            } else {
                shape[1] = 0;
            }
            reshape(c, shape);
            Expect::Error(
                "BadShape",
                vec![
                    "`observations`".to_owned(),
                    "no zero-sized dimension".to_owned(),
                ],
            )
        }
        Defect::Missing(key) => {
            spec.cols.retain(|c| c.key != *key);
            if [OBSERVATIONS, ACTIONS, REWARDS, TERMINALS].contains(key) {
                Expect::Error(
                    "MissingKey",
                    vec![format!("required key {} is missing", quoted(key))],
                )
            } else {
                Expect::Data(Box::new(spec.expected()))
            }
        }
        Defect::Dtype(key, descr) => {
            // The descr is written as-is by `npz_members_with`; the data stays.
            Expect::Error(
                "UnsupportedDtype",
                vec![format!("key {}: unsupported dtype '{descr}'", quoted(key))],
            )
        }
    };
    (spec, expect)
}

fn npz_with_defect(spec: &Spec, d: &Defect) -> Vec<u8> {
    let mut members = npz_members(spec);
    if let Defect::Dtype(key, descr) = d {
        let names = [format!("{key}.npy"), (*key).to_owned()];
        if let (Some(m), Some(c)) = (
            members.iter_mut().find(|(n, _)| names.contains(n)),
            spec.col(key),
        ) {
            let mut bytes = npy_header(descr, c.fortran, &c.shape);
            bytes.extend(c.data());
            m.1 = bytes;
        }
    }
    zip_bytes(&members, spec.deflate)
}

fn check_expect(
    result: &Result<RawDataset, ImportError>,
    expect: &Expect,
) -> Result<(), TestCaseError> {
    match (result, expect) {
        (Ok(ds), Expect::Data(want)) => prop_assert_eq!(ds, &**want),
        (Err(e), Expect::Error(kind, needles)) => {
            let msg = e.to_string();
            prop_assert!(
                format!("{e:?}").starts_with(kind),
                "wanted {kind}, got {msg}"
            );
            for needle in needles {
                prop_assert!(msg.contains(needle.as_str()), "{msg:?} lacks {needle:?}");
            }
        }
        (Ok(_), Expect::Error(kind, _)) => {
            return Err(TestCaseError::fail(format!(
                "read without error, wanted {kind}"
            )));
        }
        (Err(e), Expect::Data(_)) => {
            return Err(TestCaseError::fail(format!("valid file refused: {e}")));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(crate::fuzzing::cases(256))]

    /// Arbitrary bytes, some behind the zip / HDF5 / npy signatures, under every extension
    /// (the extension decides when the content is not recognized).
    #[test]
    fn arbitrary_bytes(
        prefix in prop::sample::select(vec![
            &b""[..],
            b"PK\x03\x04",
            b"PK\x05\x06",
            b"\x93NUMPY\x01\x00",
        ]),
        body in prop::collection::vec(any::<u8>(), 0..1024),
        ext in prop::sample::select(vec!["npz", "h5", "bin", "NPZ"]),
    ) {
        let mut bytes = prefix.to_vec();
        bytes.extend(body);
        let result = read_bytes(&bytes, ext)?;
        prop_assert!(result.is_err(), "random bytes read as a dataset");
    }

    /// Valid NPZ files read back exactly; each semantic defect gives its own error.
    #[test]
    fn npz_defects_give_their_errors(
        (spec, defect) in spec().prop_flat_map(|s| {
            let d = defect(&s, false);
            (Just(s), d)
        }),
    ) {
        let (spec, expect) = with_defect(spec, &defect, false);
        let result = read_bytes(&npz_with_defect(&spec, &defect), "npz")?;
        check_expect(&result, &expect)?;
    }

    /// Damaged bytes of valid NPZ files (stored and deflated).
    #[test]
    fn npz_damaged_bytes(
        spec in spec(),
        damage in prop::collection::vec(damage(), 1..4),
    ) {
        let mut bytes = npz_bytes(&spec);
        for d in &damage {
            apply(&mut bytes, d);
        }
        let _ = read_bytes(&bytes, "npz")?;
    }

    /// Damaged `.npy` headers in a sound archive: the zip layer passes, the header
    /// parser and the size checks must catch it.
    #[test]
    fn npz_damaged_headers(
        spec in spec(),
        which in any::<usize>(),
        damage in header_damage(),
    ) {
        let mut members = npz_members(&spec);
        let c = &spec.cols[which % spec.cols.len()];
        let names = [format!("{}.npy", c.key), c.key.to_owned()];
        if let Some(m) = members.iter_mut().find(|(n, _)| names.contains(n)) {
            m.1 = damaged_member(c, &damage);
        }
        let _ = read_bytes(&zip_bytes(&members, spec.deflate), "npz")?;
    }
}

proptest! {
    // libhdf5 writes and parses real files: fewer cases, and the same ones on every run
    // (libhdf5 is not memory-safe, see the module docs: CI must not draw a new input by
    // chance). `PROPTEST_RNG_SEED=<n>` explores others.
    #![proptest_config(crate::fuzzing::fixed_seed(64, 11))]

    /// Valid HDF5 files read back exactly; each semantic defect gives its own error.
    #[test]
    fn hdf5_defects_give_their_errors(
        (spec, defect) in spec().prop_flat_map(|s| {
            let d = defect(&s, true);
            (Just(s), d)
        }),
    ) {
        let (spec, expect) = with_defect(spec, &defect, true);
        let tmp = scratch("h5");
        write_hdf5(&tmp, &spec);
        let result = read_checked(&tmp)?;
        check_expect(&result, &expect)?;
    }

    /// Damaged raw data of valid HDF5 files (see the module docs for why only the data):
    /// what libhdf5 hands back must be validated like any other values.
    #[test]
    fn hdf5_damaged_data(
        spec in spec(),
        damage in prop::collection::vec((any::<usize>(), damage()), 1..4),
    ) {
        let tmp = scratch("h5");
        let ranges = write_hdf5(&tmp, &spec);
        let mut bytes = std::fs::read(&tmp).map_err(|e| TestCaseError::fail(e.to_string()))?;
        for (which, d) in &damage {
            let (offset, len) = ranges[which % ranges.len()];
            let range = offset as usize..(offset + len) as usize;
            // The damage applies inside the range and keeps its length.
            let mut data = bytes[range.clone()].to_vec();
            match d {
                Damage::Truncate(_) | Damage::Insert(..) => apply(&mut data, &Damage::Flip(0.5, 7)),
                d => apply(&mut data, d),
            }
            data.truncate(len as usize);
            bytes[range.start..range.start + data.len()].copy_from_slice(&data);
        }
        std::fs::write(&tmp, &bytes).map_err(|e| TestCaseError::fail(e.to_string()))?;
        if let Err(e) = read_checked(&tmp)? {
            // The metadata is intact: only the values can be wrong.
            prop_assert!(
                matches!(e, ImportError::NonFinite { .. } | ImportError::NotBoolean { .. }),
                "{e}"
            );
        }
    }
}

proptest! {
    // libhdf5 parses these bytes itself, and it can crash on malformed files (module
    // docs): a fixed seed keeps the inputs the same on every run, so CI cannot draw a
    // crashing one by chance. `PROPTEST_RNG_SEED=<n>` explores others.
    #![proptest_config(crate::fuzzing::fixed_seed(64, 7))]

    /// Arbitrary bytes behind the HDF5 signature (at 0, or after a 512-byte user block).
    #[test]
    fn hdf5_signature_then_garbage(
        user_block in any::<bool>(),
        body in prop::collection::vec(any::<u8>(), 0..2048),
    ) {
        let mut bytes = if user_block { vec![0u8; 512] } else { Vec::new() };
        bytes.extend_from_slice(HDF5_SIGNATURE);
        bytes.extend(body);
        let result = read_bytes(&bytes, "bin")?;
        prop_assert!(result.is_err(), "random bytes read as a dataset");
    }
}

/// HDF5 files (valid ones of `spec()` with a few damaged bytes, found by fuzzing) on which
/// libhdf5 1.10.8 corrupts memory and kills the process: SIGBUS in `H5T__conv_i_f`, stack
/// smashing in `H5T__bit_get_d` (both `H5Dread` converting integers to float), SIGSEGV in
/// `H5T_copy` (`H5Dopen`) and in `H5VM_memcpyvv` (contiguous `H5Dread`).
const HDF5_CRASHES: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/src/dataset/source/hdf5_crashes"
);

/// The child half of [`hdf5_crash_corpus`]: reads `FUZZ_READ_FILE`, if set.
#[test]
#[ignore = "run by hdf5_crash_corpus in a child process"]
fn read_file_from_env() {
    if let Some(path) = std::env::var_os("FUZZ_READ_FILE") {
        let _ = read_dataset(Path::new(&path));
    }
}

/// Reads each crash file in a child process and expects it to exit normally.
#[test]
#[ignore = "libhdf5 1.10.8 crashes on these files (the server reads HDF5 in a child process); \
            passes once libhdf5 is fixed"]
fn hdf5_crash_corpus() {
    let exe = std::env::current_exe().expect("test binary");
    let mut crashed = Vec::new();
    let mut files: Vec<_> = std::fs::read_dir(HDF5_CRASHES)
        .expect("list the crash corpus")
        .map(|e| e.expect("dir entry").path())
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for path in files {
        let status = std::process::Command::new(&exe)
            .args(["--exact", "dataset::source::fuzz::read_file_from_env"])
            .args(["--ignored", "--test-threads=1", "-q"])
            .env("FUZZ_READ_FILE", &path)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()
            .expect("run the test binary");
        if !status.success() {
            crashed.push(format!("{}: {status}", path.display()));
        }
    }
    assert!(
        crashed.is_empty(),
        "reading crashed the process: {crashed:#?}"
    );
}
