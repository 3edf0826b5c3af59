//! The per-contact force pass. Each contact's force is computed independently from the two
//! bodies' current kinematics and written into the contact's own output slot; the integrator
//! then gathers them per particle in a fixed order. No contact writes to a particle.

use crate::contact::law::linear::lanes::LaneParams;
use crate::contact::law::parallel_bond::lanes::BondParams;
use crate::contact::store::{ContactList, ContactOut};
use crate::contact::{with_each_law, with_law, ContactLaw, Geometry, Law};
use crate::par::map_chunks2;
use crate::particles::Particles;
use crate::walls::Wall;

mod batch;
mod pair;
mod stats;

use pair::{Bodies, PairChunk};
pub use stats::ForceStats;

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
