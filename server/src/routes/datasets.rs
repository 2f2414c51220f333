//! Datasets: upload (multipart), list, metadata, delete, raw segment data, proposal boxes.

use super::{ApiJson, ApiPath, ApiQuery};
use crate::auth::{Admin, CurrentUser};
use crate::dataset::import::{ImportFileError, ImportRequest, import_file};
use crate::dataset::segment::segment_data;
use crate::error::{ApiError, ApiResult};
use crate::state::AppState;
use crate::store::{StoreError, datasets, projects, proposals};
use app::wire::{DatasetInfo, PutProposals, RenderHint, SegmentData};
use axum::Json;
use axum::extract::{Multipart, State};
use axum::http::StatusCode;
use serde::Deserialize;
use std::io::Write;

/// Longest segment one request may read.
pub const MAX_SEGMENT_STEPS: i64 = 10_000;

impl From<ImportFileError> for ApiError {
    fn from(e: ImportFileError) -> Self {
        match e {
            ImportFileError::Read(e) => ApiError::Unprocessable(e.to_string()),
            ImportFileError::Invalid(m) => ApiError::Unprocessable(m),
            ImportFileError::Store(e) => e.into(),
            ImportFileError::Worker(e) => ApiError::internal(e),
        }
    }
}

/// `GET /api/v1/datasets` (admin).
pub async fn list_datasets(
    State(state): State<AppState>,
    _admin: Admin,
) -> ApiResult<Json<Vec<DatasetInfo>>> {
    Ok(Json(
        datasets::list(&state.db)
            .await?
            .iter()
            .map(datasets::info)
            .collect(),
    ))
}

/// `POST /api/v1/datasets` (admin), multipart: `file` (HDF5 or NPZ), `name`, optional `domain`,
/// `env`, `render` (JSON render hint). The file is streamed to a temporary file, not held in memory.
pub async fn create_dataset(
    State(state): State<AppState>,
    _admin: Admin,
    mut form: Multipart,
) -> ApiResult<(StatusCode, Json<DatasetInfo>)> {
    let bad = |e: axum::extract::multipart::MultipartError| {
        if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::PayloadTooLarge("the upload is larger than the server accepts".into())
        } else {
            ApiError::BadRequest(format!("bad multipart body: {}", e.body_text()))
        }
    };
    let mut file: Option<(tempfile::NamedTempFile, String)> = None;
    let (mut name, mut domain, mut env, mut render) = (None, None, None, None);
    while let Some(mut field) = form.next_field().await.map_err(bad)? {
        match field.name().unwrap_or_default() {
            "file" => {
                let file_name = field.file_name().unwrap_or("upload").to_owned();
                let mut tmp = tempfile::NamedTempFile::new().map_err(ApiError::internal)?;
                while let Some(chunk) = field.chunk().await.map_err(bad)? {
                    tmp.write_all(&chunk).map_err(ApiError::internal)?;
                }
                tmp.flush().map_err(ApiError::internal)?;
                file = Some((tmp, file_name));
            }
            "name" => name = Some(field.text().await.map_err(bad)?),
            "domain" => domain = Some(field.text().await.map_err(bad)?),
            "env" => env = Some(field.text().await.map_err(bad)?),
            "render" => {
                let text = field.text().await.map_err(bad)?;
                let hint: RenderHint = serde_json::from_str(&text)
                    .map_err(|e| ApiError::Unprocessable(format!("render: {e}")))?;
                render = Some(hint);
            }
            other => {
                return Err(ApiError::BadRequest(format!(
                    "unexpected form field `{other}`"
                )));
            }
        }
    }
    let (tmp, file_name) =
        file.ok_or_else(|| ApiError::BadRequest("the form has no `file` field".into()))?;
    let name = name.unwrap_or_else(|| file_name.clone());
    let model = import_file(
        &state.db,
        ImportRequest {
            path: tmp.path().to_owned(),
            name,
            domain,
            env,
            source: file_name,
            render,
        },
    )
    .await?;
    Ok((StatusCode::CREATED, Json(datasets::info(&model))))
}

async fn visible_dataset(
    state: &AppState,
    user: &CurrentUser,
    id: i32,
) -> ApiResult<crate::store::entities::dataset::Model> {
    let d = datasets::by_id(&state.db, id).await?;
    if user.is_admin() || projects::member_of_dataset(&state.db, id, user.id).await? {
        Ok(d)
    } else {
        Err(ApiError::forbidden())
    }
}

/// `GET /api/v1/datasets/{id}`.
pub async fn get_dataset(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<DatasetInfo>> {
    Ok(Json(datasets::info(
        &visible_dataset(&state, &user, id).await?,
    )))
}

/// `DELETE /api/v1/datasets/{id}` (admin); its projects, queries and labels go with it.
pub async fn delete_dataset(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<StatusCode> {
    datasets::delete(&state.db, id).await?;
    Ok(StatusCode::NO_CONTENT)
}

#[derive(Deserialize)]
pub struct SegmentParams {
    start: i64,
    length: i64,
}

/// `GET /api/v1/datasets/{id}/segments?start=S&length=H`: step data; rewards for admins only.
pub async fn get_segment(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<SegmentParams>,
) -> ApiResult<Json<SegmentData>> {
    if !(1..=MAX_SEGMENT_STEPS).contains(&params.length) {
        return Err(ApiError::Unprocessable(format!(
            "length must be between 1 and {MAX_SEGMENT_STEPS}"
        )));
    }
    let d = visible_dataset(&state, &user, id).await?;
    let steps = datasets::read_steps(&state.db, &d, params.start, params.length)
        .await
        .map_err(|e| match e {
            StoreError::Invalid(m) => ApiError::Unprocessable(m),
            other => other.into(),
        })?;
    let proposals = proposals::for_segment(&state.db, &d, params.start, params.length).await?;
    Ok(Json(segment_data(
        &d,
        params.start,
        params.length as i32,
        &steps,
        user.is_admin(),
        proposals,
    )))
}

/// `PUT /api/v1/datasets/{id}/proposals` (admin): proposal boxes per frame for the visual
/// widget, e.g. from an object detector. Replaces the proposals of the frames named; a frame
/// with an empty list loses its proposals. All or nothing: one bad box stores none.
pub async fn put_proposals(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(body): ApiJson<PutProposals>,
) -> ApiResult<Json<serde_json::Value>> {
    let d = datasets::by_id(&state.db, id).await?;
    let frames = proposals::put(&state.db, &d, body.proposals).await?;
    Ok(Json(serde_json::json!({ "frames": frames })))
}
