//! Tests of the writers against real h5py and numpy: fixtures are written by
//! `python3` into a temporary directory, and the results are checked by
//! `python3` too, so "kept" means "kept as h5py/numpy see it". They need
//! `pip install h5py numpy`; a missing module fails the test rather than
//! skipping it, so a green run always means the formats were exercised.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use super::*;

/// Shared by every script; the script's first argument is the directory.
const PRELUDE: &str = r#"
import os, sys, zipfile
try:
    import numpy as np
    import h5py
except ImportError as e:
    sys.exit(f"these tests need numpy and h5py (pip install h5py numpy): {e}")
os.chdir(sys.argv[1])

def rich_h5(name, n, rdtype, rshape, track=True, userblock=0, **rkw):
    kw = {"track_order": True} if track else {}
    if userblock:
        kw["userblock_size"] = userblock
    rng = np.random.default_rng(0)
    with h5py.File(name, "w", **kw) as f:
        f.attrs["env"] = "hopper-medium-v2"
        f.attrs["version"] = np.int64(2)
        f.attrs["scale"] = np.array([1.5, 2.5])
        f.create_dataset("observations", data=rng.standard_normal((n, 11)).astype("float32"),
                         compression="gzip", chunks=(min(64, n), 11))
        f.create_dataset("actions", data=rng.uniform(-1, 1, (n, 3)).astype("float32"))
        r = f.create_dataset("rewards", data=rng.standard_normal(rshape).astype(rdtype), **rkw)
        r.attrs["units"] = "return per step"
        r.attrs["learned"] = False
        f.create_dataset("terminals", data=np.arange(n) % 7 == 6)
        f.create_dataset("timeouts", data=np.arange(n) % 50 == 49)
        g = f.create_group("infos", track_order=True)
        g.create_dataset("qvel", data=rng.standard_normal((n, 6)).astype("float32"))
        g.create_dataset("qpos", data=rng.standard_normal((n, 6)),
                         compression="gzip", compression_opts=9, shuffle=True)
        g.attrs["note"] = "physics state"
        m = f.create_group("metadata")
        m.create_dataset("xyz", data=np.arange(12, dtype="int16").reshape(3, 4))
        m.create_dataset("algorithm", data="SAC")
        m.attrs["seed"] = 7
        m.create_group("empty")

def rich_npz(name, n, rdtype, rshape, compressed):
    rng = np.random.default_rng(1)
    d = {
        "observations": rng.standard_normal((n, 11)).astype("float32"),
        "actions": rng.uniform(-1, 1, (n, 3)).astype("float32"),
        "rewards": rng.standard_normal(rshape).astype(rdtype),
        "terminals": np.arange(n) % 7 == 6,
        "timeouts": np.arange(n) % 50 == 49,
        "infos/qpos": rng.standard_normal((n, 6)),
        "infos/qvel": rng.standard_normal((n, 6)).astype("float32"),
        "metadata/xyz": np.arange(12, dtype=">i2").reshape(3, 4),
        "env_name": np.array("hopper"),
    }
    (np.savez_compressed if compressed else np.savez)(name, **d)

def walk(f):
    names = []
    f.visititems(lambda n, o: names.append(n))
    return names

def same_attrs(a, b, where):
    ka, kb = list(a.attrs.keys()), list(b.attrs.keys())
    assert ka == kb, (where, ka, kb)
    for k in ka:
        assert np.array_equal(a.attrs[k], b.attrs[k]), (where, k, a.attrs[k], b.attrs[k])

def expected(path):
    return np.fromfile(path, dtype="<f4")

def check_rewards(got, like, exp):
    want = exp.astype(like.dtype).reshape(like.shape)
    assert got.dtype == like.dtype and got.shape == like.shape, (got.dtype, got.shape)
    if like.dtype == np.float16:
        # libhdf5's own float16 rounding; within half an ulp of numpy's.
        assert np.allclose(got, want, rtol=1e-3, atol=1e-7), (got[:5], want[:5])
    else:
        assert np.array_equal(got, want), (got[:5], want[:5])
    assert not np.array_equal(got, like), "rewards were not replaced"

def check_h5(src, out, exp_path):
    exp = expected(exp_path)
    with h5py.File(src, "r") as a, h5py.File(out, "r") as b:
        assert list(a.keys()) == list(b.keys()), (list(a.keys()), list(b.keys()))
        wa, wb = walk(a), walk(b)
        assert wa == wb, (wa, wb)
        assert a.userblock_size == b.userblock_size
        same_attrs(a, b, "/")
        for name in wa:
            oa, ob = a[name], b[name]
            assert type(oa) is type(ob), name
            same_attrs(oa, ob, name)
            if isinstance(oa, h5py.Group):
                assert list(oa.keys()) == list(ob.keys()), name
                continue
            for prop in ["dtype", "shape", "chunks", "compression", "compression_opts",
                         "shuffle", "fletcher32", "scaleoffset", "maxshape"]:
                va, vb = getattr(oa, prop), getattr(ob, prop)
                assert va == vb, (name, prop, va, vb)
            if name == "rewards":
                check_rewards(ob[()], oa[()], exp)
            else:
                assert np.array_equal(oa[()], ob[()]), name
    print("checked", out)

