//! Browser-side client of the REST API under `/api/v1` (same origin, session cookie).
//!
//! A 401 anywhere means the session is gone: the page is sent to `/login` with `next` set to where
//! the user was, so they come back after signing in.

pub use gloo_net::http::Method;
use gloo_net::http::RequestBuilder;
use leptos::prelude::*;
use serde::{Serialize, de::DeserializeOwned};

use crate::wire::ErrorBody;

/// Why a request did not give the expected answer.
#[derive(Clone, Debug, PartialEq)]
pub enum ApiError {
    /// Not signed in; the browser is already on its way to the login page.
    Unauthorized,
    /// The server answered with an error status.
    Status { status: u16, message: String },
    /// No answer at all (offline, connection reset): the request may or may not have been applied.
    Network(String),
    /// An answer that is not what the wire types describe.
    Decode(String),
}

impl ApiError {
    /// Text for the user.
    pub fn message(&self) -> String {
        match self {
            ApiError::Unauthorized => "Your session has ended; redirecting to sign in…".into(),
            ApiError::Status { message, .. } => message.clone(),
            ApiError::Network(e) => {
                format!("Network error ({e}). Check your connection and try again.")
            }
            ApiError::Decode(e) => format!("Unexpected answer from the server: {e}"),
        }
    }

    /// Whether the server may have stored the request even though we saw an error, so a retry
    /// must reuse the same idempotency key.
    pub fn maybe_applied(&self) -> bool {
        match self {
            ApiError::Network(_) | ApiError::Decode(_) => true,
            ApiError::Status { status, .. } => *status >= 500,
            ApiError::Unauthorized => false,
        }
    }
}

pub async fn get_json<T: DeserializeOwned>(url: &str) -> Result<T, ApiError> {
    decode(send(request(Method::GET, url).build()).await?).await
}

pub async fn post_json<B: Serialize, T: DeserializeOwned>(
    url: &str,
    body: &B,
) -> Result<T, ApiError> {
    send_json(Method::POST, url, body).await
}

/// A JSON request with any method (`PUT`, `PATCH`, …).
pub async fn send_json<B: Serialize, T: DeserializeOwned>(
    method: Method,
    url: &str,
    body: &B,
) -> Result<T, ApiError> {
    decode(send(request(method, url).json(body)).await?).await
}

/// A JSON request whose answer has no content we need.
pub async fn send_ok<B: Serialize>(method: Method, url: &str, body: &B) -> Result<(), ApiError> {
    send(request(method, url).json(body)).await.map(drop)
}

/// A POST of plain text (JSONL imports).
pub async fn post_text<T: DeserializeOwned>(url: &str, body: String) -> Result<T, ApiError> {
    let r = request(Method::POST, url)
        .header("content-type", "application/x-ndjson")
        .body(body);
    decode(send(r).await?).await
}

/// A POST of a file the user picked (label imports), sent as it is.
pub async fn post_file<T: DeserializeOwned>(
    url: &str,
    content_type: &str,
    file: &web_sys::File,
) -> Result<T, ApiError> {
    let r = request(Method::POST, url)
        .header("content-type", content_type)
        .body(wasm_bindgen::JsValue::from(file.clone()));
    decode(send(r).await?).await
}

/// A DELETE whose answer has no content we need.
pub async fn delete(url: &str) -> Result<(), ApiError> {
    send(request(Method::DELETE, url).build()).await.map(drop)
}

/// A POST without a body whose answer has no content we need.
pub async fn post_empty(url: &str) -> Result<(), ApiError> {
    send(request(Method::POST, url).build()).await.map(drop)
}

fn request(method: Method, url: &str) -> RequestBuilder {
    RequestBuilder::new(url)
        .method(method)
        .header("accept", "application/json")
}

/// Sends a built request; error statuses become `ApiError`s (a 401 also goes to the login page).
async fn send(
    request: Result<gloo_net::http::Request, gloo_net::Error>,
) -> Result<gloo_net::http::Response, ApiError> {
    let request = request.map_err(|e| ApiError::Decode(e.to_string()))?;
    let response = request
        .send()
        .await
        .map_err(|e| ApiError::Network(e.to_string()))?;
    check(response).await
}

async fn check(response: gloo_net::http::Response) -> Result<gloo_net::http::Response, ApiError> {
    let status = response.status();
    if response.ok() {
        return Ok(response);
    }
    if status == 401 {
        go_to_login();
        return Err(ApiError::Unauthorized);
    }
    let text = response.text().await.unwrap_or_default();
    let message = serde_json::from_str::<ErrorBody>(&text)
        .map(|b| b.error)
        .ok()
        .filter(|m| !m.is_empty())
        .unwrap_or_else(|| {
            let reason = response.status_text();
            if reason.is_empty() {
                format!("The server answered {status}.")
            } else {
                format!("The server answered {status} {reason}.")
            }
        });
    Err(ApiError::Status { status, message })
}

async fn decode<T: DeserializeOwned>(response: gloo_net::http::Response) -> Result<T, ApiError> {
    response
        .json::<T>()
        .await
        .map_err(|e| ApiError::Decode(e.to_string()))
}

/// Full-page navigation to the login form: it is a plain HTML form served by the server.
pub fn go_to_login() {
    let location = window().location();
    let here = format!(
        "{}{}",
        location.pathname().unwrap_or_else(|_| "/".into()),
        location.search().unwrap_or_default()
    );
    let next: String = js_sys::encode_uri_component(&here).into();
    let _ = location.set_href(&format!("/login?next={next}"));
}

/// A random UUID (v4) for `LabelRequest::idempotency_key`.
///
/// `crypto.randomUUID()` exists only in secure contexts, and annotation servers are often reached
/// over plain http on a LAN, so this builds the UUID from `getRandomValues`, which always exists.
pub fn new_idempotency_key() -> String {
    let mut bytes = [0u8; 16];
    let filled = window()
        .crypto()
        .ok()
        .and_then(|c| c.get_random_values_with_u8_array(&mut bytes).ok())
        .is_some();
    if !filled {
        for b in bytes.iter_mut() {
            *b = (js_sys::Math::random() * 256.0) as u8;
        }
    }
    format_uuid_v4(bytes)
}

fn format_uuid_v4(mut b: [u8; 16]) -> String {
    b[6] = (b[6] & 0x0f) | 0x40;
    b[8] = (b[8] & 0x3f) | 0x80;
    let hex: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{}-{}-{}-{}-{}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
