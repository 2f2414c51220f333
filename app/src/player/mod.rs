//! Segment players: a canvas per segment, all following one [`Playback`], and the playback
//! controls. Each player draws on the GPU (wgpu: WebGPU, else WebGL2) with a 2D-canvas text
//! layer over it, or entirely on the 2D canvas where no GPU adapter exists; the backend in use is
//! shown on the player.

pub mod geometry;
#[cfg(feature = "hydrate")]
pub mod gpu;
pub mod playback;
#[cfg(feature = "hydrate")]
pub mod render;
pub mod scene;
pub mod segment;
pub mod tess;

use std::sync::Arc;

use leptos::prelude::*;

pub use geometry::Plan;
pub use playback::{Playback, SPEEDS};
pub use segment::DecodedSegment;

/// Backing-store size before the first layout; the stylesheet sets the displayed size.
const CANVAS_W: u32 = 480;
const CANVAS_H: u32 = 360;

/// The drawing path of a player, as the `data-backend` attribute and the tag on the player say.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drawing {
    Starting,
    WebGpu,
    WebGl2,
    Canvas2d,
}

impl Drawing {
    pub fn slug(self) -> &'static str {
        match self {
            Drawing::Starting => "starting",
            Drawing::WebGpu => "webgpu",
            Drawing::WebGl2 => "webgl2",
            Drawing::Canvas2d => "canvas2d",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Drawing::Starting => "…",
            Drawing::WebGpu => "WebGPU",
            Drawing::WebGl2 => "WebGL2",
            Drawing::Canvas2d => "2D canvas",
        }
    }

    fn on_gpu(self) -> bool {
        matches!(self, Drawing::WebGpu | Drawing::WebGl2)
    }
}

