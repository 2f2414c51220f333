//! Streamed reads ([`super::super::stream`]) against the whole reader on the same files.

use super::*;
use crate::dataset::source::stream::stream_pieces;

/// What a streamed read handed over, concatenated, with the piece boundaries.
#[derive(Debug, Default)]
struct Collected {
    shape: Option<StepShape>,
    starts: Vec<usize>,
    vector: Vec<f32>,
    image: Vec<u8>,
    actions: Vec<f32>,
    ends: Vec<bool>,
}

fn collect(path: &Path, opts: &ReadOptions, piece_bytes: usize) -> Result<Collected, ImportError> {
    let mut c = Collected::default();
    let streamed = stream_pieces(path, opts, piece_bytes, |rows| -> Result<(), ImportError> {
        c.shape.get_or_insert_with(|| rows.shape.clone());
        assert_eq!(rows.start, c.ends.len(), "pieces come in order");
        c.starts.push(rows.start);
        match rows.obs {
            ObsRows::Vector(v) => c.vector.extend_from_slice(v),
            ObsRows::Image(v) => c.image.extend_from_slice(v),
        }
        c.actions.extend_from_slice(rows.actions);
        c.ends.extend_from_slice(rows.episode_ends);
        Ok(())
    })?;
    assert_eq!(
        streamed,
        Streamed::Done {
            steps: c.ends.len()
        }
    );
    Ok(c)
}

/// The CNN's channels-first steps from a whole read (as `training::sets` builds them).
fn channels_first_steps(ds: &RawDataset) -> Vec<u8> {
    match (&ds.observations, &ds.frame_stack) {
        (
            Observations::Image {
                data,
                height,
                width,
                ..
            },
            Some(stack),
        ) => restack(data, height * width, stack),
        (
            Observations::Image {
                data,
                height,
                width,
                channels,
            },
            None,
        ) => hwc_to_chw(data, *height, *width, *channels),
        (Observations::Vector { .. }, _) => panic!("images expected"),
    }
}

#[track_caller]
fn same_as_whole(path: &Path, piece_bytes: usize, min_pieces: usize) {
    let opts = ReadOptions::capped(cap::DEFAULT_MAX_ARRAY_BYTES);
    let whole = read_dataset_with(path, &opts).unwrap_or_else(|e| panic!("{e}"));
    let c = collect(path, &opts, piece_bytes).unwrap_or_else(|e| panic!("{e}"));
    let name = path.display();
    assert!(c.starts.len() >= min_pieces, "{name}: {:?}", c.starts);
    let shape = c.shape.expect("a piece");
    assert_eq!(shape.num_steps, whole.num_steps, "{name}");
    assert_eq!(shape.act_dim, whole.act_dim, "{name}");
    assert_eq!(c.actions, whole.actions, "{name}");
    let ends: Vec<bool> = whole
        .terminals
        .iter()
        .zip(&whole.timeouts)
        .map(|(t, o)| t | o)
        .collect();
    assert_eq!(c.ends, ends, "{name}");
    match &whole.observations {
        Observations::Vector { data, dim } => {
            assert_eq!(shape.obs, StreamObs::Vector { dim: *dim }, "{name}");
            assert_eq!(&c.vector, data, "{name}");
        }
        Observations::Image { height, width, .. } => {
            let channels = whole.frame_stack.as_ref().map_or_else(
                || match whole.observations {
                    Observations::Image { channels, .. } => channels,
                    Observations::Vector { .. } => 0,
                },
                |s| s.depth,
            );
            assert_eq!(
                shape.obs,
                StreamObs::Image {
                    channels,
                    height: *height,
                    width: *width
                },
                "{name}"
            );
            assert_eq!(c.image, channels_first_steps(&whole), "{name}");
        }
    }
}

