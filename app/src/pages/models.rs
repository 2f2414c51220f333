//! `/models`: reward-model training for admins. A form starts a run on a project's labels and a
//! table lists the runs (refreshed while any is queued or running); `/models/:id`
//! ([`detail::ModelPage`]) follows one run live with its loss and accuracy curves.

mod detail;

pub use detail::ModelPage;

use leptos::prelude::*;
use leptos_meta::Title;
use serde_json::{Map, Value};

use crate::components::{CurrentUser, TopBar};
use crate::wire::{DatasetInfo, ProjectInfo, RenderHint, RewardModelInfo};

/// The runs collection of the REST API.
pub const RUNS_URL: &str = "/api/v1/reward-models";
/// How often the runs table refreshes while a run is queued or running.
const LIST_POLL_MS: u64 = 2000;

/// `None` while loading.
pub(crate) type Loaded<T> = RwSignal<Option<Result<Vec<T>, String>>>;

/// The architectures a run can train: wire name and label.
pub const KINDS: [(&str, &str); 3] = [
    ("mlp", "MLP ensemble"),
    ("cnn", "CNN (image datasets only)"),
    ("transformer", "Preference Transformer"),
];

/// Short label of an architecture (`kind` on the wire).
pub fn kind_label(kind: &str) -> &str {
    match kind {
        "mlp" => "MLP ensemble",
        "cnn" => "CNN",
        "transformer" => "Preference Transformer",
        other => other,
    }
}

/// Epochs the form suggests for an architecture (the server has its own default when empty).
pub fn default_epochs(kind: &str) -> Option<u32> {
    match kind {
        "mlp" | "cnn" => Some(50),
        "transformer" => Some(100),
        _ => None,
    }
}

/// The epochs field after switching architecture: the new default, unless the admin typed
/// their own number (anything but the old architecture's default).
pub fn epochs_after_kind_change(current: &str, old_kind: &str, new_kind: &str) -> String {
    let current = current.trim();
    let untouched =
        current.is_empty() || default_epochs(old_kind).is_some_and(|d| current == d.to_string());
    if untouched {
        default_epochs(new_kind)
            .map(|d| d.to_string())
            .unwrap_or_default()
    } else {
        current.to_string()
    }
}

/// Settings key of the ensemble size; the trainer rejects unknown keys.
pub const ENSEMBLE_KEY: &str = "ensemble_size";

/// The form's text fields; empty means "the server's default".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SettingsInput {
    pub epochs: String,
    pub lr: String,
    pub batch_size: String,
    pub ensemble: String,
    pub seed: String,
    pub val_fraction: String,
}

/// `CreateRewardModel::settings` from the form: only the fields that were filled in.
pub fn build_settings(input: &SettingsInput) -> Result<Value, String> {
    let mut map = Map::new();
    let whole = |text: &str, name: &str, min: u64, map: &mut Map<String, Value>, key: &str| {
        let text = text.trim();
        if text.is_empty() {
            return Ok(());
        }
        match text.parse::<u64>() {
            Ok(n) if n >= min => {
                map.insert(key.into(), Value::from(n));
                Ok(())
            }
            _ => Err(format!("{name} must be a whole number of at least {min}.")),
        }
    };
    whole(&input.epochs, "Epochs", 1, &mut map, "epochs")?;
    let lr = input.lr.trim();
    if !lr.is_empty() {
        match lr.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => {
                map.insert("lr".into(), Value::from(v));
            }
            _ => return Err("Learning rate must be a positive number, e.g. 0.0003.".into()),
        }
    }
    whole(&input.batch_size, "Batch size", 1, &mut map, "batch_size")?;
    whole(&input.ensemble, "Ensemble size", 1, &mut map, ENSEMBLE_KEY)?;
    whole(&input.seed, "Seed", 0, &mut map, "seed")?;
    let vf = input.val_fraction.trim();
    if !vf.is_empty() {
        match vf.parse::<f64>() {
            Ok(v) if (0.0..1.0).contains(&v) => {
                map.insert("val_fraction".into(), Value::from(v));
            }
            _ => {
                return Err("Validation fraction must be at least 0 and below 1, e.g. 0.2.".into());
            }
        }
    }
    Ok(Value::Object(map))
}

