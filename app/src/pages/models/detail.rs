//! `/models/:id`: one training run. Polls the run every second while it is queued or running,
//! so its loss and accuracy curves grow live; shows the result (figures and a scatter plot of
//! true vs learned rewards), the settings, the error of a failed run, and the downloads.

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_params_map;
use serde_json::Value;

use super::{
    Access, AccessNotice, Loaded, RUNS_URL, access, is_active, kind_label, percent, planned_epochs,
    poll_while, project_name, short_time,
};
use crate::components::charts::{
    LineChart, ScatterPlot, Series, TickFormat, format_value, pearson,
};
use crate::components::{CurrentUser, TopBar};
use crate::wire::{EpochInfo, ProjectInfo, RewardModelInfo, RewardReport};

/// How often a queued or running run is fetched again.
const POLL_MS: u64 = 1000;

/// The cancel button's state.
#[cfg_attr(not(feature = "hydrate"), allow(dead_code))]
#[derive(Clone, Debug, PartialEq)]
enum Cancel {
    Idle,
    Sending,
    /// Accepted; the worker stops at its next check.
    Requested,
    Failed(String),
}

/// State of the page, `Copy` so every closure can hold it.
#[derive(Clone, Copy)]
struct RunView {
    id: Memo<Option<i32>>,
    /// `None` while loading; an error only when nothing could be loaded.
    info: RwSignal<Option<Result<RewardModelInfo, String>>>,
    /// A refresh failed after the run was shown; polling goes on.
    refresh_error: RwSignal<Option<String>>,
    cancel: RwSignal<Cancel>,
    /// A GET is under way.
    busy: StoredValue<bool>,
}

impl RunView {
    /// Fetches the run `id` unless a fetch is already under way.
    #[cfg_attr(not(feature = "hydrate"), allow(unused_variables))]
    fn fetch(self, id: i32) {
        if self.busy.try_get_value() != Some(false) {
            return;
        }
        self.busy.set_value(true);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::{ApiError, get_json};
            let result = get_json::<RewardModelInfo>(&format!("{RUNS_URL}/{id}")).await;
            if self.busy.try_set_value(false).is_some() {
                return; // the page is gone
            }
            match self.id.try_get_untracked() {
                Some(Some(now)) if now == id => {}
                // The page moved on to another run while this one was loading.
                Some(Some(now)) => return self.fetch(now),
                _ => return,
            }
            match result {
                Ok(m) => {
                    self.info.set(Some(Ok(m)));
                    self.refresh_error.set(None);
                }
                Err(ApiError::Unauthorized) => {}
                Err(e) if self.info.with_untracked(|i| matches!(i, Some(Ok(_)))) => {
                    self.refresh_error.set(Some(e.message()));
                }
                Err(e) => self.info.set(Some(Err(e.message()))),
            }
        });
    }

    /// Asks the server to stop the run, then shows what it says.
    fn cancel(self) {
        let Some(id) = self.id.get_untracked() else {
            return;
        };
        if matches!(
            self.cancel.get_untracked(),
            Cancel::Sending | Cancel::Requested
        ) {
            return;
        }
        self.cancel.set(Cancel::Sending);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::{ApiError, post_empty};
            let result = post_empty(&format!("{RUNS_URL}/{id}/cancel")).await;
            match result {
                Ok(()) => {
                    if self.cancel.try_set(Cancel::Requested).is_none() {
                        self.fetch(id);
                    }
                }
                Err(ApiError::Unauthorized) => {}
                Err(e) => {
                    self.cancel.try_set(Cancel::Failed(e.message()));
                }
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = id;
    }
}

