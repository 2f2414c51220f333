//! CSRF protection for cookie-authenticated requests: a state-changing request that carries
//! the session cookie (and no bearer token, which a browser never attaches by itself) must not
//! come from another site. Browsers send `Origin` on every cross-origin POST/PUT/PATCH/DELETE
//! and `Sec-Fetch-Site` on every request, so either one naming another site is refused; scripts
//! that send neither (curl with a cookie jar, `simulate-annotators`) are not browsers and pass.
//! The session cookie's `SameSite=Lax` is the first line; this covers older browsers and
//! same-site subdomains.

use crate::auth::SESSION_COOKIE;
use crate::error::ApiError;
use axum::extract::Request;
use axum::http::{Method, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

pub async fn check_origin(req: Request, next: Next) -> Response {
    if is_cross_site_cookie_write(&req) {
        return ApiError::Forbidden(
            "cross-site request refused: a browser on another site may not act with your session"
                .into(),
        )
        .into_response();
    }
    next.run(req).await
}

fn is_cross_site_cookie_write(req: &Request) -> bool {
    let h = req.headers();
    if matches!(*req.method(), Method::GET | Method::HEAD | Method::OPTIONS) {
        return false;
    }
    if h.contains_key(header::AUTHORIZATION) {
        return false;
    }
    let has_session = h
        .get_all(header::COOKIE)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .any(|c| {
            c.split(';')
                .any(|kv| kv.trim().starts_with(&format!("{SESSION_COOKIE}=")))
        });
    // A login form post has no session yet but is refused cross-site too (login CSRF).
    let is_login = req.uri().path().ends_with("/auth/login");
    if !has_session && !is_login {
        return false;
    }
    if let Some(site) = h.get("sec-fetch-site").and_then(|v| v.to_str().ok())
        && (site == "cross-site" || site == "same-site")
    {
        return true;
    }
    // Behind a reverse proxy the public host is the forwarded one.
    let host = h
        .get("x-forwarded-host")
        .or_else(|| h.get(header::HOST))
        .and_then(|v| v.to_str().ok());
    match (h.get(header::ORIGIN).and_then(|v| v.to_str().ok()), host) {
        // `Origin: null` (sandboxed frames, some redirects) is never our page.
        (Some("null"), _) => true,
        (Some(origin), Some(host)) => origin
            .split_once("://")
            .is_none_or(|(_, authority)| authority != host),
        _ => false,
    }
}
