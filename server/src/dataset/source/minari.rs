//! Minari datasets (the maintained successor of D4RL): an HDF5 file of `episode_{i}` groups,
//! each with `observations` of length T+1 (the last is the observation after the final step),
//! `actions`, `rewards`, `terminations` and `truncations` of length T, and `infos`. Presented
//! to [`super::assemble`] as the D4RL keys, so both layouts share every check: episodes are
//! concatenated in id order, each without its final observation; `terminations` become
//! `terminals` and `truncations` `timeouts`. Dict observations (nested too) are flattened
//! into one vector, their leaves in key-path order (`achieved_goal`, `arm/joints`, ...), and
//! the paths are kept as the observation's part names. Each episode's final observation is
//! kept apart ([`super::RawDataset::final_obs`]) so that a Minari export gives it back.
//!
//! Image observations stored as Minari 0.5 does by default (`jpeg_encoding`: one JPEG byte
//! string per row, variable-length or, when all happen to be the same length, a uint8
//! `[T+1, B]` array whose every row is a JPEG) are decoded here, in the reader's child process.
//!
//! Every array is opened through the plain HDF5 backend, so its refusals (links to other
//! files, forged headers) hold here as well.

use std::collections::HashMap;
use std::path::Path;

use ::hdf5::{File, Group};

use super::hdf5::Hdf5Backend;
use super::{
    ACTIONS, ArrayInfo, Backend, Dtype, FinalRows, ImportError, OBSERVATIONS, ObsPart, REWARDS,
    TERMINALS, TIMEOUTS, bad_key,
};

/// Whether `file` is laid out as Minari writes it: `episode_{i}` groups, no D4RL arrays.
pub(super) fn is_minari(file: &File) -> bool {
    let names = file.member_names().unwrap_or_default();
    !names.iter().any(|n| n == OBSERVATIONS) && names.iter().any(|n| episode_id(n).is_some())
}

fn episode_id(name: &str) -> Option<u64> {
    name.strip_prefix("episode_")?.parse().ok()
}

/// One episode: its group and its number of steps.
struct Episode {
    name: String,
    steps: usize,
}

pub(super) struct MinariBackend<'a> {
    inner: Hdf5Backend<'a>,
    episodes: Vec<Episode>,
    /// Observation leaves below each episode's `observations`, in column order; `[""]` when
    /// it is one array.
    leaves: Vec<String>,
    /// Each leaf's width (its elements per step).
    widths: Vec<usize>,
    /// Each leaf's per-step shape.
    shapes: Vec<Vec<usize>>,
    /// The observation after each episode's last step, once the observations were read.
    finals: Option<FinalRows>,
    /// `[H, W, C]` of the frames when the observations are JPEG-encoded images (Minari's
    /// default for image spaces since 0.5: one JPEG byte string per row).
    jpeg: Option<[usize; 3]>,
    /// Per episode and part, the info of the array read (`episode_3/rewards` → info).
    parts: HashMap<String, ArrayInfo>,
    /// The terminals once read (the reader reads them before the timeouts, which need them).
    terminals: Option<Vec<bool>>,
    notes: Vec<String>,
}

impl<'a> MinariBackend<'a> {
    pub(super) fn new(inner: Hdf5Backend<'a>) -> Result<Self, ImportError> {
        let mut ids: Vec<(u64, String)> = inner
            .file
            .member_names()
            .map_err(|e| bad_key(inner.path, "/", e))?
            .into_iter()
            .filter_map(|n| episode_id(&n).map(|i| (i, n)))
            .collect();
        ids.sort();
        let mut m = MinariBackend {
            inner,
            episodes: Vec::with_capacity(ids.len()),
            leaves: Vec::new(),
            widths: Vec::new(),
            shapes: Vec::new(),
            finals: None,
            jpeg: None,
            parts: HashMap::new(),
            terminals: None,
            notes: Vec::new(),
        };
        for (_, name) in ids {
            let key = format!("{name}/{REWARDS}");
            let info = m.part(&key)?;
            let steps = match info.shape[..] {
                [t] => t,
                _ => {
                    return Err(bad_key(
                        m.inner.path,
                        &key,
                        format_args!("shape {:?}, expected [T]", info.shape),
                    ));
                }
            };
            if steps > 0 {
                m.episodes.push(Episode { name, steps });
            }
        }
        let Some(first) = m.episodes.first() else {
            return Err(bad_key(
                m.inner.path,
                "episode_0",
                "no episode has a step (Minari layout)",
            ));
        };
        let group = format!("{}/{OBSERVATIONS}", first.name);
        m.leaves = match m.inner.file.group(&group) {
            Ok(g) => {
                let mut leaves = Vec::new();
                collect_leaves(&g, "", &mut leaves, 0)
                    .map_err(|e| bad_key(m.inner.path, &group, e))?;
                if leaves.is_empty() {
                    return Err(bad_key(
                        m.inner.path,
                        &group,
                        "a dict observation with no arrays",
                    ));
                }
                leaves
            }
            Err(_) => vec![String::new()],
        };
        Ok(m)
    }