#[component]
pub fn ModelPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let params = use_params_map();
    let id = Memo::new(move |_| params.read().get("id").and_then(|s| s.parse::<i32>().ok()));
    let page = RunView {
        id,
        info: RwSignal::new(None),
        refresh_error: RwSignal::new(None),
        cancel: RwSignal::new(Cancel::Idle),
        busy: StoredValue::new(false),
    };
    let projects: Loaded<ProjectInfo> = RwSignal::new(None);

    // (Re)load when the id changes, once we know this is an admin.
    Effect::new(move || {
        let id = id.get();
        if !current.is_admin() {
            return;
        }
        page.info.set(None);
        page.refresh_error.set(None);
        page.cancel.set(Cancel::Idle);
        match id {
            Some(id) => page.fetch(id),
            None => page
                .info
                .set(Some(Err("There is no such reward model.".into()))),
        }
    });
    // Project names, for the heading.
    Effect::new(move || {
        if !current.is_admin() || projects.with_untracked(Option::is_some) {
            return;
        }
        projects.set(Some(Ok(Vec::new())));
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            let r = crate::api::get_json::<Vec<ProjectInfo>>("/api/v1/projects").await;
            projects.try_set(Some(r.map_err(|e| e.message())));
        });
    });

    let model = Memo::new(move |_| {
        page.info
            .with(|i| i.as_ref().and_then(|r| r.as_ref().ok()).cloned())
    });
    let active =
        Signal::derive(move || model.with(|m| m.as_ref().is_some_and(|m| is_active(&m.status))));
    poll_while(active, POLL_MS, move || {
        if let Some(Some(id)) = id.try_get_untracked() {
            page.fetch(id);
        }
    });

    let title = move || match id.get() {
        Some(id) => format!("Reward model #{id} · Uni-RLHF"),
        None => "Reward model · Uni-RLHF".into(),
    };
    view! {
        <Title text=title/>
        <TopBar/>
        <main class="page" id="model-page">
            <p class="crumbs">
                <a href="/models">"Reward models"</a>
                {move || id.get().map(|id| format!(" › #{id}"))}
            </p>
            {move || match access(current) {
                Access::Admin => view! {
                    {move || match page.info.with(|i| i.as_ref().map(|r| r.as_ref().err().cloned())) {
                        None => view! { <p class="status" id="model-loading">"Loading the run…"</p> }.into_any(),
                        Some(Some(e)) => view! {
                            <div class="notice notice-error" id="model-load-error" role="alert">
                                <p>{e}</p>
                                <a class="button" href="/models">"All reward models"</a>
                            </div>
                        }
                        .into_any(),
                        Some(None) => ().into_any(),
                    }}
                    <Show when=move || model.with(Option::is_some)>
                        <RunDetail page model projects/>
                    </Show>
                }
                .into_any(),
                other => view! {
                    <h1>"Reward model"</h1>
                    <AccessNotice access=other/>
                }
                .into_any(),
            }}
        </main>
    }
}

/// A field of the shown run (tracked); `default` while there is none.
fn field<T>(
    model: Memo<Option<RewardModelInfo>>,
    f: impl Fn(&RewardModelInfo) -> T,
    default: T,
) -> T {
    model.with(|m| m.as_ref().map(f).unwrap_or(default))
}