/// Whether a run may still change (and pages should keep polling it).
pub fn is_active(status: &str) -> bool {
    matches!(status, "queued" | "running")
}

/// Epochs the run was asked for, when its settings say.
pub fn planned_epochs(settings: &Value) -> Option<u64> {
    settings.get("epochs").and_then(Value::as_u64)
}

/// The best held-out accuracy seen so far: the best epoch, or the final report's.
pub fn best_accuracy(m: &RewardModelInfo) -> Option<f64> {
    m.epochs
        .iter()
        .map(|e| e.val_accuracy)
        .chain(m.report.as_ref().map(|r| r.val_accuracy))
        .filter(|v| v.is_finite())
        .reduce(f64::max)
}

/// `0.8734` → `87.3%`.
pub fn percent(v: f64) -> String {
    if v.is_finite() {
        format!("{:.1}%", v * 100.0)
    } else {
        "–".into()
    }
}

/// An RFC 3339 time as `2026-05-01 12:34:56 UTC`; anything else is shown as it is.
pub fn short_time(s: &str) -> String {
    let b = s.as_bytes();
    let looks_rfc3339 = b.len() >= 19 && b[4] == b'-' && b[10] == b'T' && b[13] == b':';
    if !looks_rfc3339 {
        return s.to_string();
    }
    let (date, time) = (&s[..10], &s[11..19]);
    let rest = &s[19..];
    let zone = rest.trim_start_matches(|c: char| c == '.' || c.is_ascii_digit());
    match zone {
        "Z" | "+00:00" | "" => format!("{date} {time} UTC"),
        other => format!("{date} {time} {other}"),
    }
}

/// A UTC RFC 3339 time as `2026-05-01 12:34` (for table cells); other times as [`short_time`].
pub fn compact_time(s: &str) -> String {
    let short = short_time(s);
    match short.strip_suffix(" UTC") {
        Some(t) if t.len() == 19 => t[..16].to_string(),
        _ => short,
    }
}

/// Whether a project's dataset has image frames (what the CNN needs).
pub fn has_frames(project: &ProjectInfo, datasets: Option<&[DatasetInfo]>) -> bool {
    match datasets.and_then(|d| d.iter().find(|d| d.id == project.dataset_id)) {
        Some(d) => d.frame_shape.is_some(),
        None => matches!(project.render, RenderHint::Frames),
    }
}

/// The project's name from the loaded list, else `project #id`.
fn project_name(projects: Loaded<ProjectInfo>, id: i32) -> String {
    projects.with(|p| {
        p.as_ref()
            .and_then(|r| r.as_ref().ok())
            .and_then(|list| list.iter().find(|p| p.id == id))
            .map(|p| p.name.clone())
            .unwrap_or_else(|| format!("project #{id}"))
    })
}

/// Who may see an admin page: unknown until `/me` answers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Unknown,
    Admin,
    Denied,
}

pub fn access(current: CurrentUser) -> Access {
    current.user.with(|u| match u {
        None => Access::Unknown,
        Some(_) if current.is_admin() => Access::Admin,
        Some(_) => Access::Denied,
    })
}

/// What an admin page shows instead of its content while the user is unknown or not an admin.
#[component]
pub fn AccessNotice(access: Access) -> impl IntoView {
    match access {
        Access::Denied => view! {
            <div class="notice" id="admins-only">
                <p><strong>"Admins only."</strong>" Reward models are trained and inspected by administrators."</p>
                <p><a href="/">"Back to the projects"</a></p>
            </div>
        }
        .into_any(),
        _ => view! { <p class="status" id="models-loading">"Loading…"</p> }.into_any(),
    }
}

/// The coloured status of a run; its text is the wire status.
#[component]
pub fn StatusBadge(#[prop(into)] status: Signal<String>) -> impl IntoView {
    view! {
        <span class=move || format!("badge status-badge status-{}", status.get())>
            {move || status.get()}
        </span>
    }
}

/// Calls `tick` every `every_ms` while `active` holds; the timer stops when it turns false or the
/// component that called this is unmounted.
pub(crate) fn poll_while(active: Signal<bool>, every_ms: u64, tick: impl Fn() + Clone + 'static) {
    Effect::new(move || {
        let on = active.get();
        #[cfg(feature = "hydrate")]
        if on {
            let every = std::time::Duration::from_millis(every_ms);
            if let Ok(handle) = set_interval_with_handle(tick.clone(), every) {
                on_cleanup(move || handle.clear());
            }
        }
        #[cfg(not(feature = "hydrate"))]
        let _ = (on, every_ms, &tick);
    });
}

