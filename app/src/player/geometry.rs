//! What to draw and where, independent of the drawing API: the plan chosen from a render hint
//! and the data, and the mappings from data space to canvas pixels. Kept free of web-sys so it is
//! unit-tested natively and a GPU renderer can reuse it.

use super::segment::DecodedSegment;
use crate::bodies::BodySpec;
use crate::wire::RenderHint;

/// Most line-plot dims drawn at once; beyond that the plot is unreadable.
pub const MAX_SERIES: usize = 8;
/// Dims plotted when the hint names none that exist.
const DEFAULT_SERIES: usize = 4;

/// How both players of a query draw: shared, so the two sides use the same scales.
#[derive(Clone, Debug, PartialEq)]
pub enum Plan {
    Point2d {
        x: usize,
        y: usize,
        goal: Option<[usize; 2]>,
        /// `[xmin, ymin, xmax, ymax]`, always non-empty.
        bounds: [f32; 4],
    },
    Series {
        dims: Vec<usize>,
        /// `(min, max)` over all segments, with `min < max`.
        range: (f32, f32),
        /// Steps of the longest segment: the time axis of every plot, so equal steps line up
        /// and a shorter segment visibly ends early.
        steps: usize,
    },
    Frames,
    Skeleton {
        body: BodySpec,
        /// `(zmin, zmax)` in metres that every pose of every segment fits in, ground included:
        /// one vertical scale for both players.
        height: (f32, f32),
    },
    Grid {
        row: usize,
        col: usize,
        rows: u32,
        cols: u32,
        goal: Option<[usize; 2]>,
        walls: Vec<[u32; 2]>,
    },
}

/// Chooses the plan for a query's segments, falling back to a line plot when the hint does not
/// fit the data (dims out of range, frames missing).
pub fn plan(hint: &RenderHint, segments: &[DecodedSegment]) -> Plan {
    let obs_dim = segments.iter().map(|s| s.obs_dim).min().unwrap_or(0);
    match hint {
        RenderHint::Point2d { x, y, goal, bounds } if *x < obs_dim && *y < obs_dim => {
            let goal = goal.filter(|[gx, gy]| *gx < obs_dim && *gy < obs_dim);
            let mut extent = Extent2::default();
            for s in segments {
                for t in 0..s.length {
                    extent.add(s.obs(t, *x), s.obs(t, *y));
                    if let Some([gx, gy]) = goal {
                        extent.add(s.obs(t, gx), s.obs(t, gy));
                    }
                }
            }
            Plan::Point2d {
                x: *x,
                y: *y,
                goal,
                bounds: extent.union_bounds(*bounds),
            }
        }
        RenderHint::Frames
            if !segments.is_empty() && segments.iter().all(|s| s.frames.is_some()) =>
        {
            Plan::Frames
        }
        RenderHint::Skeleton { body } => match body.resolve() {
            Some(body)
                if !segments.is_empty()
                    && segments.iter().all(|s| body.check(s.qpos_dim).is_ok()) =>
            {
                let height = skeleton_height(&body, segments);
                Plan::Skeleton { body, height }
            }
            _ => series(segments, Vec::new(), obs_dim),
        },
        RenderHint::Grid {
            row,
            col,
            rows,
            cols,
            goal,
            walls,
        } if *row < obs_dim && *col < obs_dim && *rows > 0 && *cols > 0 => Plan::Grid {
            row: *row,
            col: *col,
            rows: *rows,
            cols: *cols,
            goal: goal.filter(|[a, b]| *a < obs_dim && *b < obs_dim),
            walls: walls.clone(),
        },
        RenderHint::TimeSeries { dims } => series(
            segments,
            dims.iter().copied().filter(|d| *d < obs_dim).collect(),
            obs_dim,
        ),
        _ => series(segments, Vec::new(), obs_dim),
    }
}