    /// Opens (and checks) one array of the file.
    fn part(&mut self, key: &str) -> Result<ArrayInfo, ImportError> {
        if let Some(info) = self.parts.get(key) {
            return Ok(info.clone());
        }
        match self.inner.info(key)? {
            Some(info) => {
                self.parts.insert(key.to_owned(), info.clone());
                Ok(info)
            }
            None => Err(bad_key(
                self.inner.path,
                key,
                "is missing (every Minari episode has observations, actions, rewards, \
                 terminations and truncations)",
            )),
        }
    }

    fn leaf_key(ep: &str, leaf: &str) -> String {
        if leaf.is_empty() {
            format!("{ep}/{OBSERVATIONS}")
        } else {
            format!("{ep}/{OBSERVATIONS}/{leaf}")
        }
    }

    /// The file's array behind a D4RL key, in episode `ep`.
    fn source_key(ep: &str, key: &str) -> String {
        let name = match key {
            TERMINALS => "terminations",
            TIMEOUTS => "truncations",
            other => other,
        };
        format!("{ep}/{name}")
    }

    /// Checks one per-step array across episodes; returns its trailing shape and dtype.
    fn per_step(&mut self, key: &str) -> Result<(Vec<usize>, Dtype), ImportError> {
        let mut seen: Option<(Vec<usize>, Dtype)> = None;
        for e in 0..self.episodes.len() {
            let (name, steps) = (self.episodes[e].name.clone(), self.episodes[e].steps);
            let k = Self::source_key(&name, key);
            if self.inner.file.group(&k).is_ok() {
                return Err(bad_key(self.path(), &k, "dict actions are not read"));
            }
            let info = self.part(&k)?;
            if info.shape.first() != Some(&steps) {
                return Err(bad_key(
                    self.path(),
                    &k,
                    format_args!("has {:?} steps, `rewards` has {steps}", info.shape.first()),
                ));
            }
            let tail = (info.shape[1..].to_vec(), info.dtype.clone());
            match &seen {
                Some(s) if *s != tail => {
                    return Err(bad_key(
                        self.path(),
                        &k,
                        format_args!("shape {:?} differs from the first episode's", info.shape),
                    ));
                }
                _ => seen = Some(tail),
            }
        }
        seen.ok_or_else(|| bad_key(self.inner.path, key, "no episode holds it"))
    }

