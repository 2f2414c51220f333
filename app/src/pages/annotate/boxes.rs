//! Box geometry of the visual task, in pixels of the original frame: drawing, hit-testing the
//! handles, moving and resizing within the image. Pure, so it is tested natively.

use serde_json::{Value, json};

/// A box on frame `t` of the segment, `[x0, x1) × [y0, y1)` in image pixels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImgBox {
    pub t: usize,
    pub class: String,
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
    /// Supplied with the dataset rather than drawn by the annotator.
    pub proposal: bool,
    /// A proposal the annotator deselected: shown faded, not submitted.
    pub off: bool,
}

/// The dataset's proposals for a segment as boxes, all selected. A proposal's class is kept when
/// the project has it, else `fallback` (the class new boxes get) applies.
pub fn from_proposals(
    proposals: &[(usize, Vec<crate::wire::ProposalBox>)],
    classes: &[String],
    fallback: &str,
) -> Vec<ImgBox> {
    proposals
        .iter()
        .flat_map(|(t, boxes)| {
            boxes.iter().map(move |p| {
                let [x0, y0, x1, y1] = p.bbox.map(f64::from);
                ImgBox {
                    t: *t,
                    class: p
                        .class
                        .clone()
                        .filter(|c| classes.contains(c))
                        .unwrap_or_else(|| fallback.to_string()),
                    x0,
                    y0,
                    x1,
                    y1,
                    proposal: true,
                    off: false,
                }
            })
        })
        .collect()
}

/// What is submitted: every box but the deselected proposals.
pub fn submitted(boxes: &[ImgBox]) -> Vec<ImgBox> {
    boxes.iter().filter(|b| !b.off).cloned().collect()
}

impl ImgBox {
    pub fn to_json(&self) -> Value {
        let r = |v: f64| (v * 100.0).round() / 100.0;
        json!({"t": self.t, "class": self.class, "box": [r(self.x0), r(self.y0), r(self.x1), r(self.y1)]})
    }

    fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }
}

/// What a pointer press on the box layer grabs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grab {
    Move,
    /// A corner: (left edge?, top edge?).
    Corner(bool, bool),
}

/// The smallest box, in image pixels, a drag draws (shorter drags are clicks).
pub const MIN_SIZE: f64 = 1.0;

/// Image pixel under a point of the layer: `fit = (x, y, w, h)` is where the image is drawn
/// (layer pixels), `(iw, ih)` its size; clamped to the image.
pub fn to_image(px: f64, py: f64, fit: (f64, f64, f64, f64), iw: f64, ih: f64) -> (f64, f64) {
    let (x, y, w, h) = fit;
    let ix = if w > 0.0 { (px - x) / w * iw } else { 0.0 };
    let iy = if h > 0.0 { (py - y) / h * ih } else { 0.0 };
    (ix.clamp(0.0, iw), iy.clamp(0.0, ih))
}

/// The box spanned by two corners, or `None` when it is too small to be meant.
pub fn span(a: (f64, f64), b: (f64, f64)) -> Option<[f64; 4]> {
    let (x0, x1) = (a.0.min(b.0), a.0.max(b.0));
    let (y0, y1) = (a.1.min(b.1), a.1.max(b.1));
    (x1 - x0 >= MIN_SIZE && y1 - y0 >= MIN_SIZE).then_some([x0, y0, x1, y1])
}

/// The topmost (last drawn) box of frame `t` under `(x, y)` and what is grabbed: a corner when
/// within `tol` image pixels of it, else the body.
pub fn hit(boxes: &[ImgBox], t: usize, x: f64, y: f64, tol: f64) -> Option<(usize, Grab)> {
    for (i, b) in boxes.iter().enumerate().rev() {
        if b.t != t {
            continue;
        }
        for (cx, cy, left, top) in [
            (b.x0, b.y0, true, true),
            (b.x1, b.y0, false, true),
            (b.x0, b.y1, true, false),
            (b.x1, b.y1, false, false),
        ] {
            if (x - cx).abs() <= tol && (y - cy).abs() <= tol {
                return Some((i, Grab::Corner(left, top)));
            }
        }
        if b.contains(x, y) {
            return Some((i, Grab::Move));
        }
    }
    None
}

