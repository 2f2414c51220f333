//! Importing a dataset file into the store (CLI and REST share this): read and validate on a
//! blocking thread, then store everything in one transaction.

use super::{Observations, RawDataset, source};
use crate::store::{self, StoreError, datasets};
use app::bodies::{self, BodyRef};
use app::wire::RenderHint;
use sea_orm::DatabaseConnection;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum ImportFileError {
    #[error(transparent)]
    Read(#[from] source::ImportError),
    #[error("{0}")]
    Invalid(String),
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("import worker failed: {0}")]
    Worker(#[from] tokio::task::JoinError),
}

pub struct ImportRequest {
    pub path: PathBuf,
    pub name: String,
    pub domain: Option<String>,
    pub env: Option<String>,
    /// Shown as the dataset's source (the uploaded or given file name).
    pub source: String,
    pub render: Option<RenderHint>,
    /// Read the file in a child process running this `unirlhf` binary ([`super::isolated`]).
    pub reader: Option<PathBuf>,
    /// The array cap applies in process too; memory and time only to the child.
    pub limits: super::isolated::ReaderLimits,
    /// How image observations with a channel axis are laid out.
    pub image_layout: source::ImageLayout,
    /// A side file of rendered frames beside vector observations ([`source::attach_frames`]).
    pub frames: Option<PathBuf>,
}

/// The player's default view of a dataset: images when it has them; the side view of a planar
/// MuJoCo body when `env` names one (hopper, walker2d, halfcheetah) and `infos/qpos` fits it;
/// else a plot of the first few observation dimensions.
pub fn default_render(raw: &RawDataset, env: &str) -> RenderHint {
    match &raw.observations {
        Observations::Image { .. } => RenderHint::Frames,
        // Rendered frames beside the states: the annotator watches the render.
        Observations::Vector { .. } if raw.frames.is_some() => RenderHint::Frames,
        Observations::Vector { dim, .. } => {
            let qpos_dim = if raw.qpos.is_some() { raw.qpos_dim } else { 0 };
            match bodies::builtin(env) {
                Some(body) if body.check(qpos_dim).is_ok() => RenderHint::Skeleton {
                    body: BodyRef::Named(env.to_ascii_lowercase()),
                },
                _ => RenderHint::TimeSeries {
                    dims: (0..(*dim).min(4)).collect(),
                },
            }
        }
    }
}

fn check_render(render: &RenderHint, raw: &RawDataset) -> Result<(), String> {
    let dim = match &raw.observations {
        Observations::Vector { dim, .. } => *dim,
        Observations::Image { .. } => 0,
    };
    let qpos_dim = if raw.qpos.is_some() { raw.qpos_dim } else { 0 };
    let ok = match render {
        RenderHint::Point2d { x, y, goal, .. } => {
            *x < dim && *y < dim && goal.is_none_or(|g| g[0] < dim && g[1] < dim)
        }
        RenderHint::TimeSeries { dims } => !dims.is_empty() && dims.iter().all(|d| *d < dim),
        RenderHint::Frames => {
            matches!(raw.observations, Observations::Image { .. }) || raw.frames.is_some()
        }
        RenderHint::Skeleton { body } => {
            let spec = body.resolve().ok_or_else(|| {
                format!(
                    "render: unknown body {body:?}; use one of {} or give a body spec",
                    bodies::BUILTIN.join(", ")
                )
            })?;
            spec.check(qpos_dim)
                .map_err(|e| format!("render: the body does not fit infos/qpos: {e}"))?;
            true
        }
        RenderHint::Grid {
            row,
            col,
            rows,
            cols,
            goal,
            walls,
        } => {
            if *rows == 0 || *cols == 0 || walls.iter().any(|[r, c]| r >= rows || c >= cols) {
                return Err("render: the grid needs rows, cols > 0 and walls inside it".into());
            }
            *row < dim && *col < dim && goal.is_none_or(|g| g[0] < dim && g[1] < dim)
        }
    };
    if ok {
        Ok(())
    } else {
        Err("render: the chosen observation dimensions do not exist in this dataset".into())
    }
}

/// Guesses domain and env from a D4RL-style file name such as `hopper-medium-v2.hdf5`.
fn guess_env(source: &str) -> String {
    Path::new(source)
        .file_stem()
        .map(|s| {
            s.to_string_lossy()
                .split(['-', '_'])
                .next()
                .unwrap_or("custom")
                .to_owned()
        })
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "custom".into())
}

pub async fn import_file(
    db: &DatabaseConnection,
    req: ImportRequest,
) -> Result<store::entities::dataset::Model, ImportFileError> {
    let name = datasets::DatasetName::parse(&req.name).map_err(ImportFileError::Invalid)?;
    if datasets::by_name(db, name.as_str()).await?.is_some() {
        return Err(StoreError::Conflict(format!(
            "a dataset named `{}` already exists",
            name.as_str()
        ))
        .into());
    }
    let path = req.path.clone();
    let (reader, limits, layout) = (req.reader.clone(), req.limits, req.image_layout);
    let frames = req.frames.clone();
    let raw = tokio::task::spawn_blocking(move || match reader {
        Some(exe) => super::isolated::read_dataset(&exe, &path, &limits, layout, frames.as_deref()),
        None => {
            let opts = source::ReadOptions {
                max_array_bytes: limits.max_array_bytes,
                image_layout: layout,
            };
            let mut raw = source::read_dataset_with(&path, &opts)?;
            if let Some(f) = &frames {
                source::attach_frames(&mut raw, f, &opts)?;
            }
            Ok(raw)
        }
    })
    .await??;
    for w in &raw.warnings {
        tracing::warn!(dataset = name.as_str(), "{w}");
    }
    let env = req.env.unwrap_or_else(|| guess_env(&req.source));
    let render = req.render.unwrap_or_else(|| default_render(&raw, &env));
    check_render(&render, &raw).map_err(ImportFileError::Invalid)?;
    let domain = req.domain.unwrap_or_else(|| "custom".into());
    let model = datasets::insert(
        db,
        datasets::NewDataset {
            name: &name,
            domain: &domain,
            env: &env,
            source: &req.source,
            render,
        },
        &raw,
    )
    .await?;
    Ok(model)
}
