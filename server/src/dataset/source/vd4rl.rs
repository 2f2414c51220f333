//! V-D4RL episode folders (DreamerV2's replay format): one `.npz` per episode, in file-name
//! order, each with `image` (`[T+1, H, W, C]` uint8; `observation` for state-based sets),
//! `action`, `reward`, `discount`, `is_first`, `is_last` and (newer files) `is_terminal`, all
//! of length T+1. Entry 0 is the reset: its action and reward are placeholders, and entry
//! `t+1` holds the action taken in `t` and the reward it earned, as DrQ+BC's replay buffer
//! pairs them. So step `t` of the D4RL view is observation `t`, action and reward `t+1`,
//! terminal `is_terminal[t+1]` (else `discount[t+1] == 0`); an episode's last step that is not
//! terminal is a timeout. A folder zipped for upload reads the same.

use std::path::{Path, PathBuf};

use super::npz::{self, Archive, NpzBackend};
use super::{
    ACTIONS, ArrayInfo, Backend, Dtype, FinalRows, ImportError, OBSERVATIONS, REWARDS, RawDataset,
    ReadOptions, TERMINALS, TIMEOUTS, bad_key,
};

/// Whether a zip holds `.npz` episode files rather than `.npy` arrays.
pub(super) fn is_episode_zip(zip: &Archive) -> bool {
    let names: Vec<&str> = zip.file_names().collect();
    names.iter().any(|n| n.ends_with(".npz")) && !names.iter().any(|n| n.ends_with(".npy"))
}

/// Reads a folder of episode files.
pub(super) fn read_folder(dir: &Path, opts: &ReadOptions) -> Result<RawDataset, ImportError> {
    let io = |e| ImportError::Io {
        path: dir.to_path_buf(),
        source: e,
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "npz") && p.is_file())
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(ImportError::BadKey {
            path: dir.to_path_buf(),
            key: "*.npz".into(),
            reason: "the folder holds no .npz episode files (V-D4RL layout)".into(),
        });
    }
    read_files(dir, &files, opts)
}

/// Reads a zip of episode files: they are unpacked (each under the array cap) into a
/// temporary folder first, as the NPZ reader needs files.
pub(super) fn read_zip(
    path: &Path,
    mut zip: Archive,
    opts: &ReadOptions,
) -> Result<RawDataset, ImportError> {
    let io = |e| ImportError::Io {
        path: path.to_path_buf(),
        source: e,
    };
    let tmp = tempfile::tempdir().map_err(io)?;
    let mut files = Vec::new();
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).map_err(|e| ImportError::Corrupt {
            path: path.to_path_buf(),
            format: "zip",
            reason: e.to_string(),
        })?;
        let name = f.name().to_string();
        if !f.is_file() || !name.ends_with(".npz") || name.starts_with("__MACOSX/") {
            continue;
        }
        // One path component, in order: the members' own names sort the episodes.
        let local = tmp.path().join(format!(
            "{:08}-{}",
            files.len(),
            crate::export::safe_name(&name, "episode.npz")
        ));
        let mut out = std::fs::File::create(&local).map_err(io)?;
        let copied = std::io::copy(
            &mut std::io::Read::take(&mut f, opts.max_array_bytes.saturating_add(1)),
            &mut out,
        )
        .map_err(io)?;
        if copied > opts.max_array_bytes {
            return Err(bad_key(path, &name, "is larger than the array cap"));
        }
        files.push((name, local));
    }
    files.sort();
    let locals: Vec<PathBuf> = files.into_iter().map(|(_, l)| l).collect();
    read_files(path, &locals, opts)
}

