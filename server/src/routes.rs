//! The HTTP surface: `/healthz`, the form login used by the pages, the REST API under
//! `/api/v1` with its OpenAPI document at `/api/openapi.json`, and the leptos pages with the
//! static site files.

mod auth;
mod csrf;
mod datasets;
mod extract;
mod health;
mod labels;
mod online;
mod openapi;
mod policies;
mod projects;
mod queries;
mod reward_models;
mod tokens;
mod users;

pub use extract::{ApiJson, ApiPath, ApiQuery};

use crate::error::ApiError;
use crate::state::AppState;
use app::{App, shell};
use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{HeaderValue, header};
use axum::routing::{get, post};
use leptos_axum::{LeptosRoutes, generate_route_list};
use tower_http::set_header::SetResponseHeaderLayer;
use tower_http::trace::TraceLayer;
use utoipa_axum::router::{OpenApiRouter, UtoipaMethodRouterExt};
use utoipa_axum::routes;

/// Labels and other JSON bodies are small; uploads get their own, larger limit.
const JSON_BODY_LIMIT: usize = 4 << 20;
/// Label imports (JSONL, or a label set's zip) are read whole: far above a released set
/// (about 50 KB) or 100k JSONL labels (about 20 MB), far below the dataset upload limit.
const IMPORT_BODY_LIMIT: usize = 256 << 20;

/// The REST API (paths relative to `/api/v1`) and the OpenAPI paths of the same handlers, from
/// one list: `routes!` both mounts a handler and adds its `#[utoipa::path]` to the document.
/// Add API routes here only that way (a plain `.route` would be served but undocumented); group
/// in one `routes!` only handlers of the same path.
fn api_parts(upload_limit: usize) -> (Router<AppState>, utoipa::openapi::OpenApi) {
    OpenApiRouter::new()
        .routes(routes!(auth::create_session))
        .routes(routes!(auth::delete_session))
        .routes(routes!(auth::get_me))
        .routes(routes!(auth::change_password))
        .routes(routes!(tokens::list_tokens, tokens::create_token))
        .routes(routes!(tokens::delete_token))
        .routes(routes!(users::list_users, users::create_user))
        .routes(routes!(users::patch_user))
        .routes(
            routes!(datasets::list_datasets, datasets::create_dataset)
                .layer(DefaultBodyLimit::max(upload_limit)),
        )
        .routes(routes!(datasets::get_dataset, datasets::delete_dataset))
        .routes(routes!(datasets::get_segment))
        .routes(routes!(datasets::put_proposals))
        .routes(routes!(projects::list_projects, projects::create_project))
        .routes(routes!(projects::get_project, projects::patch_project))
        .routes(routes!(projects::add_member))
        .routes(routes!(projects::delete_member))
        .routes(routes!(projects::list_people))
        .routes(routes!(projects::get_timeline))
        .routes(routes!(projects::add_candidates))
        .routes(routes!(queries::get_expert_queue))
        .routes(routes!(projects::render_markdown))
        .routes(routes!(queries::get_next_query))
        .routes(routes!(labels::list_labels))
        .routes(routes!(labels::get_agreement))
        .routes(routes!(labels::get_quality))
        .routes(routes!(labels::list_gold, labels::put_gold))
        .routes(routes!(labels::import_gold))
        .routes(routes!(
            labels::list_examples,
            labels::put_examples,
            labels::add_example
        ))
        .routes(routes!(labels::import_labels).layer(DefaultBodyLimit::max(IMPORT_BODY_LIMIT)))
        .routes(routes!(labels::export_labels))
        .routes(routes!(queries::get_query))
        .routes(routes!(queries::get_user_query))
        .routes(routes!(queries::get_query_segments))
        .routes(routes!(labels::create_label))
        .routes(routes!(labels::delete_label))
        .routes(routes!(queries::skip_query))
        .routes(routes!(
            reward_models::list_reward_models,
            reward_models::create_reward_model
        ))
        .routes(routes!(reward_models::get_reward_model))
        .routes(routes!(reward_models::cancel_reward_model))
        .routes(routes!(reward_models::get_artifact))
        .routes(routes!(reward_models::predict))
        .routes(routes!(reward_models::get_relabeled))
        .routes(routes!(
            policies::list_policy_runs,
            policies::create_policy_run
        ))
        .routes(routes!(policies::get_policy_run))
        .routes(routes!(policies::cancel_policy_run))
        .routes(routes!(policies::get_policy_artifact))
        .routes(routes!(online::create_online_run))
        .routes(routes!(online::get_online_run))
        .routes(routes!(online::push_segments))
        .routes(routes!(online::list_online_labels))
        .fallback(|| async { ApiError::NotFound("no such API route".into()) })
        .split_for_parts()
}

pub fn api_router(state: &AppState) -> Router<AppState> {
    api_parts(state.settings.max_upload_bytes)
        .0
        // A route layer runs after routing, so it sees the route template.
        .route_layer(axum::middleware::from_fn_with_state(
            state.clone(),
            crate::metrics::track,
        ))
}

/// The OpenAPI document of the REST API, as `GET /api/openapi.json` serves it.
pub fn api_document() -> utoipa::openapi::OpenApi {
    // The upload limit is a layer, not part of the document.
    openapi::document(api_parts(0).1)
}

/// [`api_document`] as JSON, pretty-printed.
pub fn api_document_json() -> String {
    openapi::to_json(&api_document())
}

pub fn router(state: AppState) -> Router {
    let leptos_options = state.leptos.clone();
    let routes = generate_route_list(App);
    let doc = axum::body::Bytes::from(api_document_json());
    Router::new()
        .route("/healthz", get(health::get_health))
        .route("/readyz", get(health::get_ready))
        .route("/metrics", get(health::get_metrics))
        .route("/auth/login", post(auth::post_login_form))
        .route("/auth/logout", post(auth::post_logout_form))
        // Public: it documents the API, it opens nothing.
        .route(
            "/api/openapi.json",
            get(move || {
                let doc = doc.clone();
                async move { ([(header::CONTENT_TYPE, "application/json")], doc) }
            }),
        )
        .nest(openapi::API_PREFIX, api_router(&state))
        .leptos_routes(&state, routes, {
            let options = leptos_options.clone();
            move || shell(options.clone())
        })
        .fallback(leptos_axum::file_and_error_handler::<AppState, _>(shell))
        .layer(DefaultBodyLimit::max(JSON_BODY_LIMIT))
        .layer(axum::middleware::from_fn(csrf::check_origin))
        // Every answer: no MIME sniffing, no framing (clickjacking on the annotation page's
        // one-key answers), no referrer outside the site.
        .layer(SetResponseHeaderLayer::if_not_present(
            header::X_CONTENT_TYPE_OPTIONS,
            HeaderValue::from_static("nosniff"),
        ))
        .layer(SetResponseHeaderLayer::if_not_present(
            header::X_FRAME_OPTIONS,
            HeaderValue::from_static("DENY"),
        ))
        .layer(SetResponseHeaderLayer::if_not_present(
            header::REFERRER_POLICY,
            HeaderValue::from_static("same-origin"),
        ))
        .layer(TraceLayer::new_for_http())
        .with_state(state)
}
