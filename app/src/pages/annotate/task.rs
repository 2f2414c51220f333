//! The task views. Comparative: the two players in the swipe zone, the playback controls, the
//! three choice buttons, skip, and the shortcut list. Evaluative: one player, the controls, one
//! button per rating level (keys `1`..`n`), skip and the shortcuts.

use leptos::prelude::*;

use super::{Annotator, Choice, Phase, SHORTCUTS, classify_swipe};

/// Rows of the evaluative shortcut list after the rating keys.
const RATING_SHORTCUTS: [(&[&str], &str); 4] = [
    (&["P"], "Play / pause"),
    (&[",", "."], "Step back / forward"),
    (&["S"], "Skip this query"),
    (&["Ctrl+Z"], "Undo the last rating (rate it again)"),
];
use crate::player::{PlaybackControls, PlayerPlaceholder, SegmentPlayer};

/// What fills the task area; a memo, so the layout is rebuilt only when this changes, not on
/// every new query.
#[derive(Clone, PartialEq)]
enum Area {
    Task,
    Done,
    Waiting,
    Failed { message: String, can_skip: bool },
}

/// Which widget fills the task area.
#[derive(Clone)]
pub(super) enum Widget {
    Comparative,
    Evaluative(Vec<String>),
    Keypoint,
    Attribute(Vec<crate::wire::AttributeDef>),
    Visual(Vec<String>),
}

#[component]
pub fn ComparativeTask(ann: Annotator) -> impl IntoView {
    view! { <TaskFrame ann widget=Widget::Comparative/> }
}

#[component]
pub fn EvaluativeTask(ann: Annotator, levels: Vec<String>) -> impl IntoView {
    view! { <TaskFrame ann widget=Widget::Evaluative(levels)/> }
}

/// The task area: the widget while there is a query, else "done" or the load error.
#[component]
pub(super) fn TaskFrame(ann: Annotator, widget: Widget) -> impl IntoView {
    let area = Memo::new(move |_| {
        ann.phase.with(|p| match p {
            Phase::Done => Area::Done,
            Phase::Waiting => Area::Waiting,
            Phase::Failed { message, query_id } => Area::Failed {
                message: message.clone(),
                can_skip: query_id.is_some(),
            },
            Phase::Loading | Phase::Ready(_) => Area::Task,
        })
    });
    move || {
        match area.get() {
        Area::Task => match widget.clone() {
            Widget::Comparative => view! { <TaskLayout ann/> }.into_any(),
            Widget::Evaluative(levels) => view! { <RatingLayout ann levels/> }.into_any(),
            Widget::Keypoint => view! { <super::keypoint::KeypointLayout ann/> }.into_any(),
            Widget::Attribute(attributes) => {
                view! { <super::attribute::AttributeLayout ann attributes/> }.into_any()
            }
            Widget::Visual(classes) => {
                view! { <super::visual::VisualLayout ann classes/> }.into_any()
            }
        },
        Area::Done => view! {
            <section class="done" id="done" aria-live="polite">
                <h2>"All done — thank you!"</h2>
                <p>"There is nothing left for you to label in this project right now."</p>
                <a class="button button-primary" href="/">"Back to the projects"</a>
            </section>
        }
        .into_any(),
        Area::Waiting => view! {
            <section class="done" id="waiting" aria-live="polite">
                <h2>"Choosing your next queries…"</h2>
                <p>"A model is learning from the answers so far to pick the most useful comparisons. This page continues by itself in a moment."</p>
            </section>
        }
        .into_any(),
        Area::Failed { message, can_skip } => view! {
            <div class="notice notice-error" role="alert" id="load-error">
                <p>{message}</p>
                <div class="row">
                    <button type="button" class="button" id="retry-load" on:click=move |_| ann.load_next()>
                        "Try again"
                    </button>
                    {can_skip.then(|| view! {
                        <button type="button" class="button button-quiet" id="skip" on:click=move |_| ann.skip()>
                            "Skip this query"
                        </button>
                    })}
                </div>
                <SubmitError ann/>
            </div>
        }
        .into_any(),
    }
    }
}

