//! `/projects/new` and `/projects/:id/settings`: the admin's project form. Creating a project
//! fixes its dataset, feedback type, sampler, query count and segment length (the queries are
//! sampled then); the name, instructions (Markdown, previewed as annotators will see it), fps,
//! overlap, due date and quality settings change later, and so do the attributes, rating
//! levels or box classes until something is encoded against them. Settings also archives.

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_params_map;

use super::models::{Access, AccessNotice, access};
use crate::components::{CurrentUser, TopBar};
use crate::wire::{
    AttributeDef, DatasetInfo, FeedbackConfig, FeedbackType, ProjectInfo, QualitySettings,
};

const TYPES: [(FeedbackType, &str); 5] = [
    (FeedbackType::Comparative, "Comparative: A / equal / B"),
    (
        FeedbackType::Attribute,
        "Attribute: A / equal / B per attribute",
    ),
    (
        FeedbackType::Evaluative,
        "Evaluative: one rating per segment",
    ),
    (FeedbackType::Keypoint, "Keypoint: key time steps"),
    (FeedbackType::Visual, "Visual: boxes on frames"),
];

/// One row of a list editor; `id` keeps the row's inputs when others come and go.
#[derive(Clone, Debug, PartialEq)]
struct Row {
    id: u32,
    name: String,
    description: String,
}

fn rows(items: impl IntoIterator<Item = (String, String)>) -> Vec<Row> {
    items
        .into_iter()
        .enumerate()
        .map(|(i, (name, description))| Row {
            id: i as u32,
            name,
            description,
        })
        .collect()
}

/// Query selection a project can use: the sampler's name and how the form shows it.
const SAMPLERS: [(&str, &str); 4] = [
    ("random", "Random pairs"),
    ("disagreement", "Active: ensemble disagreement"),
    ("entropy", "Active: preference entropy"),
    ("custom", "Custom: scores posted through the API"),
];

/// The form's state: text as typed, parsed on submit.
#[derive(Clone, Copy)]
struct Form {
    name: RwSignal<String>,
    dataset_id: RwSignal<Option<i32>>,
    kind: RwSignal<FeedbackType>,
    num_queries: RwSignal<String>,
    segment_length: RwSignal<String>,
    fps: RwSignal<String>,
    overlap: RwSignal<String>,
    sampler: RwSignal<String>,
    /// Active samplers: random queries before the first round, and queries per round.
    initial: RwSignal<String>,
    per_round: RwSignal<String>,
    instructions: RwSignal<String>,
    /// `datetime-local` value (the browser's local time), empty for none.
    due: RwSignal<String>,
    attributes: RwSignal<Vec<Row>>,
    levels: RwSignal<Vec<Row>>,
    classes: RwSignal<Vec<Row>>,
    gold_percent: RwSignal<String>,
    threshold_percent: RwSignal<String>,
    min_gold: RwSignal<String>,
    pause: RwSignal<bool>,
}

impl Form {
    fn new(p: Option<&ProjectInfo>) -> Self {
        let q = p.and_then(|p| p.quality.clone()).unwrap_or_default();
        let cfg = p.map(|p| p.feedback_config.clone()).unwrap_or_default();
        let text = |f: fn(&ProjectInfo) -> i32, default: &str| {
            RwSignal::new(p.map_or(default.to_string(), |p| f(p).to_string()))
        };
        let levels = if cfg.rating_levels.is_empty() {
            vec!["bad".into(), "average".into(), "good".into()]
        } else {
            cfg.rating_levels
        };
        let classes = if cfg.box_classes.is_empty() {
            vec!["object".into()]
        } else {
            cfg.box_classes
        };
        Form {
            name: RwSignal::new(p.map(|p| p.name.clone()).unwrap_or_default()),
            dataset_id: RwSignal::new(p.map(|p| p.dataset_id)),
            kind: RwSignal::new(p.map_or(FeedbackType::Comparative, |p| p.feedback_type)),
            num_queries: text(|p| p.num_queries, "100"),
            segment_length: text(|p| p.segment_length, "50"),
            fps: text(|p| p.fps, "20"),
            overlap: text(|p| p.overlap, "1"),
            sampler: RwSignal::new(p.map_or("random".into(), |p| p.sampler.clone())),
            initial: RwSignal::new(
                p.and_then(|p| p.active.as_ref())
                    .map_or("20".into(), |a| a.initial.to_string()),
            ),
            per_round: RwSignal::new(
                p.and_then(|p| p.active.as_ref())
                    .map_or("10".into(), |a| a.per_round.to_string()),
            ),
            instructions: RwSignal::new(p.map(|p| p.instructions.clone()).unwrap_or_default()),
            due: RwSignal::new(
                p.and_then(|p| p.due.as_deref())
                    .map(local_input)
                    .unwrap_or_default(),
            ),
            attributes: RwSignal::new(rows(
                cfg.attributes.into_iter().map(|a| (a.name, a.description)),
            )),
            levels: RwSignal::new(rows(levels.into_iter().map(|l| (l, String::new())))),
            classes: RwSignal::new(rows(classes.into_iter().map(|c| (c, String::new())))),
            gold_percent: RwSignal::new(trim_float(q.gold_rate * 100.0)),
            threshold_percent: RwSignal::new(trim_float(q.accuracy_threshold * 100.0)),
            min_gold: RwSignal::new(q.min_gold.to_string()),
            pause: RwSignal::new(q.pause_below),
        }
    }