/// The vertical extent of every pose, padded, with the ground (z = 0) always in view.
fn skeleton_height(body: &BodySpec, segments: &[DecodedSegment]) -> (f32, f32) {
    let (mut lo, mut hi) = (0.0f32, 0.5f32);
    for s in segments {
        for t in 0..s.length {
            let Some(links) = s.qpos_row(t).and_then(|q| body.pose(q)) else {
                continue;
            };
            for (l, spec) in links.iter().zip(&body.links) {
                for p in [l.from, l.to] {
                    lo = lo.min(p[1] - spec.radius);
                    hi = hi.max(p[1] + spec.radius);
                }
            }
        }
    }
    let pad = (hi - lo) * 0.06;
    (lo - pad, hi + pad)
}

fn series(segments: &[DecodedSegment], mut dims: Vec<usize>, obs_dim: usize) -> Plan {
    if dims.is_empty() {
        dims = (0..obs_dim.min(DEFAULT_SERIES)).collect();
    }
    dims.truncate(MAX_SERIES);
    let chosen = &dims;
    let range = padded_range(segments.iter().flat_map(|s| {
        (0..s.length).flat_map(move |t| chosen.iter().filter_map(move |&d| s.obs(t, d)))
    }));
    let steps = segments.iter().map(|s| s.length).max().unwrap_or(0);
    Plan::Series { dims, range, steps }
}

/// `(min, max)` of the finite values with 5 % margin; `(-1, 1)` around a constant or empty input.
pub fn padded_range(values: impl Iterator<Item = f32>) -> (f32, f32) {
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return (-1.0, 1.0);
    }
    if hi - lo < 1e-6 {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = (hi - lo) * 0.05;
    (lo - pad, hi + pad)
}

/// Running bounding box of finite points.
#[derive(Default)]
struct Extent2 {
    b: Option<[f32; 4]>,
}

impl Extent2 {
    fn add(&mut self, x: Option<f32>, y: Option<f32>) {
        let (Some(x), Some(y)) = (x, y) else { return };
        if !x.is_finite() || !y.is_finite() {
            return;
        }
        self.b = Some(match self.b {
            None => [x, y, x, y],
            Some([a, b, c, d]) => [a.min(x), b.min(y), c.max(x), d.max(y)],
        });
    }

    /// The hinted arena grown to hold the data (an agent outside the arena must stay visible),
    /// or the data's box when the hint is unusable.
    fn union_bounds(&self, hint: [f32; 4]) -> [f32; 4] {
        let hint_ok = hint.iter().all(|v| v.is_finite()) && hint[0] < hint[2] && hint[1] < hint[3];
        match (hint_ok, self.b) {
            (true, None) => hint,
            (true, Some(d)) => [
                hint[0].min(d[0]),
                hint[1].min(d[1]),
                hint[2].max(d[2]),
                hint[3].max(d[3]),
            ],
            (false, Some(d)) => {
                let (x0, x1) = padded_range([d[0], d[2]].into_iter());
                let (y0, y1) = padded_range([d[1], d[3]].into_iter());
                [x0, y0, x1, y1]
            }
            (false, None) => [-1.0, -1.0, 1.0, 1.0],
        }
    }
}

/// Maps arena coordinates (y up) into a canvas box (y down), keeping the aspect ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    pub scale: f64,
    pub left: f64,
    pub top: f64,
    pub xmin: f64,
    pub ymax: f64,
}

impl Fit {
    /// Fits `bounds` into a `width × height` canvas with `pad` pixels of margin on every side.
    pub fn new(bounds: [f32; 4], width: f64, height: f64, pad: f64) -> Self {
        let [xmin, ymin, xmax, ymax] = bounds.map(f64::from);
        let (bw, bh) = ((xmax - xmin).max(1e-9), (ymax - ymin).max(1e-9));
        let (aw, ah) = ((width - 2.0 * pad).max(1.0), (height - 2.0 * pad).max(1.0));
        let scale = (aw / bw).min(ah / bh);
        Self {
            scale,
            left: (width - bw * scale) / 2.0,
            top: (height - bh * scale) / 2.0,
            xmin,
            ymax,
        }
    }

    pub fn point(&self, x: f32, y: f32) -> (f64, f64) {
        (
            self.left + (f64::from(x) - self.xmin) * self.scale,
            self.top + (self.ymax - f64::from(y)) * self.scale,
        )
    }

