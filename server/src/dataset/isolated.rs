//! Reading uploads in a child process. libhdf5 (C) is not memory-safe on malformed files:
//! the fuzz tests crashed it with SIGSEGV, SIGBUS and stack-smashing aborts on files a few
//! flipped bytes away from valid ones (`source/hdf5_crashes/`). In the server's own process
//! one such upload would take every annotator's session down with it, so the server runs
//! `unirlhf read-dataset FILE` and reads the validated arrays back over a pipe; a crash there
//! is a clear 422 about the file. NPZ goes the same way: its reader is Rust, but inflating a
//! crafted archive can still take the memory or the time of the whole server.
//!
//! The child runs under [`ReaderLimits`]: no array larger than a cap, checked from the
//! headers before allocating (`source::cap`); an address-space limit (`RLIMIT_AS`, set between
//! fork and exec), so whatever else allocates fails in the child alone; no core dumps; and a
//! wall-clock limit, after which it is killed and the upload refused as too slow to read.
//!
//! The pipe carries one JSON header line ([`Header`]) and then the arrays, little-endian, in
//! the header's order: observations (`f32` or `u8`), actions, rewards, terminals and timeouts
//! (`u8`), qpos, qvel, frames beside vector observations (`u8`), the older frames of each frame
//! stack break (`u8`).

use super::source::{self, ImportError, cap};
use super::{Observations, RawDataset};
use serde::{Deserialize, Serialize};
use std::io::{self, BufRead, BufReader, Read, Write};
use std::path::Path;
use std::time::{Duration, Instant};

/// What one read may take (`Settings::dataset_limits`; README, Deploying).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReaderLimits {
    /// No array may be larger once read (`UNIRLHF_DATASET_MAX_ARRAY_BYTES`).
    pub max_array_bytes: u64,
    /// The child's address space (`UNIRLHF_DATASET_READER_MEMORY_BYTES`; `None`: no limit).
    /// It includes the mapped binary and libraries, so far above the arrays it reads.
    pub memory_bytes: Option<u64>,
    /// The child is killed after this long (`UNIRLHF_DATASET_READER_SECS`).
    pub timeout: Duration,
}

impl Default for ReaderLimits {
    fn default() -> Self {
        ReaderLimits {
            max_array_bytes: cap::DEFAULT_MAX_ARRAY_BYTES,
            memory_bytes: Some(32 << 30),
            timeout: Duration::from_secs(300),
        }
    }
}

#[derive(Serialize, Deserialize)]
struct Header {
    num_steps: usize,
    /// `[dim]` for vectors, `[height, width, channels]` for images.
    obs_shape: Vec<usize>,
    act_dim: usize,
    qpos_dim: Option<usize>,
    qvel_dim: Option<usize>,
    /// Named parts of the observation (`RawDataset::obs_keys`).
    #[serde(default)]
    obs_keys: Vec<source::ObsPart>,
    /// Rows of `RawDataset::final_obs` (one per episode), after the other arrays.
    #[serde(default)]
    final_obs_rows: Option<usize>,
    /// `[height, width, channels]` of frames beside vector observations (`RawDataset::frames`).
    #[serde(default)]
    frame_shape: Option<[usize; 3]>,
    /// Frames per stack and the steps where a stack breaks (`RawDataset::frame_stack`); the
    /// breaks' older frames follow the other arrays.
    #[serde(default)]
    frame_stack: Option<(usize, Vec<usize>)>,
    warnings: Vec<String>,
}