    fn feedback_config(&self) -> FeedbackConfig {
        let names = |r: RwSignal<Vec<Row>>| {
            r.with_untracked(|rows| {
                rows.iter()
                    .map(|r| r.name.trim().to_string())
                    .filter(|n| !n.is_empty())
                    .collect::<Vec<_>>()
            })
        };
        let mut cfg = FeedbackConfig::default();
        match self.kind.get_untracked() {
            FeedbackType::Attribute => {
                cfg.attributes = self.attributes.with_untracked(|rows| {
                    rows.iter()
                        .filter(|r| !r.name.trim().is_empty())
                        .map(|r| AttributeDef {
                            name: r.name.trim().to_string(),
                            description: r.description.trim().to_string(),
                        })
                        .collect()
                })
            }
            FeedbackType::Evaluative => cfg.rating_levels = names(self.levels),
            FeedbackType::Visual => cfg.box_classes = names(self.classes),
            FeedbackType::Comparative | FeedbackType::Keypoint => {}
        }
        cfg
    }

    fn quality(&self) -> Result<QualitySettings, String> {
        let percent = |s: RwSignal<String>, what: &str| {
            let v: f64 = s
                .get_untracked()
                .trim()
                .parse()
                .map_err(|_| format!("{what}: give a percentage from 0 to 100"))?;
            if (0.0..=100.0).contains(&v) {
                Ok(v / 100.0)
            } else {
                Err(format!("{what}: give a percentage from 0 to 100"))
            }
        };
        Ok(QualitySettings {
            gold_rate: percent(self.gold_percent, "Gold share")?,
            accuracy_threshold: percent(self.threshold_percent, "Accuracy threshold")?,
            min_gold: whole(self.min_gold, "Gold answers before judging")? as u32,
            pause_below: self.pause.get_untracked(),
        })
    }

    /// The due date as RFC 3339 (`""` for none).
    fn due_rfc3339(&self) -> Result<String, String> {
        let v = self.due.get_untracked();
        if v.trim().is_empty() {
            return Ok(String::new());
        }
        utc_from_local(&v).ok_or_else(|| format!("Due date: `{v}` is not a date and time"))
    }
}

fn whole(s: RwSignal<String>, what: &str) -> Result<i32, String> {
    s.get_untracked()
        .trim()
        .parse::<i32>()
        .ok()
        .filter(|v| *v >= 0)
        .ok_or_else(|| format!("{what}: give a whole number"))
}

