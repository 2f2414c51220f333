//! The visual task: one player with a box layer over the frame. Pick a frame (scrub, `,` `.`),
//! drag on the frame to draw a box, drag a box to move it or a corner to resize it, Delete to
//! remove the selected one, choose each box's class; boxes are kept in pixels of the original
//! frame. Mouse, touch and pen all arrive as pointer events.

use leptos::prelude::*;

use super::attribute::UndoRedo;
use super::boxes::{Grab, ImgBox, drag, hit, span, to_image};
use super::task::{ShortcutList, SubmitError, SubmitStatus, TaskFrame, Widget};
use super::{Annotator, Phase};
use crate::player::{PlaybackControls, PlayerPlaceholder, SegmentPlayer};

const SHORTCUTS: [(&[&str], &str); 8] = [
    (&[",", "."], "Previous / next frame"),
    (&["P"], "Play / pause"),
    (&["Delete", "Backspace"], "Delete the selected box"),
    (&["X"], "Deselect / keep the selected proposed box"),
    (&["Enter"], "Submit the boxes"),
    (&["Ctrl+Z"], "Undo"),
    (&["Ctrl+Shift+Z"], "Redo"),
    (&["S"], "Skip this query"),
];

/// Where the frame is drawn inside the box layer, and the frame's size in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Geom {
    fit: (f64, f64, f64, f64),
    iw: f64,
    ih: f64,
}

impl Geom {
    /// Layer pixels per image pixel.
    fn scale(&self) -> f64 {
        if self.iw > 0.0 {
            self.fit.2 / self.iw
        } else {
            1.0
        }
    }

    fn css(&self, b: &ImgBox) -> String {
        let s = self.scale();
        format!(
            "left:{:.2}px;top:{:.2}px;width:{:.2}px;height:{:.2}px",
            self.fit.0 + b.x0 * s,
            self.fit.1 + b.y0 * s,
            (b.x1 - b.x0) * s,
            (b.y1 - b.y0) * s
        )
    }
}

/// A gesture on the layer in progress.
#[derive(Clone, Debug)]
enum Gesture {
    Draw {
        pointer: i32,
        from: (f64, f64),
    },
    Edit {
        pointer: i32,
        index: usize,
        grab: Grab,
        from: (f64, f64),
        start: ImgBox,
        changed: bool,
    },
}

#[component]
pub fn VisualTask(ann: Annotator, classes: Vec<String>) -> impl IntoView {
    view! { <TaskFrame ann widget=Widget::Visual(classes)/> }
}