/// Reloads the list at `url` into `list` unless a reload is already under way; a failed
/// refresh keeps the list that is shown.
#[cfg_attr(not(feature = "hydrate"), allow(unused_variables))]
pub(crate) fn refresh_list<T>(url: &'static str, list: Loaded<T>, busy: StoredValue<bool>)
where
    T: serde::de::DeserializeOwned + Send + Sync + 'static,
{
    if busy.try_get_value() != Some(false) {
        return;
    }
    busy.set_value(true);
    #[cfg(feature = "hydrate")]
    leptos::task::spawn_local(async move {
        use crate::api::{ApiError, get_json};
        let result = get_json::<Vec<T>>(url).await;
        if busy.try_set_value(false).is_some() {
            return; // the page is gone
        }
        match result {
            Ok(items) => list.set(Some(Ok(items))),
            Err(ApiError::Unauthorized) => {}
            Err(e) if list.with_untracked(|r| matches!(r, Some(Ok(_)))) => {
                leptos::logging::warn!("GET {url}: {}", e.message());
            }
            Err(e) => list.set(Some(Err(e.message()))),
        }
    });
}

/// Puts a just-created run first in `list`, replacing an older copy with the same `id`.
#[cfg(feature = "hydrate")]
pub(crate) fn put_first<T: Send + Sync + 'static>(
    list: Loaded<T>,
    item: T,
    id: impl Fn(&T) -> i32,
) {
    list.update(|r| match r {
        Some(Ok(items)) => {
            let new = id(&item);
            items.retain(|m| id(m) != new);
            items.insert(0, item);
        }
        _ => *r = Some(Ok(vec![item])),
    });
}

/// The value getter and `input` handler of a text field bound to `signal`.
pub(crate) fn text_field(
    signal: RwSignal<String>,
) -> (
    impl Fn() -> String + Copy,
    impl Fn(leptos::ev::Event) + Copy,
) {
    (
        move || signal.get(),
        move |ev: leptos::ev::Event| signal.set(event_target_value(&ev)),
    )
}

