//! One step of a segment as a list of shapes in canvas (CSS) pixels. Every renderer (the point
//! arena, the line plot, the skeleton, the grid world, image frames) builds a [`Scene`]; the GPU
//! backend tessellates it ([`super::tess`]) and the 2D-canvas backend strokes it, so both show the
//! same picture and the drawing logic is unit-tested natively.

use super::geometry::{Fit, Plan, fit_rect, map_range, trail_alpha};
use super::segment::DecodedSegment;
use crate::bodies::BodySpec;

/// Straight (not premultiplied) RGBA in `0..=1`.
pub type Rgba = [f32; 4];

pub const fn rgb(hex: u32) -> Rgba {
    [
        ((hex >> 16) & 0xff) as f32 / 255.0,
        ((hex >> 8) & 0xff) as f32 / 255.0,
        (hex & 0xff) as f32 / 255.0,
        1.0,
    ]
}

pub fn with_alpha(c: Rgba, a: f32) -> Rgba {
    [c[0], c[1], c[2], c[3] * a]
}

/// Line colours of plotted dims (colour-blind-friendly, Okabe–Ito order).
pub const PALETTE: [Rgba; 8] = [
    rgb(0x0072b2),
    rgb(0xd55e00),
    rgb(0x009e73),
    rgb(0xcc79a7),
    rgb(0xe69f00),
    rgb(0x56b4e9),
    rgb(0x000000),
    rgb(0xf0e442),
];
const INK: Rgba = rgb(0x334155);
const MUTED: Rgba = rgb(0x64748b);
pub const FONT_PX: f32 = 12.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    Left,
    Center,
    Right,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Rect {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
        fill: Rgba,
    },
    /// A rectangle's outline, centred on its edges.
    Outline {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
        width: f32,
        color: Rgba,
    },
    /// A polyline with round joins and caps; `dash` = on/off length in pixels.
    Line {
        points: Vec<[f32; 2]>,
        width: f32,
        color: Rgba,
        dash: Option<f32>,
    },
    Disc {
        c: [f32; 2],
        r: f32,
        color: Rgba,
    },
    Ring {
        c: [f32; 2],
        r: f32,
        width: f32,
        color: Rgba,
    },
    /// The segment's image at the current step, scaled into this rectangle without smoothing.
    Image {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
    },
    /// One line of text; `y` is its vertical middle.
    Text {
        x: f32,
        y: f32,
        text: String,
        align: Align,
        color: Rgba,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub background: Rgba,
    pub shapes: Vec<Shape>,
}

impl Scene {
    fn new(background: Rgba) -> Self {
        Self {
            background,
            shapes: Vec::new(),
        }
    }

    fn push(&mut self, s: Shape) {
        self.shapes.push(s);
    }

    fn text(&mut self, x: f32, y: f32, text: impl Into<String>, align: Align, color: Rgba) {
        self.push(Shape::Text {
            x,
            y,
            text: text.into(),
            align,
            color,
        });
    }

    fn message(mut self, w: f32, h: f32, text: &str) -> Self {
        self.text(w / 2.0, h / 2.0, text, Align::Center, MUTED);
        self
    }

    /// The step's frame index of the image shape, if the scene shows one.
    pub fn has_image(&self) -> bool {
        self.shapes.iter().any(|s| matches!(s, Shape::Image { .. }))
    }
}

/// Width of `text` at [`FONT_PX`] in the UI font, estimated (the GPU path has no text metrics;
/// a slight overestimate only widens the legend's backing).
pub fn text_width(text: &str) -> f32 {
    text.chars().count() as f32 * FONT_PX * 0.6
}

/// The scene for `segment` at step `frame` (clamped) on a `w × h` canvas.
pub fn build(plan: &Plan, seg: &DecodedSegment, frame: usize, w: f32, h: f32) -> Scene {
    if seg.length == 0 {
        return Scene::new(rgb(0xf1f5f9)).message(w, h, "No steps in this segment");
    }
    let frame = frame.min(seg.length - 1);
    match plan {
        Plan::Point2d { x, y, goal, bounds } => point2d(seg, frame, (*x, *y), *goal, *bounds, w, h),
        Plan::Series { dims, range, steps } => series(seg, frame, dims, *range, *steps, w, h),
        Plan::Frames => image(seg, frame, w, h),
        Plan::Skeleton { body, height, .. } => skeleton(seg, frame, body, *height, w, h),
        Plan::Grid {
            row,
            col,
            rows,
            cols,
            goal,
            walls,
        } => grid(seg, frame, [*row, *col], [*rows, *cols], *goal, walls, w, h),
    }
}

