//! The OpenAPI document at `/api/openapi.json`: public, complete (every API route), its paths
//! the real URLs, and self-consistent (references, tags, security, required fields).

use crate::helpers::*;
use reqwest::StatusCode;
use serde_json::Value;
use std::collections::BTreeSet;

/// Every route of `api_router`, written out so that a route that loses its handler or its
/// `#[utoipa::path]` fails here. New routes belong in this list too.
const ROUTES: &[(&str, &str)] = &[
    ("post", "/api/v1/auth/login"),
    ("post", "/api/v1/auth/logout"),
    ("get", "/api/v1/me"),
    ("post", "/api/v1/me/password"),
    ("post", "/api/v1/tokens"),
    ("get", "/api/v1/tokens"),
    ("delete", "/api/v1/tokens/{id}"),
    ("get", "/api/v1/users"),
    ("post", "/api/v1/users"),
    ("patch", "/api/v1/users/{id}"),
    ("get", "/api/v1/datasets"),
    ("post", "/api/v1/datasets"),
    ("get", "/api/v1/datasets/{id}"),
    ("delete", "/api/v1/datasets/{id}"),
    ("get", "/api/v1/datasets/{id}/segments"),
    ("put", "/api/v1/datasets/{id}/proposals"),
    ("get", "/api/v1/projects"),
    ("post", "/api/v1/projects"),
    ("get", "/api/v1/projects/{id}"),
    ("patch", "/api/v1/projects/{id}"),
    ("post", "/api/v1/projects/{id}/members"),
    ("delete", "/api/v1/projects/{id}/members/{user_id}"),
    ("get", "/api/v1/projects/{id}/people"),
    ("get", "/api/v1/projects/{id}/timeline"),
    ("get", "/api/v1/projects/{id}/expert-queue"),
    ("post", "/api/v1/markdown"),
    ("get", "/api/v1/projects/{id}/next"),
    ("get", "/api/v1/projects/{id}/labels"),
    ("get", "/api/v1/projects/{id}/agreement"),
    ("get", "/api/v1/projects/{id}/quality"),
    ("get", "/api/v1/projects/{id}/gold"),
    ("put", "/api/v1/projects/{id}/gold"),
    ("post", "/api/v1/projects/{id}/gold/import"),
    ("get", "/api/v1/projects/{id}/examples"),
    ("put", "/api/v1/projects/{id}/examples"),
    ("post", "/api/v1/projects/{id}/examples"),
    ("post", "/api/v1/projects/{id}/labels/import"),
    ("get", "/api/v1/projects/{id}/export"),
    ("get", "/api/v1/queries/{id}"),
    ("get", "/api/v1/queries/{id}/segments"),
    ("post", "/api/v1/queries/{id}/labels"),
    ("delete", "/api/v1/labels/{id}"),
    ("post", "/api/v1/queries/{id}/skip"),
    ("get", "/api/v1/reward-models"),
    ("post", "/api/v1/reward-models"),
    ("get", "/api/v1/reward-models/{id}"),
    ("post", "/api/v1/reward-models/{id}/cancel"),
    ("get", "/api/v1/reward-models/{id}/artifact"),
    ("post", "/api/v1/reward-models/{id}/predict"),
    ("get", "/api/v1/reward-models/{id}/relabel"),
    ("get", "/api/v1/policies"),
    ("post", "/api/v1/policies"),
    ("get", "/api/v1/policies/{id}"),
    ("post", "/api/v1/policies/{id}/cancel"),
    ("get", "/api/v1/policies/{id}/artifact"),
    ("post", "/api/v1/projects/{id}/candidates"),
    ("post", "/api/v1/online-runs"),
    ("get", "/api/v1/online-runs/{id}"),
    ("post", "/api/v1/online-runs/{id}/segments"),
    ("get", "/api/v1/online-runs/{id}/labels"),
];

/// The operations anyone may call.
const PUBLIC: &[(&str, &str)] = &[
    ("post", "/api/v1/auth/login"),
    ("post", "/api/v1/auth/logout"),
];