#[component]
pub fn ModelsPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let projects: Loaded<ProjectInfo> = RwSignal::new(None);
    let datasets: Loaded<DatasetInfo> = RwSignal::new(None);
    let runs: Loaded<RewardModelInfo> = RwSignal::new(None);
    let busy = StoredValue::new(false);
    let started = StoredValue::new(false);

    // Everything here is admin-only; wait until we know who this is.
    Effect::new(move || {
        if !current.is_admin() || started.get_value() {
            return;
        }
        started.set_value(true);
        refresh_list(RUNS_URL, runs, busy);
        #[cfg(feature = "hydrate")]
        {
            use crate::api::get_json;
            leptos::task::spawn_local(async move {
                let r = get_json::<Vec<ProjectInfo>>("/api/v1/projects").await;
                projects.try_set(Some(r.map_err(|e| e.message())));
            });
            leptos::task::spawn_local(async move {
                let r = get_json::<Vec<DatasetInfo>>("/api/v1/datasets").await;
                datasets.try_set(Some(r.map_err(|e| e.message())));
            });
        }
    });
    let any_active = Signal::derive(move || {
        runs.with(|r| matches!(r, Some(Ok(list)) if list.iter().any(|m| is_active(&m.status))))
    });
    poll_while(any_active, LIST_POLL_MS, move || {
        refresh_list(RUNS_URL, runs, busy)
    });

    view! {
        <Title text="Reward models · Uni-RLHF"/>
        <TopBar/>
        <main class="page" id="models">
            <h1>"Reward models"</h1>
            {move || match access(current) {
                Access::Admin => view! {
                    <NewModelSection projects datasets runs/>
                    <RunsSection runs projects/>
                }
                .into_any(),
                other => view! { <AccessNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

#[component]
fn NewModelSection(
    projects: Loaded<ProjectInfo>,
    datasets: Loaded<DatasetInfo>,
    runs: Loaded<RewardModelInfo>,
) -> impl IntoView {
    view! {
        <section aria-labelledby="new-model-heading" class="model-form-section">
            <h2 id="new-model-heading">"Train a reward model"</h2>
            {move || match projects.get() {
                None => view! { <p class="status">"Loading projects…"</p> }.into_any(),
                Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                Some(Ok(list)) if list.is_empty() => view! {
                    <p class="status" id="no-projects">
                        "There are no projects yet: create one and collect labels first."
                    </p>
                }
                .into_any(),
                Some(Ok(list)) => view! { <NewModelForm projects=list datasets runs/> }.into_any(),
            }}
        </section>
    }
}

#[component]
fn NewModelForm(
    projects: Vec<ProjectInfo>,
    datasets: Loaded<DatasetInfo>,
    runs: Loaded<RewardModelInfo>,
) -> impl IntoView {
    let projects = StoredValue::new(projects);
    let first = projects.with_value(|p| p.iter().find(|p| !p.archived).or(p.first()).map(|p| p.id));
    let project_id = RwSignal::new(first);
    let kind = RwSignal::new("mlp".to_string());
    let epochs = RwSignal::new(
        default_epochs("mlp")
            .map(|d| d.to_string())
            .unwrap_or_default(),
    );
    let lr = RwSignal::new(String::new());
    let batch_size = RwSignal::new(String::new());
    let ensemble = RwSignal::new(String::new());
    let seed = RwSignal::new(String::new());
    let val_fraction = RwSignal::new(String::new());
    let submitting = RwSignal::new(false);
    let error = RwSignal::new(None::<String>);
    let created = RwSignal::new(None::<i32>);

    let selected = move || {
        project_id
            .get()
            .and_then(|id| projects.with_value(|p| p.iter().find(|p| p.id == id).cloned()))
    };
    let cnn_ok = Memo::new(move |_| {
        selected().is_some_and(|p| {
            datasets.with(|d| {
                has_frames(
                    &p,
                    d.as_ref().and_then(|r| r.as_ref().ok()).map(Vec::as_slice),
                )
            })
        })
    });
    let set_kind = move |new: String| {
        let old = kind.get_untracked();
        if old != new {
            epochs.update(|e| *e = epochs_after_kind_change(e, &old, &new));
            kind.set(new);
        }
    };
    // The CNN is only offered for image datasets; leave it when the project has none.
    Effect::new(move || {
        if !cnn_ok.get() && kind.with(|k| k == "cnn") {
            set_kind("mlp".into());
        }
    });

    let submit = move || {
        if submitting.get_untracked() {
            return;
        }
        let Some(project_id) = project_id.get_untracked() else {
            error.set(Some("Choose a project.".into()));
            return;
        };
        let input = SettingsInput {
            epochs: epochs.get_untracked(),
            lr: lr.get_untracked(),
            batch_size: batch_size.get_untracked(),
            ensemble: ensemble.get_untracked(),
            seed: seed.get_untracked(),
            val_fraction: val_fraction.get_untracked(),
        };
        let settings = match build_settings(&input) {
            Ok(s) => s,
            Err(e) => {
                error.set(Some(e));
                return;
            }
        };
        let body = crate::wire::CreateRewardModel {
            project_id,
            kind: kind.get_untracked(),
            settings,
        };
        error.set(None);
        created.set(None);
        submitting.set(true);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::{ApiError, post_json};
            let result = post_json::<_, RewardModelInfo>(RUNS_URL, &body).await;
            if submitting.try_set(false).is_some() {
                return; // the page is gone
            }
            match result {
                Ok(info) => {
                    created.set(Some(info.id));
                    put_first(runs, info, |m| m.id);
                }
                Err(ApiError::Unauthorized) => {}
                Err(e) => error.set(Some(e.message())),
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = (body, runs);
    };

    let (epochs_value, epochs_input) = text_field(epochs);
    let (lr_value, lr_input) = text_field(lr);
    let (batch_value, batch_input) = text_field(batch_size);
    let (ensemble_value, ensemble_input) = text_field(ensemble);
    let (seed_value, seed_input) = text_field(seed);
    let (vf_value, vf_input) = text_field(val_fraction);

    let kind_hint = move || match kind.get().as_str() {
        "cnn" => "Convolutional reward model on the image frames.",
        "transformer" => "Preference Transformer: non-Markovian rewards weighted by attention.",
        _ => "An ensemble of MLPs on (observation, action), trained with the Bradley–Terry loss.",
    };
    let project_hint = move || {
        selected().map(|p| {
            let labels = p.progress.total_labels;
            let mut hint = match labels {
                0 => format!(
                    "No labels yet ({} feedback): collect some first",
                    p.feedback_type.as_str()
                ),
                1 => format!("1 label so far, {} feedback", p.feedback_type.as_str()),
                n => format!("{n} labels so far, {} feedback", p.feedback_type.as_str()),
            };
            if !cnn_ok.get() {
                hint.push_str("; no image frames, so no CNN");
            }
            hint
        })
    };

    view! {
        <form
            id="new-model-form"
            class="model-form"
            on:submit=move |ev| {
                ev.prevent_default();
                submit();
            }
        >
            <div class="form-grid">
                <div class="field">
                    <label for="model-project">"Project"</label>
                    <select
                        id="model-project"
                        on:change=move |ev| {
                            project_id.set(event_target_value(&ev).parse().ok());
                            created.set(None);
                        }
                    >
                        {projects.with_value(|list| list.iter().map(|p| {
                            let id = p.id;
                            let name = if p.archived { format!("{} (archived)", p.name) } else { p.name.clone() };
                            view! {
                                <option value=id.to_string() prop:selected=move || project_id.get() == Some(id)>
                                    {name}
                                </option>
                            }
                        }).collect_view())}
                    </select>
                    <p class="field-hint" id="model-project-hint">{project_hint}</p>
                </div>
                <div class="field">
                    <label for="model-kind">"Architecture"</label>
                    <select id="model-kind" on:change=move |ev| set_kind(event_target_value(&ev))>
                        {KINDS.iter().map(|&(value, label)| {
                            let disabled = move || value == "cnn" && !cnn_ok.get();
                            view! {
                                <option value=value disabled=disabled prop:selected=move || kind.with(|k| k == value)>
                                    {label}
                                </option>
                            }
                        }).collect_view()}
                    </select>
                    <p class="field-hint" id="model-kind-hint">{kind_hint}</p>
                </div>
                <div class="field">
                    <label for="model-epochs">"Epochs"</label>
                    <input
                        id="model-epochs"
                        type="number"
                        min="1"
                        step="1"
                        inputmode="numeric"
                        placeholder="server default"
                        prop:value=epochs_value
                        on:input=epochs_input
                    />
                    <p class="field-hint">"Empty: the server's default."</p>
                </div>
            </div>
            <details class="advanced-settings" id="advanced-settings">
                <summary>"Advanced settings"</summary>
                <p class="field-hint">"Leave a field empty to keep the paper's default for the architecture."</p>
                <div class="form-grid">
                    <div class="field">
                        <label for="model-lr">"Learning rate"</label>
                        <input id="model-lr" type="number" min="0" step="any" inputmode="decimal"
                            placeholder="default" prop:value=lr_value on:input=lr_input/>
                    </div>
                    <div class="field">
                        <label for="model-batch-size">"Batch size"</label>
                        <input id="model-batch-size" type="number" min="1" step="1" inputmode="numeric"
                            placeholder="default" prop:value=batch_value on:input=batch_input/>
                    </div>
                    <div class="field">
                        <label for="model-ensemble">"Ensemble size"</label>
                        <input id="model-ensemble" type="number" min="1" step="1" inputmode="numeric"
                            placeholder="default" prop:value=ensemble_value on:input=ensemble_input/>
                    </div>
                    <div class="field">
                        <label for="model-seed">"Seed"</label>
                        <input id="model-seed" type="number" min="0" step="1" inputmode="numeric"
                            placeholder="default" prop:value=seed_value on:input=seed_input/>
                    </div>
                    <div class="field">
                        <label for="model-val-fraction">"Validation fraction"</label>
                        <input id="model-val-fraction" type="number" min="0" max="0.99" step="any"
                            inputmode="decimal" placeholder="default" prop:value=vf_value on:input=vf_input/>
                    </div>
                </div>
            </details>
            {move || error.get().map(|e| view! { <p class="error" id="new-model-error" role="alert">{e}</p> })}
            <div class="form-actions">
                <button
                    type="submit"
                    id="start-training"
                    class="button button-primary"
                    disabled=move || submitting.get() || project_id.with(Option::is_none)
                >
                    {move || if submitting.get() { "Starting…" } else { "Start training" }}
                </button>
                {move || created.get().map(|id| view! {
                    <p class="notice notice-ok" id="new-model-created" role="status">
                        {format!("Run #{id} is queued. ")}
                        <a href=format!("/models/{id}")>"Follow its training"</a>
                    </p>
                })}
            </div>
        </form>
    }
    .into_any()
}

#[component]
fn RunsSection(runs: Loaded<RewardModelInfo>, projects: Loaded<ProjectInfo>) -> impl IntoView {
    view! {
        <section aria-labelledby="runs-heading" class="runs-section">
            <h2 id="runs-heading">"Runs"</h2>
            {move || match runs.with(|r| r.as_ref().map(|r| r.as_ref().map(Vec::len).map_err(Clone::clone))) {
                None => view! { <p class="status" id="models-table-loading">"Loading runs…"</p> }.into_any(),
                Some(Err(e)) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
                Some(Ok(0)) => view! {
                    <p class="status" id="no-models">"No reward models yet. Start one above."</p>
                }
                .into_any(),
                Some(Ok(_)) => view! { <RunsTable runs projects/> }.into_any(),
            }}
        </section>
    }
}

#[component]
fn RunsTable(runs: Loaded<RewardModelInfo>, projects: Loaded<ProjectInfo>) -> impl IntoView {
    let list = move || {
        runs.with(|r| match r {
            Some(Ok(list)) => list.clone(),
            _ => Vec::new(),
        })
    };
    view! {
        <div class="table-wrap">
            <table class="models-table" id="models-table">
                <thead>
                    <tr>
                        <th scope="col">"Run"</th>
                        <th scope="col">"Project"</th>
                        <th scope="col" class="optional-col">"Architecture"</th>
                        <th scope="col">"Status"</th>
                        <th scope="col" class="num">"Epochs"</th>
                        <th scope="col" class="num">"Best val. acc."</th>
                        <th scope="col" class="optional-col">"Started (UTC)"</th>
                        <th scope="col" class="optional-col">"Finished (UTC)"</th>
                    </tr>
                </thead>
                <tbody>
                    <For
                        each=list
                        key=|m| (m.id, m.status.clone(), m.epochs.len(), m.report.is_some(), m.finished_at.clone())
                        children=move |m| view! { <RunRow m projects/> }
                    />
                </tbody>
            </table>
        </div>
    }
    .into_any()
}

#[component]
fn RunRow(m: RewardModelInfo, projects: Loaded<ProjectInfo>) -> impl IntoView {
    let id = m.id;
    let href = format!("/models/{id}");
    let project_id = m.project_id;
    let done = m.epochs.len();
    let epochs = match planned_epochs(&m.settings) {
        Some(n) => format!("{done} / {n}"),
        None => done.to_string(),
    };
    let best = best_accuracy(&m).map(percent).unwrap_or_else(|| "–".into());
    let time = |t: Option<String>| match t {
        Some(t) => {
            view! { <time datetime=t.clone() title=short_time(&t)>{compact_time(&t)}</time> }
                .into_any()
        }
        None => view! { <span class="muted">"–"</span> }.into_any(),
    };
    view! {
        <tr data-model-id=id data-status=m.status.clone()>
            <td>
                <a class="run-link" href=href aria-label=format!("Run #{id}: details")>
                    {format!("#{id}")}
                </a>
            </td>
            <td class="project-cell">{move || project_name(projects, project_id)}</td>
            <td class="optional-col">{kind_label(&m.kind).to_string()}</td>
            <td><StatusBadge status=m.status.clone()/></td>
            <td class="num">{epochs}</td>
            <td class="num">{best}</td>
            <td class="optional-col">{time(m.started_at.clone())}</td>
            <td class="optional-col">{time(m.finished_at.clone())}</td>
        </tr>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::{EpochInfo, RewardReport};
    use serde_json::json;

    fn input(epochs: &str) -> SettingsInput {
        SettingsInput {
            epochs: epochs.into(),
            ..Default::default()
        }
    }

    #[test]
    fn settings_only_carry_filled_fields() {
        assert_eq!(build_settings(&input("")).unwrap(), json!({}));
        assert_eq!(
            build_settings(&input(" 50 ")).unwrap(),
            json!({"epochs": 50})
        );
        let all = SettingsInput {
            epochs: "10".into(),
            lr: "3e-4".into(),
            batch_size: "64".into(),
            ensemble: "3".into(),
            seed: "0".into(),
            val_fraction: "0.2".into(),
        };
        assert_eq!(
            build_settings(&all).unwrap(),
            json!({"epochs": 10, "lr": 0.0003, "batch_size": 64, "ensemble_size": 3, "seed": 0, "val_fraction": 0.2})
        );
    }

    #[test]
    fn settings_reject_bad_numbers() {
        assert!(build_settings(&input("0")).unwrap_err().contains("Epochs"));
        assert!(build_settings(&input("2.5")).is_err());
        assert!(build_settings(&input("-3")).is_err());
        let bad = |f: fn(&mut SettingsInput)| {
            let mut i = SettingsInput::default();
            f(&mut i);
            build_settings(&i)
        };
        assert!(
            bad(|i| i.lr = "0".into())
                .unwrap_err()
                .contains("Learning rate")
        );
        assert!(bad(|i| i.lr = "abc".into()).is_err());
        assert!(bad(|i| i.batch_size = "0".into()).is_err());
        assert!(bad(|i| i.ensemble = "0".into()).is_err());
        assert!(bad(|i| i.seed = "-1".into()).is_err());
        assert!(bad(|i| i.val_fraction = "1".into()).is_err());
        assert_eq!(
            bad(|i| i.val_fraction = "0".into()).unwrap(),
            json!({"val_fraction": 0.0})
        );
    }

    #[test]
    fn epochs_follow_the_architecture_unless_edited() {
        assert_eq!(epochs_after_kind_change("50", "mlp", "transformer"), "100");
        assert_eq!(epochs_after_kind_change("100", "transformer", "mlp"), "50");
        assert_eq!(epochs_after_kind_change("", "mlp", "transformer"), "100");
        assert_eq!(epochs_after_kind_change("7", "mlp", "transformer"), "7");
        assert_eq!(default_epochs("cnn"), Some(50));
    }

    #[test]
    fn times_are_shortened() {
        assert_eq!(
            short_time("2026-05-01T12:34:56.789Z"),
            "2026-05-01 12:34:56 UTC"
        );
        assert_eq!(
            short_time("2026-05-01T12:34:56+02:00"),
            "2026-05-01 12:34:56 +02:00"
        );
        assert_eq!(short_time("yesterday"), "yesterday");
        assert_eq!(compact_time("2026-05-01T12:34:56.789Z"), "2026-05-01 12:34");
        assert_eq!(
            compact_time("2026-05-01T12:34:56+02:00"),
            "2026-05-01 12:34:56 +02:00"
        );
    }

    #[test]
    fn run_figures() {
        let epoch = |e: i32, acc: f64| EpochInfo {
            epoch: e,
            train_loss: 0.5,
            val_accuracy: acc,
            val_accuracy_no_ties: None,
            seconds: 1.0,
        };
        let mut m = RewardModelInfo {
            id: 1,
            project_id: 1,
            dataset_id: 1,
            kind: "mlp".into(),
            status: "running".into(),
            settings: json!({"epochs": 50}),
            error: None,
            created_at: String::new(),
            started_at: None,
            finished_at: None,
            epochs: vec![epoch(1, 0.6), epoch(2, 0.8), epoch(3, 0.7)],
            report: None,
            round: None,
        };
        assert_eq!(best_accuracy(&m), Some(0.8));
        assert_eq!(planned_epochs(&m.settings), Some(50));
        m.report = Some(RewardReport {
            val_accuracy: 0.85,
            ..Default::default()
        });
        assert_eq!(best_accuracy(&m), Some(0.85));
        m.epochs.clear();
        m.report = None;
        assert_eq!(best_accuracy(&m), None);
        assert_eq!(planned_epochs(&json!({})), None);
        assert_eq!(percent(0.8734), "87.3%");
        assert!(is_active("queued") && is_active("running"));
        assert!(!is_active("succeeded") && !is_active("failed") && !is_active("cancelled"));
        assert_eq!(kind_label("transformer"), "Preference Transformer");
    }
}