    /// The arena's rectangle on the canvas: `(x, y, w, h)`.
    pub fn rect(&self, bounds: [f32; 4]) -> (f64, f64, f64, f64) {
        let (x0, y0) = self.point(bounds[0], bounds[3]);
        let (x1, y1) = self.point(bounds[2], bounds[1]);
        (x0, y0, x1 - x0, y1 - y0)
    }
}

/// Linear map of `v` from `from` to `to`.
pub fn map_range(v: f64, from: (f64, f64), to: (f64, f64)) -> f64 {
    let span = from.1 - from.0;
    if span.abs() < f64::EPSILON {
        return (to.0 + to.1) / 2.0;
    }
    to.0 + (v - from.0) / span * (to.1 - to.0)
}

/// Largest rectangle of the source's aspect ratio centred in the destination: `(x, y, w, h)`.
pub fn fit_rect(src_w: f64, src_h: f64, dst_w: f64, dst_h: f64) -> (f64, f64, f64, f64) {
    if src_w <= 0.0 || src_h <= 0.0 {
        return (0.0, 0.0, dst_w, dst_h);
    }
    let scale = (dst_w / src_w).min(dst_h / src_h);
    let (w, h) = (src_w * scale, src_h * scale);
    ((dst_w - w) / 2.0, (dst_h - h) / 2.0, w, h)
}

/// One frame's pixels as RGBA, the layout `ImageData` wants. Gray is replicated; RGB gets opaque
/// alpha; RGBA is copied.
pub fn to_rgba(pixels: &[u8], channels: usize) -> Vec<u8> {
    match channels {
        1 => pixels.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        3 => pixels
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        _ => pixels.to_vec(),
    }
}

