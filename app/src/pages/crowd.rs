//! `/projects/:id/crowd`: the crowd's quality for admins — each annotator's accuracy on the gold
//! queries against the project's threshold (a bar chart and a table), who is flagged or paused,
//! how much the ex-ante filter raises agreement with the experts, and inter-annotator agreement
//! with the label distribution.

use leptos::prelude::*;
use leptos_meta::Title;
use leptos_router::hooks::use_params_map;

use super::models::{Access, AccessNotice, access};
use crate::components::charts::{LineChart, Series};
use crate::components::{CurrentUser, TopBar};
use crate::wire::{Agreement, PersonProgress, ProjectInfo, QualityReport, Timeline};

type Loaded<T> = RwSignal<Option<Result<T, String>>>;

/// `12.3 %`, or a dash when there is nothing to show.
pub fn percent(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |v| format!("{:.1} %", 100.0 * v))
}

fn number(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |v| format!("{v:.3}"))
}

#[component]
pub fn CrowdPage() -> impl IntoView {
    let current = CurrentUser::use_context();
    let params = use_params_map();
    let id = move || params.with(|p| p.get("id").and_then(|v| v.parse::<i32>().ok()));
    let project: Loaded<ProjectInfo> = RwSignal::new(None);
    let quality: Loaded<QualityReport> = RwSignal::new(None);
    let agreement: Loaded<Agreement> = RwSignal::new(None);
    let timeline: Loaded<Timeline> = RwSignal::new(None);
    let people: Loaded<Vec<PersonProgress>> = RwSignal::new(None);
    let started = StoredValue::new(false);
    Effect::new(move || {
        let Some(pid) = id() else { return };
        if !current.is_admin() || started.get_value() {
            return;
        }
        started.set_value(true);
        #[cfg(feature = "hydrate")]
        {
            use crate::api::get_json;
            leptos::task::spawn_local(async move {
                let r = get_json::<ProjectInfo>(&format!("/api/v1/projects/{pid}")).await;
                project.try_set(Some(r.map_err(|e| e.message())));
            });
            leptos::task::spawn_local(async move {
                let r = get_json::<QualityReport>(&format!("/api/v1/projects/{pid}/quality")).await;
                quality.try_set(Some(r.map_err(|e| e.message())));
            });
            leptos::task::spawn_local(async move {
                let r = get_json::<Agreement>(&format!("/api/v1/projects/{pid}/agreement")).await;
                agreement.try_set(Some(r.map_err(|e| e.message())));
            });
            leptos::task::spawn_local(async move {
                let r = get_json::<Timeline>(&format!("/api/v1/projects/{pid}/timeline")).await;
                timeline.try_set(Some(r.map_err(|e| e.message())));
            });
            leptos::task::spawn_local(async move {
                let r = get_json(&format!("/api/v1/projects/{pid}/people")).await;
                people.try_set(Some(r.map_err(|e| e.message())));
            });
        }
        #[cfg(not(feature = "hydrate"))]
        let _ = pid;
    });
    let name = move || {
        project.with(|p| match p {
            Some(Ok(p)) => p.name.clone(),
            _ => String::new(),
        })
    };
    view! {
        <Title text="Crowd quality · Uni-RLHF"/>
        <TopBar/>
        <main class="page" id="crowd">
            <p class="crumbs"><a href="/">"Projects"</a>" / "{name}</p>
            <h1>"Crowd quality"</h1>
            {move || match access(current) {
                Access::Admin => view! {
                    {move || id().map(|id| view! { <super::project_form::ProjectLinks id/> })}
                    <ProgressSection timeline people/>
                    <QualitySection quality/>
                    <AgreementSection agreement/>
                }
                .into_any(),
                other => view! { <AccessNotice access=other/> }.into_any(),
            }}
        </main>
    }
}

/// The unit of a time axis spanning `span_ms`: its length in ms and its name.
pub fn time_unit(span_ms: i64) -> (f64, &'static str) {
    const MINUTE: i64 = 60_000;
    const HOUR: i64 = 60 * MINUTE;
    if span_ms < 2 * HOUR {
        (MINUTE as f64, "minutes")
    } else if span_ms < 72 * HOUR {
        (HOUR as f64, "hours")
    } else {
        ((24 * HOUR) as f64, "days")
    }
}