    /// Checks the observation leaves across episodes (T+1 rows each); returns the layout.
    fn observations(&mut self) -> Result<ArrayInfo, ImportError> {
        let n: usize = self.episodes.iter().map(|e| e.steps).sum();
        let mut widths = vec![0usize; self.leaves.len()];
        let mut shapes = vec![Vec::new(); self.leaves.len()];
        let mut dtypes = vec![None; self.leaves.len()];
        let mut image_shape = None;
        if self.leaves.len() == 1 {
            self.jpeg = self.jpeg_shape()?;
        }
        for e in 0..self.episodes.len() {
            let (name, steps) = (self.episodes[e].name.clone(), self.episodes[e].steps);
            for l in 0..self.leaves.len() {
                let k = Self::leaf_key(&name, &self.leaves[l]);
                let info = self.part(&k)?;
                if let Some([h, w, c]) = self.jpeg {
                    if info.shape.first() != Some(&(steps + 1)) {
                        return Err(bad_key(
                            self.path(),
                            &k,
                            format_args!(
                                "has {:?} frames; Minari stores T+1 = {} for {steps} steps",
                                info.shape.first(),
                                steps + 1
                            ),
                        ));
                    }
                    widths[l] = h * w * c;
                    shapes[l] = vec![h, w, c];
                    image_shape = Some(vec![h, w, c]);
                    continue;
                }
                if info.shape.first() != Some(&(steps + 1)) {
                    return Err(bad_key(
                        self.path(),
                        &k,
                        format_args!(
                            "has {:?} rows; Minari stores T+1 = {} observations for {steps} steps",
                            info.shape.first(),
                            steps + 1
                        ),
                    ));
                }
                if !info.dtype.is_numeric() {
                    return Err(bad_key(
                        self.path(),
                        &k,
                        format_args!("dtype {} is not a number type", info.dtype),
                    ));
                }
                let width = info.shape[1..].iter().product::<usize>();
                if e > 0 && (widths[l] != width || dtypes[l].as_ref() != Some(&info.dtype)) {
                    return Err(bad_key(
                        self.path(),
                        &k,
                        format_args!("shape {:?} differs from the first episode's", info.shape),
                    ));
                }
                widths[l] = width;
                shapes[l] = info.shape[1..].to_vec();
                dtypes[l] = Some(info.dtype.clone());
                if self.leaves.len() == 1 && info.dtype == Dtype::UINT8 && info.shape.len() > 2 {
                    image_shape = Some(info.shape[1..].to_vec());
                }
            }
        }
        self.widths = widths;
        self.shapes = shapes;
        let mut shape = vec![n];
        match image_shape {
            Some(img) => {
                shape.extend(img);
                Ok(ArrayInfo {
                    shape,
                    dtype: Dtype::UINT8,
                })
            }
            None => {
                shape.push(self.widths.iter().sum());
                Ok(ArrayInfo {
                    shape,
                    dtype: Dtype::Float { bytes: 4 },
                })
            }
        }
    }

