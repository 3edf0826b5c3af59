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
//! Sides: which side of a polyline a point is on is decided as `geometry::side_of` says.
//!
//! Sections. A smooth joint's section is 2 lambda min(r1, r2) (PFC), so the sections of the
//! contacts across a joint add up to whatever the packing makes of them: 1.23-1.27 times the
//! joint's length for a cut random packing (a surface disc touches across more than once per
//! diameter), and then a set stiffness per area kn is not the joint's stiffness per length.
//! [`crate::World::normalize_joint_sections`] scales every section of a joint by one factor, chosen so
//! that the contacts carrying load at that moment add up to the joint's length (the polyline's
//! arc length); contacts that form across it later get the same factor. One factor rather than
//! a tributary length per contact: each contact's section keeps PFC's proportionality to its
//! discs' size, a section is fixed for the contact's life (the energy books hold, and no force
//! jumps when a neighbour forms or goes, as it would if tributaries were shared out again), and
//! the joint's sum is exact at the reference state either way.
//!
//! Reference. A cut leaves discs straddling the joint line, so a pair across it overlaps in its
//! extents along n_j (r_a + r_b - (x_b - x_a) . n_j) by up to a diameter at no load.
//! [`crate::World::set_joint_reference`] records every particle's position as the surfaces'
//! unloaded state: a contact that forms across the joint from then on starts with the offset
//! max(0, r_a + r_b - (X_b - X_a) . n_j) at the reference positions X, which the geometric closure
//! subtracts, so its closure is the approach of the two discs along n_j since the reference:
//! the two blocks behave as two mated surfaces (rigid block motions give every pair the same
//! closure, a slide along a tooth face none, a lift off the lee face an opening), whenever the
//! pair meets. Pairs whose extents did not overlap at the reference get no offset (their discs'
//! own extents bound them, as without a reference). The incremental closure ignores the offset.
//! The joint's slip at a referenced pair is likewise its discs' tangential displacement since
//! the reference, so a dilation angle's closure, tan(psi) times the slip, is the joint's too.
//!
//! Existing contacts across a new joint are re-made as smooth joints when it is added (the "cut"
//! method; a bond across the cut is removed without a crack record). Joint-side checking can be
//! switched off (`set_joint_side_checking(false)`): contacts formed from then on get their law from
//! the group table alone, as if the joint were only a cut made once.

use serde::{Deserialize, Serialize};

use crate::contact::interface::Reference;
use crate::contact::Law;
use crate::error::{Error, Result};
use crate::geometry::{contact_point, normal_at, side_of, validate_polyline};
use crate::particles::Particles;

/// Joints are recorded as bits of a u32 per particle.
pub const MAX_JOINTS: usize = 32;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    pub points: Vec<[f64; 2]>,
    /// Index of its smooth-joint law.
    pub law: u16,
    /// Factor on the law's section 2 lambda min(r1, r2) of every contact across this joint (1,
    /// PFC's, until [`crate::World::normalize_joint_sections`] sets it; see the module header).
    #[serde(default = "unit_scale")]
    pub section_scale: f64,
    /// The surfaces' reference: every particle's position when
    /// [`crate::World::set_joint_reference`] was called (empty: none; module header, "Reference").
    #[serde(default)]
    pub reference: Vec<[f64; 2]>,
}

fn unit_scale() -> f64 {
    1.0
}

/// What a new contact across a joint is made of (see [`Joints::across`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Across {
    pub law: u16,
    pub nj: [f64; 2],
    pub scale: f64,
    /// The pair at the joint's reference positions; None without a reference.
    pub reference: Option<Reference>,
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
        // A particle added after the reference was taken is referenced where it is added.
        for joint in self.list.iter_mut().filter(|j| !j.reference.is_empty()) {
            joint
                .reference
                .extend(x.iter().zip(y).map(|(&xi, &yi)| [xi, yi]));
        }
    }

    /// The law, joint normal (oriented from a's side into b's), section factor and reference
    /// offset (module header, "Reference") of a new contact between a and b if a joint separates
    /// them and joint-side checking is on.
    #[inline]
    pub(crate) fn across(&self, p: &Particles, a: usize, b: usize) -> Option<Across> {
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
        let reference = match (joint.reference.get(a), joint.reference.get(b)) {
            (Some(xa), Some(xb)) => {
                let d = [xb[0] - xa[0], xb[1] - xa[1]];
                let sep = d[0] * nj[0] + d[1] * nj[1];
                Some(Reference {
                    offset: (p.r[a] + p.r[b] - sep).max(0.0),
                    lateral: d[1] * nj[0] - d[0] * nj[1],
                })
            }
            _ => None,
        };
        Some(Across {
            law: joint.law,
            nj,
            scale: joint.section_scale,
            reference,
        })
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
            if !laws.get(j.law as usize).is_some_and(Law::joins) {
                return Err(Error::invalid("joints", "a joint refers to a missing law"));
            }
            if !(j.reference.is_empty() || j.reference.len() == n_particles) {
                return Err(Error::invalid(
                    "joints",
                    "a reference does not match the particles",
                ));
            }
            if !(j.section_scale.is_finite() && j.section_scale > 0.0) {
                return Err(Error::invalid("joints", "a section scale is not > 0"));
            }
        }
        Ok(())
    }
}
