//! Starting the real application for a test, and small HTTP helpers.

use reqwest::StatusCode;
use serde_json::{Value, json};
use server::config::Settings;
use server::startup::Application;
use std::path::Path;
use std::process::Command;

pub const ADMIN_PASSWORD: &str = "admin-password-1";

#[derive(Clone, Copy, Debug)]
pub enum Backend {
    Sqlite,
    Postgres,
}

pub struct TestApp {
    pub url: String,
    pub db_url: String,
    /// Logged in as the admin.
    pub admin: reqwest::Client,
    pub dir: tempfile::TempDir,
    /// The server's query numbering for annotators (`crowd::handles`).
    pub handles: std::sync::Arc<server::crowd::handles::QueryHandles>,
}

/// A database URL for a fresh database. A PostgreSQL test without a server FAILS (never passes
/// by skipping): `scripts/test.sh` starts a throwaway server when none answers on
/// `UNIRLHF_TEST_PG` (default `postgres://postgres@127.0.0.1:5432`).
pub async fn fresh_database(backend: Backend, dir: &Path) -> String {
    match backend {
        Backend::Sqlite => format!("sqlite://{}?mode=rwc", dir.join("test.db").display()),
        Backend::Postgres => {
            let base = std::env::var("UNIRLHF_TEST_PG")
                .unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432".into());
            let admin = match sea_orm::Database::connect(format!("{base}/postgres")).await {
                Ok(c) => c,
                Err(e) => panic!(
                    "no PostgreSQL server at {base} ({e}): run the tests through \
                     scripts/test.sh, which starts one, or set UNIRLHF_TEST_PG"
                ),
            };
            let name = format!("unirlhf_test_{}", rand_suffix());
            use sea_orm::ConnectionTrait;
            admin
                .execute_unprepared(&format!("CREATE DATABASE {name}"))
                .await
                .expect("create test database");
            format!("{base}/{name}")
        }
    }
}

fn rand_suffix() -> String {
    use std::time::{SystemTime, UNIX_EPOCH};
    let nanos = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap()
        .as_nanos();
    format!("{}_{}", std::process::id(), nanos % 1_000_000_000_000)
}

pub async fn spawn(backend: Backend) -> TestApp {
    spawn_with(backend, |_| {}).await
}

/// `spawn` with settings changed by `tweak` (e.g. a short lease).
pub async fn spawn_with(backend: Backend, tweak: impl FnOnce(&mut Settings)) -> TestApp {
    // Server logs in test output on demand (e.g. `UNIRLHF_TEST_LOG=warn`), to see why a 500.
    if let Ok(level) = std::env::var("UNIRLHF_TEST_LOG") {
        let _ = tracing_subscriber::fmt()
            .with_env_filter(level)
            .with_test_writer()
            .try_init();
    }
    let dir = tempfile::tempdir().unwrap();
    let db_url = fresh_database(backend, dir.path()).await;
    let mut settings = Settings::new(db_url.clone());
    settings.addr = "127.0.0.1:0".parse().unwrap();
    settings.admin_password = Some(ADMIN_PASSWORD.into());
    settings.site_root = dir.path().join("site");
    // HDF5 uploads are read by the real binary in a child process, as in production.
    settings.dataset_reader = Some(env!("CARGO_BIN_EXE_unirlhf").into());
    // Gold positions repeat from run to run (tests assert on what the crowd meets).
    settings.gold_key = Some("unirlhf-tests".into());
    tweak(&mut settings);
    let app = Application::build(settings).await.expect("build app");
    let url = format!("http://{}", app.addr());
    let handles = app.state().handles.clone();
    tokio::spawn(app.run_until_stopped());
    let admin = login(&url, "admin", ADMIN_PASSWORD).await;
    TestApp {
        url,
        db_url,
        admin,
        dir,
        handles,
    }
}

