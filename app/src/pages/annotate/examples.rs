//! Expert examples beside the instructions: each a replayable query with the expert's answer
//! and their analysis, loaded when the annotator opens it. The example has its own playback and
//! buttons, so the task's keys never act on it.

use std::sync::Arc;

use leptos::prelude::*;
use serde_json::Value;

use super::Current;
use crate::player::{Playback, SegmentPlayer};
use crate::wire::{ExpertExample, FeedbackConfig, FeedbackType};

/// The expert's answer in words, as the widget would show it.
pub fn describe(kind: FeedbackType, config: &FeedbackConfig, label: &Value) -> String {
    let side = |v: &Value| -> &'static str {
        let a = v.get(0).and_then(Value::as_f64).unwrap_or(0.5);
        let b = v.get(1).and_then(Value::as_f64).unwrap_or(0.5);
        if (a - b).abs() < 0.2 {
            "equal"
        } else if a > b {
            "left"
        } else {
            "right"
        }
    };
    match kind {
        FeedbackType::Comparative => match side(label) {
            "left" => "Left is better".into(),
            "right" => "Right is better".into(),
            _ => "Equal".into(),
        },
        FeedbackType::Attribute => label
            .as_array()
            .map(|a| {
                a.iter()
                    .enumerate()
                    .map(|(i, v)| {
                        let name = config
                            .attributes
                            .get(i)
                            .map_or_else(|| format!("attribute {}", i + 1), |d| d.name.clone());
                        format!("{name}: {}", side(v))
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default(),
        FeedbackType::Evaluative => label
            .as_u64()
            .and_then(|i| config.rating_levels.get(i as usize).cloned())
            .unwrap_or_default(),
        FeedbackType::Keypoint => format!(
            "Key steps {}",
            label
                .as_array()
                .map(|a| a
                    .iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join(", "))
                .unwrap_or_default()
        ),
        FeedbackType::Visual => {
            let n = label.as_array().map_or(0, Vec::len);
            format!("{n} box{}", if n == 1 { "" } else { "es" })
        }
    }
}

#[component]
pub fn ExpertExamples(
    project_id: i32,
    kind: FeedbackType,
    config: FeedbackConfig,
) -> impl IntoView {
    let examples = RwSignal::new(Vec::<ExpertExample>::new());
    let open = RwSignal::new(None::<usize>);
    #[cfg(feature = "hydrate")]
    leptos::task::spawn_local(async move {
        let url = format!("/api/v1/projects/{project_id}/examples");
        if let Ok(list) = crate::api::get_json::<Vec<ExpertExample>>(&url).await {
            examples.try_set(list);
        }
    });
    #[cfg(not(feature = "hydrate"))]
    let _ = project_id;
    let config = StoredValue::new(config);
    view! {
        <Show when=move || examples.with(|e| !e.is_empty())>
            <section class="examples" id="expert-examples" aria-label="Expert examples">
                <h2>"Expert examples"</h2>
                <div class="example-tabs">
                    {move || examples.get().into_iter().enumerate().map(|(i, _)| view! {
                        <button type="button" class="button" id=format!("example-{i}")
                            class:button-primary=move || open.get() == Some(i)
                            on:click=move |_| open.set(if open.get_untracked() == Some(i) { None } else { Some(i) })>
                            {format!("Example {}", i + 1)}
                        </button>
                    }).collect_view()}
                </div>
                {move || open.get().and_then(|i| examples.with(|e| e.get(i).cloned())).map(|ex| {
                    let answer = config.with_value(|c| describe(kind, c, &ex.label));
                    view! { <ExampleView example=ex answer/> }
                })}
            </section>
        </Show>
    }
    // Erased: nested in the annotate page's view, the full type overflows the compiler's
    // query depth in release builds.
    .into_any()
}

#[component]
fn ExampleView(example: ExpertExample, answer: String) -> impl IntoView {
    let current = RwSignal::new(None::<Result<Arc<Current>, String>>);
    let playback = Playback::new();
    playback.drive();
    let drawn = RwSignal::new(0usize);
    #[cfg(feature = "hydrate")]
    {
        let query = example.query.clone();
        leptos::task::spawn_local(async move {
            let url = format!("/api/v1/queries/{}/segments", query.id);
            let r = crate::api::get_json::<crate::wire::QuerySegments>(&url)
                .await
                .map_err(|e| e.message())
                .and_then(|data| super::prepare(query, data));
            if let Ok(c) = &r {
                playback.load(c.segments.iter().map(|s| s.length).max().unwrap_or(0));
            }
            current.try_set(Some(r.map(Arc::new)));
        });
    }
    let players = move || match current.get() {
        None => view! { <p class="muted">"Loading the example…"</p> }.into_any(),
        Some(Err(e)) => view! { <p class="error">{e}</p> }.into_any(),
        Some(Ok(c)) => {
            let slugs: [(&'static str, &'static str); 2] = if c.segments.len() == 2 {
                [("Left", "example-left"), ("Right", "example-right")]
            } else {
                [("Segment", "example-single"), ("", "")]
            };
            c.segments
                .iter()
                .zip(slugs)
                .map(|(s, (label, slug))| {
                    view! {
                        <SegmentPlayer label slug segment=s.clone() plan=c.plan.clone() playback drawn
                            highlighted=Signal::derive(|| false)/>
                    }
                })
                .collect_view()
                .into_any()
        }
    };
    view! {
        <div class="example" id="example-view" data-example-query=example.query.id.to_string()>
            <div class="players" class:players-single=move || current.with(|c| matches!(c, Some(Ok(c)) if c.segments.len() == 1))>
                {players}
            </div>
            <div class="example-controls">
                <button type="button" class="button" id="example-play" on:click=move |_| playback.toggle()>
                    {move || if playback.playing.get() { "Pause" } else { "Play" }}
                </button>
                <p class="example-answer"><span class="muted">"Expert's answer: "</span>
                    <strong id="example-answer">{answer}</strong></p>
            </div>
            <div class="example-analysis markdown" inner_html=example.analysis_html.clone()></div>
        </div>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::AttributeDef;
    use serde_json::json;

    #[test]
    fn answers_read_like_the_widgets() {
        let config = FeedbackConfig {
            attributes: vec![
                AttributeDef {
                    name: "speed".into(),
                    description: String::new(),
                },
                AttributeDef {
                    name: "stride".into(),
                    description: String::new(),
                },
            ],
            rating_levels: vec!["bad".into(), "good".into()],
            box_classes: vec![],
        };
        let d = |k, v| describe(k, &config, &v);
        assert_eq!(
            d(FeedbackType::Comparative, json!([1.0, 0.0])),
            "Left is better"
        );
        assert_eq!(d(FeedbackType::Comparative, json!([0.5, 0.5])), "Equal");
        assert_eq!(
            d(FeedbackType::Attribute, json!([[0, 1], [0.5, 0.5]])),
            "speed: right, stride: equal"
        );
        assert_eq!(d(FeedbackType::Evaluative, json!(1)), "good");
        assert_eq!(d(FeedbackType::Keypoint, json!([3, 9])), "Key steps 3, 9");
        assert_eq!(d(FeedbackType::Visual, json!([{}])), "1 box");
    }
}
