//! Minari datasets written from the store's arrays, so that a dataset of any origin (a D4RL
//! upload, the demo, an online run, a Minari upload) goes out in the layout Minari's own
//! loader reads: a folder with `data/main_data.hdf5` (one `episode_{i}` group per episode with
//! `observations` of T+1 rows, `actions`, `rewards`, `terminations`, `truncations` and an
//! `infos` group; attributes `id` and `total_steps`) and `data/metadata.json` (the spaces
//! serialized as `minari.serialization` does, `jpeg_encoding: false`: images are stored raw).
//!
//! An episode's final observation is the one its source held (kept at import); where the
//! source had none (D4RL files end an episode without the next observation) the last step's
//! observation is written again, and [`MinariWritten::repeated_finals`] counts those.
//! Everything is float32 (the store keeps float32); a dict observation gets its leaves back
//! with their key paths and shapes.
//!
//! The folder is written under a temporary name beside `out` and renamed into place, so `out`
//! is either absent or complete.

use std::fs::{self, File};
use std::io::Write;
use std::path::Path;

use ::hdf5::Group;
use ::hdf5::plist::group_create::LinkCreationOrder;

use super::{
    Arrays, RelabelError, chunk_shape, h5_dataset, plan_columns, temp_beside, write_file_err,
};
use crate::dataset::ObsPart;

/// What a Minari export needs beside the step arrays.
pub struct MinariLayout<'a> {
    /// `(start, length)` of each episode, in step order, covering every step once.
    pub episodes: &'a [(usize, usize)],
    /// Per episode, its final observation encoded as a step's observation is in the blocks
    /// (little-endian `f32`s, or the frame's bytes); `None`: the last step's is repeated.
    pub finals: &'a [Option<Vec<u8>>],
    /// The dict observation's leaves in column order; empty: one array.
    pub parts: &'a [ObsPart],
    /// `namespace/name-vN`, as Minari names datasets.
    pub dataset_id: &'a str,
}

/// What [`write_minari`] wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MinariWritten {
    pub episodes: usize,
    /// Episodes whose final observation was unknown, written as their last step's again.
    pub repeated_finals: usize,
}

/// A Minari dataset id (`unirlhf/NAME-v0`) for `name`: Minari's ids allow letters, digits,
/// `_` and `-`, and end in a version.
pub fn minari_id(name: &str) -> String {
    let mut clean: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let versioned = clean.rsplit_once("-v").is_some_and(|(head, v)| {
        !head.is_empty() && !v.is_empty() && v.bytes().all(|b| b.is_ascii_digit())
    });
    if clean.trim_matches(['_', '-']).is_empty() {
        clean = "dataset".into();
    }
    if versioned {
        format!("unirlhf/{clean}")
    } else {
        format!("unirlhf/{clean}-v0")
    }
}

/// The Minari format version written: the 0.4/0.5 layout, which every Minari release since
/// 0.4.0 reads (the version must be in the loader's `supported_dataset_versions`).
const MINARI_VERSION: &str = "0.5.0";