fn image(seg: &DecodedSegment, frame: usize, w: f32, h: f32) -> Scene {
    let scene = Scene::new(rgb(0x0f172a));
    let Some(frames) = &seg.frames else {
        return scene.message(w, h, "No frames");
    };
    if frames.frame(frame).is_none() {
        return scene.message(w, h, "Frame missing");
    }
    let (x, y, dw, dh) = fit_rect(
        frames.width as f64,
        frames.height as f64,
        f64::from(w),
        f64::from(h),
    );
    let mut scene = scene;
    scene.push(Shape::Image {
        x: x as f32,
        y: y as f32,
        w: dw as f32,
        h: dh as f32,
    });
    scene
}

/// A solid polyline.
fn stroke(points: Vec<[f32; 2]>, width: f32, color: Rgba) -> Shape {
    Shape::Line {
        points,
        width,
        color,
        dash: None,
    }
}

fn pt((x, y): (f64, f64)) -> [f32; 2] {
    [x as f32, y as f32]
}

fn point2d(
    seg: &DecodedSegment,
    frame: usize,
    (dx, dy): (usize, usize),
    goal: Option<[usize; 2]>,
    bounds: [f32; 4],
    w: f32,
    h: f32,
) -> Scene {
    let mut s = Scene::new(rgb(0xe8edf3));
    let fit = Fit::new(bounds, f64::from(w), f64::from(h), 14.0);
    let (ax, ay, aw, ah) = fit.rect(bounds);
    let (ax, ay, aw, ah) = (ax as f32, ay as f32, aw as f32, ah as f32);
    s.push(Shape::Rect {
        x: ax,
        y: ay,
        w: aw,
        h: ah,
        fill: rgb(0xffffff),
    });
    for i in 1..4 {
        let f = i as f32 / 4.0;
        for points in [
            vec![[ax + aw * f, ay], [ax + aw * f, ay + ah]],
            vec![[ax, ay + ah * f], [ax + aw, ay + ah * f]],
        ] {
            s.push(Shape::Line {
                points,
                width: 1.0,
                color: rgb(0xe2e8f0),
                dash: None,
            });
        }
    }
    s.push(Shape::Outline {
        x: ax,
        y: ay,
        w: aw,
        h: ah,
        width: 1.5,
        color: rgb(0x94a3b8),
    });
    let at = |t: usize| match (seg.obs(t, dx), seg.obs(t, dy)) {
        (Some(x), Some(y)) if x.is_finite() && y.is_finite() => Some(pt(fit.point(x, y))),
        _ => None,
    };
    if let Some([gx, gy]) = goal
        && let (Some(x), Some(y)) = (seg.obs(frame, gx), seg.obs(frame, gy))
        && x.is_finite()
        && y.is_finite()
    {
        let c = pt(fit.point(x, y));
        for (r, color) in [(13.0, 0xdc2626), (9.0, 0xffffff), (5.0, 0xdc2626)] {
            s.push(Shape::Disc {
                c,
                r,
                color: rgb(color),
            });
        }
    }
    // The path so far: old steps faint, recent ones solid, so direction reads at a glance.
    for t in 1..=frame {
        if let (Some(a), Some(b)) = (at(t - 1), at(t)) {
            s.push(Shape::Line {
                points: vec![a, b],
                width: 2.5,
                color: with_alpha(rgb(0x2563eb), trail_alpha(t, frame, seg.length) as f32),
                dash: None,
            });
        }
    }
    if let Some(c) = at(0) {
        s.push(Shape::Ring {
            c,
            r: 4.0,
            width: 1.5,
            color: rgb(0x475569),
        });
    }
    if let Some(c) = at(frame) {
        s.push(Shape::Disc {
            c,
            r: 8.5,
            color: rgb(0xffffff),
        });
        s.push(Shape::Disc {
            c,
            r: 6.5,
            color: rgb(0x1e3a8a),
        });
    }
    s
}