/// Writes `raw` in the pipe format.
pub fn encode(raw: &RawDataset, w: &mut impl Write) -> io::Result<()> {
    let obs_shape = match &raw.observations {
        Observations::Vector { dim, .. } => vec![*dim],
        Observations::Image {
            height,
            width,
            channels,
            ..
        } => vec![*height, *width, *channels],
    };
    let header = Header {
        num_steps: raw.num_steps,
        obs_shape,
        act_dim: raw.act_dim,
        qpos_dim: raw.qpos.as_ref().map(|_| raw.qpos_dim),
        qvel_dim: raw.qvel.as_ref().map(|_| raw.qvel_dim),
        obs_keys: raw.obs_keys.clone(),
        final_obs_rows: raw.final_obs.as_ref().map(|f| match f {
            Observations::Vector { data, dim } => data.len() / (*dim).max(1),
            Observations::Image {
                data,
                height,
                width,
                channels,
            } => data.len() / (height * width * channels).max(1),
        }),
        frame_shape: raw.frames.as_ref().map(|f| [f.height, f.width, f.channels]),
        frame_stack: raw
            .frame_stack
            .as_ref()
            .map(|s| (s.depth, s.breaks.iter().map(|b| b.0).collect())),
        warnings: raw.warnings.clone(),
    };
    serde_json::to_writer(&mut *w, &header)?;
    w.write_all(b"\n")?;
    let floats = |w: &mut dyn Write, v: &[f32]| -> io::Result<()> {
        // Chunked, so a 1M-step dataset does not need a second copy as bytes.
        for chunk in v.chunks(1 << 16) {
            let bytes: Vec<u8> = chunk.iter().flat_map(|x| x.to_le_bytes()).collect();
            w.write_all(&bytes)?;
        }
        Ok(())
    };
    match &raw.observations {
        Observations::Vector { data, .. } => floats(w, data)?,
        Observations::Image { data, .. } => w.write_all(data)?,
    }
    floats(w, &raw.actions)?;
    floats(w, &raw.rewards)?;
    let flags: Vec<u8> = raw.terminals.iter().map(|&b| u8::from(b)).collect();
    w.write_all(&flags)?;
    let flags: Vec<u8> = raw.timeouts.iter().map(|&b| u8::from(b)).collect();
    w.write_all(&flags)?;
    for q in [&raw.qpos, &raw.qvel].into_iter().flatten() {
        floats(w, q)?;
    }
    if let Some(f) = &raw.frames {
        w.write_all(&f.data)?;
    }
    for (_, older) in raw.frame_stack.iter().flat_map(|s| &s.breaks) {
        w.write_all(older)?;
    }
    match &raw.final_obs {
        Some(Observations::Vector { data, .. }) => floats(w, data)?,
        Some(Observations::Image { data, .. }) => w.write_all(data)?,
        None => {}
    }
    w.flush()
}

/// The arrays after the header, read in order.
struct Arrays<R: BufRead>(R);

impl<R: BufRead> Arrays<R> {
    fn bytes(&mut self, len: usize) -> Result<Vec<u8>, String> {
        let mut v = vec![0u8; len];
        self.0
            .read_exact(&mut v)
            .map_err(|e| format!("short data: {e}"))?;
        Ok(v)
    }

    fn floats(&mut self, len: usize) -> Result<Vec<f32>, String> {
        Ok(self
            .bytes(4 * len)?
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect())
    }
}

/// Reads what [`encode`] wrote.
pub fn decode(r: &mut impl Read) -> Result<RawDataset, String> {
    let mut r = BufReader::with_capacity(1 << 20, r);
    let mut line = String::new();
    r.read_line(&mut line).map_err(|e| e.to_string())?;
    let h: Header = serde_json::from_str(&line).map_err(|e| format!("bad header: {e}"))?;
    let n = h.num_steps;
    let mut a = Arrays(r);
    let observations = match h.obs_shape[..] {
        [dim] => Observations::Vector {
            data: a.floats(n * dim)?,
            dim,
        },
        [height, width, channels] => Observations::Image {
            data: a.bytes(n * height * width * channels)?,
            height,
            width,
            channels,
        },
        _ => return Err(format!("bad observation shape {:?}", h.obs_shape)),
    };
    let actions = a.floats(n * h.act_dim)?;
    let rewards = a.floats(n)?;
    let terminals = a.bytes(n)?.into_iter().map(|b| b != 0).collect();
    let timeouts = a.bytes(n)?.into_iter().map(|b| b != 0).collect();
    let qpos = h.qpos_dim.map(|d| a.floats(n * d)).transpose()?;
    let qvel = h.qvel_dim.map(|d| a.floats(n * d)).transpose()?;
    let frames = h
        .frame_shape
        .map(|[height, width, channels]| {
            a.bytes(n * height * width * channels)
                .map(|data| super::source::Frames {
                    data,
                    height,
                    width,
                    channels,
                })
        })
        .transpose()?;
    let frame_stack = match (&h.frame_stack, &observations) {
        (Some((depth, steps)), Observations::Image { height, width, .. }) => {
            let older = depth.saturating_sub(1) * height * width;
            let mut breaks = Vec::with_capacity(steps.len());
            for &t in steps {
                breaks.push((t, a.bytes(older)?));
            }
            Some(super::source::FrameStack {
                depth: *depth,
                breaks,
            })
        }
        (Some(_), _) => return Err("frame stacks without image observations".into()),
        (None, _) => None,
    };
    let final_obs = match (h.final_obs_rows, &observations) {
        (None, _) => None,
        (Some(rows), &Observations::Vector { dim, .. }) => Some(Observations::Vector {
            data: a.floats(rows * dim)?,
            dim,
        }),
        (
            Some(rows),
            &Observations::Image {
                height,
                width,
                channels,
                ..
            },
        ) => Some(Observations::Image {
            data: a.bytes(rows * height * width * channels)?,
            height,
            width,
            channels,
        }),
    };
    let mut rest = [0u8; 1];
    if a.0.read(&mut rest).map_err(|e| e.to_string())? != 0 {
        return Err("more data than the header announced".into());
    }
    Ok(RawDataset {
        num_steps: n,
        observations,
        actions,
        act_dim: h.act_dim,
        rewards,
        terminals,
        timeouts,
        qpos,
        qpos_dim: h.qpos_dim.unwrap_or(0),
        qvel,
        qvel_dim: h.qvel_dim.unwrap_or(0),
        frame_stack,
        frames,
        obs_keys: h.obs_keys,
        final_obs,
        warnings: h.warnings,
    })
}

