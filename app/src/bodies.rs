//! Planar articulated bodies for the skeleton renderer: the link geometry of the MuJoCo models
//! behind the D4RL locomotion datasets (gym's `hopper.xml`, `walker2d.xml`, `half_cheetah.xml`),
//! and the forward kinematics that poses them from a step's `infos/qpos`.
//!
//! A dataset names a built-in body or supplies its own [`BodySpec`] in its render hint, so any
//! planar chain of hinges can be drawn without code.

use serde::{Deserialize, Serialize};

/// A planar body: a root that slides in x and z and pitches, and a tree of rigid links hinged to
/// it. Lengths in metres, in the x–z plane (x forward, z up).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct BodySpec {
    /// qpos indices of the root's x slide, z slide and pitch hinge.
    pub root: [usize; 3],
    /// Added to `qpos[root[1]]` to get the height of the root: models without a `ref` on their
    /// z slide (half_cheetah) store the displacement from the rest height.
    #[serde(default)]
    pub z_offset: f32,
    /// `1` when the hinge axes are `0 -1 0` (positive angles turn counter-clockwise with x right
    /// and z up, as in hopper and walker2d), `-1` for `0 1 0` (half_cheetah).
    #[serde(default = "one")]
    pub angle_sign: f32,
    /// Parents before children.
    pub links: Vec<LinkSpec>,
}

fn one() -> f32 {
    1.0
}

/// One rigid link, drawn as a capsule from `from` to `to`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
pub struct LinkSpec {
    pub name: String,
    /// Index of the link this one hangs from; `None` hangs it from the root.
    #[serde(default)]
    pub parent: Option<usize>,
    /// qpos index of the hinge at `pivot`; `None` for a link fixed to its parent.
    #[serde(default)]
    pub joint: Option<usize>,
    /// Rest-pose points (every qpos angle 0), relative to the root's rest position.
    #[serde(default)]
    pub pivot: [f32; 2],
    pub from: [f32; 2],
    pub to: [f32; 2],
    /// Capsule radius.
    pub radius: f32,
    /// Colour group: 0 trunk, 1 one side's limbs, 2 the other side's.
    #[serde(default)]
    pub side: u8,
}

/// The body a render hint names: built-in by name, or given in full.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[cfg_attr(feature = "ssr", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum BodyRef {
    Named(String),
    Spec(BodySpec),
}

/// Names accepted by [`builtin`].
pub const BUILTIN: [&str; 3] = ["hopper", "walker2d", "halfcheetah"];

impl BodyRef {
    /// The spec, if a name is one of [`BUILTIN`].
    pub fn resolve(&self) -> Option<BodySpec> {
        match self {
            BodyRef::Named(n) => builtin(n),
            BodyRef::Spec(s) => Some(s.clone()),
        }
    }
}

impl BodySpec {
    /// Why the spec cannot pose a `qpos_dim`-wide state, if it cannot.
    pub fn check(&self, qpos_dim: usize) -> Result<(), String> {
        if let Some(i) = self.root.iter().find(|&&i| i >= qpos_dim) {
            return Err(format!("root index {i} is outside qpos (dim {qpos_dim})"));
        }
        if self.links.is_empty() {
            return Err("a body needs at least one link".into());
        }
        for (k, l) in self.links.iter().enumerate() {
            if l.parent.is_some_and(|p| p >= k) {
                return Err(format!("link {:?}: its parent must come before it", l.name));
            }
            if l.joint.is_some_and(|j| j >= qpos_dim) {
                return Err(format!(
                    "link {:?}: joint index is outside qpos (dim {qpos_dim})",
                    l.name
                ));
            }
            let finite = [l.pivot, l.from, l.to]
                .iter()
                .flatten()
                .chain([&l.radius])
                .all(|v| v.is_finite());
            if !finite || l.radius < 0.0 {
                return Err(format!("link {:?}: coordinates must be finite", l.name));
            }
        }
        Ok(())
    }

    /// Every link in world space for one step's qpos; `None` where qpos is short or not finite.
    pub fn pose(&self, qpos: &[f32]) -> Option<Vec<Posed>> {
        let q = |i: usize| qpos.get(i).copied().filter(|v| v.is_finite());
        let root = Rigid::translate(q(self.root[0])?, q(self.root[1])? + self.z_offset)
            .then_rotate_about([0.0, 0.0], self.angle_sign * q(self.root[2])?);
        let mut frames: Vec<Rigid> = Vec::with_capacity(self.links.len());
        let mut out = Vec::with_capacity(self.links.len());
        for l in &self.links {
            let parent = match l.parent {
                Some(p) => *frames.get(p)?,
                None => root,
            };
            let frame = match l.joint {
                Some(j) => parent.then_rotate_about(l.pivot, self.angle_sign * q(j)?),
                None => parent,
            };
            frames.push(frame);
            out.push(Posed {
                from: frame.apply(l.from),
                to: frame.apply(l.to),
                pivot: frame.apply(l.pivot),
            });
        }
        Some(out)
    }
}

