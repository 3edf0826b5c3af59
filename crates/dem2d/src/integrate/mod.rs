//! Central-difference integration with local damping (docs/models/linear.md), fused with the
//! per-particle gather of contact forces so that each particle is visited once per step.
//!
//! v(t+dt/2) = v(t-dt/2) + (F + F_d)/m dt,  x(t+dt) = x(t) + v(t+dt/2) dt, and the same for the
//! rotation. Local damping (Cundall 1987): F_d = -alpha |F| sign(v) per degree of freedom, with
//! v the latest (mid-step) velocity.

use crate::contact::adjacency::{Adjacency, Gather};
use crate::contact::store::ContactOut;
use crate::par::{map_items, split_mut};
use crate::particles::{fix, Particles};

mod batch;

#[derive(Clone, Copy, Debug)]
pub struct StepParams {
    pub dt: f64,
    pub local_damping: f64,
    pub gravity: [f64; 2],
    /// Whether any particle carries an applied load (skips three array reads when not).
    pub applied: bool,
    /// Whether to write each particle's resultant force and moment to its arrays. Only the
    /// last step of a call needs them (nothing inside a run reads them): skipping the store
    /// saves 24 bytes written per particle and step. The batch path honours it; the scalar
    /// loop (chunk tails, gravity, applied loads) always stores.
    pub store_forces: bool,
}

/// Reductions of one integration pass, summed in chunk order.
#[derive(Clone, Copy, Debug, Default)]
pub struct IntegrateStats {
    /// Largest squared displacement since the last neighbour-list build.
    pub max_disp2: f64,
    /// First particle whose velocity became non-finite.
    pub nonfinite: Option<usize>,
    /// Work of the local damping forces this step (<= 0).
    pub damping_work: f64,
    /// Work of gravity and of the applied loads this step.
    pub body_work: f64,
    /// Work of the constraints that hold fixed degrees of freedom to their prescribed velocity
    /// (they supply whatever force cancels the resultant: -F . v dt).
    pub constraint_work: f64,
}

/// The mutable per-particle arrays of one chunk.
struct Chunk<'a> {
    start: usize,
    x: &'a mut [f64],
    y: &'a mut [f64],
    vx: &'a mut [f64],
    vy: &'a mut [f64],
    w: &'a mut [f64],
    theta: &'a mut [f64],
    fx: &'a mut [f64],
    fy: &'a mut [f64],
    moment: &'a mut [f64],
}

/// Local damping force -alpha |f| sign(v), with sign(0) = 0. Written without branches: the
/// sign of a velocity component is a coin toss in a packing, and mispredicted branches here
/// cost more than the arithmetic. (copysign then a select: the same bits as multiplying by
/// the sign, in fewer instructions.)
#[inline]
fn damp(f: f64, v: f64, alpha: f64) -> f64 {
    let d = -alpha * f.abs().copysign(v);
    if v == 0.0 {
        0.0
    } else {
        d
    }
}

/// What the gather of a particle's contact forces starts from: its applied load (read only
/// when some particle has one) and its weight.
#[inline(always)]
fn body_force(sp: &StepParams, m: f64, applied: impl FnOnce() -> [f64; 3]) -> [f64; 3] {
    let mut base = [0.0; 3];
    if sp.applied {
        base = applied();
    }
    if sp.gravity != [0.0, 0.0] {
        base[0] += m * sp.gravity[0];
        base[1] += m * sp.gravity[1];
    }
    base
}

/// Write every particle's resultant force and moment from the contact outputs of the last
/// force pass, exactly as a storing integration step writes them (same sums, same order), for
/// a run that stopped on a step that did not store them.
pub fn store_resultants(
    p: &mut Particles,
    adj: &Adjacency,
    pp: &[ContactOut],
    pw: &[ContactOut],
    sp: StepParams,
) {
    let gather = adj.gather(pp, pw);
    for i in 0..p.len() {
        let base = body_force(&sp, p.m[i], || [p.ax[i], p.ay[i], p.am[i]]);
        [p.fx[i], p.fy[i], p.moment[i]] = gather.sum(i, base);
    }
}

/// The read-only per-particle arrays, whole.
struct Fixed<'a> {
    m: &'a [f64],
    inv_m: &'a [f64],
    inv_i: &'a [f64],
    ax: &'a [f64],
    ay: &'a [f64],
    am: &'a [f64],
    fixity: &'a [u8],
    x_ref: &'a [f64],
    y_ref: &'a [f64],
}

