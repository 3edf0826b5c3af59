//! The linear law (`mod.rs` beside this file) for several particle-pair contacts at once: the force pass's
//! common case, a chunk of contacts that all use one linear law without dashpots.
//!
//! Each lane performs exactly the IEEE operations of `LinearLaw::force` and of the force pass's
//! pair kernel (forces/mod.rs), in the same order, so every lane's result is the same bit for bit as
//! the scalar path's (Rust never fuses a multiply and an add on its own). The loops over lanes
//! have no branches, only selects, so the compiler turns them into vector instructions: the
//! square root and the two divisions of each contact then cost a fraction of their scalar
//! latency, and the touching / not touching test no longer mispredicts.
//!
//! A lane the fast path does not cover is flagged, not computed: centres closer than 1e-12 of
//! the radii sum (the scalar path picks a fixed normal), a pair that touches by its squared
//! distance but not by its rounded distance (the law's own open branch), an overlap past the
//! blow-up guard (which the statistics must record in contact order), and anything that is not
//! a number. The caller sends those to the scalar kernel.

use crate::contact::interface::{pair_kinematics, pair_moments};

/// Contacts per batch: two AVX-512 registers of f64 per quantity (four AVX2 ones, eight SSE2
/// ones). Two registers give the out-of-order core two independent chains through the square
/// root and the divisions: at 50k discs, 8 lanes ran 19.6e6 particle-steps/s, 16 ran 20.6e6 and
/// 32 ran 20.9e6 (best of three or four, benchmarks/engine.py, 1 thread).
pub const LANES: usize = 16;

type L = [f64; LANES];

/// What every lane of a batch shares: the law's friction, the time step and the blow-up
/// guard's overlap fraction.
#[derive(Clone, Copy, Debug)]
pub struct LaneParams {
    pub fric: f64,
    pub dt: f64,
    pub guard: f64,
}

/// The two bodies' kinematics of each lane (a then b).
#[derive(Clone, Copy, Debug, Default)]
pub struct PairKin {
    pub xa: L,
    pub ya: L,
    pub vxa: L,
    pub vya: L,
    pub wa: L,
    pub ra: L,
    pub xb: L,
    pub yb: L,
    pub vxb: L,
    pub vyb: L,
    pub wb: L,
    pub rb: L,
}

/// Inputs of one batch: kinematics and the linear contact state.
#[derive(Clone, Copy, Debug, Default)]
pub struct LaneIn {
    pub kin: PairKin,
    pub kn: L,
    pub ks: L,
    pub fs: L,
}

/// Each lane's contact output (store.rs's ContactOut): the force on body b (on a, its
/// opposite) and the moments on a and on b.
#[derive(Clone, Copy, Debug, Default)]
pub struct Outs {
    pub fx: L,
    pub fy: L,
    pub ma: L,
    pub mb: L,
}

impl Outs {
    /// Lane `k`'s halves for the force `f` on b and the couple `couple` on b, with the lever
    /// arms of `g` (the pair kernel's output expressions).
    #[inline(always)]
    pub fn set(&mut self, k: usize, g: &Geo, f: [f64; 2], couple: f64) {
        self.fx[k] = f[0];
        self.fy[k] = f[1];
        [self.ma[k], self.mb[k]] = pair_moments(g.ca, g.cb, f, couple);
    }

    /// Lane `k` carries nothing: +0.0 in every half, as an open contact's output.
    #[inline(always)]
    pub fn clear(&mut self, k: usize) {
        self.fx[k] = 0.0;
        self.fy[k] = 0.0;
        self.ma[k] = 0.0;
        self.mb[k] = 0.0;
    }
}

/// Results of one batch. For a lane with `fast[k] == false` nothing here is meaningful.
#[derive(Clone, Copy, Debug, Default)]
pub struct LaneOut {
    pub out: Outs,
    /// The state after the step: stored shear force and elastic normal force.
    pub fs: L,
    pub fn_: L,
    /// Friction work this step.
    pub friction: L,
    /// 1.0 where the fast path covers the lane, 0.0 where the scalar kernel must redo it.
    pub fast: L,
}

