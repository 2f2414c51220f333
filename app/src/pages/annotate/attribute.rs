//! The attribute task: the two players, then one row per project attribute with left / equal /
//! right buttons and a 3-position track whose marker can be dragged (mouse, touch or pen);
//! keys set the current row. Submit once every attribute has a choice.

use leptos::prelude::*;

use super::task::{PairPlayers, ShortcutList, SubmitError, SubmitStatus, TaskFrame, Widget};
use super::{Annotator, Choice, History, Phase, track_choice};
use crate::player::PlaybackControls;
use crate::wire::AttributeDef;

const SHORTCUTS: [(&[&str], &str); 9] = [
    (&["←", "1"], "Left shows more of the current attribute"),
    (&["2", "Space"], "About equal"),
    (&["→", "3"], "Right shows more"),
    (&["↑", "↓"], "Previous / next attribute"),
    (&["Enter"], "Submit when every attribute is set"),
    (&["P"], "Play / pause"),
    (&["S"], "Skip this query"),
    (&["Ctrl+Z"], "Undo"),
    (&["Ctrl+Shift+Z"], "Redo"),
];

/// Undo / redo buttons for the current query's draft (also `Ctrl+Z` / `Ctrl+Shift+Z`).
#[component]
pub fn UndoRedo(ann: Annotator) -> impl IntoView {
    view! {
        <div class="undo-redo">
            <button type="button" id="undo" class="button button-quiet"
                disabled=move || !ann.history.with(History::can_undo)
                on:click=move |_| ann.undo_redo(true)>
                "Undo " <kbd>"Ctrl+Z"</kbd>
            </button>
            <button type="button" id="redo" class="button button-quiet"
                disabled=move || !ann.history.with(History::can_redo)
                on:click=move |_| ann.undo_redo(false)>
                "Redo " <kbd>"Ctrl+Shift+Z"</kbd>
            </button>
        </div>
    }
}

#[component]
pub fn AttributeTask(ann: Annotator, attributes: Vec<AttributeDef>) -> impl IntoView {
    view! { <TaskFrame ann widget=Widget::Attribute(attributes)/> }
}

fn position(c: Option<Choice>) -> &'static str {
    match c {
        Some(Choice::Left) => "0%",
        Some(Choice::Equal) | None => "50%",
        Some(Choice::Right) => "100%",
    }
}

/// The draggable 3-position track of attribute `row`.
#[component]
fn Track(ann: Annotator, row: usize, name: String) -> impl IntoView {
    let track = NodeRef::<leptos::html::Div>::new();
    let dragging = StoredValue::new(None::<i32>);
    // One drag is one undo step, however many stops it passes.
    let moved_in_drag = StoredValue::new(false);
    let value = move || ann.attrs.with(|a| a.get(row).copied().flatten());
    // Layout is only known in the browser; on the server the handlers never run.
    let set_from = move |x: f64| {
        #[cfg(feature = "hydrate")]
        if let Some(el) = track.get_untracked() {
            let r = el.get_bounding_client_rect();
            ann.attr_row.set(row);
            let first = !moved_in_drag.get_value();
            if ann.set_attribute_step(row, track_choice(x, r.left(), r.width()), first) {
                moved_in_drag.set_value(true);
            }
        }
        #[cfg(not(feature = "hydrate"))]
        let _ = (x, track_choice);
    };
    view! {
        <div
            class="attr-track"
            id=format!("attr-{row}-track")
            node_ref=track
            role="slider"
            aria-label=format!("{name}: drag toward the segment that shows more")
            aria-valuemin="0"
            aria-valuemax="2"
            aria-valuenow=move || match value() { Some(Choice::Left) => "0", Some(Choice::Right) => "2", _ => "1" }
            on:pointerdown=move |ev: leptos::ev::PointerEvent| {
                if ev.pointer_type() == "mouse" && ev.button() != 0 {
                    return;
                }
                ev.prevent_default();
                dragging.set_value(Some(ev.pointer_id()));
                moved_in_drag.set_value(false);
                if let Some(el) = track.get_untracked() {
                    let _ = el.set_pointer_capture(ev.pointer_id());
                }
                set_from(f64::from(ev.client_x()));
            }
            on:pointermove=move |ev: leptos::ev::PointerEvent| {
                if dragging.get_value() == Some(ev.pointer_id()) {
                    set_from(f64::from(ev.client_x()));
                }
            }
            on:pointerup=move |_| dragging.set_value(None)
            on:pointercancel=move |_| dragging.set_value(None)
        >
            <span class="attr-stop attr-stop-left"></span>
            <span class="attr-stop attr-stop-equal"></span>
            <span class="attr-stop attr-stop-right"></span>
            <span
                class="attr-marker"
                class:unset=move || value().is_none()
                style=move || format!("left: {}", position(value()))
            ></span>
        </div>
    }
}

#[component]
pub fn AttributeLayout(ann: Annotator, attributes: Vec<AttributeDef>) -> impl IntoView {
    let not_shown = Signal::derive(move || ann.phase.with(|p| !matches!(p, Phase::Ready(_))));
    let disabled = move || !ann.ready();
    let all_set = move || {
        ann.attrs
            .with(|a| !a.is_empty() && a.iter().all(Option::is_some))
    };
    let rows = attributes
        .into_iter()
        .enumerate()
        .map(|(i, a)| {
            let value = move || ann.attrs.with(|v| v.get(i).copied().flatten());
            let button = move |c: Choice, text: &'static str| {
                view! {
                    <button
                        type="button"
                        id=format!("attr-{i}-{}", c.slug())
                        class=format!("attr-choice attr-choice-{}", c.slug())
                        class:chosen=move || value() == Some(c)
                        disabled=disabled
                        on:click=move |_| { ann.attr_row.set(i); ann.set_attribute(i, c); }
                    >
                        {text}
                    </button>
                }
            };
            let name = a.name.clone();
            view! {
                <div class="attr-row" class:current=move || ann.attr_row.get() == i data-attr=i.to_string()>
                    <div class="attr-name">
                        <strong>{a.name.clone()}</strong>
                        {(!a.description.is_empty()).then(|| view! { <span class="attr-desc">{a.description.clone()}</span> })}
                    </div>
                    <div class="attr-controls">
                        {button(Choice::Left, "← Left")}
                        <Track ann row=i name/>
                        {button(Choice::Right, "Right →")}
                        {button(Choice::Equal, "Equal")}
                    </div>
                </div>
            }
        })
        .collect_view();
    view! {
        <PairPlayers ann/>
        <PlaybackControls playback=ann.playback disabled=not_shown/>
        <div class="attr-rows" role="group" aria-label="Which segment shows more of each attribute?">
            {rows}
        </div>
        <UndoRedo ann/>
        <div class="key-actions">
            <button
                type="button"
                id="submit-attrs"
                class="button button-primary"
                disabled=move || disabled() || !all_set()
                on:click=move |_| ann.submit_attributes()
            >
                "Submit " <kbd>"Enter"</kbd>
            </button>
            <button type="button" id="skip" class="button button-quiet" disabled=disabled on:click=move |_| ann.skip()>
                "Skip " <kbd>"S"</kbd>
            </button>
            <SubmitStatus
                ann
                idle=Signal::derive(move || if all_set() { "" } else { "Set every attribute to submit." })
            />
        </div>
        <SubmitError ann/>
        <ShortcutList rows=&SHORTCUTS/>
    }
}
