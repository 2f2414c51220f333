//! Who may do what: anonymous callers, annotators of this and of another project, admins,
//! API tokens, and the form login; `throttle` has the login throttle and the CLI's unlock,
//! `tokens` the token list, revocation, expiry and password changes.

mod sessions;
mod throttle;
mod tokens;

use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::{Value, json};

#[tokio::test]
async fn anonymous_callers_get_401_json() {
    let app = spawn(Backend::Sqlite).await;
    let anon = client();
    for path in [
        "/api/v1/me",
        "/api/v1/projects",
        "/api/v1/projects/1/next",
        "/api/v1/datasets",
        "/api/v1/queries/1/segments",
    ] {
        let (s, body) = get(&anon, app.at(path)).await;
        assert_eq!(s, StatusCode::UNAUTHORIZED, "{path}");
        assert!(body["error"].is_string(), "{path}: {body}");
    }
    let (s, _) = post(
        &anon,
        app.at("/api/v1/queries/1/labels"),
        json!({"label": [1, 0]}),
    )
    .await;
    assert_eq!(s, StatusCode::UNAUTHORIZED);
    let (s, _) = post(
        &anon,
        app.at("/api/v1/auth/login"),
        json!({"name": "admin", "password": "wrong"}),
    )
    .await;
    assert_eq!(s, StatusCode::UNAUTHORIZED);
    let (s, body) = get(&anon, app.at("/api/v1/nope")).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
    assert!(body["error"].is_string());
}