pub fn client() -> reqwest::Client {
    reqwest::Client::builder()
        .cookie_store(true)
        .redirect(reqwest::redirect::Policy::none())
        .build()
        .unwrap()
}

pub async fn login(url: &str, name: &str, password: &str) -> reqwest::Client {
    let c = client();
    let r = c
        .post(format!("{url}/api/v1/auth/login"))
        .json(&json!({"name": name, "password": password}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK, "login as {name}");
    c
}

impl TestApp {
    pub fn at(&self, path: &str) -> String {
        format!("{}{}", self.url, path)
    }

    /// Runs the real `unirlhf` binary on this app's store.
    pub fn cli<S: AsRef<std::ffi::OsStr>>(&self, args: &[S]) -> std::process::Output {
        Command::new(env!("CARGO_BIN_EXE_unirlhf"))
            .args(args)
            .env("DATABASE_URL", &self.db_url)
            .output()
            .expect("the unirlhf binary runs")
    }

    /// Posts a multipart form to `path` as the admin; the status and the JSON answer.
    pub async fn post_form(
        &self,
        path: &str,
        form: reqwest::multipart::Form,
    ) -> (StatusCode, Value) {
        let r = self
            .admin
            .post(self.at(path))
            .multipart(form)
            .send()
            .await
            .unwrap();
        let s = r.status();
        (s, r.json().await.unwrap_or(Value::Null))
    }

    /// As annotator `c`: fetches project `pid`'s next query and answers it with `label`
    /// (which must be stored: 201); returns the query's id.
    pub async fn label_next(&self, c: &reqwest::Client, pid: i64, label: Value) -> i64 {
        let (_, n) = get(c, self.at(&format!("/api/v1/projects/{pid}/next"))).await;
        let q = n["query"]["id"].as_i64().unwrap();
        let (s, l) = post(
            c,
            self.at(&format!("/api/v1/queries/{q}/labels")),
            json!({ "label": label }),
        )
        .await;
        assert_eq!(s, StatusCode::CREATED, "{l}");
        q
    }

    /// Creates an annotator (member of the given projects) and returns a logged-in client.
    pub async fn annotator(&self, name: &str, projects: &[i64]) -> reqwest::Client {
        let r = self
            .admin
            .post(self.at("/api/v1/users"))
            .json(&json!({"name": name, "password": "annotator-pw", "role": "annotator", "projects": projects}))
            .send()
            .await
            .unwrap();
        assert_eq!(
            r.status(),
            StatusCode::CREATED,
            "{}",
            r.text().await.unwrap()
        );
        login(&self.url, name, "annotator-pw").await
    }

    /// As the admin, sets project `pid`'s gold answers (`[{query_id, label}]`), which must be
    /// stored.
    pub async fn put_gold(&self, pid: i64, gold: Value) {
        let r = self
            .admin
            .put(self.at(&format!("/api/v1/projects/{pid}/gold")))
            .json(&json!({ "gold": gold }))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::OK);
    }

    /// The id of the account `c` is logged in as.
    pub async fn user_id(&self, c: &reqwest::Client) -> i32 {
        let (s, me) = get(c, self.at("/api/v1/me")).await;
        assert_eq!(s, StatusCode::OK, "{me}");
        me["id"].as_i64().unwrap() as i32
    }

    /// The number annotator `c` would be given for query `id` (an admin's view: the real id).
    pub async fn handle_for(&self, c: &reqwest::Client, id: i64) -> i64 {
        let user = self.user_id(c).await;
        i64::from(self.handles.seal(user, id as i32))
    }

    /// The query id behind the number `handle` annotator `c` was given.
    pub async fn real_id(&self, c: &reqwest::Client, handle: i64) -> i64 {
        let user = self.user_id(c).await;
        i64::from(self.handles.open(user, handle as i32).unwrap())
    }

    pub async fn demo_project(&self) -> Value {
        let projects: Value = self
            .admin
            .get(self.at("/api/v1/projects"))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        projects[0].clone()
    }
}