const METHODS: [&str; 5] = ["get", "put", "post", "delete", "patch"];

fn operations(doc: &Value) -> Vec<(String, String, &Value)> {
    let mut out = Vec::new();
    for (path, item) in doc["paths"].as_object().expect("paths") {
        for (method, op) in item.as_object().expect("path item") {
            assert!(METHODS.contains(&method.as_str()), "{method} {path}");
            out.push((method.clone(), path.clone(), op));
        }
    }
    out
}

fn collect_refs<'a>(v: &'a Value, out: &mut Vec<&'a str>) {
    match v {
        Value::Object(m) => {
            if let Some(Value::String(r)) = m.get("$ref") {
                out.push(r);
            }
            m.values().for_each(|v| collect_refs(v, out));
        }
        Value::Array(a) => a.iter().for_each(|v| collect_refs(v, out)),
        _ => {}
    }
}

fn required(doc: &Value, schema: &str) -> BTreeSet<String> {
    doc["components"]["schemas"][schema]["required"]
        .as_array()
        .unwrap_or_else(|| panic!("{schema} has no required fields"))
        .iter()
        .map(|v| v.as_str().unwrap().to_owned())
        .collect()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|s| (*s).to_owned()).collect()
}

fn json_ref<'a>(content: &'a Value, what: &str) -> &'a str {
    content["content"]["application/json"]["schema"]["$ref"]
        .as_str()
        .unwrap_or_else(|| panic!("{what}: no JSON schema reference in {content}"))
}