def check_npz(src, out, exp_path):
    exp = expected(exp_path)
    a, b = np.load(src), np.load(out)
    assert list(a.keys()) == list(b.keys()), (list(a.keys()), list(b.keys()))
    for k in a.keys():
        x, y = a[k], b[k]
        assert x.dtype == y.dtype and x.shape == y.shape, (k, x.dtype, y.dtype, x.shape, y.shape)
        if k == "rewards":
            check_rewards(y, x, exp)
        else:
            assert np.array_equal(x, y), k
    za, zb = zipfile.ZipFile(src), zipfile.ZipFile(out)
    ia, ib = za.infolist(), zb.infolist()
    assert [i.filename for i in ia] == [i.filename for i in ib]
    assert [i.compress_type for i in ia] == [i.compress_type for i in ib]
    assert [i.date_time for i in ia] == [i.date_time for i in ib]
    assert zb.testzip() is None, "bad CRC"
    print("checked", out)

def h5_flat(g, prefix=""):
    names = []
    for k in g.keys():
        if isinstance(g[k], h5py.Group):
            names += h5_flat(g[k], prefix + k + "/")
        else:
            names.append(prefix + k)
    return names

def check_new(path, manifest):
    rows = [line.split() for line in open(manifest).read().splitlines()]
    keys = [r[0] for r in rows]
    if path.endswith(".npz"):
        z = np.load(path)
        got_keys = list(z.keys())
        get = lambda k: z[k]
        assert all(i.compress_type == zipfile.ZIP_DEFLATED for i in zipfile.ZipFile(path).infolist())
    else:
        f = h5py.File(path, "r")
        got_keys = h5_flat(f)
        get = lambda k: f[k][()]
        for k in keys:
            assert f[k].compression == "gzip" and f[k].chunks is not None, k
    assert got_keys == keys, (got_keys, keys)
    for key, dtype, data, *shape in rows:
        want = np.fromfile(data, dtype=dtype).reshape([int(s) for s in shape])
        got = get(key)
        assert got.dtype == want.dtype, (key, got.dtype, want.dtype)
        assert got.shape == want.shape, (key, got.shape, want.shape)
        assert np.array_equal(got, want), key
    print("checked", path)
"#;

struct Dir {
    dir: tempfile::TempDir,
}

