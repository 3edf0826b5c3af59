//! The smooth joint's creation ramp (geometric mode only). An unbonded pair stores the energy A
//! W(u) e(delta), u = s / g with s = r_a + r_b - d the discs' own overlap and g = r_a + r_b -
//! (x_b - x_a) . n_j, W(u) = u^2 (3 - 2u) below u = 1, 1 beyond (see `RAMP_STIFFNESS`). u is 0
//! where the discs touch and part and 1 at the centre of the lateral window, so the force is
//! continuous at creation and loss (without it a pair entered with A sigma_n(D) and A e(D) that no
//! work paid for, and a resting packing chattered at the window edges). The force, minus the
//! gradient of that potential, is A [W sigma - e W' s / g^2] n_j + A [e W' / g] n through the
//! centres: still exactly conservative (W is stored to 1/65535 for the energy books and used so in
//! the force too).
//!
//! A referenced pair (a cut joint's reference surfaces, `crate::joints`) ramps instead over its
//! reach, the gap of up to `REACH` min(r_a, r_b) beyond touching within which it stays active:
//! u = 1 + s / reach, W = 1 once the discs touch, so a packing's pairs that touch across the cut
//! carry their whole section (with u = s / g they sit at the edge of their windows, W ~ 0, and
//! the joint's normal stiffness was 2.45 GPa/m against a set 6). Its force is W A sigma_n along
//! n_j only, not the potential's gradient: that gradient's extra term, A e W' / reach along n,
//! exceeds the pair's own force once the closure is longer than the reach (a soft joint: ~86 um
//! at 1 MPa against a 20 um reach), and made the blocks ride over each other's pairs (measured:
//! peak 1.20 mu sigma_n, servo error 8.3%). The energy A e dW that W's change adds without a
//! force's work is booked as supplied (`LawOutput::supplied`), so the books still balance.

use super::{SmoothJointLaw, SmoothJointState};
use crate::contact::interface::{Geometry, LawOutput};

impl SmoothJointLaw {
    /// Geometric mode, unbonded, inside the ramp (W < 1): the force on b through the centres,
    /// minus the gradient of U = A W(u) e(delta) with u = s / g (see `RAMP_STIFFNESS`):
    ///   F_b = A [W sigma - e W' s / g^2] n_j + A [e W' / g] n
    /// (d delta / d x_b = d g / d x_b = -n_j, d s / d x_b = -n; the contact's own closure c is a
    /// constant), as its two coefficients (along n_j, along n), and the force across the joint
    /// F_b . n_j. `ext` is g, unrounded. A referenced pair (`reach` > 0, `ramp_reach`) gets
    /// F_b = A W sigma n_j alone (not a gradient: see below).
    #[inline]
    pub(super) fn ramped(
        &self,
        s: &SmoothJointState,
        r: Ramp,
        g: &Geometry,
        ext: f64,
        reach: f64,
    ) -> (f64, f64, f64) {
        let n = s.normal();
        let sigma = self.closure.stress(s.delta);
        let (along_nj, along_n) = if reach > 0.0 {
            // A referenced pair: W A sigma_n along n_j only. The ramp's own gradient term,
            // A e W' / reach along n, would exceed the pair's force wherever the closure is
            // longer than the reach (a soft joint); the energy A e dW it leaves out is booked as
            // supplied instead (`force`), so the books still balance.
            (s.area * r.w * sigma, 0.0)
        } else {
            let e = self.closure.energy(s.delta);
            (
                s.area * (r.w * sigma - e * r.dw * g.overlap / (ext * ext)),
                s.area * e * r.dw / ext,
            )
        };
        let across = along_nj + along_n * (g.n[0] * n[0] + g.n[1] * n[1]);
        (along_nj, along_n, across)
    }

    /// The ramped force of `ramped` on b, and the shear force along t_j.
    #[inline]
    pub(super) fn set_ramped_force(
        &self,
        out: &mut LawOutput,
        s: &SmoothJointState,
        c: (f64, f64),
        g: &Geometry,
    ) {
        let n = s.normal();
        let t = [-n[1], n[0]];
        let (along_nj, along_n) = c;
        out.f = [s.fs * t[0], s.fs * t[1]];
        out.f_central = [
            along_nj * n[0] + along_n * g.n[0],
            along_nj * n[1] + along_n * g.n[1],
        ];
    }
}