/// One chunk's arrays: its own mutable ones and the read-only ones cut to its range, all of
/// the chunk's length `n`, so that indexing by k < n needs no bounds checks (about a sixth of
/// the loop's instructions, by callgrind, were bounds checks before).
struct Rows<'a> {
    n: usize,
    c: Chunk<'a>,
    a: Fixed<'a>,
}

impl<'a> Rows<'a> {
    fn new(c: Chunk<'a>, a: &Fixed<'a>) -> Self {
        let n = c.x.len();
        let r = c.start..c.start + n;
        let a = Fixed {
            m: &a.m[r.clone()],
            inv_m: &a.inv_m[r.clone()],
            inv_i: &a.inv_i[r.clone()],
            ax: &a.ax[r.clone()],
            ay: &a.ay[r.clone()],
            am: &a.am[r.clone()],
            fixity: &a.fixity[r.clone()],
            x_ref: &a.x_ref[r.clone()],
            y_ref: &a.y_ref[r],
        };
        Rows { n, c, a }
    }

    /// Gather and integrate particles `from..n` one at a time, adding to `s`; false if a
    /// velocity became non-finite. `BODY`: whether gravity or applied loads may be present.
    #[inline(always)]
    fn scalar<const BODY: bool>(
        &mut self,
        from: usize,
        gather: &Gather,
        sp: StepParams,
        s: &mut IntegrateStats,
    ) -> bool {
        let dt = sp.dt;
        let alpha = sp.local_damping;
        let [gx, gy] = sp.gravity;
        let gravity = gx != 0.0 || gy != 0.0;
        let n = self.n;
        let (x, y, vx, vy) = (
            &mut self.c.x[..n],
            &mut self.c.y[..n],
            &mut self.c.vx[..n],
            &mut self.c.vy[..n],
        );
        let (w, theta) = (&mut self.c.w[..n], &mut self.c.theta[..n]);
        let (fx, fy, moment) = (
            &mut self.c.fx[..n],
            &mut self.c.fy[..n],
            &mut self.c.moment[..n],
        );
        let (m, inv_m, inv_i) = (&self.a.m[..n], &self.a.inv_m[..n], &self.a.inv_i[..n]);
        let (ax, ay, am) = (&self.a.ax[..n], &self.a.ay[..n], &self.a.am[..n]);
        let (fixity, x_ref, y_ref) = (&self.a.fixity[..n], &self.a.x_ref[..n], &self.a.y_ref[..n]);
        let mut finite = true;
        for k in from..n {
            let base = if BODY {
                body_force(&sp, m[k], || [ax[k], ay[k], am[k]])
            } else {
                [0.0; 3]
            };
            // Gather in the fixed adjacency order: particle pairs, then walls.
            let [f0, f1, mo] = gather.sum(self.c.start + k, base);
            fx[k] = f0;
            fy[k] = f1;
            moment[k] = mo;
            let fixed = fixity[k];
            // Damping forces of the free degrees of freedom (0 for fixed ones), and the
            // constraint work of the fixed ones (their velocity stays as prescribed).
            let (mut fdx, mut fdy, mut md) = (0.0, 0.0, 0.0);
            let mut constraint = 0.0;
            if fixed & fix::X == 0 {
                fdx = damp(f0, vx[k], alpha);
                vx[k] += (f0 + fdx) * inv_m[k] * dt;
            } else {
                constraint -= f0 * vx[k];
            }
            if fixed & fix::Y == 0 {
                fdy = damp(f1, vy[k], alpha);
                vy[k] += (f1 + fdy) * inv_m[k] * dt;
            } else {
                constraint -= f1 * vy[k];
            }
            if fixed & fix::ROT == 0 {
                md = damp(mo, w[k], alpha);
                w[k] += (mo + md) * inv_i[k] * dt;
            } else {
                constraint -= mo * w[k];
            }
            if fixed != 0 {
                s.constraint_work += constraint * dt;
            }
            s.damping_work += (fdx * vx[k] + fdy * vy[k] + md * w[k]) * dt;
            x[k] += vx[k] * dt;
            y[k] += vy[k] * dt;
            theta[k] += w[k] * dt;
            if BODY {
                let mut p = 0.0;
                if gravity {
                    p += m[k] * (gx * vx[k] + gy * vy[k]);
                }
                if sp.applied {
                    p += ax[k] * vx[k] + ay[k] * vy[k] + am[k] * w[k];
                }
                s.body_work += p * dt;
            }
            // Summed, not branched on: NaN or infinity anywhere makes the sum non-finite.
            finite &= (vx[k] + vy[k] + w[k]).is_finite();
            let ddx = x[k] - x_ref[k];
            let ddy = y[k] - y_ref[k];
            let d2 = ddx * ddx + ddy * ddy;
            // A plain comparison, not f64::max (whose NaN rules cost a dozen instructions): a
            // NaN here comes only from a non-finite position, which `finite` reports, since a
            // particle's reference is set by the rebuild that every new particle forces.
            if d2 > s.max_disp2 {
                s.max_disp2 = d2;
            }
        }
        finite
    }