fn series(
    seg: &DecodedSegment,
    frame: usize,
    dims: &[usize],
    range: (f32, f32),
    steps: usize,
    w: f32,
    h: f32,
) -> Scene {
    let mut s = Scene::new(rgb(0xffffff));
    if dims.is_empty() {
        return s.message(w, h, "Nothing to plot");
    }
    let (left, right, top, bottom) = (48.0f32, w - 12.0, 12.0f32, h - 24.0);
    let r64 = (f64::from(range.0), f64::from(range.1));
    let last = steps.max(seg.length).saturating_sub(1).max(1) as f64;
    let sx = |t: usize| map_range(t as f64, (0.0, last), (left.into(), right.into())) as f32;
    let sy = |v: f32| map_range(f64::from(v), r64, (bottom.into(), top.into())) as f32;
    s.push(Shape::Outline {
        x: left,
        y: top,
        w: right - left,
        h: bottom - top,
        width: 1.0,
        color: rgb(0xcbd5e1),
    });
    if range.0 < 0.0 && range.1 > 0.0 {
        s.push(Shape::Line {
            points: vec![[left, sy(0.0)], [right, sy(0.0)]],
            width: 1.0,
            color: rgb(0xcbd5e1),
            dash: Some(4.0),
        });
    }
    s.text(
        left - 6.0,
        top + 6.0,
        tick_label(range.1),
        Align::Right,
        MUTED,
    );
    s.text(
        left - 6.0,
        bottom - 6.0,
        tick_label(range.0),
        Align::Right,
        MUTED,
    );
    s.text(
        (left + right) / 2.0,
        bottom + 12.0,
        "step",
        Align::Center,
        MUTED,
    );
    for (i, &d) in dims.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        // A gap in the data (NaN) breaks the line rather than bridging it.
        let mut run: Vec<[f32; 2]> = Vec::new();
        for t in 0..seg.length {
            match seg.obs(t, d).filter(|v| v.is_finite()) {
                Some(v) => run.push([sx(t), sy(v)]),
                None if !run.is_empty() => s.push(Shape::Line {
                    points: std::mem::take(&mut run),
                    width: 1.8,
                    color,
                    dash: None,
                }),
                None => {}
            }
        }
        if !run.is_empty() {
            s.push(Shape::Line {
                points: run,
                width: 1.8,
                color,
                dash: None,
            });
        }
    }
    let cx = sx(frame);
    s.push(Shape::Line {
        points: vec![[cx, top], [cx, bottom]],
        width: 1.5,
        color: rgb(0xdc2626),
        dash: None,
    });
    for (i, &d) in dims.iter().enumerate() {
        if let Some(v) = seg.obs(frame, d).filter(|v| v.is_finite()) {
            s.push(Shape::Disc {
                c: [cx, sy(v)],
                r: 4.0,
                color: PALETTE[i % PALETTE.len()],
            });
        }
    }
    // Legend along the top, on a light backing so lines passing under it do not hide it.
    let mut lx = left + 8.0;
    for (i, &d) in dims.iter().enumerate() {
        let label = format!("obs[{d}]");
        let width = 14.0 + text_width(&label);
        s.push(Shape::Rect {
            x: lx - 3.0,
            y: top + 2.0,
            w: width + 6.0,
            h: 16.0,
            fill: [1.0, 1.0, 1.0, 0.85],
        });
        s.push(Shape::Rect {
            x: lx,
            y: top + 8.0,
            w: 10.0,
            h: 4.0,
            fill: PALETTE[i % PALETTE.len()],
        });
        s.text(lx + 14.0, top + 10.0, label, Align::Left, INK);
        lx += width + 12.0;
        if lx > right - 40.0 {
            break;
        }
    }
    s
}

fn tick_label(v: f32) -> String {
    if v.abs() >= 1000.0 || (v != 0.0 && v.abs() < 0.01) {
        format!("{v:.1e}")
    } else {
        format!("{v:.2}")
    }
}

