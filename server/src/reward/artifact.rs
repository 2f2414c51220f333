//! Model artifacts: a directory holding `model.safetensors` (all weights, names prefixed by
//! part: `reward.m{i}.…` for ensemble member i, `zeta.…`, `keypoint.…`, `saliency.…`) and
//! `config.json` (task, architecture, input sizes, every hyperparameter, ensemble size,
//! attribute normalisation, the training report, and the weights file's size and FNV-1a
//! checksum).
//!
//! Writing is atomic: both files go to a fresh sibling temp directory, are fsynced, and the
//! directory is renamed into place (an existing model is moved aside first and removed after),
//! so a crash leaves either the old model, the new one, or a stray `.NAME.tmp-*` directory —
//! never a half-written model under the target name. Loading checks the size and checksum, so
//! a truncated or damaged file is a clear error rather than garbage weights.
//!
//! Weights are written from host memory whatever device the model trained on, and loaded to
//! the CPU ([`load`]) or a chosen device ([`load_on`]), so an artifact trained on a GPU is the
//! same file as one trained on the CPU.

use std::collections::HashMap;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use candle_core::{Device, Tensor};
use serde::{Deserialize, Serialize};

use super::cnn::SaliencyNet;
use super::config::{ModelKind, TrainConfig};
use super::error::{Result, RewardError};
use super::mlp::RewardMlp;
use super::model::{
    AttributeModel, AttributeNorm, InputSpec, KeypointModel, Model, RewardEnsemble, SaliencyModel,
    ZetaModel, add_prefixed, build_frozen, sub_tensors,
};
use super::train::{Task, TrainReport};

pub const FORMAT: &str = "unirlhf-reward-model";
pub const VERSION: u32 = 1;
pub const WEIGHTS_FILE: &str = "model.safetensors";
pub const CONFIG_FILE: &str = "config.json";

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightsInfo {
    pub file: String,
    pub bytes: u64,
    pub fnv1a64: String,
    pub tensors: usize,
}

/// The contents of `config.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArtifactMeta {
    pub format: String,
    pub version: u32,
    pub task: Task,
    pub kind: ModelKind,
    /// Reward model inputs (absent for keypoint and saliency models).
    pub input: Option<InputSpec>,
    pub ensemble_size: usize,
    pub train_config: TrainConfig,
    pub attributes: Option<Vec<String>>,
    /// Min/max of the raw attribute strengths, for ζ's normalisation.
    pub normalization: Option<AttributeNorm>,
    /// Keypoint model: observation size; saliency model: image channels.
    pub obs_dim: Option<usize>,
    pub channels: Option<usize>,
    pub report: Option<TrainReport>,
    pub weights: WeightsInfo,
}

/// A loaded artifact.
#[derive(Clone, Debug)]
pub struct Artifact {
    pub model: Model,
    pub meta: ArtifactMeta,
}

