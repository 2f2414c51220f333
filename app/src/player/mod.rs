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
    let caption = format!(
        "steps {}–{}",
        segment.start,
        segment.start + segment.length as i64 - 1
    );

    #[cfg(feature = "hydrate")]
    {
        let gpu = StoredValue::new_local(None::<gpu::Gpu>);
        let renderer = StoredValue::new_local(render::Renderer::default());
        let started = StoredValue::new(false);
        let first = StoredValue::new(true);
        Effect::new(move || {
            let Some(el) = gpu_canvas.get() else { return };
            if started.get_value() {
                return;
            }
            started.set_value(true);
            leptos::task::spawn_local(async move {
                match gpu::Gpu::new(&el).await {
                    Ok(g) => {
                        let d = match g.backend() {
                            gpu::Backend::WebGpu => Drawing::WebGpu,
                            _ => Drawing::WebGl2,
                        };
                        gpu.set_value(Some(g));
                        drawing.set(d);
                    }
                    Err(e) => {
                        leptos::logging::warn!(
                            "{slug} player: no GPU ({e}); drawing on a 2D canvas"
                        );
                        drawing.set(Drawing::Canvas2d);
                    }
                }
            });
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
                let drew =
                    gpu.try_update_value(|g| match (g.as_mut(), gpu_canvas.get_untracked()) {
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
                        // A lost device or a driver error: keep labelling on the 2D canvas
                        // (the rerun this triggers draws there).
                        leptos::logging::warn!("{slug} player: GPU failed ({e}); using 2D canvas");
                        gpu.set_value(None);
                        drawing.set(Drawing::Canvas2d);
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
                        title="How this player draws"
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
                    hidden=move || drawing.get() == Drawing::Canvas2d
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