#[component]
pub fn VisualLayout(ann: Annotator, classes: Vec<String>) -> impl IntoView {
    let not_shown = Signal::derive(move || ann.phase.with(|p| !matches!(p, Phase::Ready(_))));
    let layer = NodeRef::<leptos::html::Div>::new();
    let geom = RwSignal::new(None::<Geom>);
    let rubber = RwSignal::new(None::<[f64; 4]>);
    let gesture = StoredValue::new(None::<Gesture>);
    let frame_size = move || {
        ann.phase.with_untracked(|p| match p {
            Phase::Ready(c) => c
                .segments
                .first()
                .and_then(|s| s.frames.as_ref())
                .map(|f| (f.width as f64, f.height as f64)),
            _ => None,
        })
    };
    // Measures where the canvas draws the frame, relative to the layer.
    let measure = move || {
        #[cfg(feature = "hydrate")]
        {
            use leptos::wasm_bindgen::JsCast;
            let (Some(el), Some((iw, ih))) = (layer.get_untracked(), frame_size()) else {
                return;
            };
            let Some(canvas) = leptos::prelude::document()
                .get_element_by_id("canvas-single")
                .and_then(|c| c.dyn_into::<leptos::web_sys::HtmlElement>().ok())
            else {
                return;
            };
            let (lr, cr) = (
                el.get_bounding_client_rect(),
                canvas.get_bounding_client_rect(),
            );
            let (x, y, w, h) = crate::player::geometry::fit_rect(iw, ih, cr.width(), cr.height());
            let g = Geom {
                fit: (cr.left() - lr.left() + x, cr.top() - lr.top() + y, w, h),
                iw,
                ih,
            };
            if geom.get_untracked() != Some(g) {
                geom.set(Some(g));
            }
        }
    };
    #[cfg(feature = "hydrate")]
    {
        Effect::new(move || {
            ann.drawn.track();
            measure();
        });
        let listener = window_event_listener(leptos::ev::resize, move |_| measure());
        on_cleanup(move || listener.remove());
    }
    let point = move |ev: &leptos::ev::PointerEvent| -> Option<(f64, f64)> {
        measure();
        let g = geom.get_untracked()?;
        let el = layer.get_untracked()?;
        #[cfg(feature = "hydrate")]
        let r = el.get_bounding_client_rect();
        #[cfg(feature = "hydrate")]
        let (lx, ly) = (r.left(), r.top());
        #[cfg(not(feature = "hydrate"))]
        let (lx, ly) = {
            let _ = el;
            (0.0, 0.0)
        };
        Some(to_image(
            f64::from(ev.client_x()) - lx,
            f64::from(ev.client_y()) - ly,
            g.fit,
            g.iw,
            g.ih,
        ))
    };
    let on_down = move |ev: leptos::ev::PointerEvent| {
        if !ann.ready() || (ev.pointer_type() == "mouse" && ev.button() != 0) {
            return;
        }
        let Some(p) = point(&ev) else { return };
        ev.prevent_default();
        ann.playback.playing.set(false);
        if let Some(el) = layer.get_untracked() {
            let _ = el.set_pointer_capture(ev.pointer_id());
        }
        let t = ann.playback.frame.get_untracked();
        let tol = 8.0 / geom.get_untracked().map_or(1.0, |g| g.scale()).max(1e-6);
        let found = ann.vboxes.with_untracked(|b| hit(b, t, p.0, p.1, tol));
        match found {
            Some((index, grab)) => {
                ann.selected.set(Some(index));
                let start = ann.vboxes.with_untracked(|b| b[index].clone());
                gesture.set_value(Some(Gesture::Edit {
                    pointer: ev.pointer_id(),
                    index,
                    grab,
                    from: p,
                    start,
                    changed: false,
                }));
            }
            None => {
                ann.selected.set(None);
                gesture.set_value(Some(Gesture::Draw {
                    pointer: ev.pointer_id(),
                    from: p,
                }));
            }
        }
    };
    let on_move = move |ev: leptos::ev::PointerEvent| {
        let Some(g) = gesture.get_value() else { return };
        let Some(p) = point(&ev) else { return };
        let Some((iw, ih)) = frame_size() else { return };
        match g {
            Gesture::Draw { pointer, from } if pointer == ev.pointer_id() => {
                rubber.set(span(from, p))
            }
            Gesture::Edit {
                pointer,
                index,
                grab,
                from,
                start,
                changed,
            } if pointer == ev.pointer_id() => {
                let moved = drag(&start, grab, p.0 - from.0, p.1 - from.1, iw, ih);
                if !changed {
                    ann.remember();
                }
                ann.vboxes.update(|b| {
                    if let Some(slot) = b.get_mut(index) {
                        *slot = moved;
                    }
                });
                gesture.set_value(Some(Gesture::Edit {
                    pointer,
                    index,
                    grab,
                    from,
                    start,
                    changed: true,
                }));
            }
            _ => {}
        }
    };
    let on_up = move |ev: leptos::ev::PointerEvent| {
        let g = gesture.get_value();
        gesture.set_value(None);
        rubber.set(None);
        // A click (no drag) on a proposal selects or deselects it.
        if let Some(Gesture::Edit {
            pointer,
            index,
            changed: false,
            ..
        }) = g
            && pointer == ev.pointer_id()
        {
            ann.toggle_proposal(index);
            return;
        }
        if let Some(Gesture::Draw { pointer, from }) = g
            && pointer == ev.pointer_id()
            && let Some(p) = point(&ev)
            && let Some([x0, y0, x1, y1]) = span(from, p)
        {
            ann.remember();
            let t = ann.playback.frame.get_untracked();
            let class = ann.box_class.get_untracked();
            ann.vboxes.update(|b| {
                b.push(ImgBox {
                    t,
                    class,
                    x0,
                    y0,
                    x1,
                    y1,
                    ..Default::default()
                })
            });
            ann.selected
                .set(Some(ann.vboxes.with_untracked(Vec::len) - 1));
        }
    };
    let player = move || match ann.phase.get() {
        Phase::Ready(c) => match c.segments.first().cloned() {
            Some(segment) => view! {
                <SegmentPlayer label="Frame" slug="single" segment plan=c.plan.clone()
                    playback=ann.playback drawn=ann.drawn highlighted=Signal::derive(|| false)/>
            }
            .into_any(),
            None => ().into_any(),
        },
        _ => view! { <PlayerPlaceholder label="Frame" slug="single"/> }.into_any(),
    };
    let shown = move || {
        let t = ann.playback.frame.get();
        let Some(g) = geom.get() else {
            return ().into_any();
        };
        let selected = ann.selected.get();
        ann.vboxes
            .get()
            .into_iter()
            .enumerate()
            .filter(|(_, b)| b.t == t)
            .map(|(i, b)| view! {
                <div class="vbox" class:selected=selected == Some(i) class:proposal=b.proposal
                    class:off=b.off class:tag-inside=b.y0 * g.scale() < 20.0
                    style=g.css(&b) data-index=i.to_string()
                    title=if b.proposal { "Proposed box: click to deselect or keep it (X)" } else { "" }>
                    <span class="vbox-class">
                        {if b.off { format!("{} · off", b.class) } else { b.class.clone() }}
                    </span>
                    {(selected == Some(i)).then(|| view! {
                        <span class="handle nw"></span><span class="handle ne"></span>
                        <span class="handle sw"></span><span class="handle se"></span>
                    })}
                </div>
            })
            .collect_view()
            .into_any()
    };
    let rubber_view = move || {
        let (Some([x0, y0, x1, y1]), Some(g)) = (rubber.get(), geom.get()) else {
            return None;
        };
        let b = ImgBox {
            x0,
            y0,
            x1,
            y1,
            ..Default::default()
        };
        Some(view! { <div class="vbox rubber" style=g.css(&b)></div> })
    };
    let disabled = move || !ann.ready();
    let on_class = move |ev: leptos::ev::Event| {
        let v = event_target_value(&ev);
        ann.box_class.set(v.clone());
        if let Some(i) = ann.selected.get_untracked()
            && ann
                .vboxes
                .with_untracked(|b| b.get(i).is_some_and(|b| b.class != v))
        {
            ann.remember();
            ann.vboxes.update(|b| b[i].class = v);
        }
    };
    let count = move || ann.vboxes.with(|b| b.iter().filter(|b| !b.off).count());
    let has_proposals = move || ann.vboxes.with(|b| b.iter().any(|b| b.proposal));
    view! {
        <div class="players players-single">
            <div class="visual-stage">
                {player}
                <div
                    class="box-layer"
                    id="box-layer"
                    node_ref=layer
                    on:pointerdown=on_down
                    on:pointermove=on_move
                    on:pointerup=on_up
                    on:pointercancel=move |_| { gesture.set_value(None); rubber.set(None); }
                >
                    {shown}
                    {rubber_view}
                </div>
            </div>
        </div>
        <PlaybackControls playback=ann.playback disabled=not_shown/>
        <div class="key-actions">
            <label class="box-class-label">
                "Class "
                <select id="box-class" on:change=on_class prop:value=move || ann.box_class.get()>
                    {classes.iter().map(|c| view! { <option value=c.clone()>{c.clone()}</option> }).collect_view()}
                </select>
            </label>
            <button type="button" id="delete-box" class="button"
                disabled=move || ann.selected.get().is_none()
                on:click=move |_| ann.delete_selected()>
                "Delete box " <kbd>"Del"</kbd>
            </button>
            <button type="button" id="submit-boxes" class="button button-primary"
                disabled=move || disabled() || count() == 0
                on:click=move |_| ann.submit_boxes()>
                {move || format!("Submit {} box{} ", count(), if count() == 1 { "" } else { "es" })}
                <kbd>"Enter"</kbd>
            </button>
            <button type="button" id="skip" class="button button-quiet" disabled=disabled on:click=move |_| ann.skip()>
                "Skip " <kbd>"S"</kbd>
            </button>
            <SubmitStatus ann/>
        </div>
        <UndoRedo ann/>
        <p class="status" id="box-help">"Drag on the frame to draw a box; drag a box to move it, a corner to resize it."</p>
        <Show when=has_proposals>
            <p class="status" id="proposal-help">
                "Dashed boxes were proposed with the data and are kept unless you click one to \
                 deselect it (click again, or X, to keep it). Deselect every one that does not matter."
            </p>
        </Show>
        <SubmitError ann/>
        <ShortcutList rows=&SHORTCUTS/>
    }
}