/// Colours of the skeleton's link groups: trunk, one side, the other side.
const LIMB: [u32; 3] = [0x1e293b, 0x0072b2, 0xd55e00];

/// A planar body seen from the side, the camera following its root so a fast runner stays in
/// view; ground ticks every 0.5 m scroll past, so forward progress (the thing most locomotion
/// preferences are about) is visible, and the distance from the segment's first step is printed.
fn skeleton(
    seg: &DecodedSegment,
    frame: usize,
    body: &BodySpec,
    height: (f32, f32),
    w: f32,
    h: f32,
) -> Scene {
    let mut s = Scene::new(rgb(0xeef2f7));
    let Some(q) = seg.qpos_row(frame) else {
        return s.message(w, h, "No qpos for this step");
    };
    let Some(links) = body.pose(q) else {
        return s.message(w, h, "qpos does not fit the body");
    };
    let pad = 16.0;
    let scale = ((h - 2.0 * pad) / (height.1 - height.0).max(1e-3)).max(1e-3);
    let root_x = q[body.root[0]];
    let to_px = |p: [f32; 2]| {
        [
            w / 2.0 + (p[0] - root_x) * scale,
            h - pad - (p[1] - height.0) * scale,
        ]
    };
    let ground_y = to_px([0.0, 0.0])[1];
    s.push(Shape::Rect {
        x: 0.0,
        y: ground_y,
        w,
        h: (h - ground_y).max(0.0),
        fill: rgb(0xd6dde6),
    });
    s.push(Shape::Line {
        points: vec![[0.0, ground_y], [w, ground_y]],
        width: 2.0,
        color: rgb(0x64748b),
        dash: None,
    });
    let half_span = w / 2.0 / scale;
    let first = ((root_x - half_span) / 0.5).floor() as i64;
    let last = ((root_x + half_span) / 0.5).ceil() as i64;
    for k in first..=last.min(first + 400) {
        let x = to_px([k as f32 * 0.5, 0.0])[0];
        let major = k % 2 == 0;
        s.push(Shape::Line {
            points: vec![
                [x, ground_y],
                [x, ground_y + if major { 10.0 } else { 5.0 }],
            ],
            width: 1.0,
            color: rgb(0x64748b),
            dash: None,
        });
    }
    // Where the segment started, so "how far" is visible as well as printed.
    if let Some(q0) = seg.qpos_row(0) {
        let x0 = to_px([q0[body.root[0]], 0.0])[0];
        if (-4.0..=w + 4.0).contains(&x0) {
            s.push(Shape::Line {
                points: vec![[x0, pad], [x0, ground_y]],
                width: 1.0,
                color: rgb(0x94a3b8),
                dash: Some(5.0),
            });
        }
        s.text(
            8.0,
            pad,
            format!("Δx {:+.2} m", root_x - q0[body.root[0]]),
            Align::Left,
            INK,
        );
    }
    // Far-side limbs first and lighter, as a side view of a 3D body would show them.
    let mut order: Vec<usize> = (0..links.len()).collect();
    order.sort_by_key(|&i| match body.links[i].side {
        2 => 0,
        0 => 1,
        _ => 2,
    });
    for i in order {
        let l = &body.links[i];
        let posed = links[i];
        let (a, b) = (posed.from, posed.to);
        let color = rgb(LIMB[usize::from(l.side.min(2))]);
        let width = (2.0 * l.radius * scale).max(3.0);
        s.push(Shape::Line {
            points: vec![to_px(a), to_px(b)],
            width,
            color,
            dash: None,
        });
        if l.joint.is_some() {
            s.push(Shape::Disc {
                c: to_px(posed.pivot),
                r: (width * 0.35).max(2.0),
                color: rgb(0xffffff),
            });
        }
    }
    s
}

