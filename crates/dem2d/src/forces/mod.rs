//! The per-contact force pass. Each contact's force is computed independently from the two
//! bodies' current kinematics and written into the contact's own output slot; the integrator
//! then gathers them per particle in a fixed order. No contact writes to a particle.

use crate::contact::interface::{pair_kinematics, pair_moments};
use crate::contact::law::linear::lanes::LaneParams;
use crate::contact::law::parallel_bond::lanes::BondParams;
use crate::contact::store::{ContactList, ContactOut};
use crate::contact::{
    with_each_law, with_law, ContactLaw, ContactState, FailureInfo, Geometry, Law, LawState,
};
use crate::par::map_chunks2;
use crate::particles::Particles;
use crate::walls::Wall;

mod batch;

/// Reductions of one force pass, summed in chunk order.
#[derive(Clone, Debug, Default)]
pub struct ForceStats {
    /// Largest overlap divided by the smaller radius of its pair, among the contacts beyond
    /// the blow-up guard's limit (0 when none is).
    pub max_overlap_ratio: f64,
    /// Index of the contact with that overlap.
    pub worst_contact: usize,
    pub friction: f64,
    pub dashpot: f64,
    /// Energy the laws put into contacts with no force's work (`LawOutput::supplied`).
    pub supplied: f64,
    pub active: usize,
    /// Bonds that broke this pass: (contact index, how), in contact order.
    pub failures: Vec<(usize, FailureInfo)>,
}

impl ForceStats {
    fn combine(parts: Vec<ForceStats>) -> ForceStats {
        let mut s = ForceStats::default();
        for p in parts {
            if p.max_overlap_ratio > s.max_overlap_ratio {
                s.max_overlap_ratio = p.max_overlap_ratio;
                s.worst_contact = p.worst_contact;
            }
            s.friction += p.friction;
            s.dashpot += p.dashpot;
            s.supplied += p.supplied;
            s.active += p.active;
            s.failures.extend(p.failures);
        }
        s
    }
}

#[inline]
fn cross(c: [f64; 2], f: [f64; 2]) -> f64 {
    c[0] * f[1] - c[1] * f[0]
}

/// Forces of all particle-particle contacts. `guard` is the overlap (as a fraction of the
/// smaller radius) beyond which a contact is reported in the stats.
pub fn particle_pairs(
    list: &mut ContactList,
    p: &Particles,
    laws: &[Law],
    dt: f64,
    guard: f64,
    parallel: bool,
) -> ForceStats {
    let ContactList {
        ids,
        law,
        state,
        out,
    } = list;
    let (ids, law) = (&ids[..], &law[..]);
    let bodies = Bodies::new(p);
    let parts = map_chunks2(state, out, parallel, |start, st, out| {
        let n = st.len();
        let chunk = PairChunk {
            bodies: &bodies,
            ids: &ids[start..start + n],
            start,
            dt,
            guard,
        };
        let law = &law[start..start + n];
        let mut s = ForceStats::default();
        // A chunk of one law (the usual case) is looked up once, not per contact; the state's
        // variant is still checked per contact, which costs a predictable branch.
        let first = law.first().copied().unwrap_or(0);
        let uniform = law.iter().all(|&l| l == first);
        // Rock without dashpots (every specimen's) goes through the laws' batch forms.
        match laws.get(first as usize).filter(|_| uniform) {
            Some(Law::Linear(l)) if l.dp_nratio == 0.0 && l.dp_sratio == 0.0 => {
                let p = LaneParams {
                    fric: l.fric,
                    dt,
                    guard,
                };
                let b = batch::LinearLanes { law: l, p };
                chunk.lanes(&b, st, out, &mut s)
            }
            Some(Law::ParallelBond(l))
                if l.linear.dp_nratio == 0.0 && l.linear.dp_sratio == 0.0 =>
            {
                let b = batch::BondLanes {
                    law: l,
                    p: LaneParams {
                        fric: l.linear.fric,
                        dt,
                        guard,
                    },
                    b: BondParams::of(l),
                };
                chunk.lanes(&b, st, out, &mut s)
            }
            Some(l) => with_each_law!(l, |l| chunk.uniform(l, st, out, &mut s)),
            None => chunk.mixed(laws, law, st, out, &mut s),
        }
        s
    });
    ForceStats::combine(parts)
}

/// One chunk of particle-pair contacts: `ids` are the chunk's, `start` its first index.
struct PairChunk<'a> {
    bodies: &'a Bodies<'a>,
    ids: &'a [[u32; 2]],
    start: usize,
    dt: f64,
    guard: f64,
}

