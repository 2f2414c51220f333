//! The login throttle: attempts counted before the password is checked (a parallel burst gets
//! the free attempts and no more), progressive delays with `Retry-After`, the same for made-up
//! names, a bound on concurrent password checks, and `unirlhf user unlock`.

use super::{account, attempt, cli, password_checks};
use crate::both_backends;
use crate::helpers::*;
use reqwest::StatusCode;
use std::time::{Duration, Instant};

/// Retries a login until the account takes attempts again (429 while closed); the answer.
async fn when_open(app: &TestApp, name: &str, pw: &str) -> (StatusCode, Option<u64>) {
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let (s, retry, _) = attempt(app, name, pw).await;
        if s != StatusCode::TOO_MANY_REQUESTS {
            return (s, retry);
        }
        assert!(Instant::now() < deadline, "{name} stays closed");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

async fn burst(backend: Backend) {
    let app = spawn_with(backend, |s| {
        s.login_free_failures = 3;
        s.login_base_delay = Duration::from_secs(600);
        s.password_check_wait = Duration::from_secs(60);
    })
    .await;
    account(&app, "ann", "right-password-1").await;
    let before = password_checks(&app).await;
    let answers =
        futures::future::join_all((0..12).map(|_| attempt(&app, "ann", "guess-guess"))).await;
    let wrong = answers
        .iter()
        .filter(|(s, _, _)| *s == StatusCode::UNAUTHORIZED)
        .count();
    assert_eq!(wrong, 3, "{answers:?}");
    for (s, retry, body) in &answers {
        if *s == StatusCode::TOO_MANY_REQUESTS {
            assert!(retry.is_some_and(|r| r > 500 && r <= 600), "{retry:?}");
            assert!(
                body["error"].as_str().unwrap().contains("too many"),
                "{body}"
            );
        } else {
            assert_eq!(*s, StatusCode::UNAUTHORIZED, "{body}");
        }
    }
    assert_eq!(password_checks(&app).await - before, 3, "3 guesses checked");
    // Closed for the right password too, without checking it; others are not affected.
    let (s, _, _) = attempt(&app, "ann", "right-password-1").await;
    assert_eq!(s, StatusCode::TOO_MANY_REQUESTS);
    assert_eq!(password_checks(&app).await - before, 3);
    assert_eq!(
        attempt(&app, "admin", ADMIN_PASSWORD).await.0,
        StatusCode::OK
    );
    // The browser form says how long.
    let r = client()
        .post(app.at("/auth/login"))
        .form(&[
            ("name", "ann"),
            ("password", "right-password-1"),
            ("next", "/"),
        ])
        .send()
        .await
        .unwrap();
    let location = r.headers()["location"].to_str().unwrap();
    assert!(
        location.starts_with("/login?error=locked&wait="),
        "{location}"
    );
}

both_backends!(a_parallel_burst_gets_only_the_free_attempts, burst);

async fn delays(backend: Backend) {
    let app = spawn_with(backend, |s| {
        s.login_free_failures = 2;
        s.login_base_delay = Duration::from_secs(1);
        s.login_max_delay = Duration::from_secs(2);
    })
    .await;
    account(&app, "bob", "right-password-1").await;
    assert_eq!(
        attempt(&app, "bob", "nope-nope").await.0,
        StatusCode::UNAUTHORIZED
    );
    assert_eq!(
        attempt(&app, "bob", "nope-nope").await.0,
        StatusCode::UNAUTHORIZED
    );
    // The 2nd failure closed it for 1 s, the 3rd for 2 s, then the cap.
    for want in [1, 2, 2] {
        let (s, retry, body) = attempt(&app, "bob", "right-password-1").await;
        assert_eq!(s, StatusCode::TOO_MANY_REQUESTS, "{body}");
        assert_eq!(retry, Some(want), "{body}");
        assert!(
            body["error"]
                .as_str()
                .unwrap()
                .contains(&format!("in {want} second")),
            "{body}"
        );
        assert_eq!(
            when_open(&app, "bob", "nope-nope").await.0,
            StatusCode::UNAUTHORIZED
        );
    }
    // A success forgets the failures: two free attempts again.
    let (s, _, _) = attempt(&app, "bob", "right-password-1").await;
    assert_eq!(s, StatusCode::TOO_MANY_REQUESTS);
    assert_eq!(
        when_open(&app, "bob", "right-password-1").await.0,
        StatusCode::OK
    );
    assert_eq!(
        attempt(&app, "bob", "nope-nope").await.0,
        StatusCode::UNAUTHORIZED
    );
    assert_eq!(
        attempt(&app, "bob", "nope-nope").await.0,
        StatusCode::UNAUTHORIZED
    );
    assert_eq!(
        attempt(&app, "bob", "nope-nope").await.0,
        StatusCode::TOO_MANY_REQUESTS
    );
}

both_backends!(failures_close_the_account_for_doubling_delays, delays);

async fn unlock(backend: Backend) {
    let app = spawn_with(backend, |s| {
        s.login_free_failures = 1;
        s.login_base_delay = Duration::from_secs(600);
    })
    .await;
    account(&app, "cat", "right-password-1").await;
    assert_eq!(
        attempt(&app, "cat", "nope-nope").await.0,
        StatusCode::UNAUTHORIZED
    );
    let (s, retry, _) = attempt(&app, "cat", "right-password-1").await;
    assert_eq!(s, StatusCode::TOO_MANY_REQUESTS);
    assert!(retry.is_some_and(|r| r > 500), "{retry:?}");
    let (ok, out, err) = cli(&app, &["user", "unlock", "cat"], "").await;
    assert!(ok, "{out}{err}");
    assert!(
        out.contains("unlocked `cat`: cleared 1 failed logins"),
        "{out}"
    );
    assert_eq!(
        attempt(&app, "cat", "right-password-1").await.0,
        StatusCode::OK
    );
    let (ok, out, _) = cli(&app, &["user", "unlock", "cat"], "").await;
    assert!(ok && out.contains("no failed logins"), "{out}");
    let (ok, _, err) = cli(&app, &["user", "unlock", "nobody"], "").await;
    assert!(!ok && err.contains("no user `nobody`"), "{err}");
}

both_backends!(the_cli_unlocks_a_closed_account, unlock);

#[tokio::test]
async fn made_up_and_malformed_names() {
    let app = spawn_with(Backend::Sqlite, |s| {
        s.login_free_failures = 2;
        s.login_base_delay = Duration::from_secs(600);
    })
    .await;
    let before = password_checks(&app).await;
    // A name without an account is answered as one with a wrong password, throttle included.
    for _ in 0..2 {
        let (s, _, body) = attempt(&app, "ghost", "nope-nope").await;
        assert_eq!(s, StatusCode::UNAUTHORIZED, "{body}");
    }
    let (s, retry, _) = attempt(&app, "ghost", "nope-nope").await;
    assert_eq!(s, StatusCode::TOO_MANY_REQUESTS);
    assert!(retry.is_some_and(|r| r > 500), "{retry:?}");
    assert_eq!(
        password_checks(&app).await - before,
        2,
        "checked like real ones"
    );
    // A malformed name cannot be an account: 422, nothing checked.
    let long = "x".repeat(65);
    for bad in ["", "has space", "semi;colon", long.as_str(), "ab\u{0}c"] {
        let (s, _, body) = attempt(&app, bad, "nope-nope").await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{bad:?}: {body}");
        assert!(
            body["error"].as_str().unwrap().contains("user name"),
            "{body}"
        );
    }
    assert_eq!(password_checks(&app).await - before, 2);
}

#[tokio::test]
async fn busy_password_checks_answer_429() {
    let app = spawn_with(Backend::Sqlite, |s| {
        s.password_checks = 1;
        s.password_check_wait = Duration::ZERO;
    })
    .await;
    let names: Vec<String> = (0..16).map(|i| format!("made-up-{i}")).collect();
    let answers =
        futures::future::join_all(names.iter().map(|n| attempt(&app, n, "nope-nope"))).await;
    let busy: Vec<_> = answers
        .iter()
        .filter(|(s, _, _)| *s == StatusCode::TOO_MANY_REQUESTS)
        .collect();
    assert!(!busy.is_empty(), "one check at a time: {answers:?}");
    for (_, retry, body) in busy {
        assert_eq!(*retry, Some(1));
        assert!(body["error"].as_str().unwrap().contains("busy"), "{body}");
    }
    assert!(
        answers
            .iter()
            .all(|(s, _, _)| *s == StatusCode::UNAUTHORIZED || *s == StatusCode::TOO_MANY_REQUESTS)
    );
}