fn trim_float(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// `datetime-local` text (local time) to RFC 3339 in UTC.
#[cfg(feature = "hydrate")]
fn utc_from_local(v: &str) -> Option<String> {
    let d = js_sys::Date::new(&wasm_bindgen::JsValue::from_str(v));
    if d.get_time().is_nan() {
        return None;
    }
    d.to_iso_string().as_string()
}

#[cfg(not(feature = "hydrate"))]
fn utc_from_local(v: &str) -> Option<String> {
    Some(v.to_string())
}

/// RFC 3339 to the `datetime-local` text of the same instant in local time.
#[cfg(feature = "hydrate")]
fn local_input(rfc3339: &str) -> String {
    let d = js_sys::Date::new(&wasm_bindgen::JsValue::from_str(rfc3339));
    if d.get_time().is_nan() {
        return String::new();
    }
    format!(
        "{:04}-{:02}-{:02}T{:02}:{:02}",
        d.get_full_year(),
        d.get_month() + 1,
        d.get_date(),
        d.get_hours(),
        d.get_minutes()
    )
}

#[cfg(not(feature = "hydrate"))]
fn local_input(rfc3339: &str) -> String {
    rfc3339.to_string()
}

#[component]
pub fn NewProjectPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let datasets: RwSignal<Option<Result<Vec<DatasetInfo>, String>>> = RwSignal::new(None);
    let started = StoredValue::new(false);
    Effect::new(move || {
        if !current.is_admin() || started.get_value() {
            return;
        }
        started.set_value(true);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let r = crate::api::get_json::<Vec<DatasetInfo>>("/api/v1/datasets").await;
            datasets.set(Some(r.map_err(|e| e.message())));
        });
    });
    view! {
        <Title text="New project · Uni-RLHF"/>
        <TopBar/>
        <main class="page narrow" id="new-project">
            <p class="crumbs"><a href="/">"Projects"</a>" / "</p>
            <h1>"New project"</h1>
            {move || match access(current) {
                Access::Admin => match datasets.get() {
                    Some(Ok(list)) if !list.is_empty() => {
                        view! { <ProjectForm project=None datasets=list/> }.into_any()
                    }
                    Some(Ok(_)) => view! {
                        <p class="status">"There are no datasets yet: upload one first."</p>
                    }.into_any(),
                    Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                    None => view! { <p class="status">"Loading datasets…"</p> }.into_any(),
                },
                other => view! { <AccessNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

#[component]
pub fn ProjectSettingsPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let params = use_params_map();
    let project: RwSignal<Option<Result<ProjectInfo, String>>> = RwSignal::new(None);
    Effect::new(move || {
        let id = params.with(|p| p.get("id").and_then(|v| v.parse::<i32>().ok()));
        if !current.is_admin() || project.with_untracked(Option::is_some) {
            return;
        }
        let Some(id) = id else {
            project.set(Some(Err("There is no such project.".into())));
            return;
        };
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let r = crate::api::get_json::<ProjectInfo>(&format!("/api/v1/projects/{id}")).await;
            project.set(Some(r.map_err(|e| e.message())));
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = id;
    });
    let title = move || {
        project.with(|p| match p {
            Some(Ok(p)) => format!("{} · settings · Uni-RLHF", p.name),
            _ => "Project settings · Uni-RLHF".into(),
        })
    };
    view! {
        <Title text=title/>
        <TopBar/>
        <main class="page narrow" id="project-settings">
            <p class="crumbs"><a href="/">"Projects"</a>" / "</p>
            {move || match access(current) {
                Access::Admin => match project.get() {
                    Some(Ok(p)) => view! {
                        <h1>{p.name.clone()}</h1>
                        <ProjectLinks id=p.id/>
                        <ProjectForm project=Some(p) datasets=Vec::new()/>
                    }
                    .into_any(),
                    Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                    None => view! { <p class="status">"Loading project…"</p> }.into_any(),
                },
                other => view! { <AccessNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

/// The admin's pages of one project.
#[component]
pub fn ProjectLinks(id: i32) -> impl IntoView {
    view! {
        <nav class="project-links" aria-label="Project">
            <a id=format!("settings-{id}") href=format!("/projects/{id}/settings")>"Settings"</a>
            <a id=format!("expert-{id}") href=format!("/projects/{id}/expert")>"Examples & gold"</a>
            <a id=format!("people-{id}") href=format!("/projects/{id}/people")>"People"</a>
            <a id=format!("crowd-{id}") href=format!("/projects/{id}/crowd")>"Crowd quality"</a>
            <a id=format!("import-{id}") href=format!("/projects/{id}/import")>"Import labels"</a>
        </nav>
    }
}

#[component]
fn ProjectForm(project: Option<ProjectInfo>, datasets: Vec<DatasetInfo>) -> impl IntoView {
    let editing = project.as_ref().map(|p| p.id);
    let archived = RwSignal::new(project.as_ref().is_some_and(|p| p.archived));
    let has_labels = project
        .as_ref()
        .is_some_and(|p| p.progress.total_labels > 0);
    let f = Form::new(project.as_ref());
    if f.dataset_id.get_untracked().is_none() {
        f.dataset_id.set(datasets.first().map(|d| d.id));
    }
    let busy = RwSignal::new(false);
    let error = RwSignal::new(None::<String>);
    let saved = RwSignal::new(None::<String>);
    let preview = RwSignal::new(None::<String>);

    let submit = move || {
        if busy.get_untracked() {
            return;
        }
        error.set(None);
        saved.set(None);
        let quality = match f.quality() {
            Ok(q) => q,
            Err(e) => return error.set(Some(e)),
        };
        let due = match f.due_rfc3339() {
            Ok(d) => d,
            Err(e) => return error.set(Some(e)),
        };
        let (fps, overlap) = match (
            whole(f.fps, "Frames per second"),
            whole(f.overlap, "Labels per query"),
        ) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => return error.set(Some(e)),
        };
        let body = match editing {
            Some(_) => serde_json::to_value(crate::wire::PatchProject {
                name: Some(f.name.get_untracked()),
                instructions: Some(f.instructions.get_untracked()),
                fps: Some(fps),
                overlap: Some(overlap),
                quality: Some(quality),
                archived: None,
                due: Some(due),
                feedback_config: Some(f.feedback_config()),
            }),
            None => {
                let (n, h) = match (
                    whole(f.num_queries, "Queries"),
                    whole(f.segment_length, "Segment length"),
                ) {
                    (Ok(a), Ok(b)) => (a, b),
                    (Err(e), _) | (_, Err(e)) => return error.set(Some(e)),
                };
                let Some(dataset_id) = f.dataset_id.get_untracked() else {
                    return error.set(Some("Choose a dataset.".into()));
                };
                let sampler = f.sampler.get_untracked();
                let active = if sampler == "random" {
                    None
                } else {
                    match (
                        whole(f.initial, "Random queries first"),
                        whole(f.per_round, "Queries per round"),
                    ) {
                        (Ok(initial), Ok(per_round)) => Some(crate::wire::ActiveSettings {
                            initial,
                            per_round,
                            pool: (per_round * 10).clamp(per_round, 100_000),
                            ..Default::default()
                        }),
                        (Err(e), _) | (_, Err(e)) => return error.set(Some(e)),
                    }
                };
                serde_json::to_value(crate::wire::CreateProject {
                    name: f.name.get_untracked(),
                    dataset_id,
                    feedback_type: f.kind.get_untracked(),
                    feedback_config: f.feedback_config(),
                    sampler,
                    segment_length: h,
                    num_queries: n,
                    fps,
                    overlap,
                    seed: None,
                    instructions: f.instructions.get_untracked(),
                    quality,
                    due: (!due.is_empty()).then_some(due),
                    active,
                })
            }
        };
        let Ok(body) = body else { return };
        busy.set(true);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::{ApiError, post_json, send_json};
            let result = match editing {
                Some(id) => {
                    let url = format!("/api/v1/projects/{id}");
                    send_json::<_, ProjectInfo>(crate::api::Method::PATCH, &url, &body).await
                }
                None => post_json::<_, ProjectInfo>("/api/v1/projects", &body).await,
            };
            if busy.try_set(false).is_some() {
                return;
            }
            match result {
                Ok(p) if editing.is_none() => {
                    // The next step is the examples and gold answers.
                    let _ = window()
                        .location()
                        .set_href(&format!("/projects/{}/settings?created=1", p.id));
                }
                Ok(_) => saved.set(Some("Saved.".into())),
                Err(ApiError::Unauthorized) => {}
                Err(e) => error.set(Some(e.message())),
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = body;
    };

    let show_preview = move |_| {
        let markdown = f.instructions.get_untracked();
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let body = crate::wire::MarkdownPreview { markdown };
            let r = crate::api::post_json::<_, crate::wire::RenderedMarkdown>(
                "/api/v1/markdown",
                &body,
            )
            .await;
            match r {
                Ok(r) => {
                    preview.try_set(Some(r.html));
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = markdown;
    };

    let toggle_archive = move |_| {
        let Some(id) = editing else { return };
        let to = !archived.get_untracked();
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let body = crate::wire::PatchProject {
                archived: Some(to),
                ..Default::default()
            };
            let url = format!("/api/v1/projects/{id}");
            match crate::api::send_json::<_, ProjectInfo>(crate::api::Method::PATCH, &url, &body)
                .await
            {
                Ok(p) => {
                    archived.try_set(p.archived);
                    saved.try_set(Some(
                        if p.archived {
                            "Archived: annotators no longer see it."
                        } else {
                            "Open again."
                        }
                        .into(),
                    ));
                }
                Err(e) => {
                    error.try_set(Some(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = (id, to);
    };

    let fixed = editing.is_some();
    let created =
        leptos_router::hooks::use_query_map().with_untracked(|q| q.get("created").is_some());
    view! {
        {created.then(|| view! {
            <p class="notice" id="project-created">
                "Project created. Next: add expert examples and gold answers, and the people who label."
            </p>
        })}
        <form id="project-form" class="model-form" on:submit=move |ev| { ev.prevent_default(); submit(); }>
            <div class="form-grid">
                <TextField id="project-name" label="Name" value=f.name kind="text"/>
                <div class="field">
                    <label for="project-dataset">"Dataset"</label>
                    <select id="project-dataset" disabled=fixed
                        on:change=move |ev| f.dataset_id.set(event_target_value(&ev).parse().ok())>
                        {match project.as_ref() {
                            Some(p) => view! { <option selected>{format!("dataset {}", p.dataset_id)}</option> }.into_any(),
                            None => datasets.iter().map(|d| {
                                let id = d.id;
                                view! {
                                    <option value=id.to_string() prop:selected=move || f.dataset_id.get() == Some(id)>
                                        {format!("{} ({} steps, {} episodes)", d.name, d.num_steps, d.num_episodes)}
                                    </option>
                                }
                            }).collect_view().into_any(),
                        }}
                    </select>
                </div>
                <div class="field">
                    <label for="project-type">"Feedback type"</label>
                    <select id="project-type" disabled=fixed
                        on:change=move |ev| if let Some(k) = FeedbackType::parse(&event_target_value(&ev)) { f.kind.set(k) }>
                        {TYPES.iter().map(|&(k, label)| view! {
                            <option value=k.as_str() prop:selected=move || f.kind.get() == k>{label}</option>
                        }).collect_view()}
                    </select>
                </div>
                <TextField id="project-queries" label="Queries" value=f.num_queries kind="number" disabled=fixed
                    hint="How many queries to sample; no cap."/>
                <TextField id="project-length" label="Segment length (steps)" value=f.segment_length kind="number" disabled=fixed/>
                <div class="field">
                    <label for="project-sampler">"Query selection"</label>
                    <select id="project-sampler" disabled=fixed
                        on:change=move |ev| f.sampler.set(event_target_value(&ev))>
                        {SAMPLERS.iter().map(|&(name, label)| view! {
                            <option value=name prop:selected=move || f.sampler.get() == name>{label}</option>
                        }).collect_view()}
                    </select>
                    <p class="field-hint">"Active selection (comparative feedback) trains a reward ensemble between rounds and asks about the pairs it is least sure of."</p>
                </div>
                <Show when=move || f.sampler.get() != "random">
                    <TextField id="project-initial" label="Random queries first" value=f.initial kind="number" disabled=fixed/>
                    <Show when=move || f.sampler.get() != "custom">
                        <TextField id="project-per-round" label="Queries per round" value=f.per_round kind="number" disabled=fixed/>
                    </Show>
                </Show>
                <TextField id="project-fps" label="Frames per second" value=f.fps kind="number"/>
                <TextField id="project-overlap" label="Labels per query" value=f.overlap kind="number"
                    hint="Overlap k: how many annotators label each query."/>
                <TextField id="project-due" label="Due" value=f.due kind="datetime-local" hint="Optional; your local time."/>
            </div>
            <ConfigEditor f locked=has_labels/>
            <div class="field">
                <label for="project-instructions">"Instructions (Markdown)"</label>
                <textarea id="project-instructions" rows="8" prop:value=move || f.instructions.get()
                    on:input=move |ev| { f.instructions.set(event_target_value(&ev)); preview.set(None); }></textarea>
                <p class="field-hint">
                    "What annotators read before they start. "
                    <button type="button" class="button button-quiet" id="preview-instructions" on:click=show_preview>"Preview"</button>
                </p>
                {move || preview.get().map(|html| view! {
                    <div class="markdown preview" id="instructions-preview" inner_html=html></div>
                })}
            </div>
            <fieldset class="quality-fields">
                <legend>"Quality (the ex-ante filter)"</legend>
                <div class="form-grid">
                    <TextField id="project-gold-rate" label="Gold share (%)" value=f.gold_percent kind="number"
                        hint="Share of each annotator's queries that are gold."/>
                    <TextField id="project-threshold" label="Accuracy threshold (%)" value=f.threshold_percent kind="number"/>
                    <TextField id="project-min-gold" label="Gold answers before judging" value=f.min_gold kind="number"/>
                    <label class="inline-field">
                        <input type="checkbox" id="project-pause" prop:checked=move || f.pause.get()
                            on:change=move |ev| f.pause.set(event_target_checked(&ev))/>
                        "Pause annotators below the threshold"
                    </label>
                </div>
            </fieldset>
            {move || error.get().map(|e| view! { <p class="error" id="project-error" role="alert">{e}</p> })}
            {move || saved.get().map(|m| view! { <p class="status" id="project-saved" role="status">{m}</p> })}
            <div class="form-actions">
                <button type="submit" id="save-project" class="button button-primary" disabled=move || busy.get()>
                    {if fixed { "Save" } else { "Create project" }}
                </button>
                {fixed.then(|| view! {
                    <button type="button" id="archive-project" class="button" on:click=toggle_archive>
                        {move || if archived.get() { "Reopen" } else { "Archive" }}
                    </button>
                })}
            </div>
        </form>
    }
    .into_any()
}

#[component]
fn TextField(
    id: &'static str,
    label: &'static str,
    value: RwSignal<String>,
    kind: &'static str,
    #[prop(optional)] disabled: bool,
    #[prop(optional)] hint: &'static str,
) -> impl IntoView {
    view! {
        <div class="field">
            <label for=id>{label}</label>
            <input id=id type=kind disabled=disabled step=if kind == "number" { "any" } else { "" }
                prop:value=move || value.get() on:input=move |ev| value.set(event_target_value(&ev))/>
            {(!hint.is_empty()).then(|| view! { <p class="field-hint">{hint}</p> })}
        </div>
    }
}

/// The settings of the chosen feedback type: attributes (name and description), rating levels
/// (worst first) or box classes.
#[component]
fn ConfigEditor(f: Form, locked: bool) -> impl IntoView {
    move || {
        let (rows, what, described, hint) = match f.kind.get() {
            FeedbackType::Attribute => (
                f.attributes,
                "Attribute",
                true,
                "Each pair is compared on every attribute (e.g. speed, torso height).",
            ),
            FeedbackType::Evaluative => (
                f.levels,
                "Rating level",
                false,
                "Worst first; a rating is stored as the level's index.",
            ),
            FeedbackType::Visual => (f.classes, "Box class", false, "The classes a box can have."),
            FeedbackType::Comparative | FeedbackType::Keypoint => return ().into_any(),
        };
        view! { <ListEditor rows what described hint locked/> }.into_any()
    }
}

#[component]
fn ListEditor(
    rows: RwSignal<Vec<Row>>,
    what: &'static str,
    described: bool,
    hint: &'static str,
    locked: bool,
) -> impl IntoView {
    let add = move |_| {
        rows.update(|r| {
            let id = r.iter().map(|r| r.id + 1).max().unwrap_or(0);
            r.push(Row {
                id,
                name: String::new(),
                description: String::new(),
            });
        })
    };
    let set = move |id: u32, desc: bool, v: String| {
        rows.update(|r| {
            if let Some(row) = r.iter_mut().find(|r| r.id == id) {
                if desc {
                    row.description = v;
                } else {
                    row.name = v;
                }
            }
        })
    };
    view! {
        <fieldset class="list-editor" id="config-editor">
            <legend>{format!("{what}s")}</legend>
            <p class="field-hint">{hint}
                {locked.then_some(" They cannot change now: the project has labels.")}</p>
            <For each=move || rows.get() key=|r| r.id let:row>
                {
                    let id = row.id;
                    view! {
                        <div class="list-row" data-row=id>
                            <input class="row-name" aria-label=format!("{what} name") placeholder="name" disabled=locked
                                prop:value=row.name.clone() on:input=move |ev| set(id, false, event_target_value(&ev))/>
                            {described.then(|| view! {
                                <input class="row-description" aria-label=format!("{what} description")
                                    placeholder="what to look at" disabled=locked prop:value=row.description.clone()
                                    on:input=move |ev| set(id, true, event_target_value(&ev))/>
                            })}
                            <button type="button" class="button button-quiet row-remove" disabled=locked
                                aria-label=format!("Remove this {}", what.to_lowercase())
                                on:click=move |_| rows.update(|r| r.retain(|r| r.id != id))>"×"</button>
                        </div>
                    }
                }
            </For>
            <button type="button" class="button" id="add-row" disabled=locked on:click=add>{format!("Add {}", what.to_lowercase())}</button>
        </fieldset>
    }
}
