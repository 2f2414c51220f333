//! API tokens (list, revoke, expiry, `last_used_at`) and password changes, which revoke
//! sessions and tokens: through the API, by an admin, and with `unirlhf user passwd`.

use super::{account, attempt, cli};
use crate::both_backends;
use crate::helpers::*;
use reqwest::StatusCode;
use sea_orm::ConnectionTrait;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

async fn with_token(token: &str, app: &TestApp) -> StatusCode {
    client()
        .get(app.at("/api/v1/me"))
        .bearer_auth(token)
        .send()
        .await
        .unwrap()
        .status()
}

async fn delete(c: &reqwest::Client, url: String) -> StatusCode {
    c.delete(url).send().await.unwrap().status()
}

fn find(list: &Value, id: i64) -> Value {
    list.as_array()
        .unwrap()
        .iter()
        .find(|t| t["id"] == id)
        .cloned()
        .unwrap_or(Value::Null)
}

async fn tokens(backend: Backend) {
    let app = spawn(backend).await;
    account(&app, "ann", "annotator-pw").await;
    let ann = login(&app.url, "ann", "annotator-pw").await;
    account(&app, "bob", "annotator-pw").await;
    let bob = login(&app.url, "bob", "annotator-pw").await;
    for bad in [
        json!({"expires_in_days": 0}),
        json!({"expires_in_days": 3651}),
        json!({"expires_in_days": -1}),
        json!({"name": ""}),
        json!({"name": "x".repeat(129)}),
    ] {
        let (s, e) = post(&ann, app.at("/api/v1/tokens"), bad.clone()).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{bad}: {e}");
        assert!(e["error"].is_string(), "{e}");
    }
    let (s, a) = post(&ann, app.at("/api/v1/tokens"), json!({"name": "a"})).await;
    assert_eq!(s, StatusCode::CREATED, "{a}");
    assert!(a["expires_at"].is_null());
    let (s, b) = post(
        &ann,
        app.at("/api/v1/tokens"),
        json!({"name": "b", "expires_in_days": 7}),
    )
    .await;
    assert_eq!(s, StatusCode::CREATED, "{b}");
    let expires = time::OffsetDateTime::parse(
        b["expires_at"].as_str().unwrap(),
        &time::format_description::well_known::Rfc3339,
    )
    .unwrap();
    let days = (expires - time::OffsetDateTime::now_utc()).whole_hours();
    assert!((7 * 24 - 1..=7 * 24).contains(&days), "{b}");
    let (a_id, b_id) = (a["id"].as_i64().unwrap(), b["id"].as_i64().unwrap());
    let (a_secret, b_secret) = (a["token"].as_str().unwrap(), b["token"].as_str().unwrap());

    // The owner's list: metadata, never the secret or its hash.
    let (s, list) = get(&ann, app.at("/api/v1/tokens")).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(list.as_array().unwrap().len(), 2, "{list}");
    for t in list.as_array().unwrap() {
        let keys: Vec<&str> = t.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            ["created_at", "expires_at", "id", "last_used_at", "name"],
            "{t}"
        );
        assert!(t["last_used_at"].is_null());
    }
    assert_eq!(find(&list, b_id)["expires_at"], b["expires_at"]);
    assert_eq!(get(&app.admin, app.at("/api/v1/tokens")).await.1, json!([]));

    // Use is recorded (in the background, so wait for it).
    assert_eq!(with_token(a_secret, &app).await, StatusCode::OK);
    let deadline = Instant::now() + Duration::from_secs(10);
    let used = loop {
        let list = get(&ann, app.at("/api/v1/tokens")).await.1;
        if let Some(t) = find(&list, a_id)["last_used_at"].as_str() {
            break t.to_owned();
        }
        assert!(Instant::now() < deadline, "last_used_at never set: {list}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert!(find(&get(&ann, app.at("/api/v1/tokens")).await.1, b_id)["last_used_at"].is_null());
    // At most once a minute per token: the store's conditional update.
    let db = sea_orm::Database::connect(&app.db_url).await.unwrap();
    let last = |db: sea_orm::DatabaseConnection| async move {
        db.query_one_raw(sea_orm::Statement::from_string(
            db.get_database_backend(),
            format!("SELECT last_used_at FROM api_tokens WHERE id = {a_id}"),
        ))
        .await
        .unwrap()
        .unwrap()
        .try_get_by_index::<i64>(0)
        .unwrap()
    };
    let t0 = last(db.clone()).await;
    server::store::users::touch_api_token(&db, a_id as i32, t0 + 59_000)
        .await
        .unwrap();
    assert_eq!(last(db.clone()).await, t0);
    server::store::users::touch_api_token(&db, a_id as i32, t0 + 61_000)
        .await
        .unwrap();
    assert_eq!(last(db.clone()).await, t0 + 61_000);
    assert!(!used.is_empty());

    // Others cannot revoke it, admins included: 404, and it still works.
    let url = app.at(&format!("/api/v1/tokens/{a_id}"));
    assert_eq!(delete(&bob, url.clone()).await, StatusCode::NOT_FOUND);
    assert_eq!(delete(&app.admin, url.clone()).await, StatusCode::NOT_FOUND);
    assert_eq!(with_token(a_secret, &app).await, StatusCode::OK);
    assert_eq!(delete(&ann, url.clone()).await, StatusCode::NO_CONTENT);
    assert_eq!(with_token(a_secret, &app).await, StatusCode::UNAUTHORIZED);
    assert_eq!(delete(&ann, url).await, StatusCode::NOT_FOUND);

    // An expired token is refused.
    assert_eq!(with_token(b_secret, &app).await, StatusCode::OK);
    db.execute_unprepared(&format!(
        "UPDATE api_tokens SET expires_at = 1 WHERE id = {b_id}"
    ))
    .await
    .unwrap();
    assert_eq!(with_token(b_secret, &app).await, StatusCode::UNAUTHORIZED);
}

both_backends!(tokens_are_listed_revoked_and_expire, tokens);

async fn token(app: &TestApp, c: &reqwest::Client) -> String {
    let (s, t) = post(c, app.at("/api/v1/tokens"), json!({})).await;
    assert_eq!(s, StatusCode::CREATED, "{t}");
    t["token"].as_str().unwrap().to_owned()
}

async fn me(c: &reqwest::Client, app: &TestApp) -> StatusCode {
    get(c, app.at("/api/v1/me")).await.0
}

async fn change(c: reqwest::RequestBuilder, current: &str, new: &str) -> (StatusCode, Value) {
    let r = c
        .json(&json!({"current_password": current, "new_password": new}))
        .send()
        .await
        .unwrap();
    let s = r.status();
    (s, r.json().await.unwrap_or_default())
}

async fn passwords(backend: Backend) {
    let app = spawn_with(backend, |s| {
        s.login_free_failures = 2;
        s.login_base_delay = Duration::from_secs(600);
    })
    .await;
    let id = account(&app, "ann", "first-password").await;
    let s1 = login(&app.url, "ann", "first-password").await;
    let s2 = login(&app.url, "ann", "first-password").await;
    let t1 = token(&app, &s1).await;
    let url = app.at("/api/v1/me/password");

    // Bad input, then a change made with a session: that session stays, the rest goes.
    let (s, e) = change(s1.post(&url), "first-password", "short").await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{e}");
    let (s, e) = change(s1.post(&url), "not-the-password", "second-password").await;
    assert_eq!(s, StatusCode::FORBIDDEN, "{e}");
    assert!(
        e["error"].as_str().unwrap().contains("current password"),
        "{e}"
    );
    let (s, e) = change(s1.post(&url), "first-password", "second-password").await;
    assert_eq!(s, StatusCode::NO_CONTENT, "{e}");
    assert_eq!(me(&s1, &app).await, StatusCode::OK);
    assert_eq!(me(&s2, &app).await, StatusCode::UNAUTHORIZED);
    assert_eq!(with_token(&t1, &app).await, StatusCode::UNAUTHORIZED);
    assert_eq!(
        attempt(&app, "ann", "first-password").await.0,
        StatusCode::UNAUTHORIZED
    );
    let s3 = login(&app.url, "ann", "second-password").await;

    // Made with a token: every session and token goes.
    let t2 = token(&app, &s1).await;
    let (s, e) = change(
        client().post(&url).bearer_auth(&t2),
        "second-password",
        "third-password",
    )
    .await;
    assert_eq!(s, StatusCode::NO_CONTENT, "{e}");
    assert_eq!(with_token(&t2, &app).await, StatusCode::UNAUTHORIZED);
    assert_eq!(me(&s1, &app).await, StatusCode::UNAUTHORIZED);
    assert_eq!(me(&s3, &app).await, StatusCode::UNAUTHORIZED);

    // Wrong current passwords are failed logins: the throttle closes the account.
    let s4 = login(&app.url, "ann", "third-password").await;
    for _ in 0..2 {
        let (s, e) = change(s4.post(&url), "guess-guess", "fourth-password").await;
        assert_eq!(s, StatusCode::FORBIDDEN, "{e}");
    }
    let r = s4
        .post(&url)
        .json(&json!({"current_password": "third-password", "new_password": "fourth-password"}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::TOO_MANY_REQUESTS);
    assert!(r.headers().contains_key("retry-after"));
    assert_eq!(
        attempt(&app, "ann", "third-password").await.0,
        StatusCode::TOO_MANY_REQUESTS
    );

    // An admin's new password revokes everything and opens the account.
    let t3 = token(&app, &s4).await;
    let patch = |pw: &'static str| {
        app.admin
            .patch(app.at(&format!("/api/v1/users/{id}")))
            .json(&json!({ "password": pw }))
            .send()
    };
    assert_eq!(
        patch("short").await.unwrap().status(),
        StatusCode::UNPROCESSABLE_ENTITY
    );
    assert_eq!(
        patch("admin-set-password").await.unwrap().status(),
        StatusCode::OK
    );
    assert_eq!(me(&s4, &app).await, StatusCode::UNAUTHORIZED);
    assert_eq!(with_token(&t3, &app).await, StatusCode::UNAUTHORIZED);
    let s5 = login(&app.url, "ann", "admin-set-password").await;

    // The CLI: from stdin, or the flag; revokes alike.
    let t4 = token(&app, &s5).await;
    let (ok, out, err) = cli(&app, &["user", "passwd", "ann"], "cli-password-1\n").await;
    assert!(ok, "{out}{err}");
    assert!(out.contains("revoked 1 sessions and 1 API tokens"), "{out}");
    assert_eq!(me(&s5, &app).await, StatusCode::UNAUTHORIZED);
    assert_eq!(with_token(&t4, &app).await, StatusCode::UNAUTHORIZED);
    login(&app.url, "ann", "cli-password-1").await;
    let (ok, _, err) = cli(&app, &["user", "passwd", "ann", "--password", "short"], "").await;
    assert!(!ok && err.contains("at least 8"), "{err}");
    let (ok, out, err) = cli(
        &app,
        &["user", "passwd", "ann", "--password", "cli-password-2"],
        "",
    )
    .await;
    assert!(ok, "{out}{err}");
    login(&app.url, "ann", "cli-password-2").await;
    let (ok, _, err) = cli(
        &app,
        &["user", "passwd", "nobody", "--password", "x-x-x-x-x"],
        "",
    )
    .await;
    assert!(!ok && err.contains("no user `nobody`"), "{err}");
}

both_backends!(password_changes_revoke_sessions_and_tokens, passwords);