/// The child's side (`unirlhf read-dataset FILE --max-array-bytes N --image-layout L
/// [--frames F]`): the dataset on stdout, or the reader's message on stderr and exit status 2.
pub fn serve_child(path: &Path, opts: &source::ReadOptions, frames: Option<&Path>) -> i32 {
    let read = source::read_dataset_with(path, opts).and_then(|mut raw| {
        if let Some(f) = frames {
            source::attach_frames(&mut raw, f, opts)?;
        }
        Ok(raw)
    });
    match read {
        Ok(raw) => {
            let stdout = io::stdout();
            let mut out = io::BufWriter::with_capacity(1 << 20, stdout.lock());
            match encode(&raw, &mut out) {
                Ok(()) => 0,
                Err(e) => {
                    eprintln!("{}: cannot write the dataset: {e}", path.display());
                    1
                }
            }
        }
        Err(e) => {
            eprintln!("{e}");
            2
        }
    }
}

/// Reads a dataset file in a child process running `reader` (the `unirlhf` binary), under
/// `limits`.
pub fn read_dataset(
    reader: &Path,
    path: &Path,
    limits: &ReaderLimits,
    layout: source::ImageLayout,
    frames: Option<&Path>,
) -> Result<RawDataset, ImportError> {
    let format = match source::sniff_format(path)? {
        source::Format::Hdf5 => "HDF5",
        source::Format::Npz => "NPZ",
    };
    let corrupt = |reason: String| ImportError::Corrupt {
        path: path.to_path_buf(),
        format,
        reason,
    };
    let reader_err = |e: io::Error| ImportError::Io {
        path: reader.to_path_buf(),
        source: e,
    };
    let mut cmd = std::process::Command::new(reader);
    cmd.arg("read-dataset")
        .arg(path)
        .arg("--max-array-bytes")
        .arg(limits.max_array_bytes.to_string())
        .arg("--image-layout")
        .arg(layout.as_str());
    if let Some(f) = frames {
        cmd.arg("--frames").arg(f);
    }
    cmd.stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    limit_child(&mut cmd, limits.memory_bytes);
    // Also when exec fails under the memory limit: about the upload, not the server's binary.
    let mut child = cmd.spawn().map_err(|e| {
        ImportError::Reported(format!(
            "{}: the reader process could not start: {e}",
            path.display()
        ))
    })?;
    let mut stderr = child.stderr.take();
    // Drained on its own thread, so a chatty child cannot block on a full pipe.
    let errors = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(e) = stderr.as_mut() {
            let _ = e.read_to_string(&mut s);
        }
        s
    });
    // Decoded on another, so this one can watch the clock; a killed child closes the pipe.
    let stdout = child.stdout.take();
    let decoded = std::thread::spawn(move || stdout.map(|mut out| decode(&mut out)));
    let deadline = Instant::now() + limits.timeout;
    let mut pause = Duration::from_millis(1);
    let status = loop {
        if let Some(status) = child.try_wait().map_err(reader_err)? {
            break Some(status);
        }
        let now = Instant::now();
        if now >= deadline {
            // Not yet reaped, so the pid is still this child's.
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(pause.min(deadline - now));
        pause = (pause * 2).min(Duration::from_millis(50));
    };
    let decoded = decoded.join().unwrap_or(None);
    let message = errors.join().unwrap_or_default();
    let Some(status) = status else {
        return Err(ImportError::TooSlow {
            path: path.to_path_buf(),
            limit: limits.timeout,
        });
    };
    match (status.code(), decoded) {
        (Some(0), Some(Ok(raw))) => Ok(raw),
        (Some(0), Some(Err(e))) => Err(corrupt(format!("the reader's output: {e}"))),
        (Some(2), _) if !message.trim().is_empty() => {
            Err(ImportError::Reported(message.trim().to_owned()))
        }
        _ => {
            use std::os::unix::process::ExitStatusExt;
            let how = match status.signal() {
                Some(s) => format!("signal {s}"),
                None => format!("{status}"),
            };
            let within = limits
                .memory_bytes
                .map(|m| {
                    format!(
                        ", or reading it needs more than {} of memory",
                        cap::human(m)
                    )
                })
                .unwrap_or_default();
            let who = if format == "HDF5" {
                "libhdf5"
            } else {
                "the reader"
            };
            Err(corrupt(format!(
                "{who} crashed reading it ({how}); the file is malformed{within}"
            )))
        }
    }
}

