//! CSRF protection for cookie-authenticated requests: a state-changing request that carries
//! the session cookie (and no bearer token, which a browser never attaches by itself) must not
//! come from another site. Browsers send `Origin` on every cross-origin POST/PUT/PATCH/DELETE
//! and `Sec-Fetch-Site` on every request, so either one naming another site is refused; scripts
//! that send neither (curl with a cookie jar, `simulate-annotators`) are not browsers and pass.
//! The session cookie's `SameSite=Lax` is the first line; this covers older browsers and
//! same-site subdomains.
//!
//! An `Origin` can only be judged against the host the request was sent to: the first
//! `X-Forwarded-Host` (a reverse proxy's public name), else `Host`, else the request target's
//! authority (HTTP/2 has no `Host`). When none of them is there, or the one there is not a
//! plain `host[:port]`, a request that carries an `Origin` is refused: it comes from a
//! browser, and a check that cannot tell must not let a cross-site write through. A request
//! without `Origin` is judged by `Sec-Fetch-Site` alone, as before, so scripts keep working
//! whatever their `Host`.

use crate::auth::SESSION_COOKIE;
use crate::error::ApiError;
use axum::extract::Request;
use axum::http::uri::Authority;
use axum::http::{HeaderMap, Method, Uri, header};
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
    let Some(origin) = h.get(header::ORIGIN) else {
        return false;
    };
    match (origin.to_str(), request_host(h, req.uri())) {
        // `Origin: null` (sandboxed frames, some redirects) is never our page.
        (Ok("null"), _) => true,
        (Ok(origin), Some(host)) => origin
            .split_once("://")
            .is_none_or(|(_, authority)| !authority.eq_ignore_ascii_case(&host)),
        // An unreadable Origin, or no host to compare it with: fail closed.
        _ => true,
    }
}

/// The host the client addressed, as `host[:port]`; `None` when it is missing or malformed.
fn request_host(h: &HeaderMap, uri: &Uri) -> Option<String> {
    let named = match h.get("x-forwarded-host").or_else(|| h.get(header::HOST)) {
        // A chain of proxies appends: the first name is the one the browser used.
        Some(v) => v.to_str().ok()?.split(',').next()?.trim().to_owned(),
        None => uri.authority()?.as_str().to_owned(),
    };
    let authority: Authority = named.parse().ok()?;
    let port_ok = authority
        .port()
        .is_none_or(|p| p.as_str().parse::<u16>().is_ok());
    // `user@host` is an authority but never a Host.
    (port_ok && !named.contains('@')).then_some(named)
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::body::Body;

    fn cookie_post(uri: &str, headers: &[(&str, &[u8])]) -> Request {
        let mut b = Request::builder()
            .method(Method::POST)
            .uri(uri)
            .header(header::COOKIE, format!("{SESSION_COOKIE}=abc"));
        for (k, v) in headers {
            b = b.header(*k, *v);
        }
        b.body(Body::empty()).expect("request")
    }

    fn refused(headers: &[(&str, &[u8])]) -> bool {
        is_cross_site_cookie_write(&cookie_post("/api/v1/labels", headers))
    }

    #[test]
    fn same_host_passes_and_other_hosts_are_refused() {
        let host: (&str, &[u8]) = ("host", b"rlhf.example.org:3000");
        assert!(!refused(&[
            host,
            ("origin", b"http://rlhf.example.org:3000")
        ]));
        assert!(!refused(&[
            host,
            ("origin", b"http://RLHF.example.org:3000")
        ]));
        assert!(refused(&[host, ("origin", b"http://evil.example")]));
        assert!(refused(&[host, ("origin", b"null")]));
        assert!(refused(&[host, ("origin", b"no-scheme")]));
        assert!(refused(&[host, ("origin", b"http://\xff")]));
        // Behind a proxy, the public name counts, the first of a chain.
        let fwd: &[(&str, &[u8])] = &[
            ("host", b"127.0.0.1:3000"),
            ("x-forwarded-host", b"rlhf.example.org, inner.lan"),
            ("origin", b"https://rlhf.example.org"),
        ];
        assert!(!refused(fwd));
    }

    #[test]
    fn an_origin_without_a_known_host_is_refused() {
        let origin: (&str, &[u8]) = ("origin", b"http://rlhf.example.org");
        assert!(refused(&[origin]), "no Host at all");
        assert!(refused(&[origin, ("sec-fetch-site", b"same-origin")]));
        for bad in [
            &b""[..],
            b"rlhf example org",
            b"user@rlhf.example.org",
            b"rlhf.example.org/path",
            b"\xffhost",
            b"rlhf.example.org:port",
        ] {
            assert!(refused(&[origin, ("host", bad)]), "{bad:?}");
            assert!(refused(&[origin, ("x-forwarded-host", bad)]), "{bad:?}");
        }
    }

    #[test]
    fn http2_requests_compare_with_the_target_authority() {
        let req = cookie_post(
            "http://rlhf.example.org/api/v1/labels",
            &[("origin", b"http://rlhf.example.org")],
        );
        assert!(!is_cross_site_cookie_write(&req));
        let req = cookie_post(
            "http://rlhf.example.org/api/v1/labels",
            &[("origin", b"http://evil.example")],
        );
        assert!(is_cross_site_cookie_write(&req));
    }

    #[test]
    fn scripts_without_origin_pass_whatever_the_host() {
        assert!(!refused(&[]));
        assert!(!refused(&[("host", b"not a host")]));
        assert!(!refused(&[("sec-fetch-site", b"same-origin")]));
        assert!(refused(&[("sec-fetch-site", b"cross-site")]));
        assert!(refused(&[("sec-fetch-site", b"same-site")]));
    }

    #[test]
    fn reads_bearer_tokens_and_cookieless_posts_are_not_checked() {
        let get = Request::builder()
            .method(Method::GET)
            .uri("/api/v1/projects")
            .header(header::COOKIE, format!("{SESSION_COOKIE}=abc"))
            .header("origin", "http://evil.example")
            .body(Body::empty())
            .expect("request");
        assert!(!is_cross_site_cookie_write(&get));
        assert!(!refused(&[
            ("authorization", b"Bearer t"),
            ("origin", b"http://evil.example")
        ]));
        let no_cookie = Request::builder()
            .method(Method::POST)
            .uri("/api/v1/labels")
            .header("origin", "http://evil.example")
            .body(Body::empty())
            .expect("request");
        assert!(!is_cross_site_cookie_write(&no_cookie));
        // Login CSRF: refused without a session too, also with no host to compare.
        let login = Request::builder()
            .method(Method::POST)
            .uri("/api/v1/auth/login")
            .header("origin", "http://rlhf.example.org")
            .body(Body::empty())
            .expect("request");
        assert!(is_cross_site_cookie_write(&login));
    }
}
