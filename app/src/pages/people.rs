//! `/projects/:id/people`: who labels a project. The admin adds annotators (a new account, or
//! an existing one by name), sees each one's progress and standing on gold, deactivates or
//! reactivates accounts, and takes people off the project (their labels stay).

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_params_map;

use super::crowd::{BarChart, label_bars, percent};
use super::models::{Access, AccessNotice, access};
use super::project_form::ProjectLinks;
use crate::components::{CurrentUser, TopBar};
use crate::wire::PersonProgress;

type Loaded<T> = RwSignal<Option<Result<T, String>>>;

#[component]
pub fn PeoplePage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let params = use_params_map();
    let id = move || params.with(|p| p.get("id").and_then(|v| v.parse::<i32>().ok()));
    let people: Loaded<Vec<PersonProgress>> = RwSignal::new(None);
    let reload = RwSignal::new(0u32);
    Effect::new(move || {
        reload.track();
        let Some(pid) = id() else { return };
        if !current.is_admin() {
            return;
        }
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let r = crate::api::get_json(&format!("/api/v1/projects/{pid}/people")).await;
            people.try_set(Some(r.map_err(|e| e.message())));
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = pid;
    });
    view! {
        <Title text="People · Uni-RLHF"/>
        <TopBar/>
        <main class="page" id="people-page">
            <p class="crumbs"><a href="/">"Projects"</a>" / "</p>
            <h1>"People"</h1>
            {move || match (access(current), id()) {
                (Access::Admin, Some(pid)) => view! {
                    <ProjectLinks id=pid/>
                    <AddPerson pid reload/>
                    <PeopleTable pid people reload/>
                }
                .into_any(),
                (Access::Admin, None) => view! { <p class="error">"There is no such project."</p> }.into_any(),
                (other, _) => view! { <AccessNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

/// A new annotator account (name and password) or an existing account by name.
#[component]
fn AddPerson(pid: i32, reload: RwSignal<u32>) -> impl IntoView {
    let name = RwSignal::new(String::new());
    let password = RwSignal::new(String::new());
    let error = RwSignal::new(None::<String>);
    let done = RwSignal::new(None::<String>);
    let submit = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        let (n, pw) = (
            name.get_untracked().trim().to_string(),
            password.get_untracked(),
        );
        if n.is_empty() {
            return error.set(Some("Give the annotator's name.".into()));
        }
        error.set(None);
        done.set(None);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::Method;
            use crate::api::send_ok;
            use serde_json::json;
            let r = if pw.is_empty() {
                let url = format!("/api/v1/projects/{pid}/members");
                send_ok(Method::POST, &url, &json!({ "name": n })).await
            } else {
                let body =
                    json!({ "name": n, "password": pw, "role": "annotator", "projects": [pid] });
                send_ok(Method::POST, "/api/v1/users", &body).await
            };
            match r {
                Ok(_) => {
                    done.try_set(Some(if pw.is_empty() {
                        format!("{n} added to the project.")
                    } else {
                        format!("Account {n} created; give them the password.")
                    }));
                    name.try_set(String::new());
                    password.try_set(String::new());
                    reload.try_update(|r| *r += 1);
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = (n, pw, pid, reload);
    };
    view! {
        <form class="model-form" id="add-person" on:submit=submit>
            <h2>"Add an annotator"</h2>
            <div class="form-grid">
                <div class="field">
                    <label for="person-name">"Name"</label>
                    <input id="person-name" autocomplete="off" prop:value=move || name.get()
                        on:input=move |ev| name.set(event_target_value(&ev))/>
                </div>
                <div class="field">
                    <label for="person-password">"Password for a new account"</label>
                    <input id="person-password" type="password" autocomplete="new-password"
                        prop:value=move || password.get() on:input=move |ev| password.set(event_target_value(&ev))/>
                    <p class="field-hint">"Leave empty to add an existing account."</p>
                </div>
            </div>
            {move || error.get().map(|e| view! { <p class="error" role="alert" id="person-error">{e}</p> })}
            {move || done.get().map(|m| view! { <p class="status" role="status" id="person-added">{m}</p> })}
            <div class="form-actions">
                <button type="submit" class="button button-primary" id="add-person-submit">"Add"</button>
            </div>
        </form>
    }
}

#[component]
fn PeopleTable(
    pid: i32,
    people: Loaded<Vec<PersonProgress>>,
    reload: RwSignal<u32>,
) -> impl IntoView {
    let error = RwSignal::new(None::<String>);
    let act = move |url: String, method: &'static str, body: serde_json::Value| {
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::Method;
            use crate::api::{delete, send_ok};
            let r = match method {
                "DELETE" => delete(&url).await,
                "PATCH" => send_ok(Method::PATCH, &url, &body).await,
                _ => send_ok(Method::POST, &url, &body).await,
            };
            match r {
                Ok(()) => {
                    reload.try_update(|r| *r += 1);
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = (url, method, body, reload);
    };
    move || match people.get() {
        None => view! { <p class="status">"Loading…"</p> }.into_any(),
        Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
        Some(Ok(list)) => {
            let bars = label_bars(&list);
            view! {
                <section class="panel" id="people">
                <h2>"Progress"</h2>
                {move || error.get().map(|e| view! { <p class="error" role="alert">{e}</p> })}
                <BarChart id="people-labels-chart" title="Labels per annotator".into() bars/>
                <table class="table" id="people-table">
                    <thead><tr>
                        <th>"Name"</th><th>"Labels"</th><th>"Skipped"</th><th>"Last label"</th>
                        <th>"Gold accuracy"</th><th>"Status"</th><th>"Actions"</th>
                    </tr></thead>
                    <tbody>
                        {list.into_iter().map(|p| {
                            let uid = p.user_id;
                            let status = match (p.active, p.member, p.flagged) {
                                (false, _, _) => "deactivated",
                                (_, false, _) => "off the project",
                                (_, _, true) => "flagged",
                                _ => "active",
                            };
                            let active = p.active;
                            let member = p.member;
                            view! {
                                <tr data-person=p.name.clone() class:flagged=p.flagged>
                                    <td>{p.name.clone()}</td>
                                    <td>{p.labels}</td>
                                    <td>{p.skipped}</td>
                                    <td>{p.last_label_at.clone().unwrap_or_else(|| "—".into())}</td>
                                    <td>{percent(p.gold_accuracy)}</td>
                                    <td class="status-cell">{status}</td>
                                    <td class="row-actions">
                                        <button type="button" class="button button-quiet toggle-active"
                                            on:click=move |_| act(format!("/api/v1/users/{uid}"), "PATCH",
                                                serde_json::json!({ "active": !active }))>
                                            {if active { "Deactivate" } else { "Reactivate" }}
                                        </button>
                                        {if member {
                                            view! {
                                                <button type="button" class="button button-quiet remove-member"
                                                    on:click=move |_| act(format!("/api/v1/projects/{pid}/members/{uid}"),
                                                        "DELETE", serde_json::Value::Null)>
                                                    "Remove from project"
                                                </button>
                                            }.into_any()
                                        } else {
                                            view! {
                                                <button type="button" class="button button-quiet add-member"
                                                    on:click=move |_| act(format!("/api/v1/projects/{pid}/members"),
                                                        "POST", serde_json::json!({ "user_id": uid }))>
                                                    "Add back"
                                                </button>
                                            }.into_any()
                                        }}
                                    </td>
                                </tr>
                            }
                        }).collect_view()}
                    </tbody>
                </table>
                </section>
            }
            .into_any()
        }
    }
}
