//! The smooth joint's closure: how its normal stress follows the closure (linear or
//! Barton-Bandis), and the two ways the closure is measured.
//!
//! Closure modes (`sj_geom`). Off, the default, is the incremental closure of `mod.rs` (PFC's). It
//! has an artifact when two jointed blocks slide past each other: contacts are continually renewed,
//! and a pair that meets laterally while the blocks interpenetrate by D starts at delta = 0 and
//! keeps ~0 while its discs slide parallel to the joint, so it carries nothing and the blocks must
//! sink further for new contacts to take load (a cumulative contraction of about sigma / (kn phi)
//! per contact lifetime, phi the share of the joint in contact; docs/models/smooth_joint.md has the
//! lab numbers). On, it is the geometric (flat-surface) closure: the overlap of the two discs' extents
//! along n_j,
//!   delta = r_a + r_b - (x_b - x_a) . n_j + c,
//! where c is the closure the contact has added on its own: the dilation tan(psi) ds summed since
//! the discs touched (plus, for a bond installed on a pair, the offset that makes it start from its
//! current force). A pair that meets laterally at interpenetration D starts at delta = D and
//! carries its share at once: the blocks behave as two surfaces, with no history to ratchet.
//! In geometric mode:
//! - the closure depends on the centres only (a disc's extent does not change when it spins), so
//!   the normal force acts through the centres (`LawOutput::f_central`, no lever arm): the normal
//!   force is then minus the gradient of A e(delta(x_a, x_b)), exactly conservative. Applied at the
//!   contact point, its lever arm would give the discs moments whose work no closure change
//!   matches: a constant torque that spins a free disc up without bound. The price: the pair's two
//!   normal forces are not collinear (offset by the lateral offset s = (x_b - x_a) . t_j), so each
//!   pair exerts a couple Fn s on the pair; pairs meet at -s and leave at +s, so it averages out
//!   over a sliding joint. Shear stays incremental at the contact point, as in mode 0 (its
//!   increment includes the rotations, so its spring energy is consistent with its moments).
//! - activity: an unbonded contact is active while delta > 0 and the discs overlap. Overlapping
//!   discs always have r_a + r_b - (x_b - x_a) . n_j >= r_a + r_b - d > 0, so this is the disc
//!   overlap (PFC's large-strain rule) and no lateral-projection criterion is used: a pair at
//!   normal separation h = r_a + r_b - D engages over a lateral window |s| < sqrt((r_a + r_b)^2 -
//!   h^2) ~ sqrt(2 (r_a + r_b) D), so the share in contact grows as the joint closes (a stiffening,
//!   not a ratchet). A lateral-projection rule (|s| < R_a + R_b) would make pairs act well beyond
//!   touching, where the broad phase does not list them (Verlet margin 0.2 r_min) and the force
//!   pass sends unbonded non-overlapping pairs to `open`.
//! - bonded: tension while delta < 0 and the break rules are unchanged; `install_bonds` resets the
//!   geometric reference, so a bond starts from its current force as in mode 0.
//! - particle-wall contacts cannot use it (a wall has no extent along n_j): `World::add_wall`
//!   rejects such a law.
//! - the creation ramp, which makes a pair's force continuous as it enters and leaves: `ramp.rs`.
//! - a cut specimen needs the joint's reference (`crate::joints`, "Reference"): its discs straddle
//!   the joint line, so side-by-side pairs across it would start with closures of about a
//!   diameter; with it, a pair's closure is its discs' approach since the cut.
//!
//! Why it is not the default yet, measured: docs/models/smooth_joint.md, "Closure modes".

use serde::{Deserialize, Serialize};

use crate::contact::interface::Geometry;

/// How the joint's normal stress depends on its closure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Closure {
    /// sigma_n = kn delta (kn in Pa/m).
    Linear { kn: f64 },
    /// Barton-Bandis hyperbola up to the maximum allowed closure, joint-wall stiffness beyond.
    BartonBandis {
        /// Initial normal stiffness k_ini (Pa/m).
        kini: f64,
        /// Closure limit delta_lim of the hyperbola (m), Bandis' V_m.
        vm: f64,
        /// Joint-wall compression stiffness beyond delta_max (Pa/m).
        kwall: f64,
        /// Maximum allowed closure delta_max < delta_lim (m).
        dmax: f64,
    },
}

impl Closure {
    /// Normal stress (Pa, compression positive) at closure `d` (m).
    #[inline]
    pub fn stress(&self, d: f64) -> f64 {
        match *self {
            Closure::Linear { kn } => kn * d,
            Closure::BartonBandis {
                kini,
                vm,
                kwall,
                dmax,
            } => {
                if d <= 0.0 {
                    kini * d
                } else if d <= dmax {
                    kini * d / (1.0 - d / vm)
                } else {
                    kini * dmax / (1.0 - dmax / vm) + kwall * (d - dmax)
                }
            }
        }
    }

    /// The stiffest tangent the closure can reach (Pa/m): what the time step must allow for,
    /// since a closure stiffens between the rebuilds that re-evaluate the step.
    pub fn max_tangent(&self) -> f64 {
        match *self {
            Closure::Linear { kn } => kn,
            Closure::BartonBandis {
                kini,
                vm,
                kwall,
                dmax,
            } => (kini / (1.0 - dmax / vm).powi(2)).max(kwall),
        }
    }

    /// Elastic energy per unit area stored at closure `d` (J/m^2): the integral of sigma_n.
    pub(super) fn energy(&self, d: f64) -> f64 {
        match *self {
            Closure::Linear { kn } => 0.5 * kn * d * d,
            Closure::BartonBandis {
                kini,
                vm,
                kwall,
                dmax,
            } => {
                // Integral of kini x / (1 - x / vm) dx = kini vm^2 (-u - ln(1 - u)), u = x / vm.
                let hyp = |x: f64| {
                    let u = x / vm;
                    kini * vm * vm * (-u - (-u).ln_1p())
                };
                if d <= 0.0 {
                    0.5 * kini * d * d
                } else if d <= dmax {
                    hyp(d)
                } else {
                    let e = d - dmax;
                    hyp(dmax) + self.stress(dmax) * e + 0.5 * kwall * e * e
                }
            }
        }
    }
}

/// The overlap of the two discs' extents along the joint normal `nj`: r_a + r_b - (x_b - x_a).nj,
/// with x_b - x_a = d n and d = r_a + r_b - overlap.
#[inline]
pub(super) fn extent_overlap(g: &Geometry, nj: [f64; 2]) -> f64 {
    let sum = g.ra + g.rb;
    sum - (sum - g.overlap) * (g.n[0] * nj[0] + g.n[1] * nj[1])
}
