//! The HTTP surface: `/healthz`, the form login used by the pages, the REST API under
//! `/api/v1`, and the leptos pages with the static site files.

mod auth;
mod datasets;
mod extract;
mod health;
mod labels;
mod projects;
mod queries;
mod reward_models;

pub use extract::{ApiJson, ApiPath, ApiQuery};
pub use labels::validate_import_text;

use crate::error::ApiError;
use crate::state::AppState;
use app::{App, shell};
use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{HeaderValue, header};
use axum::routing::{delete, get, patch, post, put};
use leptos_axum::{LeptosRoutes, generate_route_list};
use tower_http::set_header::SetResponseHeaderLayer;
use tower_http::trace::TraceLayer;

/// Labels and other JSON bodies are small; uploads get their own, larger limit.
const JSON_BODY_LIMIT: usize = 4 << 20;

pub fn api_router(state: &AppState) -> Router<AppState> {
    let upload_limit = state.settings.max_upload_bytes;
    Router::new()
        .route("/auth/login", post(auth::create_session))
        .route("/auth/logout", post(auth::delete_session))
        .route("/me", get(auth::get_me))
        .route("/tokens", post(auth::create_token))
        .route("/users", get(auth::list_users).post(auth::create_user))
        .route("/users/{id}", patch(auth::patch_user))
        .route(
            "/datasets",
            get(datasets::list_datasets)
                .post(datasets::create_dataset)
                .layer(DefaultBodyLimit::max(upload_limit)),
        )
        .route(
            "/datasets/{id}",
            get(datasets::get_dataset).delete(datasets::delete_dataset),
        )
        .route("/datasets/{id}/segments", get(datasets::get_segment))
        .route("/datasets/{id}/proposals", put(datasets::put_proposals))
        .route(
            "/projects",
            get(projects::list_projects).post(projects::create_project),
        )
        .route(
            "/projects/{id}",
            get(projects::get_project).patch(projects::patch_project),
        )
        .route("/projects/{id}/members", post(projects::add_member))
        .route(
            "/projects/{id}/members/{user_id}",
            delete(projects::delete_member),
        )
        .route("/projects/{id}/people", get(projects::list_people))
        .route("/projects/{id}/timeline", get(projects::get_timeline))
        .route(
            "/projects/{id}/expert-queue",
            get(queries::get_expert_queue),
        )
        .route("/markdown", post(projects::render_markdown))
        .route("/projects/{id}/next", get(queries::get_next_query))
        .route("/projects/{id}/labels", get(labels::list_labels))
        .route("/projects/{id}/agreement", get(labels::get_agreement))
        .route("/projects/{id}/quality", get(labels::get_quality))
        .route(
            "/projects/{id}/gold",
            get(labels::list_gold).put(labels::put_gold),
        )
        .route("/projects/{id}/gold/import", post(labels::import_gold))
        .route(
            "/projects/{id}/examples",
            get(labels::list_examples)
                .put(labels::put_examples)
                .post(labels::add_example),
        )
        .route("/projects/{id}/labels/import", post(labels::import_labels))
        .route("/projects/{id}/export", get(labels::export_labels))
        .route("/queries/{id}", get(queries::get_query))
        .route("/queries/{id}/segments", get(queries::get_query_segments))
        .route("/queries/{id}/labels", post(labels::create_label))
        .route("/labels/{id}", delete(labels::delete_label))
        .route("/queries/{id}/skip", post(queries::skip_query))
        .route(
            "/reward-models",
            get(reward_models::list_reward_models).post(reward_models::create_reward_model),
        )
        .route("/reward-models/{id}", get(reward_models::get_reward_model))
        .route(
            "/reward-models/{id}/cancel",
            post(reward_models::cancel_reward_model),
        )
        .route(
            "/reward-models/{id}/artifact",
            get(reward_models::get_artifact),
        )
        .route("/reward-models/{id}/predict", post(reward_models::predict))
        .route(
            "/reward-models/{id}/relabel",
            get(reward_models::get_relabeled),
        )
        .fallback(|| async { ApiError::NotFound("no such API route".into()) })
}

pub fn router(state: AppState) -> Router {
    let leptos_options = state.leptos.clone();
    let routes = generate_route_list(App);
    Router::new()
        .route("/healthz", get(health::get_health))
        .route("/readyz", get(health::get_ready))
        .route("/auth/login", post(auth::post_login_form))
        .route("/auth/logout", post(auth::post_logout_form))
        .nest("/api/v1", api_router(&state))
        .leptos_routes(&state, routes, {
            let options = leptos_options.clone();
            move || shell(options.clone())
        })
        .fallback(leptos_axum::file_and_error_handler::<AppState, _>(shell))
        .layer(DefaultBodyLimit::max(JSON_BODY_LIMIT))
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
