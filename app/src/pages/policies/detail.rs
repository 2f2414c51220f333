//! `/policies/:id`: one policy run. Polls the run every second while it is queued or running,
//! so its score, loss and Q curves grow live; shows progress, checkpoints and resumes, the
//! error of a failed run, the settings, a cancel button, and the trained policy's download.

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_params_map;

use super::{POLICIES_URL, PoliciesNotice, algo_label, loss_series, q_series, score_series};
use crate::components::charts::LineChart;
use crate::components::{CurrentUser, TopBar};
use crate::pages::models::{Access, access, is_active, poll_while, short_time};
use crate::wire::DatasetInfo;
use crate::wire::policy::PolicyRunInfo;

const POLL_MS: u64 = 1000;

#[derive(Clone, Copy)]
struct RunView {
    id: Memo<Option<i32>>,
    info: RwSignal<Option<Result<PolicyRunInfo, String>>>,
    refresh_error: RwSignal<Option<String>>,
    /// `Some(message)` once a cancel was answered.
    cancel: RwSignal<Option<String>>,
    busy: StoredValue<bool>,
}

impl RunView {
    #[cfg_attr(not(feature = "hydrate"), allow(unused_variables))]
    fn fetch(self, id: i32) {
        if self.busy.try_get_value() != Some(false) {
            return;
        }
        self.busy.set_value(true);
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::{ApiError, get_json};
            let result = get_json::<PolicyRunInfo>(&format!("{POLICIES_URL}/{id}")).await;
            if self.busy.try_set_value(false).is_some() {
                return;
            }
            match self.id.try_get_untracked() {
                Some(Some(now)) if now == id => {}
                Some(Some(now)) => return self.fetch(now),
                _ => return,
            }
            match result {
                Ok(p) => {
                    self.info.set(Some(Ok(p)));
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

    fn cancel(self) {
        let Some(id) = self.id.get_untracked() else {
            return;
        };
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            use crate::api::post_empty;
            let msg = match post_empty(&format!("{POLICIES_URL}/{id}/cancel")).await {
                Ok(()) => "Cancel requested: the run stops at its next step.".to_string(),
                Err(e) => e.message(),
            };
            if self.cancel.try_set(Some(msg)).is_none() {
                self.fetch(id);
            }
        });
        #[cfg(not(feature = "hydrate"))]
        let _ = id;
    }
}

#[component]
pub fn PolicyPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let params = use_params_map();
    let id = Memo::new(move |_| params.read().get("id").and_then(|s| s.parse::<i32>().ok()));
    let page = RunView {
        id,
        info: RwSignal::new(None),
        refresh_error: RwSignal::new(None),
        cancel: RwSignal::new(None),
        busy: StoredValue::new(false),
    };
    Effect::new(move || {
        let id = id.get();
        if !current.is_admin() {
            return;
        }
        page.info.set(None);
        page.cancel.set(None);
        match id {
            Some(id) => page.fetch(id),
            None => page
                .info
                .set(Some(Err("There is no such policy run.".into()))),
        }
    });
    let run = Memo::new(move |_| {
        page.info
            .with(|i| i.as_ref().and_then(|r| r.as_ref().ok()).cloned())
    });
    let active =
        Signal::derive(move || run.with(|r| r.as_ref().is_some_and(|r| is_active(&r.status))));
    poll_while(active, POLL_MS, move || {
        if let Some(Some(id)) = id.try_get_untracked() {
            page.fetch(id);
        }
    });
    let title = move || match id.get() {
        Some(id) => format!("Policy #{id} · Uni-RLHF"),
        None => "Policy · Uni-RLHF".into(),
    };
    view! {
        <Title text=title/>
        <TopBar/>
        <main class="page" id="policy-page">
            <p class="crumbs">
                <a href="/policies">"Policies"</a>
                {move || id.get().map(|id| format!(" › #{id}"))}
            </p>
            {move || match access(current) {
                Access::Admin => view! {
                    {move || match page.info.with(|i| i.as_ref().map(|r| r.as_ref().err().cloned())) {
                        None => view! { <p class="status" id="policy-loading">"Loading the run…"</p> }.into_any(),
                        Some(Some(e)) => view! {
                            <div class="notice notice-error" id="policy-load-error" role="alert">
                                <p>{e}</p>
                                <a class="button" href="/policies">"All policies"</a>
                            </div>
                        }
                        .into_any(),
                        Some(None) => ().into_any(),
                    }}
                    <Show when=move || run.with(Option::is_some)>
                        <RunDetail page run/>
                    </Show>
                }
                .into_any(),
                other => view! { <h1>"Policy"</h1><PoliciesNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

fn field<T>(run: Memo<Option<PolicyRunInfo>>, f: impl Fn(&PolicyRunInfo) -> T, default: T) -> T {
    run.with(|r| r.as_ref().map(f).unwrap_or(default))
}

#[component]
fn RunDetail(page: RunView, run: Memo<Option<PolicyRunInfo>>) -> impl IntoView {
    // Dataset names, for the subtitle; the id stands in until they come (or if they fail).
    let datasets = RwSignal::new(None::<Vec<DatasetInfo>>);
    #[cfg(feature = "hydrate")]
    leptos::task::spawn_local(async move {
        if let Ok(list) = crate::api::get_json::<Vec<DatasetInfo>>("/api/v1/datasets").await {
            datasets.try_set(Some(list));
        }
    });
    let status = move || field(run, |r| r.status.clone(), String::new());
    let run_id = move || field(run, |r| r.id, 0);
    let subtitle = move || {
        field(
            run,
            |r| {
                let rewards = r
                    .reward_model_id
                    .map(|m| format!("rewards of reward model #{m}"))
                    .unwrap_or_else(|| "the dataset's own rewards (oracle)".into());
                let env = r.settings["env"]
                    .as_str()
                    .map(|e| format!(", scored in {e}"))
                    .unwrap_or_else(|| ", no evaluation".into());
                let dataset = datasets
                    .with(|d| {
                        d.as_ref()
                            .and_then(|l| l.iter().find(|d| d.id == r.dataset_id))
                            .map(|d| format!("`{}`", d.name))
                    })
                    .unwrap_or_else(|| format!("dataset #{}", r.dataset_id));
                format!("{} on {dataset}, {rewards}{env}", algo_label(&r.algo))
            },
            String::new(),
        )
    };
    let progress = move || {
        field(
            run,
            |r| {
                let pct = if r.steps > 0 {
                    100.0 * f64::from(r.step) / r.steps as f64
                } else {
                    0.0
                };
                (r.step, r.steps, pct.clamp(0.0, 100.0))
            },
            (0, 0, 0.0),
        )
    };
    let checkpoint = move || {
        field(
            run,
            |r| {
                let mut parts = vec![format!("created {}", short_time(&r.created_at))];
                if let Some(c) = r.checkpoint_step {
                    parts.push(format!("last checkpoint at step {c}"));
                }
                if r.resumes > 0 {
                    parts.push(format!(
                        "resumed {} time(s) after its server stopped",
                        r.resumes
                    ));
                }
                if let Some(t) = &r.finished_at {
                    parts.push(format!("finished {}", short_time(t)));
                }
                parts.join(" · ")
            },
            String::new(),
        )
    };
    let error = move || {
        field(
            run,
            |r| r.error.clone().filter(|_| r.status == "failed"),
            None,
        )
    };
    let score = Memo::new(move |_| field(run, |r| score_series(&r.curves), (Vec::new(), false)));
    let score_label = move || {
        if score.with(|s| s.1) {
            "Normalized score"
        } else {
            "Return"
        }
    };
    let losses = Signal::derive(move || field(run, |r| loss_series(&r.curves), Vec::new()));
    let q = Signal::derive(move || field(run, |r| q_series(&r.curves), Vec::new()));
    let settings = move || {
        field(
            run,
            |r| serde_json::to_string_pretty(&r.settings).unwrap_or_default(),
            String::new(),
        )
    };
    view! {
        <div class="model-head">
            <h1>{move || format!("Policy #{}", run_id())}</h1>
            <span id="policy-status" class=move || format!("badge status-badge status-{}", status())>
                {status}
            </span>
        </div>
        <p class="model-subtitle muted" id="policy-subtitle">{subtitle}</p>
        {move || page.refresh_error.get().map(|e| view! {
            <p class="error" role="status">{format!("Could not refresh: {e}")}</p>
        })}
        {move || error().map(|e| view! {
            <div class="notice notice-error" id="policy-error" role="alert">
                <p><strong>"Training failed: "</strong>{e}</p>
            </div>
        })}
        <div class="model-progress">
            <p class="progress-line" id="policy-steps-done">
                {move || { let (s, n, _) = progress(); format!("{s} of {n} steps") }}
            </p>
            <progress id="policy-progress" max="100" value=move || format!("{:.1}", progress().2)
                aria-labelledby="policy-steps-done"></progress>
            <p class="muted model-times" id="policy-times">{checkpoint}</p>
        </div>
        <div class="model-actions">
            <Show when=move || is_active(&status())>
                <button type="button" id="policy-cancel" class="button" on:click=move |_| page.cancel()>
                    "Cancel"
                </button>
            </Show>
            {move || page.cancel.get().map(|m| view! { <p class="status" id="policy-cancel-status">{m}</p> })}
            <Show when=move || status() == "succeeded">
                <a id="policy-download" class="button" href=move || format!("{POLICIES_URL}/{}/artifact", run_id())>
                    "Download the policy (zip)"
                </a>
            </Show>
        </div>
        <section class="chart-row" aria-label="Policy curves">
            <div class="chart-card">
                <LineChart
                    id="policy-score-chart"
                    title=Signal::derive(move || score_label().to_string())
                    series=Signal::derive(move || score.with(|s| s.0.clone()))
                    x_label="Step"
                    y_label="Score"
                    empty_text="Waiting for the first evaluation…"
                />
            </div>
            <div class="chart-card">
                <LineChart
                    id="policy-loss-chart"
                    title="Losses"
                    series=losses
                    x_label="Step"
                    y_label="Loss"
                    empty_text="Waiting for the first steps…"
                />
            </div>
            <div class="chart-card">
                <LineChart
                    id="policy-q-chart"
                    title="Q on the data's actions"
                    series=q
                    x_label="Step"
                    y_label="Q"
                    empty_text="This algorithm has no critic."
                />
            </div>
        </section>
        <details class="advanced-settings" id="policy-settings">
            <summary>"Settings"</summary>
            <pre>{settings}</pre>
        </details>
    }
}