#[component]
fn TaskLayout(ann: Annotator) -> impl IntoView {
    let not_shown = Signal::derive(move || ann.phase.with(|p| !matches!(p, Phase::Ready(_))));
    view! {
        <SwipeZone ann/>
        <PlaybackControls playback=ann.playback disabled=not_shown/>
        <ChoiceBar ann/>
        <SubmitError ann/>
        <Shortcuts/>
    }
}

#[component]
fn RatingLayout(ann: Annotator, levels: Vec<String>) -> impl IntoView {
    let not_shown = Signal::derive(move || ann.phase.with(|p| !matches!(p, Phase::Ready(_))));
    let player = move || match ann.phase.get() {
        Phase::Ready(current) => match current.segments.first().cloned() {
            Some(segment) => view! {
                <SegmentPlayer
                    label="Segment"
                    slug="single"
                    segment
                    plan=current.plan.clone()
                    playback=ann.playback
                    drawn=ann.drawn
                    highlighted=Signal::derive(move || ann.rated.get().is_some())
                />
            }
            .into_any(),
            None => ().into_any(),
        },
        _ => view! { <PlayerPlaceholder label="Segment" slug="single"/> }.into_any(),
    };
    let disabled = move || !ann.ready();
    let n = levels.len();
    let keyed = levels.iter().take(9).count();
    view! {
        <div class="players players-single">{player}</div>
        <PlaybackControls playback=ann.playback disabled=not_shown/>
        <div class="choices ratings" role="group" aria-label="How good is this segment?">
            {levels
                .iter()
                .enumerate()
                .map(|(i, name)| {
                    let r = i as u32;
                    view! {
                        <button
                            type="button"
                            id=format!("rating-{i}")
                            class="choice rating"
                            class:chosen=move || ann.rated.get() == Some(r)
                            disabled=disabled
                            on:click=move |_| ann.rate(r)
                        >
                            <span class="choice-text">{name.clone()}</span>
                            {(i < 9).then(|| view! {
                                <span class="key-hint" aria-hidden="true"><kbd>{(i + 1).to_string()}</kbd></span>
                            })}
                        </button>
                    }
                })
                .collect_view()}
        </div>
        <div class="task-footer">
            <button type="button" id="skip" class="button button-quiet" disabled=disabled on:click=move |_| ann.skip()>
                "Skip " <kbd>"S"</kbd>
            </button>
            <UndoAnswer ann/>
            <SubmitStatus ann/>
        </div>
        <SubmitError ann/>
        <ShortcutList rows=&RATING_SHORTCUTS>
            <div class="shortcut">
                <dt><kbd>"1"</kbd>" … "<kbd>{keyed.to_string()}</kbd></dt>
                <dd>{format!("Rate: {} levels, worst first", n)}</dd>
            </div>
        </ShortcutList>
    }
}

/// The two players of a pair, side by side (attribute feedback: no swipe zone).
#[component]
pub(super) fn PairPlayers(ann: Annotator) -> impl IntoView {
    let players = move || match ann.phase.get() {
        Phase::Ready(current) => {
            let (Some(left), Some(right)) = (
                current.segments.first().cloned(),
                current.segments.get(1).cloned(),
            ) else {
                return ().into_any();
            };
            let plan = current.plan.clone();
            view! {
                <SegmentPlayer label="Left" slug="left" segment=left plan=plan.clone()
                    playback=ann.playback drawn=ann.drawn highlighted=Signal::derive(|| false)/>
                <SegmentPlayer label="Right" slug="right" segment=right plan
                    playback=ann.playback drawn=ann.drawn highlighted=Signal::derive(|| false)/>
            }
            .into_any()
        }
        _ => view! {
            <PlayerPlaceholder label="Left" slug="left"/>
            <PlayerPlaceholder label="Right" slug="right"/>
        }
        .into_any(),
    };
    view! { <div class="players">{players}</div> }
}

