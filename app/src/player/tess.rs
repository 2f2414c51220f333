//! Turns a [`Scene`] into triangles for the GPU backend: one vertex format for flat shapes and
//! the frame image (textured where `uv` is non-negative), in canvas pixels. Text is left to the
//! 2D overlay, which has fonts.

use std::f32::consts::TAU;

use super::scene::{Rgba, Scene, Shape};

/// One vertex: canvas position, texture coordinate (`< 0` = untextured) and straight RGBA.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub pos: [f32; 2],
    pub uv: [f32; 2],
    pub color: [f32; 4],
}

const NO_UV: [f32; 2] = [-1.0, -1.0];

/// A triangle list for every shape of `scene` except text, in drawing order.
pub fn tessellate(scene: &Scene) -> Vec<Vertex> {
    let mut out = Vec::with_capacity(scene.shapes.len() * 12);
    for shape in &scene.shapes {
        match shape {
            Shape::Rect { x, y, w, h, fill } => rect(&mut out, *x, *y, *w, *h, *fill),
            Shape::Outline {
                x,
                y,
                w,
                h,
                width,
                color,
            } => {
                let (x, y, w, h, t) = (*x, *y, *w, *h, *width);
                let half = t / 2.0;
                rect(&mut out, x - half, y - half, w + t, t, *color);
                rect(&mut out, x - half, y + h - half, w + t, t, *color);
                rect(&mut out, x - half, y + half, t, h - t, *color);
                rect(&mut out, x + w - half, y + half, t, h - t, *color);
            }
            Shape::Line {
                points,
                width,
                color,
                dash,
            } => polyline(&mut out, points, *width, *color, *dash),
            Shape::Disc { c, r, color } => disc(&mut out, *c, *r, *color),
            Shape::Ring { c, r, width, color } => ring(&mut out, *c, *r, *width, *color),
            Shape::Image { x, y, w, h } => {
                let (x0, y0, x1, y1) = (*x, *y, x + w, y + h);
                let v = |px: f32, py: f32, u: f32, t: f32| Vertex {
                    pos: [px, py],
                    uv: [u, t],
                    color: [1.0; 4],
                };
                out.extend([
                    v(x0, y0, 0.0, 0.0),
                    v(x1, y0, 1.0, 0.0),
                    v(x0, y1, 0.0, 1.0),
                    v(x1, y0, 1.0, 0.0),
                    v(x1, y1, 1.0, 1.0),
                    v(x0, y1, 0.0, 1.0),
                ]);
            }
            Shape::Text { .. } => {}
        }
    }
    out
}

fn flat(pos: [f32; 2], color: Rgba) -> Vertex {
    Vertex {
        pos,
        uv: NO_UV,
        color,
    }
}

fn quad(out: &mut Vec<Vertex>, [a, b, c, d]: [[f32; 2]; 4], color: Rgba) {
    out.extend([a, b, c, b, d, c].map(|p| flat(p, color)));
}

fn rect(out: &mut Vec<Vertex>, x: f32, y: f32, w: f32, h: f32, color: Rgba) {
    if w <= 0.0 || h <= 0.0 {
        return;
    }
    quad(out, [[x, y], [x + w, y], [x, y + h], [x + w, y + h]], color);
}

/// Enough sides that the polygon's edge stays within a quarter pixel of the circle.
fn sides(r: f32) -> usize {
    ((TAU / (1.0 - 0.25 / r.max(0.5)).clamp(-1.0, 1.0).acos()).ceil() as usize).clamp(8, 64)
}

fn disc(out: &mut Vec<Vertex>, c: [f32; 2], r: f32, color: Rgba) {
    if r <= 0.0 {
        return;
    }
    let n = sides(r);
    let at = |k: usize| {
        let a = TAU * k as f32 / n as f32;
        [c[0] + r * a.cos(), c[1] + r * a.sin()]
    };
    for k in 0..n {
        out.extend([flat(c, color), flat(at(k), color), flat(at(k + 1), color)]);
    }
}

fn ring(out: &mut Vec<Vertex>, c: [f32; 2], r: f32, width: f32, color: Rgba) {
    let (r0, r1) = ((r - width / 2.0).max(0.0), r + width / 2.0);
    let n = sides(r1);
    let at = |k: usize, rr: f32| {
        let a = TAU * k as f32 / n as f32;
        [c[0] + rr * a.cos(), c[1] + rr * a.sin()]
    };
    for k in 0..n {
        quad(
            out,
            [at(k, r0), at(k, r1), at(k + 1, r0), at(k + 1, r1)],
            color,
        );
    }
}

