//! Labels: submit, withdraw, list, export, import.

use super::openapi::Stored;
use super::projects::accessible;
use super::queries::{caller_in_context, wire_id};
use super::{ApiJson, ApiPath, ApiQuery};
use crate::auth::{Admin, Caller, CurrentUser};
use crate::error::{ApiError, ApiResult};
use crate::export::{aggregated, clean_offline, jsonl};
use crate::imports::{self, ImportFormat};
use crate::state::AppState;
use crate::store::entities::project;
use crate::store::labels::{IdempotencyKey, ImportSummary};
use crate::store::{datasets, examples, gold, labels, online, projects, queries, rounds};
use crate::{crowd, feedback};
use app::wire::{
    Agreement, ExpertExample, FeedbackType, GoldItem, LabelInfo, LabelRequest, PutExamples,
    PutGold, QualityReport,
};
use axum::Json;
use axum::body::Bytes;
use axum::extract::State;
use axum::http::header::{CONTENT_DISPOSITION, CONTENT_TYPE};
use axum::http::{HeaderMap, HeaderName, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;

/// `POST /api/v1/queries/{id}/labels`: the key may come as `idempotency_key` in the body or as
/// an `Idempotency-Key` header. 201 when stored now, 200 when it answers a retry.
#[utoipa::path(
    post,
    path = "/queries/{id}/labels",
    tag = "labels",
    summary = "Submit a label",
    description = "Members of the query's project and admins, for a query `next` handed to \
        them (leased now, or within one more lease period after the lease ran out). `label` is \
        the project's feedback type's encoding (comparative: `[1,0]` left better, `[0,1]` right \
        better, `[0.5,0.5]` equal). Idempotent with a key (`idempotency_key` in the body or an \
        `Idempotency-Key` header): a retry answers 200 with the stored label.",
    params(("id" = i32, Path, description = "Query id"),
        ("Idempotency-Key" = Option<String>, Header, description = "Alternative to `idempotency_key` in the body")),
    request_body = LabelRequest,
    responses(
        (status = 201, description = "Stored now", body = LabelInfo),
        (status = 200, description = "A retry of a stored submission", body = LabelInfo),
        (status = 403, description = "Not a member of the query's project, the query was never handed to the caller, or the caller is paused or flagged by the gold filter", body = app::wire::ErrorBody),
        (status = 404, description = "No such query", body = app::wire::ErrorBody),
        (status = 409, description = "Already labelled by the caller (differently), the key was used for another query, the query has all its labels, the caller skipped it, or their lease ran out long ago", body = app::wire::ErrorBody),
        (status = 422, description = "The label does not fit the feedback type or settings, or a bad key", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn create_label(
    State(state): State<AppState>,
    caller: Caller,
    ApiPath(id): ApiPath<i32>,
    headers: HeaderMap,
    ApiJson(req): ApiJson<LabelRequest>,
) -> ApiResult<(StatusCode, Json<LabelInfo>)> {
    let (
        user,
        queries::InContext {
            query: q,
            project: p,
            dataset: d,
            ..
        },
    ) = caller_in_context(&state, &caller, id).await?;
    let config = projects::feedback_config(&p);
    let ctx = feedback::LabelContext::for_query(&config, &q, &d);
    let value = feedback::normalize(projects::feedback_type(&p), &ctx, &req.label)
        .map_err(ApiError::Unprocessable)?;
    let key = req
        .idempotency_key
        .or_else(|| {
            headers
                .get("idempotency-key")
                .and_then(|v| v.to_str().ok())
                .map(str::to_owned)
        })
        .map(|k| IdempotencyKey::parse(&k))
        .transpose()
        .map_err(ApiError::Unprocessable)?;
    let labels::Submitted {
        label,
        created,
        reopened,
    } = {
        let _guard = state.lock_hot_writes().await;
        labels::submit(&state.hot, &p, &q, user.id, &value, key.as_ref()).await?
    };
    if reopened {
        state.reset_open_from(Some(p.id));
    }
    if created {
        state.metrics.labels_stored.inc();
        start_round(&state, &p, user.id).await;
    }
    let status = if created {
        StatusCode::CREATED
    } else {
        StatusCode::OK
    };
    let info = LabelInfo {
        query_id: wire_id(&state, &user, label.query_id),
        ..labels::info(&label, &user.name, created)
    };
    Ok((status, Json(info)))
}

/// A label that completes an active project's queries starts its next round. The label
/// stands whatever becomes of the round (a failed start is retried by the next request).
pub async fn start_round(state: &AppState, p: &project::Model, user_id: i32) {
    let started = if rounds::of(p).is_some() {
        rounds::maybe_start(&state.db, p.id, user_id).await
    } else if online::settings(p).is_some() {
        online::maybe_retrain(&state.db, p.id, user_id).await
    } else {
        return;
    };
    match started {
        Ok(Some(_)) => state.training.notify_one(),
        Ok(None) => {}
        Err(e) => tracing::warn!(project = p.id, error = %e, "could not start an active round"),
    }
}

/// `DELETE /api/v1/labels/{id}`: the annotator withdraws their own recent label (the undo of an
/// answer that was submitted at once); the query is theirs to answer again.
#[utoipa::path(
    delete,
    path = "/labels/{id}",
    tag = "labels",
    summary = "Withdraw one's own label",
    description = "The label's annotator, within 10 minutes of giving it; the query is theirs to \
        answer again.",
    params(("id" = i32, Path, description = "Label id")),
    responses(
        (status = 204, description = "Withdrawn"),
        (status = 403, description = "No longer on the label's project", body = app::wire::ErrorBody),
        (status = 404, description = "The caller has no such label", body = app::wire::ErrorBody),
        (status = 409, description = "More than 10 minutes old", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn delete_label(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<StatusCode> {
    let lease_ms = state.settings.lease_ttl.as_millis() as i64;
    // Someone taken off the project since keeps no hold on its labels.
    let project_id = labels::project_of_own(&state.db, id, user.id).await?;
    super::projects::accessible(&state, &user, project_id).await?;
    let _guard = state.lock_hot_writes().await;
    labels::withdraw(&state.db, id, user.id, lease_ms).await?;
    // The query is open again, wherever it lies.
    state.reset_open_from(None);
    Ok(StatusCode::NO_CONTENT)
}

/// `PUT /api/v1/projects/{id}/gold` (admin): expert answers for gold queries (a `null` label
/// takes a query out of the gold set). Validated like labels; all or nothing.
#[utoipa::path(
    put,
    path = "/projects/{id}/gold",
    tag = "crowd",
    summary = "Set expert answers of gold queries",
    description = "Admin only. Validated like labels; a `null` label takes a query out of the \
        gold set. All or nothing.",
    params(("id" = i32, Path, description = "Project id")),
    request_body = PutGold,
    responses(
        (status = 200, description = "Gold answers stored", body = super::openapi::Stored),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
        (status = 422, description = "A query is not in the project or a label is invalid (nothing stored)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn put_gold(
    State(state): State<AppState>,
    admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(body): ApiJson<PutGold>,
) -> ApiResult<Json<Stored>> {
    let p = projects::by_id(&state.db, id).await?;
    let stored = gold::put(&state.db, &p, body.gold, admin.0.id).await?;
    // A query leaving the gold set or the examples is an ordinary one again.
    state.reset_open_from(Some(p.id));
    Ok(Json(Stored { stored }))
}

/// `POST /api/v1/projects/{id}/gold/import` (admin): the same as JSONL, one
/// `{"query_id": …, "label": …}` per line (a label export with `query` works too).
#[utoipa::path(
    post,
    path = "/projects/{id}/gold/import",
    tag = "crowd",
    summary = "Import gold answers as JSONL",
    description = "Admin only. One `{\"query_id\": ..., \"label\": ...}` per line (lines of a \
        label export, with `query`, work too). All or nothing.",
    params(("id" = i32, Path, description = "Project id")),
    request_body(content = String, content_type = "application/x-ndjson", description = "JSON Lines"),
    responses(
        (status = 200, description = "Gold answers stored", body = super::openapi::Stored),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
        (status = 422, description = "A line does not parse or is invalid (named in the message)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn import_gold(
    State(state): State<AppState>,
    admin: Admin,
    ApiPath(id): ApiPath<i32>,
    body: String,
) -> ApiResult<Json<Stored>> {
    let p = projects::by_id(&state.db, id).await?;
    let mut items = Vec::new();
    for (n, line) in body
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let v: serde_json::Value = serde_json::from_str(line)
            .map_err(|e| ApiError::Unprocessable(format!("line {}: {e}", n + 1)))?;
        let query_id = v
            .get("query_id")
            .or_else(|| v.get("query"))
            .and_then(serde_json::Value::as_i64)
            .and_then(|q| i32::try_from(q).ok())
            .ok_or_else(|| ApiError::Unprocessable(format!("line {}: needs query_id", n + 1)))?;
        let label = v
            .get("label")
            .cloned()
            .ok_or_else(|| ApiError::Unprocessable(format!("line {}: needs label", n + 1)))?;
        items.push(GoldItem { query_id, label });
    }
    let stored = gold::put(&state.db, &p, items, admin.0.id).await?;
    // A query leaving the gold set or the examples is an ordinary one again.
    state.reset_open_from(Some(p.id));
    Ok(Json(Stored { stored }))
}

/// `GET /api/v1/projects/{id}/gold` (admin): the gold set.
#[utoipa::path(
    get,
    path = "/projects/{id}/gold",
    tag = "crowd",
    summary = "The gold set",
    description = "Admin only.",
    params(("id" = i32, Path, description = "Project id")),
    responses(
        (status = 200, description = "Gold queries and their expert answers", body = [GoldItem]),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn list_gold(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<Vec<GoldItem>>> {
    let p = projects::by_id(&state.db, id).await?;
    let answers = gold::answers(&state.db, p.id).await?;
    let mut items: Vec<GoldItem> = answers
        .into_iter()
        .map(|(query_id, label)| GoldItem { query_id, label })
        .collect();
    items.sort_by_key(|g| g.query_id);
    Ok(Json(items))
}

/// `PUT /api/v1/projects/{id}/examples` (admin): the expert examples annotators see with the
/// instructions (replaces the list; examples never come up as queries to label).
#[utoipa::path(
    put,
    path = "/projects/{id}/examples",
    tag = "crowd",
    summary = "Replace the expert examples",
    description = "Admin only. The examples annotators see with the instructions, in order; they \
        never come up as queries to label.",
    params(("id" = i32, Path, description = "Project id")),
    request_body = PutExamples,
    responses(
        (status = 200, description = "Examples stored", body = super::openapi::Stored),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
        (status = 422, description = "A query is not in the project, is listed twice, or a label is invalid", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn put_examples(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(body): ApiJson<PutExamples>,
) -> ApiResult<Json<Stored>> {
    let p = projects::by_id(&state.db, id).await?;
    let stored = examples::put(&state.db, &p, body.examples).await?;
    // A query leaving the gold set or the examples is an ordinary one again.
    state.reset_open_from(Some(p.id));
    Ok(Json(Stored { stored }))
}

/// `POST /api/v1/projects/{id}/examples` (admin): one more expert example (or a new answer and
/// analysis for a query that is one already).
#[utoipa::path(
    post,
    path = "/projects/{id}/examples",
    tag = "crowd",
    summary = "Add an expert example",
    description = "Admin only. Or a new answer and analysis for a query that is one already.",
    params(("id" = i32, Path, description = "Project id")),
    request_body = app::wire::ExampleItem,
    responses(
        (status = 201, description = "Stored", body = super::openapi::Stored),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
        (status = 422, description = "The query is not in the project, or the label is invalid", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn add_example(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiJson(item): ApiJson<app::wire::ExampleItem>,
) -> ApiResult<(StatusCode, Json<Stored>)> {
    let p = projects::by_id(&state.db, id).await?;
    let stored = examples::add(&state.db, &p, item).await?;
    // A query leaving the gold set or the examples is an ordinary one again.
    state.reset_open_from(Some(p.id));
    Ok((StatusCode::CREATED, Json(Stored { stored })))
}

/// `GET /api/v1/projects/{id}/examples` (admin, members).
#[utoipa::path(
    get,
    path = "/projects/{id}/examples",
    tag = "crowd",
    summary = "The expert examples",
    description = "Project members and admins.",
    params(("id" = i32, Path, description = "Project id")),
    responses(
        (status = 200, description = "The examples, in order", body = [ExpertExample]),
        (status = 403, description = "Not a member of this project", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn list_examples(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<Vec<ExpertExample>>> {
    let p = accessible(&state, &user, id).await?;
    let mut list = examples::list(&state.db, &p).await?;
    for e in &mut list {
        e.query.id = wire_id(&state, &user, e.query.id);
    }
    Ok(Json(list))
}

/// `GET /api/v1/projects/{id}/quality` (admin): each annotator's accuracy on gold against the
/// threshold, who is flagged or paused, and gold accuracy of all answers vs. the kept ones.
#[utoipa::path(
    get,
    path = "/projects/{id}/quality",
    tag = "crowd",
    summary = "Annotators against the gold set",
    description = "Admin only. Each annotator's accuracy on gold against the threshold, who is \
        flagged or paused, and the gold accuracy of all answers vs. the kept ones.",
    params(("id" = i32, Path, description = "Project id")),
    responses(
        (status = 200, description = "The report", body = QualityReport),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_quality(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<QualityReport>> {
    let p = projects::by_id(&state.db, id).await?;
    Ok(Json(gold::report(&state.db, &p).await?))
}

/// `GET /api/v1/projects/{id}/agreement` (admin): inter-annotator agreement on the project's
/// labels — percent agreement, Fleiss' kappa, Krippendorff's alpha, Cohen's kappa per pair,
/// and per annotator their agreement with the others' majority and a Dawid–Skene accuracy.
#[utoipa::path(
    get,
    path = "/projects/{id}/agreement",
    tag = "crowd",
    summary = "Inter-annotator agreement",
    description = "Admin only. Percent agreement, Fleiss' kappa, Krippendorff's alpha, Cohen's \
        kappa per pair, and per annotator the agreement with the others' majority and a \
        Dawid-Skene accuracy.",
    params(("id" = i32, Path, description = "Project id")),
    responses(
        (status = 200, description = "The agreement", body = Agreement),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn get_agreement(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<Agreement>> {
    let p = projects::by_id(&state.db, id).await?;
    let kind = projects::feedback_type(&p);
    let names = match kind {
        FeedbackType::Evaluative => projects::feedback_config(&p).rating_levels,
        _ => crowd::COMPARATIVE_CATEGORIES.map(String::from).to_vec(),
    };
    let rows = labels::rows(&state.db, p.id, None).await?;
    let labels: Vec<(i32, String, serde_json::Value)> = rows
        .into_iter()
        .map(|r| {
            let v = serde_json::from_str(&r.label.value).unwrap_or(serde_json::Value::Null);
            (r.query.id, r.annotator, v)
        })
        .collect();
    // Dawid–Skene is a few dense passes over every answer: off the async executor.
    let summary = tokio::task::spawn_blocking(move || crowd::summarize(kind, names, &labels))
        .await
        .map_err(|e| ApiError::Internal(e.into()))?;
    Ok(Json(summary))
}

/// `GET /api/v1/projects/{id}/labels`: admins see all, annotators their own.
#[utoipa::path(
    get,
    path = "/projects/{id}/labels",
    tag = "labels",
    summary = "A project's labels",
    description = "Project members and admins: admins see every label, annotators their own.",
    params(("id" = i32, Path, description = "Project id")),
    responses(
        (status = 200, description = "The labels", body = [LabelInfo]),
        (status = 403, description = "Not a member of this project", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn list_labels(
    State(state): State<AppState>,
    user: CurrentUser,
    ApiPath(id): ApiPath<i32>,
) -> ApiResult<Json<Vec<LabelInfo>>> {
    let p = accessible(&state, &user, id).await?;
    let only = (!user.is_admin()).then_some(user.id);
    let rows = labels::rows(&state.db, p.id, only).await?;
    Ok(Json(
        rows.iter()
            .map(|r| LabelInfo {
                query_id: wire_id(&state, &user, r.label.query_id),
                ..labels::info(&r.label, &r.annotator, false)
            })
            .collect(),
    ))
}

#[derive(Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ExportParams {
    /// `jsonl` (default), `clean-offline-rlhf` or `voc`.
    #[serde(default = "jsonl_format")]
    format: String,
    /// Also the labels of annotators flagged by the gold filter.
    #[serde(default)]
    include_flagged: bool,
    /// `majority` or `dawid-skene`: one line per query instead of one per label (JSONL).
    #[serde(default)]
    aggregate: Option<String>,
}

/// How many labels a Clean-Offline-RLHF export left out ([`clean_offline::Export::left_out`]).
pub const LEFT_OUT_HEADER: &str = "x-unirlhf-left-out";

fn jsonl_format() -> String {
    "jsonl".into()
}

/// `GET /api/v1/projects/{id}/export?format=jsonl|clean-offline-rlhf|voc` (admin).
#[utoipa::path(
    get,
    path = "/projects/{id}/export",
    tag = "labels",
    summary = "Export the labels",
    description = "Admin only. `jsonl` (default): one JSON line per label (with `aggregate`, one \
        per query); `clean-offline-rlhf`: a zip of Clean-Offline-RLHF pickles (comparative \
        projects); `voc`: a PASCAL VOC zip (visual projects). Labels of annotators flagged by \
        the gold filter are left out unless `include_flagged=true`.",
    params(("id" = i32, Path, description = "Project id"), ExportParams),
    responses(
        (status = 200, description = "The export, as an attachment",
            headers(("content-disposition" = String, description = "`attachment; filename=...`"),
                ("x-unirlhf-left-out" = String, description = "`clean-offline-rlhf`: labels left out because a segment holds a step D4RL's `qlearning_dataset` drops (a timeout or the last step)")),
            content((String = "application/x-ndjson"), ("application/zip"))),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
        (status = 422, description = "Unknown format or aggregation, or a format the feedback type has no use for", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn export_labels(
    State(state): State<AppState>,
    _admin: Admin,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<ExportParams>,
) -> ApiResult<Response> {
    let p = projects::by_id(&state.db, id).await?;
    // Flagged annotators' labels stay in the store but leave exports unless asked for.
    let rows = if params.include_flagged {
        labels::rows(&state.db, p.id, None).await?
    } else {
        gold::usable_rows(&state.db, &p).await?
    };
    match params.format.as_str() {
        "jsonl" => {
            let body = match &params.aggregate {
                None => jsonl::write(&rows),
                Some(m) => {
                    let method = aggregated::Method::parse(m).map_err(ApiError::Unprocessable)?;
                    let kind = projects::feedback_type(&p);
                    let k = match kind {
                        FeedbackType::Evaluative => {
                            projects::feedback_config(&p).rating_levels.len()
                        }
                        _ => 3,
                    };
                    aggregated::write(kind, k, method, &rows).map_err(ApiError::Unprocessable)?
                }
            };
            let disposition = format!("attachment; filename=\"project_{}_labels.jsonl\"", p.id);
            Ok((
                [
                    (CONTENT_TYPE, "application/x-ndjson".to_owned()),
                    (CONTENT_DISPOSITION, disposition),
                ],
                body,
            )
                .into_response())
        }
        "clean-offline-rlhf" => {
            if p.feedback_type != FeedbackType::Comparative.as_str() {
                return Err(ApiError::Unprocessable(
                    "this format holds comparative labels only".into(),
                ));
            }
            let d = datasets::by_id(&state.db, p.dataset_id).await?;
            let index = datasets::qindex(&state.db, &d).await?;
            let export =
                clean_offline::write_zip(&rows, &d.domain, &d.env, p.segment_length, p.id, &index)
                    .map_err(ApiError::Internal)?;
            let disposition = format!(
                "attachment; filename=\"project_{}_clean_offline_rlhf.zip\"",
                p.id
            );
            Ok((
                [
                    (CONTENT_TYPE, "application/zip".to_owned()),
                    (CONTENT_DISPOSITION, disposition),
                    (
                        HeaderName::from_static(LEFT_OUT_HEADER),
                        export.left_out.to_string(),
                    ),
                ],
                export.zip,
            )
                .into_response())
        }
        "voc" => {
            if projects::feedback_type(&p) != FeedbackType::Visual {
                return Err(ApiError::Unprocessable(
                    "PASCAL VOC holds visual feedback (boxes) only".into(),
                ));
            }
            let d = datasets::by_id(&state.db, p.dataset_id).await?;
            let zip = voc_zip(&state, &p, &d, &rows).await?;
            let disposition = format!("attachment; filename=\"project_{}_voc.zip\"", p.id);
            Ok((
                [
                    (CONTENT_TYPE, "application/zip".to_owned()),
                    (CONTENT_DISPOSITION, disposition),
                ],
                zip,
            )
                .into_response())
        }
        other => Err(ApiError::Unprocessable(format!(
            "unknown export format `{other}` (jsonl, clean-offline-rlhf or voc)"
        ))),
    }
}

/// The VOC zip of a visual project: every labelled frame with the boxes on it.
async fn voc_zip(
    state: &AppState,
    p: &crate::store::entities::project::Model,
    d: &crate::store::entities::dataset::Model,
    rows: &[labels::LabelRow],
) -> ApiResult<Vec<u8>> {
    let shape: Vec<u32> = d
        .frame_shape
        .as_deref()
        .and_then(|s| serde_json::from_str(s).ok())
        .unwrap_or_default();
    let [h, w, c] = shape[..] else {
        return Err(ApiError::Unprocessable(
            "the dataset has no image frames".into(),
        ));
    };
    let mut labelled = Vec::with_capacity(rows.len());
    for r in rows {
        let value: serde_json::Value =
            serde_json::from_str(&r.label.value).map_err(ApiError::internal)?;
        let boxes = value
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(feedback::VisualBox::from_json)
                    .collect()
            })
            .unwrap_or_default();
        labelled.push((r.query.start_0, boxes));
    }
    let frames = crate::export::voc::by_frame(labelled);
    let mut pixels = Vec::with_capacity(frames.len());
    for &step in frames.keys() {
        pixels.push(datasets::read_steps(&state.db, d, step, 1).await?.frames);
    }
    let images: Vec<_> = frames
        .into_iter()
        .zip(&pixels)
        .map(|((step, boxes), px)| crate::export::voc::VocImage {
            step,
            pixels: px,
            boxes,
        })
        .collect();
    let classes = projects::feedback_config(p).box_classes;
    crate::export::voc::write_zip(&images, (w, h, c), &classes, &d.name).map_err(ApiError::Internal)
}

/// `?format=` of a label import.
#[derive(Debug, Default, Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ImportParams {
    /// `jsonl` (the default) or `clean-offline-rlhf`.
    #[param(value_type = Option<String>)]
    #[serde(default)]
    pub format: ImportFormat,
}

/// `POST /api/v1/projects/{id}/labels/import` (admin): a JSONL body, or the zip of a
/// Clean-Offline-RLHF label set.
#[utoipa::path(
    post,
    path = "/projects/{id}/labels/import",
    tag = "labels",
    summary = "Import labels (JSONL or a Clean-Offline-RLHF label set)",
    description = "Admin only. `format=jsonl` (default): lines in the JSONL export's format, raw \
        step positions. `format=clean-offline-rlhf`: a zip holding `human_label*`, \
        `indices_1*` and `indices_2*` pickled numpy arrays (the released Uni-RLHF sets, or this \
        server's own export), whose starts are `qlearning_dataset` positions; where several \
        sets lie in the zip, the one whose file names give the dataset's env and the project's \
        segment length. Queries are matched by their segments or created, unknown annotators \
        are created (without a password). All or nothing; labels already present are counted \
        as duplicates.",
    params(("id" = i32, Path, description = "Project id"), ImportParams),
    request_body(content = String, content_type = "application/x-ndjson", description = "JSON Lines, or (clean-offline-rlhf) a zip"),
    responses(
        (status = 200, description = "What was imported", body = ImportSummary),
        (status = 400, description = "An unknown format", body = app::wire::ErrorBody),
        (status = 403, description = "Not an admin, or a deactivated account", body = app::wire::ErrorBody),
        (status = 404, description = "No such project", body = app::wire::ErrorBody),
        (status = 413, description = "The body is larger than 256 MiB", body = app::wire::ErrorBody),
        (status = 422, description = "A line, file or array entry does not parse or does not fit the project (named in the message)", body = app::wire::ErrorBody),
    ),
    security(("bearer" = []), ("session" = [])),
)]
pub async fn import_labels(
    State(state): State<AppState>,
    Admin(admin): Admin,
    ApiPath(id): ApiPath<i32>,
    ApiQuery(params): ApiQuery<ImportParams>,
    body: Bytes,
) -> ApiResult<Json<ImportSummary>> {
    let p = projects::by_id(&state.db, id).await?;
    let items = match params.format {
        ImportFormat::Jsonl => {
            let text = std::str::from_utf8(&body)
                .map_err(|_| ApiError::Unprocessable("the JSONL body is not UTF-8".into()))?;
            imports::validate_jsonl(&state.db, &p, text).await?
        }
        ImportFormat::CleanOfflineRlhf => {
            let entries =
                clean_offline::read::entries_from_zip(&body).map_err(ApiError::Unprocessable)?;
            imports::validate_clean_offline(&state.db, &p, entries).await?
        }
    };
    let guard = state.assign_lock.lock().await;
    let summary = labels::import(&state.db, &p, items, &admin.name).await?;
    drop(guard);
    // Imported labels count toward overlap: the cached open bound may have moved.
    state.reset_open_from(Some(p.id));
    Ok(Json(summary))
}