/// Geometric mode, the creation ramp: an unbonded pair carries the share W(u) of its closure's
/// energy, U = A W(u) e(delta), u = s / g with s = r_a + r_b - d the discs' own overlap and g =
/// r_a + r_b - (x_b - x_a) . n_j their extent overlap (s <= g while they overlap; s = g when
/// aligned along n_j). W(u) = u^2 (3 - 2 u) on [0, 1] (smoothstep: W and W' vanish at u = 0, W' at
/// u = 1, so the force, which involves W', is continuous at both ends; W = 1 for u >= 1). For a
/// pair at lateral offset l in its window |l| < l_max, u = 1 - (l / l_max)^2 to leading order, so
/// u measures where in its window a pair sits, independent of the closure's scale: 0 at the edge
/// where the discs touch and part, 1 at the centre. With c = 0 the force along n_j is then
/// A sigma_n (1 - (1 - u)^3) to leading order (n ~ n_j): monotonic from 0 to the full share, no
/// overshoot (a ramp narrower than the window would overshoot it: the work W e must be supplied
/// over the ramp). The price, a stiffness: the largest eigenvalue of the Hessian of U is
/// 3 k A (delta / g)^2 (from A e W'' / g^2 with e <= k delta^2 / 2 and W'' <= 6; measured
/// numerically 2.995 kn A for a linear closure with c = 0, 11.96 with c = g), which the time step
/// allows for.
pub(super) const RAMP_STIFFNESS: f64 = 3.0;

/// The creation ramp at a pair's overlap `s` and extent overlap `g` (> 0): the factor W as the
/// state stores it (1 - cut / 65535, so that the force, the Coulomb limit, the reported normal
/// force and the strain energy all use the same W), dW/du unrounded, and whether the pair is on
/// the ramp (u < 1; W' may be nonzero there while W rounds to 1).
#[derive(Clone, Copy)]
pub(super) struct Ramp {
    pub(super) on: bool,
    pub(super) w: f64,
    pub(super) dw: f64,
    pub(super) cut: u16,
}

/// Off the ramp: the full force (and always in incremental mode).
pub(super) const FULL: Ramp = Ramp {
    on: false,
    w: 1.0,
    dw: 0.0,
    cut: 0,
};

/// A referenced pair's reach (`crate::joints`, "Reference"): it stays active up to this
/// fraction of its smaller radius beyond touching, and its ramp runs over that gap (W = 1 once
/// the discs touch). 0.05 r stays inside the neighbour list's default margin, 0.2 r_min, for
/// radius ratios up to 4.
pub(super) const REACH: f64 = 0.05;

/// The largest slope of a referenced pair's ramp, max W'(u) = 3/2 at u = 1/2: its force
/// W A sigma(delta) grows by at most (3/2) A sigma / reach per unit of approach on top of the
/// closure's own tangent, so its stiffness is at most k A (1 + 1.5 delta / reach) (k the
/// closure's stiffest tangent), which the time step allows for. Linear in delta / reach, where
/// the potential's ramp is quadratic in delta / g (`RAMP_STIFFNESS`): the reach's force is not
/// that potential's gradient. (Bounding it by the quadratic form as well halved the demo's time
/// step, 1.18e-7 to 5.2e-8 s, for nothing.)
pub(super) const REACH_STIFFNESS: f64 = 1.5;

/// The ramp of a referenced pair at overlap `s` (negative: a gap) within its reach `reach`:
/// u = 1 + s / reach, so W rises from 0 where the gap is the reach to 1 where the discs touch.
/// A pair of a packing that touches across a cut carries its whole section from the start; the
/// extent ramp would give it W ~ 3 (s / g)^2, almost nothing.
#[inline]
pub(super) fn ramp_reach(s: f64, reach: f64) -> Ramp {
    smoothstep(1.0 + s / reach)
}

#[inline]
pub(super) fn ramp(s: f64, g: f64) -> Ramp {
    smoothstep(s / g)
}

#[inline]
fn smoothstep(u: f64) -> Ramp {
    if u >= 1.0 {
        return FULL;
    }
    let (w, dw) = if u <= 0.0 {
        (0.0, 0.0)
    } else {
        (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u))
    };
    let cut = ((1.0 - w) * u16::MAX as f64).round() as u16;
    Ramp {
        on: true,
        w: 1.0 - cut as f64 / u16::MAX as f64,
        dw,
        cut,
    }
}

/// The share W the state's last force pass kept (1 outside the ramp and in incremental mode).
#[inline]
pub(super) fn ramp_kept(s: &SmoothJointState) -> f64 {
    if s.ramp_cut == 0 {
        1.0
    } else {
        1.0 - s.ramp_cut as f64 / u16::MAX as f64
    }
}