/// Opacity of the trail segment ending at step `t` when the agent is at `current`: recent steps
/// are solid, old ones fade to a faint line but never vanish, so the whole path stays readable.
pub fn trail_alpha(t: usize, current: usize, length: usize) -> f64 {
    if current == 0 || length == 0 {
        return 1.0;
    }
    let age = current.saturating_sub(t) as f64 / length.max(1) as f64;
    (1.0 - age * 1.6).clamp(0.15, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn point_plan_uses_hint_and_grows_to_data() {
        let s = [seg(2, &[&[0.0, 0.0], &[2.0, 0.5]])];
        let hint = RenderHint::Point2d {
            x: 0,
            y: 1,
            goal: None,
            bounds: [-1.0, -1.0, 1.0, 1.0],
        };
        assert_eq!(
            plan(&hint, &s),
            Plan::Point2d {
                x: 0,
                y: 1,
                goal: None,
                bounds: [-1.0, -1.0, 2.0, 1.0]
            }
        );
    }

    #[test]
    fn point_plan_drops_bad_goal_and_falls_back_on_bad_dims() {
        let s = [seg(2, &[&[0.0, 0.0]])];
        let hint = RenderHint::Point2d {
            x: 0,
            y: 1,
            goal: Some([2, 3]),
            bounds: [0.0, 0.0, 1.0, 1.0],
        };
        assert!(matches!(plan(&hint, &s), Plan::Point2d { goal: None, .. }));
        let hint = RenderHint::Point2d {
            x: 0,
            y: 5,
            goal: None,
            bounds: [0.0, 0.0, 1.0, 1.0],
        };
        assert!(matches!(plan(&hint, &s), Plan::Series { .. }));
    }

    #[test]
    fn series_plan_filters_dims_and_shares_range() {
        let a = seg(3, &[&[0.0, 5.0, 100.0], &[1.0, 6.0, 100.0]]);
        let b = seg(3, &[&[-1.0, 9.0, 100.0]]);
        let hint = RenderHint::TimeSeries {
            dims: vec![0, 1, 7],
        };
        match plan(&hint, &[a, b]) {
            Plan::Series { dims, range, steps } => {
                assert_eq!(steps, 2);
                assert_eq!(dims, vec![0, 1]);
                assert!(range.0 < -1.0 && range.0 > -2.0, "{range:?}");
                assert!(range.1 > 9.0 && range.1 < 10.0, "{range:?}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn frames_without_frames_fall_back_to_default_series() {
        let s = [seg(6, &[&[0.0; 6]])];
        assert!(
            matches!(plan(&RenderHint::Frames, &s), Plan::Series { ref dims, .. } if *dims == vec![0, 1, 2, 3])
        );
    }

    #[test]
    fn skeleton_plan_needs_qpos_that_fits_the_body() {
        let mut s = seg(1, &[&[0.0], &[0.0]]);
        let hint = RenderHint::Skeleton {
            body: crate::bodies::BodyRef::Named("hopper".into()),
        };
        assert!(matches!(
            plan(&hint, std::slice::from_ref(&s)),
            Plan::Series { .. }
        ));
        s.qpos_dim = 6;
        s.qpos = vec![0.0, 1.25, 0.0, 0.0, 0.0, 0.0, 0.5, 1.5, 0.0, 0.0, 0.0, 0.0];
        match plan(&hint, &[s]) {
            Plan::Skeleton { height, .. } => {
                // Ground (and the foot's radius under it) to the torso top at 1.5 + 0.2 + r.
                assert!(
                    height.0 < 0.0 && height.1 > 1.75 && height.1 < 1.9,
                    "{height:?}"
                );
            }
            other => panic!("{other:?}"),
        }
        let unknown = RenderHint::Skeleton {
            body: crate::bodies::BodyRef::Named("ant".into()),
        };
        assert!(matches!(
            plan(&unknown, &[seg(1, &[&[0.0]])]),
            Plan::Series { .. }
        ));
    }

    #[test]
    fn grid_plan_checks_dims() {
        let s = [seg(2, &[&[0.0, 1.0]])];
        let hint = |row| RenderHint::Grid {
            row,
            col: 1,
            rows: 4,
            cols: 4,
            goal: Some([0, 9]),
            walls: vec![],
        };
        assert!(matches!(plan(&hint(0), &s), Plan::Grid { goal: None, .. }));
        assert!(matches!(plan(&hint(2), &s), Plan::Series { .. }));
    }

    #[test]
    fn ranges_are_never_empty() {
        assert_eq!(padded_range([3.0, 3.0].into_iter()), (2.0, 4.0));
        assert_eq!(padded_range(std::iter::empty()), (-1.0, 1.0));
        assert_eq!(padded_range([f32::NAN].into_iter()), (-1.0, 1.0));
    }

    #[test]
    fn fit_flips_y_and_keeps_aspect() {
        let f = Fit::new([0.0, 0.0, 2.0, 1.0], 220.0, 120.0, 10.0);
        assert_eq!(f.point(0.0, 1.0), (10.0, 10.0));
        assert_eq!(f.point(2.0, 0.0), (210.0, 110.0));
        let f = Fit::new([0.0, 0.0, 1.0, 1.0], 300.0, 100.0, 0.0);
        assert_eq!(f.point(0.0, 0.0), (100.0, 100.0));
        assert_eq!(f.rect([0.0, 0.0, 1.0, 1.0]), (100.0, 0.0, 100.0, 100.0));
    }

    #[test]
    fn rgba_conversion() {
        assert_eq!(to_rgba(&[7], 1), vec![7, 7, 7, 255]);
        assert_eq!(
            to_rgba(&[1, 2, 3, 4, 5, 6], 3),
            vec![1, 2, 3, 255, 4, 5, 6, 255]
        );
    }

    #[test]
    fn image_fit_centres() {
        assert_eq!(
            fit_rect(10.0, 10.0, 200.0, 100.0),
            (50.0, 0.0, 100.0, 100.0)
        );
    }

    #[test]
    fn trail_fades_but_stays_visible() {
        assert_eq!(trail_alpha(10, 10, 50), 1.0);
        assert!(trail_alpha(0, 49, 50) >= 0.15);
        assert!(trail_alpha(5, 10, 50) < 1.0);
    }
}
