//! The reader against pickles that Python and numpy write (generated per test by `python3`
//! into a temporary directory), against our own writer, and against hostile input.

use super::*;
use std::path::Path;

/// Writes the fixtures: `{name}_p{protocol}.pkl` for every protocol 2 to 5.
const SCRIPT: &str = r#"
import os, pickle, sys
import numpy as np

out = sys.argv[1]
cases = {
    "i64": np.array([0, 1, -1, 1, 0], dtype=np.int64),
    "i32": np.array([7, -3, 2**31 - 1], dtype=np.int32),
    "f32_pairs": np.array([[1, 0], [0, 1], [0.5, 0.5]], dtype=np.float32),
    "f64_fortran": np.asfortranarray(np.arange(6, dtype=np.float64).reshape(3, 2)),
    "bool": np.array([True, False, True]),
    "big_endian": np.array([1, -2, 300], dtype=">i4"),
    "u8": np.array([0, 255, 17], dtype=np.uint8),
    "empty": np.zeros((0,), dtype=np.int64),
    "list": [0, 1, -1],
    "rows": [[0.5, 0.5]] * 2 + [[1.0, 0.0]],
    "scalars": [np.int64(1), np.int64(0), np.int64(-1)],
    "tuple": (1, 0),
    "dict": {"a": 1},
    "object_array": np.array([1, "x"], dtype=object),
    "structured": np.zeros(2, dtype=[("a", "i4"), ("b", "f4")]),
    "string": "hello",
    "nested": [[[1]]],
}
for name, value in cases.items():
    for protocol in (2, 3, 4, 5):
        with open(os.path.join(out, f"{name}_p{protocol}.pkl"), "wb") as f:
            pickle.dump(value, f, protocol=protocol)

class Evil:
    def __reduce__(self):
        return (os.system, ("touch " + os.path.join(out, "pwned"),))

with open(os.path.join(out, "evil.pkl"), "wb") as f:
    pickle.dump(Evil(), f)
"#;

fn fixtures() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    crate::testing::python(SCRIPT, dir.path(), "numpy");
    dir
}

fn read(dir: &Path, name: &str) -> Result<Array, PickleError> {
    let bytes = std::fs::read(dir.join(name)).expect("fixture");
    read_array(&bytes)
}

#[track_caller]
fn every_protocol(dir: &Path, name: &str, shape: &[usize], elements: Elements) {
    for p in 2..=5 {
        let file = format!("{name}_p{p}.pkl");
        let a = read(dir, &file).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(a.shape, shape, "{file}");
        assert_eq!(a.elements, elements, "{file}");
    }
}

#[test]
fn numpy_arrays_and_lists_read_in_every_protocol() {
    let dir = fixtures();
    let d = dir.path();
    every_protocol(d, "i64", &[5], Elements::Int(vec![0, 1, -1, 1, 0]));
    every_protocol(
        d,
        "i32",
        &[3],
        Elements::Int(vec![7, -3, i64::from(i32::MAX)]),
    );
    every_protocol(
        d,
        "f32_pairs",
        &[3, 2],
        Elements::Float(vec![1.0, 0.0, 0.0, 1.0, 0.5, 0.5]),
    );
    every_protocol(
        d,
        "f64_fortran",
        &[3, 2],
        Elements::Float(vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]),
    );
    every_protocol(d, "bool", &[3], Elements::Int(vec![1, 0, 1]));
    every_protocol(d, "big_endian", &[3], Elements::Int(vec![1, -2, 300]));
    every_protocol(d, "u8", &[3], Elements::Int(vec![0, 255, 17]));
    every_protocol(d, "empty", &[0], Elements::Int(vec![]));
    every_protocol(d, "list", &[3], Elements::Int(vec![0, 1, -1]));
    every_protocol(
        d,
        "rows",
        &[3, 2],
        Elements::Float(vec![0.5, 0.5, 0.5, 0.5, 1.0, 0.0]),
    );
    every_protocol(d, "scalars", &[3], Elements::Int(vec![1, 0, -1]));
    every_protocol(d, "tuple", &[2], Elements::Int(vec![1, 0]));
}

#[test]
fn anything_else_is_refused_and_nothing_runs() {
    let dir = fixtures();
    let d = dir.path();
    let e = read(d, "evil.pkl").expect_err("os.system");
    assert!(e.message.contains("`posix.system`"), "{e}");
    assert!(!d.join("pwned").exists());
    for (name, says) in [
        ("dict", "0x7d"),
        ("object_array", "dtype `O8`"),
        ("structured", "dtype `V8`"),
        ("string", "a string"),
        ("nested", "a list holds a list"),
    ] {
        for p in 2..=5 {
            let file = format!("{name}_p{p}.pkl");
            let e = read(d, &file).expect_err(&file);
            assert!(e.message.contains(says), "{file}: {e}");
        }
    }
}

#[test]
fn our_own_arrays_read_back() {
    let values = [0i64, 1, -1, i64::MAX, i64::MIN];
    let a = read_array(&super::super::i64_array(&values)).unwrap();
    assert_eq!(a.shape, [5]);
    assert_eq!(a.elements, Elements::Int(values.to_vec()));
    let a = read_array(&super::super::i32_array(&[3, -4])).unwrap();
    assert_eq!(a.elements, Elements::Int(vec![3, -4]));
}

#[test]
fn hostile_bytes_are_errors_not_crashes() {
    let good = super::super::i64_array(&[1, 2, 3]);
    // Every truncation and every single-byte change of a real pickle.
    for cut in 0..good.len() {
        let _ = read_array(&good[..cut]);
    }
    for i in 0..good.len() {
        for b in [0u8, 0x7f, 0x80, 0xff] {
            let mut bad = good.clone();
            bad[i] = b;
            let _ = read_array(&bad);
        }
    }
    // A length far past the input is refused before anything is allocated.
    let huge = [&b"\x80\x04\x8e"[..], &u64::MAX.to_le_bytes(), b"."].concat();
    assert!(
        read_array(&huge)
            .unwrap_err()
            .message
            .contains("ends early")
    );
    // A list appended into itself.
    let cycle = b"\x80\x02]q\x00h\x00a.";
    assert!(read_array(cycle).is_err());
    // Tuples nested a million deep.
    let mut deep = b"\x80\x02K\x01".to_vec();
    deep.extend(std::iter::repeat_n(0x85u8, 1_000_000));
    deep.push(b'.');
    assert!(
        read_array(&deep)
            .unwrap_err()
            .message
            .contains("nest deeper")
    );
    // One big buffer duplicated many times costs nothing until it is decoded, then counts.
    let mut dup = b"\x80\x04]".to_vec();
    dup.extend(b"(");
    dup.extend(std::iter::repeat_n(b'K', 1).chain([1u8]));
    dup.extend(std::iter::repeat_n(b'2', 100_000));
    dup.extend(b"e.");
    let a = read_array(&dup).unwrap();
    assert_eq!(a.shape, [100_001]);
}