/// Between fork and exec: the address-space limit, and no core files (a crashing reader
/// would dump its whole heap to disk).
fn limit_child(cmd: &mut std::process::Command, memory_bytes: Option<u64>) {
    use std::os::unix::process::CommandExt;
    let set = |resource, bytes: u64| {
        let lim = libc::rlimit {
            rlim_cur: bytes as libc::rlim_t,
            rlim_max: bytes as libc::rlim_t,
        };
        // SAFETY: setrlimit only reads `lim`; it is async-signal-safe, so fine after fork.
        if unsafe { libc::setrlimit(resource, &lim) } == 0 {
            Ok(())
        } else {
            Err(io::Error::last_os_error())
        }
    };
    // SAFETY: the closure only calls setrlimit: no allocation, no locks.
    unsafe {
        cmd.pre_exec(move || {
            set(libc::RLIMIT_CORE, 0)?;
            if let Some(m) = memory_bytes {
                set(libc::RLIMIT_AS, m)?;
            }
            Ok(())
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pipe_format_round_trips_vectors_and_images() {
        for image in [false, true] {
            let n = 5;
            let observations = if image {
                Observations::Image {
                    data: (0..n * 12).map(|i| i as u8).collect(),
                    height: 2,
                    width: 2,
                    channels: 3,
                }
            } else {
                Observations::Vector {
                    data: (0..n * 3).map(|i| i as f32 * 0.25).collect(),
                    dim: 3,
                }
            };
            // Three episodes: ends at the timeout (2), the terminal (4) and the last step.
            let final_obs = Some(match &observations {
                Observations::Vector { dim, .. } => Observations::Vector {
                    data: (0..3 * dim).map(|i| i as f32 - 0.5).collect(),
                    dim: *dim,
                },
                Observations::Image { .. } => Observations::Image {
                    data: (0..3 * 12).map(|i| 200 - i as u8).collect(),
                    height: 2,
                    width: 2,
                    channels: 3,
                },
            });
            let raw = RawDataset {
                num_steps: n,
                observations,
                actions: (0..n * 2).map(|i| -(i as f32)).collect(),
                act_dim: 2,
                rewards: (0..n).map(|i| i as f32).collect(),
                terminals: (0..n).map(|i| i == 4).collect(),
                timeouts: (0..n).map(|i| i == 2).collect(),
                qpos: Some((0..n * 2).map(|i| i as f32 + 0.5).collect()),
                qpos_dim: 2,
                qvel: None,
                qvel_dim: 0,
                frame_stack: None,
                frames: None,
                obs_keys: if image {
                    Vec::new()
                } else {
                    vec![
                        source::ObsPart {
                            name: "arm/joints".into(),
                            shape: vec![2],
                        },
                        source::ObsPart {
                            name: "goal".into(),
                            shape: vec![1],
                        },
                    ]
                },
                final_obs,
                warnings: vec!["no timeouts".into()],
            };
            let mut buf = Vec::new();
            encode(&raw, &mut buf).unwrap();
            assert_eq!(decode(&mut buf.as_slice()).unwrap(), raw);
            assert!(decode(&mut &buf[..buf.len() - 1]).is_err(), "a cut pipe");
        }
    }
}
