//! `/projects/:id/expert`: the admin's expert material for a project — the expert examples
//! annotators see with the instructions (order, analysis, removal) and the gold set of the
//! ex-ante filter (removal, JSONL import). New examples and gold answers are given on the
//! annotation page in expert mode, with the same widgets annotators use.

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_params_map;

use super::annotate::examples::describe;
use super::models::{Access, AccessNotice, access};
use super::project_form::ProjectLinks;
use crate::components::{CurrentUser, TopBar};
use crate::wire::{ExampleItem, ExpertExample, GoldItem, ProjectInfo};

#[derive(Clone, Debug, PartialEq)]
struct Loaded {
    project: ProjectInfo,
    examples: Vec<ExpertExample>,
    gold: Vec<GoldItem>,
}

#[component]
pub fn ExpertPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let params = use_params_map();
    let data: RwSignal<Option<Result<Loaded, String>>> = RwSignal::new(None);
    let reload = RwSignal::new(0u32);
    Effect::new(move || {
        reload.track();
        let id = params.with(|p| p.get("id").and_then(|v| v.parse::<i32>().ok()));
        if !current.is_admin() {
            return;
        }
        let Some(id) = id else {
            data.set(Some(Err("There is no such project.".into())));
            return;
        };
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::get_json;
            let r = async {
                Ok::<_, crate::api::ApiError>(Loaded {
                    project: get_json(&format!("/api/v1/projects/{id}")).await?,
                    examples: get_json(&format!("/api/v1/projects/{id}/examples")).await?,
                    gold: get_json(&format!("/api/v1/projects/{id}/gold")).await?,
                })
            }
            .await;
            data.try_set(Some(r.map_err(|e| e.message())));
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = id;
    });
    view! {
        <Title text="Examples & gold · Uni-RLHF"/>
        <TopBar/>
        <main class="page" id="expert-page">
            <p class="crumbs"><a href="/">"Projects"</a>" / "</p>
            {move || match access(current) {
                Access::Admin => match data.get() {
                    Some(Ok(d)) => view! { <ExpertView data=d reload/> }.into_any(),
                    Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                    None => view! { <p class="status">"Loading…"</p> }.into_any(),
                },
                other => view! { <AccessNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

#[component]
fn ExpertView(data: Loaded, reload: RwSignal<u32>) -> impl IntoView {
    let Loaded {
        project,
        examples,
        gold,
    } = data;
    // (Only the browser reloads; the server renders the loading state.)
    #[cfg(not(feature = "hydrate"))]
    let _ = reload;
    let id = project.id;
    let kind = project.feedback_type;
    let config = StoredValue::new(project.feedback_config.clone());
    let items = RwSignal::new(
        examples
            .into_iter()
            .map(|e| ExampleItem {
                query_id: e.query.id,
                label: e.label,
                analysis: e.analysis,
            })
            .collect::<Vec<_>>(),
    );
    let error = RwSignal::new(None::<String>);
    let status = RwSignal::new(None::<String>);
    let import = RwSignal::new(String::new());

    let save = move |_| {
        let body = crate::wire::PutExamples {
            examples: items.get_untracked(),
        };
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let url = format!("/api/v1/projects/{id}/examples");
            let method = crate::api::Method::PUT;
            match crate::api::send_ok(method, &url, &body).await {
                Ok(()) => {
                    status.try_set(Some("Examples saved.".into()));
                    reload.try_update(|n| *n += 1);
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = body;
    };
    let remove_gold = move |query_id: i32| {
        let body = crate::wire::PutGold {
            gold: vec![GoldItem {
                query_id,
                label: serde_json::Value::Null,
            }],
        };
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let url = format!("/api/v1/projects/{id}/gold");
            let method = crate::api::Method::PUT;
            match crate::api::send_ok(method, &url, &body).await {
                Ok(()) => {
                    reload.try_update(|n| *n += 1);
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = body;
    };
    let import_gold = move |_| {
        let text = import.get_untracked();
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let url = format!("/api/v1/projects/{id}/gold/import");
            match crate::api::post_text::<serde_json::Value>(&url, text).await {
                Ok(v) => {
                    status.try_set(Some(format!("Imported {} gold answers.", v["stored"])));
                    reload.try_update(|n| *n += 1);
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = text;
    };
    let shift = move |i: usize, up: bool| {
        items.update(|v| {
            let j = if up { i.checked_sub(1) } else { Some(i + 1) };
            if let Some(j) = j.filter(|&j| j < v.len()) {
                v.swap(i, j);
            }
        })
    };
    let gold_count = gold.len();
    let quality = project.quality.clone().unwrap_or_default();
    view! {
        <h1>{project.name.clone()}" — examples & gold"</h1>
        <ProjectLinks id/>
        {move || error.get().map(|e| view! { <p class="error" role="alert" id="expert-error">{e}</p> })}
        {move || status.get().map(|m| view! { <p class="status" role="status" id="expert-status">{m}</p> })}
        <section aria-labelledby="examples-heading">
            <h2 id="examples-heading">"Expert examples"</h2>
            <p class="muted">"Shown to annotators beside the instructions, in this order, and never \
                given to them to label. The paper used five, each with an analysis."</p>
            <p><a class="button button-primary" id="add-examples" href=format!("/projects/{id}/annotate?expert=example")>
                "Add expert examples"</a></p>
            <ol class="example-list" id="example-list">
                {move || items.get().into_iter().enumerate().map(|(i, item)| {
                    let answer = config.with_value(|c| describe(kind, c, &item.label));
                    view! {
                        <li class="example-item" data-example-query=item.query_id>
                            <p><strong>{format!("Query {}", item.query_id)}</strong>" — expert's answer: "{answer}</p>
                            <textarea rows="2" aria-label="Analysis" prop:value=item.analysis.clone()
                                on:change=move |ev| items.update(|v| if let Some(e) = v.get_mut(i) {
                                    e.analysis = event_target_value(&ev);
                                })></textarea>
                            <div class="row-actions">
                                <button type="button" class="button button-quiet" on:click=move |_| shift(i, true)>"Up"</button>
                                <button type="button" class="button button-quiet" on:click=move |_| shift(i, false)>"Down"</button>
                                <button type="button" class="button button-quiet remove-example"
                                    on:click=move |_| items.update(|v| { v.remove(i); })>"Remove"</button>
                            </div>
                        </li>
                    }
                }).collect_view()}
            </ol>
            <button type="button" class="button" id="save-examples" on:click=save>"Save examples"</button>
        </section>
        <section aria-labelledby="gold-heading">
            <h2 id="gold-heading">"Gold queries"</h2>
            <p class="muted" id="gold-count">{format!(
                "{gold_count} gold queries. They are mixed into annotators' queues at {:.0} % and \
                 judge everyone against a {:.0} % accuracy threshold.",
                quality.gold_rate * 100.0, quality.accuracy_threshold * 100.0
            )}</p>
            <p><a class="button button-primary" id="answer-gold" href=format!("/projects/{id}/annotate?expert=gold")>
                "Answer gold queries"</a></p>
            <ul class="gold-list" id="gold-list">
                {gold.into_iter().map(|g| {
                    let answer = config.with_value(|c| describe(kind, c, &g.label));
                    let q = g.query_id;
                    view! {
                        <li data-gold-query=q>{format!("Query {q}: {answer} ")}
                            <button type="button" class="button button-quiet" on:click=move |_| remove_gold(q)>"Remove"</button>
                        </li>
                    }
                }).collect_view()}
            </ul>
            <details>
                <summary>"Import gold answers (JSONL)"</summary>
                <p class="field-hint">"One "<code>"{\"query_id\": 12, \"label\": [1, 0]}"</code>" per line; a label export works too."</p>
                <textarea id="gold-import" rows="4" prop:value=move || import.get()
                    on:input=move |ev| import.set(event_target_value(&ev))></textarea>
                <button type="button" class="button" id="import-gold" on:click=import_gold>"Import"</button>
            </details>
        </section>
    }
    .into_any()
}