/// A link placed in the world: its capsule's ends and its hinge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Posed {
    pub from: [f32; 2],
    pub to: [f32; 2],
    pub pivot: [f32; 2],
}

/// A rotation then a translation in the plane: `p ↦ R p + t`.
#[derive(Clone, Copy, Debug)]
struct Rigid {
    c: f32,
    s: f32,
    t: [f32; 2],
}

impl Rigid {
    fn translate(x: f32, z: f32) -> Self {
        Self {
            c: 1.0,
            s: 0.0,
            t: [x, z],
        }
    }

    fn apply(&self, p: [f32; 2]) -> [f32; 2] {
        [
            self.c * p[0] - self.s * p[1] + self.t[0],
            self.s * p[0] + self.c * p[1] + self.t[1],
        ]
    }

    /// `self ∘ (rotation by `angle` about `pivot`)`: the child turns about its joint in its
    /// parent's frame.
    fn then_rotate_about(&self, pivot: [f32; 2], angle: f32) -> Self {
        let (s, c) = angle.sin_cos();
        // Local rotation about the pivot: p ↦ Rθ p + (pivot − Rθ pivot).
        let local_t = [
            pivot[0] - (c * pivot[0] - s * pivot[1]),
            pivot[1] - (s * pivot[0] + c * pivot[1]),
        ];
        let moved = self.apply(local_t);
        Self {
            c: self.c * c - self.s * s,
            s: self.s * c + self.c * s,
            t: moved,
        }
    }
}

/// A link from its rest-pose `[pivot, from, to]`.
fn link(
    name: &str,
    parent: Option<usize>,
    joint: Option<usize>,
    [pivot, from, to]: [[f32; 2]; 3],
    radius: f32,
    side: u8,
) -> LinkSpec {
    LinkSpec {
        name: name.into(),
        parent,
        joint,
        pivot,
        from,
        to,
        radius,
        side,
    }
}

/// A built-in body by name (`hopper`, `walker2d`, `halfcheetah`; `half_cheetah` and
/// `cheetah` also work).
pub fn builtin(name: &str) -> Option<BodySpec> {
    match name.to_ascii_lowercase().as_str() {
        "hopper" => Some(hopper()),
        "walker2d" | "walker" => Some(walker2d()),
        "halfcheetah" | "half_cheetah" | "cheetah" => Some(halfcheetah()),
        _ => None,
    }
}

/// gym `hopper.xml`: torso at z 1.25 (the z slide has `ref="1.25"`, so qpos[1] is the height),
/// thigh 1.05→0.6, leg 0.6→0.1, foot from x −0.13 to 0.26 at z 0.1.
fn hopper() -> BodySpec {
    BodySpec {
        root: [0, 1, 2],
        z_offset: 0.0,
        angle_sign: 1.0,
        links: vec![
            link(
                "torso",
                None,
                None,
                [[0.0, 0.0], [0.0, 0.2], [0.0, -0.2]],
                0.05,
                0,
            ),
            link(
                "thigh",
                Some(0),
                Some(3),
                [[0.0, -0.2], [0.0, -0.2], [0.0, -0.65]],
                0.05,
                1,
            ),
            link(
                "leg",
                Some(1),
                Some(4),
                [[0.0, -0.65], [0.0, -0.65], [0.0, -1.15]],
                0.04,
                1,
            ),
            link(
                "foot",
                Some(2),
                Some(5),
                [[0.0, -1.15], [-0.13, -1.15], [0.26, -1.15]],
                0.06,
                1,
            ),
        ],
    }
}

/// gym `walker2d.xml`: hopper's trunk with two legs (qpos 3–5 right, 6–8 left), feet 0→0.2.
fn walker2d() -> BodySpec {
    let mut links = vec![link(
        "torso",
        None,
        None,
        [[0.0, 0.0], [0.0, 0.2], [0.0, -0.2]],
        0.05,
        0,
    )];
    for (side, first_joint) in [(1u8, 3usize), (2, 6)] {
        let base = links.len();
        let name = |n: &str| format!("{n}{}", if side == 2 { "_left" } else { "" });
        links.push(link(
            &name("thigh"),
            Some(0),
            Some(first_joint),
            [[0.0, -0.2], [0.0, -0.2], [0.0, -0.65]],
            0.05,
            side,
        ));
        links.push(link(
            &name("leg"),
            Some(base),
            Some(first_joint + 1),
            [[0.0, -0.65], [0.0, -0.65], [0.0, -1.15]],
            0.04,
            side,
        ));
        links.push(link(
            &name("foot"),
            Some(base + 1),
            Some(first_joint + 2),
            [[0.0, -1.15], [0.0, -1.15], [0.2, -1.15]],
            0.06,
            side,
        ));
    }
    BodySpec {
        root: [0, 1, 2],
        z_offset: 0.0,
        angle_sign: 1.0,
        links,
    }
}