/// Segments as quads with round joins and caps (a disc at every vertex), like a 2D canvas
/// stroke with `lineCap = lineJoin = "round"`.
fn polyline(
    out: &mut Vec<Vertex>,
    points: &[[f32; 2]],
    width: f32,
    color: Rgba,
    dash: Option<f32>,
) {
    let half = width / 2.0;
    let round = width > 2.0;
    let mut segment = |a: [f32; 2], b: [f32; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = (dx * dx + dy * dy).sqrt();
        if len < 1e-6 {
            return;
        }
        let (nx, ny) = (-dy / len * half, dx / len * half);
        quad(
            out,
            [
                [a[0] + nx, a[1] + ny],
                [b[0] + nx, b[1] + ny],
                [a[0] - nx, a[1] - ny],
                [b[0] - nx, b[1] - ny],
            ],
            color,
        );
    };
    match dash {
        Some(on) if on > 0.0 => {
            // The dash pattern runs on along the whole polyline, as a canvas line dash does.
            let mut phase = 0.0f32;
            for w in points.windows(2) {
                let (a, b) = (w[0], w[1]);
                let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
                let mut s = 0.0f32;
                while s < len {
                    let in_period = phase % (2.0 * on);
                    let step = if in_period < on {
                        on - in_period
                    } else {
                        2.0 * on - in_period
                    };
                    let e = (s + step).min(len);
                    if in_period < on {
                        let lerp = |t: f32| {
                            [
                                a[0] + (b[0] - a[0]) * t / len,
                                a[1] + (b[1] - a[1]) * t / len,
                            ]
                        };
                        segment(lerp(s), lerp(e));
                    }
                    phase += e - s;
                    s = e;
                }
            }
        }
        _ => {
            for w in points.windows(2) {
                segment(w[0], w[1]);
            }
            if round {
                for &p in points {
                    disc(out, p, half, color);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::player::scene::{Align, rgb};

    fn scene(shapes: Vec<Shape>) -> Scene {
        Scene {
            background: rgb(0xffffff),
            shapes,
        }
    }

    fn bbox(v: &[Vertex]) -> [f32; 4] {
        v.iter().fold(
            [f32::MAX, f32::MAX, f32::MIN, f32::MIN],
            |[a, b, c, d], v| {
                [
                    a.min(v.pos[0]),
                    b.min(v.pos[1]),
                    c.max(v.pos[0]),
                    d.max(v.pos[1]),
                ]
            },
        )
    }

    #[test]
    fn rects_and_outlines_cover_their_area() {
        let red = rgb(0xff0000);
        let v = tessellate(&scene(vec![Shape::Rect {
            x: 1.0,
            y: 2.0,
            w: 3.0,
            h: 4.0,
            fill: red,
        }]));
        assert_eq!(v.len(), 6);
        assert_eq!(bbox(&v), [1.0, 2.0, 4.0, 6.0]);
        assert!(v.iter().all(|v| v.uv == NO_UV && v.color == red));
        let v = tessellate(&scene(vec![Shape::Outline {
            x: 0.0,
            y: 0.0,
            w: 10.0,
            h: 10.0,
            width: 2.0,
            color: red,
        }]));
        assert_eq!(v.len(), 24);
        assert_eq!(bbox(&v), [-1.0, -1.0, 11.0, 11.0]);
    }

    #[test]
    fn a_line_is_as_wide_as_asked_and_dashes_leave_gaps() {
        let line = |dash| Shape::Line {
            points: vec![[0.0, 0.0], [10.0, 0.0]],
            width: 2.0,
            color: rgb(0),
            dash,
        };
        let v = tessellate(&scene(vec![line(None)]));
        assert_eq!(v.len(), 6, "thin lines get no round caps");
        assert_eq!(bbox(&v), [0.0, -1.0, 10.0, 1.0]);
        let v = tessellate(&scene(vec![line(Some(2.0))]));
        // On 0–2, 4–6, 8–10: three dashes.
        assert_eq!(v.len(), 18);
        assert!(
            !v.iter()
                .any(|v| v.pos[0] > 2.0 + 1e-4 && v.pos[0] < 4.0 - 1e-4)
        );
    }

    #[test]
    fn discs_stay_inside_their_circle_and_text_is_left_out() {
        let v = tessellate(&scene(vec![
            Shape::Disc {
                c: [5.0, 5.0],
                r: 3.0,
                color: rgb(0),
            },
            Shape::Text {
                x: 0.0,
                y: 0.0,
                text: "x".into(),
                align: Align::Left,
                color: rgb(0),
            },
        ]));
        assert!(v.len() >= 24 && v.len().is_multiple_of(3));
        assert!(v.iter().all(|v| {
            let d = ((v.pos[0] - 5.0).powi(2) + (v.pos[1] - 5.0).powi(2)).sqrt();
            d <= 3.0 + 1e-4
        }));
    }

    #[test]
    fn the_image_is_one_textured_quad() {
        let v = tessellate(&scene(vec![Shape::Image {
            x: 10.0,
            y: 0.0,
            w: 20.0,
            h: 10.0,
        }]));
        assert_eq!(v.len(), 6);
        assert_eq!(bbox(&v), [10.0, 0.0, 30.0, 10.0]);
        assert!(v.iter().all(|v| v.uv[0] >= 0.0 && v.uv[1] >= 0.0));
        assert!(
            v.iter()
                .any(|v| v.uv == [1.0, 1.0] && v.pos == [30.0, 10.0])
        );
    }
}
