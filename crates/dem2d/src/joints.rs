//! Joints and joint-side checking (the improved shear box genesis study, section 3.1, after
//! Mehranpour & Kulatilake 2017; docs/models/smooth_joint.md, docs/references.md).
//!
//! A joint is a polyline across the specimen with a smooth-joint law. When it is added, every
//! particle records its side of it (one bit per joint in a u32 per particle, so up to
//! [`MAX_JOINTS`] joints); particles added later record theirs when they are added. From then
//! on, any particle-particle contact that forms between particles whose recorded sides differ
//! gets the joint's law, whatever the group table says, oriented by the joint segment nearest the
//! contact point; where several joints separate the pair, the lowest-numbered one is used. The
//! recorded side never changes, so a particle that is pushed across the joint still meets the
//! other side through smooth joints: this is what stops interlocking.
//!
//! Sides. Walking the polyline from its first point to its last, side 2 (bit set) is on the
//! left and side 1 (bit clear) on the right: for a profile y(x) given with increasing x, side 2
//! is above. The joint normal n_j of a segment is its unit left normal, so it points into side 2.
//! A point's side is decided at its nearest point q on the polyline: inside a segment, by the
//! sign of (p - q) . n_segment; at an interior vertex, by the sign of (p - q) . (n_before +
//! n_after) (the angle-weighted pseudo-normal, which is right on both the convex and the concave
//! side of a corner); at either end of the polyline, by the end segment's normal. A point exactly
//! on the polyline (or on the extension of an end segment) is on side 1. Ties between segments
//! go to the lower-numbered one.
//!
//! Sections. A smooth joint's section is 2 lambda min(r1, r2) (PFC), so the sections of the
//! contacts across a joint add up to whatever the packing makes of them: 1.23-1.27 times the
//! joint's length for a cut random packing (a surface disc touches across more than once per
//! diameter), and then a set stiffness per area kn is not the joint's stiffness per length.
//! [`World::normalize_joint_sections`] scales every section of a joint by one factor, chosen so
//! that the contacts carrying load at that moment add up to the joint's length (the polyline's
//! arc length); contacts that form across it later get the same factor. One factor rather than
//! a tributary length per contact: each contact's section keeps PFC's proportionality to its
//! discs' size, a section is fixed for the contact's life (the energy books hold, and no force
//! jumps when a neighbour forms or goes, as it would if tributaries were shared out again), and
//! the joint's sum is exact at the reference state either way.
//!
//! Existing contacts across a new joint are re-made as smooth joints when it is added (the "cut"
//! method; a bond across the cut is removed without a crack record). Joint-side checking can be
//! switched off (`set_joint_side_checking(false)`): contacts formed from then on get their law from
//! the group table alone, as if the joint were only a cut made once.

use serde::{Deserialize, Serialize};

use crate::contact::{ContactLaw, ContactState, Law, Pair};
use crate::error::{Error, Result};
use crate::particles::Particles;
use crate::world::World;

/// Joints are recorded as bits of a u32 per particle.
pub const MAX_JOINTS: usize = 32;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    pub points: Vec<[f64; 2]>,
    /// Index of its smooth-joint law.
    pub law: u16,
    /// Factor on the law's section 2 lambda min(r1, r2) of every contact across this joint (1,
    /// PFC's, until [`World::normalize_joint_sections`] sets it; see the module header).
    #[serde(default = "unit_scale")]
    pub section_scale: f64,
}

fn unit_scale() -> f64 {
    1.0
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joints {
    pub list: Vec<Joint>,
    /// Per particle: bit j is set when the particle was on side 2 of joint j when recorded.
    pub sides: Vec<u32>,
    /// Joint-side checking (on by default).
    pub checking: bool,
}

impl Default for Joints {
    fn default() -> Self {
        Joints {
            list: Vec::new(),
            sides: Vec::new(),
            checking: true,
        }
    }
}

#[inline]
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline]
fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// Unit left normal of segment i.
#[inline]
fn left_normal(pts: &[[f64; 2]], i: usize) -> [f64; 2] {
    let e = sub(pts[i + 1], pts[i]);
    let l = (e[0] * e[0] + e[1] * e[1]).sqrt();
    [-e[1] / l, e[0] / l]
}