/// One segment on a canvas. `drawn` is bumped once, after the first frame is on screen.
#[component]
pub fn SegmentPlayer(
    /// Short name shown above the canvas, e.g. "Left".
    label: &'static str,
    /// Used for element ids (`canvas-{slug}`).
    slug: &'static str,
    segment: Arc<DecodedSegment>,
    plan: Arc<Plan>,
    playback: Playback,
    drawn: RwSignal<usize>,
    #[prop(into)] highlighted: Signal<bool>,
) -> impl IntoView {
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let gpu_canvas = NodeRef::<leptos::html::Canvas>::new();
    let drawing = RwSignal::new(Drawing::Starting);
    // Why the player is not on a faster path, for the backend tag's tooltip.
    let drawing_notes = RwSignal::new(String::new());
    let caption = format!(
        "steps {}–{}",
        segment.start,
        segment.start + segment.length as i64 - 1
    );

    #[cfg(feature = "hydrate")]
    {
        let gpu = StoredValue::new_local(None::<gpu::Gpu>);
        // The canvas the GPU draws on: the one in the view, or a fresh copy after a WebGPU
        // failure (a canvas that had a "webgpu" context cannot get a "webgl2" one).
        let gpu_el = StoredValue::new_local(None::<web_sys::HtmlCanvasElement>);
        let renderer = StoredValue::new_local(render::Renderer::default());
        let first = StoredValue::new(true);
        // Bumped by the GPU when it fails between frames, so a paused player notices too.
        let gpu_poke = RwSignal::new(0u32);
        let start = move |el: web_sys::HtmlCanvasElement, allow_webgpu: bool| {
            gpu_el.set_value(Some(el.clone()));
            leptos::task::spawn_local(async move {
                let poke = move || gpu_poke.update(|n| *n += 1);
                match gpu::Gpu::new(&el, allow_webgpu, poke).await {
                    Ok(g) => {
                        let d = match g.backend() {
                            gpu::Backend::WebGpu => Drawing::WebGpu,
                            _ => Drawing::WebGl2,
                        };
                        if !g.notes().is_empty() {
                            drawing_notes.update(|n| join_note(n, g.notes()));
                        }
                        gpu.set_value(Some(g));
                        drawing.set(d);
                    }
                    Err(e) => {
                        leptos::logging::warn!(
                            "{slug} player: no GPU ({e}); drawing on a 2D canvas"
                        );
                        drawing_notes.update(|n| join_note(n, &e));
                        el.set_hidden(true);
                        drawing.set(Drawing::Canvas2d);
                    }
                }
            });
        };
        let started = StoredValue::new(false);
        Effect::new(move || {
            let Some(el) = gpu_canvas.get() else { return };
            if !started.get_value() {
                started.set_value(true);
                start(el, true);
            }
        });
        // Canvas size follows layout, so redraw when the window changes size even while paused.
        let resized = RwSignal::new(0u32);
        let listener =
            window_event_listener(leptos::ev::resize, move |_| resized.update(|n| *n += 1));
        on_cleanup(move || listener.remove());
        let segment = segment.clone();
        Effect::new(move || {
            let frame = playback.frame.get();
            resized.track();
            gpu_poke.track();
            let mode = drawing.get();
            if mode == Drawing::Starting {
                return;
            }
            let Some(top) = canvas.get() else { return };
            let size = render::Size::of(&top);
            let (w, h) = (size.css.0 as f32, size.css.1 as f32);
            let scene = scene::build(&plan, &segment, frame, w, h);
            let mut layer = render::Layer::All;
            if mode.on_gpu() {
                let drew = gpu.try_update_value(|g| match (g.as_mut(), gpu_el.get_value()) {
                    (Some(g), Some(el)) => {
                        size.resize(&el);
                        let rgba = frame_rgba(&segment, frame, &scene);
                        let image = rgba.as_ref().map(|(px, fw, fh)| gpu::FrameImage {
                            key: (segment.start, frame.min(segment.length.saturating_sub(1))),
                            rgba: px,
                            width: *fw,
                            height: *fh,
                        });
                        g.draw(&scene, image, (w, h), size.px)
                    }
                    _ => Err("the GPU context is gone".into()),
                });
                match drew {
                    Some(Ok(())) => layer = render::Layer::Text,
                    Some(Err(e)) => {
                        // A lost device or a driver error: WebGPU falls back to WebGL2 on a
                        // fresh canvas, WebGL2 to the 2D canvas (the rerun this triggers draws).
                        leptos::logging::warn!("{slug} player: {} failed ({e})", mode.label());
                        gpu.set_value(None);
                        drawing_notes.update(|n| join_note(n, &format!("{}: {e}", mode.label())));
                        let fresh = (mode == Drawing::WebGpu)
                            .then(|| gpu_el.get_value().and_then(|el| fresh_canvas(&el)))
                            .flatten();
                        match fresh {
                            Some(el) => {
                                drawing.set(Drawing::Starting);
                                start(el, false);
                            }
                            None => {
                                if let Some(el) = gpu_el.get_value() {
                                    el.set_hidden(true);
                                }
                                drawing.set(Drawing::Canvas2d);
                            }
                        }
                        return;
                    }
                    None => {}
                }
            }
            let result = renderer
                .try_update_value(|r| r.draw_scene(&top, &size, &scene, &segment, frame, layer));
            if let Some(Err(e)) = result {
                leptos::logging::error!("drawing the {slug} segment: {e:?}");
            }
            if first.get_value() {
                first.set_value(false);
                drawn.update(|n| *n += 1);
            }
        });
    }
    #[cfg(not(feature = "hydrate"))]
    let _ = (plan, playback, drawn, gpu_canvas);

    view! {
        <figure
            class="player"
            class:chosen=move || highlighted.get()
            data-side=slug
            data-backend=move || drawing.get().slug()
        >
            <figcaption class="player-label">
                <span class="side-tag">{label}</span>
                <span class="player-meta">
                    {caption}
                    <span
                        class="backend-tag"
                        id=format!("backend-{slug}")
                        title=move || {
                            let notes = drawing_notes.get();
                            let how = format!("This player draws with {}", drawing.get().label());
                            if notes.is_empty() { how } else { format!("{how}. {notes}") }
                        }
                    >
                        {move || drawing.get().label()}
                    </span>
                </span>
            </figcaption>
            <div class="player-stage" class:on-gpu=move || drawing.get().on_gpu()>
                <canvas
                    node_ref=gpu_canvas
                    id=format!("gpu-{slug}")
                    class="player-gpu"
                    width=CANVAS_W
                    height=CANVAS_H
                    aria-hidden="true"
                ></canvas>
                <canvas
                    node_ref=canvas
                    id=format!("canvas-{slug}")
                    class="player-canvas"
                    width=CANVAS_W
                    height=CANVAS_H
                    role="img"
                    aria-label=format!("{label} segment")
                ></canvas>
            </div>
        </figure>
    }
}

/// Appends `note` to the "why not faster" text.
#[cfg(feature = "hydrate")]
fn join_note(notes: &mut String, note: &str) {
    if !notes.is_empty() {
        notes.push_str("; ");
    }
    notes.push_str(note);
}