#[test]
fn streamed_pieces_are_what_the_whole_reader_gives() {
    let fx = Fixture::new(
        r#"
rng = np.random.default_rng(5)
n = 47
d = base(n)
d["observations"] = rng.normal(size=(n, 3)).astype("float32")
write_h5("vec_gzip.h5", d, compression="gzip", chunks=True)
np.savez_compressed("vec.npz", **d)
d64 = dict(d, observations=d["observations"].astype("float64"))
np.savez("vec64.npz", **d64)
rgb = dict(d, observations=rng.integers(0, 256, (n, 6, 5, 3), dtype=np.uint8))
write_h5("rgb.h5", rgb, compression="gzip", chunks=True)
np.savez_compressed("rgb.npz", **rgb)
gray = dict(d, observations=rng.integers(0, 256, (n, 6, 5), dtype=np.uint8))
np.savez("gray.npz", **gray)
def stacks(episodes, k=4, h=6, w=5):
    out = []
    for T in episodes:
        frames = rng.integers(0, 256, (T, h, w), dtype=np.uint8)
        for t in range(T):
            out.append(frames[[max(0, t - k + 1 + j) for j in range(k)]])
    return np.array(out)
st = dict(d, observations=stacks([20, 15, 12]))
st["terminals"] = np.zeros(n, bool)
st["timeouts"] = np.isin(np.arange(n), [19, 34, 46])
write_h5("stack.h5", st)
np.savez_compressed("stack.npz", **st)
"#,
    );
    // 7 vector rows (3 floats) or 1 to 6 images per piece; one whole piece as well.
    for name in ["vec_gzip.h5", "vec.npz", "vec64.npz"] {
        same_as_whole(&fx.path(name), 7 * 12, 7);
        same_as_whole(&fx.path(name), 1 << 20, 1);
    }
    for name in ["rgb.h5", "rgb.npz", "gray.npz", "stack.h5", "stack.npz"] {
        same_as_whole(&fx.path(name), 200, 5);
        same_as_whole(&fx.path(name), 1 << 20, 1);
    }
}

#[test]
fn streams_observations_over_the_whole_read_cap() {
    let fx = Fixture::new(
        r#"
d = base(400)
d["observations"] = np.zeros((400, 8, 8), np.uint8)
write_h5("big.h5", d)
"#,
    );
    let path = fx.path("big.h5");
    // 25 600 bytes of observations: over this cap when held whole, not when streamed.
    let opts = ReadOptions::capped(10_000);
    let err = read_dataset_with(&path, &opts).unwrap_err().to_string();
    assert!(err.contains("over the limit"), "{err}");
    let c = collect(&path, &opts, 1000).unwrap();
    assert_eq!(c.image.len(), 400 * 64);
    assert_eq!(c.starts.len(), 400usize.div_ceil(1000 / 64));
}

#[test]
fn a_bad_value_in_a_later_piece_names_its_index_in_the_file() {
    let fx = Fixture::new(
        r#"
d = base(20)
d["observations"][13, 2] = np.nan
both("nan", d)
"#,
    );
    for ext in ["h5", "npz"] {
        let path = fx.path(&format!("nan.{ext}"));
        let err = collect(&path, &ReadOptions::capped(1 << 20), 24)
            .unwrap_err()
            .to_string();
        assert!(err.contains("[13, 2]"), "{err}");
        assert!(err.contains(&path.display().to_string()), "{err}");
    }
}

#[test]
fn files_that_do_not_stream_say_so_before_handing_anything() {
    let fx = Fixture::new(
        r#"
d = base(6)
d["observations"] = np.asfortranarray(d["observations"])
np.savez("fortran.npz", **d)
os.mkdir("episodes")
"#,
    );
    let opts = ReadOptions::capped(1 << 20);
    for name in ["fortran.npz", "episodes"] {
        let mut calls = 0;
        let streamed = stream_pieces(&fx.path(name), &opts, 12, |_| -> Result<(), ImportError> {
            calls += 1;
            Ok(())
        })
        .unwrap();
        assert!(
            matches!(streamed, Streamed::Whole(_)),
            "{name}: {streamed:?}"
        );
        assert_eq!(calls, 0, "{name}");
    }
}

#[test]
fn the_callers_error_ends_the_read() {
    let fx = Fixture::new("both('base', base(30))");
    for ext in ["h5", "npz"] {
        let mut pieces = 0;
        let err = stream_pieces(
            &fx.path(&format!("base.{ext}")),
            &ReadOptions::capped(1 << 20),
            12,
            |_| {
                pieces += 1;
                if pieces == 3 {
                    Err(ImportError::NoSteps {
                        path: "stop".into(),
                    })
                } else {
                    Ok(())
                }
            },
        )
        .unwrap_err();
        assert!(matches!(err, ImportError::NoSteps { .. }), "{err}");
        assert_eq!(pieces, 3, "{ext}");
    }
}