/// Nearest segment to `p` and the parameter t in [0, 1] of the nearest point on it.
fn nearest(pts: &[[f64; 2]], p: [f64; 2]) -> (usize, f64) {
    let mut best = (0, 0.0, f64::INFINITY);
    for i in 0..pts.len() - 1 {
        let e = sub(pts[i + 1], pts[i]);
        let w = sub(p, pts[i]);
        let t = ((w[0] * e[0] + w[1] * e[1]) / (e[0] * e[0] + e[1] * e[1])).clamp(0.0, 1.0);
        let d = [w[0] - t * e[0], w[1] - t * e[1]];
        let d2 = d[0] * d[0] + d[1] * d[1];
        if d2 < best.2 {
            best = (i, t, d2);
        }
    }
    (best.0, best.1)
}

/// Whether `p` lies on side 2 (left) of the polyline; see the module header for the rule.
pub fn side_of(pts: &[[f64; 2]], p: [f64; 2]) -> bool {
    let (i, t) = nearest(pts, p);
    let last = pts.len() - 2;
    let n = if t <= 0.0 && i > 0 {
        let (a, b) = (left_normal(pts, i - 1), left_normal(pts, i));
        [a[0] + b[0], a[1] + b[1]]
    } else if t >= 1.0 && i < last {
        let (a, b) = (left_normal(pts, i), left_normal(pts, i + 1));
        [a[0] + b[0], a[1] + b[1]]
    } else {
        left_normal(pts, i)
    };
    let e = sub(pts[i + 1], pts[i]);
    let q = [pts[i][0] + t * e[0], pts[i][1] + t * e[1]];
    let w = sub(p, q);
    w[0] * n[0] + w[1] * n[1] > 0.0
}

/// Unit normal (into side 2) of the segment nearest `p`.
pub fn normal_at(pts: &[[f64; 2]], p: [f64; 2]) -> [f64; 2] {
    left_normal(pts, nearest(pts, p).0)
}

/// Whether closed segments p1-p2 and q1-q2 share a point.
fn segments_meet(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let (d1, d2) = (
        cross(sub(p2, p1), sub(q1, p1)),
        cross(sub(p2, p1), sub(q2, p1)),
    );
    let (d3, d4) = (
        cross(sub(q2, q1), sub(p1, q1)),
        cross(sub(q2, q1), sub(p2, q1)),
    );
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // Touching or collinear overlap: an endpoint lies on the other segment.
    let on = |a: [f64; 2], b: [f64; 2], c: [f64; 2], d: f64| {
        d == 0.0
            && c[0] >= a[0].min(b[0])
            && c[0] <= a[0].max(b[0])
            && c[1] >= a[1].min(b[1])
            && c[1] <= a[1].max(b[1])
    };
    on(p1, p2, q1, d1) || on(p1, p2, q2, d2) || on(q1, q2, p1, d3) || on(q1, q2, p2, d4)
}

/// Check a joint polyline: at least 2 finite points, no zero-length segment, no self-intersection.
pub fn validate_polyline(pts: &[[f64; 2]]) -> Result<()> {
    let field = "joint polyline";
    if pts.len() < 2 {
        return Err(Error::invalid(
            field,
            format!("needs at least 2 points, got {}", pts.len()),
        ));
    }
    for (i, p) in pts.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                format!("({}, {}) is not a finite point", p[0], p[1]),
            ));
        }
    }
    let s = pts.len() - 1;
    for i in 0..s {
        if pts[i] == pts[i + 1] {
            return Err(Error::invalid(
                field,
                format!("segment {i} (points {i} and {}) has zero length", i + 1),
            ));
        }
    }
    for i in 0..s {
        let ei = sub(pts[i + 1], pts[i]);
        if i + 1 < s {
            // Neighbours share a point by construction; they must not fold back onto each other.
            let ej = sub(pts[i + 2], pts[i + 1]);
            if cross(ei, ej) == 0.0 && ei[0] * ej[0] + ei[1] * ej[1] < 0.0 {
                return Err(Error::invalid(
                    field,
                    format!("segment {} doubles back over segment {i}", i + 1),
                ));
            }
        }
        for j in i + 2..s {
            if segments_meet(pts[i], pts[i + 1], pts[j], pts[j + 1]) {
                return Err(Error::invalid(
                    field,
                    format!("segments {i} and {j} intersect: a joint must not cross itself"),
                ));
            }
        }
    }
    Ok(())
}