    /// Reads one array per episode and hands its rows to `take`.
    fn each<T, F>(
        &mut self,
        key: &str,
        read: F,
        mut take: impl FnMut(&[T], usize),
    ) -> Result<(), ImportError>
    where
        F: Fn(&mut Hdf5Backend<'a>, &str, &ArrayInfo) -> Result<Vec<T>, ImportError>,
    {
        for e in 0..self.episodes.len() {
            let (name, steps) = (self.episodes[e].name.clone(), self.episodes[e].steps);
            let k = Self::source_key(&name, key);
            let info = self.part(&k)?;
            let data = read(&mut self.inner, &k, &info)?;
            take(&data, steps);
        }
        Ok(())
    }

    /// `[H, W, C]` when the first episode's observations are JPEG byte strings, one per row.
    fn jpeg_shape(&mut self) -> Result<Option<[usize; 3]>, ImportError> {
        let Some(first) = self.episodes.first() else {
            return Ok(None);
        };
        let k = Self::leaf_key(&first.name, &self.leaves[0]);
        let info = self.part(&k)?;
        let strings = self.inner.is_byte_strings(&k);
        let byte_rows = info.dtype == Dtype::UINT8 && info.shape.len() == 2;
        if !(strings || byte_rows) {
            return Ok(None);
        }
        let rows = self.inner.read_byte_rows(&k, &info)?;
        // A uint8 `[T, B]` array is a vector observation unless every row is a JPEG image.
        let jpeg = |r: &Vec<u8>| r.starts_with(&[0xFF, 0xD8, 0xFF]) && r.ends_with(&[0xFF, 0xD9]);
        if !strings && !rows.iter().all(jpeg) {
            return Ok(None);
        }
        let row = rows
            .first()
            .ok_or_else(|| bad_key(self.path(), &k, "has no frames"))?;
        let (_, h, w, c) =
            decode_jpeg(row).map_err(|e| bad_key(self.path(), &k, format_args!("frame 0: {e}")))?;
        Ok(Some([h, w, c]))
    }

    /// JPEG-encoded observations decoded: every step's frame, and each episode's final one.
    fn read_jpeg_observations(
        &mut self,
        info: &ArrayInfo,
        [h, w, c]: [usize; 3],
    ) -> Result<(Vec<u8>, Vec<u8>), ImportError> {
        let total = info.len().unwrap_or(0);
        let frame = h * w * c;
        let mut out = super::alloc_vec::<u8>(self.path(), OBSERVATIONS, total)?;
        let mut finals = Vec::with_capacity(frame * self.episodes.len());
        for e in 0..self.episodes.len() {
            let name = self.episodes[e].name.clone();
            let k = Self::leaf_key(&name, &self.leaves[0]);
            let part = self.part(&k)?;
            let rows = self.inner.read_byte_rows(&k, &part)?;
            for (t, row) in rows.iter().enumerate() {
                let (px, fh, fw, fc) = decode_jpeg(row)
                    .map_err(|e| bad_key(self.path(), &k, format_args!("frame {t}: {e}")))?;
                if (fh, fw, fc) != (h, w, c) {
                    return Err(bad_key(
                        self.path(),
                        &k,
                        format_args!("frame {t} is {fh}x{fw}x{fc}, the first {h}x{w}x{c}"),
                    ));
                }
                if t + 1 == rows.len() {
                    finals.extend_from_slice(&px);
                } else {
                    out.extend_from_slice(&px);
                }
            }
        }
        Ok((out, finals))
    }

    /// The observations of every step, and apart from them each episode's final one.
    fn read_observations<T: Copy + Default + ::hdf5::H5Type>(
        &mut self,
        info: &ArrayInfo,
    ) -> Result<(Vec<T>, Vec<T>), ImportError> {
        let total = info.len().unwrap_or(0);
        let mut out = super::alloc_vec::<T>(self.path(), OBSERVATIONS, total)?;
        let row: usize = self.widths.iter().sum();
        let mut finals = vec![T::default(); row * self.episodes.len()];
        for e in 0..self.episodes.len() {
            let (name, steps) = (self.episodes[e].name.clone(), self.episodes[e].steps);
            let start = out.len();
            out.resize(start + steps * row, T::default());
            let mut col = 0;
            for l in 0..self.leaves.len() {
                let k = Self::leaf_key(&name, &self.leaves[l]);
                let part = self.part(&k)?;
                let w = self.widths[l];
                let data: Vec<T> = self.inner.read_as(&k, &part)?;
                // All but the observation after the last step, which is kept apart.
                for t in 0..steps {
                    out[start + t * row + col..start + t * row + col + w]
                        .copy_from_slice(&data[t * w..(t + 1) * w]);
                }
                finals[e * row + col..e * row + col + w]
                    .copy_from_slice(&data[steps * w..(steps + 1) * w]);
                col += w;
            }
        }
        Ok((out, finals))
    }
}

/// One JPEG image decoded: its pixels row-major `[H, W, C]`, and `H`, `W`, `C` (1 for
/// grayscale, else 3: PIL, which Minari encodes with, writes grayscale or RGB).
fn decode_jpeg(bytes: &[u8]) -> Result<(Vec<u8>, usize, usize, usize), String> {
    use zune_jpeg::JpegDecoder;
    use zune_jpeg::zune_core::bytestream::ZCursor;
    use zune_jpeg::zune_core::colorspace::ColorSpace;
    use zune_jpeg::zune_core::options::DecoderOptions;
    // No frame larger than 4096 pixels a side: a forged header cannot make one frame a
    // gigabyte before the array cap sees the whole.
    let limits = DecoderOptions::default()
        .set_max_width(4096)
        .set_max_height(4096);
    let mut probe = JpegDecoder::new_with_options(ZCursor::new(bytes), limits);
    probe
        .decode_headers()
        .map_err(|e| format!("not a JPEG image: {e:?}"))?;
    let gray = probe.input_colorspace() == Some(ColorSpace::Luma);
    let (out, channels) = if gray {
        (ColorSpace::Luma, 1)
    } else {
        (ColorSpace::RGB, 3)
    };
    let opts = limits.jpeg_set_out_colorspace(out);
    let mut d = JpegDecoder::new_with_options(ZCursor::new(bytes), opts);
    let px = d.decode().map_err(|e| format!("not a JPEG image: {e:?}"))?;
    let (w, h) = d.dimensions().ok_or("no image size")?;
    if px.len() != h * w * channels {
        return Err(format!("{} bytes decoded for {h}x{w}x{channels}", px.len()));
    }
    Ok((px, h, w, channels))
}

/// The arrays below `g` as key paths, sorted at each level; nested at most a few levels.
fn collect_leaves(
    g: &Group,
    prefix: &str,
    out: &mut Vec<String>,
    depth: usize,
) -> Result<(), String> {
    if depth > 8 {
        return Err("dict observations nest deeper than 8 levels".into());
    }
    let mut names = g.member_names().map_err(|e| e.to_string())?;
    names.sort();
    for n in names {
        let path = if prefix.is_empty() {
            n.clone()
        } else {
            format!("{prefix}/{n}")
        };
        match g.group(&n) {
            Ok(sub) => collect_leaves(&sub, &path, out, depth + 1)?,
            Err(_) => out.push(path),
        }
    }
    Ok(())
}

impl Backend for MinariBackend<'_> {
    fn path(&self) -> &Path {
        self.inner.path
    }

