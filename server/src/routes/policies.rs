//! Policy runs: queue offline RL on a dataset (its own rewards, or a trained reward model's) on
//! the training worker, follow its curves, cancel it, download the trained policy.

use super::{ApiJson, ApiPath};
use crate::auth::Admin;
use crate::error::{ApiError, ApiResult};
use crate::policy::Algo;
use crate::policy::artifact::Condition;
use crate::rfc3339;
use crate::state::AppState;
use crate::store::entities::policy_run;
use crate::store::{datasets, policy_runs, projects, reward_models};
use crate::training::policies::PolicySettings;
use app::wire::FeedbackType;
use app::wire::policy::{CreatePolicyRun, PolicyPoint, PolicyRunInfo};
use axum::extract::State;
use axum::http::StatusCode;
use axum::http::header::{CONTENT_DISPOSITION, CONTENT_TYPE};
use axum::response::{IntoResponse, Response};
use std::io::Write;

async fn info(state: &AppState, r: &policy_run::Model) -> ApiResult<PolicyRunInfo> {
    let settings: serde_json::Value = serde_json::from_str(&r.settings).unwrap_or_default();
    let curves = policy_runs::points(&state.db, r.id)
        .await?
        .into_iter()
        .filter_map(|p| serde_json::from_str::<PolicyPoint>(&p.value).ok())
        .collect();
    Ok(PolicyRunInfo {
        id: r.id,
        dataset_id: r.dataset_id,
        reward_model_id: r.reward_model_id,
        algo: r.algo.clone(),
        status: r.status.clone(),
        steps: settings["steps"].as_i64().unwrap_or(0),
        settings,
        error: r.error.clone(),
        step: r.step,
        checkpoint_step: policy_runs::checkpoint_step(&state.db, r.id).await?,
        resumes: r.resumes,
        created_at: rfc3339(r.created_at),
        started_at: r.started_at.map(rfc3339),
        finished_at: r.finished_at.map(rfc3339),
        curves,
        report: r
            .report
            .as_deref()
            .and_then(|s| serde_json::from_str(s).ok()),
    })
}