/// The contact point of a pair, as the force pass and the crack log place it: on the line of
/// centres, halfway into the overlap.
pub(crate) fn contact_point(p: &Particles, a: usize, b: usize) -> [f64; 2] {
    let (dx, dy) = (p.x[b] - p.x[a], p.y[b] - p.y[a]);
    let d = (dx * dx + dy * dy).sqrt().max(f64::MIN_POSITIVE);
    let la = p.r[a] - 0.5 * (p.r[a] + p.r[b] - d);
    [p.x[a] + la * dx / d, p.y[a] + la * dy / d]
}

impl Joints {
    /// Record the sides of newly added particles for every joint.
    pub(crate) fn push_particles(&mut self, x: &[f64], y: &[f64]) {
        for (&xi, &yi) in x.iter().zip(y) {
            let mut bits = 0u32;
            for (j, joint) in self.list.iter().enumerate() {
                bits |= (side_of(&joint.points, [xi, yi]) as u32) << j;
            }
            self.sides.push(bits);
        }
    }

    /// The law and joint normal (oriented from a's side into b's) of a new contact between a
    /// and b if a joint separates them and joint-side checking is on.
    #[inline]
    pub(crate) fn across(&self, p: &Particles, a: usize, b: usize) -> Option<(u16, [f64; 2], f64)> {
        if !self.checking {
            return None;
        }
        let (sa, sb) = (*self.sides.get(a)?, *self.sides.get(b)?);
        let diff = sa ^ sb;
        if diff == 0 {
            return None;
        }
        let j = diff.trailing_zeros() as usize;
        let joint = self.list.get(j)?;
        let n = normal_at(&joint.points, contact_point(p, a, b));
        let b_on_side_2 = (sb >> j) & 1 == 1;
        let nj = if b_on_side_2 { n } else { [-n[0], -n[1]] };
        Some((joint.law, nj, joint.section_scale))
    }

    pub(crate) fn check(&self, n_particles: usize, laws: &[Law]) -> Result<()> {
        if self.sides.len() != n_particles || self.list.len() > MAX_JOINTS {
            return Err(Error::invalid(
                "joints",
                "side records do not match the particles",
            ));
        }
        for j in &self.list {
            validate_polyline(&j.points)?;
            if !matches!(laws.get(j.law as usize), Some(Law::SmoothJoint(_))) {
                return Err(Error::invalid("joints", "a joint refers to a missing law"));
            }
            if !(j.section_scale.is_finite() && j.section_scale > 0.0) {
                return Err(Error::invalid("joints", "a section scale is not > 0"));
            }
        }
        Ok(())
    }
}

impl World {
    /// Add a joint along `polyline` whose contacts use the smooth-joint law `law_name`; returns
    /// its index. Every particle records its side of it now (see the module header).
    pub fn add_joint(&mut self, polyline: &[[f64; 2]], law_name: &str) -> Result<usize> {
        validate_polyline(polyline)?;
        let l = self.law_index(law_name)?;
        if !matches!(self.laws[l as usize], Law::SmoothJoint(_)) {
            return Err(Error::invalid(
                format!("law {law_name:?}"),
                format!(
                    "is a {} law; a joint needs a smooth_joint law",
                    self.laws[l as usize].kind()
                ),
            ));
        }
        let j = self.joints.list.len();
        if j >= MAX_JOINTS {
            return Err(Error::invalid(
                "joints",
                format!("at most {MAX_JOINTS} joints (one bit each per particle)"),
            ));
        }
        let p = &self.particles;
        for i in 0..p.len() {
            self.joints.sides[i] |= (side_of(polyline, [p.x[i], p.y[i]]) as u32) << j;
        }
        self.joints.list.push(Joint {
            points: polyline.to_vec(),
            law: l,
            section_scale: 1.0,
        });
        if self.joints.checking {
            // Contacts that already cross the new joint become smooth joints now.
            for c in 0..self.pp.len() {
                let [a, b] = self.pp.ids[c];
                let (a, b) = (a as usize, b as usize);
                let lowest = (self.joints.sides[a] ^ self.joints.sides[b]).trailing_zeros();
                if let Some((_, nj, scale)) = self.joints.across(p, a, b) {
                    if lowest as usize == j {
                        let pair = Pair::Particles {
                            ra: p.r[a],
                            rb: p.r[b],
                        };
                        self.pp.law[c] = l;
                        self.pp.state[c] = self.laws[l as usize].new_joint_state(pair, nj, scale);
                    }
                }
            }
        }
        // The time step must see the new stiffnesses.
        self.dirty = true;
        Ok(j)
    }