/// Both players, inside the element that turns pointer swipes into choices.
#[component]
fn SwipeZone(ann: Annotator) -> impl IntoView {
    let zone = NodeRef::<leptos::html::Div>::new();
    // (pointer id, x, y) where the gesture started.
    let start = StoredValue::new(None::<(i32, f64, f64)>);

    let on_down = move |ev: leptos::ev::PointerEvent| {
        // Secondary mouse buttons open menus; extra touches of a pinch are not swipes.
        if !ev.is_primary() || (ev.pointer_type() == "mouse" && ev.button() != 0) {
            return;
        }
        start.set_value(Some((
            ev.pointer_id(),
            f64::from(ev.client_x()),
            f64::from(ev.client_y()),
        )));
        // Keep receiving the pointer's events when it leaves the zone mid-swipe.
        if let Some(el) = zone.get_untracked() {
            let _ = el.set_pointer_capture(ev.pointer_id());
        }
    };
    let on_up = move |ev: leptos::ev::PointerEvent| {
        let Some((id, x, y)) = start.get_value() else {
            return;
        };
        start.set_value(None);
        if id != ev.pointer_id() {
            return;
        }
        if let Some(choice) =
            classify_swipe(f64::from(ev.client_x()) - x, f64::from(ev.client_y()) - y)
        {
            ann.choose(choice);
        }
    };

    let players = move || match ann.phase.get() {
        Phase::Ready(current) => {
            let left = current.segments.first().cloned();
            let right = current.segments.get(1).cloned();
            let (Some(left), Some(right)) = (left, right) else {
                return ().into_any();
            };
            let plan = current.plan.clone();
            view! {
                <SegmentPlayer
                    label="Left"
                    slug="left"
                    segment=left
                    plan=plan.clone()
                    playback=ann.playback
                    drawn=ann.drawn
                    highlighted=Signal::derive(move || ann.flash.get() == Some(Choice::Left))
                />
                <SegmentPlayer
                    label="Right"
                    slug="right"
                    segment=right
                    plan
                    playback=ann.playback
                    drawn=ann.drawn
                    highlighted=Signal::derive(move || ann.flash.get() == Some(Choice::Right))
                />
            }
            .into_any()
        }
        _ => view! {
            <PlayerPlaceholder label="Left" slug="left"/>
            <PlayerPlaceholder label="Right" slug="right"/>
        }
        .into_any(),
    };

    view! {
        <div
            id="swipe-zone"
            class="swipe-zone"
            node_ref=zone
            class:equal-flash=move || ann.flash.get() == Some(Choice::Equal)
            on:pointerdown=on_down
            on:pointerup=on_up
            on:pointercancel=move |_| start.set_value(None)
        >
            <div class="players">{players}</div>
            <SwipeFlash ann/>
        </div>
        <p class="swipe-hint">"Swipe toward the better side, or down for equal."</p>
    }
}

/// Brief confirmation of the choice just made, over the players.
#[component]
fn SwipeFlash(ann: Annotator) -> impl IntoView {
    move || {
        ann.flash.get().map(|choice| {
            let arrow = match choice {
                Choice::Left => "←",
                Choice::Equal => "↓",
                Choice::Right => "→",
            };
            view! {
                <div class=format!("flash flash-{}", choice.slug()) id="choice-flash" role="status">
                    <span class="flash-arrow" aria-hidden="true">{arrow}</span>
                    {choice.text()}
                </div>
            }
        })
    }
}