impl PairChunk<'_> {
    /// The bodies of the chunk's contact `k`, or None for an index beyond the particles. The
    /// world keeps every index below the particle count (check_consistency on restore, the
    /// broad phase otherwise); this one test is what lets the kernel's reads skip their
    /// bounds checks.
    #[inline(always)]
    fn pair(&self, k: usize) -> Option<PairRef<'_>> {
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
    fn uniform<L: LawState>(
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
    fn mixed(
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
struct Bodies<'a> {
    n: usize,
    x: &'a [f64],
    y: &'a [f64],
    vx: &'a [f64],
    vy: &'a [f64],
    w: &'a [f64],
    r: &'a [f64],
    inv_m: &'a [f64],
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
    fn new(p: &'a Particles) -> Self {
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
struct PairRef<'a> {
    p: &'a Bodies<'a>,
    a: usize,
    b: usize,
    c: usize,
    dt: f64,
    guard: f64,
}

/// One particle-pair contact with its law known at compile time.
#[inline(always)]
fn pair_kernel<L: ContactLaw>(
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
    if d2 >= sum * sum && !lw.persistent(st) {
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

/// Forces of all particle-wall contacts (a = wall, b = particle).
pub fn particle_walls(
    list: &mut ContactList,
    p: &Particles,
    walls: &[Wall],
    laws: &[Law],
    dt: f64,
    guard: f64,
    parallel: bool,
) -> ForceStats {
    let ContactList {
        ids,
        law,
        state,
        out,
    } = list;
    let (ids, law) = (&ids[..], &law[..]);
    let parts = map_chunks2(state, out, parallel, |start, st, out| {
        let mut s = ForceStats::default();
        for k in 0..st.len() {
            let c = start + k;
            let [wi, b] = ids[c];
            let q = WallRef {
                p,
                wall: &walls[wi as usize],
                b: b as usize,
                c,
                dt,
                guard,
            };
            with_law!(
                &laws[law[c] as usize],
                &mut st[k],
                |l, x| wall_kernel(l, x, &q, &mut out[k], &mut s),
                out[k] = ContactOut::default()
            )
        }
        s
    });
    ForceStats::combine(parts)
}

/// The bodies of one particle-wall contact.
struct WallRef<'a> {
    p: &'a Particles,
    wall: &'a Wall,
    b: usize,
    c: usize,
    dt: f64,
    guard: f64,
}

/// One particle-wall contact with its law known at compile time.
#[inline(always)]
fn wall_kernel<L: ContactLaw>(
    lw: &L,
    st: &mut L::State,
    q: &WallRef,
    out: &mut ContactOut,
    s: &mut ForceStats,
) {
    let (p, wall, b) = (q.p, q.wall, q.b);
    let rb = p.r[b];
    let c = wall.closest_point(p.x[b], p.y[b]);
    let dx = p.x[b] - c[0];
    let dy = p.y[b] - c[1];
    let d2 = dx * dx + dy * dy;
    if d2 >= rb * rb && !lw.persistent(st) {
        lw.open(st);
        *out = ContactOut::default();
        return;
    }
    let d = d2.sqrt();
    let n = if d > 1e-12 * rb {
        [dx / d, dy / d]
    } else {
        // Centre on the wall line: push along the segment's left normal.
        let (ex, ey) = (wall.p1[0] - wall.p0[0], wall.p1[1] - wall.p0[1]);
        let l = (ex * ex + ey * ey).sqrt();
        [-ey / l, ex / l]
    };
    let overlap = rb - d;
    let lb = rb - 0.5 * overlap;
    let cb = [-lb * n[0], -lb * n[1]];
    let wb = p.w[b];
    let dv = [
        (p.vx[b] - wb * cb[1]) - wall.velocity[0],
        (p.vy[b] + wb * cb[0]) - wall.velocity[1],
    ];
    let g = Geometry {
        n,
        overlap,
        dv,
        dw: wb,
        ra: rb,
        rb,
        inv_m_sum: p.inv_m[b],
        dt: q.dt,
    };
    let o = lw.force(&g, st);
    // Side a, the wall, gets the reaction -f; walls do not rotate.
    *out = ContactOut {
        f: o.f,
        m: [0.0, cross(cb, o.f) + o.couple],
    };
    s.friction += o.friction;
    s.dashpot += o.dashpot;
    s.supplied += o.supplied;
    s.active += lw.active(st) as usize;
    if overlap > q.guard * rb && overlap / rb > s.max_overlap_ratio {
        s.max_overlap_ratio = overlap / rb;
        s.worst_contact = q.c;
    }
}