#[component]
fn RunDetail(
    page: RunView,
    model: Memo<Option<RewardModelInfo>>,
    projects: Loaded<ProjectInfo>,
) -> impl IntoView {
    let status = Signal::derive(move || field(model, |m| m.status.clone(), String::new()));
    let run_id = move || field(model, |m| m.id, 0);
    let heading = move || format!("Reward model #{}", run_id());
    let subtitle = move || {
        model
            .with(|m| {
                m.as_ref()
                    .map(|m| (m.project_id, kind_label(&m.kind).to_string()))
            })
            .map(|(pid, kind)| format!("{} · {kind}", project_name(projects, pid)))
    };
    let error = move || {
        field(
            model,
            |m| m.error.clone().filter(|_| m.status == "failed"),
            None,
        )
    };
    let succeeded = move || status.with(|s| s == "succeeded");
    let active = move || status.with(|s| is_active(s));
    let report = Memo::new(move |_| field(model, |m| m.report.clone(), None));

    let loss = Signal::derive(move || field(model, |m| loss_series(&m.epochs), Vec::new()));
    let accuracy = Signal::derive(move || field(model, |m| accuracy_series(&m.epochs), Vec::new()));

    view! {
        <div class="model-head">
            <h1>{heading}</h1>
            <span id="model-status" class=move || format!("badge status-badge status-{}", status.get())>
                {move || status.get()}
            </span>
        </div>
        <p class="model-subtitle muted">{subtitle}</p>
        {move || page.refresh_error.get().map(|e| view! {
            <p class="error" id="model-refresh-error" role="status">{format!("Could not refresh: {e}")}</p>
        })}
        {move || status.with(|s| s == "cancelled").then(|| view! {
            <p class="notice" id="model-cancelled">"This run was cancelled before it finished; no model was kept."</p>
        })}
        {move || error().map(|e| view! {
            <div class="notice notice-error" id="model-error" role="alert">
                <p><strong>"Training failed: "</strong>{e}</p>
            </div>
        })}
        <Progress model/>
        <div class="model-actions">
            <Show when=active>
                <CancelButton page/>
            </Show>
            <Show when=succeeded>
                <Downloads id=Signal::derive(run_id)/>
            </Show>
        </div>
        <section class="chart-row" aria-label="Training curves">
            <div class="chart-card">
                <LineChart
                    id="loss-chart"
                    title="Training loss"
                    series=loss
                    x_label="Epoch"
                    y_label="Loss"
                    x_integer=true
                    empty_text="Waiting for the first epoch…"
                />
            </div>
            <div class="chart-card">
                <LineChart
                    id="accuracy-chart"
                    title="Validation accuracy"
                    series=accuracy
                    x_label="Epoch"
                    y_label="Accuracy"
                    y_range=(0.0, 1.0)
                    y_format=TickFormat::Percent
                    x_integer=true
                    empty_text="Waiting for the first epoch…"
                />
            </div>
        </section>
        {move || report.get().map(|r| view! { <ReportSection report=r/> })}
        <Settings model/>
    }
    .into_any()
}

#[component]
fn Progress(model: Memo<Option<RewardModelInfo>>) -> impl IntoView {
    let counts = move || {
        field(
            model,
            |m| (m.epochs.len() as u64, planned_epochs(&m.settings)),
            (0, None),
        )
    };
    let text = move || match counts() {
        (done, Some(total)) => format!("{done} of {total} epochs"),
        (done, None) => format!("{done} epoch(s)"),
    };
    let times = move || {
        model.with(|m| {
            m.as_ref()
                .map(|m| {
                    let mut parts = vec![format!("created {}", short_time(&m.created_at))];
                    if let Some(t) = &m.started_at {
                        parts.push(format!("started {}", short_time(t)));
                    }
                    if let Some(t) = &m.finished_at {
                        parts.push(format!("finished {}", short_time(t)));
                    }
                    parts.join(" · ")
                })
                .unwrap_or_default()
        })
    };
    view! {
        <div class="model-progress">
            <p class="progress-line" id="model-epochs-done">{text}</p>
            {move || match counts() {
                (done, Some(total)) if total > 0 => view! {
                    <progress max=total value=done.min(total) aria-labelledby="model-epochs-done"></progress>
                }
                .into_any(),
                _ => ().into_any(),
            }}
            <p class="muted model-times" id="model-times">{times}</p>
        </div>
    }
    .into_any()
}

#[component]
fn CancelButton(page: RunView) -> impl IntoView {
    let state = page.cancel;
    view! {
        <button
            type="button"
            id="cancel-training"
            class="button"
            disabled=move || matches!(state.get(), Cancel::Sending | Cancel::Requested)
            on:click=move |_| page.cancel()
        >
            {move || match state.get() {
                Cancel::Sending => "Cancelling…",
                Cancel::Requested => "Cancel requested",
                _ => "Cancel training",
            }}
        </button>
        {move || match state.get() {
            Cancel::Failed(e) => Some(view! { <p class="error" id="cancel-error" role="alert">{e}</p> }),
            _ => None,
        }}
    }
}