impl Dir {
    fn new() -> Self {
        Dir {
            dir: tempfile::tempdir().expect("create temp dir"),
        }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// Runs `script` (after the prelude) in this directory; panics with
    /// Python's output when it fails.
    #[track_caller]
    fn python(&self, script: &str) {
        let full = format!("{PRELUDE}\n{script}");
        let out = Command::new("python3")
            .arg("-c")
            .arg(&full)
            .arg(self.dir.path())
            .output()
            .expect("running python3 (needed with h5py and numpy: `pip install h5py numpy`)");
        assert!(
            out.status.success(),
            "python script failed (it needs python3 with h5py and numpy: `pip install h5py numpy`)\n\
             --- script ---\n{script}\n--- stdout ---\n{}\n--- stderr ---\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }

    /// Little-endian f32 values for Python's `expected()`.
    fn write_f32(&self, name: &str, values: &[f32]) {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        fs::write(self.path(name), bytes).expect("write expected values");
    }

    fn entries(&self) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(self.dir.path())
            .expect("list dir")
            .map(|e| {
                e.expect("dir entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        names.sort();
        names
    }
}

/// Distinct from anything a fixture holds, and exact in f32.
fn learned(n: usize) -> Vec<f32> {
    (0..n).map(|i| (i % 97) as f32 * 0.25 - 7.0).collect()
}

/// Relabels `src` to `out` with [`learned`] rewards and has Python compare.
#[track_caller]
fn relabel_and_check(d: &Dir, src: &str, out: &str, n: usize, check: &str) {
    let rewards = learned(n);
    write_relabeled(&d.path(src), &d.path(out), &rewards)
        .unwrap_or_else(|e| panic!("relabel {src}: {e}"));
    d.write_f32("expected.f32", &rewards);
    d.python(&format!("{check}({src:?}, {out:?}, 'expected.f32')"));
}

#[track_caller]
fn expect_err(result: Result<(), RelabelError>, parts: &[&str]) -> RelabelError {
    let err = match result {
        Ok(()) => panic!("expected an error containing {parts:?}"),
        Err(e) => e,
    };
    let msg = err.to_string();
    eprintln!("error as expected: {msg}");
    for part in parts {
        assert!(msg.contains(part), "message {msg:?} lacks {part:?}");
    }
    err
}

/// The error left nothing behind: no `out`, no temporary file.
#[track_caller]
fn assert_untouched(d: &Dir, before: &[String], out: &Path) {
    assert!(!out.exists(), "{} exists after an error", out.display());
    assert_eq!(d.entries(), before, "files appeared in the directory");
}

// ---------------------------------------------------------------------------
// HDF5 relabel.

#[test]
fn hdf5_relabel_keeps_keys_groups_attributes_and_filters() {
    let d = Dir::new();
    d.python(
        "rich_h5('f32.h5', 300, 'float32', (300,), compression='gzip', chunks=(64,))\n\
         rich_h5('f64col.h5', 300, 'float64', (300, 1), compression='gzip', \
                 compression_opts=7, shuffle=True, chunks=(50, 1))\n\
         rich_h5('f16.h5', 300, 'float16', (300,), compression='gzip')\n\
         rich_h5('contig.h5', 300, 'float32', (300,), track=False, userblock=512)\n\
         rich_h5('be.h5', 300, '>f8', (300,), compression='gzip', fletcher32=True)",
    );
    relabel_and_check(&d, "f32.h5", "f32_out.h5", 300, "check_h5");
    relabel_and_check(&d, "f64col.h5", "f64col_out.hdf5", 300, "check_h5");
    relabel_and_check(&d, "f16.h5", "f16_out.h5", 300, "check_h5");
    relabel_and_check(&d, "contig.h5", "contig_out.H5", 300, "check_h5");
    relabel_and_check(&d, "be.h5", "be_out.h5", 300, "check_h5");
}

#[test]
fn hdf5_relabel_in_place_and_over_an_existing_file() {
    let d = Dir::new();
    d.python("rich_h5('a.h5', 120, 'float32', (120,), compression='gzip')\nimport shutil; shutil.copy('a.h5', 'orig.h5')");
    fs::write(d.path("out.h5"), b"old").expect("write old out");
    relabel_and_check(&d, "a.h5", "out.h5", 120, "check_h5");
    // `out` = `src`: replaced atomically, compared against the untouched copy.
    let rewards = learned(120);
    write_relabeled(&d.path("a.h5"), &d.path("a.h5"), &rewards).expect("relabel in place");
    d.write_f32("expected.f32", &rewards);
    d.python("check_h5('orig.h5', 'a.h5', 'expected.f32')");
    assert!(
        !d.entries().iter().any(|n| n.ends_with(".tmp")),
        "temporary file left: {:?}",
        d.entries()
    );
}

#[cfg(unix)]
#[test]
fn output_gets_ordinary_file_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let d = Dir::new();
    d.python("rich_npz('a.npz', 10, 'float32', (10,), False)");
    write_relabeled(&d.path("a.npz"), &d.path("out.npz"), &learned(10)).expect("relabel");
    fs::File::create(d.path("plain")).expect("create plain file");
    let mode = |p: &Path| fs::metadata(p).expect("metadata").permissions().mode() & 0o777;
    assert_eq!(mode(&d.path("out.npz")), mode(&d.path("plain")));
}

#[test]
fn hdf5_rewards_that_cannot_be_relabeled_safely_are_refused() {
    let d = Dir::new();
    d.python(
        r#"
def base(name, **extra):
    with h5py.File(name, "w") as f:
        f["observations"] = np.zeros((4, 2), "float32")
        for k, v in extra.items():
            f[k] = v
base("ints.h5", rewards=np.arange(4, dtype="int32"))
base("wide.h5", rewards=np.zeros((4, 2), "float32"))
base("scalar.h5", rewards=np.float32(1))
with h5py.File("soft.h5", "w") as f:
    f["r"] = np.zeros(4, "float32")
    f["rewards"] = h5py.SoftLink("/r")
with h5py.File("shared.h5", "w") as f:
    f["rewards"] = np.zeros(4, "float32")
    f["infos/rewards_copy"] = f["rewards"]
with h5py.File("extlink.h5", "w") as f:
    f["rewards"] = h5py.ExternalLink("ints.h5", "/rewards")
with h5py.File("nokey.h5", "w") as f:
    f["observations"] = np.zeros((4, 2), "float32")
    f["actions"] = np.zeros((4, 1), "float32")
"#,
    );
    let before = d.entries();
    let out = d.path("out.h5");
    let r = learned(4);
    let run = |src: &str| write_relabeled(&d.path(src), &out, &r);
    expect_err(
        run("ints.h5"),
        &["ints.h5", "`rewards`", "int32", "float32"],
    );
    expect_err(
        run("wide.h5"),
        &["wide.h5", "`rewards`", "[4, 2]", "[N] or [N, 1]"],
    );
    expect_err(run("scalar.h5"), &["scalar.h5", "`rewards`", "shape []"]);
    expect_err(run("soft.h5"), &["soft.h5", "`rewards`", "soft link"]);
    expect_err(
        run("shared.h5"),
        &["shared.h5", "`rewards`", "1 other name"],
    );
    expect_err(
        run("extlink.h5"),
        &["extlink.h5", "`rewards`", "external link"],
    );
    let err = expect_err(
        run("nokey.h5"),
        &["nokey.h5", "`rewards` is missing", "actions, observations"],
    );
    assert!(matches!(err, RelabelError::MissingKey { .. }), "{err:?}");
    assert_untouched(&d, &before, &out);
}

// ---------------------------------------------------------------------------
// NPZ relabel.

#[test]
fn npz_relabel_keeps_member_order_dtypes_and_compression() {
    let d = Dir::new();
    d.python(
        "rich_npz('plain.npz', 250, 'float32', (250,), False)\n\
         rich_npz('comp.npz', 250, 'float64', (250, 1), True)\n\
         rich_npz('be.npz', 250, '>f8', (250,), False)\n\
         rich_npz('half.npz', 250, 'float16', (250,), True)",
    );
    relabel_and_check(&d, "plain.npz", "plain_out.npz", 250, "check_npz");
    relabel_and_check(&d, "comp.npz", "comp_out.NPZ", 250, "check_npz");
    relabel_and_check(&d, "be.npz", "be_out.npz", 250, "check_npz");
    relabel_and_check(&d, "half.npz", "half_out.npz", 250, "check_npz");
}

#[test]
fn npz_rewards_that_cannot_be_relabeled_are_refused() {
    let d = Dir::new();
    d.python(
        "np.savez('ints.npz', observations=np.zeros((4, 2)), rewards=np.arange(4))\n\
         np.savez('wide.npz', rewards=np.zeros((4, 3), 'float32'))\n\
         np.savez('nokey.npz', observations=np.zeros((4, 2)), actions=np.zeros((4, 1)))\n\
         np.savez('half.npz', rewards=np.zeros(4, 'float16'))",
    );
    let before = d.entries();
    let out = d.path("out.npz");
    let r = learned(4);
    let run = |src: &str, r: &[f32]| write_relabeled(&d.path(src), &out, r);
    expect_err(
        run("ints.npz", &r),
        &["ints.npz", "`rewards`", "'<i8'", "float32"],
    );
    expect_err(run("wide.npz", &r), &["wide.npz", "`rewards`", "[4, 3]"]);
    expect_err(
        run("nokey.npz", &r),
        &["nokey.npz", "`rewards` is missing", "observations, actions"],
    );
    expect_err(
        run("half.npz", &[1.0, 2.0, 70000.0, 3.0]),
        &["out.npz", "`rewards`", "index 2", "float16"],
    );
    assert_untouched(&d, &before, &out);
}

// ---------------------------------------------------------------------------
// Errors common to both formats.

#[test]
fn wrong_length_names_both_lengths_and_writes_nothing() {
    let d = Dir::new();
    d.python(
        "rich_h5('a.h5', 100, 'float32', (100,))\n\
         rich_npz('a.npz', 100, 'float32', (100, 1), True)",
    );
    // An existing `out` must survive a failed relabel unchanged.
    fs::write(d.path("keep.h5"), b"old").expect("write old out");
    let before = d.entries();
    for (src, out) in [("a.h5", "x.h5"), ("a.npz", "x.npz")] {
        let out = d.path(out);
        let err = expect_err(
            write_relabeled(&d.path(src), &out, &learned(99)),
            &[src, "`rewards`", "100 steps", "99 rewards"],
        );
        assert!(
            matches!(err, RelabelError::LengthMismatch { .. }),
            "{err:?}"
        );
        assert_untouched(&d, &before, &out);
    }
    expect_err(
        write_relabeled(&d.path("a.h5"), &d.path("keep.h5"), &learned(101)),
        &["101 rewards"],
    );
    assert_eq!(fs::read(d.path("keep.h5")).expect("read keep"), b"old");
    assert_eq!(d.entries(), before);
}

#[test]
fn non_finite_rewards_are_refused() {
    let d = Dir::new();
    d.python("rich_h5('a.h5', 10, 'float32', (10,))");
    let before = d.entries();
    let mut r = learned(10);
    r[3] = f32::NAN;
    let out = d.path("out.h5");
    expect_err(
        write_relabeled(&d.path("a.h5"), &out, &r),
        &["out.h5", "`rewards`", "index 3", "NaN", "finite"],
    );
    r[3] = f32::NEG_INFINITY;
    expect_err(write_relabeled(&d.path("a.h5"), &out, &r), &["-inf"]);
    assert_untouched(&d, &before, &out);
}

#[test]
fn output_extension_must_match_the_source_format() {
    let d = Dir::new();
    d.python(
        "rich_h5('a.h5', 10, 'float32', (10,))\n\
         rich_npz('a.npz', 10, 'float32', (10,), False)\n\
         import shutil; shutil.copy('a.h5', 'h5_named.npz')",
    );
    let before = d.entries();
    let r = learned(10);
    let cases = [
        ("a.h5", "out.npz", "HDF5", ".hdf5 or .h5"),
        ("a.h5", "out", "HDF5", ".hdf5 or .h5"),
        ("a.npz", "out.h5", "NPZ", ".npz"),
        ("a.npz", "out.zip", "NPZ", ".npz"),
        // The content decides, not the source's name.
        ("h5_named.npz", "out.npz", "HDF5", ".hdf5 or .h5"),
    ];
    for (src, out, format, expected) in cases {
        let out = d.path(out);
        let err = expect_err(
            write_relabeled(&d.path(src), &out, &r),
            &[&out.display().to_string(), format, expected],
        );
        assert!(
            matches!(err, RelabelError::ExtensionMismatch { .. }),
            "{err:?}"
        );
        assert_untouched(&d, &before, &out);
    }
    write_relabeled(&d.path("h5_named.npz"), &d.path("fine.hdf5"), &r).expect("content is HDF5");
}

#[test]
fn unreadable_sources_are_reported() {
    let d = Dir::new();
    d.python(
        "rich_h5('a.h5', 50, 'float32', (50,))\n\
         rich_npz('a.npz', 50, 'float32', (50,), True)\n\
         for name in ['a.h5', 'a.npz']:\n\
         \x20   data = open(name, 'rb').read()\n\
         \x20   open('cut_' + name, 'wb').write(data[: len(data) // 2])\n\
         open('junk.h5', 'wb').write(b'hello world, not a dataset')\n\
         open('empty.h5', 'wb').close()",
    );
    let before = d.entries();
    let r = learned(50);
    let out = d.path("out.h5");
    let missing = expect_err(
        write_relabeled(&d.path("nope.h5"), &out, &r),
        &["nope.h5", "cannot read"],
    );
    assert!(matches!(missing, RelabelError::Io { .. }), "{missing:?}");
    expect_err(
        write_relabeled(&d.path("junk.h5"), &out, &r),
        &["junk.h5", "neither HDF5 nor NPZ"],
    );
    expect_err(
        write_relabeled(&d.path("empty.h5"), &out, &r),
        &["empty.h5", "empty"],
    );
    expect_err(
        write_relabeled(&d.path("cut_a.h5"), &out, &r),
        &["cut_a.h5", "HDF5"],
    );
    let npz_out = d.path("out.npz");
    expect_err(
        write_relabeled(&d.path("cut_a.npz"), &npz_out, &r),
        &["cut_a.npz", "NPZ"],
    );
    assert_untouched(&d, &before, &out);
    assert!(!npz_out.exists());
}

#[test]
fn unwritable_output_locations_leave_nothing_behind() {
    let d = Dir::new();
    d.python(
        "rich_h5('a.h5', 20, 'float32', (20,))\n\
         rich_npz('a.npz', 20, 'float32', (20,), True)\n\
         open('plainfile', 'w').write('x')\n\
         os.mkdir('taken.h5'); os.mkdir('taken.npz')",
    );
    let before = d.entries();
    let r = learned(20);
    for (src, ext) in [("a.h5", "h5"), ("a.npz", "npz")] {
        // No such directory / the "directory" is a file: no temporary file.
        for out in [
            d.path(&format!("missing_dir/out.{ext}")),
            d.path(&format!("plainfile/out.{ext}")),
        ] {
            let err = expect_err(
                write_relabeled(&d.path(src), &out, &r),
                &["cannot create a temporary file"],
            );
            assert!(matches!(err, RelabelError::Io { .. }), "{err:?}");
        }
        // A directory in the way: fails at the rename, after the whole
        // file was written, and the temporary file must still go.
        let taken = d.path(&format!("taken.{ext}"));
        expect_err(
            write_relabeled(&d.path(src), &taken, &r),
            &[&taken.display().to_string(), "cannot rename"],
        );
        assert!(taken.is_dir());
        assert_eq!(d.entries(), before);
    }
    let arrays = small_arrays();
    expect_err(
        write_new(&d.path("missing_dir/new.h5"), &arrays.view(None, false)),
        &["missing_dir", "cannot create a temporary file"],
    );
    assert_eq!(d.entries(), before);
}

/// Only meaningful without root, which ignores permissions.
#[cfg(unix)]
#[test]
fn read_only_directory_is_refused_unless_root() {
    use std::os::unix::fs::PermissionsExt;
    let d = Dir::new();
    d.python("rich_h5('a.h5', 20, 'float32', (20,))\nos.mkdir('ro')");
    let ro = d.path("ro");
    fs::set_permissions(&ro, fs::Permissions::from_mode(0o555)).expect("chmod");
    let probe = ro.join("probe");
    if fs::write(&probe, b"x").is_ok() {
        eprintln!("running as root: read-only directories are writable; skipped");
        return;
    }
    expect_err(
        write_relabeled(&d.path("a.h5"), &ro.join("out.h5"), &learned(20)),
        &["ro", "cannot create a temporary file"],
    );
    assert_eq!(fs::read_dir(&ro).expect("list ro").count(), 0);
    fs::set_permissions(&ro, fs::Permissions::from_mode(0o755)).expect("chmod back");
}

// ---------------------------------------------------------------------------
// New files.

struct Owned {
    n: usize,
    obs: Vec<f32>,
    frames: Vec<u8>,
    act: Vec<f32>,
    rew: Vec<f32>,
    term: Vec<bool>,
    tout: Vec<bool>,
    qpos: Vec<f32>,
    qvel: Vec<f32>,
}

const OBS_DIM: usize = 5;
const FRAME: [usize; 3] = [6, 4, 3];

fn small_arrays() -> Owned {
    let n = 37;
    let frame: usize = FRAME.iter().product();
    Owned {
        n,
        obs: (0..n * OBS_DIM).map(|i| i as f32 * 0.5 - 3.0).collect(),
        frames: (0..n * frame).map(|i| (i * 7 % 256) as u8).collect(),
        act: (0..n * 2).map(|i| (i as f32).sin()).collect(),
        rew: (0..n).map(|i| i as f32 * -0.125).collect(),
        term: (0..n).map(|i| i % 5 == 4).collect(),
        tout: (0..n).map(|i| i % 9 == 8).collect(),
        qpos: (0..n * 3).map(|i| i as f32 + 0.25).collect(),
        qvel: (0..n * 4).map(|i| -(i as f32)).collect(),
    }
}

impl Owned {
    fn view<'a>(&'a self, frames: Option<&'a [usize]>, infos: bool) -> Arrays<'a> {
        Arrays {
            observations: if frames.is_some() { &[] } else { &self.obs },
            obs_shape: frames.unwrap_or(&[OBS_DIM]),
            frames_u8: frames.map(|_| self.frames.as_slice()),
            actions: &self.act,
            act_dim: 2,
            rewards: &self.rew,
            terminals: &self.term,
            timeouts: &self.tout,
            qpos: infos.then_some((self.qpos.as_slice(), 3)),
            qvel: infos.then_some((self.qvel.as_slice(), 4)),
        }
    }

    /// Raw files plus a manifest (`key dtype file dims...`) in D4RL order.
    fn manifest(&self, d: &Dir, name: &str, image: bool, infos: bool) {
        let f32s = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let bools = |v: &[bool]| v.iter().map(|&b| u8::from(b)).collect::<Vec<u8>>();
        let n = self.n;
        let mut rows: Vec<(&str, &str, Vec<u8>, Vec<usize>)> = vec![if image {
            let mut shape = vec![n];
            shape.extend_from_slice(&FRAME);
            ("observations", "|u1", self.frames.clone(), shape)
        } else {
            ("observations", "<f4", f32s(&self.obs), vec![n, OBS_DIM])
        }];
        rows.push(("actions", "<f4", f32s(&self.act), vec![n, 2]));
        rows.push(("rewards", "<f4", f32s(&self.rew), vec![n]));
        rows.push(("terminals", "?", bools(&self.term), vec![n]));
        rows.push(("timeouts", "?", bools(&self.tout), vec![n]));
        if infos {
            rows.push(("infos/qpos", "<f4", f32s(&self.qpos), vec![n, 3]));
            rows.push(("infos/qvel", "<f4", f32s(&self.qvel), vec![n, 4]));
        }
        let mut text = String::new();
        for (i, (key, dtype, bytes, shape)) in rows.into_iter().enumerate() {
            let file = format!("{name}.{i}.bin");
            fs::write(d.path(&file), bytes).expect("write expected array");
            let dims: Vec<String> = shape.iter().map(ToString::to_string).collect();
            text.push_str(&format!("{key} {dtype} {file} {}\n", dims.join(" ")));
        }
        fs::write(d.path(name), text).expect("write manifest");
    }
}

#[test]
fn write_new_both_formats_read_back_exactly_in_d4rl_order() {
    let d = Dir::new();
    let a = small_arrays();
    let mut checks = String::new();
    for (file, image, infos) in [
        ("vec.h5", false, true),
        ("vec.npz", false, true),
        ("img.hdf5", true, false),
        ("img.npz", true, true),
        ("bare.npz", false, false),
    ] {
        let frames = image.then_some(&FRAME[..]);
        write_new(&d.path(file), &a.view(frames, infos)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let manifest = format!("{file}.manifest");
        a.manifest(&d, &manifest, image, infos);
        checks.push_str(&format!("check_new({file:?}, {manifest:?})\n"));
    }
    d.python(&checks);
    // What it wrote relabels like any other file.
    relabel_and_check(&d, "vec.h5", "vec_relabeled.h5", a.n, "check_h5");
    relabel_and_check(&d, "vec.npz", "vec_relabeled.npz", a.n, "check_npz");
}

#[test]
fn write_new_rejects_inconsistent_arrays() {
    let d = Dir::new();
    let a = small_arrays();
    let out = d.path("new.h5");
    let before = d.entries();
    let base = a.view(None, true);

    let short_act = &a.act[1..];
    expect_err(
        write_new(
            &out,
            &Arrays {
                actions: short_act,
                ..base
            },
        ),
        &["new.h5", "`actions`", "73 values", "37 steps", "74"],
    );
    expect_err(
        write_new(
            &out,
            &Arrays {
                obs_shape: &[4],
                ..base
            },
        ),
        &["`observations`", "185 values", "148"],
    );
    expect_err(
        write_new(
            &out,
            &Arrays {
                terminals: &a.term[..3],
                ..base
            },
        ),
        &["`terminals`", "3 values"],
    );
    expect_err(
        write_new(
            &out,
            &Arrays {
                qvel: Some((&a.qvel, 3)),
                ..base
            },
        ),
        &["`infos/qvel`", "148 values", "111"],
    );
    expect_err(
        write_new(&out, &Arrays { act_dim: 0, ..base }),
        &["`actions`", "at least 1"],
    );
    expect_err(
        write_new(
            &out,
            &Arrays {
                frames_u8: Some(&a.frames[..10]),
                obs_shape: &FRAME,
                ..base
            },
        ),
        &["`observations`", "10 values"],
    );
    expect_err(
        write_new(
            &out,
            &Arrays {
                obs_shape: &[],
                ..base
            },
        ),
        &["`observations`", "at least one dimension"],
    );
    expect_err(
        write_new(
            &out,
            &Arrays {
                rewards: &[],
                ..base
            },
        ),
        &["`rewards`", "no steps"],
    );
    let mut nan = a.rew.clone();
    nan[5] = f32::NAN;
    expect_err(
        write_new(
            &out,
            &Arrays {
                rewards: &nan,
                ..base
            },
        ),
        &["`rewards`", "index 5", "NaN"],
    );
    let bad_ext = d.path("new.csv");
    let err = expect_err(
        write_new(&bad_ext, &base),
        &["new.csv", ".hdf5, .h5 or .npz"],
    );
    assert!(
        matches!(err, RelabelError::UnknownExtension { .. }),
        "{err:?}"
    );
    assert_untouched(&d, &before, &out);
    assert!(!bad_ext.exists());
}

// ---------------------------------------------------------------------------
// Pieces.

#[test]
fn f32_to_f16_rounds_like_numpy() {
    let p2 = |e: i32| 2f32.powi(e);
    let cases = [
        (0.0, 0x0000),
        (-0.0, 0x8000),
        (1.0, 0x3c00),
        (-2.0, 0xc000),
        (0.1, 0x2e66),
        (65504.0, 0x7bff),
        // Halfway between 65504 and 65536 (which would be inf): ties to even.
        (65520.0, 0x7c00),
        (65519.0, 0x7bff),
        (f32::INFINITY, 0x7c00),
        (f32::NEG_INFINITY, 0xfc00),
        // Smallest subnormal; half of it (a tie, to even: zero); above half.
        (p2(-24), 0x0001),
        (p2(-25), 0x0000),
        (1.5 * p2(-25), 0x0001),
        (-p2(-26), 0x8000),
        // Largest subnormal and smallest normal.
        (1023.0 * p2(-24), 0x03ff),
        (p2(-14), 0x0400),
        // Ties between neighbours 2^-10 apart go to the even mantissa.
        (1.0 + p2(-11), 0x3c00),
        (1.0 + 3.0 * p2(-11), 0x3c02),
    ];
    for (x, want) in cases {
        assert_eq!(f32_to_f16(x), want, "{x:e}");
    }
    assert!(f32_to_f16(f32::NAN) & 0x7c00 == 0x7c00 && f32_to_f16(f32::NAN) & 0x3ff != 0);
}

#[test]
fn npy_headers_round_trip_through_the_parser() {
    for (descr, shape) in [
        ("<f4", vec![1_000_000]),
        ("|b1", vec![3, 84, 84, 3]),
        ("|u1", vec![0, 1]),
    ] {
        let header = npy_header(descr, &shape).expect("header");
        assert_eq!(header.len() % 64, 0);
        assert_eq!(header.last(), Some(&b'\n'));
        let parsed = read_npy_header_bytes(&mut header.as_slice()).expect("parse");
        assert_eq!(parsed, header);
        let dict = header_dict(&header).expect("dict");
        assert_eq!(dict_value(dict, "descr").and_then(quoted), Some(descr));
        assert_eq!(dict_value(dict, "shape").and_then(parse_shape), Some(shape));
    }
    assert_eq!(parse_shape("()"), Some(vec![]));
    assert_eq!(parse_shape("(5, 1), }"), Some(vec![5, 1]));
    assert_eq!(
        dict_value("{\"descr\": \"<f8\"}", "descr").and_then(quoted),
        Some("<f8")
    );
    assert_eq!(
        float_codec(">f8"),
        Some(FloatCodec {
            bytes: 8,
            little_endian: false
        })
    );
    assert_eq!(float_codec("<i4"), None);
}

// ---------------------------------------------------------------------------
// Timing.

/// `cargo test --release -- --ignored --nocapture relabel_1m`
#[test]
#[ignore = "slow: writes and relabels 1M-step files"]
fn relabel_1m_steps_timing() {
    let d = Dir::new();
    let n = 1_000_000;
    let start = Instant::now();
    d.python(&format!(
        r#"
n = {n}
rng = np.random.default_rng(0)
d = {{
    "observations": rng.standard_normal((n, 17)).astype("float32"),
    "actions": rng.uniform(-1, 1, (n, 6)).astype("float32"),
    "rewards": rng.standard_normal(n).astype("float32"),
    "terminals": rng.random(n) < 0.001,
    "timeouts": np.arange(n) % 1000 == 999,
    "infos/qpos": rng.standard_normal((n, 9)).astype("float32"),
    "infos/qvel": rng.standard_normal((n, 8)).astype("float32"),
}}
with h5py.File("big.h5", "w") as f:
    for k, v in d.items():
        f.create_dataset(k, data=v, compression="gzip")
np.savez_compressed("big.npz", **d)
"#
    ));
    eprintln!("fixtures: {:.1} s", start.elapsed().as_secs_f64());
    let rewards = learned(n);
    for (src, out) in [("big.h5", "big_out.h5"), ("big.npz", "big_out.npz")] {
        let size = fs::metadata(d.path(src)).expect("size").len();
        let start = Instant::now();
        write_relabeled(&d.path(src), &d.path(out), &rewards).expect("relabel");
        let secs = start.elapsed().as_secs_f64();
        let out_size = fs::metadata(d.path(out)).expect("size").len();
        eprintln!(
            "relabel {src} ({:.1} MB -> {:.1} MB, {n} steps): {secs:.2} s",
            size as f64 / 1e6,
            out_size as f64 / 1e6
        );
    }
    d.write_f32("expected.f32", &rewards);
    d.python(
        "exp = expected('expected.f32')\n\
         with h5py.File('big_out.h5') as f: assert np.array_equal(f['rewards'][()], exp)\n\
         assert np.array_equal(np.load('big_out.npz')['rewards'], exp)",
    );
}

// ---------------------------------------------------------------------------
// Minari relabel.

#[test]
fn minari_files_relabel_into_minari_files_with_nothing_else_changed() {
    let d = Dir::new();
    // Written by the minari package itself, then relabeled and read back by Minari's loader.
    d.python(
        r#"
import warnings
warnings.simplefilter("ignore")
os.environ["MINARI_DATASETS_PATH"] = os.path.join(sys.argv[1], "minari")
import minari
from gymnasium import spaces
from minari.data_collector.episode_buffer import EpisodeBuffer
rng = np.random.default_rng(2)
space = spaces.Dict({"a": spaces.Box(-1, 1, (2,), np.float32),
                     "b": spaces.Dict({"c": spaces.Box(-1, 1, (1,), np.float32)})})
bufs = [EpisodeBuffer(
    observations={"a": rng.normal(size=(T + 1, 2)).astype(np.float32),
                  "b": {"c": rng.normal(size=(T + 1, 1)).astype(np.float32)}},
    actions=rng.normal(size=(T, 3)).astype(np.float32), rewards=list(rng.normal(size=T)),
    terminations=[False] * (T - 1) + [True], truncations=[False] * T, infos={})
    for T in (12, 7, 30)]
minari.create_dataset_from_buffers("toy/relabel-v0", bufs, observation_space=space,
    action_space=spaces.Box(-1, 1, (3,), np.float32), algorithm_name="random", author="t",
    author_email="t@t.org", code_permalink="https://example.org")
import shutil
shutil.copy(os.path.join(sys.argv[1], "minari/toy/relabel-v0/data/main_data.hdf5"), "src.hdf5")
"#,
    );
    let src = d.path("src.hdf5");
    let before = crate::dataset::source::read_dataset(&src).unwrap();
    assert_eq!(before.num_steps, 49);
    let rewards = learned(49);
    write_relabeled(&src, &d.path("out.hdf5"), &rewards).unwrap();
    // Our reader sees the new rewards and everything else as before.
    let after = crate::dataset::source::read_dataset(&d.path("out.hdf5")).unwrap();
    assert_eq!(after.rewards, rewards);
    assert_eq!(
        crate::dataset::source::RawDataset {
            rewards: before.rewards.clone(),
            ..after
        },
        before
    );
    d.write_f32("expected.f32", &rewards);
    // h5py sees every other dataset and attribute unchanged; Minari's loader reads it.
    d.python(
        r#"
import warnings
warnings.simplefilter("ignore")
want = np.fromfile("expected.f32", dtype="<f4")
a, b = h5py.File("src.hdf5", "r"), h5py.File("out.hdf5", "r")
seen = []
def same(name, obj):
    if isinstance(obj, h5py.Dataset):
        seen.append(name)
        if name.endswith("/rewards"):
            return
        assert np.array_equal(obj[()], b[name][()]), name
    assert dict(obj.attrs) == dict(b[name].attrs), name
a.visititems(same)
got = np.concatenate([b[f"episode_{i}/rewards"][()] for i in range(3)])
assert got.dtype == np.float64 and np.array_equal(got, want.astype(np.float64)), got
os.makedirs("minari/toy/relabeled-v0/data")
import shutil
shutil.copy("out.hdf5", "minari/toy/relabeled-v0/data/main_data.hdf5")
shutil.copy("minari/toy/relabel-v0/data/metadata.json", "minari/toy/relabeled-v0/data/metadata.json")
os.environ["MINARI_DATASETS_PATH"] = os.path.join(sys.argv[1], "minari")
import json, minari
meta = json.load(open("minari/toy/relabeled-v0/data/metadata.json"))
meta["dataset_id"] = "toy/relabeled-v0"
json.dump(meta, open("minari/toy/relabeled-v0/data/metadata.json", "w"))
ds = minari.load_dataset("toy/relabeled-v0")
loaded = np.concatenate([e.rewards for e in ds.iterate_episodes()])
assert np.array_equal(loaded, want.astype(np.float64)), loaded
"#,
    );
}
