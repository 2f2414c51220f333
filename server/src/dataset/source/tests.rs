//! Tests of the dataset reader against files written by real h5py and numpy.
//!
//! Fixtures are generated per test into a temporary directory by `python3`
//! (needs `pip install h5py numpy`); a missing module fails the test rather
//! than skipping it, so a green run always means the formats were exercised.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use super::*;

mod stream;

/// Shared by every fixture script. `base(n)` is the canonical small dataset;
/// `expect_base` below is its Rust mirror.
const PRELUDE: &str = r#"
import os, sys
try:
    import numpy as np
    import h5py
except ImportError as e:
    sys.exit(f"generating test fixtures needs numpy and h5py (pip install h5py numpy): {e}")
os.chdir(sys.argv[1])

def base(n=5, dtype="float32"):
    i = np.arange(n)
    return {
        "observations": (np.arange(n * 3).reshape(n, 3) + 0.25).astype(dtype),
        "actions": (np.arange(n * 2).reshape(n, 2) * 0.5 - 1).astype(dtype),
        "rewards": (i - 1.5).astype(dtype),
        "terminals": i % 3 == 2,
        "timeouts": i % 4 == 1,
    }

def with_infos(d, n=5):
    d["infos/qpos"] = (np.arange(n * 4).reshape(n, 4) + 0.125).astype("float32")
    d["infos/qvel"] = -np.arange(n * 2).reshape(n, 2).astype("float64")
    return d

def write_h5(name, d, **kw):
    with h5py.File(name, "w") as f:
        for k, v in d.items():
            f.create_dataset(k, data=v, **kw)

def both(name, d):
    write_h5(name + ".h5", d)
    np.savez(name + ".npz", **d)

