//! The linear parallel bond (`mod.rs` beside this file) for several particle-pair contacts at once: a
//! chunk of bonded rock, whose linear part has no dashpots. Each lane does exactly the IEEE
//! operations of `ParallelBondLaw::force` and the force pass's pair kernel, in the same order,
//! so the same bits (linear/lanes.rs explains the approach and shares the geometry).
//!
//! Lanes left to the scalar kernel: a bond that breaks this step (the crack is logged there,
//! and the bond's box is dropped), besides the linear batch's irregular geometries.

use super::{area_inertia, bond_step, rim_stresses, shear_strength, ParallelBondLaw};
use crate::contact::law::linear::lanes::{geometry, linear_part, LaneParams, Outs, PairKin, LANES};

type L = [f64; LANES];

/// What every lane of a parallel-bond batch shares besides [`LaneParams`]: the bond
/// strengths, the moment contribution factor and tan of the bond friction angle.
#[derive(Clone, Copy, Debug)]
pub struct BondParams {
    pub ten: f64,
    pub coh: f64,
    pub mcf: f64,
    pub tan_fa: f64,
}

impl BondParams {
    pub fn of(law: &ParallelBondLaw) -> Self {
        BondParams {
            ten: law.pb_ten,
            coh: law.pb_coh,
            mcf: law.pb_mcf,
            // The value ParallelBondLaw::failure computes, once per chunk instead of per bond.
            tan_fa: law.pb_fa.tan(),
        }
    }
}

/// Inputs of one batch: kinematics, the linear part's state, and the bond (all zero in a lane
/// with `bonded[k] == 0.0`, whose bond is gone or was never installed).
#[derive(Clone, Copy, Debug, Default)]
pub struct BondIn {
    pub kin: PairKin,
    pub kn: L,
    pub ks: L,
    pub fs: L,
    pub bonded: L,
    pub radius: L,
    pub kn_b: L,
    pub ks_b: L,
    pub fn_b: L,
    pub fs_b: L,
    pub m_b: L,
}

/// Results of one batch. For a lane with `fast[k] == false` nothing here is meaningful.
#[derive(Clone, Copy, Debug, Default)]
pub struct BondOut {
    pub out: Outs,
    /// The linear part's state after the step.
    pub fs: L,
    pub fn_: L,
    /// The bond's forces and moment after the step (a bonded lane in the fast path holds).
    pub fn_b: L,
    pub fs_b: L,
    pub m_b: L,
    pub friction: L,
    pub fast: L,
}

/// One lane per contact.
#[inline(always)]
pub fn compute(p: &LaneParams, b: &BondParams, i: &BondIn, o: &mut BondOut) {
    for k in 0..LANES {
        let g = geometry(&i.kin, k);
        let bonded = i.bonded[k] != 0.0;
        // Pair kernel: only an unbonded pair opens (a bond is persistent).
        let open = !bonded && g.d2 >= g.sum * g.sum;
        // The linear part: force only while the discs overlap; apart, it forgets its shear
        // force (LinearLaw::force's open branch).
        let touching = g.overlap > 0.0;
        let (f_lin, fs_new, fn_el, friction) = linear_part(p, &g, i.kn[k], i.ks[k], i.fs[k]);
        let f_lin = if touching { f_lin } else { [0.0, 0.0] };
        // The bond: incremental forces and moment from the relative motion.
        let (n, t) = (g.n, [-g.n[1], g.n[0]]);
        let vn = g.dv[0] * n[0] + g.dv[1] * n[1];
        let vt = g.dv[0] * t[0] + g.dv[1] * t[1];
        let r = i.radius[k];
        let ai = area_inertia(r);
        let bond = [i.fn_b[k], i.fs_b[k], i.m_b[k]];
        let [fn_b, fs_b, m_b] = bond_step(bond, i.kn_b[k], i.ks_b[k], ai, vn, vt, g.dw, p.dt);
        // ParallelBondLaw::failure: does the bond hold?
        let (mean_tension, sigma, tau) = rim_stresses([fn_b, fs_b, m_b], r, ai, b.mcf);
        let tau_c = shear_strength(b.coh, b.ten, b.tan_fa, mean_tension);
        let tension = sigma >= b.ten;
        let holds = !tension && tau < tau_c;
        let f = if bonded {
            [
                f_lin[0] + (fn_b * n[0] + fs_b * t[0]),
                f_lin[1] + (fn_b * n[1] + fs_b * t[1]),
            ]
        } else {
            f_lin
        };
        let couple = if bonded { 0.0 + m_b } else { 0.0 };
        o.fast[k] = if open || g.regular(p.guard) && (!bonded || holds) {
            1.0
        } else {
            0.0
        };
        o.out.set(k, &g, f, couple);
        if open {
            o.out.clear(k);
        }
        let lin_on = !open && touching;
        o.fs[k] = if lin_on { fs_new } else { 0.0 };
        o.fn_[k] = if lin_on { fn_el } else { 0.0 };
        o.friction[k] = if lin_on { friction } else { 0.0 };
        (o.fn_b[k], o.fs_b[k], o.m_b[k]) = (fn_b, fs_b, m_b);
    }
}
