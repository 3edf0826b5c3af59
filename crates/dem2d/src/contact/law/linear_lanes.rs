//! The linear law (linear.rs) for several particle-pair contacts at once: the force pass's
//! common case, a chunk of contacts that all use one linear law without dashpots.
//!
//! Each lane performs exactly the IEEE operations of `LinearLaw::force` and of the force pass's
//! pair kernel (forces.rs), in the same order, so every lane's result is the same bit for bit as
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

/// Inputs of one batch: the two bodies' kinematics and the contact state (a then b).
#[derive(Clone, Copy, Debug, Default)]
pub struct LaneIn {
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
    pub kn: L,
    pub ks: L,
    pub fs: L,
}

/// Results of one batch. For a lane with `fast[i] == false` nothing here is meaningful.
#[derive(Clone, Copy, Debug, Default)]
pub struct LaneOut {
    /// The halves of the contact output: force and moment on body a, then on body b.
    pub afx: L,
    pub afy: L,
    pub ma: L,
    pub bfx: L,
    pub bfy: L,
    pub mb: L,
    /// The state after the step: stored shear force and elastic normal force.
    pub fs: L,
    pub fn_: L,
    /// Friction work this step.
    pub friction: L,
    /// 1.0 where the fast path covers the lane, 0.0 where the scalar kernel must redo it.
    pub fast: L,
}

/// One lane per contact. The comments name the scalar expressions each line mirrors. Inlined
/// into the force pass's batch loop, which is compiled once per vector instruction set.
#[inline(always)]
pub fn compute(p: &LaneParams, i: &LaneIn, o: &mut LaneOut) {
    for k in 0..LANES {
        let (ra, rb) = (i.ra[k], i.rb[k]);
        let dx = i.xb[k] - i.xa[k];
        let dy = i.yb[k] - i.ya[k];
        let d2 = dx * dx + dy * dy;
        let sum = ra + rb;
        // Pair kernel: `d2 >= sum * sum` opens the contact (the linear law is never persistent).
        let open = d2 >= sum * sum;
        let d = d2.sqrt();
        let nx = dx / d;
        let ny = dy / d;
        let overlap = sum - d;
        let la = ra - 0.5 * overlap;
        let lb = rb - 0.5 * overlap;
        let (cax, cay) = (la * nx, la * ny);
        let (cbx, cby) = (-lb * nx, -lb * ny);
        let (wa, wb) = (i.wa[k], i.wb[k]);
        let dvx = (i.vxb[k] - wb * cby) - (i.vxa[k] - wa * cay);
        let dvy = (i.vyb[k] + wb * cbx) - (i.vya[k] + wa * cax);
        // LinearLaw::force, tangent t = (-n_y, n_x).
        let (tx, ty) = (-ny, nx);
        let vt = dvx * tx + dvy * ty;
        let (kn, ks) = (i.kn[k], i.ks[k]);
        let fn_el = kn * overlap;
        let fs_trial = i.fs[k] - ks * vt * p.dt;
        let limit = p.fric * fn_el;
        let slip = fs_trial.abs() > limit;
        let fs_new = if slip {
            limit.copysign(fs_trial)
        } else {
            fs_trial
        };
        let friction = if slip && ks > 0.0 {
            limit * (fs_trial.abs() - limit) / ks
        } else {
            0.0
        };
        let fx = fn_el * nx + fs_new * tx;
        let fy = fn_el * ny + fs_new * ty;
        // Pair kernel: moments from the lever arms; the linear law has no couple (+0.0, which
        // the scalar path adds and which turns a -0.0 moment on b into +0.0).
        let ma = -(cax * fy - cay * fx) - 0.0;
        let mb = (cbx * fy - cby * fx) + 0.0;
        let r_small = ra.min(rb);
        let touching = d > 1e-12 * sum && overlap > 0.0 && overlap <= p.guard * r_small;
        o.fast[k] = if open || touching { 1.0 } else { 0.0 };
        // An open contact carries nothing (+0.0 in every half) and forgets its shear force.
        o.afx[k] = if open { 0.0 } else { -fx };
        o.afy[k] = if open { 0.0 } else { -fy };
        o.ma[k] = if open { 0.0 } else { ma };
        o.bfx[k] = if open { 0.0 } else { fx };
        o.bfy[k] = if open { 0.0 } else { fy };
        o.mb[k] = if open { 0.0 } else { mb };
        o.fs[k] = if open { 0.0 } else { fs_new };
        o.fn_[k] = if open { 0.0 } else { fn_el };
        o.friction[k] = if open { 0.0 } else { friction };
    }
}
