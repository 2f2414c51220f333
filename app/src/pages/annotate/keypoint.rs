//! The keypoint task: one player, a timeline under it with a marker per captured key point,
//! the captured points as thumbnails (click to jump, × to remove), capture (`K`) and submit
//! (`Enter`).

use std::sync::Arc;

use leptos::prelude::*;

use super::task::{ShortcutList, SubmitError, SubmitStatus, TaskFrame, Widget};
use super::{Annotator, Phase};
use crate::player::{DecodedSegment, Plan, PlaybackControls, PlayerPlaceholder, SegmentPlayer};

const SHORTCUTS: [(&[&str], &str); 8] = [
    (&["K"], "Capture the current frame as a key point"),
    (
        &["Delete", "Backspace"],
        "Remove the key point at the current frame",
    ),
    (&["Enter"], "Submit the key points"),
    (&["P"], "Play / pause"),
    (&[",", "."], "Step back / forward"),
    (&["S"], "Skip this query"),
    (&["Ctrl+Z"], "Undo"),
    (&["Ctrl+Shift+Z"], "Redo"),
];

#[component]
pub fn KeypointTask(ann: Annotator) -> impl IntoView {
    view! { <TaskFrame ann widget=Widget::Keypoint/> }
}

/// A small canvas showing one frame of the segment.
#[component]
fn Thumb(segment: Arc<DecodedSegment>, plan: Arc<Plan>, frame: usize) -> impl IntoView {
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    #[cfg(feature = "hydrate")]
    {
        let renderer = StoredValue::new_local(crate::player::render::Renderer::default());
        Effect::new(move || {
            let Some(el) = canvas.get() else { return };
            let _ = renderer.try_update_value(|r| r.draw(&el, &segment, &plan, frame));
        });
    }
    #[cfg(not(feature = "hydrate"))]
    let _ = (segment, plan, frame);
    view! { <canvas node_ref=canvas class="key-thumb" width=120 height=90 aria-hidden="true"></canvas> }
}

#[component]
pub fn KeypointLayout(ann: Annotator) -> impl IntoView {
    let not_shown = Signal::derive(move || ann.phase.with(|p| !matches!(p, Phase::Ready(_))));
    let current = move || match ann.phase.get() {
        Phase::Ready(c) => Some(c),
        _ => None,
    };
    let player = move || match current() {
        Some(c) => match c.segments.first().cloned() {
            Some(segment) => view! {
                <SegmentPlayer
                    label="Segment"
                    slug="single"
                    segment
                    plan=c.plan.clone()
                    playback=ann.playback
                    drawn=ann.drawn
                    highlighted=Signal::derive(|| false)
                />
            }
            .into_any(),
            None => ().into_any(),
        },
        None => view! { <PlayerPlaceholder label="Segment" slug="single"/> }.into_any(),
    };
    let disabled = move || !ann.ready();
    let length = move || ann.playback.length.get().max(1);
    let pct = move |t: usize| {
        let n = length();
        if n <= 1 {
            0.0
        } else {
            t as f64 * 100.0 / (n - 1) as f64
        }
    };
    let timeline = move || {
        let keys = ann.keys.get();
        view! {
            <div class="key-timeline" id="key-timeline" aria-label="Key points on the segment's timeline">
                <div class="key-track"></div>
                <div class="key-cursor" style=move || format!("left: {}%", pct(ann.playback.frame.get()))></div>
                {keys
                    .into_iter()
                    .map(|t| view! {
                        <button
                            type="button"
                            class="key-marker"
                            data-step=t.to_string()
                            title=format!("Key point at frame {}: jump", t + 1)
                            style=format!("left: {}%", pct(t))
                            on:click=move |_| { ann.playback.playing.set(false); ann.playback.seek(t); }
                        ></button>
                    })
                    .collect_view()}
            </div>
        }
    };
    let chips = move || {
        let keys = ann.keys.get();
        let c = current();
        if keys.is_empty() {
            return view! {
                <p class="status" id="no-keys">"No key points yet: pause on an important moment and press K."</p>
            }
            .into_any();
        }
        view! {
            <ol class="key-list" id="key-list">
                {keys
                    .into_iter()
                    .map(|t| {
                        let thumb = c.as_ref().and_then(|c| {
                            c.segments.first().cloned().map(|s| (s, c.plan.clone()))
                        });
                        view! {
                            <li class="key-chip" data-step=t.to_string()>
                                <button
                                    type="button"
                                    class="key-jump"
                                    title=format!("Jump to frame {}", t + 1)
                                    on:click=move |_| { ann.playback.playing.set(false); ann.playback.seek(t); }
                                >
                                    {thumb.map(|(segment, plan)| view! { <Thumb segment plan frame=t/> })}
                                    // 1-based, as the frame counter under the player.
                                    <span>{format!("frame {}", t + 1)}</span>
                                </button>
                                <button
                                    type="button"
                                    class="key-remove"
                                    aria-label=format!("Remove the key point at frame {}", t + 1)
                                    on:click=move |_| ann.remove_key(t)
                                >
                                    "×"
                                </button>
                            </li>
                        }
                    })
                    .collect_view()}
            </ol>
        }
        .into_any()
    };
    view! {
        <div class="players players-single">{player}</div>
        <PlaybackControls playback=ann.playback disabled=not_shown/>
        {timeline}
        <div class="key-actions">
            <button type="button" id="capture" class="button" disabled=disabled on:click=move |_| ann.capture()>
                "Capture frame " <kbd>"K"</kbd>
            </button>
            <button
                type="button"
                id="submit-keys"
                class="button button-primary"
                disabled=move || disabled() || ann.keys.with(Vec::is_empty)
                on:click=move |_| ann.submit_keypoints()
            >
                {move || format!("Submit {} key point{} ", ann.keys.with(Vec::len), if ann.keys.with(Vec::len) == 1 { "" } else { "s" })}
                <kbd>"Enter"</kbd>
            </button>
        </div>
        <super::attribute::UndoRedo ann/>
        {chips}
        <div class="task-footer">
            <button type="button" id="skip" class="button button-quiet" disabled=disabled on:click=move |_| ann.skip()>
                "Skip " <kbd>"S"</kbd>
            </button>
            <SubmitStatus ann/>
        </div>
        <SubmitError ann/>
        <ShortcutList rows=&SHORTCUTS/>
    }
}
