//! The 2D-canvas backend: draws a [`Scene`] with the canvas API. It is the whole player where no
//! GPU adapter exists, the text layer over the GPU canvas otherwise, and the keypoint thumbnails.

use std::f64::consts::TAU;

use wasm_bindgen::{Clamped, JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d as Ctx, HtmlCanvasElement, ImageData};

use super::geometry::{Plan, to_rgba};
use super::scene::{self, Align, Rgba, Scene, Shape};
use super::segment::DecodedSegment;

/// Height over width when the canvas has no laid-out height yet.
const FALLBACK_ASPECT: f64 = 0.75;
const FONT: &str = "12px system-ui, -apple-system, 'Segoe UI', sans-serif";

/// What of a scene a 2D canvas draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// Everything: this canvas is the player.
    All,
    /// Only text, on a transparent canvas over the GPU one.
    Text,
}

/// Draws scenes on one canvas; keeps the frame's offscreen canvas between steps.
#[derive(Default)]
pub struct Renderer {
    /// Holds the frame at its native size, so it can be scaled with `drawImage`.
    offscreen: Option<HtmlCanvasElement>,
}

impl Renderer {
    /// Draws `segment` at step `frame` as `plan` says, on the whole canvas.
    pub fn draw(
        &mut self,
        canvas: &HtmlCanvasElement,
        segment: &DecodedSegment,
        plan: &Plan,
        frame: usize,
    ) -> Result<(), JsValue> {
        let size = Size::of(canvas);
        let scene = scene::build(plan, segment, frame, size.css.0 as f32, size.css.1 as f32);
        self.draw_scene(canvas, &size, &scene, segment, frame, Layer::All)
    }

    /// Draws `layer` of a scene already built for `size`.
    pub fn draw_scene(
        &mut self,
        canvas: &HtmlCanvasElement,
        size: &Size,
        scene: &Scene,
        segment: &DecodedSegment,
        frame: usize,
        layer: Layer,
    ) -> Result<(), JsValue> {
        let ctx = size.apply(canvas)?;
        let (w, h) = size.css;
        match layer {
            Layer::All => {
                ctx.set_fill_style_str(&css(scene.background));
                ctx.fill_rect(0.0, 0.0, w, h);
            }
            Layer::Text => ctx.clear_rect(0.0, 0.0, w, h),
        }
        ctx.set_line_cap("round");
        ctx.set_line_join("round");
        ctx.set_font(FONT);
        for shape in &scene.shapes {
            if layer == Layer::Text && !matches!(shape, Shape::Text { .. }) {
                continue;
            }
            self.shape(&ctx, shape, segment, frame)?;
        }
        Ok(())
    }

    fn shape(
        &mut self,
        ctx: &Ctx,
        shape: &Shape,
        segment: &DecodedSegment,
        frame: usize,
    ) -> Result<(), JsValue> {
        let f = f64::from;
        match shape {
            Shape::Rect { x, y, w, h, fill } => {
                ctx.set_fill_style_str(&css(*fill));
                ctx.fill_rect(f(*x), f(*y), f(*w), f(*h));
            }
            Shape::Outline {
                x,
                y,
                w,
                h,
                width,
                color,
            } => {
                ctx.set_stroke_style_str(&css(*color));
                ctx.set_line_width(f(*width));
                ctx.stroke_rect(f(*x), f(*y), f(*w), f(*h));
            }
            Shape::Line {
                points,
                width,
                color,
                dash,
            } => {
                let Some(first) = points.first() else {
                    return Ok(());
                };
                ctx.set_stroke_style_str(&css(*color));
                ctx.set_line_width(f(*width));
                match dash {
                    Some(d) => {
                        ctx.set_line_dash(&js_sys::Array::of2(&f(*d).into(), &f(*d).into()))?;
                        ctx.set_line_cap("butt");
                    }
                    None => ctx.set_line_dash(&js_sys::Array::new())?,
                }
                ctx.begin_path();
                ctx.move_to(f(first[0]), f(first[1]));
                for p in &points[1..] {
                    ctx.line_to(f(p[0]), f(p[1]));
                }
                ctx.stroke();
                if dash.is_some() {
                    ctx.set_line_dash(&js_sys::Array::new())?;
                    ctx.set_line_cap("round");
                }
            }
            Shape::Disc { c, r, color } => {
                ctx.begin_path();
                ctx.arc(f(c[0]), f(c[1]), f(*r), 0.0, TAU)?;
                ctx.set_fill_style_str(&css(*color));
                ctx.fill();
            }
            Shape::Ring { c, r, width, color } => {
                ctx.begin_path();
                ctx.arc(f(c[0]), f(c[1]), f(*r), 0.0, TAU)?;
                ctx.set_stroke_style_str(&css(*color));
                ctx.set_line_width(f(*width));
                ctx.stroke();
            }
            Shape::Image { x, y, w, h } => self.image(ctx, segment, frame, [*x, *y, *w, *h])?,
            Shape::Text {
                x,
                y,
                text,
                align,
                color,
            } => {
                ctx.set_fill_style_str(&css(*color));
                ctx.set_text_align(match align {
                    Align::Left => "left",
                    Align::Center => "center",
                    Align::Right => "right",
                });
                ctx.set_text_baseline("middle");
                ctx.fill_text(text, f(*x), f(*y))?;
            }
        }
        Ok(())
    }

