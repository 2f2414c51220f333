//! The authorization walk (#7): every route of the API, and `/metrics`, called by each kind of
//! caller, against an explicit table of who may call what. The table must cover exactly the
//! routes of the OpenAPI document: a new route fails here until it is classified, and a route
//! that is gone fails here until it leaves the table.
//!
//! Path parameters name objects of project P (its dataset, a query, a label of its member), so
//! an annotator of another project must be refused, and so must a member taken off P, the
//! token of a deactivated account, a member only of an archived project on P's dataset, and a
//! member under P's gold threshold (paused, or only flagged: the walk runs both ways) wherever
//! the crowd rules apply. A refused caller gets 401 (anonymous) or 403, or 404 where the handler hides
//! what is not the caller's (someone else's label); an allowed caller reaches the handler's
//! work: a 2xx, or a 4xx other than 401/403 that the route documents for the body sent (bodies
//! are often `{}`). Nobody gets a 5xx. It runs on SQLite and PostgreSQL; run with
//! `--nocapture` for the matrix.

use crate::both_backends;
use crate::helpers::*;
use reqwest::{Method, StatusCode};
use serde_json::{Value, json};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The kinds of caller, in the matrix's column order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Caller {
    /// No cookie, no token.
    Anonymous,
    /// An annotator who is a member of P (session cookie).
    Member,
    /// The member's API token (`POST /api/v1/tokens`: any account may make one).
    MemberToken,
    /// An annotator who is a member of Q only (session cookie).
    Outsider,
    /// A member of P under its gold filter's threshold (session cookie): paused in the walk
    /// where P pauses, only flagged in the one where it does not.
    Judged,
    /// An annotator who labelled in P, then was taken off it (session cookie).
    Removed,
    /// The API token of a member of P whose account was deactivated since.
    Deactivated,
    /// A member only of an archived project on P's dataset (session cookie).
    Archived,
    /// The admin's session cookie.
    Admin,
    /// The admin's API token.
    AdminToken,
}

use Caller::*;

const CALLERS: [Caller; 10] = [
    Anonymous,
    Member,
    MemberToken,
    Outsider,
    Judged,
    Removed,
    Deactivated,
    Archived,
    Admin,
    AdminToken,
];

impl Caller {
    fn column(self) -> &'static str {
        match self {
            Anonymous => "anon",
            Member => "member",
            MemberToken => "m-token",
            Outsider => "other",
            Judged => "judged",
            Removed => "removed",
            Deactivated => "deact",
            Archived => "archived",
            Admin => "admin",
            AdminToken => "a-token",
        }
    }

    /// Account name and password of the cookie callers (for throwaway sessions).
    fn account(self) -> Option<(&'static str, &'static str)> {
        match self {
            Member => Some(("member", "annotator-pw")),
            Outsider => Some(("outsider", "annotator-pw")),
            Judged => Some(("judged", "annotator-pw")),
            Archived => Some(("archived", "annotator-pw")),
            Removed => Some(("removed", "annotator-pw")),
            Admin => Some(("admin", ADMIN_PASSWORD)),
            _ => None,
        }
    }
}

/// Who may call a route.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Who {
    /// Everyone, anonymous callers too.
    Public,
    /// Any logged-in account.
    User,
    /// Admins, and members of the project the ids belong to.
    Members,
    /// Admins, and members the query was handed to (the member, not the judged annotator).
    Seen,
    /// Only the member the query was handed to: labels and skips follow the crowd rules, which
    /// bind admins too (their answers go to gold and examples).
    Holder,
    /// Admins only.
    Admins,
    /// Only the account that owns the object; the others are told it does not exist (404).
    Owner,
}

impl Who {
    fn allows(self, c: Caller) -> bool {
        match self {
            Who::Public => true,
            Who::User => !matches!(c, Anonymous | Deactivated),
            Who::Members => matches!(c, Member | MemberToken | Judged | Admin | AdminToken),
            Who::Seen => matches!(c, Member | MemberToken | Admin | AdminToken),
            Who::Holder => matches!(c, Member | MemberToken),
            Who::Admins => matches!(c, Admin | AdminToken),
            Who::Owner => matches!(c, Member | MemberToken),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Who::Public => "public",
            Who::User => "user",
            Who::Members => "members",
            Who::Seen => "seen",
            Who::Holder => "holder",
            Who::Admins => "admins",
            Who::Owner => "owner",
        }
    }

