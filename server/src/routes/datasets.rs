//! Datasets: upload (multipart), list, metadata, delete, raw segment data, proposal boxes.

use super::openapi::FramesStored;
use super::{ApiJson, ApiPath, ApiQuery};
use crate::auth::{Admin, CurrentUser};
use crate::dataset::import::{ImportFileError, ImportRequest, import_file};
use crate::dataset::segment::segment_data;
use crate::dataset::source::ImageLayout;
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
/// Most step data one segment answer may carry (before base64).
pub const MAX_SEGMENT_BYTES: usize = 32 << 20;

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
#[utoipa::path(
    get,
    path = "/datasets",
    tag = "datasets",
    summary = "List the datasets",
    description = "Admin only.",
    responses(
        (status = 200, description = "Every dataset", body = [DatasetInfo]),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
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

/// `POST /api/v1/datasets` (admin), multipart: `file` (HDF5, Minari or NPZ), `name`, optional
/// `domain`, `env`, `image_layout`, `render` (JSON render hint). The file is streamed to a temporary file, not held in memory.
#[utoipa::path(
    post,
    path = "/datasets",
    tag = "datasets",
    summary = "Upload a dataset",
    description = "Admin only. An HDF5 file in the D4RL layout (`observations`, `actions`, \
        `rewards`, `terminals`, `timeouts`, optional `infos/qpos`, image observations NHWC or \
        NCHW), a Minari dataset's `main_data.hdf5` (`episode_{i}` groups; dict observations \
        flattened, their key paths in `obs_keys`), or an NPZ with the D4RL arrays, as a multipart form; the file streams to disk, and the \
        upload limit (2 GiB by default) is far above the 4 MiB of JSON bodies.",
    request_body(content = inline(super::openapi::DatasetUpload), content_type = "multipart/form-data"),
    responses(
        (status = 201, description = "The imported dataset", body = DatasetInfo),
        (status = 400, description = "Not a multipart form, an unknown field, or no `file`", body = app::wire::ErrorBody),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 409, description = "A dataset of this name exists", body = app::wire::ErrorBody),
        (status = 413, description = "The upload is larger than the server accepts", body = app::wire::ErrorBody),
        (status = 422, description = "The file cannot be read as a dataset, or a bad `render` hint", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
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
    let mut frames: Option<tempfile::NamedTempFile> = None;
    let mut frames_name = String::from("frames");
    let (mut name, mut domain, mut env, mut render) = (None, None, None, None);
    let mut image_layout = ImageLayout::Auto;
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
            "frames" => {
                frames_name = field.file_name().unwrap_or("frames").to_owned();
                let mut tmp = tempfile::NamedTempFile::new().map_err(ApiError::internal)?;
                while let Some(chunk) = field.chunk().await.map_err(bad)? {
                    tmp.write_all(&chunk).map_err(ApiError::internal)?;
                }
                tmp.flush().map_err(ApiError::internal)?;
                frames = Some(tmp);
            }
            "name" => name = Some(field.text().await.map_err(bad)?),
            "domain" => domain = Some(field.text().await.map_err(bad)?),
            "env" => env = Some(field.text().await.map_err(bad)?),
            "image_layout" => {
                let text = field.text().await.map_err(bad)?;
                image_layout = ImageLayout::parse(text.trim()).ok_or_else(|| {
                    ApiError::Unprocessable(format!(
                        "image_layout `{text}`: use auto, nhwc or nchw"
                    ))
                })?;
            }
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
            source: file_name.clone(),
            render,
            reader: state.settings.dataset_reader.clone(),
            limits: state.settings.dataset_limits,
            image_layout,
            frames: frames.as_ref().map(|f| f.path().to_owned()),
        },
    )
    .await
    .map_err(|e| match e {
        // The reader names the upload's temporary file; the uploader knows its own name.
        ImportFileError::Read(e) => {
            let mut m = e
                .to_string()
                .replacen(&tmp.path().display().to_string(), &file_name, 1);
            if let Some(f) = &frames {
                m = m.replacen(&f.path().display().to_string(), &frames_name, 1);
            }
            ApiError::Unprocessable(m)
        }
        e => e.into(),
    })?;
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
#[utoipa::path(
    get,
    path = "/datasets/{id}",
    tag = "datasets",
    summary = "A dataset's metadata",
    description = "Admins, and members of a project on this dataset.",
    params(("id" = i32, Path, description = "Dataset id")),
    responses(
        (status = 200, description = "The dataset", body = DatasetInfo),
        (status = 403, description = "Not a member of a project on this dataset", body = app::wire::ErrorBody),
        (status = 404, description = "No such dataset", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_dataset(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<DatasetInfo>> {
    Ok(Json(datasets::info(
        &visible_dataset(&state, &user, id).await?,
    )))
}

#[derive(Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DeleteParams {
    /// Also when labels would go with it (else that is a 409).
    #[serde(default)]
    force: bool,
}

/// `DELETE /api/v1/datasets/{id}[?force=true]` (admin); its projects, queries and labels go
/// with it, labels only when forced.
#[utoipa::path(
    delete,
    path = "/datasets/{id}",
    tag = "datasets",
    summary = "Delete a dataset",
    description = "Admin only. Its projects, queries, labels and reward models go with it. \
        When any project on it has labels, the request is a 409 saying how many labels and \
        projects would go, unless it has `?force=true`.",
    params(("id" = i32, Path, description = "Dataset id"), DeleteParams),
    responses(
        (status = 204, description = "Deleted"),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such dataset", body = app::wire::ErrorBody),
        (status = 409, description = "It has labels and `force` is not set (nothing deleted)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn delete_dataset(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<DeleteParams>,
) -> ApiResult<StatusCode> {
    datasets::delete(&state.db, id, params.force).await?;
    Ok(StatusCode::NO_CONTENT)
}

#[derive(Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct SegmentParams {
    /// First global step (flat dataset order, from 0).
    start: i64,
    /// Steps to read, 1 to 10000.
    length: i64,
}

/// `GET /api/v1/datasets/{id}/segments?start=S&length=H`: step data; rewards for admins only.
#[utoipa::path(
    get,
    path = "/datasets/{id}/segments",
    tag = "datasets",
    summary = "Step data of a segment",
    description = "Admin only (annotators read the segments of the queries handed to them, \
        `GET /queries/{id}/segments`). `length` steps from global step `start` (flat dataset \
        order, at most 10000, and at most 32 MiB of step data). Arrays are little-endian base64 \
        (`encoding`).",
    params(("id" = i32, Path, description = "Dataset id"), SegmentParams),
    responses(
        (status = 200, description = "The segment", body = SegmentData),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such dataset", body = app::wire::ErrorBody),
        (status = 422, description = "`length` out of range or over the byte cap, or the segment leaves the dataset", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_segment(
    State(state): State<AppState>,
    Admin(user): Admin,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<SegmentParams>,
) -> ApiResult<Json<SegmentData>> {
    if !(1..=MAX_SEGMENT_STEPS).contains(&params.length) {
        return Err(ApiError::Unprocessable(format!(
            "length must be between 1 and {MAX_SEGMENT_STEPS}"
        )));
    }
    let d = datasets::by_id(&state.db, id).await?;
    // Image steps are large: bound what one answer may hold before reading any of it.
    let bytes = datasets::layout(&d)
        .bytes_per_step()
        .saturating_mul(params.length as usize);
    if bytes > MAX_SEGMENT_BYTES {
        return Err(ApiError::Unprocessable(format!(
            "{} steps of this dataset are {} MiB, more than one answer may hold ({} MiB): ask \
             for at most {} steps",
            params.length,
            bytes >> 20,
            MAX_SEGMENT_BYTES >> 20,
            MAX_SEGMENT_BYTES / datasets::layout(&d).bytes_per_step().max(1)
        )));
    }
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
#[utoipa::path(
    put,
    path = "/datasets/{id}/proposals",
    tag = "datasets",
    summary = "Replace proposal boxes of frames",
    description = "Admin only. Proposal boxes per frame for the visual widget (e.g. from an \
        object detector). Replaces the proposals of the frames named; an empty list removes a \
        frame's. All or nothing.",
    params(("id" = i32, Path, description = "Dataset id")),
    request_body = PutProposals,
    responses(
        (status = 200, description = "Frames updated", body = super::openapi::FramesStored),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such dataset", body = app::wire::ErrorBody),
        (status = 422, description = "A box or step is invalid for this dataset (nothing stored)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn put_proposals(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(body): ApiJson<PutProposals>,
) -> ApiResult<Json<FramesStored>> {
    let d = datasets::by_id(&state.db, id).await?;
    let frames = proposals::put(&state.db, &d, body.proposals).await?;
    Ok(Json(FramesStored { frames }))
}
