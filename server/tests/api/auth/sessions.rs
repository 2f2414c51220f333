//! Session cookies name their account (`{id}.{secret}`) so that the annotators' hot routes
//! (next, segments, label) check them inside their first statement: a claim that does not
//! match its stored session must get nowhere, whatever the rest of the request names.

use crate::helpers::*;
use reqwest::StatusCode;
use reqwest::header::{COOKIE, SET_COOKIE};
use sea_orm::ConnectionTrait;
use serde_json::{Value, json};

/// Logs in without a cookie jar; the session token the server set.
async fn session_of(app: &TestApp, name: &str, password: &str) -> String {
    let r = client_without_cookies()
        .post(app.at("/api/v1/auth/login"))
        .json(&json!({"name": name, "password": password}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let cookie = r.headers()[SET_COOKIE].to_str().unwrap().to_owned();
    let value = cookie.split(';').next().unwrap();
    value.strip_prefix("unirlhf_session=").unwrap().to_owned()
}

fn client_without_cookies() -> reqwest::Client {
    reqwest::Client::builder()
        .redirect(reqwest::redirect::Policy::none())
        .build()
        .unwrap()
}

/// The statuses of next, segments and label for query number `number` under cookie `token`.
async fn hot_statuses(app: &TestApp, token: &str, pid: i64, number: i64) -> [StatusCode; 3] {
    let c = client_without_cookies();
    let cookie = format!("unirlhf_session={token}");
    let send = |r: reqwest::RequestBuilder| {
        let cookie = cookie.clone();
        async move {
            let r = r.header(COOKIE, cookie).send().await.unwrap();
            let status = r.status();
            let body: Value = r.json().await.unwrap_or(Value::Null);
            if !status.is_success() {
                assert!(body["error"].is_string(), "{status}: {body}");
            }
            status
        }
    };
    [
        send(c.get(app.at(&format!("/api/v1/projects/{pid}/next")))).await,
        send(c.get(app.at(&format!("/api/v1/queries/{number}/segments")))).await,
        send(
            c.post(app.at(&format!("/api/v1/queries/{number}/labels")))
                .json(&json!({"label": [1, 0]})),
        )
        .await,
    ]
}

async fn sessions_are_checked_on_the_hot_routes(backend: Backend) {
    let app = spawn(backend).await;
    let pid = app.demo_project().await["id"].as_i64().unwrap();
    let alice = app.annotator("alice", &[pid]).await;
    let bob = app.annotator("bob", &[pid]).await;
    let (alice_id, bob_id) = (app.user_id(&alice).await, app.user_id(&bob).await);
    let token = session_of(&app, "alice", "annotator-pw").await;
    let (prefix, secret) = token.split_once('.').unwrap();
    assert_eq!(prefix, alice_id.to_string(), "{token}");

    // Alice's query, under her number; bob holds one of his own.
    let (s, next) = get(&alice, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    assert_eq!(s, StatusCode::OK);
    let number = next["query"]["id"].as_i64().unwrap();
    let (s, _) = get(&bob, app.at(&format!("/api/v1/projects/{pid}/next"))).await;
    assert_eq!(s, StatusCode::OK);

    let unauthorized = [StatusCode::UNAUTHORIZED; 3];
    // Another account's id in front of alice's secret, a made-up secret, an id that has no
    // account: nothing, for her query, an unknown project or an unknown number.
    for forged in [
        format!("{bob_id}.{secret}"),
        format!("{alice_id}.{}", "A".repeat(secret.len())),
        format!("999999.{secret}"),
    ] {
        assert_eq!(hot_statuses(&app, &forged, pid, number).await, unauthorized);
        assert_eq!(hot_statuses(&app, &forged, 9999, 123).await, unauthorized);
    }
    let (s, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(labels.as_array().map(Vec::len), Some(0), "{labels}");

    // The real session works (and the label is stored under alice).
    assert_eq!(
        hot_statuses(&app, &token, pid, number).await,
        [StatusCode::OK, StatusCode::OK, StatusCode::CREATED]
    );
    // Unknown numbers and projects are 404s for a caller who is let in.
    let [next, segments, label] = hot_statuses(&app, &token, 9999, 123).await;
    assert_eq!(
        [next, segments, label],
        [
            StatusCode::NOT_FOUND,
            StatusCode::NOT_FOUND,
            StatusCode::NOT_FOUND
        ]
    );

    // An expired session is over, on the hot routes as anywhere.
    let db = sea_orm::Database::connect(&app.db_url).await.unwrap();
    let expire = format!(
        "UPDATE sessions SET expires_at = 1 WHERE user_id = {alice_id} AND id = '{}'",
        server::auth::token::hash(&token)
    );
    assert_eq!(
        db.execute_unprepared(&expire)
            .await
            .unwrap()
            .rows_affected(),
        1
    );
    assert_eq!(hot_statuses(&app, &token, pid, number).await, unauthorized);

    // Sessions opened before tokens named their account still work.
    let old = "an-old-session-token-without-an-account-id";
    let insert = format!(
        "INSERT INTO sessions (id, user_id, created_at, expires_at) VALUES ('{}', {bob_id}, 0, {})",
        server::auth::token::hash(old),
        i64::MAX / 2
    );
    db.execute_unprepared(&insert).await.unwrap();
    let (s, next) = {
        let r = client_without_cookies()
            .get(app.at(&format!("/api/v1/projects/{pid}/next")))
            .header(COOKIE, format!("unirlhf_session={old}"))
            .send()
            .await
            .unwrap();
        (r.status(), r.json::<Value>().await.unwrap())
    };
    assert_eq!(s, StatusCode::OK, "{next}");
    let bobs = next["query"]["id"].as_i64().unwrap();
    let [_, segments, label] = hot_statuses(&app, old, pid, bobs).await;
    assert_eq!([segments, label], [StatusCode::OK, StatusCode::CREATED]);

    // A deactivated account's session opens nothing.
    let bob_token = session_of(&app, "bob", "annotator-pw").await;
    let r = app
        .admin
        .patch(app.at(&format!("/api/v1/users/{bob_id}")))
        .json(&json!({"active": false}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    for status in hot_statuses(&app, &bob_token, pid, bobs).await {
        assert!(
            matches!(status, StatusCode::UNAUTHORIZED | StatusCode::FORBIDDEN),
            "{status}"
        );
    }

    // Admins send real ids with a session that names them.
    let admin_token = session_of(&app, "admin", ADMIN_PASSWORD).await;
    let real = app.real_id(&alice, number).await;
    let [next, segments, _] = hot_statuses(&app, &admin_token, pid, real).await;
    assert_eq!([next, segments], [StatusCode::OK, StatusCode::OK]);

    // Exactly the two labels the real sessions gave.
    let (_, labels) = get(
        &app.admin,
        app.at(&format!("/api/v1/projects/{pid}/labels")),
    )
    .await;
    let mut by: Vec<&str> = labels
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["annotator"].as_str().unwrap_or(""))
        .collect();
    by.sort();
    assert_eq!(by, ["alice", "bob"], "{labels}");
}

#[tokio::test]
async fn sqlite_sessions_are_checked_on_the_hot_routes() {
    sessions_are_checked_on_the_hot_routes(Backend::Sqlite).await;
}

#[tokio::test]
async fn postgres_sessions_are_checked_on_the_hot_routes() {
    sessions_are_checked_on_the_hot_routes(Backend::Postgres).await;
}