    fn key_names(&mut self) -> Vec<String> {
        [
            "observations",
            "actions",
            "rewards",
            "terminations",
            "truncations",
        ]
        .map(String::from)
        .to_vec()
    }

    fn info(&mut self, key: &str) -> Result<Option<ArrayInfo>, ImportError> {
        let n: usize = self.episodes.iter().map(|e| e.steps).sum();
        match key {
            OBSERVATIONS => self.observations().map(Some),
            ACTIONS | REWARDS | TERMINALS | TIMEOUTS => {
                let (tail, dtype) = self.per_step(key)?;
                let mut shape = vec![n];
                if key == ACTIONS {
                    shape.push(tail.iter().product());
                } else {
                    shape.extend(tail);
                }
                Ok(Some(ArrayInfo { shape, dtype }))
            }
            _ => Ok(None),
        }
    }

    fn read_f32(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<f32>, ImportError> {
        if key == OBSERVATIONS {
            let (out, finals) = self.read_observations::<f32>(info)?;
            self.finals = Some(FinalRows::F32(finals));
            return Ok(out);
        }
        let mut out = super::alloc_vec::<f32>(self.inner.path, key, info.len().unwrap_or(0))?;
        self.each(
            key,
            |b, k, i| b.read_as::<f32>(k, i),
            |d, _| out.extend_from_slice(d),
        )?;
        Ok(out)
    }

    fn read_u8(&mut self, key: &str, info: &ArrayInfo) -> Result<Vec<u8>, ImportError> {
        if key != OBSERVATIONS {
            return Err(bad_key(self.inner.path, key, "is not an image"));
        }
        let (out, finals) = match self.jpeg {
            Some(shape) => self.read_jpeg_observations(info, shape)?,
            None => self.read_observations::<u8>(info)?,
        };
        self.finals = Some(FinalRows::U8(finals));
        Ok(out)
    }

    fn read_flags(&mut self, key: &str, _info: &ArrayInfo) -> Result<Vec<bool>, ImportError> {
        let mut out = Vec::new();
        let mut ends = Vec::new();
        self.each(
            key,
            |b, k, i| b.read_flags(k, i),
            |d, steps| {
                out.extend_from_slice(d);
                ends.push(out.len() - 1);
                debug_assert_eq!(d.len(), steps);
            },
        )?;
        if key == TERMINALS {
            self.terminals = Some(out.clone());
        }
        if key == TIMEOUTS {
            // An episode the recorder cut off ends in neither flag; without one it would run
            // into the next episode here. It ends in a timeout, as a truncation would.
            let terminal = match self.terminals.take() {
                Some(t) => t,
                None => self.read_flags(TERMINALS, _info)?,
            };
            let mut cut = 0;
            for &end in &ends {
                if !out[end] && !terminal.get(end).copied().unwrap_or(false) {
                    out[end] = true;
                    cut += 1;
                }
            }
            if cut > 0 {
                self.notes.push(format!(
                    "{cut} episodes end in neither a termination nor a truncation: read as \
                     truncated (timeouts)"
                ));
            }
        }
        Ok(out)
    }

    fn obs_keys(&self) -> Vec<ObsPart> {
        if self.leaves.len() == 1 && self.leaves[0].is_empty() {
            return Vec::new();
        }
        self.leaves
            .iter()
            .zip(&self.shapes)
            .map(|(name, shape)| ObsPart {
                name: name.clone(),
                shape: shape.clone(),
            })
            .collect()
    }

    fn final_rows(&mut self) -> Option<FinalRows> {
        self.finals.take()
    }

    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }
}

#[cfg(test)]
mod tests;
