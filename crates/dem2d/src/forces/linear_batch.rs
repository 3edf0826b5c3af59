//! The force pass's batch path: chunks of particle pairs that all use one linear law without
//! dashpots (the common case) go `LANES` contacts at a time through the law's batch form
//! (contact/law/linear_lanes.rs), which gives the scalar kernel's results bit for bit.

use super::{pair_kernel, Bodies, ForceStats, PairChunk};
use crate::contact::law::linear_lanes::{self, LaneIn, LaneOut, LaneParams, LANES};
use crate::contact::store::{ContactOut, Half};
use crate::contact::{ContactState, LinearLaw};

impl Bodies<'_> {
    /// `v[idx[i]]` for each lane.
    ///
    /// # Safety
    /// Every index must be below `n` (the length of every slice here).
    #[inline(always)]
    unsafe fn gather(&self, v: &[f64], idx: &[usize; LANES]) -> [f64; LANES] {
        std::array::from_fn(|i| *v.get_unchecked(idx[i]))
    }
}

impl PairChunk<'_> {
    /// A chunk of dashpot-free linear contacts, `LANES` at a time through the batch form of the
    /// law, compiled for the best vector instructions the CPU has. Every variant gives the same
    /// bits: the lanes are independent IEEE operations.
    pub(super) fn linear_lanes(
        &self,
        l: &LinearLaw,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has just been found to support AVX-512F.
                return unsafe { self.linear_lanes_avx512(l, st, out, s) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: as above, for AVX2.
                return unsafe { self.linear_lanes_avx2(l, st, out, s) };
            }
        }
        self.linear_lanes_body(l, st, out, s)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn linear_lanes_avx512(
        &self,
        l: &LinearLaw,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        self.linear_lanes_body(l, st, out, s)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn linear_lanes_avx2(
        &self,
        l: &LinearLaw,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        self.linear_lanes_body(l, st, out, s)
    }

    /// The batch loop. A batch with a bad index or a state of another law (only a corrupt
    /// checkpoint has either), the lanes the fast path does not cover, and the chunk's tail go
    /// through the scalar kernel, in contact order, so the statistics are summed exactly as the
    /// scalar loop sums them.
    #[inline(always)]
    fn linear_lanes_body(
        &self,
        l: &LinearLaw,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        let params = LaneParams {
            fric: l.fric,
            dt: self.dt,
            guard: self.guard,
        };
        let scalar = |k: usize, x: &mut ContactState, o: &mut ContactOut, s: &mut ForceStats| match (
            self.pair(k),
            x,
        ) {
            (Some(pair), ContactState::Linear(x)) => pair_kernel(l, x, &pair, o, s),
            _ => *o = [Half::default(); 2],
        };
        let bodies = self.bodies;
        let mut inp = LaneIn::default();
        let mut res = LaneOut::default();
        let full = st.len() - st.len() % LANES;
        for k0 in (0..full).step_by(LANES) {
            let ids = &self.ids[k0..k0 + LANES];
            let (mut ia, mut ib) = ([0usize; LANES], [0usize; LANES]);
            let mut ok = true;
            for i in 0..LANES {
                let [a, b] = ids[i];
                (ia[i], ib[i]) = (a as usize, b as usize);
                ok &= ia[i] < bodies.n && ib[i] < bodies.n;
            }
            for (i, x) in st[k0..k0 + LANES].iter().enumerate() {
                match x {
                    ContactState::Linear(x) => {
                        (inp.kn[i], inp.ks[i], inp.fs[i]) = (x.kn, x.ks, x.fs);
                    }
                    _ => ok = false,
                }
            }
            if !ok {
                for k in k0..k0 + LANES {
                    scalar(k, &mut st[k], &mut out[k], s);
                }
                continue;
            }
            // SAFETY: every index was checked against the particle count just above.
            unsafe {
                inp.xa = bodies.gather(bodies.x, &ia);
                inp.ya = bodies.gather(bodies.y, &ia);
                inp.vxa = bodies.gather(bodies.vx, &ia);
                inp.vya = bodies.gather(bodies.vy, &ia);
                inp.wa = bodies.gather(bodies.w, &ia);
                inp.ra = bodies.gather(bodies.r, &ia);
                inp.xb = bodies.gather(bodies.x, &ib);
                inp.yb = bodies.gather(bodies.y, &ib);
                inp.vxb = bodies.gather(bodies.vx, &ib);
                inp.vyb = bodies.gather(bodies.vy, &ib);
                inp.wb = bodies.gather(bodies.w, &ib);
                inp.rb = bodies.gather(bodies.r, &ib);
            }
            linear_lanes::compute(&params, &inp, &mut res);
            // Scatter, in contact order.
            for i in 0..LANES {
                let k = k0 + i;
                let (x, o) = (&mut st[k], &mut out[k]);
                match x {
                    ContactState::Linear(x) if res.fast[i] != 0.0 => {
                        x.fs = res.fs[i];
                        x.fn_ = res.fn_[i];
                        *o = [
                            Half {
                                f: [res.afx[i], res.afy[i]],
                                m: res.ma[i],
                            },
                            Half {
                                f: [res.bfx[i], res.bfy[i]],
                                m: res.mb[i],
                            },
                        ];
                        s.friction += res.friction[i];
                        s.active += (x.fn_ > 0.0) as usize;
                    }
                    _ => scalar(k, x, o, s),
                }
            }
        }
        for k in full..st.len() {
            scalar(k, &mut st[k], &mut out[k], s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::law::linear::Stiffness;
    use crate::contact::LinearState;
    use crate::particles::Particles;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// Discs scattered in a small box so that pairs are apart, touching lightly, overlapping
    /// past the guard and (two of them) coincident, moving and spinning at random, plus one
    /// disc at NaN; with every pair within 1.3 radii sums as a linear contact with a random
    /// stored shear force (some of them past the friction limit, some with ks = 0), and a
    /// last contact with an index beyond the particles.
    fn case(seed: u64, n: usize) -> (Particles, Vec<[u32; 2]>, Vec<ContactState>) {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut p = Particles::default();
        for i in 0..n {
            let (mut x, mut y) = (rng.random_range(0.0..6.0), rng.random_range(0.0..6.0));
            if i == 1 {
                (x, y) = (p.x[0], p.y[0]);
            }
            if i == n - 1 {
                x = f64::NAN;
            }
            p.x.push(x);
            p.y.push(y);
            p.vx.push(rng.random_range(-1.0..1.0));
            p.vy.push(rng.random_range(-1.0..1.0));
            p.w.push(rng.random_range(-2.0..2.0));
            p.r.push(rng.random_range(0.5..1.0));
            p.inv_m.push(rng.random_range(0.5..2.0));
        }
        let (mut ids, mut st) = (Vec::new(), Vec::new());
        for a in 0..n {
            for b in a + 1..n {
                let (dx, dy) = (p.x[b] - p.x[a], p.y[b] - p.y[a]);
                let near = (dx * dx + dy * dy).sqrt() < 1.3 * (p.r[a] + p.r[b]);
                if near || b == n - 1 && a + 5 > n {
                    ids.push([a as u32, b as u32]);
                    st.push(ContactState::Linear(LinearState {
                        kn: rng.random_range(1e3..1e4),
                        ks: if rng.random_bool(0.1) { 0.0 } else { 5e3 },
                        fs: rng.random_range(-2e3..2e3),
                        fn_: 0.0,
                    }));
                }
            }
        }
        ids.push([0, n as u32]);
        st.push(ContactState::Linear(LinearState::default()));
        (p, ids, st)
    }

    fn bits(o: &[ContactOut]) -> Vec<u64> {
        o.iter()
            .flat_map(|h| h.iter().flat_map(|h| [h.f[0], h.f[1], h.m]))
            .map(f64::to_bits)
            .collect()
    }

    fn state_bits(st: &[ContactState]) -> Vec<u64> {
        st.iter()
            .flat_map(|s| match s {
                ContactState::Linear(x) => [x.kn, x.ks, x.fs, x.fn_],
                _ => unreachable!(),
            })
            .map(f64::to_bits)
            .collect()
    }

    /// The batch path must give the scalar kernel's results bit for bit: forces, moments,
    /// states and every statistic, including which contact the guard reports.
    #[test]
    fn linear_lanes_match_the_scalar_kernel_bit_for_bit() {
        let law = LinearLaw {
            stiffness: Stiffness::Direct { kn: 1e4, ks: 5e3 },
            fric: 0.4,
            dp_nratio: 0.0,
            dp_sratio: 0.0,
        };
        for seed in 0..20 {
            let (p, ids, st0) = case(seed, 90);
            assert!(ids.len() > 3 * LANES, "{} contacts", ids.len());
            let bodies = Bodies::new(&p);
            let chunk = PairChunk {
                bodies: &bodies,
                ids: &ids,
                start: 0,
                dt: 1e-2,
                guard: 0.3,
            };
            // 0: the scalar kernel; 1: the batch path as dispatched; 2: its x86-64 baseline
            // build; 3: its AVX2 build, where the CPU has AVX2.
            let run = |variant: u8| {
                let mut st = st0.clone();
                let mut out = vec![[Half::default(); 2]; st.len()];
                let mut s = ForceStats::default();
                match variant {
                    0 => chunk.uniform(&law, &mut st, &mut out, &mut s, |x| match x {
                        ContactState::Linear(x) => Some(x),
                        _ => None,
                    }),
                    1 => chunk.linear_lanes(&law, &mut st, &mut out, &mut s),
                    2 => chunk.linear_lanes_body(&law, &mut st, &mut out, &mut s),
                    #[cfg(target_arch = "x86_64")]
                    _ if std::arch::is_x86_feature_detected!("avx2") => {
                        // SAFETY: the CPU supports AVX2.
                        unsafe { chunk.linear_lanes_avx2(&law, &mut st, &mut out, &mut s) }
                    }
                    _ => chunk.linear_lanes_body(&law, &mut st, &mut out, &mut s),
                }
                (st, out, s)
            };
            let (st_a, out_a, s_a) = run(0);
            for variant in 1..4 {
                let (st_b, out_b, s_b) = run(variant);
                let at = format!("seed {seed}, variant {variant}");
                assert_eq!(bits(&out_a), bits(&out_b), "{at}: outputs");
                assert_eq!(state_bits(&st_a), state_bits(&st_b), "{at}: states");
                assert_eq!(s_a.friction.to_bits(), s_b.friction.to_bits(), "{at}");
                assert_eq!(s_a.active, s_b.active, "{at}");
                let (ra, rb) = (s_a.max_overlap_ratio, s_b.max_overlap_ratio);
                assert_eq!(ra.to_bits(), rb.to_bits(), "{at}");
                assert_eq!(s_a.worst_contact, s_b.worst_contact, "{at}");
            }
            // The case covers what it claims to: slipping contacts, open ones, the guard.
            assert!(s_a.friction > 0.0 && s_a.active > 0 && s_a.max_overlap_ratio > 0.3);
            assert!(s_a.active < ids.len() - 1);
        }
    }
}