    /// The status a refused caller must get.
    fn refusal(self, c: Caller) -> StatusCode {
        match (self, c) {
            (_, Anonymous) => StatusCode::UNAUTHORIZED,
            (_, Deactivated) => StatusCode::FORBIDDEN,
            (Who::Owner, _) => StatusCode::NOT_FOUND,
            _ => StatusCode::FORBIDDEN,
        }
    }
}

/// What a path parameter names. The `Fresh` ones are made anew for every caller, so that a
/// destructive call of one caller leaves the next caller's check intact.
#[derive(Clone, Copy, Debug)]
enum Id {
    /// P's dataset (the demo dataset).
    Dataset,
    Project,
    /// A query of P the member has labelled.
    Query,
    /// The member's number for that query, whoever calls.
    MemberQueryNumber,
    /// The member's label on that query.
    Label,
    /// The member's account.
    User,
    /// A reward model trained on P's labels.
    RewardModel,
    /// An online run (its project), the member is a member of it.
    OnlineRun,
    /// A policy run on P's dataset.
    PolicyRun,
    /// A throwaway dataset with a project the member is in.
    FreshDataset,
    /// A throwaway annotator who is a member of P.
    FreshMember,
    /// A fresh label of the member on a query of P.
    FreshLabel,
    /// A fresh API token of the member.
    FreshToken,
}