/// Labels and completed queries over time, and labels per annotator.
#[component]
fn ProgressSection(
    timeline: Loaded<Timeline>,
    people: Loaded<Vec<PersonProgress>>,
) -> impl IntoView {
    let chart = move || {
        timeline.with(|t| match t {
            None => view! { <p class="muted">"Loading…"</p> }.into_any(),
            Some(Err(e)) => view! { <p class="error">{e.clone()}</p> }.into_any(),
            Some(Ok(t)) => {
                let t0 = t.points.first().map_or(0, |p| p.t_ms);
                let span = t.points.last().map_or(0, |p| p.t_ms) - t0;
                let (unit_ms, unit) = time_unit(span);
                let x = |ms: i64| (ms - t0) as f64 / unit_ms;
                let series = vec![
                    Series::new("labels", t.points.iter().map(|p| (x(p.t_ms), p.labels as f64)).collect()),
                    Series::new(
                        "complete queries",
                        t.points.iter().map(|p| (x(p.t_ms), p.complete as f64)).collect(),
                    ),
                ];
                let title = format!("Progress: {} queries in the project", t.total_queries);
                view! {
                    <LineChart id="timeline-chart" title series x_label=format!("{unit} since the first label")
                        y_label="count" empty_text="No labels yet"/>
                }
                .into_any()
            }
        })
    };
    let per_annotator = move || {
        people.with(|p| match p {
            Some(Ok(list)) => view! {
                <BarChart id="labels-chart" title="Labels per annotator".into() bars=label_bars(list)/>
            }
            .into_any(),
            _ => ().into_any(),
        })
    };
    view! {
        <section class="panel" id="progress-panel">
            <h2>"Progress"</h2>
            {chart}
            <h3>"Labels per annotator"</h3>
            {per_annotator}
        </section>
    }
}

#[component]
fn QualitySection(quality: Loaded<QualityReport>) -> impl IntoView {
    move || match quality.get() {
        None => view! { <p class="muted">"Loading…"</p> }.into_any(),
        Some(Err(e)) => view! { <p class="error">{e}</p> }.into_any(),
        Some(Ok(q)) => {
            let threshold = q.settings.accuracy_threshold;
            let summary = if q.gold_queries == 0 {
                "No gold queries yet: mark some with expert answers (PUT /api/v1/projects/{id}/gold) \
                 to measure the annotators."
                    .to_string()
            } else {
                format!(
                    "{} gold queries, {} of an annotator's queries. Agreement with the experts: {} for every answer, {} after the filter.",
                    q.gold_queries,
                    if q.settings.gold_rate > 0.0 {
                        format!("1 in {}", (1.0 / q.settings.gold_rate).round() as i64)
                    } else {
                        "none".to_string()
                    },
                    percent(q.accuracy_all),
                    percent(q.accuracy_kept),
                )
            };
            let rows = q.annotators.clone();
            view! {
                <section class="panel" id="quality">
                    <h2>"Accuracy on gold"</h2>
                    <p id="quality-summary">{summary}</p>
                    <AccuracyChart report=q.clone()/>
                    <table class="table" id="quality-table">
                        <thead>
                            <tr>
                                <th>"Annotator"</th><th>"Labels"</th><th>"Gold answered"</th>
                                <th>"Accuracy"</th><th>"Status"</th>
                            </tr>
                        </thead>
                        <tbody>
                            {rows.into_iter().map(|a| {
                                let status = if a.paused {
                                    "paused"
                                } else if a.flagged {
                                    "flagged: labels excluded"
                                } else if (a.gold_answered as u32) < q.settings.min_gold {
                                    "not judged yet"
                                } else {
                                    "ok"
                                };
                                view! {
                                    <tr class:flagged=a.flagged data-annotator=a.name.clone()>
                                        <td>{a.name.clone()}</td>
                                        <td>{a.labels}</td>
                                        <td>{a.gold_answered}</td>
                                        <td>{percent(a.accuracy)}</td>
                                        <td class="status-cell">{status}</td>
                                    </tr>
                                }
                            }).collect_view()}
                        </tbody>
                    </table>
                    <p class="muted">{format!(
                        "Threshold {:.0} % after {} gold answers{}.",
                        100.0 * threshold,
                        q.settings.min_gold,
                        if q.settings.pause_below { "; flagged annotators are paused" } else { "" }
                    )}</p>
                </section>
            }
            .into_any()
        }
    }
}

/// One bar of a [`BarChart`]: `value` in `0..=1` of the chart's width.
#[derive(Clone, Debug, PartialEq)]
pub struct Bar {
    pub name: String,
    pub value: f64,
    pub text: String,
    pub bad: bool,
}