fn read_files(at: &Path, files: &[PathBuf], opts: &ReadOptions) -> Result<RawDataset, ImportError> {
    let mut episodes = Vec::with_capacity(files.len());
    for f in files {
        let mut b = npz::open(f)?;
        let obs_key = if b.info("image")?.is_some() {
            "image"
        } else {
            "observation"
        };
        let Some(reward) = b.info("reward")? else {
            return Err(bad_key(f, "reward", "is missing (a V-D4RL episode file)"));
        };
        let len = reward.shape.first().copied().unwrap_or(0);
        episodes.push(Episode {
            backend: b,
            obs_key,
            steps: len.saturating_sub(1),
            terminal: None,
        });
    }
    episodes.retain(|e| e.steps > 0);
    let mut b = EpisodesBackend {
        at,
        episodes,
        finals: None,
    };
    super::assemble(&mut b, opts)
}

struct Episode<'a> {
    backend: NpzBackend<'a>,
    obs_key: &'static str,
    /// Steps in the D4RL view: one fewer than the file's entries.
    steps: usize,
    /// Its `n` entries' terminal flags, once read.
    terminal: Option<Vec<bool>>,
}

/// An episode file's terminal flags: `is_terminal` in newer files, a zero `discount` in older.
fn terminal_flags(b: &mut NpzBackend, n: usize) -> Result<Vec<bool>, ImportError> {
    let path = b.path().to_path_buf();
    let flags: Vec<bool> = match b.info("is_terminal")? {
        Some(info) => b.read_flags("is_terminal", &info)?,
        None => match b.info("discount")? {
            Some(info) => b
                .read_f32("discount", &info)?
                .iter()
                .map(|&d| d == 0.0)
                .collect(),
            None => {
                return Err(bad_key(
                    &path,
                    "is_terminal",
                    "is missing, and so is `discount`",
                ));
            }
        },
    };
    if flags.len() != n {
        return Err(bad_key(&path, "is_terminal", "has the wrong length"));
    }
    Ok(flags)
}

struct EpisodesBackend<'a> {
    at: &'a Path,
    episodes: Vec<Episode<'a>>,
    /// Each episode's last entry's observation, once the observations were read.
    finals: Option<FinalRows>,
}

impl EpisodesBackend<'_> {
    fn source(key: &str, obs_key: &'static str) -> &'static str {
        match key {
            OBSERVATIONS => obs_key,
            ACTIONS => "action",
            REWARDS => "reward",
            TERMINALS => "is_terminal",
            _ => "is_last",
        }
    }

    /// Per-episode info of `name`, checked to have T+1 entries and one trailing shape.
    fn infos(
        &mut self,
        name_of: impl Fn(&Episode) -> &'static str,
    ) -> Result<Vec<ArrayInfo>, ImportError> {
        let mut out: Vec<ArrayInfo> = Vec::with_capacity(self.episodes.len());
        for e in &mut self.episodes {
            let name = name_of(e);
            let path = e.backend.path().to_path_buf();
            let Some(info) = e.backend.info(name)? else {
                return Err(bad_key(&path, name, "is missing (a V-D4RL episode file)"));
            };
            if info.shape.first() != Some(&(e.steps + 1)) {
                return Err(bad_key(
                    &path,
                    name,
                    format_args!(
                        "has {:?} entries, `reward` has {}",
                        info.shape.first(),
                        e.steps + 1
                    ),
                ));
            }
            if let Some(first) = out.first()
                && (first.shape[1..] != info.shape[1..] || first.dtype != info.dtype)
            {
                return Err(bad_key(
                    &path,
                    name,
                    format_args!("shape {:?} differs from the first episode's", info.shape),
                ));
            }
            out.push(info);
        }
        Ok(out)
    }

    fn total(&self) -> usize {
        self.episodes.iter().map(|e| e.steps).sum()
    }

    /// Reads `key` from every episode: entries 0..T for observations (and entry T, the
    /// observation after the last step, apart), 1..=T otherwise.
    fn gather<T: Copy>(
        &mut self,
        key: &str,
        read: impl Fn(&mut NpzBackend, &str, &ArrayInfo) -> Result<Vec<T>, ImportError>,
    ) -> Result<(Vec<T>, Vec<T>), ImportError> {
        let infos = self.infos(|e| Self::source(key, e.obs_key))?;
        let mut out = Vec::new();
        let mut finals = Vec::new();
        for (e, info) in self.episodes.iter_mut().zip(&infos) {
            let name = Self::source(key, e.obs_key);
            let data = read(&mut e.backend, name, info)?;
            let row = data.len() / (e.steps + 1);
            let rows = if key == OBSERVATIONS {
                0..e.steps
            } else {
                1..e.steps + 1
            };
            out.extend_from_slice(&data[rows.start * row..rows.end * row]);
            if key == OBSERVATIONS {
                finals.extend_from_slice(&data[e.steps * row..(e.steps + 1) * row]);
            }
        }
        Ok((out, finals))
    }
}