/// Writes the Minari dataset folder `out` (which must not exist, or be an empty folder).
pub fn write_minari(
    out: &Path,
    a: &Arrays,
    m: &MinariLayout,
) -> Result<MinariWritten, RelabelError> {
    // The same checks as every new file: lengths, finite values, a non-empty shape.
    plan_columns(out, a)?;
    let bad = |key: &str, reason: String| RelabelError::BadArray {
        path: out.to_path_buf(),
        key: key.to_owned(),
        reason,
    };
    let n = a.rewards.len();
    let mut next = 0;
    for &(start, len) in m.episodes {
        if start != next || len == 0 {
            return Err(bad(
                "episodes",
                format!("episode at step {start} (length {len}) does not follow step {next}"),
            ));
        }
        next = start + len;
    }
    if next != n {
        return Err(bad(
            "episodes",
            format!("the episodes cover {next} steps of {n}"),
        ));
    }
    if m.finals.len() != m.episodes.len() {
        return Err(bad(
            "observations",
            format!(
                "{} final observations for {} episodes",
                m.finals.len(),
                m.episodes.len()
            ),
        ));
    }
    let width: usize = a.obs_shape.iter().product();
    let row_bytes = if a.frames_u8.is_some() {
        width
    } else {
        4 * width
    };
    if let Some(i) = m
        .finals
        .iter()
        .position(|f| f.as_ref().is_some_and(|f| f.len() != row_bytes))
    {
        return Err(bad(
            "observations",
            format!("episode {i}'s final observation is not {row_bytes} bytes"),
        ));
    }
    let part_width: usize = m.parts.iter().map(ObsPart::width).sum();
    if !m.parts.is_empty() && (part_width != width || a.frames_u8.is_some()) {
        return Err(bad(
            "observations",
            format!("the named parts have {part_width} columns, the observations {width}"),
        ));
    }
    match fs::read_dir(out) {
        Ok(mut entries) => {
            if entries.next().is_some() {
                return Err(write_file_err(
                    out,
                    "already exists and is not empty (a Minari dataset is a folder of its own)",
                ));
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotADirectory => {
            return Err(write_file_err(out, "exists and is not a folder"));
        }
        Err(source) => {
            return Err(RelabelError::Io {
                path: out.to_path_buf(),
                action: "cannot read",
                source,
            });
        }
    }
    let (parent, prefix) = temp_beside(out);
    let tmp = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(".tmp")
        .tempdir_in(parent)
        .map_err(|source| RelabelError::Io {
            path: parent.to_path_buf(),
            action: "cannot create a temporary folder in this directory",
            source,
        })?;
    let data = tmp.path().join("data");
    fs::create_dir(&data).map_err(|source| RelabelError::Io {
        path: data.clone(),
        action: "cannot create",
        source,
    })?;
    let h5 = data.join("main_data.hdf5");
    let repeated = write_episodes(out, &h5, a, m)?;
    let size_mb = fs::metadata(&h5).map(|md| md.len()).unwrap_or(0) as f64 / 1e6;
    let metadata = metadata(a, m, size_mb);
    let json = data.join("metadata.json");
    let written = File::create(&json).and_then(|mut f| {
        f.write_all(metadata.as_bytes())?;
        f.sync_all()
    });
    written.map_err(|source| RelabelError::Io {
        path: json.clone(),
        action: "cannot write",
        source,
    })?;
    File::open(&h5)
        .and_then(|f| f.sync_all())
        .map_err(|source| RelabelError::Io {
            path: h5.clone(),
            action: "cannot sync the written data to disk",
            source,
        })?;
    let kept = tmp.keep();
    // Renaming over an empty folder is allowed; over anything else it fails, never merges.
    if let Err(source) = fs::rename(&kept, out) {
        let _ = fs::remove_dir_all(&kept);
        return Err(RelabelError::Io {
            path: out.to_path_buf(),
            action: "cannot rename the finished temporary folder to this path",
            source,
        });
    }
    if let Ok(d) = File::open(parent) {
        let _ = d.sync_all();
    }
    Ok(MinariWritten {
        episodes: m.episodes.len(),
        repeated_finals: repeated,
    })
}

/// Writes `main_data.hdf5`; returns the number of episodes whose final row was repeated.
fn write_episodes(
    out: &Path,
    h5: &Path,
    a: &Arrays,
    m: &MinariLayout,
) -> Result<usize, RelabelError> {
    let h5err = |what: &str, e: ::hdf5::Error| write_file_err(out, format_args!("{what}: {e}"));
    // Minari creates its files with `track_order=True`: h5py lists the keys in creation order.
    // No `flock`, as in `super::new_hdf5`.
    let file = ::hdf5::File::with_options()
        .with_fapl(|p| p.file_locking(false))
        .with_fcpl(|p| p.link_creation_order(LinkCreationOrder::Indexed))
        .create(h5)
        .map_err(|e| h5err("cannot create main_data.hdf5", e))?;
    let width: usize = a.obs_shape.iter().product();
    let mut repeated = 0;
    for (i, (&(start, len), last)) in m.episodes.iter().zip(m.finals).enumerate() {
        let ep = format!("episode_{i}");
        let err = |e: ::hdf5::Error| write_file_err(out, format_args!("{ep}: {e}"));
        let g = ordered_group(&file, &ep).map_err(err)?;
        for (attr, v) in [("id", i as i64), ("total_steps", len as i64)] {
            g.new_attr::<i64>()
                .create(attr)
                .and_then(|at| at.write_scalar(&v))
                .map_err(err)?;
        }
        let end = start + len;
        if last.is_none() {
            repeated += 1;
        }
        // T+1 rows: the steps' observations, then the one after the last step.
        let mut obs_shape = vec![len + 1];
        obs_shape.extend_from_slice(a.obs_shape);
        match a.frames_u8 {
            Some(frames) => {
                let mut rows = frames[start * width..end * width].to_vec();
                match last {
                    Some(f) => rows.extend_from_slice(f),
                    None => rows.extend_from_within((len - 1) * width..),
                }
                dataset(&g, "observations", &obs_shape, &rows).map_err(err)?;
            }
            None => {
                let mut rows = a.observations[start * width..end * width].to_vec();
                match last {
                    Some(f) => rows.extend(
                        f.chunks_exact(4)
                            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
                    ),
                    None => rows.extend_from_within((len - 1) * width..),
                }
                if m.parts.is_empty() {
                    dataset(&g, "observations", &obs_shape, &rows).map_err(err)?;
                } else {
                    write_parts(&g, m.parts, &rows, len + 1, width).map_err(err)?;
                }
            }
        }
        let act = &a.actions[start * a.act_dim..end * a.act_dim];
        dataset(&g, "actions", &[len, a.act_dim], act).map_err(err)?;
        dataset(&g, "rewards", &[len], &a.rewards[start..end]).map_err(err)?;
        dataset(&g, "terminations", &[len], &a.terminals[start..end]).map_err(err)?;
        dataset(&g, "truncations", &[len], &a.timeouts[start..end]).map_err(err)?;
        ordered_group(&g, "infos").map_err(err)?;
    }
    file.close()
        .map_err(|e| h5err("cannot close main_data.hdf5", e))?;
    Ok(repeated)
}

fn ordered_group(parent: &Group, name: &str) -> ::hdf5::Result<Group> {
    parent
        .create_group_builder()
        .with_gcpl(|p| p.link_creation_order(LinkCreationOrder::Indexed))
        .create(name)
}

fn dataset<T: ::hdf5::H5Type>(
    g: &Group,
    name: &str,
    shape: &[usize],
    data: &[T],
) -> ::hdf5::Result<()> {
    let chunk = chunk_shape(shape, std::mem::size_of::<T>());
    h5_dataset(g, name, shape, chunk, data)
}

/// The dict observation's leaves as nested groups (`goal/xy` → group `goal`, dataset `xy`).
fn write_parts(
    g: &Group,
    parts: &[ObsPart],
    rows: &[f32],
    count: usize,
    width: usize,
) -> ::hdf5::Result<()> {
    let obs = ordered_group(g, "observations")?;
    let mut col = 0;
    for p in parts {
        let w = p.width();
        let mut leaf = Vec::with_capacity(count * w);
        for r in 0..count {
            leaf.extend_from_slice(&rows[r * width + col..r * width + col + w]);
        }
        col += w;
        let mut path: Vec<&str> = p.name.split('/').collect();
        let name = path.pop().unwrap_or_default();
        let mut at = obs.clone();
        for dir in path {
            at = match at.group(dir) {
                Ok(sub) => sub,
                Err(_) => ordered_group(&at, dir)?,
            };
        }
        let mut shape = vec![count];
        shape.extend_from_slice(&p.shape);
        dataset(&at, name, &shape, &leaf)?;
    }
    Ok(())
}

/// `metadata.json`, with the spaces as `minari.serialization.serialize_space` writes them.
fn metadata(a: &Arrays, m: &MinariLayout, size_mb: f64) -> String {
    let observation_space = if a.frames_u8.is_some() {
        box_space(a.obs_shape, "uint8", "0", "255")
    } else if m.parts.is_empty() {
        float_box(a.obs_shape)
    } else {
        dict_space(m.parts)
    };
    let action_space = float_box(&[a.act_dim]);
    serde_json::json!({
        "dataset_id": m.dataset_id,
        "total_episodes": m.episodes.len(),
        "total_steps": a.rewards.len(),
        "data_format": "hdf5",
        "jpeg_encoding": false,
        "observation_space": observation_space,
        "action_space": action_space,
        "minari_version": MINARI_VERSION,
        "dataset_size": (size_mb * 10.0).round() / 10.0,
        "algorithm_name": "unirlhf export",
        "author": ["unirlhf"],
    })
    .to_string()
}

/// An unbounded float32 Box: Minari's serializer writes the bounds as `-Infinity`/`Infinity`
/// (Python's JSON), which its loader reads back; serde_json has no infinities, so the space
/// string is built here.
fn float_box(shape: &[usize]) -> String {
    box_space(shape, "float32", "-Infinity", "Infinity")
}

fn box_space(shape: &[usize], dtype: &str, low: &str, high: &str) -> String {
    let shape_json = serde_json::to_string(shape).unwrap_or_else(|_| "[]".into());
    format!(
        r#"{{"type": "Box", "dtype": "{dtype}", "shape": {shape_json}, "low": {}, "high": {}}}"#,
        nested(shape, low),
        nested(shape, high)
    )
}

/// `value` repeated in nested lists of `shape`.
fn nested(shape: &[usize], value: &str) -> String {
    match shape.split_first() {
        None => value.to_owned(),
        Some((&n, rest)) => {
            let inner = nested(rest, value);
            format!("[{}]", vec![inner; n].join(", "))
        }
    }
}

/// A Dict space of the leaves, nested by key path (sorted as Minari's loader sorts them).
fn dict_space(parts: &[ObsPart]) -> String {
    #[derive(Default)]
    struct Node {
        leaf: Option<Vec<usize>>,
        children: std::collections::BTreeMap<String, Node>,
    }
    fn render(n: &Node) -> String {
        match &n.leaf {
            Some(shape) => float_box(shape),
            None => {
                let subs: Vec<String> = n
                    .children
                    .iter()
                    .map(|(k, c)| {
                        format!(
                            "{}: {}",
                            serde_json::to_string(k).unwrap_or_default(),
                            render(c)
                        )
                    })
                    .collect();
                format!(
                    r#"{{"type": "Dict", "subspaces": {{{}}}}}"#,
                    subs.join(", ")
                )
            }
        }
    }
    let mut root = Node::default();
    for p in parts {
        let mut at = &mut root;
        for seg in p.name.split('/') {
            at = at.children.entry(seg.to_owned()).or_default();
        }
        at.leaf = Some(p.shape.clone());
    }
    render(&root)
}

#[cfg(test)]
mod tests;
