//! The particle-pair kernel: one contact's geometry from its two discs, its law's force, and
//! the force and moments it writes into its output slot; and the chunk loops that run it for a
//! chunk of one law or of several.

use super::stats::ForceStats;
use crate::contact::interface::{pair_kinematics, pair_moments};
use crate::contact::store::ContactOut;
use crate::contact::{with_law, ContactLaw, ContactState, Geometry, Law, LawState};
use crate::particles::Particles;
/// One chunk of particle-pair contacts: `ids` are the chunk's, `start` its first index.
pub(super) struct PairChunk<'a> {
    pub(super) bodies: &'a Bodies<'a>,
    pub(super) ids: &'a [[u32; 2]],
    pub(super) start: usize,
    pub(super) dt: f64,
    pub(super) guard: f64,
}

impl PairChunk<'_> {
    /// The bodies of the chunk's contact `k`, or None for an index beyond the particles. The
    /// world keeps every index below the particle count (check_consistency on restore, the
    /// broad phase otherwise); this one test is what lets the kernel's reads skip their
    /// bounds checks.
    #[inline(always)]
    pub(super) fn pair(&self, k: usize) -> Option<PairRef<'_>> {
        let [a, b] = self.ids[k];
        let (a, b) = (a as usize, b as usize);
        (a < self.bodies.n && b < self.bodies.n).then_some(PairRef {
            p: self.bodies,
            a,
            b,
            c: self.start + k,
            dt: self.dt,
            guard: self.guard,
        })
    }

    /// A chunk whose contacts all have law `l` (a contact whose state is of another law, only a
    /// corrupt checkpoint's mismatch, which check_consistency rejects, is left inert).
    #[inline(always)]
    pub(super) fn uniform<L: LawState>(
        &self,
        l: &L,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        for (k, (x, o)) in st.iter_mut().zip(out.iter_mut()).enumerate() {
            match (self.pair(k), L::state_mut(x)) {
                (Some(pair), Some(x)) => pair_kernel(l, x, &pair, o, s),
                _ => *o = ContactOut::default(),
            }
        }
    }

    /// A chunk of several laws: one dispatch per contact; everything below it is compiled
    /// per law.
    pub(super) fn mixed(
        &self,
        laws: &[Law],
        law: &[u16],
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        for (k, (x, o)) in st.iter_mut().zip(out.iter_mut()).enumerate() {
            let Some(pair) = self.pair(k) else {
                *o = ContactOut::default();
                continue;
            };
            with_law!(
                &laws[law[k] as usize],
                x,
                |l, x| pair_kernel(l, x, &pair, o, s),
                *o = ContactOut::default()
            )
        }
    }
}

/// The particle arrays the pair kernel reads, each cut to the particle count `n`.
pub(super) struct Bodies<'a> {
    pub(super) n: usize,
    pub(super) x: &'a [f64],
    pub(super) y: &'a [f64],
    pub(super) vx: &'a [f64],
    pub(super) vy: &'a [f64],
    pub(super) w: &'a [f64],
    pub(super) r: &'a [f64],
    pub(super) inv_m: &'a [f64],
}

/// One particle's values as the pair kernel needs them.
#[derive(Clone, Copy)]
struct Body {
    x: f64,
    y: f64,
    vx: f64,
    vy: f64,
    w: f64,
    r: f64,
    inv_m: f64,
}

impl<'a> Bodies<'a> {
    pub(super) fn new(p: &'a Particles) -> Self {
        let n = p.len();
        Bodies {
            n,
            x: &p.x[..n],
            y: &p.y[..n],
            vx: &p.vx[..n],
            vy: &p.vy[..n],
            w: &p.w[..n],
            r: &p.r[..n],
            inv_m: &p.inv_m[..n],
        }
    }

    /// Particle `i`, which the caller has checked is below `n`.
    #[inline(always)]
    fn get(&self, i: usize) -> Body {
        debug_assert!(i < self.n);
        // SAFETY: every slice has length `n` (cut in `new`) and the caller checked i < n.
        unsafe {
            Body {
                x: *self.x.get_unchecked(i),
                y: *self.y.get_unchecked(i),
                vx: *self.vx.get_unchecked(i),
                vy: *self.vy.get_unchecked(i),
                w: *self.w.get_unchecked(i),
                r: *self.r.get_unchecked(i),
                inv_m: *self.inv_m.get_unchecked(i),
            }
        }
    }
}

/// The bodies of one particle-pair contact (indices already checked against the count).
pub(super) struct PairRef<'a> {
    p: &'a Bodies<'a>,
    a: usize,
    b: usize,
    c: usize,
    dt: f64,
    guard: f64,
}

/// One particle-pair contact with its law known at compile time.
#[inline(always)]
pub(super) fn pair_kernel<L: ContactLaw>(
    lw: &L,
    st: &mut L::State,
    q: &PairRef,
    out: &mut ContactOut,
    s: &mut ForceStats,
) {
    let (pa, pb) = (q.p.get(q.a), q.p.get(q.b));
    let (ra, rb) = (pa.r, pb.r);
    let dx = pb.x - pa.x;
    let dy = pb.y - pa.y;
    let d2 = dx * dx + dy * dy;
    let sum = ra + rb;
    let lim = sum + lw.reach(st, ra, rb);
    if d2 >= lim * lim && !lw.persistent(st) {
        lw.open(st);
        *out = ContactOut::default();
        return;
    }
    let d = d2.sqrt();
    // Two divisions, not one and two products: the specimen genesis outcome (floaters, porosity)
    // depends on the last bits of the trajectory, and with the product form a 1k-disc test specimen
    // ended with 1.4% floaters instead of <= 0.1% (measured when this was written).
    let n = if d > 1e-12 * sum {
        [dx / d, dy / d]
    } else {
        [1.0, 0.0]
    };
    let overlap = sum - d;
    let (wa, wb) = (pa.w, pb.w);
    let (ca, cb, dv) = pair_kinematics(ra, rb, overlap, n, [pa.vx, pa.vy, wa], [pb.vx, pb.vy, wb]);
    let g = Geometry {
        n,
        overlap,
        dv,
        dw: wb - wa,
        ra,
        rb,
        inv_m_sum: pa.inv_m + pb.inv_m,
        dt: q.dt,
    };
    let o = lw.force(&g, st);
    // Moments come from `o.f` only: a central force passes through both centres.
    let f = if lw.central_forces() {
        [o.f[0] + o.f_central[0], o.f[1] + o.f_central[1]]
    } else {
        o.f
    };
    *out = ContactOut {
        f,
        m: pair_moments(ca, cb, o.f, o.couple),
    };
    if let Some(f) = o.failed {
        s.failures.push((q.c, f));
    }
    s.friction += o.friction;
    s.dashpot += o.dashpot;
    s.supplied += o.supplied;
    s.active += lw.active(st) as usize;
    let r_small = ra.min(rb);
    // Smooth joints let discs pass through each other: their overlap is no sign of a
    // blow-up (the law is only asked in this rare branch).
    if overlap > q.guard * r_small
        && overlap / r_small > s.max_overlap_ratio
        && !lw.allows_overlap()
    {
        s.max_overlap_ratio = overlap / r_small;
        s.worst_contact = q.c;
    }
}