#[component]
fn ChoiceBar(ann: Annotator) -> impl IntoView {
    let disabled = move || !ann.ready();
    let button = move |choice: Choice, arrow: &'static str, keys: &'static [&'static str]| {
        view! {
            <button
                type="button"
                id=format!("choice-{}", choice.slug())
                class=format!("choice choice-{}", choice.slug())
                disabled=disabled
                on:click=move |_| ann.choose(choice)
            >
                <span class="choice-arrow" aria-hidden="true">{arrow}</span>
                <span class="choice-text">{choice.text()}</span>
                <span class="key-hint" aria-hidden="true">
                    {keys.iter().map(|k| view! { <kbd>{*k}</kbd> }).collect_view()}
                </span>
            </button>
        }
    };
    view! {
        <div class="choices" role="group" aria-label="Which segment is better?">
            {button(Choice::Left, "←", &["←", "1"])}
            {button(Choice::Equal, "↓", &["↓", "2", "Space"])}
            {button(Choice::Right, "→", &["→", "3"])}
        </div>
        <div class="task-footer">
            <button type="button" id="skip" class="button button-quiet" disabled=disabled on:click=move |_| ann.skip()>
                "Skip " <kbd>"S"</kbd>
            </button>
            <UndoAnswer ann/>
            <SubmitStatus ann/>
        </div>
    }
}

/// Takes back the answer just given (instant answers have no draft to undo): the server drops
/// the label and the query comes back to be answered again.
#[component]
fn UndoAnswer(ann: Annotator) -> impl IntoView {
    view! {
        <button
            type="button"
            id="undo-answer"
            class="button button-quiet"
            disabled=move || !ann.can_withdraw.get() || ann.submitting.get()
            title="Take back the last answer and give it again"
            on:click=move |_| ann.withdraw_last()
        >
            "Undo last answer " <kbd>"Ctrl+Z"</kbd>
        </button>
    }
}

/// The last submission's error, with a retry that resends it under the same idempotency key.
#[component]
pub(super) fn SubmitError(ann: Annotator) -> impl IntoView {
    move || {
        ann.error.get().map(|message| {
            view! {
                <div class="notice notice-error" role="alert" id="submit-error">
                    <span class="error-text">{message}</span>
                    {ann.can_retry().then(|| view! {
                        <button
                            type="button"
                            class="button"
                            id="retry-submit"
                            disabled=move || ann.submitting.get()
                            on:click=move |_| ann.retry()
                        >
                            "Retry"
                        </button>
                    })}
                </div>
            }
        })
    }
}

/// The keyboard shortcut list under a task; `children` are extra rows put first.
#[component]
pub(super) fn ShortcutList(
    rows: &'static [(&'static [&'static str], &'static str)],
    #[prop(optional)] children: Option<Children>,
) -> impl IntoView {
    view! {
        <section class="shortcuts" id="shortcuts" aria-labelledby="shortcuts-heading">
            <h2 id="shortcuts-heading">"Keyboard shortcuts"</h2>
            <dl>
                {children.map(|c| c())}
                {rows
                    .iter()
                    .map(|(keys, what)| view! {
                        <div class="shortcut">
                            <dt>{keys.iter().map(|k| view! { <kbd>{*k}</kbd> }).collect_view()}</dt>
                            <dd>{*what}</dd>
                        </div>
                    })
                    .collect_view()}
            </dl>
        </section>
    }
}

/// "Saving…" while a label is sent, "Loading the next query…" while one loads, else `idle`.
#[component]
pub(super) fn SubmitStatus(
    ann: Annotator,
    #[prop(optional, into)] idle: Option<Signal<&'static str>>,
) -> impl IntoView {
    view! {
        <span class="status" id="submit-status" aria-live="polite">
            {move || {
                if ann.submitting.get() {
                    "Saving…"
                } else if ann.phase.with(|p| matches!(p, Phase::Loading)) {
                    "Loading the next query…"
                } else {
                    idle.map_or("", |s| s.get())
                }
            }}
        </span>
    }
}

#[component]
fn Shortcuts() -> impl IntoView {
    view! { <ShortcutList rows=&SHORTCUTS/> }
}