#[tokio::test]
async fn roles_and_projects_are_enforced() {
    let app = spawn(Backend::Sqlite).await;
    let demo = app.demo_project().await;
    let pid = demo["id"].as_i64().unwrap();
    let member = app.annotator("alice", &[pid]).await;
    let outsider = app.annotator("bob", &[]).await;

    // Annotators cannot reach admin routes.
    for c in [&member, &outsider] {
        for path in [
            "/api/v1/datasets",
            "/api/v1/users",
            &format!("/api/v1/projects/{pid}/export?format=jsonl"),
        ] {
            let (s, body) = get(c, app.at(path)).await;
            assert_eq!(s, StatusCode::FORBIDDEN, "{path}");
            assert!(body["error"].is_string());
        }
        let (s, _) = post(
            c,
            app.at("/api/v1/projects"),
            json!({"name": "x", "dataset_id": 1, "segment_length": 5, "num_queries": 1}),
        )
        .await;
        assert_eq!(s, StatusCode::FORBIDDEN);
        let (s, _) = post(
            c,
            app.at("/api/v1/users"),
            json!({"name": "eve", "password": "12345678"}),
        )
        .await;
        assert_eq!(s, StatusCode::FORBIDDEN);
    }

    // The outsider sees no project and cannot work on the demo one.
    let (s, list) = get(&outsider, app.at("/api/v1/projects")).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(list.as_array().unwrap().len(), 0);
    // Query 1 under the number the outsider would be given for it.
    let q1 = app.handle_for(&outsider, 1).await;
    for path in [
        format!("/api/v1/projects/{pid}"),
        format!("/api/v1/projects/{pid}/next"),
        format!("/api/v1/queries/{q1}/segments"),
        "/api/v1/datasets/1/segments?start=0&length=5".into(),
    ] {
        let (s, _) = get(&outsider, app.at(&path)).await;
        assert_eq!(s, StatusCode::FORBIDDEN, "{path}");
    }
    let (s, _) = post(
        &outsider,
        app.at(&format!("/api/v1/queries/{q1}/labels")),
        json!({"label": [1, 0]}),
    )
    .await;
    assert_eq!(s, StatusCode::FORBIDDEN);

    // The member works, without ground-truth rewards.
    let (s, next) = get(&member, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    assert_eq!(s, StatusCode::OK);
    let qid = next["query"]["id"].as_i64().unwrap();
    let (s, seg) = get(&member, app.at(&format!("/api/v1/queries/{qid}/segments"))).await;
    assert_eq!(s, StatusCode::OK);
    assert!(seg["segments"][0]["rewards"].is_null());
    // The admin knows it by its real id.
    let real = app.real_id(&member, qid).await;
    let (_, seg) = get(
        &app.admin,
        app.at(&format!("/api/v1/queries/{real}/segments")),
    )
    .await;
    assert_eq!(f32s(&seg["segments"][0]["rewards"]).len(), 50);

    // Annotators see only their own labels.
    let (s, _) = post(
        &member,
        app.at(&format!("/api/v1/queries/{qid}/labels")),
        json!({"label": [0, 1]}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let carol = app.annotator("carol", &[pid]).await;
    let (_, next) = get(&carol, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    let q2 = next["query"]["id"].as_i64().unwrap();
    assert_ne!(app.real_id(&carol, q2).await, real);
    post(
        &carol,
        app.at(&format!("/api/v1/queries/{q2}/labels")),
        json!({"label": [1, 0]}),
    )
    .await;
    let (_, mine) = get(&carol, app.at(&format!("/api/v1/projects/{pid}/labels"))).await;
    assert_eq!(mine.as_array().unwrap().len(), 1);
    assert_eq!(mine[0]["annotator"], "carol");
    let (_, all) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    assert_eq!(all.as_array().unwrap().len(), 2);
}

#[tokio::test]
async fn api_tokens_work_without_cookies() {
    let app = spawn(Backend::Sqlite).await;
    let (s, t) = post(
        &app.admin,
        app.at("/api/v1/tokens"),
        json!({"name": "trainer"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED);
    let token = t["token"].as_str().unwrap().to_owned();
    let bare = client();
    let r = bare
        .get(app.at("/api/v1/me"))
        .bearer_auth(&token)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let me: serde_json::Value = r.json().await.unwrap();
    assert_eq!(me["role"], "admin");
    let r = bare
        .get(app.at("/api/v1/me"))
        .bearer_auth("urlhf_wrong")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
}

#[tokio::test]
async fn form_login_sets_a_safe_cookie_and_redirects() {
    let app = spawn(Backend::Sqlite).await;
    let c = client();
    let r = c
        .post(app.at("/auth/login"))
        .form(&[
            ("name", "admin"),
            ("password", ADMIN_PASSWORD),
            ("next", "/projects/1/annotate"),
        ])
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::SEE_OTHER);
    assert_eq!(r.headers()["location"], "/projects/1/annotate");
    let cookie = r.headers()["set-cookie"].to_str().unwrap().to_owned();
    assert!(
        cookie.contains("HttpOnly") && cookie.contains("SameSite=Lax"),
        "{cookie}"
    );
    let (s, _) = get(&c, app.at("/api/v1/me")).await;
    assert_eq!(s, StatusCode::OK);

    let r = client()
        .post(app.at("/auth/login"))
        .form(&[
            ("name", "admin"),
            ("password", "nope"),
            ("next", "//evil.example"),
        ])
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::SEE_OTHER);
    assert!(
        r.headers()["location"]
            .to_str()
            .unwrap()
            .starts_with("/login?error=1")
    );

    // Logging out ends the session on the server, not only in the browser.
    let r = c.post(app.at("/auth/logout")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::SEE_OTHER);
    let (s, _) = get(&c, app.at("/api/v1/me")).await;
    assert_eq!(s, StatusCode::UNAUTHORIZED);
}

#[tokio::test]
async fn pages_render_on_the_server() {
    let app = spawn(Backend::Sqlite).await;
    let r = client().get(app.at("/login")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let html = r.text().await.unwrap();
    assert!(
        html.contains("/pkg/unirlhf.js") && html.contains("<form"),
        "{html}"
    );
}

#[tokio::test]
async fn cross_site_writes_with_the_session_cookie_are_refused() {
    let app = spawn(Backend::Sqlite).await;
    let body = serde_json::json!({"name": "x"});
    let try_with = |headers: Vec<(&'static str, String)>| {
        let (app, body) = (&app, body.clone());
        async move {
            let mut r = app.admin.post(app.at("/api/v1/tokens")).json(&body);
            for (k, v) in headers {
                r = r.header(k, v);
            }
            r.send().await.unwrap().status()
        }
    };
    // Another site's page posting with the admin's cookie.
    assert_eq!(
        try_with(vec![("origin", "http://evil.example".into())]).await,
        StatusCode::FORBIDDEN
    );
    assert_eq!(
        try_with(vec![("sec-fetch-site", "cross-site".into())]).await,
        StatusCode::FORBIDDEN
    );
    assert_eq!(
        try_with(vec![("origin", "null".into())]).await,
        StatusCode::FORBIDDEN
    );
    // Our own pages, and scripts that send no Origin.
    assert_eq!(
        try_with(vec![
            ("origin", app.url.clone()),
            ("sec-fetch-site", "same-origin".into())
        ])
        .await,
        StatusCode::CREATED
    );
    assert_eq!(try_with(vec![]).await, StatusCode::CREATED);
    // Behind a proxy: the forwarded host is the public one.
    assert_eq!(
        try_with(vec![
            ("origin", "https://rlhf.example.org".into()),
            ("x-forwarded-host", "rlhf.example.org".into())
        ])
        .await,
        StatusCode::CREATED
    );
    // Reads pass; a bearer token is never ambient, so it passes from anywhere.
    let r = app
        .admin
        .get(app.at("/api/v1/me"))
        .header("origin", "http://evil.example")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let (_, t) = post(&app.admin, app.at("/api/v1/tokens"), body.clone()).await;
    let r = client()
        .post(app.at("/api/v1/tokens"))
        .bearer_auth(t["token"].as_str().unwrap())
        .header("origin", "http://evil.example")
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::CREATED);
    // Login CSRF: a cross-site login form post is refused too.
    let r = client()
        .post(app.at("/api/v1/auth/login"))
        .header("origin", "http://evil.example")
        .json(&serde_json::json!({"name": "admin", "password": ADMIN_PASSWORD}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::FORBIDDEN);
}

/// A JSON login attempt: status, `Retry-After` (seconds) and the body.
pub(crate) async fn attempt(
    app: &TestApp,
    name: &str,
    password: &str,
) -> (StatusCode, Option<u64>, Value) {
    let r = client()
        .post(app.at("/api/v1/auth/login"))
        .json(&json!({"name": name, "password": password}))
        .send()
        .await
        .unwrap();
    let status = r.status();
    let retry = r
        .headers()
        .get("retry-after")
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse().ok());
    (status, retry, r.json().await.unwrap_or_default())
}

/// Password hashes the server has verified (its `/metrics` counter).
pub(crate) async fn password_checks(app: &TestApp) -> u64 {
    let text = get_text(&app.admin, app.at("/metrics")).await;
    text.lines()
        .find_map(|l| l.strip_prefix("unirlhf_password_checks_total "))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no password counter in /metrics:\n{text}"))
}

/// Creates an annotator `name` with `password` (as the admin); their id.
pub(crate) async fn account(app: &TestApp, name: &str, password: &str) -> i64 {
    let (s, u) = post(
        &app.admin,
        app.at("/api/v1/users"),
        json!({"name": name, "password": password, "role": "annotator"}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{u}");
    u["id"].as_i64().unwrap()
}

/// Runs the real `unirlhf` binary on the test's store: (success, stdout, stderr).
pub(crate) async fn cli(app: &TestApp, args: &[&str], stdin: &str) -> (bool, String, String) {
    use tokio::io::AsyncWriteExt;
    let mut child = tokio::process::Command::new(env!("CARGO_BIN_EXE_unirlhf"))
        .args(args)
        .env("DATABASE_URL", &app.db_url)
        .env_remove("UNIRLHF_PASSWORD")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run unirlhf");
    let mut input = child.stdin.take().unwrap();
    input.write_all(stdin.as_bytes()).await.unwrap();
    drop(input);
    let out = child.wait_with_output().await.unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[tokio::test]
async fn hostile_next_values_fall_back_to_the_root() {
    let app = spawn(Backend::Sqlite).await;
    let form_login = |next: &'static str| {
        let app = &app;
        async move {
            let r = client()
                .post(app.at("/auth/login"))
                .form(&[
                    ("name", "admin"),
                    ("password", ADMIN_PASSWORD),
                    ("next", next),
                ])
                .send()
                .await
                .unwrap();
            assert_eq!(r.status(), StatusCode::SEE_OTHER, "{next:?}");
            r.headers()["location"].to_str().unwrap().to_owned()
        }
    };
    for hostile in [
        "//evil.example",
        "/%09/evil.example",
        "/\\evil.example",
        "\\/\\/evil.example",
        "https://evil.example",
        "javascript:alert(1)",
        "/\t/evil.example",
        "/\n/evil.example",
        "/%2F%2Fevil.example",
        "/..//evil.example",
        "evil.example",
    ] {
        assert_eq!(form_login(hostile).await, "/", "{hostile:?}");
    }
    assert_eq!(
        form_login("/projects/1/annotate?expert=gold").await,
        "/projects/1/annotate?expert=gold"
    );
    // A failed login sends the form back with the checked target only.
    let r = client()
        .post(app.at("/auth/login"))
        .form(&[
            ("name", "admin"),
            ("password", "wrong"),
            ("next", "//evil.example"),
        ])
        .send()
        .await
        .unwrap();
    assert_eq!(r.headers()["location"], "/login?error=1&next=/");
    // A malformed name is a wrong name at the form, and a 422 for the JSON login.
    let r = client()
        .post(app.at("/auth/login"))
        .form(&[
            ("name", "no spaces allowed"),
            ("password", "x"),
            ("next", "/"),
        ])
        .send()
        .await
        .unwrap();
    assert_eq!(r.headers()["location"], "/login?error=1&next=/");
}