    /// Scale the sections of joint `joint`'s contacts so that those carrying load now (bonded,
    /// or closed) add up to the joint's length, the polyline's arc length (t = 1 m); contacts
    /// that form across it later get the same factor (module header, "Sections"). Each
    /// contact keeps its closure and its shear stress, so its forces change by the factor's
    /// ratio: call it at a reference state (a seated or consolidated joint), before the
    /// loading the joint is measured in. Calling it again re-scales from the law's own
    /// sections. Returns the factor; an error if the joint does not exist or no contact
    /// across it carries load.
    pub fn normalize_joint_sections(&mut self, joint: usize) -> Result<f64> {
        let Some(jt) = self.joints.list.get(joint) else {
            return Err(Error::invalid(
                "joint",
                format!("{joint} does not exist ({} joints)", self.joints.list.len()),
            ));
        };
        let l = jt.law;
        let Law::SmoothJoint(law) = &self.laws[l as usize] else {
            return Err(Error::invalid("joints", "a joint refers to a missing law"));
        };
        let length: f64 = jt
            .points
            .windows(2)
            .map(|s| {
                let e = sub(s[1], s[0]);
                (e[0] * e[0] + e[1] * e[1]).sqrt()
            })
            .sum();
        let p = &self.particles;
        let sides = &self.joints.sides;
        // Contacts of this joint: its law, across it, and it the lowest joint between them (the
        // rule `across` assigns by). Summed in contact order: deterministic.
        let mine: Vec<usize> = (0..self.pp.len())
            .filter(|&c| {
                let [a, b] = self.pp.ids[c];
                let diff = sides[a as usize] ^ sides[b as usize];
                self.pp.law[c] == l && diff != 0 && diff.trailing_zeros() as usize == joint
            })
            .collect();
        let natural = |c: usize| {
            let [a, b] = self.pp.ids[c];
            2.0 * law.sj_rmul * p.r[a as usize].min(p.r[b as usize])
        };
        let loaded: f64 = mine
            .iter()
            .filter(|&&c| match &self.pp.state[c] {
                ContactState::SmoothJoint(s) => law.active(s),
                _ => false,
            })
            .map(|&c| natural(c))
            .sum();
        if loaded <= 0.0 {
            return Err(Error::invalid(
                format!("joint {joint}"),
                "no contact across it carries load: seat the joint before normalising its \
                 sections",
            ));
        }
        let scale = length / loaded;
        for &c in &mine {
            let area = scale * natural(c);
            if let ContactState::SmoothJoint(s) = &mut self.pp.state[c] {
                s.fs *= area / s.area;
                s.area = area;
            }
        }
        self.joints.list[joint].section_scale = scale;
        // The time step must see the new stiffnesses.
        self.dirty = true;
        Ok(scale)
    }

    /// The section factor of joint `joint` (1 until normalised).
    pub fn joint_section_scale(&self, joint: usize) -> Result<f64> {
        self.joints
            .list
            .get(joint)
            .map(|j| j.section_scale)
            .ok_or_else(|| Error::invalid("joint", format!("{joint} does not exist")))
    }

    /// Switch joint-side checking on or off for contacts formed from now on.
    pub fn set_joint_side_checking(&mut self, on: bool) {
        self.joints.checking = on;
    }

    pub fn joint_side_checking(&self) -> bool {
        self.joints.checking
    }

    /// Per particle, bit j set when the particle is recorded on side 2 of joint j.
    pub fn joint_sides(&self) -> &[u32] {
        &self.joints.sides
    }
}