enum Body {
    None,
    Json(Value),
    Text(&'static str),
}

struct Route {
    method: &'static str,
    /// The OpenAPI path (or a non-API path such as `/metrics`).
    path: &'static str,
    who: Who,
    /// Overrides of the parameters' default ids (see [`default_id`]).
    params: Vec<(&'static str, Id)>,
    query: &'static str,
    body: Body,
    /// The call ends the session it is made with: cookie callers use a throwaway one.
    ends_session: bool,
}

fn route(method: &'static str, path: &'static str, who: Who) -> Route {
    Route {
        method,
        path,
        who,
        params: Vec::new(),
        query: "",
        body: Body::None,
        ends_session: false,
    }
}

impl Route {
    fn json(mut self, v: Value) -> Self {
        self.body = Body::Json(v);
        self
    }
    fn text(mut self, t: &'static str) -> Self {
        self.body = Body::Text(t);
        self
    }
    fn query(mut self, q: &'static str) -> Self {
        self.query = q;
        self
    }
    fn param(mut self, name: &'static str, id: Id) -> Self {
        self.params.push((name, id));
        self
    }
    fn ends_session(mut self) -> Self {
        self.ends_session = true;
        self
    }
}

/// `{id}` names the object of the path's first segment.
fn default_id(path: &str) -> Id {
    let first = path
        .trim_start_matches("/api/v1/")
        .split('/')
        .next()
        .unwrap_or_default();
    match first {
        "datasets" => Id::Dataset,
        "projects" => Id::Project,
        "queries" => Id::Query,
        "labels" => Id::Label,
        "users" => Id::User,
        "reward-models" => Id::RewardModel,
        "online-runs" => Id::OnlineRun,
        "policies" => Id::PolicyRun,
        other => panic!("{path}: say which object `{{id}}` names ({other})"),
    }
}

/// The expected table: every route, who may call it, and a plausible request. Bodies may be
/// `{}` where the handler checks the caller before it reads the body (an `Admin` extractor
/// comes first); `POST .../labels` checks membership in the handler, after the body is parsed,
/// so it gets a valid label.
fn table() -> Vec<Route> {
    use Who::*;
    vec![
        // Accounts and sessions.
        route("post", "/api/v1/auth/login", Public).json(json!({})),
        route("get", "/api/v1/me", User),
        route("post", "/api/v1/tokens", User).json(json!({"name": "authz"})),
        route("get", "/api/v1/tokens", User),
        // `{}` is refused (422) after the caller is known: nobody's password changes here.
        route("post", "/api/v1/me/password", User).json(json!({})),
        route("get", "/api/v1/users", Admins),
        route("post", "/api/v1/users", Admins).json(json!({})),
        route("patch", "/api/v1/users/{id}", Admins).json(json!({})),
        // Datasets.
        route("get", "/api/v1/datasets", Admins),
        route("post", "/api/v1/datasets", Admins).json(json!({})),
        route("get", "/api/v1/datasets/{id}", Members),
        route("get", "/api/v1/datasets/{id}/segments", Admins).query("start=0&length=5"),
        route("put", "/api/v1/datasets/{id}/proposals", Admins).json(json!({"proposals": []})),
        // Projects.
        route("get", "/api/v1/projects", User),
        route("post", "/api/v1/projects", Admins).json(json!({})),
        route("get", "/api/v1/projects/{id}", Members),
        route("patch", "/api/v1/projects/{id}", Admins).json(json!({})),
        route("post", "/api/v1/projects/{id}/members", Admins).json(json!({"name": "member"})),
        route("get", "/api/v1/projects/{id}/people", Admins),
        route("get", "/api/v1/projects/{id}/timeline", Admins),
        route("get", "/api/v1/projects/{id}/expert-queue", Admins),
        route("post", "/api/v1/markdown", Admins).json(json!({"markdown": "*hi*"})),
        route("post", "/api/v1/projects/{id}/candidates", Admins)
            .json(json!({"candidates": [], "take": 1})),
        // The annotator's queue and labels.
        route("get", "/api/v1/projects/{id}/next", Members),
        route("get", "/api/v1/queries/{id}", Seen),
        route("get", "/api/v1/users/{id}/queries/{number}", Admins)
            .param("number", Id::MemberQueryNumber),
        route("get", "/api/v1/queries/{id}/segments", Seen),
        route("post", "/api/v1/queries/{id}/labels", Holder).json(json!({"label": [1, 0]})),
        route("post", "/api/v1/queries/{id}/skip", Holder),
        route("get", "/api/v1/projects/{id}/labels", Members),
        route("get", "/api/v1/projects/{id}/examples", Members),
        // Crowd and quality.
        route("get", "/api/v1/projects/{id}/agreement", Admins),
        route("get", "/api/v1/projects/{id}/quality", Admins),
        route("get", "/api/v1/projects/{id}/gold", Admins),
        route("put", "/api/v1/projects/{id}/gold", Admins).json(json!({"gold": []})),
        route("post", "/api/v1/projects/{id}/gold/import", Admins).text(""),
        route("put", "/api/v1/projects/{id}/examples", Admins).json(json!({"examples": []})),
        route("post", "/api/v1/projects/{id}/examples", Admins).json(json!({})),
        route("post", "/api/v1/projects/{id}/labels/import", Admins).text(""),
        route("get", "/api/v1/projects/{id}/export", Admins),
        // Reward models.
        route("get", "/api/v1/reward-models", Admins),
        route("post", "/api/v1/reward-models", Admins).json(json!({})),
        route("get", "/api/v1/reward-models/{id}", Admins),
        route("get", "/api/v1/reward-models/{id}/artifact", Admins),
        route("post", "/api/v1/reward-models/{id}/predict", Admins).json(json!({})),
        route("get", "/api/v1/reward-models/{id}/relabel", Admins).query("format=npz"),
        // Policy runs.
        route("get", "/api/v1/policies", Admins),
        route("post", "/api/v1/policies", Admins).json(json!({})),
        route("get", "/api/v1/policies/{id}", Admins),
        route("get", "/api/v1/policies/{id}/artifact", Admins),
        // Online runs.
        route("post", "/api/v1/online-runs", Admins).json(json!({})),
        route("get", "/api/v1/online-runs/{id}", Admins),
        route("post", "/api/v1/online-runs/{id}/segments", Admins).json(json!({"segments": []})),
        route("get", "/api/v1/online-runs/{id}/labels", Admins),
        // Outside the API.
        route("get", "/metrics", Admins),
        // Destructive: last, and on throwaway objects or sessions.
        route("post", "/api/v1/reward-models/{id}/cancel", Admins),
        route("post", "/api/v1/policies/{id}/cancel", Admins),
        route("delete", "/api/v1/labels/{id}", Owner).param("id", Id::FreshLabel),
        route("delete", "/api/v1/tokens/{id}", Owner).param("id", Id::FreshToken),
        route("delete", "/api/v1/projects/{id}/members/{user_id}", Admins)
            .param("user_id", Id::FreshMember),
        route("delete", "/api/v1/datasets/{id}", Admins).param("id", Id::FreshDataset),
        route("post", "/api/v1/auth/logout", Public).ends_session(),
    ]
}

/// The fixtures and a client per caller.
struct World {
    app: TestApp,
    anonymous: reqwest::Client,
    member: reqwest::Client,
    outsider: reqwest::Client,
    judged: reqwest::Client,
    archived: reqwest::Client,
    removed: reqwest::Client,
    deactivated_token: String,
    /// No cookie store: for the bearer tokens.
    plain: reqwest::Client,
    member_token: String,
    admin_token: String,
    member_id: i64,
    /// The account behind each annotator caller: they know queries by their own numbers
    /// (`crowd::handles`), admins by the real ids.
    accounts: Vec<(Caller, i64)>,
    dataset: i64,
    project: i64,
    query: i64,
    label: i64,
    reward_model: i64,
    online_run: i64,
    policy_run: i64,
    npz: PathBuf,
    serial: AtomicUsize,
}

async fn ok(c: &reqwest::Client, url: String, body: Value, want: StatusCode) -> Value {
    let (s, v) = post(c, url.clone(), body).await;
    assert_eq!(s, want, "POST {url}: {v}");
    v
}

fn id(v: &Value, field: &str) -> i64 {
    v[field]
        .as_i64()
        .unwrap_or_else(|| panic!("no `{field}` in {v}"))
}

/// A small dataset file (4 episodes of 50 steps, obs 3, act 2), written without Python.
fn write_npz(path: &std::path::Path) {
    let n = 200;
    let obs: Vec<f32> = (0..n * 3).map(|i| (i % 17) as f32 * 0.1).collect();
    let act: Vec<f32> = (0..n * 2).map(|i| (i % 5) as f32 * 0.2 - 0.4).collect();
    let rew: Vec<f32> = (0..n).map(|i| i as f32 * 0.01).collect();
    let terminals = vec![false; n];
    let timeouts: Vec<bool> = (0..n).map(|i| i % 50 == 49).collect();
    server::dataset::relabel::write_new(
        path,
        &server::dataset::relabel::Arrays {
            observations: &obs,
            obs_shape: &[3],
            frames_u8: None,
            actions: &act,
            act_dim: 2,
            rewards: &rew,
            terminals: &terminals,
            timeouts: &timeouts,
            qpos: None,
            qvel: None,
        },
    )
    .expect("write the NPZ fixture");
}

impl World {
    async fn build(backend: Backend, pause_below: bool) -> World {
        let app = spawn(backend).await;
        let npz = app.dir.path().join("small.npz");
        write_npz(&npz);

        // P on the demo dataset; Q on a dataset of its own, so Q's annotator reaches none of
        // P's objects through a shared dataset either.
        let dataset = id(&app.demo_project().await, "dataset_id");
        let p = ok(
            &app.admin,
            app.at("/api/v1/projects"),
            json!({"name": "P", "dataset_id": dataset, "segment_length": 10,
                "num_queries": 40, "overlap": 1, "seed": 1,
                "quality": {"gold_rate": 0.3, "min_gold": 1, "accuracy_threshold": 0.7,
                    "pause_below": pause_below}}),
            StatusCode::CREATED,
        )
        .await;
        let project = id(&p, "id");
        let (s, other) = upload(&app, &npz, "other").await;
        assert_eq!(s, StatusCode::CREATED, "{other}");
        let q = ok(
            &app.admin,
            app.at("/api/v1/projects"),
            json!({"name": "Q", "dataset_id": id(&other, "id"), "segment_length": 10,
                "num_queries": 5}),
            StatusCode::CREATED,
        )
        .await;
        // Overlap 1: the member's labelled queries are never handed to anyone else (the admin's
        // own `next` in the walk included), so only the member holds them.
        // Two gold queries, answered [1, 0] by the expert: the member agrees, the judged
        // annotator does not.
        let mut gold = Vec::new();
        let mut after = String::new();
        for _ in 0..2 {
            let (_, n) = get(
                &app.admin,
                app.at(&format!("/api/v1/projects/{project}/expert-queue{after}")),
            )
            .await;
            let q = id(&n["query"], "id");
            gold.push(json!({"query_id": q, "label": [1, 0]}));
            after = format!("?after={q}");
        }
        app.put_gold(project, json!(gold)).await;
        let member = app.annotator("member", &[project]).await;
        let outsider = app.annotator("outsider", &[id(&q, "id")]).await;
        let outsider_id = i64::from(app.user_id(&outsider).await);
        let member_id = id(&get(&member, app.at("/api/v1/me")).await.1, "id");
        let judged = app.annotator("judged", &[project]).await;
        let judged_id = app.user_id(&judged).await;
        let mut seen_by_judged = BTreeSet::new();
        for _ in 0..40 {
            let (_, n) = get(&judged, app.at(&format!("/api/v1/projects/{project}/next"))).await;
            if n["paused"] == true {
                break;
            }
            let q = id(&n["query"], "id");
            seen_by_judged.insert(i64::from(app.handles.open(judged_id, q as i32).unwrap()));
            ok(
                &judged,
                app.at(&format!("/api/v1/queries/{q}/labels")),
                json!({"label": [0, 1]}),
                StatusCode::CREATED,
            )
            .await;
        }
        let (_, n) = get(&judged, app.at(&format!("/api/v1/projects/{project}/next"))).await;
        // Paused, or flagged and out of gold: nothing left to do either way.
        assert_eq!(n["paused"], true, "the gold filter stopped them: {n}");
        // A member of an archived project on P's dataset only.
        let a = ok(
            &app.admin,
            app.at("/api/v1/projects"),
            json!({"name": "A", "dataset_id": dataset, "segment_length": 10, "num_queries": 3}),
            StatusCode::CREATED,
        )
        .await;
        let archived = app.annotator("archived", &[id(&a, "id")]).await;
        let archived_id = i64::from(app.user_id(&archived).await);
        let r = app
            .admin
            .patch(app.at(&format!("/api/v1/projects/{}", id(&a, "id"))))
            .json(&json!({"archived": true}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::OK);
        // Labelled in P, then taken off it.
        let removed = app.annotator("removed", &[project]).await;
        let (_, n) = get(
            &removed,
            app.at(&format!("/api/v1/projects/{project}/next")),
        )
        .await;
        let removed_id = id(&get(&removed, app.at("/api/v1/me")).await.1, "id");
        assert!(n["query"].is_object(), "{n}");
        let r = app
            .admin
            .delete(app.at(&format!("/api/v1/projects/{project}/members/{removed_id}")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::NO_CONTENT);
        // A token made while active, then the account deactivated.
        let gone = app.annotator("gone", &[project]).await;
        let deactivated_token = ok(
            &gone,
            app.at("/api/v1/tokens"),
            json!({}),
            StatusCode::CREATED,
        )
        .await["token"]
            .as_str()
            .unwrap()
            .to_owned();
        let gone_id = id(&get(&gone, app.at("/api/v1/me")).await.1, "id");
        let r = app
            .admin
            .patch(app.at(&format!("/api/v1/users/{gone_id}")))
            .json(&json!({"active": false}))
            .send()
            .await
            .unwrap();
        assert!(r.status().is_success(), "{}", r.status());

        let member_token = ok(
            &member,
            app.at("/api/v1/tokens"),
            json!({}),
            StatusCode::CREATED,
        )
        .await["token"]
            .as_str()
            .unwrap()
            .to_owned();
        let admin_token = ok(
            &app.admin,
            app.at("/api/v1/tokens"),
            json!({}),
            StatusCode::CREATED,
        )
        .await["token"]
            .as_str()
            .unwrap()
            .to_owned();

        let mut world = World {
            app,
            anonymous: client(),
            member,
            outsider,
            judged,
            archived,
            removed,
            deactivated_token,
            plain: reqwest::Client::new(),
            member_token,
            admin_token,
            member_id,
            accounts: vec![
                (Member, member_id),
                (MemberToken, member_id),
                (Outsider, outsider_id),
                (Judged, i64::from(judged_id)),
                (Archived, archived_id),
                (Removed, removed_id),
                (Deactivated, gone_id),
            ],
            dataset,
            project,
            query: 0,
            label: 0,
            reward_model: 0,
            online_run: 0,
            policy_run: 0,
            npz,
            serial: AtomicUsize::new(0),
        };

        // The member labels a few queries: the first the judged annotator never saw is the
        // query and label the paths name, all of them train the reward model. Their labels
        // count once they met gold.
        for i in 0..40 {
            let (label, query) = world.member_label().await;
            let query = i64::from(
                world
                    .app
                    .handles
                    .open(member_id as i32, query as i32)
                    .unwrap(),
            );
            if world.query == 0 && !seen_by_judged.contains(&query) {
                (world.label, world.query) = (label, query);
            }
            let app = &world.app;
            let (_, r) = get(
                &app.admin,
                app.at(&format!("/api/v1/projects/{project}/quality")),
            )
            .await;
            let counted = r["annotators"].as_array().is_some_and(|a| {
                a.iter()
                    .any(|a| a["name"] == "member" && a["counted"] == true)
            });
            if i >= 5 && counted && world.query != 0 {
                break;
            }
        }
        assert_ne!(
            world.query, 0,
            "the member labelled only what the judged one saw"
        );
        let app = &world.app;
        let run = ok(
            &app.admin,
            app.at("/api/v1/reward-models"),
            json!({"project_id": project, "kind": "mlp", "settings": {"epochs": 2,
                "ensemble_size": 1, "mlp": {"hidden": [8]}}}),
            StatusCode::ACCEPTED,
        )
        .await;
        world.reward_model = id(&run, "id");
        // Trained weights make the artifact / predict / relabel calls real ones; a run that
        // does not finish in time still leaves the authorization to check (404 is allowed).
        let url = app.at(&format!("/api/v1/reward-models/{}", world.reward_model));
        let mut status = String::new();
        for _ in 0..240 {
            status = get(&app.admin, url.clone()).await.1["status"]
                .as_str()
                .unwrap_or_default()
                .to_owned();
            if ["succeeded", "failed", "cancelled"].contains(&status.as_str()) {
                break;
            }
            tokio::time::sleep(std::time::Duration::from_millis(250)).await;
        }
        println!("reward model {}: {status}", world.reward_model);
        let run = ok(
            &app.admin,
            app.at("/api/v1/policies"),
            json!({"dataset_id": world.dataset, "algo": "bc", "steps": 5,
                "settings": {"hidden": [8], "batch_size": 8}}),
            StatusCode::ACCEPTED,
        )
        .await;
        world.policy_run = id(&run, "id");

        let run = ok(
            &app.admin,
            app.at("/api/v1/online-runs"),
            json!({"name": "online", "obs_dim": 3, "act_dim": 2, "segment_length": 5}),
            StatusCode::CREATED,
        )
        .await;
        world.online_run = id(&run, "project_id");
        let r = app
            .admin
            .post(app.at(&format!("/api/v1/projects/{}/members", world.online_run)))
            .json(&json!({"name": "member"}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::NO_CONTENT);
        world
    }

    /// The member labels their next query of P: (label id, query id).
    async fn member_label(&self) -> (i64, i64) {
        let app = &self.app;
        let (s, next) = get(
            &self.member,
            app.at(&format!("/api/v1/projects/{}/next", self.project)),
        )
        .await;
        assert_eq!(s, StatusCode::OK, "{next}");
        let query = id(&next["query"], "id");
        let label = ok(
            &self.member,
            app.at(&format!("/api/v1/queries/{query}/labels")),
            json!({"label": [1, 0]}),
            StatusCode::CREATED,
        )
        .await;
        (id(&label, "id"), query)
    }

    async fn resolve(&self, what: Id, caller: Caller) -> i64 {
        let app = &self.app;
        let n = self.serial.fetch_add(1, Ordering::Relaxed);
        match what {
            Id::Dataset => self.dataset,
            Id::Project => self.project,
            // The caller's own number for the query (the real id for admins and strangers).
            Id::Query => match self.accounts.iter().find(|(c, _)| *c == caller) {
                Some((_, user)) => {
                    i64::from(self.app.handles.seal(*user as i32, self.query as i32))
                }
                None => self.query,
            },
            Id::MemberQueryNumber => i64::from(
                self.app
                    .handles
                    .seal(self.member_id as i32, self.query as i32),
            ),
            Id::Label => self.label,
            Id::User => self.member_id,
            Id::RewardModel => self.reward_model,
            Id::OnlineRun => self.online_run,
            Id::PolicyRun => self.policy_run,
            Id::FreshDataset => {
                let (s, d) = upload(app, &self.npz, &format!("throwaway-{n}")).await;
                assert_eq!(s, StatusCode::CREATED, "{d}");
                let p = ok(
                    &app.admin,
                    app.at("/api/v1/projects"),
                    json!({"name": format!("throwaway-{n}"), "dataset_id": id(&d, "id"),
                        "segment_length": 10, "num_queries": 3}),
                    StatusCode::CREATED,
                )
                .await;
                let r = app
                    .admin
                    .post(app.at(&format!("/api/v1/projects/{}/members", id(&p, "id"))))
                    .json(&json!({"name": "member"}))
                    .send()
                    .await
                    .unwrap();
                assert_eq!(r.status(), StatusCode::NO_CONTENT);
                id(&d, "id")
            }
            Id::FreshMember => {
                let u = ok(
                    &app.admin,
                    app.at("/api/v1/users"),
                    json!({"name": format!("leaver-{n}"), "password": "annotator-pw",
                        "projects": [self.project]}),
                    StatusCode::CREATED,
                )
                .await;
                id(&u, "id")
            }
            Id::FreshLabel => self.member_label().await.0,
            Id::FreshToken => id(
                &ok(
                    &self.member,
                    app.at("/api/v1/tokens"),
                    json!({"name": format!("throwaway-{n}")}),
                    StatusCode::CREATED,
                )
                .await,
                "id",
            ),
        }
    }

    /// The route's URL with its parameters filled in (fresh objects made now).
    async fn url(&self, r: &Route, caller: Caller) -> String {
        let mut path = r.path.to_owned();
        while let Some(open) = path.find('{') {
            let close = open + path[open..].find('}').expect("a closing brace");
            let name = &path[open + 1..close];
            let what = r
                .params
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, id)| *id)
                .unwrap_or_else(|| {
                    assert_eq!(name, "id", "{}: say what `{{{name}}}` names", r.path);
                    default_id(r.path)
                });
            let value = self.resolve(what, caller).await.to_string();
            path.replace_range(open..=close, &value);
        }
        if !r.query.is_empty() {
            path = format!("{path}?{}", r.query);
        }
        self.app.at(&path)
    }

    /// Sends the route's request as `caller`. Browser-like callers send their own origin, so
    /// cookie writes pass the CSRF check and it is the authorization that is tested.
    async fn call(&self, r: &Route, caller: Caller) -> (StatusCode, String) {
        let url = self.url(r, caller).await;
        let throwaway;
        let (c, token) = match caller {
            Anonymous => (&self.anonymous, None),
            Member | Outsider | Judged | Removed | Archived | Admin if r.ends_session => {
                let (name, pw) = caller.account().unwrap();
                throwaway = login(&self.app.url, name, pw).await;
                (&throwaway, None)
            }
            Member => (&self.member, None),
            Outsider => (&self.outsider, None),
            Judged => (&self.judged, None),
            Archived => (&self.archived, None),
            Removed => (&self.removed, None),
            Deactivated => (&self.plain, Some(&self.deactivated_token)),
            Admin => (&self.app.admin, None),
            MemberToken => (&self.plain, Some(&self.member_token)),
            AdminToken => (&self.plain, Some(&self.admin_token)),
        };
        let method = Method::from_bytes(r.method.to_uppercase().as_bytes()).unwrap();
        let mut req = c.request(method, url);
        req = match token {
            Some(t) => req.bearer_auth(t),
            None => req.header("origin", &self.app.url),
        };
        req = match &r.body {
            Body::None => req,
            Body::Json(v) => req.json(v),
            Body::Text(t) => req.header("content-type", "application/x-ndjson").body(*t),
        };
        let resp = req.send().await.unwrap();
        let status = resp.status();
        (status, resp.text().await.unwrap_or_default())
    }
}

both_backends!(every_route_refuses_whom_it_should, walk);

/// The walk where P pauses those under its threshold, then the one where it only flags them.
async fn walk(backend: Backend) {
    for pause_below in [true, false] {
        walk_once(backend, pause_below).await;
    }
}

async fn walk_once(backend: Backend, pause_below: bool) {
    println!("P pauses those under the threshold: {pause_below}");
    let world = World::build(backend, pause_below).await;
    let app = &world.app;
    let table = table();

    // The table covers the document exactly.
    let doc: Value = get(&client(), app.at("/api/openapi.json")).await.1;
    let documented: BTreeSet<(String, String)> = doc["paths"]
        .as_object()
        .expect("paths")
        .iter()
        .flat_map(|(path, item)| {
            item.as_object()
                .expect("path item")
                .keys()
                .map(move |m| (m.clone(), path.clone()))
        })
        .collect();
    let mut listed = BTreeSet::new();
    for r in &table {
        assert!(
            listed.insert((r.method.to_owned(), r.path.to_owned())),
            "{} {} is in the table twice",
            r.method,
            r.path
        );
    }
    let listed_api: BTreeSet<_> = listed
        .iter()
        .filter(|(_, p)| p.starts_with("/api/"))
        .cloned()
        .collect();
    let unclassified: Vec<_> = documented.difference(&listed_api).collect();
    let gone: Vec<_> = listed_api.difference(&documented).collect();
    assert!(
        unclassified.is_empty() && gone.is_empty(),
        "the authorization table is out of date:\n  routes it does not classify (add them to \
         `table()`): {unclassified:?}\n  routes it names that the API does not have: {gone:?}"
    );

    // The walk.
    let mut matrix = String::new();
    let width = table
        .iter()
        .map(|r| r.method.len() + 1 + r.path.len())
        .max()
        .unwrap();
    let _ = write!(matrix, "\n{:width$}  {:7}", "route", "who");
    for c in CALLERS {
        let _ = write!(matrix, " {:>7}", c.column());
    }
    matrix.push('\n');
    let mut failures = Vec::new();
    let (mut allowed_calls, mut refused_calls) = (0, 0);
    for r in &table {
        let what = format!("{} {}", r.method.to_uppercase(), r.path);
        let _ = write!(matrix, "{what:width$}  {:7}", r.who.name());
        for caller in CALLERS {
            let (status, body) = world.call(r, caller).await;
            let allowed = r.who.allows(caller);
            let good = if status.is_server_error() {
                false
            } else if allowed {
                allowed_calls += 1;
                status.is_success()
                    || (status != StatusCode::UNAUTHORIZED
                        && status != StatusCode::FORBIDDEN
                        && answers_documented(&doc, r, status))
            } else {
                refused_calls += 1;
                status == r.who.refusal(caller)
            };
            if !good {
                let want = if allowed {
                    "a 2xx, or a 4xx the route documents other than 401/403".to_owned()
                } else {
                    r.who.refusal(caller).as_u16().to_string()
                };
                failures.push(format!(
                    "{what} as {:?}: got {status}, want {want}: {}",
                    caller,
                    body.chars().take(200).collect::<String>()
                ));
            }
            let mark = if good { ' ' } else { '!' };
            let _ = write!(matrix, " {:>6}{mark}", status.as_u16());
        }
        matrix.push('\n');
    }
    let _ = writeln!(
        matrix,
        "{} routes x {} callers: {allowed_calls} allowed calls, {refused_calls} refused, {} wrong (!)",
        table.len(),
        CALLERS.len(),
        failures.len()
    );
    println!("{matrix}");
    assert!(
        failures.is_empty(),
        "authorization is not what the table says:\n{}",
        failures.join("\n")
    );

    // What the lists show follows the same rule.
    let names = |v: Value| -> Vec<String> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|p| p["name"].as_str().unwrap().to_owned())
            .collect()
    };
    let mine = names(get(&world.member, app.at("/api/v1/projects")).await.1);
    assert!(
        mine.contains(&"P".to_owned()) && !mine.contains(&"Q".to_owned()),
        "{mine:?}"
    );
    let theirs = names(get(&world.outsider, app.at("/api/v1/projects")).await.1);
    assert_eq!(theirs, ["Q"]);
    let archived = names(get(&world.archived, app.at("/api/v1/projects")).await.1);
    assert!(
        archived.is_empty(),
        "an archived project is listed: {archived:?}"
    );
}

/// Whether the OpenAPI document lists `status` among the route's answers.
fn answers_documented(doc: &Value, r: &Route, status: StatusCode) -> bool {
    doc["paths"][r.path][r.method]["responses"]
        .get(status.as_u16().to_string())
        .is_some()
}