impl Backend for EpisodesBackend<'_> {
    fn path(&self) -> &Path {
        self.at
    }

    fn key_names(&mut self) -> Vec<String> {
        [
            "image",
            "action",
            "reward",
            "discount",
            "is_last",
            "is_terminal",
        ]
        .map(String::from)
        .to_vec()
    }

    fn info(&mut self, key: &str) -> Result<Option<ArrayInfo>, ImportError> {
        if !matches!(key, OBSERVATIONS | ACTIONS | REWARDS | TERMINALS | TIMEOUTS) {
            return Ok(None);
        }
        if self.episodes.is_empty() {
            return Err(bad_key(self.at, "reward", "no episode has a step"));
        }
        let n = self.total();
        if matches!(key, TERMINALS | TIMEOUTS) {
            // Derived per episode (below); only their length matters here.
            return Ok(Some(ArrayInfo {
                shape: vec![n],
                dtype: Dtype::Bool,
            }));
        }
        let first = self.infos(|e| Self::source(key, e.obs_key))?.remove(0);
        let mut shape = vec![n];
        shape.extend_from_slice(&first.shape[1..]);
        Ok(Some(ArrayInfo {
            shape,
            dtype: first.dtype,
        }))
    }

    fn read_f32(&mut self, key: &str, _info: &ArrayInfo) -> Result<Vec<f32>, ImportError> {
        let (out, finals) = self.gather(key, |b, k, i| b.read_f32(k, i))?;
        if key == OBSERVATIONS {
            self.finals = Some(FinalRows::F32(finals));
        }
        Ok(out)
    }

    fn read_u8(&mut self, key: &str, _info: &ArrayInfo) -> Result<Vec<u8>, ImportError> {
        let (out, finals) = self.gather(key, |b, k, i| b.read_u8(k, i))?;
        if key == OBSERVATIONS {
            self.finals = Some(FinalRows::U8(finals));
        }
        Ok(out)
    }

    fn final_rows(&mut self) -> Option<FinalRows> {
        self.finals.take()
    }

    fn read_flags(&mut self, key: &str, _info: &ArrayInfo) -> Result<Vec<bool>, ImportError> {
        let mut out = Vec::with_capacity(self.total());
        for e in &mut self.episodes {
            let n = e.steps + 1;
            // Read once: the timeouts follow from the terminals.
            if e.terminal.is_none() {
                e.terminal = Some(terminal_flags(&mut e.backend, n)?);
            }
            let terminal = e.terminal.as_deref().unwrap_or_default();
            for (t, &term) in terminal.iter().enumerate().skip(1) {
                out.push(match key {
                    TERMINALS => term,
                    // The episode's last step ends it: by a timeout unless terminal.
                    _ => t == n - 1 && !term,
                });
            }
        }
        Ok(out)
    }

    fn notes(&self) -> Vec<String> {
        vec![format!(
            "read {} V-D4RL episode files: each entry's action and reward are paired with the \
             previous entry's observation",
            self.episodes.len()
        )]
    }
}

#[cfg(test)]
mod tests;
