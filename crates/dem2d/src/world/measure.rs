//! Measurements for the lab procedures (docs/engine.md, "Measurements"): the force carried
//! across a joint by the contacts between its two sides, and the average stress, porosity and
//! coordination number in measurement circles (Potyondy & Cundall 2004, the PFC measurement
//! logic). Both are read-only queries on the contact forces of the last step: they change
//! nothing in the world, so sampling them never alters a run.
//!
//! Timing: the forces are those of the last force pass, which used the positions from before
//! the last integration step; lever arms and contact points are taken at the current positions,
//! as the contacts view does. The difference is one step of motion (v dt), far below anything a
//! quasi-static test resolves. Before the first cycle every contact force is zero.
//!
//! Sign conventions (t = 1 m, so forces are N per metre and stresses Pa):
//! - Joint sums: the force ON the side-2 particles (left of the polyline's direction: above a
//!   profile given left to right) BY the side-1 particles. Its normal component is taken along
//!   the joint normal into side 2, so it is compression positive; its shear component along the
//!   polyline's direction (the profile's local tangent, +x for a horizontal profile given left
//!   to right). When the lower block moves in +x under a fixed upper block, the lower block drags
//!   the upper one along +x and the shear sum is positive.
//! - Stresses: rock-mechanics convention, the negative of the tension-positive Cauchy stress, so
//!   sxx, syy > 0 in compression, and in the shear box above sxy > 0 (the same sign as the
//!   joint's shear sum).

use std::f64::consts::PI;

use super::World;
use crate::error::{finite, positive, Error, Result};
use crate::geometry::{contact_point, normal_at};
use crate::par::map_items;

/// What the active contacts across one joint carry (see [`World::joint_contact_sum`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointSum {
    /// Force on the side-2 particles by the side-1 particles, global x and y (N/m).
    pub force: [f64; 2],
    /// Sum of the components along each contact's joint normal into side 2 (N/m, compression
    /// positive).
    pub normal: f64,
    /// Sum of the components along each contact's local profile tangent, the polyline's
    /// direction (N/m).
    pub shear: f64,
    /// Active contacts across the joint: touching or bonded.
    pub contacts: usize,
    /// Of those, the contacts with the joint's own smooth-joint law.
    pub smooth: usize,
    /// Of those, the contacts with any other law: zero while joint-side checking is on; with it
    /// off, these are the interlocking contacts (rock law across the joint).
    pub other: usize,
    /// Of those, the bonded ones (a bonded smooth joint, or a parallel bond still intact).
    pub bonded: usize,
}

/// Average stress, porosity and coordination number in one measurement circle (see
/// [`World::measure_stress`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeasureOut {
    /// Stress components (Pa), compression positive; `sxy` is the symmetric part.
    pub sxx: f64,
    pub syy: f64,
    pub sxy: f64,
    /// Void area over circle area, with every particle's area of intersection with the circle
    /// counted as solid.
    pub porosity: f64,
    /// Mean active contacts (with particles and walls) per particle in the circle.
    pub coordination: f64,
    /// Particles whose centres lie in the circle.
    pub count: usize,
}

/// Area of the intersection of a disc of radius `r` with a circle of radius `big_r` whose
/// centres are `d` apart (the lens of two circles).
fn intersection_area(d: f64, r: f64, big_r: f64) -> f64 {
    if d >= r + big_r {
        return 0.0;
    }
    if d <= (big_r - r).abs() {
        let m = r.min(big_r);
        return PI * m * m;
    }
    let a = ((d * d + r * r - big_r * big_r) / (2.0 * d * r)).clamp(-1.0, 1.0);
    let b = ((d * d + big_r * big_r - r * r) / (2.0 * d * big_r)).clamp(-1.0, 1.0);
    let k = (-d + r + big_r) * (d + r - big_r) * (d - r + big_r) * (d + r + big_r);
    r * r * a.acos() + big_r * big_r * b.acos() - 0.5 * k.max(0.0).sqrt()
}

impl World {
    /// Sum over the active contacts (touching or bonded) whose particles lie on opposite
    /// recorded sides of joint `joint`: the force on the side-2 particles by the side-1
    /// particles, its normal and shear parts, and counts (see [`JointSum`]; signs in the module
    /// header). A smooth joint that is open (closure <= 0) carries nothing and is not counted.
    ///
    /// Frame of each contact: a smooth joint of this joint's law made for this joint (the
    /// lowest-numbered joint between its particles) keeps the joint frame it was made with, and
    /// its normal and shear forces are taken from the law exactly; any other contact is
    /// projected on the normal of the joint segment nearest its contact point now. Wall
    /// contacts never cross a joint.
    pub fn joint_contact_sum(&self, joint: usize) -> Result<JointSum> {
        let count = self.joints.list.len();
        let jt = self.joints.list.get(joint).ok_or(Error::Index {
            what: "joint",
            index: joint,
            count,
        })?;
        let (sides, p, list) = (&self.joints.sides, &self.particles, &self.pp);
        let mut s = JointSum::default();
        for c in 0..list.len() {
            let [a, b] = list.ids[c];
            let (a, b) = (a as usize, b as usize);
            let (sa, sb) = ((sides[a] >> joint) & 1, (sides[b] >> joint) & 1);
            if sa == sb {
                continue;
            }
            let (law, st) = (&self.laws[list.law[c] as usize], &list.state[c]);
            if !law.active(st) {
                continue;
            }
            // The force on whichever body is on side 2 (output half 1 is body b's).
            let b_up = sb == 1;
            let f = list.out[c].half(b_up as usize).f;
            s.force[0] += f[0];
            s.force[1] += f[1];
            let own = list.law[c] == jt.law;
            let own_frame = own && (sides[a] ^ sides[b]).trailing_zeros() as usize == joint;
            // An active contact's state is its law's, so this is a joint law's contact.
            if own_frame && law.joins() {
                // The law's force on b is Fn n_ab + Fs t_ab with n_ab into b's side and t_ab =
                // (-n_y, n_x). Seen from side 2 (n2 = +-n_ab), the force there is Fn n2 + Fs t2,
                // and the polyline direction is (n2_y, -n2_x) = -t2, whichever body is on side 2.
                let (fn_, fs) = law.normal_shear(st);
                s.normal += fn_;
                s.shear -= fs;
            } else {
                let n = normal_at(&jt.points, contact_point(p, a, b));
                s.normal += f[0] * n[0] + f[1] * n[1];
                s.shear += f[0] * n[1] - f[1] * n[0];
            }
            s.contacts += 1;
            if own {
                s.smooth += 1;
            } else {
                s.other += 1;
            }
            s.bonded += law.persistent(st) as usize;
        }
        Ok(s)
    }