fn io_err(path: &Path, source: std::io::Error) -> RewardError {
    RewardError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn art_err(path: &Path, reason: impl Into<String>) -> RewardError {
    RewardError::Artifact {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

fn fnv1a64(data: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn task_of(model: &Model, report: Option<&TrainReport>) -> Task {
    match model {
        Model::Reward(_) => match report.map(|r| r.task) {
            Some(Task::Evaluative) => Task::Evaluative,
            _ => Task::Comparative,
        },
        Model::Attribute(_) => Task::Attribute,
        Model::Keypoint(_) => Task::Keypoint,
        Model::Saliency(_) => Task::Visual,
    }
}

/// Write `model` (and its training report) to the directory `dir`, replacing any model there.
/// `cfg` is the run's configuration (needed for keypoint and saliency models, which do not
/// carry one); reward models record their own.
pub fn save(
    dir: &Path,
    model: &Model,
    cfg: &TrainConfig,
    report: Option<&TrainReport>,
) -> Result<()> {
    let mut tensors: HashMap<String, Tensor> = HashMap::new();
    let mut meta_cfg = cfg.clone();
    let (mut input, mut ensemble, mut attributes, mut norm, mut obs_dim, mut channels) =
        (None, 1, None, None, None, None);
    match model {
        Model::Reward(r) => {
            add_prefixed(&mut tensors, "reward", r.tensors()?);
            meta_cfg = r.cfg.clone();
            input = Some(r.spec.clone());
            ensemble = r.len();
        }
        Model::Attribute(a) => {
            add_prefixed(&mut tensors, "reward", a.reward.tensors()?);
            add_prefixed(&mut tensors, "zeta", a.zeta.params.tensors()?);
            meta_cfg = a.reward.cfg.clone();
            input = Some(a.reward.spec.clone());
            ensemble = a.reward.len();
            attributes = Some(a.attributes.clone());
            norm = Some(a.zeta.norm.clone());
        }
        Model::Keypoint(k) => {
            add_prefixed(&mut tensors, "keypoint", k.params.tensors()?);
            obs_dim = Some(k.obs_dim);
        }
        Model::Saliency(s) => {
            add_prefixed(&mut tensors, "saliency", s.params.tensors()?);
            channels = Some(s.channels);
        }
    }
    // A model trained on a GPU has its weights there: bring them to the host to write them.
    let tensors = tensors
        .into_iter()
        .map(|(k, v)| Ok((k, v.to_device(&Device::Cpu)?)))
        .collect::<Result<HashMap<_, _>>>()?;

    let name = dir
        .file_name()
        .ok_or_else(|| art_err(dir, "target must name a directory"))?
        .to_string_lossy()
        .into_owned();
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&parent).map_err(|e| io_err(&parent, e))?;
    let stamp = format!(
        "{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    );
    let tmp = parent.join(format!(".{name}.tmp-{stamp}"));
    fs::create_dir(&tmp).map_err(|e| io_err(&tmp, e))?;
    let result = (|| -> Result<()> {
        let wpath = tmp.join(WEIGHTS_FILE);
        candle_core::safetensors::save(&tensors, &wpath)?;
        let bytes = fs::read(&wpath).map_err(|e| io_err(&wpath, e))?;
        fsync(&wpath)?;
        let meta = ArtifactMeta {
            format: FORMAT.to_string(),
            version: VERSION,
            task: task_of(model, report),
            kind: meta_cfg.kind,
            input,
            ensemble_size: ensemble,
            train_config: meta_cfg,
            attributes,
            normalization: norm,
            obs_dim,
            channels,
            report: report.cloned(),
            weights: WeightsInfo {
                file: WEIGHTS_FILE.to_string(),
                bytes: bytes.len() as u64,
                fnv1a64: fnv1a64(&bytes),
                tensors: tensors.len(),
            },
        };
        let cpath = tmp.join(CONFIG_FILE);
        let mut f = fs::File::create(&cpath).map_err(|e| io_err(&cpath, e))?;
        f.write_all(&serde_json::to_vec_pretty(&meta)?)
            .and_then(|_| f.sync_all())
            .map_err(|e| io_err(&cpath, e))?;
        fsync(&tmp)?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }
    let old = parent.join(format!(".{name}.old-{stamp}"));
    let had_old = dir.exists();
    if had_old {
        fs::rename(dir, &old).map_err(|e| io_err(dir, e))?;
    }
    if let Err(e) = fs::rename(&tmp, dir) {
        if had_old {
            let _ = fs::rename(&old, dir);
        }
        let _ = fs::remove_dir_all(&tmp);
        return Err(io_err(dir, e));
    }
    fsync(&parent)?;
    if had_old {
        let _ = fs::remove_dir_all(&old);
    }
    Ok(())
}

fn fsync(path: &Path) -> Result<()> {
    fs::File::open(path)
        .and_then(|f| f.sync_all())
        .map_err(|e| io_err(path, e))
}

/// Load the artifact in `dir` onto the CPU.
pub fn load(dir: &Path) -> Result<Artifact> {
    load_on(dir, &Device::Cpu)
}

/// Load the artifact in `dir` onto `device` (the weights are read on the host, then moved).
pub fn load_on(dir: &Path, device: &Device) -> Result<Artifact> {
    let cpath = dir.join(CONFIG_FILE);
    if !dir.is_dir() {
        return Err(art_err(dir, "no such model directory"));
    }
    let text = match fs::read(&cpath) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(art_err(dir, format!("missing {CONFIG_FILE}")));
        }
        Err(e) => return Err(io_err(&cpath, e)),
    };
    let meta: ArtifactMeta = serde_json::from_slice(&text).map_err(|e| {
        art_err(
            &cpath,
            format!("unreadable or truncated {CONFIG_FILE}: {e}"),
        )
    })?;
    if meta.format != FORMAT || meta.version != VERSION {
        return Err(art_err(
            &cpath,
            format!(
                "format {} v{} is not {FORMAT} v{VERSION}",
                meta.format, meta.version
            ),
        ));
    }
    let wpath = dir.join(&meta.weights.file);
    let bytes = match fs::read(&wpath) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(art_err(dir, format!("missing {}", meta.weights.file)));
        }
        Err(e) => return Err(io_err(&wpath, e)),
    };
    if bytes.len() as u64 != meta.weights.bytes {
        return Err(art_err(
            &wpath,
            format!(
                "truncated or replaced: {} bytes, expected {}",
                bytes.len(),
                meta.weights.bytes
            ),
        ));
    }
    if fnv1a64(&bytes) != meta.weights.fnv1a64 {
        return Err(art_err(&wpath, "checksum mismatch (file damaged)"));
    }
    let all = candle_core::safetensors::load_buffer(&bytes, &Device::Cpu)
        .map_err(|e| art_err(&wpath, format!("unreadable weights: {e}")))?;
    let model = rebuild(&meta, &all, device)
        .map_err(|e| art_err(dir, format!("weights do not fit the config: {e}")))?;
    Ok(Artifact { model, meta })
}

fn rebuild(meta: &ArtifactMeta, all: &HashMap<String, Tensor>, device: &Device) -> Result<Model> {
    let cfg = &meta.train_config;
    let missing = |what: &str| RewardError::Config(format!("config.json lacks {what}"));
    Ok(match meta.task {
        Task::Comparative | Task::Evaluative => {
            let spec = meta.input.clone().ok_or_else(|| missing("input"))?;
            Model::Reward(RewardEnsemble::from_tensors(
                cfg,
                spec,
                &sub_tensors(all, "reward"),
                device,
            )?)
        }
        Task::Attribute => {
            let spec = meta.input.clone().ok_or_else(|| missing("input"))?;
            let attributes = meta
                .attributes
                .clone()
                .ok_or_else(|| missing("attributes"))?;
            let norm = meta
                .normalization
                .clone()
                .ok_or_else(|| missing("normalization"))?;
            let reward = RewardEnsemble::from_tensors(
                cfg,
                spec.clone(),
                &sub_tensors(all, "reward"),
                device,
            )?;
            let in_dim = match spec.obs {
                super::data::ObsSpec::Vector { dim } => dim + spec.act_dim,
                super::data::ObsSpec::Image { .. } => return Err(missing("vector input")),
            };
            let zcfg = super::config::MlpConfig {
                hidden: cfg.attribute.zeta_hidden.clone(),
                output_tanh: false,
                ..cfg.mlp.clone()
            };
            let k = attributes.len();
            let (net, params) = build_frozen(sub_tensors(all, "zeta"), device, |vb| {
                RewardMlp::with_outputs(vb, &zcfg, in_dim, k)
            })?;
            Model::Attribute(AttributeModel {
                attributes,
                zeta: ZetaModel { net, params, norm },
                reward,
            })
        }
        Task::Keypoint => {
            let d = meta.obs_dim.ok_or_else(|| missing("obs_dim"))?;
            let mcfg = super::config::MlpConfig {
                output_tanh: false,
                ..cfg.mlp.clone()
            };
            let (net, params) = build_frozen(sub_tensors(all, "keypoint"), device, |vb| {
                RewardMlp::with_outputs(vb, &mcfg, d, d)
            })?;
            Model::Keypoint(KeypointModel {
                net,
                params,
                obs_dim: d,
            })
        }
        Task::Visual => {
            let c = meta.channels.ok_or_else(|| missing("channels"))?;
            let (net, params) = build_frozen(sub_tensors(all, "saliency"), device, |vb| {
                SaliencyNet::new(vb, &cfg.saliency, c)
            })?;
            Model::Saliency(SaliencyModel {
                net,
                params,
                channels: c,
            })
        }
    })
}
