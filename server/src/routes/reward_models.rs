//! Reward models: start a training run on a project's labels, follow it, cancel it, download
//! the artifact or the relabeled dataset, and predict rewards for posted transitions.

use super::{ApiJson, ApiPath, ApiQuery};
use crate::auth::Admin;
use crate::dataset::relabel::MinariWritten;
use crate::error::{ApiError, ApiResult};
use crate::reward::artifact::{self, Artifact};
use crate::reward::config::{ModelKind, TrainConfig};
use crate::reward::data::Steps;
use crate::reward::predict::predict_rewards;
use crate::state::AppState;
use crate::store::{datasets, gold, projects, reward_models};
use crate::training::sets::{self, PREDICT_BATCH};
use crate::training::worker::write_artifact;
use app::wire::{CreateRewardModel, PredictRequest, PredictResponse, RewardModelInfo};
use axum::body::Body;
use axum::extract::State;
use axum::http::StatusCode;
use axum::http::header::{CONTENT_DISPOSITION, CONTENT_TYPE};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use std::io::Write;
use std::sync::Arc;

/// Most transitions one predict call may carry.
const MAX_PREDICT_ROWS: usize = 100_000;

/// `POST /api/v1/reward-models` (admin): queue a training run.
#[utoipa::path(
    post,
    path = "/reward-models",
    tag = "reward-models",
    summary = "Start training a reward model",
    description = "Admin only. Queues a run on the project's usable labels (at least 2); follow \
        it with `GET /api/v1/reward-models/{id}`. `kind` is `mlp`, `cnn` (image datasets) or \
        `transformer`.",
    request_body = CreateRewardModel,
    responses(
        (status = 202, description = "Queued", body = RewardModelInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 422, description = "Unknown kind or setting, no such project, the wrong kind for the dataset, or too few labels", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn create_reward_model(
    State(state): State<AppState>,
    Admin(admin): Admin,
    ApiJson(req): ApiJson<CreateRewardModel>,
) -> ApiResult<(StatusCode, axum::Json<RewardModelInfo>)> {
    let kind: ModelKind = req
        .kind
        .parse()
        .map_err(|e: crate::reward::error::RewardError| ApiError::Unprocessable(e.to_string()))?;
    let p = projects::by_id(&state.db, req.project_id)
        .await
        .map_err(|_| ApiError::Unprocessable(format!("no project {}", req.project_id)))?;
    let cfg = TrainConfig::with_overrides(kind, &req.settings)
        .map_err(|e| ApiError::Unprocessable(e.to_string()))?;
    let d = datasets::by_id(&state.db, p.dataset_id).await?;
    if (kind == ModelKind::Cnn) != datasets::image_observations(&d) {
        return Err(ApiError::Unprocessable(if kind == ModelKind::Cnn {
            "the CNN needs a dataset with image observations".into()
        } else {
            "this dataset has image observations: use the CNN".into()
        }));
    }
    let n = gold::usable_rows(&state.db, &p).await?.len();
    if n < 2 {
        return Err(ApiError::Unprocessable(format!(
            "the project has {n} labels; training needs at least 2"
        )));
    }
    let settings = serde_json::to_value(&cfg).map_err(ApiError::internal)?;
    let run =
        reward_models::create(&state.db, p.id, d.id, kind.as_str(), &settings, admin.id).await?;
    state.training.notify_one();
    Ok((
        StatusCode::ACCEPTED,
        axum::Json(reward_models::info(&state.db, &run).await?),
    ))
}

/// `GET /api/v1/reward-models` (admin).
#[utoipa::path(
    get,
    path = "/reward-models",
    tag = "reward-models",
    summary = "List the training runs",
    description = "Admin only.",
    responses(
        (status = 200, description = "Every run", body = [RewardModelInfo]),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn list_reward_models(
    State(state): State<AppState>,
    _admin: Admin,
) -> ApiResult<axum::Json<Vec<RewardModelInfo>>> {
    let mut out = Vec::new();
    for m in reward_models::list(&state.db).await? {
        out.push(reward_models::info(&state.db, &m).await?);
    }
    Ok(axum::Json(out))
}

/// `GET /api/v1/reward-models/{id}` (admin).
#[utoipa::path(
    get,
    path = "/reward-models/{id}",
    tag = "reward-models",
    summary = "A training run",
    description = "Admin only. Status, epochs so far, and the report once it succeeded.",
    params(("id" = i32, Path, description = "Reward model id")),
    responses(
        (status = 200, description = "The run", body = RewardModelInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such run", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_reward_model(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<axum::Json<RewardModelInfo>> {
    let m = reward_models::by_id(&state.db, id).await?;
    Ok(axum::Json(reward_models::info(&state.db, &m).await?))
}

/// `POST /api/v1/reward-models/{id}/cancel` (admin).
#[utoipa::path(
    post,
    path = "/reward-models/{id}/cancel",
    tag = "reward-models",
    summary = "Cancel a training run",
    description = "Admin only. A queued run is cancelled at once, a running one after its \
        current step.",
    params(("id" = i32, Path, description = "Reward model id")),
    responses(
        (status = 200, description = "The run", body = RewardModelInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such run", body = app::wire::ErrorBody),
        (status = 409, description = "The run has already ended", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn cancel_reward_model(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<axum::Json<RewardModelInfo>> {
    let m = reward_models::request_cancel(&state.db, id).await?;
    Ok(axum::Json(reward_models::info(&state.db, &m).await?))
}

/// `GET /api/v1/reward-models/{id}/artifact` (admin): a zip of `config.json` and
/// `model.safetensors`, which `unirlhf relabel --model DIR` loads once unzipped.
#[utoipa::path(
    get,
    path = "/reward-models/{id}/artifact",
    tag = "reward-models",
    summary = "Download the trained model",
    description = "Admin only. A zip of `config.json` and `model.safetensors`, which `unirlhf \
        relabel --model DIR` loads once unzipped.",
    params(("id" = i32, Path, description = "Reward model id")),
    responses(
        (status = 200, description = "The artifact, as an attachment",
            headers(("content-disposition" = String, description = "`attachment; filename=reward_model_ID.zip`")),
            content(("application/zip"))),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such run, or it has no trained weights (yet)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_artifact(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Response> {
    let a = reward_models::artifact(&state.db, id).await?;
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut put = |name: &str, bytes: &[u8]| -> anyhow::Result<()> {
        zip.start_file(name, opts)?;
        zip.write_all(bytes)?;
        Ok(())
    };
    put(artifact::CONFIG_FILE, a.config.as_bytes()).map_err(ApiError::Internal)?;
    put(artifact::WEIGHTS_FILE, &a.weights).map_err(ApiError::Internal)?;
    let bytes = zip.finish().map_err(ApiError::internal)?.into_inner();
    let disposition = format!("attachment; filename=\"reward_model_{id}.zip\"");
    Ok((
        [
            (CONTENT_TYPE, "application/zip".to_owned()),
            (CONTENT_DISPOSITION, disposition),
        ],
        bytes,
    )
        .into_response())
}

/// The trained model of a run, loaded once and kept for later predictions.
async fn loaded(state: &AppState, id: i32) -> ApiResult<Arc<Artifact>> {
    if let Some(a) = state.models.lock().ok().and_then(|m| m.get(&id).cloned()) {
        return Ok(a);
    }
    let stored = reward_models::artifact(&state.db, id).await?;
    let art = tokio::task::spawn_blocking(move || -> anyhow::Result<Artifact> {
        let dir = tempfile::tempdir()?;
        write_artifact(dir.path(), &stored.config, &stored.weights)?;
        Ok(artifact::load(dir.path())?)
    })
    .await?
    .map_err(ApiError::Internal)?;
    let art = Arc::new(art);
    if let Ok(mut m) = state.models.lock() {
        if m.len() >= 16 {
            m.clear();
        }
        m.insert(id, art.clone());
    }
    Ok(art)
}

fn flatten(rows: &[Vec<f32>], what: &str) -> ApiResult<(Vec<f32>, usize)> {
    let dim = rows.first().map_or(0, Vec::len);
    let mut flat = Vec::with_capacity(rows.len() * dim);
    for (i, r) in rows.iter().enumerate() {
        if r.len() != dim {
            return Err(ApiError::Unprocessable(format!(
                "{what}[{i}] has {} values, the first row {dim}",
                r.len()
            )));
        }
        if let Some(j) = r.iter().position(|v| !v.is_finite()) {
            return Err(ApiError::Unprocessable(format!(
                "{what}[{i}][{j}] is not a finite number"
            )));
        }
        flat.extend_from_slice(r);
    }
    Ok((flat, dim))
}

/// `POST /api/v1/reward-models/{id}/predict` (admin): learned rewards of posted transitions,
/// taken as consecutive steps of one episode.
#[utoipa::path(
    post,
    path = "/reward-models/{id}/predict",
    tag = "reward-models",
    summary = "Predict rewards",
    description = "Admin only. Learned rewards (ensemble mean) of posted transitions, taken as \
        consecutive steps of one episode; 1 to 100000 rows. `actions` may be empty for \
        observation-only models.",
    params(("id" = i32, Path, description = "Reward model id")),
    request_body = PredictRequest,
    responses(
        (status = 200, description = "One reward per transition", body = PredictResponse),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such run, or it has no trained weights (yet)", body = app::wire::ErrorBody),
        (status = 422, description = "Ragged or non-finite rows, wrong dimensions, or too many rows", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn predict(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(req): ApiJson<PredictRequest>,
) -> ApiResult<axum::Json<PredictResponse>> {
    if req.observations.is_empty() || req.observations.len() > MAX_PREDICT_ROWS {
        return Err(ApiError::Unprocessable(format!(
            "send 1 to {MAX_PREDICT_ROWS} transitions"
        )));
    }
    if !req.actions.is_empty() && req.actions.len() != req.observations.len() {
        return Err(ApiError::Unprocessable(
            "observations and actions differ in length".into(),
        ));
    }
    let art = loaded(&state, id).await?;
    let (obs, obs_dim) = flatten(&req.observations, "observations")?;
    let (act, act_dim) = flatten(&req.actions, "actions")?;
    let rewards = tokio::task::spawn_blocking(move || -> Result<Vec<f32>, String> {
        let model = art
            .model
            .as_reward()
            .ok_or("this model does not predict rewards")?;
        let steps = Steps::vector(obs, obs_dim, act, act_dim).map_err(|e| e.to_string())?;
        predict_rewards(model, &steps, PREDICT_BATCH).map_err(|e| e.to_string())
    })
    .await?
    .map_err(ApiError::Unprocessable)?;
    Ok(axum::Json(PredictResponse { rewards }))
}

#[derive(Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct RelabelParams {
    /// `hdf5` (default), `npz`, or `minari` (a zip of the Minari dataset folder).
    #[serde(default = "hdf5")]
    format: String,
}

fn hdf5() -> String {
    "hdf5".into()
}

/// `GET /api/v1/reward-models/{id}/relabel?format=hdf5|npz|minari` (admin): the run's dataset
/// with `rewards` replaced by the learned per-step reward (ensemble mean).
#[utoipa::path(
    get,
    path = "/reward-models/{id}/relabel",
    tag = "reward-models",
    summary = "Download the dataset relabeled with the learned reward",
    description = "Admin only. The run's dataset with `rewards` replaced by the learned \
        per-step reward (ensemble mean), as a D4RL-layout HDF5 (default) or NPZ file, or as a \
        zip of a Minari dataset folder (`NAME/data/main_data.hdf5` + `NAME/data/metadata.json`, \
        which `minari.MinariDataset(\"NAME/data\")` loads); the `x-unirlhf-note` header says \
        how many episodes had no final observation in the source.",
    params(("id" = i32, Path, description = "Reward model id"), RelabelParams),
    responses(
        (status = 200, description = "The dataset, as an attachment",
            headers(("content-disposition" = String, description = "`attachment; filename=NAME_relabeled_ID.hdf5` (or `.npz`, or `_minari.zip`)")),
            content(("application/octet-stream"))),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such run, or it has no trained weights (yet)", body = app::wire::ErrorBody),
        (status = 422, description = "Unknown format", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_relabeled(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<RelabelParams>,
) -> ApiResult<Response> {
    let ext = match params.format.as_str() {
        "hdf5" => "hdf5",
        "npz" => "npz",
        "minari" => "minari",
        other => {
            return Err(ApiError::Unprocessable(format!(
                "unknown format `{other}` (hdf5, npz or minari)"
            )));
        }
    };
    let run = reward_models::by_id(&state.db, id).await?;
    let art = loaded(&state, id).await?;
    let d = datasets::by_id(&state.db, run.dataset_id).await?;
    let raw = datasets::read_steps(&state.db, &d, 0, d.num_steps).await?;
    let stem = format!(
        "{}_relabeled_{id}",
        crate::export::safe_name(&d.name, "dataset")
    );
    let extras = match ext {
        "minari" => Some(sets::minari_extras(&state.db, &d, &stem).await?),
        _ => None,
    };
    let name = match ext {
        "minari" => format!("{stem}_minari.zip"),
        _ => format!("{stem}.{ext}"),
    };
    let d2 = d.clone();
    let (file, written) = tokio::task::spawn_blocking(
        move || -> anyhow::Result<(tempfile::TempPath, Option<MinariWritten>)> {
            let model = art
                .model
                .as_reward()
                .ok_or_else(|| anyhow::anyhow!("this model does not predict rewards"))?;
            let rewards = sets::predict_store(model, &d2, &raw)?;
            let Some(extras) = extras else {
                let tmp = tempfile::Builder::new()
                    .suffix(&format!(".{ext}"))
                    .tempfile()?
                    .into_temp_path();
                sets::write_store_dataset(&d2, &raw, &rewards, &tmp, None)?;
                return Ok((tmp, None));
            };
            let dir = tempfile::tempdir()?;
            let folder = dir.path().join(&stem);
            let written = sets::write_store_dataset(&d2, &raw, &rewards, &folder, Some(&extras))?;
            let zip = tempfile::Builder::new()
                .suffix(".zip")
                .tempfile()?
                .into_temp_path();
            crate::export::zip_folder(&folder, &stem, &zip)?;
            Ok((zip, written))
        },
    )
    .await?
    .map_err(ApiError::Internal)?;
    let f = tokio::fs::File::open(&file)
        .await
        .map_err(ApiError::internal)?;
    // The open handle keeps the data readable after the path is removed with `file`.
    let body = Body::from_stream(tokio_util::io::ReaderStream::new(f));
    drop(file);
    let disposition = format!("attachment; filename=\"{name}\"");
    let note = written.map(|w| {
        format!(
            "{} of {} episodes had no final observation in the source: their last \
             observation is written again",
            w.repeated_finals, w.episodes
        )
    });
    let mut response = (
        [
            (CONTENT_TYPE, "application/octet-stream".to_owned()),
            (CONTENT_DISPOSITION, disposition),
        ],
        body,
    )
        .into_response();
    if let Some(v) = note.and_then(|n| axum::http::HeaderValue::from_str(&n).ok()) {
        response.headers_mut().insert("x-unirlhf-note", v);
    }
    Ok(response)
}