    /// Average stress in measurement circles of radius `radius` (m) centred at `centres`, one
    /// result per circle (Potyondy & Cundall 2004, eq. for the measurement circle; docs/engine.md,
    /// "Measurements"):
    ///
    ///   sigma_ij = -(1 - n) / (sum_p V_p) sum_p sum_c (x_c,i - x_p,i) F_c,j
    ///
    /// over the particles p whose centres lie in the circle (distance <= radius), c over each
    /// one's active contacts with particles and walls, F_c the force on p at contact point x_c,
    /// V_p = pi r_p^2 (t = 1). With F_c the force on the particle the minus sign makes the
    /// result compression positive (module header); the reported sxy is the symmetric part
    /// (sigma_xy + sigma_yx) / 2 (the antisymmetric part is the net moment of the contact forces
    /// on the particles, zero at equilibrium).
    ///
    /// The porosity n counts as solid every particle's area of intersection with the circle,
    /// including particles whose centres lie outside it, as PFC's measurement circles do: the
    /// factor (1 - n) / sum_p V_p then corrects for the part of the particles in the sum that
    /// lies outside the circle and for the cut particles left out of it, so the estimate does
    /// not jump with the number of centres that happen to fall inside. Overlaps are counted
    /// twice (as in the particles' own areas); in a bonded specimen they are ~1e-3 r deep.
    ///
    /// A circle with no centre inside returns zero stress and coordination, count 0 and its
    /// porosity (1 when no particle reaches into it). Errors for a non-finite or non-positive
    /// radius and non-finite centres. Circles are computed independently (on the world's thread
    /// pool when it has one), each in a fixed order: the results do not depend on the number of
    /// threads.
    pub fn measure_stress(&self, centres: &[[f64; 2]], radius: f64) -> Result<Vec<MeasureOut>> {
        positive("measurement radius", radius)?;
        for (i, c) in centres.iter().enumerate() {
            finite(&format!("measurement centres[{i}].x"), c[0])?;
            finite(&format!("measurement centres[{i}].y"), c[1])?;
        }
        let items = centres.to_vec();
        Ok(self.on_pool(|par| map_items(items, par, |c| self.circle(c, radius))))
    }

    fn circle(&self, centre: [f64; 2], radius: f64) -> MeasureOut {
        let p = &self.particles;
        let mut inside = vec![false; p.len()];
        let (mut count, mut volume, mut solid) = (0usize, 0.0, 0.0);
        for (i, ins) in inside.iter_mut().enumerate() {
            let (dx, dy) = (p.x[i] - centre[0], p.y[i] - centre[1]);
            let d = (dx * dx + dy * dy).sqrt();
            if d >= radius + p.r[i] {
                continue;
            }
            solid += intersection_area(d, p.r[i], radius);
            if d <= radius {
                *ins = true;
                count += 1;
                volume += PI * p.r[i] * p.r[i];
            }
        }
        let porosity = 1.0 - solid / (PI * radius * radius);
        if count == 0 {
            return MeasureOut {
                porosity,
                ..MeasureOut::default()
            };
        }
        // m[i][j] = sum (x_c - x_p)_i F_j over the particles inside and their active contacts.
        let mut m = [[0.0f64; 2]; 2];
        let mut contacts = 0usize;
        let mut add = |xc: [f64; 2], q: usize, f: [f64; 2]| {
            let lever = [xc[0] - p.x[q], xc[1] - p.y[q]];
            for (row, l) in m.iter_mut().zip(lever) {
                row[0] += l * f[0];
                row[1] += l * f[1];
            }
            contacts += 1;
        };
        let pp = &self.pp;
        for c in 0..pp.len() {
            let [a, b] = pp.ids[c];
            let (a, b) = (a as usize, b as usize);
            if !(inside[a] || inside[b]) || !self.laws[pp.law[c] as usize].active(&pp.state[c]) {
                continue;
            }
            let xc = contact_point(p, a, b);
            if inside[a] {
                add(xc, a, pp.out[c].half(0).f);
            }
            if inside[b] {
                add(xc, b, pp.out[c].f);
            }
        }
        let pw = &self.pw;
        for c in 0..pw.len() {
            let [wi, b] = pw.ids[c];
            let b = b as usize;
            if !inside[b] || !self.laws[pw.law[c] as usize].active(&pw.state[c]) {
                continue;
            }
            let xc = self.walls[wi as usize].contact_point(p.x[b], p.y[b], p.r[b]);
            add(xc, b, pw.out[c].f);
        }
        let scale = -(1.0 - porosity) / volume;
        MeasureOut {
            sxx: scale * m[0][0],
            syy: scale * m[1][1],
            sxy: scale * 0.5 * (m[0][1] + m[1][0]),
            porosity,
            coordination: contacts as f64 / count as f64,
            count,
        }
    }
}
