//! The OpenAPI document of the REST API, served at `GET /api/openapi.json` and printed by
//! `unirlhf openapi`.
//!
//! Paths, parameters, bodies and schemas come from the handlers' `#[utoipa::path]` attributes,
//! collected by the same route list that serves them ([`super::api_parts`]), so the document
//! cannot list a route that is not served or miss one that is. This module adds what belongs to
//! the API as a whole: info, tags, the two ways to authenticate, and the error answers that
//! every operation shares because they come from the extractors, not from the handler.

use crate::auth::SESSION_COOKIE;
use app::wire::{ErrorBody, RenderHint};
use utoipa::OpenApi as _;
use utoipa::openapi::path::Operation;
use utoipa::openapi::security::{ApiKey, ApiKeyValue, HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa::openapi::{ContentBuilder, OpenApi, Ref, ResponseBuilder};

/// Where [`super::router`] mounts the API. The document's paths carry it, so each path is the
/// URL to call (relative to the server).
pub const API_PREFIX: &str = "/api/v1";

/// Names of the security schemes, as the handlers' `security(...)` attributes spell them.
pub const BEARER: &str = "bearer";
pub const SESSION: &str = "session";

#[derive(utoipa::OpenApi)]
#[openapi(
    info(
        title = "unirlhf REST API",
        description = "The annotation platform's REST API: datasets, projects, the annotators' \
            queue, labels and their export, crowd quality, and reward models. The browser app \
            uses the same API.\n\n\
            Authenticate with an API token (`Authorization: Bearer urlhf_...`, from \
            `POST /api/v1/tokens`) or with the session cookie that `POST /api/v1/auth/login` \
            sets. Every error answers `{\"error\": \"...\"}`. Timestamps are RFC 3339 (UTC)."
    ),
    tags(
        (name = "auth", description = "Logging in and out, the caller, API tokens"),
        (name = "users", description = "Accounts (admins only)"),
        (name = "datasets", description = "Offline RL datasets: upload, step data, proposal boxes"),
        (name = "projects", description = "Annotation projects and their members"),
        (name = "queries", description = "The annotator's queue: next query, segments, skip"),
        (name = "labels", description = "Submitting, listing, exporting and importing labels"),
        (name = "crowd", description = "Quality control: gold, expert examples, agreement, people, progress"),
        (name = "reward-models", description = "Training reward models on a project's labels, and using them"),
        (name = "policies", description = "Offline RL on a dataset's transitions with its own or a reward model's rewards, scored in an environment"),
        (name = "online", description = "Online runs: a training RL agent pushes segments, annotators label them, the server retrains"),
    ),
    components(schemas(ErrorBody, DatasetUpload))
)]
struct ApiDoc;

/// The multipart form of `POST /api/v1/datasets` (documentation only: the handler reads the
/// fields one by one so that the file streams to disk).
#[derive(utoipa::ToSchema)]
#[allow(dead_code)]
pub struct DatasetUpload {
    /// The dataset: HDF5 in the D4RL layout, a Minari `main_data.hdf5`, or NPZ.
    #[schema(value_type = String, format = Binary, content_media_type = "application/octet-stream")]
    file: Vec<u8>,
    /// Defaults to the file's name; unique.
    name: Option<String>,
    /// E.g. `mujoco`, `antmaze`, `atari`.
    domain: Option<String>,
    /// E.g. `hopper-medium-v2`.
    env: Option<String>,
    /// `auto` (default), `nhwc`, `nchw` or `stack`: how uint8 image observations with a channel
    /// axis are laid out; `auto` refuses to guess when both the second and the last axis could
    /// be channels (1, 3 or 4 entries), and stores channels-first frame stacks (D4RL-Atari's
    /// `[N, 4, 84, 84]`) once.
    image_layout: Option<String>,
    /// Rendered frames for annotators beside vector observations: an NPZ or HDF5 file whose
    /// `frames` array is uint8 `[N, H, W, C]`, one per step.
    #[schema(value_type = Option<String>, format = Binary, content_media_type = "application/octet-stream")]
    frames: Option<Vec<u8>>,
    /// How the player draws a step, as JSON; guessed from the data when absent.
    #[schema(value_type = Option<String>, content_media_type = "application/json")]
    render: Option<RenderHint>,
}