/// GET returning (status, JSON).
pub async fn get(c: &reqwest::Client, url: String) -> (StatusCode, Value) {
    let r = c.get(url).send().await.unwrap();
    let s = r.status();
    (s, r.json().await.unwrap_or(Value::Null))
}

/// GET returning the body as text (exports, `/metrics`).
pub async fn get_text(c: &reqwest::Client, url: String) -> String {
    c.get(url).send().await.unwrap().text().await.unwrap()
}

/// POST JSON returning (status, JSON).
pub async fn post(c: &reqwest::Client, url: String, body: Value) -> (StatusCode, Value) {
    let r = c.post(url).json(&body).send().await.unwrap();
    let s = r.status();
    (s, r.json().await.unwrap_or(Value::Null))
}

/// Runs a Python script (h5py / numpy) that writes fixtures or checks exports.
pub fn python(script: &str) -> String {
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .output()
        .expect("python3 must be installed");
    assert!(
        out.status.success(),
        "python failed (are h5py and numpy installed? `pip install h5py numpy`):\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).to_string()
}

/// Writes a small D4RL-layout HDF5 file: episodes of the given lengths (ending in timeouts),
/// obs dim 3, act dim 2, reward = global step index, gzip-compressed and chunked.
pub fn write_h5(path: &Path, episode_lengths: &[usize], extra: &str) {
    let lens = format!("{episode_lengths:?}");
    python(&format!(
        r#"
import h5py, numpy as np
lens = {lens}
n = sum(lens)
obs = np.arange(n * 3, dtype=np.float32).reshape(n, 3)
act = -np.arange(n * 2, dtype=np.float32).reshape(n, 2)
rew = np.arange(n, dtype=np.float32)
tmo = np.zeros(n, dtype=bool)
tmo[np.cumsum(lens) - 1] = True
term = np.zeros(n, dtype=bool)
with h5py.File(r"{path}", "w") as f:
    f.create_dataset("observations", data=obs, compression="gzip", chunks=True)
    f.create_dataset("actions", data=act, compression="gzip", chunks=True)
    f.create_dataset("rewards", data=rew, compression="gzip", chunks=True)
    f.create_dataset("terminals", data=term)
    f.create_dataset("timeouts", data=tmo)
    f.create_dataset("infos/qpos", data=obs[:, :2])
{extra}
"#,
        path = path.display()
    ));
}

/// Extracts the zip `zip` into the folder `into` (Python's `zipfile`, as a user would).
pub fn unzip(zip: &Path, into: &Path) {
    python(&format!(
        "import zipfile; zipfile.ZipFile(r\"{}\").extractall(r\"{}\")",
        zip.display(),
        into.display()
    ));
}

/// Uploads a dataset file through the REST API.
pub async fn upload(app: &TestApp, path: &Path, name: &str) -> (StatusCode, Value) {
    let bytes = std::fs::read(path).unwrap();
    let file_name = path.file_name().unwrap().to_string_lossy().to_string();
    let form = reqwest::multipart::Form::new()
        .text("name", name.to_owned())
        .part(
            "file",
            reqwest::multipart::Part::bytes(bytes).file_name(file_name),
        );
    app.post_form("/api/v1/datasets", form).await
}

/// Decodes a `f32le-base64` array.
pub fn f32s(v: &Value) -> Vec<f32> {
    app::wire::decode_f32(v.as_str().unwrap()).unwrap()
}

/// Runs the same async test body on SQLite and on PostgreSQL.
#[macro_export]
macro_rules! both_backends {
    ($name:ident, $body:ident) => {
        mod $name {
            use super::*;
            #[tokio::test]
            async fn sqlite() {
                $body($crate::helpers::Backend::Sqlite).await;
            }
            #[tokio::test]
            async fn postgres() {
                $body($crate::helpers::Backend::Postgres).await;
            }
        }
    };
}