#[component]
fn Downloads(id: Signal<i32>) -> impl IntoView {
    let url = move |tail: &str| format!("{RUNS_URL}/{}/{tail}", id.get());
    view! {
        <div class="downloads" id="model-downloads">
            <a class="button button-primary" download id="download-artifact" href=move || url("artifact")>
                "Model (zip)"
            </a>
            <a class="button" download id="download-relabel-hdf5" href=move || url("relabel?format=hdf5")>
                "Relabelled dataset (HDF5)"
            </a>
            <a class="button" download id="download-relabel-npz" href=move || url("relabel?format=npz")>
                "Relabelled dataset (NPZ)"
            </a>
        </div>
    }
}

#[component]
fn ReportSection(report: RewardReport) -> impl IntoView {
    let points: Vec<(f64, f64)> = report
        .scatter
        .iter()
        .map(|&[t, l]| (f64::from(t), f64::from(l)))
        .collect();
    let r = report.pearson.or_else(|| pearson(&points));
    let labels = report.train_labels + report.val_labels;
    let scatter = (!points.is_empty()).then(|| {
        let title = scatter_title(r);
        view! {
            <div class="chart-card scatter-card">
                <ScatterPlot
                    id="scatter-plot"
                    title=title
                    points=points
                    x_label="True reward"
                    y_label="Learned reward"
                    fit_line=true
                />
            </div>
        }
    });
    view! {
        <section class="report" id="model-report" aria-labelledby="report-heading">
            <h2 id="report-heading">"Result"</h2>
            <div class="report-body">
                <dl class="figures">
                    <div class="figure">
                        <dt>"Validation accuracy"</dt>
                        <dd id="report-val-accuracy">{percent(report.val_accuracy)}</dd>
                    </div>
                    {report.val_accuracy_no_ties.map(|v| view! {
                        <div class="figure">
                            <dt>"… without ties"</dt>
                            <dd id="report-val-accuracy-no-ties">{percent(v)}</dd>
                        </div>
                    })}
                    <div class="figure">
                        <dt>"Labels used"</dt>
                        <dd id="report-labels">{labels}</dd>
                        <dd class="figure-note">
                            {format!("{} train · {} validation", report.train_labels, report.val_labels)}
                        </dd>
                    </div>
                    {r.map(|r| view! {
                        <div class="figure">
                            <dt>"Pearson r (true vs learned)"</dt>
                            <dd id="report-pearson">{format!("{r:.3}")}</dd>
                        </div>
                    })}
                </dl>
                {scatter}
            </div>
        </section>
    }
    .into_any()
}

#[component]
fn Settings(model: Memo<Option<RewardModelInfo>>) -> impl IntoView {
    let rows = move || field(model, |m| settings_rows(&m.settings), Vec::new());
    view! {
        <section class="model-settings" aria-labelledby="settings-heading">
            <h2 id="settings-heading">"Settings"</h2>
            {move || {
                let rows = rows();
                if rows.is_empty() {
                    view! { <p class="status" id="model-settings">"The architecture's defaults."</p> }.into_any()
                } else {
                    view! {
                        <dl class="settings-list" id="model-settings">
                            {rows.into_iter().map(|(k, v)| view! {
                                <div class="setting"><dt>{k}</dt><dd>{v}</dd></div>
                            }).collect_view()}
                        </dl>
                    }
                    .into_any()
                }
            }}
        </section>
    }
    .into_any()
}

// ---- pure helpers ----

/// The loss curve.
pub fn loss_series(epochs: &[EpochInfo]) -> Vec<Series> {
    vec![Series::new(
        "train loss",
        epochs
            .iter()
            .map(|e| (f64::from(e.epoch), e.train_loss))
            .collect(),
    )]
}

/// The accuracy curves: always the accuracy, and the one without ties when the run reports it.
pub fn accuracy_series(epochs: &[EpochInfo]) -> Vec<Series> {
    let mut out = vec![Series::new(
        "validation accuracy",
        epochs
            .iter()
            .map(|e| (f64::from(e.epoch), e.val_accuracy))
            .collect(),
    )];
    if epochs.iter().any(|e| e.val_accuracy_no_ties.is_some()) {
        out.push(Series::new(
            "without ties",
            epochs
                .iter()
                .map(|e| {
                    (
                        f64::from(e.epoch),
                        e.val_accuracy_no_ties.unwrap_or(f64::NAN),
                    )
                })
                .collect(),
        ));
    }
    out
}