/// Horizontal bars, one per row, with an optional vertical marker (a threshold) at a value.
#[component]
pub fn BarChart(
    id: &'static str,
    title: String,
    bars: Vec<Bar>,
    #[prop(optional)] marker: Option<(f64, String)>,
) -> impl IntoView {
    if bars.is_empty() {
        return ().into_any();
    }
    let (label_w, bar_w, row_h) = (140.0, 420.0, 26.0);
    let height = bars.len() as f64 * row_h + if marker.is_some() { 34.0 } else { 12.0 };
    let x = move |v: f64| label_w + v.clamp(0.0, 1.0) * bar_w;
    let title_id = format!("{id}-title");
    view! {
        <svg class="chart" id=id viewBox=format!("0 0 {} {height}", label_w + bar_w + 70.0)
            role="img" aria-labelledby=title_id.clone()>
            {leptos::svg::title().id(title_id.clone()).child(title)}
            {bars.into_iter().enumerate().map(|(i, b)| {
                let y = 8.0 + i as f64 * row_h;
                view! {
                    <g class:flagged=b.bad>
                        <text x=label_w - 8.0 y=y + 15.0 text-anchor="end" class="bar-label">{b.name}</text>
                        <rect x=label_w y=y width=(x(b.value) - label_w).max(1.0) height=row_h - 8.0
                            class=if b.bad { "bar bar-bad" } else { "bar bar-good" }></rect>
                        <text x=x(b.value) + 6.0 y=y + 15.0 class="bar-value">{b.text}</text>
                    </g>
                }
            }).collect_view()}
            {marker.map(|(t, label)| view! {
                <line x1=x(t) x2=x(t) y1="2" y2=height - 22.0 class="threshold"></line>
                <text x=x(t) y=height - 8.0 text-anchor="middle" class="bar-label">{label}</text>
            })}
        </svg>
    }
    .into_any()
}

/// One bar per person who labelled, as long as their share of the most labels by anyone;
/// flagged annotators' bars are marked.
pub fn label_bars(people: &[PersonProgress]) -> Vec<Bar> {
    let max = people.iter().map(|p| p.labels).max().unwrap_or(0).max(1);
    people
        .iter()
        .filter(|p| p.labels > 0)
        .map(|p| Bar {
            name: p.name.clone(),
            value: p.labels as f64 / max as f64,
            text: p.labels.to_string(),
            bad: p.flagged,
        })
        .collect()
}

/// Accuracy on gold per annotator with the threshold as a line: the ones left of it are flagged.
#[component]
fn AccuracyChart(report: QualityReport) -> impl IntoView {
    let bars = report
        .annotators
        .iter()
        .filter_map(|a| {
            a.accuracy.map(|acc| Bar {
                name: a.name.clone(),
                value: acc,
                text: percent(Some(acc)),
                bad: a.flagged,
            })
        })
        .collect();
    let t = report.settings.accuracy_threshold;
    view! {
        <BarChart id="accuracy-chart" title="Accuracy on gold per annotator, with the threshold".into()
            bars marker=(t, format!("threshold {:.0} %", 100.0 * t))/>
    }
}

#[component]
fn AgreementSection(agreement: Loaded<Agreement>) -> impl IntoView {
    move || match agreement.get() {
        None => ().into_any(),
        Some(Err(e)) => view! { <p class="error">{e}</p> }.into_any(),
        Some(Ok(a)) => {
            let total: usize = a.distribution.iter().sum::<usize>().max(1);
            let bars: Vec<(String, usize)> = a
                .categories
                .iter()
                .cloned()
                .zip(a.distribution.iter().copied())
                .collect();
            view! {
                <section class="panel" id="agreement">
                    <h2>"Agreement between annotators"</h2>
                    {a.note.clone().map(|n| view! { <p class="muted">{n}</p> })}
                    <dl class="facts">
                        <div><dt>"Units answered twice or more"</dt><dd>{a.units}</dd></div>
                        <div><dt>"Percent agreement"</dt><dd id="percent-agreement">{percent(a.percent_agreement)}</dd></div>
                        <div><dt>"Fleiss' κ"</dt><dd id="fleiss">{number(a.fleiss_kappa)}</dd></div>
                        <div><dt>"Krippendorff's α"</dt><dd id="alpha">{number(a.krippendorff_alpha)}</dd></div>
                    </dl>
                    <h3>"Answers"</h3>
                    <BarChart id="distribution-chart" title="How often each answer was given".into()
                        bars=bars.into_iter().map(|(name, n)| Bar {
                            name,
                            value: n as f64 / total as f64,
                            text: n.to_string(),
                            bad: false,
                        }).collect()/>
                    <h3>"Pairs (Cohen's κ)"</h3>
                    <table class="table" id="pairs-table">
                        <thead><tr><th>"Annotators"</th><th>"Shared"</th><th>"Agree"</th><th>"κ"</th></tr></thead>
                        <tbody>
                            {a.pairs.iter().map(|p| view! {
                                <tr>
                                    <td>{format!("{} · {}", p.a, p.b)}</td>
                                    <td>{p.shared}</td>
                                    <td>{percent(p.agreement)}</td>
                                    <td>{number(p.cohen_kappa)}</td>
                                </tr>
                            }).collect_view()}
                        </tbody>
                    </table>
                </section>
            }
            .into_any()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::time_unit;

    #[test]
    fn time_axes_pick_a_readable_unit() {
        assert_eq!(time_unit(0).1, "minutes");
        assert_eq!(time_unit(90 * 60_000).1, "minutes");
        assert_eq!(time_unit(5 * 3_600_000).1, "hours");
        assert_eq!(time_unit(10 * 86_400_000), (86_400_000.0, "days"));
    }
}