/// gym `half_cheetah.xml`: torso 1 m long at z 0.7 (no `ref`: qpos[1] is the displacement),
/// hinge axes `0 1 0`; limb capsules placed by their body positions and `axisangle`s (endpoints
/// precomputed from the XML to two decimals, enough to draw).
fn halfcheetah() -> BodySpec {
    BodySpec {
        root: [0, 1, 2],
        z_offset: 0.7,
        angle_sign: -1.0,
        links: vec![
            link(
                "torso",
                None,
                None,
                [[0.0, 0.0], [-0.5, 0.0], [0.5, 0.0]],
                0.046,
                0,
            ),
            link(
                "head",
                None,
                None,
                [[0.0, 0.0], [0.485, 0.003], [0.715, 0.197]],
                0.046,
                0,
            ),
            link(
                "bthigh",
                None,
                Some(3),
                [[-0.5, 0.0], [-0.489, -0.015], [-0.311, -0.245]],
                0.046,
                1,
            ),
            link(
                "bshin",
                Some(2),
                Some(4),
                [[-0.34, -0.25], [-0.346, -0.254], [-0.614, -0.387]],
                0.046,
                1,
            ),
            link(
                "bfoot",
                Some(3),
                Some(5),
                [[-0.62, -0.39], [-0.615, -0.396], [-0.565, -0.578]],
                0.046,
                1,
            ),
            link(
                "fthigh",
                None,
                Some(6),
                [[0.5, 0.0], [0.496, -0.005], [0.364, -0.235]],
                0.046,
                2,
            ),
            link(
                "fshin",
                Some(5),
                Some(7),
                [[0.36, -0.24], [0.365, -0.243], [0.485, -0.418]],
                0.046,
                2,
            ),
            link(
                "ffoot",
                Some(6),
                Some(8),
                [[0.49, -0.42], [0.496, -0.432], [0.575, -0.548]],
                0.046,
                2,
            ),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f32; 2], b: [f32; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4
    }

    #[test]
    fn hopper_rest_pose_matches_the_xml() {
        let b = builtin("hopper").unwrap();
        b.check(6).unwrap();
        let p = b.pose(&[0.0, 1.25, 0.0, 0.0, 0.0, 0.0]).unwrap();
        assert!(close(p[0].from, [0.0, 1.45]) && close(p[0].to, [0.0, 1.05]));
        assert!(close(p[2].to, [0.0, 0.1]), "{:?}", p[2]);
        assert!(close(p[3].from, [-0.13, 0.1]) && close(p[3].to, [0.26, 0.1]));
    }

    #[test]
    fn a_joint_turns_its_subtree_about_its_pivot() {
        let b = builtin("hopper").unwrap();
        // Thigh +90° about axis 0 −1 0 is counter-clockwise: "down" turns into "forward" (+x).
        let p = b
            .pose(&[2.0, 1.25, 0.0, std::f32::consts::FRAC_PI_2, 0.0, 0.0])
            .unwrap();
        // Hip stays at (2, 1.05); thigh end 0.45 along +x from the hip.
        assert!(close(p[1].from, [2.0, 1.05]) && close(p[1].pivot, [2.0, 1.05]));
        assert!(close(p[1].to, [2.45, 1.05]), "{:?}", p[1]);
        // The leg and foot move with it (rigidly), so the leg ends 0.95 from the hip.
        assert!(close(p[2].to, [2.95, 1.05]), "{:?}", p[2]);
        // The torso does not.
        assert!(close(p[0].from, [2.0, 1.45]));
    }

    #[test]
    fn root_pitch_turns_everything_and_cheetah_turns_the_other_way() {
        let h = builtin("hopper").unwrap();
        let p = h
            .pose(&[0.0, 1.25, std::f32::consts::FRAC_PI_2, 0.0, 0.0, 0.0])
            .unwrap();
        // CCW 90°: the torso top (0, +0.2) goes to (−0.2, 0).
        assert!(close(p[0].from, [-0.2, 1.25]), "{:?}", p[0]);
        let c = builtin("halfcheetah").unwrap();
        c.check(9).unwrap();
        let mut q = [0.0f32; 9];
        q[2] = std::f32::consts::FRAC_PI_2;
        let p = c.pose(&q).unwrap();
        // CW 90° with axis 0 1 0: the nose end (0.5, 0) goes down to (0, −0.5) around z 0.7.
        assert!(close(p[0].to, [0.0, 0.2]), "{:?}", p[0]);
    }

    #[test]
    fn bad_specs_and_short_qpos_are_refused() {
        let w = builtin("walker2d").unwrap();
        w.check(9).unwrap();
        assert!(w.check(8).is_err());
        assert!(w.pose(&[0.0; 8]).is_none());
        assert!(w.pose(&[f32::NAN; 9]).is_none());
        let mut bad = w.clone();
        bad.links[1].parent = Some(3);
        assert!(bad.check(9).is_err());
        assert!(builtin("ant").is_none());
        let r: BodyRef = serde_json::from_str("\"hopper\"").unwrap();
        assert_eq!(r.resolve(), builtin("hopper"));
        let r: BodyRef = serde_json::from_str(&serde_json::to_string(&w).unwrap()).unwrap();
        assert_eq!(r, BodyRef::Spec(w));
    }
}