/// The scatter plot's title, with Pearson r when known.
pub fn scatter_title(r: Option<f64>) -> String {
    match r {
        Some(r) if r.is_finite() => format!("True vs learned step reward (Pearson r = {r:.3})"),
        _ => "True vs learned step reward".into(),
    }
}

/// Readable names for the settings a run was started with.
fn setting_label(key: &str) -> String {
    match key {
        "kind" => "Architecture".into(),
        "epochs" => "Epochs".into(),
        "lr" => "Learning rate".into(),
        "batch_size" => "Batch size".into(),
        "ensemble" | "ensemble_size" => "Ensemble size".into(),
        "seed" => "Seed".into(),
        "val_fraction" => "Validation fraction".into(),
        "weight_decay" => "Weight decay".into(),
        other => other.replace('_', " "),
    }
}

/// `(label, value)` rows of a run's settings, in key order: the top-level values and the
/// section of the chosen architecture (`kind`); the other architectures' sections are left out,
/// since they did not apply to this run.
pub fn settings_rows(settings: &Value) -> Vec<(String, String)> {
    let Some(map) = settings.as_object() else {
        return Vec::new();
    };
    let kind = map.get("kind").and_then(Value::as_str);
    let mut rows = Vec::new();
    for (k, v) in map {
        match v {
            Value::Object(section) => {
                if Some(k.as_str()) == kind {
                    rows.extend(
                        section
                            .iter()
                            .map(|(sk, sv)| (setting_label(sk), value_text(sv))),
                    );
                }
            }
            _ => rows.push((setting_label(k), value_text(v))),
        }
    }
    rows
}

fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => match n.as_f64() {
            Some(f) if n.is_f64() => format_value(f, 6),
            _ => n.to_string(),
        },
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn epoch(e: i32, no_ties: Option<f64>) -> EpochInfo {
        EpochInfo {
            epoch: e,
            train_loss: 1.0 / f64::from(e),
            val_accuracy: 0.5 + 0.01 * f64::from(e),
            val_accuracy_no_ties: no_ties,
            seconds: 0.5,
        }
    }

    #[test]
    fn series_from_epochs() {
        let epochs = [epoch(1, None), epoch(2, None)];
        let loss = loss_series(&epochs);
        assert_eq!(loss.len(), 1);
        assert_eq!(loss[0].points, vec![(1.0, 1.0), (2.0, 0.5)]);
        assert_eq!(accuracy_series(&epochs).len(), 1);
        let epochs = [epoch(1, None), epoch(2, Some(0.9))];
        let acc = accuracy_series(&epochs);
        assert_eq!(acc.len(), 2);
        assert!(acc[1].points[0].1.is_nan());
        assert_eq!(acc[1].points[1], (2.0, 0.9));
        assert_eq!(loss_series(&[])[0].points, vec![]);
    }

    #[test]
    fn titles_and_settings() {
        assert_eq!(
            scatter_title(Some(0.87349)),
            "True vs learned step reward (Pearson r = 0.873)"
        );
        assert_eq!(scatter_title(None), "True vs learned step reward");
        let rows = settings_rows(&json!({
            "kind": "mlp", "lr": 0.0003, "epochs": 50, "device": "cpu", "tie_band": 0.1,
            "mlp": {"hidden": [256, 256]},
            "transformer": {"n_head": 4},
            "cnn": {"convs": []},
        }));
        let text = |a: &str, b: &str| (a.to_string(), b.to_string());
        assert_eq!(
            rows,
            vec![
                text("device", "cpu"),
                text("Epochs", "50"),
                text("Architecture", "mlp"),
                text("Learning rate", "0.0003"),
                text("hidden", "[256,256]"),
                text("tie band", "0.1"),
            ]
        );
        assert!(settings_rows(&Value::Null).is_empty());
    }
}