/// `POST /api/v1/policies` (admin): queue a policy run.
#[utoipa::path(
    post,
    path = "/policies",
    tag = "policies",
    summary = "Train a policy with offline RL",
    description = "Admin only. Queues a run of `td3bc`, `iql`, `cql` or `bc` (CORL's defaults, \
        `settings` overrides them) on a vector dataset's transitions, with the dataset's own \
        rewards or, with `reward_model_id`, a trained reward model's. With `env` (`demo` or a \
        gymnasium id such as `Hopper-v5`) the policy is scored every `eval_every` steps and \
        at the end. The run checkpoints every `checkpoint_every` steps: when its server dies, \
        the next worker resumes it from there. Follow it with `GET /api/v1/policies/{id}`.",
    request_body = CreatePolicyRun,
    responses(
        (status = 202, description = "Queued", body = PolicyRunInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 422, description = "Unknown algorithm or setting, no such dataset or reward model, an image dataset, or an environment a server may not start", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn create_policy_run(
    State(state): State<AppState>,
    Admin(admin): Admin,
    ApiJson(req): ApiJson<CreatePolicyRun>,
) -> ApiResult<(StatusCode, axum::Json<PolicyRunInfo>)> {
    let algo: Algo =
        serde_json::from_value(serde_json::Value::String(req.algo.clone())).map_err(|_| {
            ApiError::Unprocessable(format!(
                "algo: `{}` is not one of td3bc, iql, cql, bc, discrete_cql",
                req.algo
            ))
        })?;
    let settings = PolicySettings::from_request(&req, algo).map_err(ApiError::Unprocessable)?;
    let d = datasets::by_id(&state.db, req.dataset_id)
        .await
        .map_err(|_| ApiError::Unprocessable(format!("no dataset {}", req.dataset_id)))?;
    if datasets::image_shape(&d).is_some() {
        if !algo.is_discrete() {
            return Err(ApiError::Unprocessable(format!(
                "dataset `{}` has image observations: train on it with discrete_cql",
                d.name
            )));
        }
        if req.target.is_some() || req.keypoint_model_id.is_some() {
            return Err(ApiError::Unprocessable(format!(
                "dataset `{}` has image observations: conditioned policies need vectors",
                d.name
            )));
        }
    } else if datasets::layout(&d).obs_dim == 0 {
        return Err(ApiError::Unprocessable(format!(
            "dataset `{}` has no observations",
            d.name
        )));
    }
    if let Some(m) = req.reward_model_id {
        let run = reward_models::by_id(&state.db, m)
            .await
            .map_err(|_| ApiError::Unprocessable(format!("no reward model {m}")))?;
        if run.status != reward_models::SUCCEEDED {
            return Err(ApiError::Unprocessable(format!(
                "reward model {m} has no trained weights ({})",
                run.status
            )));
        }
        if run.dataset_id != d.id {
            return Err(ApiError::Unprocessable(format!(
                "reward model {m} was trained on another dataset (id {})",
                run.dataset_id
            )));
        }
        let project = projects::by_id(&state.db, run.project_id).await?;
        check_target(
            projects::feedback_type(&project),
            &projects::feedback_config(&project),
            req.target.as_deref(),
            m,
        )?;
    } else if req.target.is_some() {
        return Err(ApiError::Unprocessable(
            "target: only a run with an attribute model acts for a target".into(),
        ));
    }
    if let Some(k) = req.keypoint_model_id {
        if req.target.is_some() {
            return Err(ApiError::Unprocessable(
                "keypoint_model_id: a run is conditioned on attributes or on keypoints, not both"
                    .into(),
            ));
        }
        let run = reward_models::by_id(&state.db, k)
            .await
            .map_err(|_| ApiError::Unprocessable(format!("keypoint_model_id: no model {k}")))?;
        let project = projects::by_id(&state.db, run.project_id).await?;
        let why = if projects::feedback_type(&project) != FeedbackType::Keypoint {
            Some("is not a keypoint model")
        } else if run.status != reward_models::SUCCEEDED {
            Some("has no trained weights")
        } else if run.dataset_id != d.id {
            Some("was trained on another dataset")
        } else {
            None
        };
        if let Some(why) = why {
            return Err(ApiError::Unprocessable(format!(
                "keypoint_model_id: model {k} {why}"
            )));
        }
    }
    let settings_json = serde_json::to_value(&settings).map_err(ApiError::internal)?;
    let run = policy_runs::create(
        &state.db,
        policy_runs::NewRun {
            dataset_id: d.id,
            reward_model_id: req.reward_model_id,
            algo: algo.name(),
            settings: &settings_json,
            created_by: admin.id,
        },
    )
    .await?;
    state.training.notify_one();
    Ok((StatusCode::ACCEPTED, axum::Json(info(&state, &run).await?)))
}

/// An attribute model's run needs a target of one strength in [0, 1] per attribute; other
/// models take none.
fn check_target(
    feedback: FeedbackType,
    config: &app::wire::FeedbackConfig,
    target: Option<&[f32]>,
    model: i32,
) -> ApiResult<()> {
    let k = config.attributes.len();
    match (feedback, target) {
        (FeedbackType::Attribute, None) => Err(ApiError::Unprocessable(format!(
            "target: reward model {model} is an attribute model; give the {k} strengths the \
             policy acts for"
        ))),
        (FeedbackType::Attribute, Some(t)) => {
            let names = config.attributes.iter().map(|a| a.name.clone()).collect();
            Condition::new(names, t.to_vec())
                .map(|_| ())
                .map_err(|e| ApiError::Unprocessable(format!("target: {e}")))
        }
        (_, Some(_)) => Err(ApiError::Unprocessable(format!(
            "target: reward model {model} is not an attribute model, so it takes no target"
        ))),
        (_, None) => Ok(()),
    }
}

/// `GET /api/v1/policies` (admin).
#[utoipa::path(
    get,
    path = "/policies",
    tag = "policies",
    summary = "List the policy runs",
    description = "Admin only. Newest first, with their curves.",
    responses(
        (status = 200, description = "Every run", body = [PolicyRunInfo]),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn list_policy_runs(
    State(state): State<AppState>,
    _admin: Admin,
) -> ApiResult<axum::Json<Vec<PolicyRunInfo>>> {
    let mut out = Vec::new();
    for r in policy_runs::list(&state.db).await? {
        out.push(info(&state, &r).await?);
    }
    Ok(axum::Json(out))
}

/// `GET /api/v1/policies/{id}` (admin).
#[utoipa::path(
    get,
    path = "/policies/{id}",
    tag = "policies",
    summary = "A policy run",
    description = "Admin only. Status, step, curves (mean losses every 1/200 of the run, \
        scores at each evaluation), checkpoint, and the report once it succeeded.",
    params(("id" = i32, Path, description = "Policy run id")),
    responses(
        (status = 200, description = "The run", body = PolicyRunInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such run", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_policy_run(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<axum::Json<PolicyRunInfo>> {
    let r = policy_runs::by_id(&state.db, id).await?;
    Ok(axum::Json(info(&state, &r).await?))
}

/// `POST /api/v1/policies/{id}/cancel` (admin).
#[utoipa::path(
    post,
    path = "/policies/{id}/cancel",
    tag = "policies",
    summary = "Cancel a policy run",
    description = "Admin only. A queued run is cancelled at once, a running one within a \
        second.",
    params(("id" = i32, Path, description = "Policy run id")),
    responses(
        (status = 200, description = "The run", body = PolicyRunInfo),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such run", body = app::wire::ErrorBody),
        (status = 409, description = "The run has already ended", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn cancel_policy_run(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<axum::Json<PolicyRunInfo>> {
    let r = policy_runs::request_cancel(&state.db, id).await?;
    Ok(axum::Json(info(&state, &r).await?))
}

/// `GET /api/v1/policies/{id}/artifact` (admin): a zip of `policy.json` and
/// `policy.safetensors`, which `unirlhf policy evaluate --policy DIR` and
/// `python/unirlhf_policy.py` load once unzipped.
#[utoipa::path(
    get,
    path = "/policies/{id}/artifact",
    tag = "policies",
    summary = "Download the trained policy",
    description = "Admin only. A zip of `policy.json` and `policy.safetensors`, which `unirlhf \
        policy evaluate --policy DIR` and the NumPy loader `python/unirlhf_policy.py` load \
        once unzipped.",
    params(("id" = i32, Path, description = "Policy run id")),
    responses(
        (status = 200, description = "The policy, as an attachment",
            headers(("content-disposition" = String, description = "`attachment; filename=policy_ID.zip`")),
            content(("application/zip"))),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such run, or no trained policy (yet)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_policy_artifact(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Response> {
    let a = policy_runs::artifact(&state.db, id).await?;
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut put = |name: &str, bytes: &[u8]| -> anyhow::Result<()> {
        zip.start_file(name, opts)?;
        zip.write_all(bytes)?;
        Ok(())
    };
    put(crate::policy::artifact::CONFIG, a.config.as_bytes()).map_err(ApiError::Internal)?;
    put(crate::policy::artifact::WEIGHTS, &a.weights).map_err(ApiError::Internal)?;
    let bytes = zip.finish().map_err(ApiError::internal)?.into_inner();
    let disposition = format!("attachment; filename=\"policy_{id}.zip\"");
    Ok((
        [
            (CONTENT_TYPE, "application/zip".to_owned()),
            (CONTENT_DISPOSITION, disposition),
        ],
        bytes,
    )
        .into_response())
}