    /// The chunk's statistics once `finite` is known: the first non-finite particle, if any.
    fn finish(&self, finite: bool, mut s: IntegrateStats) -> IntegrateStats {
        if !finite {
            // Rare: find the first offender for the message.
            let (vx, vy, w) = (&self.c.vx, &self.c.vy, &self.c.w);
            s.nonfinite = (0..self.n)
                .find(|&k| !(vx[k].is_finite() && vy[k].is_finite() && w[k].is_finite()))
                .map(|k| self.c.start + k);
        }
        s
    }
}

/// Gather and integrate one chunk. `BODY`: whether gravity or applied loads may be present;
/// without them the chunk goes through the batch path, which gives the same bits.
fn chunk<const BODY: bool>(c: Chunk, a: &Fixed, gather: &Gather, sp: StepParams) -> IntegrateStats {
    let mut rows = Rows::new(c, a);
    let mut s = IntegrateStats::default();
    let finite = if BODY {
        rows.scalar::<true>(0, gather, sp, &mut s)
    } else {
        rows.batched(gather, sp, &mut s)
    };
    rows.finish(finite, s)
}

/// The particle arrays as the integration uses them: the mutable ones as one chunk from 0, and
/// the read-only ones.
fn parts(p: &mut Particles) -> (Chunk<'_>, Fixed<'_>) {
    let Particles {
        x,
        y,
        vx,
        vy,
        w,
        theta,
        m,
        inv_m,
        inv_i,
        fx,
        fy,
        moment,
        ax,
        ay,
        am,
        fixity,
        x_ref,
        y_ref,
        ..
    } = p;
    let c = Chunk {
        start: 0,
        x,
        y,
        vx,
        vy,
        w,
        theta,
        fx,
        fy,
        moment,
    };
    let a = Fixed {
        m,
        inv_m,
        inv_i,
        ax,
        ay,
        am,
        fixity,
        x_ref,
        y_ref,
    };
    (c, a)
}

pub fn integrate(
    p: &mut Particles,
    adj: &Adjacency,
    pp: &[ContactOut],
    pw: &[ContactOut],
    sp: StepParams,
    parallel: bool,
) -> IntegrateStats {
    let (whole, fixed) = parts(p);
    let Chunk {
        x,
        y,
        vx,
        vy,
        w,
        theta,
        fx,
        fy,
        moment,
        ..
    } = whole;
    let mut chunks = Vec::new();
    let mut start = 0;
    let parts = [
        split_mut(x),
        split_mut(y),
        split_mut(vx),
        split_mut(vy),
        split_mut(w),
        split_mut(theta),
        split_mut(fx),
        split_mut(fy),
        split_mut(moment),
    ];
    let [xs, ys, vxs, vys, ws, ths, fxs, fys, ms] = parts;
    for ((((((((x, y), vx), vy), w), theta), fx), fy), moment) in xs
        .into_iter()
        .zip(ys)
        .zip(vxs)
        .zip(vys)
        .zip(ws)
        .zip(ths)
        .zip(fxs)
        .zip(fys)
        .zip(ms)
    {
        let len = x.len();
        chunks.push(Chunk {
            start,
            x,
            y,
            vx,
            vy,
            w,
            theta,
            fx,
            fy,
            moment,
        });
        start += len;
    }
    let gather = adj.gather(pp, pw);
    let body = sp.applied || sp.gravity != [0.0, 0.0];
    let results = map_items(chunks, parallel, |c: Chunk| {
        // Compiled twice: the common case (no gravity, no applied loads) skips their terms.
        if body {
            chunk::<true>(c, &fixed, &gather, sp)
        } else {
            chunk::<false>(c, &fixed, &gather, sp)
        }
    });
    let mut s = IntegrateStats::default();
    for r in results {
        s.max_disp2 = s.max_disp2.max(r.max_disp2);
        if s.nonfinite.is_none() {
            s.nonfinite = r.nonfinite;
        }
        s.damping_work += r.damping_work;
        s.body_work += r.body_work;
        s.constraint_work += r.constraint_work;
    }
    s
}