/// One contact's geometry, as the pair kernel computes it (forces/mod.rs).
#[derive(Clone, Copy, Debug)]
pub struct Geo {
    pub d2: f64,
    pub sum: f64,
    pub d: f64,
    /// Unit normal from a to b (meaningless where `d` is not above 1e-12 `sum`).
    pub n: [f64; 2],
    pub overlap: f64,
    /// Lever arms from each centre to the contact point.
    pub ca: [f64; 2],
    pub cb: [f64; 2],
    /// Relative velocity of b's contact point and relative angular velocity.
    pub dv: [f64; 2],
    pub dw: f64,
    pub r_small: f64,
}

impl Geo {
    /// Whether the fast path covers this geometry: centres apart (the scalar path picks a
    /// fixed normal otherwise) and an overlap within the blow-up guard (false for NaN).
    #[inline(always)]
    pub fn regular(&self, guard: f64) -> bool {
        self.d > 1e-12 * self.sum && self.overlap <= guard * self.r_small
    }
}

/// Lane `k`'s geometry.
#[inline(always)]
pub fn geometry(i: &PairKin, k: usize) -> Geo {
    let (ra, rb) = (i.ra[k], i.rb[k]);
    let dx = i.xb[k] - i.xa[k];
    let dy = i.yb[k] - i.ya[k];
    let d2 = dx * dx + dy * dy;
    let sum = ra + rb;
    let d = d2.sqrt();
    let n = [dx / d, dy / d];
    let overlap = sum - d;
    let (wa, wb) = (i.wa[k], i.wb[k]);
    let va = [i.vxa[k], i.vya[k], wa];
    let (ca, cb, dv) = pair_kinematics(ra, rb, overlap, n, va, [i.vxb[k], i.vyb[k], wb]);
    Geo {
        d2,
        sum,
        d,
        n,
        overlap,
        ca,
        cb,
        dv,
        dw: wb - wa,
        r_small: ra.min(rb),
    }
}

/// What `LinearLaw::force` gives a touching contact (overlap > 0) without dashpots: the
/// force on b, the new shear force, the elastic normal force and the friction work.
#[inline(always)]
pub fn linear_part(
    p: &LaneParams,
    g: &Geo,
    kn: f64,
    ks: f64,
    fs: f64,
) -> ([f64; 2], f64, f64, f64) {
    // Tangent t = (-n_y, n_x).
    let (n, t) = (g.n, [-g.n[1], g.n[0]]);
    let vt = g.dv[0] * t[0] + g.dv[1] * t[1];
    let (fs_new, fn_el, friction) = super::elastic_step(kn, ks, fs, p.fric, g.overlap, vt, p.dt);
    let f = [fn_el * n[0] + fs_new * t[0], fn_el * n[1] + fs_new * t[1]];
    (f, fs_new, fn_el, friction)
}

/// One lane per linear contact. Inlined into the force pass's batch loop, which is compiled
/// once per vector instruction set.
#[inline(always)]
pub fn compute(p: &LaneParams, i: &LaneIn, o: &mut LaneOut) {
    for k in 0..LANES {
        let g = geometry(&i.kin, k);
        // Pair kernel: `d2 >= sum * sum` opens the contact (the linear law is never
        // persistent). A pair that touches by its squared distance but not by its rounded
        // distance takes the law's own open branch: left to the scalar path.
        let open = g.d2 >= g.sum * g.sum;
        let (f, fs_new, fn_el, friction) = linear_part(p, &g, i.kn[k], i.ks[k], i.fs[k]);
        o.fast[k] = if open || g.regular(p.guard) && g.overlap > 0.0 {
            1.0
        } else {
            0.0
        };
        // The linear law has no couple: +0.0, which the scalar path adds, and which turns a
        // -0.0 moment on b into +0.0.
        o.out.set(k, &g, f, 0.0);
        // An open contact carries nothing and forgets its shear force.
        if open {
            o.out.clear(k);
        }
        o.fs[k] = if open { 0.0 } else { fs_new };
        o.fn_[k] = if open { 0.0 } else { fn_el };
        o.friction[k] = if open { 0.0 } else { friction };
    }
}