#[allow(clippy::too_many_arguments)]
fn grid(
    seg: &DecodedSegment,
    frame: usize,
    [dr, dc]: [usize; 2],
    [rows, cols]: [u32; 2],
    goal: Option<[usize; 2]>,
    walls: &[[u32; 2]],
    w: f32,
    h: f32,
) -> Scene {
    let mut s = Scene::new(rgb(0xe8edf3));
    let (rows_f, cols_f) = (rows.max(1) as f32, cols.max(1) as f32);
    let cell = ((w - 24.0) / cols_f).min((h - 24.0) / rows_f).max(1.0);
    let (gx, gy) = ((w - cell * cols_f) / 2.0, (h - cell * rows_f) / 2.0);
    let centre = |r: f32, c: f32| [gx + (c + 0.5) * cell, gy + (r + 0.5) * cell];
    s.push(Shape::Rect {
        x: gx,
        y: gy,
        w: cell * cols_f,
        h: cell * rows_f,
        fill: rgb(0xffffff),
    });
    for &[r, c] in walls.iter().filter(|[r, c]| *r < rows && *c < cols) {
        s.push(Shape::Rect {
            x: gx + c as f32 * cell,
            y: gy + r as f32 * cell,
            w: cell,
            h: cell,
            fill: rgb(0x475569),
        });
    }
    let cell_at = |t: usize, (a, b): (usize, usize)| match (seg.obs(t, a), seg.obs(t, b)) {
        (Some(r), Some(c)) if r.is_finite() && c.is_finite() => Some((
            r.round().clamp(0.0, rows_f - 1.0),
            c.round().clamp(0.0, cols_f - 1.0),
        )),
        _ => None,
    };
    if let Some([a, b]) = goal
        && let Some((r, c)) = cell_at(frame, (a, b))
    {
        s.push(Shape::Rect {
            x: gx + c * cell + 2.0,
            y: gy + r * cell + 2.0,
            w: cell - 4.0,
            h: cell - 4.0,
            fill: rgb(0x16a34a),
        });
    }
    for i in 0..=rows {
        let y = gy + i as f32 * cell;
        s.push(stroke(
            vec![[gx, y], [gx + cell * cols_f, y]],
            1.0,
            rgb(0xcbd5e1),
        ));
    }
    for j in 0..=cols {
        let x = gx + j as f32 * cell;
        s.push(stroke(
            vec![[x, gy], [x, gy + cell * rows_f]],
            1.0,
            rgb(0xcbd5e1),
        ));
    }
    for t in 1..=frame {
        if let (Some(a), Some(b)) = (cell_at(t - 1, (dr, dc)), cell_at(t, (dr, dc))) {
            s.push(Shape::Line {
                points: vec![centre(a.0, a.1), centre(b.0, b.1)],
                width: (cell * 0.12).max(2.0),
                color: with_alpha(rgb(0x2563eb), trail_alpha(t, frame, seg.length) as f32),
                dash: None,
            });
        }
    }
    if let Some((r, c)) = cell_at(frame, (dr, dc)) {
        s.push(Shape::Disc {
            c: centre(r, c),
            r: cell * 0.32,
            color: rgb(0x1e3a8a),
        });
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bodies::builtin;

    fn seg(obs_dim: usize, rows: &[&[f32]]) -> DecodedSegment {
        DecodedSegment {
            start: 0,
            length: rows.len(),
            obs_dim,
            obs: rows.iter().flat_map(|r| r.iter().copied()).collect(),
            qpos_dim: 0,
            qpos: Vec::new(),
            frames: None,
            proposals: Vec::new(),
        }
    }

    fn discs(s: &Scene) -> Vec<([f32; 2], Rgba)> {
        s.shapes
            .iter()
            .filter_map(|x| match x {
                Shape::Disc { c, color, .. } => Some((*c, *color)),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn point_scene_puts_the_agent_where_the_data_says() {
        let s = seg(2, &[&[0.0, 0.0], &[1.0, 1.0]]);
        let plan = Plan::Point2d {
            x: 0,
            y: 1,
            goal: None,
            bounds: [0.0, 0.0, 1.0, 1.0],
        };
        let sc = build(&plan, &s, 1, 128.0, 128.0);
        // Arena 100 px square inside 14 px padding: (1, 1) is the top-right corner.
        let agent = discs(&sc).last().copied().unwrap();
        assert_eq!(agent.0, [114.0, 14.0]);
        let sc0 = build(&plan, &s, 0, 128.0, 128.0);
        assert_eq!(discs(&sc0).last().unwrap().0, [14.0, 114.0]);
        // Past the end clamps to the last step.
        assert_eq!(build(&plan, &s, 9, 128.0, 128.0), sc);
    }

    #[test]
    fn series_breaks_lines_at_gaps_and_labels_dims() {
        let s = seg(1, &[&[0.0], &[f32::NAN], &[1.0], &[2.0]]);
        let plan = Plan::Series {
            dims: vec![0],
            range: (-1.0, 3.0),
            steps: 4,
        };
        let sc = build(&plan, &s, 2, 300.0, 200.0);
        let runs: Vec<usize> = sc
            .shapes
            .iter()
            .filter_map(|x| match x {
                Shape::Line { points, color, .. } if *color == PALETTE[0] => Some(points.len()),
                _ => None,
            })
            .collect();
        assert_eq!(runs, vec![1, 2]);
        assert!(
            sc.shapes
                .iter()
                .any(|x| matches!(x, Shape::Text { text, .. } if text == "obs[0]"))
        );
    }

    #[test]
    fn skeleton_scene_follows_the_root_and_reports_progress() {
        let body = builtin("hopper").unwrap();
        let mut s = seg(1, &[&[0.0], &[0.0]]);
        s.qpos_dim = 6;
        s.qpos = vec![0.0, 1.25, 0.0, 0.0, 0.0, 0.0, 3.0, 1.25, 0.0, 0.0, 0.0, 0.0];
        let plan = Plan::Skeleton {
            body: body.clone(),
            height: (-0.1, 1.6),
        };
        let sc = build(&plan, &s, 1, 400.0, 300.0);
        assert!(
            sc.shapes
                .iter()
                .any(|x| matches!(x, Shape::Text { text, .. } if text == "Δx +3.00 m"))
        );
        // The torso is centred horizontally (camera follows the root) and upright.
        let torso = sc
            .shapes
            .iter()
            .find_map(|x| match x {
                Shape::Line { points, color, .. } if *color == rgb(LIMB[0]) => Some(points.clone()),
                _ => None,
            })
            .unwrap();
        assert!((torso[0][0] - 200.0).abs() < 1e-3 && (torso[1][0] - 200.0).abs() < 1e-3);
        assert!(
            torso[0][1] < torso[1][1],
            "top of the torso is higher on screen"
        );
        // A step without qpos says so instead of drawing nonsense.
        s.qpos.truncate(6);
        let sc = build(&plan, &s, 1, 400.0, 300.0);
        assert!(sc.shapes.iter().any(|x| matches!(x, Shape::Text { .. })));
        assert!(!sc.shapes.iter().any(|x| matches!(x, Shape::Line { .. })));
    }

    #[test]
    fn grid_scene_snaps_to_cells_and_draws_walls() {
        let s = seg(2, &[&[0.0, 0.0], &[1.2, 2.9]]);
        let plan = Plan::Grid {
            row: 0,
            col: 1,
            rows: 2,
            cols: 3,
            goal: None,
            walls: vec![[0, 2], [5, 5]],
        };
        let sc = build(&plan, &s, 1, 324.0, 224.0);
        // 100 px cells, grid at (12, 12); agent in row 1, col 3→clamped to 2.
        assert_eq!(discs(&sc).last().unwrap().0, [262.0, 162.0]);
        let walls = sc
            .shapes
            .iter()
            .filter(|x| matches!(x, Shape::Rect { fill, .. } if *fill == rgb(0x475569)))
            .count();
        assert_eq!(walls, 1, "out-of-grid walls are ignored");
    }

    #[test]
    fn image_scene_keeps_the_aspect_and_empty_segments_say_so() {
        let mut s = seg(1, &[&[0.0]]);
        s.frames = Some(super::super::segment::Frames {
            height: 10,
            width: 20,
            channels: 1,
            data: vec![0; 200],
        });
        let sc = build(&Plan::Frames, &s, 0, 100.0, 100.0);
        assert!(sc.shapes.contains(&Shape::Image {
            x: 0.0,
            y: 25.0,
            w: 100.0,
            h: 50.0
        }));
        let empty = seg(1, &[]);
        let sc = build(&Plan::Frames, &empty, 0, 100.0, 100.0);
        assert!(!sc.has_image());
    }
}