def cut(name, out):
    data = open(name, "rb").read()
    open(out, "wb").write(data[: len(data) // 2])
"#;

struct Fixture {
    dir: tempfile::TempDir,
}

impl Fixture {
    #[track_caller]
    fn new(script: &str) -> Self {
        let dir = tempfile::tempdir().expect("create temp dir");
        let full = format!("{PRELUDE}\n{script}");
        let out = Command::new("python3")
            .arg("-c")
            .arg(&full)
            .arg(dir.path())
            .output()
            .expect("running python3 (needed to generate fixtures with h5py/numpy)");
        assert!(
            out.status.success(),
            "fixture script failed (it needs python3 with h5py and numpy: `pip install h5py numpy`)\n\
             --- stderr ---\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        if !out.stderr.is_empty() {
            eprintln!("{}", String::from_utf8_lossy(&out.stderr));
        }
        Fixture { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
}

fn seq(n: usize, f: impl Fn(usize) -> f32) -> Vec<f32> {
    (0..n).map(f).collect()
}

#[track_caller]
fn expect_base(ds: &RawDataset, n: usize) {
    assert_eq!(ds.num_steps, n);
    assert_eq!(
        ds.observations,
        Observations::Vector {
            data: seq(n * 3, |i| i as f32 + 0.25),
            dim: 3
        }
    );
    assert_eq!(ds.act_dim, 2);
    assert_eq!(ds.actions, seq(n * 2, |i| i as f32 * 0.5 - 1.0));
    assert_eq!(ds.rewards, seq(n, |i| i as f32 - 1.5));
    let terminals: Vec<bool> = (0..n).map(|i| i % 3 == 2).collect();
    assert_eq!(ds.terminals, terminals);
}

#[track_caller]
fn expect_timeouts(ds: &RawDataset, n: usize) {
    let timeouts: Vec<bool> = (0..n).map(|i| i % 4 == 1).collect();
    assert_eq!(ds.timeouts, timeouts);
    assert!(ds.warnings.is_empty(), "{:?}", ds.warnings);
}

#[track_caller]
fn expect_infos(ds: &RawDataset, n: usize) {
    assert_eq!(ds.qpos_dim, 4);
    assert_eq!(ds.qpos, Some(seq(n * 4, |i| i as f32 + 0.125)));
    assert_eq!(ds.qvel_dim, 2);
    assert_eq!(ds.qvel, Some(seq(n * 2, |i| -(i as f32))));
}

#[track_caller]
fn expect_full(path: &Path, n: usize) {
    let ds = read_dataset(path).unwrap_or_else(|e| panic!("{e}"));
    expect_base(&ds, n);
    expect_timeouts(&ds, n);
    expect_infos(&ds, n);
}

/// Asserts an error whose message names the file and contains `needles`.
#[track_caller]
fn expect_err(path: &Path, needles: &[&str]) -> ImportError {
    let err = match read_dataset(path) {
        Ok(_) => panic!("{} was read without error", path.display()),
        Err(e) => e,
    };
    let msg = err.to_string();
    assert!(
        msg.contains(&path.display().to_string()),
        "message does not name the file: {msg}"
    );
    for needle in needles {
        assert!(msg.contains(needle), "message lacks {needle:?}: {msg}");
    }
    err
}

#[test]
fn hdf5_with_infos_and_timeouts() {
    let fx = Fixture::new(r#"write_h5("good.h5", with_infos(base()))"#);
    expect_full(&fx.path("good.h5"), 5);
    let direct = read_hdf5(&fx.path("good.h5")).unwrap_or_else(|e| panic!("{e}"));
    expect_infos(&direct, 5);
}

#[test]
fn hdf5_gzip_chunked() {
    let fx = Fixture::new(
        r#"
d = with_infos(base(1000), 1000)
write_h5("auto.h5", d, compression="gzip", chunks=True)
with h5py.File("many.h5", "w") as f:
    for k, v in d.items():
        f.create_dataset(k, data=v, compression="gzip", shuffle=True, chunks=(64,) + v.shape[1:])
for name in ["auto.h5", "many.h5"]:
    with h5py.File(name) as f:
        assert f["observations"].compression == "gzip" and f["observations"].chunks
"#,
    );
    expect_full(&fx.path("auto.h5"), 1000);
    expect_full(&fx.path("many.h5"), 1000);
}

#[test]
fn hdf5_float64() {
    let fx = Fixture::new(r#"write_h5("f64.h5", with_infos(base(dtype="float64")))"#);
    expect_full(&fx.path("f64.h5"), 5);
}

#[test]
fn images_hdf5_and_npz() {
    let fx = Fixture::new(
        r#"
for shape in [(5, 8, 8, 3), (5, 8, 8)]:
    d = base()
    d["observations"] = (np.arange(np.prod(shape)) % 251).astype(np.uint8).reshape(shape)
    both(f"img{len(shape)}", d)
    d["observations"] = np.asfortranarray(d["observations"])
    np.savez(f"img{len(shape)}f.npz", **d)
"#,
    );
    for (name, channels) in [
        ("img4.h5", 3),
        ("img4.npz", 3),
        ("img4f.npz", 3),
        ("img3.h5", 1),
        ("img3.npz", 1),
        ("img3f.npz", 1),
    ] {
        let ds = read_dataset(&fx.path(name)).unwrap_or_else(|e| panic!("{e}"));
        let expected: Vec<u8> = (0..5 * 8 * 8 * channels).map(|i| (i % 251) as u8).collect();
        assert_eq!(
            ds.observations,
            Observations::Image {
                data: expected,
                height: 8,
                width: 8,
                channels
            },
            "{name}"
        );
        assert_eq!(ds.actions, seq(10, |i| i as f32 * 0.5 - 1.0), "{name}");
    }
}

#[test]
fn image_layouts_nhwc_nchw_and_the_ambiguous_case() {
    let fx = Fixture::new(
        r#"
for name, shape, axes in [("chw_rgb", (5, 3, 6, 7), (0, 2, 3, 1)),
                          ("chw_gray", (5, 1, 6, 7), (0, 2, 3, 1)),
                          ("hwc_rgba", (5, 6, 7, 4), (0, 1, 2, 3)),
                          ("either", (5, 3, 6, 4), None)]:
    d = base()
    d["observations"] = (np.arange(np.prod(shape)) % 251).astype(np.uint8).reshape(shape)
    both(name, d)
    if axes:
        # What the reader must give: the frames as [N, H, W, C].
        np.save(name + "_hwc.npy", d["observations"].transpose(axes))
"#,
    );
    let hwc = |name: &str| -> Vec<u8> {
        let bytes = std::fs::read(fx.path(&format!("{name}_hwc.npy"))).unwrap();
        // A .npy header is padded to a multiple of 64 bytes; the data follows.
        let header = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        bytes[10 + header..].to_vec()
    };
    for (name, hw_c) in [
        ("chw_rgb", (6, 7, 3)),
        ("chw_gray", (6, 7, 1)),
        ("hwc_rgba", (6, 7, 4)),
    ] {
        for ext in ["h5", "npz"] {
            let ds = read_dataset(&fx.path(&format!("{name}.{ext}")))
                .unwrap_or_else(|e| panic!("{name}.{ext}: {e}"));
            assert_eq!(
                ds.observations,
                Observations::Image {
                    data: hwc(name),
                    height: hw_c.0,
                    width: hw_c.1,
                    channels: hw_c.2,
                },
                "{name}.{ext}"
            );
        }
    }
    // [N, 3, 6, 4]: channels first (3) or last (4)? Auto refuses; either choice reads.
    for ext in ["h5", "npz"] {
        let path = fx.path(&format!("either.{ext}"));
        let e = read_dataset(&path).unwrap_err().to_string();
        assert!(
            e.contains("could be NHWC or NCHW") && e.contains("nchw"),
            "{e}"
        );
        let with = |image_layout| {
            let opts = ReadOptions {
                max_array_bytes: cap::DEFAULT_MAX_ARRAY_BYTES,
                image_layout,
            };
            match read_dataset_with(&path, &opts).unwrap().observations {
                Observations::Image {
                    height,
                    width,
                    channels,
                    ..
                } => (height, width, channels),
                other => panic!("{other:?}"),
            }
        };
        assert_eq!(with(ImageLayout::Nchw), (6, 4, 3));
        assert_eq!(with(ImageLayout::Nhwc), (3, 6, 4));
    }
}

#[test]
fn frame_stacks_are_stored_once_and_rebuilt_exactly() {
    let fx = Fixture::new(
        r#"
rng = np.random.default_rng(3)
def stacks(episodes, k=4, h=6, w=5):
    out = []
    for T in episodes:
        frames = rng.integers(0, 256, (T, h, w), dtype=np.uint8)
        for t in range(T):
            # D4RL-Atari style: the last k frames, the first repeated before the episode.
            idx = [max(0, t - k + 1 + j) for j in range(k)]
            out.append(frames[idx])
    return np.array(out)
d = base(n=30)
d["observations"] = stacks([12, 10, 8])
d["terminals"] = np.zeros(30, bool)
d["timeouts"] = np.isin(np.arange(30), [11, 21, 29])
both("stacked", d)
np.save("stacked_chw.npy", d["observations"])
"#,
    );
    let bytes = std::fs::read(fx.path("stacked_chw.npy")).unwrap();
    let header = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let original = &bytes[10 + header..];
    for ext in ["h5", "npz"] {
        let ds = read_dataset(&fx.path(&format!("stacked.{ext}"))).unwrap();
        let Observations::Image {
            data,
            height,
            width,
            channels,
        } = &ds.observations
        else {
            panic!("images expected");
        };
        assert_eq!(
            (*height, *width, *channels),
            (6, 5, 1),
            "{ext}: the newest frame only"
        );
        assert_eq!(data.len(), 30 * 30, "{ext}: stored once");
        let stack = ds.frame_stack.as_ref().expect("detected as a stack");
        assert_eq!(stack.depth, 4);
        assert_eq!(
            stack.breaks.iter().map(|b| b.0).collect::<Vec<_>>(),
            vec![0, 12, 22],
            "{ext}: the episode starts"
        );
        assert_eq!(restack(data, 30, stack), original, "{ext}");
        // Asked for NCHW, it stays four channels.
        let opts = ReadOptions {
            max_array_bytes: cap::DEFAULT_MAX_ARRAY_BYTES,
            image_layout: ImageLayout::Nchw,
        };
        let ds = read_dataset_with(&fx.path(&format!("stacked.{ext}")), &opts).unwrap();
        assert!(ds.frame_stack.is_none());
        assert!(matches!(
            ds.observations,
            Observations::Image { channels: 4, .. }
        ));
    }
}

#[test]
fn uint8_rank2_is_a_vector() {
    let fx = Fixture::new(
        r#"
d = base()
d["observations"] = np.arange(15, dtype=np.uint8).reshape(5, 3)
both("u8", d)
"#,
    );
    for name in ["u8.h5", "u8.npz"] {
        let ds = read_dataset(&fx.path(name)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            ds.observations,
            Observations::Vector {
                data: seq(15, |i| i as f32),
                dim: 3
            }
        );
    }
}

#[test]
fn npz_plain_and_compressed() {
    let fx = Fixture::new(
        r#"
np.savez("plain.npz", **with_infos(base()))
np.savez_compressed("packed.npz", **with_infos(base()))
import zipfile
assert "infos/qpos.npy" in zipfile.ZipFile("plain.npz").namelist()
assert zipfile.ZipFile("packed.npz").infolist()[0].compress_type == zipfile.ZIP_DEFLATED
"#,
    );
    expect_full(&fx.path("plain.npz"), 5);
    expect_full(&fx.path("packed.npz"), 5);
    let direct = read_npz(&fx.path("packed.npz")).unwrap_or_else(|e| panic!("{e}"));
    expect_infos(&direct, 5);
}

#[test]
fn npz_members_without_npy_suffix() {
    let fx = Fixture::new(
        r#"
import io, zipfile
with zipfile.ZipFile("bare.npz", "w") as z:
    for k, v in with_infos(base()).items():
        buf = io.BytesIO()
        np.save(buf, v)
        z.writestr(k, buf.getvalue())
"#,
    );
    expect_full(&fx.path("bare.npz"), 5);
}

#[test]
fn npz_fortran_order_and_big_endian() {
    let fx = Fixture::new(
        r#"
d = with_infos(base())
d["observations"] = np.asfortranarray(d["observations"]).astype(">f4", order="F")
d["actions"] = d["actions"].astype(">f8")
d["rewards"] = d["rewards"].astype(">f2")
d["terminals"] = d["terminals"].astype(">i4")
d["infos/qpos"] = np.asfortranarray(d["infos/qpos"].astype(">f8"))
d["infos/qvel"] = (np.arange(10).reshape(5, 2) * -1).astype(">i8")
np.savez("odd.npz", **d)
assert np.load("odd.npz")["observations"].flags.f_contiguous
"#,
    );
    expect_full(&fx.path("odd.npz"), 5);
}

#[test]
fn integer_and_float16_arrays() {
    let fx = Fixture::new(
        r#"
d = with_infos(base(dtype="float16"))
d["infos/qpos"] = d["infos/qpos"].astype("float64")
d["terminals"] = d["terminals"].astype("float16")
d["timeouts"] = d["timeouts"].astype("uint64")
both("half", d)
d = base()
d["observations"] = np.arange(15, dtype=np.int64).reshape(5, 3)
d["actions"] = np.arange(10, dtype=np.int16).reshape(5, 2) - 3
d["rewards"] = np.arange(5, dtype=np.uint32)
d["terminals"] = d["terminals"].astype("float32")
d["timeouts"] = d["timeouts"].astype("int8")
both("ints", d)
"#,
    );
    for name in ["half.h5", "half.npz"] {
        let path = fx.path(name);
        expect_full(&path, 5);
    }
    for name in ["ints.h5", "ints.npz"] {
        let ds = read_dataset(&fx.path(name)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            ds.observations,
            Observations::Vector {
                data: seq(15, |i| i as f32),
                dim: 3
            }
        );
        assert_eq!(ds.actions, seq(10, |i| i as f32 - 3.0));
        assert_eq!(ds.rewards, seq(5, |i| i as f32));
        assert_eq!(ds.terminals, [false, false, true, false, false]);
        expect_timeouts(&ds, 5);
    }
}

/// Every finite float16 value, decoded by libhdf5 and by our own NPZ code,
/// must equal numpy's own float32 conversion (stored alongside as qpos).
#[test]
fn float16_conversion_is_exact() {
    let fx = Fixture::new(
        r#"
bits = np.arange(65536, dtype=np.uint16)
h = bits.view(np.float16)
h = h[np.isfinite(h)].reshape(-1, 1)
n = len(h)
d = {
    "observations": h,
    "actions": np.zeros((n, 1), np.float32),
    "rewards": np.zeros(n, np.float32),
    "terminals": np.zeros(n, bool),
    "timeouts": np.zeros(n, bool),
    "infos/qpos": h.astype(np.float32),
}
both("all_f16", d)
"#,
    );
    for name in ["all_f16.h5", "all_f16.npz"] {
        let ds = read_dataset(&fx.path(name)).unwrap_or_else(|e| panic!("{e}"));
        let Observations::Vector { data, .. } = &ds.observations else {
            panic!("not a vector")
        };
        let expected = ds.qpos.as_ref().expect("qpos");
        assert_eq!(data.len(), 63488);
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(data), bits(expected), "{name}");
    }
}

#[test]
fn float16_special_values() {
    use super::npz::f16_to_f32 as f;
    assert_eq!(f(0x3c00), 1.0);
    assert_eq!(f(0xc000), -2.0);
    assert_eq!(f(0x7bff), 65504.0);
    assert_eq!(f(0x0001), 2f32.powi(-24));
    assert_eq!(f(0x8000).to_bits(), (-0.0f32).to_bits());
    assert_eq!(f(0x7c00), f32::INFINITY);
    assert_eq!(f(0xfc00), f32::NEG_INFINITY);
    assert!(f(0x7e00).is_nan());
}

#[test]
fn missing_timeouts_is_a_warning() {
    let fx = Fixture::new(
        r#"
d = with_infos(base())
del d["timeouts"]
both("nt", d)
"#,
    );
    for name in ["nt.h5", "nt.npz"] {
        let ds = read_dataset(&fx.path(name)).unwrap_or_else(|e| panic!("{e}"));
        expect_base(&ds, 5);
        expect_infos(&ds, 5);
        assert_eq!(ds.timeouts, [false; 5]);
        assert_eq!(ds.warnings.len(), 1);
        assert!(ds.warnings[0].contains("timeouts"), "{:?}", ds.warnings);
    }
}

#[test]
fn without_infos_qpos_is_none() {
    let fx = Fixture::new(r#"both("plain", base())"#);
    for name in ["plain.h5", "plain.npz"] {
        let ds = read_dataset(&fx.path(name)).unwrap_or_else(|e| panic!("{e}"));
        expect_base(&ds, 5);
        expect_timeouts(&ds, 5);
        assert_eq!(
            (ds.qpos, ds.qpos_dim, ds.qvel, ds.qvel_dim),
            (None, 0, None, 0)
        );
    }
}

#[test]
fn extra_keys_are_ignored() {
    let fx = Fixture::new(
        r#"
d = base()
d["infos/action_log_probs"] = np.zeros(5)
d["metadata/algorithm"] = np.array([b"sac"])
d["next_observations"] = np.zeros((3, 3))
both("extra", d)
"#,
    );
    for name in ["extra.h5", "extra.npz"] {
        let ds = read_dataset(&fx.path(name)).unwrap_or_else(|e| panic!("{e}"));
        expect_base(&ds, 5);
        expect_timeouts(&ds, 5);
    }
}

#[test]
fn missing_actions() {
    let fx = Fixture::new(
        r#"
d = base()
del d["actions"]
both("noact", d)
"#,
    );
    for name in ["noact.h5", "noact.npz"] {
        let err = expect_err(&fx.path(name), &["`actions`", "missing", "observations"]);
        assert!(matches!(err, ImportError::MissingKey { .. }), "{err:?}");
    }
}

#[test]
fn rewards_length_mismatch() {
    let fx = Fixture::new(
        r#"
d = base()
d["rewards"] = d["rewards"][:4]
both("short", d)
"#,
    );
    for name in ["short.h5", "short.npz"] {
        expect_err(
            &fx.path(name),
            &["`rewards`", "4 steps", "`observations` has 5"],
        );
    }
}

#[test]
fn nan_in_observations_names_the_index() {
    let fx = Fixture::new(
        r#"
d = base()
d["observations"][2, 1] = np.nan
d["observations"][3, 0] = np.nan
both("nan", d)
"#,
    );
    for name in ["nan.h5", "nan.npz"] {
        let err = expect_err(&fx.path(name), &["`observations`", "NaN", "[2, 1]"]);
        assert!(matches!(err, ImportError::NonFinite { .. }), "{err:?}");
    }
}

#[test]
fn inf_in_rewards() {
    let fx = Fixture::new(
        r#"
d = base()
d["rewards"][3] = -np.inf
both("inf", d)
d = base(dtype="float64")
d["rewards"][1] = 1e300
both("overflow", d)
"#,
    );
    for name in ["inf.h5", "inf.npz"] {
        expect_err(&fx.path(name), &["`rewards`", "-inf", "[3]"]);
    }
    // Finite in float64 but not representable in f32.
    for name in ["overflow.h5", "overflow.npz"] {
        expect_err(&fx.path(name), &["`rewards`", "inf", "[1]"]);
    }
}

#[test]
fn string_dtype_in_actions() {
    let fx = Fixture::new(
        r#"
d = base()
d["actions"] = np.array([b"left", b"right", b"up", b"up", b"down"])
write_h5("bytes.h5", d)
d["actions"] = np.array(["left", "right", "up", "up", "down"])
np.savez("str.npz", **d)
with h5py.File("vlen.h5", "w") as f:
    for k, v in d.items():
        f.create_dataset(k, data=v.astype(h5py.string_dtype()) if k == "actions" else v)
d["actions"] = np.zeros(5, dtype=[("x", "f4"), ("y", "f4")])
both("compound", d)
"#,
    );
    for name in [
        "bytes.h5",
        "str.npz",
        "vlen.h5",
        "compound.h5",
        "compound.npz",
    ] {
        let err = expect_err(&fx.path(name), &["key `actions`: unsupported dtype"]);
        assert!(
            matches!(err, ImportError::UnsupportedDtype { .. }),
            "{err:?}"
        );
    }
    expect_err(&fx.path("str.npz"), &["'<U5' (string)"]);
}

#[test]
fn terminals_must_be_zero_or_one() {
    let fx = Fixture::new(
        r#"
d = base()
d["terminals"] = np.array([0, 0, 2, 0, 1], dtype=np.int8)
both("two", d)
d["terminals"] = np.array([0, -1, 0, 0, 1], dtype=np.int64)
both("neg", d)
d["terminals"] = np.array([0, 0, 0, 0.5, 1], dtype=np.float32)
both("half", d)
d["terminals"] = np.array([0, 0, 0, 1, 256], dtype=np.uint16)
both("wide", d)
# h5py's bool enum holding a value outside FALSE/TRUE.
with h5py.File("enum.h5", "w") as f:
    for k, v in base().items():
        if k == "terminals":
            ds = f.create_dataset(k, (5,), dtype=h5py.enum_dtype({"FALSE": 0, "TRUE": 1}, basetype="i1"))
            ds[...] = np.array([0, 1, 0, 5, 0], dtype="i1")
        else:
            f.create_dataset(k, data=v)
"#,
    );
    for name in ["two.h5", "two.npz"] {
        expect_err(&fx.path(name), &["`terminals`", "value 2", "index 2"]);
    }
    for name in ["neg.h5", "neg.npz"] {
        expect_err(&fx.path(name), &["`terminals`", "value -1", "index 1"]);
    }
    for name in ["half.h5", "half.npz"] {
        expect_err(&fx.path(name), &["`terminals`", "value 0.5", "index 3"]);
    }
    for name in ["wide.h5", "wide.npz"] {
        expect_err(&fx.path(name), &["`terminals`", "value 256", "index 4"]);
    }
    expect_err(&fx.path("enum.h5"), &["`terminals`", "value 5", "index 3"]);
}

#[test]
fn wrong_ranks() {
    let fx = Fixture::new(
        r#"
d = base(); d["actions"] = np.zeros((5, 2, 2), np.float32); both("act3", d)
d = base(); d["rewards"] = np.zeros((5, 2), np.float32); both("rew2", d)
d = base(); d["observations"] = np.zeros((5, 2, 2), np.float32); both("obs3", d)
d = base(); d["observations"] = np.zeros((5, 0), np.float32); both("obs0", d)
d = base(); d["terminals"] = np.zeros((5, 3), bool); both("term2", d)
d = base(); d["infos/qpos"] = np.zeros((5, 2, 2), np.float32); both("qpos3", d)
with h5py.File("scalar.h5", "w") as f:
    for k, v in base().items():
        f.create_dataset(k, data=v)
    del f["observations"]
    f["observations"] = 1.0
"#,
    );
    let cases = [
        ("act3", "`actions`: wrong shape [5, 2, 2]"),
        ("rew2", "`rewards`: wrong shape [5, 2]"),
        ("obs3", "`observations`: wrong shape [5, 2, 2]"),
        ("obs0", "`observations`: wrong shape [5, 0]"),
        ("term2", "`terminals`: wrong shape [5, 3]"),
        ("qpos3", "`infos/qpos`: wrong shape [5, 2, 2]"),
    ];
    for (stem, needle) in cases {
        for ext in ["h5", "npz"] {
            let err = expect_err(&fx.path(&format!("{stem}.{ext}")), &[needle]);
            assert!(matches!(err, ImportError::BadShape { .. }), "{err:?}");
        }
    }
    expect_err(&fx.path("scalar.h5"), &["`observations`: wrong shape []"]);
}

#[test]
fn zero_steps() {
    let fx = Fixture::new(r#"both("empty", base(0))"#);
    for name in ["empty.h5", "empty.npz"] {
        let err = expect_err(&fx.path(name), &["0 steps"]);
        assert!(matches!(err, ImportError::NoSteps { .. }), "{err:?}");
    }
}

#[test]
fn truncated_files() {
    let fx = Fixture::new(
        r#"
both("good", with_infos(base(200), 200))
np.savez_compressed("good_c.npz", **with_infos(base(200), 200))
for name in ["good.h5", "good.npz", "good_c.npz"]:
    cut(name, "half_" + name)
"#,
    );
    let err = expect_err(&fx.path("half_good.h5"), &["HDF5", "truncated"]);
    assert!(matches!(err, ImportError::Corrupt { .. }), "{err:?}");
    let err = read_hdf5(&fx.path("half_good.h5")).expect_err("truncated");
    assert!(matches!(err, ImportError::Corrupt { .. }), "{err:?}");
    for name in ["half_good.npz", "half_good_c.npz"] {
        let err = expect_err(&fx.path(name), &["NPZ"]);
        assert!(matches!(err, ImportError::Corrupt { .. }), "{err:?}");
    }
}

#[test]
fn garbage_and_empty_files() {
    let fx = Fixture::new(
        r#"
junk = np.random.default_rng(0).bytes(4096)
for name in ["junk.bin", "junk.h5", "junk.npz"]:
    open(name, "wb").write(junk)
for name in ["empty.h5", "empty.npz", "empty"]:
    open(name, "wb").close()
"#,
    );
    let err = expect_err(&fx.path("junk.bin"), &["unrecognized file format"]);
    assert!(matches!(err, ImportError::UnknownFormat { .. }), "{err:?}");
    let err = expect_err(&fx.path("junk.h5"), &["HDF5"]);
    assert!(matches!(err, ImportError::Corrupt { .. }), "{err:?}");
    let err = expect_err(&fx.path("junk.npz"), &["NPZ"]);
    assert!(matches!(err, ImportError::Corrupt { .. }), "{err:?}");
    for name in ["empty.h5", "empty.npz", "empty"] {
        let err = expect_err(&fx.path(name), &["empty"]);
        assert!(matches!(err, ImportError::EmptyFile { .. }), "{err:?}");
    }
    // The format-specific readers fail cleanly on these too.
    for name in ["empty.h5", "junk.bin"] {
        let err = read_hdf5(&fx.path(name)).expect_err("not HDF5");
        assert!(err.to_string().contains(name), "{err}");
        let err = read_npz(&fx.path(name)).expect_err("not NPZ");
        assert!(err.to_string().contains(name), "{err}");
    }
    let err = read_dataset(&fx.path("missing.h5")).expect_err("missing");
    assert!(matches!(err, ImportError::Io { .. }), "{err:?}");
}

#[test]
fn format_is_detected_from_content() {
    let fx = Fixture::new(
        r#"
write_h5("h5_data.bin", with_infos(base()))
with open("npz_data.dat", "wb") as fh:
    np.savez(fh, **with_infos(base()))
import shutil
shutil.copy("npz_data.dat", "npz_named.h5")
with h5py.File("userblock.h5", "w", userblock_size=1024) as f:
    for k, v in with_infos(base()).items():
        f.create_dataset(k, data=v)
"#,
    );
    for name in [
        "h5_data.bin",
        "npz_data.dat",
        "npz_named.h5",
        "userblock.h5",
    ] {
        expect_full(&fx.path(name), 5);
    }
}

#[test]
fn links_to_other_files_are_refused() {
    let fx = Fixture::new(
        r#"
d = base()
write_h5("other.h5", {"a": d["actions"]})
with h5py.File("ext.h5", "w") as f:
    for k, v in d.items():
        if k == "actions":
            f[k] = h5py.ExternalLink("other.h5", "/a")
        else:
            f.create_dataset(k, data=v)
    assert f["actions"].shape == (5, 2)
with h5py.File("soft.h5", "w") as f:
    for k, v in d.items():
        f.create_dataset("data/" + k, data=v)
        f[k] = h5py.SoftLink("/data/" + k)
"#,
    );
    expect_err(&fx.path("ext.h5"), &["`actions`", "external link"]);
    expect_err(&fx.path("soft.h5"), &["`observations`", "soft link"]);
}

#[test]
fn npz_corruption_is_detected() {
    let fx = Fixture::new(
        r#"
import io, zipfile
d = base()
np.savez("flip.npz", **d)
data = bytearray(open("flip.npz", "rb").read())
at = data.find(d["observations"].tobytes())
assert at > 0
data[at + 5] ^= 0x40
open("flip.npz", "wb").write(data)

# A header claiming a billion rows over 60 bytes of data.
with zipfile.ZipFile("liar.npz", "w") as z:
    for k, v in d.items():
        buf = io.BytesIO()
        np.save(buf, v)
        raw = buf.getvalue()
        if k == "observations":
            raw = raw.replace(b"(5, 3)", b"(1000000000, 3)").replace(b" " * 9 + b"\n", b"\n")
        z.writestr(k + ".npy", raw)

# A header whose dtype nests deep enough to overflow a recursive parser.
with zipfile.ZipFile("deep.npz", "w") as z:
    for k, v in d.items():
        buf = io.BytesIO()
        np.save(buf, v)
        raw = buf.getvalue()
        if k == "observations":
            hdr = "{'descr': " + "[" * 32000 + "]" * 32000 + ", 'fortran_order': False, 'shape': (5, 3), }"
            hdr = hdr + " " * (63 - (len(hdr) + 10) % 64) + "\n"
            raw = b"\x93NUMPY\x01\x00" + len(hdr).to_bytes(2, "little") + hdr.encode() + v.tobytes()
        z.writestr(k + ".npy", raw)
"#,
    );
    expect_err(&fx.path("flip.npz"), &["`observations`", "checksum"]);
    let err = expect_err(&fx.path("deep.npz"), &["`observations`", "bad .npy header"]);
    assert!(err.to_string().len() < 1000, "{err}");
    expect_err(
        &fx.path("liar.npz"),
        &["`observations`", "1000000000", "holds 60 bytes"],
    );
}

/// Damaged copies of good files must give errors or data, never panics.
#[test]
fn damaged_files_never_panic() {
    let fx = Fixture::new(
        r#"
both("good", with_infos(base(50), 50))
np.savez_compressed("good_c.npz", **with_infos(base(50), 50))
rng = np.random.default_rng(1)
for name in ["good.h5", "good.npz", "good_c.npz"]:
    data = open(name, "rb").read()
    for i in range(60):
        b = bytearray(data)
        for _ in range(1 + i % 4):
            b[rng.integers(len(b))] ^= 1 << int(rng.integers(8))
        open(f"flip{i}_{name}", "wb").write(b)
        open(f"cut{i}_{name}", "wb").write(data[: len(data) * i // 60])
"#,
    );
    let mut outcomes = [0usize; 2];
    for entry in std::fs::read_dir(fx.dir.path()).expect("list fixtures") {
        let path = entry.expect("dir entry").path();
        outcomes[usize::from(read_dataset(&path).is_ok())] += 1;
    }
    assert!(
        outcomes[0] > 100,
        "expected most damaged files to fail: {outcomes:?}"
    );
}

/// `cargo test --release -- --ignored --nocapture read_timing_1m` prints the time.
#[test]
#[ignore = "slow: writes and reads a 1M-step dataset"]
fn read_timing_1m() {
    let fx = Fixture::new(
        r#"
n = 1_000_000
rng = np.random.default_rng(0)
d = {
    "observations": rng.standard_normal((n, 17), dtype=np.float32),
    "actions": rng.uniform(-1, 1, (n, 6)).astype(np.float32),
    "rewards": rng.standard_normal(n, dtype=np.float32),
    "terminals": rng.random(n) < 0.001,
    "timeouts": np.arange(n) % 1000 == 999,
}
write_h5("big.h5", d, compression="gzip", chunks=True)
np.savez("big.npz", **d)
np.savez_compressed("big_c.npz", **d)
import time
with h5py.File("big.h5") as f:
    print("chunks:", {k: f[k].chunks for k in f}, file=sys.stderr)
    t = time.time()
    for k in f:
        f[k][...]
    print(f"h5py (bundled HDF5 {h5py.version.hdf5_version}) reads big.h5 in {time.time() - t:.3f} s", file=sys.stderr)
"#,
    );
    for name in ["big.h5", "big.npz", "big_c.npz"] {
        let path = fx.path(name);
        let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        // Resets the peak-RSS counter so each read's peak is its own.
        let _ = std::fs::write("/proc/self/clear_refs", "5");
        let before = peak_rss_mib();
        let start = Instant::now();
        let ds = read_dataset(&path).unwrap_or_else(|e| panic!("{e}"));
        let elapsed = start.elapsed();
        assert_eq!(ds.num_steps, 1_000_000);
        assert_eq!(ds.actions.len(), 6_000_000);
        println!(
            "{name}: {} MB on disk, read in {:.3} s, peak RSS +{} MiB (the arrays themselves are 93.5 MiB)",
            size / 1_000_000,
            elapsed.as_secs_f64(),
            peak_rss_mib().saturating_sub(before)
        );
    }
}

/// Peak resident memory of this process (Linux), 0 where unknown.
fn peak_rss_mib() -> u64 {
    crate::metrics::peak_rss_mib().unwrap_or(0)
}