/// Answer of the endpoints that replace or add a set of items: how many are stored.
#[derive(Debug, serde::Serialize, serde::Deserialize, utoipa::ToSchema)]
pub struct Stored {
    pub stored: usize,
}

/// Answer of `PUT /api/v1/datasets/{id}/proposals`: frames whose proposals were replaced.
#[derive(Debug, serde::Serialize, serde::Deserialize, utoipa::ToSchema)]
pub struct FramesStored {
    pub frames: usize,
}

/// The full document, from the API's own part (paths relative to [`API_PREFIX`]).
pub fn document(api: OpenApi) -> OpenApi {
    let mut doc = ApiDoc::openapi().nest(API_PREFIX, api);
    let components = doc.components.get_or_insert_with(Default::default);
    components.add_security_scheme(
        BEARER,
        SecurityScheme::Http(
            HttpBuilder::new()
                .scheme(HttpAuthScheme::Bearer)
                .description(Some(
                    "An API token (`urlhf_...`) from `POST /api/v1/tokens`. When an \
                     `Authorization` header is present it alone counts: a bad token is 401 \
                     even with a valid session cookie.",
                ))
                .build(),
        ),
    );
    components.add_security_scheme(
        SESSION,
        SecurityScheme::ApiKey(ApiKey::Cookie(ApiKeyValue::with_description(
            SESSION_COOKIE,
            "The session cookie set by `POST /api/v1/auth/login` (HttpOnly).",
        ))),
    );
    for item in doc.paths.paths.values_mut() {
        for op in [
            &mut item.get,
            &mut item.put,
            &mut item.post,
            &mut item.delete,
            &mut item.patch,
        ]
        .into_iter()
        .flatten()
        {
            add_shared_errors(op);
        }
    }
    doc
}

/// The errors that come from the extractors and the error type rather than from the handler:
/// stated once here instead of on every handler. A handler's own entry for a status wins.
fn add_shared_errors(op: &mut Operation) {
    let secured = op.security.as_ref().is_some_and(|s| !s.is_empty());
    let has_params = op.parameters.as_ref().is_some_and(|p| !p.is_empty());
    let json_body = op
        .request_body
        .as_ref()
        .is_some_and(|b| b.content.contains_key("application/json"));
    let mut shared: Vec<(&str, String)> = vec![(
        "500",
        "Internal error (logged; the message is opaque)".into(),
    )];
    if secured {
        shared.push((
            "401",
            "Not logged in: no or an unknown token or session".into(),
        ));
        shared.push(("403", "The account is deactivated".into()));
    }
    if has_params || json_body {
        shared.push((
            "400",
            "Malformed request: a path or query parameter does not parse, or the body is not JSON"
                .into(),
        ));
    }
    if json_body {
        shared.push((
            "422",
            "The body does not match the schema, or a value is out of range".into(),
        ));
        shared.push((
            "413",
            format!(
                "The body is larger than the server accepts ({} MiB)",
                super::JSON_BODY_LIMIT >> 20
            ),
        ));
    }
    for (status, description) in shared {
        op.responses
            .responses
            .entry(status.to_owned())
            .or_insert_with(|| error_response(&description).into());
    }
}

fn error_response(description: &str) -> utoipa::openapi::Response {
    ResponseBuilder::new()
        .description(description)
        .content(
            "application/json",
            ContentBuilder::new()
                .schema(Some(Ref::from_schema_name("ErrorBody")))
                .build(),
        )
        .build()
}

/// The document as served, pretty-printed.
pub fn to_json(doc: &OpenApi) -> String {
    // Serializing the document's own types cannot fail (string keys, no non-finite floats).
    doc.to_pretty_json().unwrap_or_else(|e| {
        tracing::error!(error = %e, "cannot serialize the OpenAPI document");
        String::from("{}")
    })
}