/// Swaps `old` for an attribute-for-attribute copy without its rendering context.
#[cfg(feature = "hydrate")]
fn fresh_canvas(old: &web_sys::HtmlCanvasElement) -> Option<web_sys::HtmlCanvasElement> {
    use wasm_bindgen::JsCast;
    let copy = old
        .clone_node()
        .ok()?
        .dyn_into::<web_sys::HtmlCanvasElement>()
        .ok()?;
    old.replace_with_with_node_1(&copy).ok()?;
    Some(copy)
}

/// The step's frame as RGBA, when the scene shows it.
#[cfg(feature = "hydrate")]
fn frame_rgba(
    segment: &DecodedSegment,
    frame: usize,
    scene: &scene::Scene,
) -> Option<(Vec<u8>, u32, u32)> {
    if !scene.has_image() {
        return None;
    }
    let frames = segment.frames.as_ref()?;
    let pixels = frames.frame(frame.min(segment.length.saturating_sub(1)))?;
    Some((
        geometry::to_rgba(pixels, frames.channels),
        frames.width as u32,
        frames.height as u32,
    ))
}

/// Same box as a player, shown while a query loads so the layout does not jump.
#[component]
pub fn PlayerPlaceholder(label: &'static str, slug: &'static str) -> impl IntoView {
    view! {
        <figure class="player placeholder" data-side=slug aria-busy="true">
            <figcaption class="player-label">
                <span class="side-tag">{label}</span>
                <span class="player-meta">"loading…"</span>
            </figcaption>
            <div class="player-canvas placeholder-box"></div>
        </figure>
    }
}

/// Play/pause, step, scrub, speed and loop, for every player at once.
#[component]
pub fn PlaybackControls(playback: Playback, #[prop(into)] disabled: Signal<bool>) -> impl IntoView {
    let Playback {
        frame,
        length,
        playing,
        speed,
        looping,
        ..
    } = playback;
    let last = move || length.get().saturating_sub(1);
    view! {
        <div class="playback" role="group" aria-label="Playback">
            <button
                type="button"
                id="step-back"
                class="icon-button"
                title="Step back (,)"
                aria-label="Step back"
                disabled=disabled
                on:click=move |_| playback.step(-1)
            >
                <Icon path="M6 5h2v14H6zM20 5v14L9 12z"/>
            </button>
            <button
                type="button"
                id="play"
                class="icon-button play-button"
                title="Play / pause (P)"
                aria-pressed=move || playing.get().to_string()
                disabled=disabled
                on:click=move |_| playback.toggle()
            >
                {move || if playing.get() {
                    view! { <Icon path="M6 5h4v14H6zM14 5h4v14h-4z"/> }.into_any()
                } else {
                    view! { <Icon path="M7 5v14l12-7z"/> }.into_any()
                }}
                <span class="play-text">{move || if playing.get() { "Pause" } else { "Play" }}</span>
            </button>
            <button
                type="button"
                id="step-forward"
                class="icon-button"
                title="Step forward (.)"
                aria-label="Step forward"
                disabled=disabled
                on:click=move |_| playback.step(1)
            >
                <Icon path="M16 5h2v14h-2zM4 5v14l11-7z"/>
            </button>
            <input
                type="range"
                id="scrub"
                class="scrub"
                aria-label="Step"
                min="0"
                step="1"
                max=move || last().to_string()
                prop:value=move || frame.get().to_string()
                disabled=disabled
                on:input=move |ev| {
                    if let Ok(f) = event_target_value(&ev).parse::<usize>() {
                        playback.playing.set(false);
                        playback.seek(f);
                    }
                }
            />
            <span class="frame-label" id="frame-label" aria-live="off">
                {move || format!("{} / {}", (frame.get() + 1).min(length.get()), length.get())}
            </span>
            <label class="inline-field">
                "Speed "
                <select
                    id="speed"
                    on:change=move |ev| {
                        if let Ok(s) = event_target_value(&ev).parse::<f64>() {
                            speed.set(s);
                        }
                    }
                >
                    {SPEEDS
                        .iter()
                        .map(|&(factor, value, text)| {
                            view! {
                                <option value=value selected=move || speed.get() == factor>{text}</option>
                            }
                        })
                        .collect_view()}
                </select>
            </label>
            <label class="inline-field">
                <input
                    type="checkbox"
                    id="loop"
                    prop:checked=move || looping.get()
                    on:change=move |ev| looping.set(event_target_checked(&ev))
                />
                " Loop"
            </label>
        </div>
    }
}

/// A 24×24 single-path SVG icon.
#[component]
fn Icon(path: &'static str) -> impl IntoView {
    view! {
        <svg class="icon" viewBox="0 0 24 24" width="20" height="20" aria-hidden="true" focusable="false">
            <path d=path fill="currentColor"></path>
        </svg>
    }
}