#[tokio::test]
async fn openapi_document_covers_the_api() {
    let app = spawn(Backend::Sqlite).await;
    // Public: no cookie, no token.
    let r = client()
        .get(app.at("/api/openapi.json"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    assert!(
        r.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("application/json")
    );
    let doc: Value = r.json().await.expect("the document is JSON");
    assert!(
        doc["openapi"].as_str().unwrap().starts_with("3."),
        "{}",
        doc["openapi"]
    );
    // The CLI prints the same document.
    let printed: Value = serde_json::from_str(&server::routes::api_document_json()).unwrap();
    assert_eq!(printed, doc);

    let ops = operations(&doc);
    let documented: BTreeSet<(String, String)> =
        ops.iter().map(|(m, p, _)| (m.clone(), p.clone())).collect();
    for (method, path) in ROUTES {
        assert!(
            documented.contains(&(method.to_string(), path.to_string())),
            "{method} {path} is not in the document"
        );
    }

    let schemas = doc["components"]["schemas"].as_object().expect("schemas");
    let schemes = doc["components"]["securitySchemes"]
        .as_object()
        .expect("security schemes");
    assert_eq!(schemes["bearer"]["type"], "http");
    assert_eq!(schemes["bearer"]["scheme"], "bearer");
    assert_eq!(schemes["session"]["type"], "apiKey");
    assert_eq!(schemes["session"]["in"], "cookie");
    assert_eq!(
        schemes["session"]["name"],
        server::auth::SESSION_COOKIE,
        "the cookie the server reads"
    );

    let anonymous = client();
    for (method, path, op) in &ops {
        let what = format!("{method} {path}");
        assert!(path.starts_with("/api/v1/"), "{what}");
        let responses = op["responses"].as_object().expect("responses");
        assert!(
            responses.keys().any(|s| s.starts_with('2')),
            "{what} has no success response"
        );
        assert!(
            op["tags"].as_array().is_some_and(|t| !t.is_empty()),
            "{what} has no tag"
        );
        assert!(op["summary"].as_str().is_some(), "{what} has no summary");
        for (status, resp) in responses {
            if !status.starts_with('2') {
                assert_eq!(
                    json_ref(resp, &format!("{what} {status}")),
                    "#/components/schemas/ErrorBody",
                    "{what} {status}"
                );
            }
        }
        let public = PUBLIC.contains(&(method.as_str(), path.as_str()));
        let security: Vec<&str> = op["security"]
            .as_array()
            .map(|a| {
                a.iter()
                    .flat_map(|r| r.as_object().unwrap().keys())
                    .map(String::as_str)
                    .collect()
            })
            .unwrap_or_default();
        if public {
            assert!(security.is_empty(), "{what} is public: {security:?}");
        } else {
            assert!(
                security.contains(&"bearer") && security.contains(&"session"),
                "{what} needs a login: {security:?}"
            );
            assert!(responses.contains_key("401"), "{what}");
        }
        for s in &security {
            assert!(schemes.contains_key(*s), "{what}: unknown scheme {s}");
        }

        // The path is the real URL: it is served (not the API's 404 fallback), and what the
        // document says needs a login answers 401 without one.
        let url = app.at(&path.replace("{id}", "1").replace("{user_id}", "1"));
        let m = reqwest::Method::from_bytes(method.to_uppercase().as_bytes()).unwrap();
        let r = anonymous.request(m, url).send().await.unwrap();
        let status = r.status();
        let body: Value = r.json().await.unwrap_or(Value::Null);
        assert_ne!(
            body["error"], "no such API route",
            "{what} is documented but not served"
        );
        assert_ne!(status, StatusCode::METHOD_NOT_ALLOWED, "{what}");
        if public {
            assert_ne!(status, StatusCode::UNAUTHORIZED, "{what}");
        } else {
            assert_eq!(status, StatusCode::UNAUTHORIZED, "{what}: {body}");
        }
    }

    let mut refs = Vec::new();
    collect_refs(&doc, &mut refs);
    assert!(!refs.is_empty());
    for r in refs {
        let name = r
            .strip_prefix("#/components/schemas/")
            .unwrap_or_else(|| panic!("{r} does not point at a component schema"));
        assert!(schemas.contains_key(name), "{r} does not resolve");
    }

    // Bodies: the right schemas, with the fields the server cannot do without.
    let op = |method: &str, path: &str| {
        ops.iter()
            .find(|(m, p, _)| m == method && p == path)
            .map(|(_, _, op)| *op)
            .unwrap()
    };
    let label = op("post", "/api/v1/queries/{id}/labels");
    assert_eq!(
        json_ref(&label["requestBody"], "label body"),
        "#/components/schemas/LabelRequest"
    );
    assert_eq!(
        json_ref(&label["responses"]["201"], "label answer"),
        "#/components/schemas/LabelInfo"
    );
    assert_eq!(required(&doc, "LabelRequest"), set(&["label"]));
    let create = op("post", "/api/v1/projects");
    assert_eq!(
        json_ref(&create["requestBody"], "project body"),
        "#/components/schemas/CreateProject"
    );
    assert_eq!(
        required(&doc, "CreateProject"),
        set(&["name", "dataset_id", "segment_length", "num_queries"])
    );
    assert_eq!(required(&doc, "LoginRequest"), set(&["name", "password"]));
    assert_eq!(required(&doc, "ErrorBody"), set(&["error"]));
    assert_eq!(
        required(&doc, "CreateRewardModel"),
        set(&["project_id", "kind"])
    );
    assert_eq!(required(&doc, "PredictRequest"), set(&["observations"]));
    assert!(required(&doc, "TokenCreated").contains("token"));
    let next = op("get", "/api/v1/projects/{id}/next");
    assert_eq!(
        json_ref(&next["responses"]["200"], "next answer"),
        "#/components/schemas/NextQuery"
    );
    let params: Vec<&str> = next["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(params, ["id", "after"]);

    // Answers that are not JSON name their content types.
    let export = &op("get", "/api/v1/projects/{id}/export")["responses"]["200"]["content"];
    assert!(
        export.get("application/x-ndjson").is_some() && export.get("application/zip").is_some()
    );
    let artifact = &op("get", "/api/v1/reward-models/{id}/artifact")["responses"]["200"];
    assert!(artifact["content"].get("application/zip").is_some());
    let upload = &op("post", "/api/v1/datasets")["requestBody"]["content"];
    assert!(upload.get("multipart/form-data").is_some(), "{upload}");
}