/// `start` moved or resized by `(dx, dy)` image pixels, kept inside the `iw × ih` image and
/// at least [`MIN_SIZE`] wide and high.
pub fn drag(start: &ImgBox, grab: Grab, dx: f64, dy: f64, iw: f64, ih: f64) -> ImgBox {
    let mut b = start.clone();
    match grab {
        Grab::Move => {
            let (w, h) = (b.x1 - b.x0, b.y1 - b.y0);
            b.x0 = (start.x0 + dx).clamp(0.0, iw - w);
            b.y0 = (start.y0 + dy).clamp(0.0, ih - h);
            b.x1 = b.x0 + w;
            b.y1 = b.y0 + h;
        }
        Grab::Corner(left, top) => {
            if left {
                b.x0 = (start.x0 + dx).clamp(0.0, start.x1 - MIN_SIZE);
            } else {
                b.x1 = (start.x1 + dx).clamp(start.x0 + MIN_SIZE, iw);
            }
            if top {
                b.y0 = (start.y0 + dy).clamp(0.0, start.y1 - MIN_SIZE);
            } else {
                b.y1 = (start.y1 + dy).clamp(start.y0 + MIN_SIZE, ih);
            }
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bx(x0: f64, y0: f64, x1: f64, y1: f64) -> ImgBox {
        ImgBox {
            t: 2,
            class: "agent".into(),
            x0,
            y0,
            x1,
            y1,
            ..Default::default()
        }
    }

    #[test]
    fn proposals_become_selected_boxes_with_known_classes() {
        use crate::wire::ProposalBox;
        let p = |class: Option<&str>| ProposalBox {
            bbox: [1.0, 2.0, 3.0, 4.0],
            class: class.map(String::from),
            score: Some(0.5),
        };
        let classes = vec!["agent".to_string(), "goal".to_string()];
        let mut boxes = from_proposals(
            &[
                (3, vec![p(Some("goal")), p(Some("tree"))]),
                (5, vec![p(None)]),
            ],
            &classes,
            "agent",
        );
        assert_eq!(boxes.len(), 3);
        assert!(boxes.iter().all(|b| b.proposal && !b.off));
        assert_eq!(
            boxes
                .iter()
                .map(|b| (b.t, b.class.as_str()))
                .collect::<Vec<_>>(),
            vec![(3, "goal"), (3, "agent"), (5, "agent")]
        );
        assert_eq!((boxes[0].x0, boxes[0].y1), (1.0, 4.0));
        boxes[1].off = true;
        let kept = submitted(&boxes);
        assert_eq!(kept.len(), 2);
        assert!(kept.iter().all(|b| !b.off));
    }
    #[test]
    fn layer_points_map_to_image_pixels() {
        // A 16×12 image drawn at (40, 0) scaled ×20 (320×240).
        let fit = (40.0, 0.0, 320.0, 240.0);
        assert_eq!(to_image(40.0, 0.0, fit, 16.0, 12.0), (0.0, 0.0));
        assert_eq!(to_image(200.0, 120.0, fit, 16.0, 12.0), (8.0, 6.0));
        assert_eq!(
            to_image(0.0, 500.0, fit, 16.0, 12.0),
            (0.0, 12.0),
            "clamped"
        );
    }

    #[test]
    fn spans_hits_and_drags() {
        assert_eq!(span((5.0, 6.0), (2.0, 1.0)), Some([2.0, 1.0, 5.0, 6.0]));
        assert_eq!(span((5.0, 6.0), (5.5, 9.0)), None, "too thin");
        let boxes = vec![bx(2.0, 2.0, 8.0, 6.0), bx(6.0, 4.0, 10.0, 9.0)];
        assert_eq!(
            hit(&boxes, 2, 7.0, 5.0, 0.5),
            Some((1, Grab::Move)),
            "topmost first"
        );
        assert_eq!(hit(&boxes, 2, 3.0, 3.0, 0.5), Some((0, Grab::Move)));
        assert_eq!(
            hit(&boxes, 2, 2.2, 1.9, 0.5),
            Some((0, Grab::Corner(true, true)))
        );
        assert_eq!(
            hit(&boxes, 2, 10.3, 9.2, 0.5),
            Some((1, Grab::Corner(false, false)))
        );
        assert_eq!(hit(&boxes, 3, 3.0, 3.0, 0.5), None, "other frame");
        assert_eq!(hit(&boxes, 2, 12.0, 1.0, 0.5), None);
        let moved = drag(&boxes[0], Grab::Move, 20.0, -1.0, 16.0, 12.0);
        assert_eq!(
            (moved.x0, moved.y0, moved.x1, moved.y1),
            (10.0, 1.0, 16.0, 5.0),
            "kept inside"
        );
        let grown = drag(&boxes[0], Grab::Corner(false, false), 3.0, 2.0, 16.0, 12.0);
        assert_eq!((grown.x1, grown.y1), (11.0, 8.0));
        let squashed = drag(&boxes[0], Grab::Corner(true, true), 10.0, 0.0, 16.0, 12.0);
        assert_eq!(squashed.x0, 7.0, "never narrower than MIN_SIZE");
        assert_eq!(
            boxes[0].to_json().to_string(),
            r#"{"box":[2.0,2.0,8.0,6.0],"class":"agent","t":2}"#
        );
    }
}