    fn image(
        &mut self,
        ctx: &Ctx,
        segment: &DecodedSegment,
        frame: usize,
        [x, y, w, h]: [f32; 4],
    ) -> Result<(), JsValue> {
        let Some(frames) = &segment.frames else {
            return Ok(());
        };
        let Some(pixels) = frames.frame(frame.min(segment.length.saturating_sub(1))) else {
            return Ok(());
        };
        let (fw, fh) = (frames.width as u32, frames.height as u32);
        let rgba = to_rgba(pixels, frames.channels);
        let image = ImageData::new_with_u8_clamped_array_and_sh(Clamped(&rgba), fw, fh)?;
        let offscreen = match self.offscreen.take() {
            Some(c) if c.width() == fw && c.height() == fh => c,
            _ => {
                let c: HtmlCanvasElement = leptos::prelude::document()
                    .create_element("canvas")?
                    .dyn_into()?;
                c.set_width(fw);
                c.set_height(fh);
                c
            }
        };
        context(&offscreen)?.put_image_data(&image, 0.0, 0.0)?;
        ctx.set_image_smoothing_enabled(false);
        ctx.draw_image_with_html_canvas_element_and_dw_and_dh(
            &offscreen,
            f64::from(x),
            f64::from(y),
            f64::from(w),
            f64::from(h),
        )?;
        self.offscreen = Some(offscreen);
        Ok(())
    }
}

/// `rgba(…)` for a straight-alpha colour.
fn css(c: Rgba) -> String {
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    format!(
        "rgba({},{},{},{})",
        b(c[0]),
        b(c[1]),
        b(c[2]),
        c[3].clamp(0.0, 1.0)
    )
}

fn context(canvas: &HtmlCanvasElement) -> Result<Ctx, JsValue> {
    canvas
        .get_context("2d")?
        .ok_or_else(|| JsValue::from_str("no 2d context"))?
        .dyn_into::<Ctx>()
        .map_err(JsValue::from)
}

/// A canvas's displayed size (CSS pixels) and backing-store size (× device pixel ratio, for sharp
/// lines on phones). The stylesheet owns the displayed size; before layout, the canvas
/// attributes' 4:3 is used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Size {
    pub css: (f64, f64),
    pub px: (u32, u32),
    pub dpr: f64,
}

impl Size {
    pub fn of(canvas: &HtmlCanvasElement) -> Self {
        let dpr = leptos::prelude::window()
            .device_pixel_ratio()
            .clamp(1.0, 3.0);
        let css = match (canvas.client_width(), canvas.client_height()) {
            (w, h) if w > 0 && h > 0 => (f64::from(w), f64::from(h)),
            (w, _) if w > 0 => (f64::from(w), (f64::from(w) * FALLBACK_ASPECT).round()),
            _ => (
                f64::from(canvas.width()) / dpr,
                f64::from(canvas.height()) / dpr,
            ),
        };
        let px = ((css.0 * dpr).round() as u32, (css.1 * dpr).round() as u32);
        Self { css, px, dpr }
    }

    /// Sizes `canvas`'s backing store (for any context kind).
    pub fn resize(&self, canvas: &HtmlCanvasElement) {
        if canvas.width() != self.px.0 {
            canvas.set_width(self.px.0);
        }
        if canvas.height() != self.px.1 {
            canvas.set_height(self.px.1);
        }
    }

    /// Sizes the backing store and returns a 2D context scaled to draw in CSS pixels.
    fn apply(&self, canvas: &HtmlCanvasElement) -> Result<Ctx, JsValue> {
        self.resize(canvas);
        let ctx = context(canvas)?;
        ctx.set_transform(self.dpr, 0.0, 0.0, self.dpr, 0.0, 0.0)?;
        ctx.set_global_alpha(1.0);
        Ok(ctx)
    }
}
