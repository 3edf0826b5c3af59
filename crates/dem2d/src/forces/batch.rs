//! The force pass's batch path: a chunk of particle pairs that all use one linear law, or one
//! parallel bond law, without dashpots (the usual specimen) goes `LANES` contacts at a time
//! through the law's batch form (contact/law/linear/lanes.rs, parallel_bond/lanes.rs), which
//! gives the scalar kernel's results bit for bit. One driver serves both: gather the lanes,
//! compute them, and scatter them in contact order, sending the lanes the batch form does not
//! cover to the scalar kernel, so the statistics are summed exactly as the scalar loop sums
//! them.

use super::pair::{pair_kernel, Bodies, PairChunk};
use super::stats::ForceStats;
use crate::contact::law::linear::lanes::{
    self as linear_lanes, LaneIn, LaneOut, LaneParams, PairKin, LANES,
};
use crate::contact::law::parallel_bond::lanes::{
    self as parallel_bond_lanes, BondIn, BondOut, BondParams,
};
use crate::contact::store::ContactOut;
use crate::contact::{ContactLaw, ContactState, LawState, LinearLaw, ParallelBondLaw};
use crate::isa::{self, Isa};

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

/// A law's batch form, as the batch loop drives it.
pub(super) trait LaneLaw {
    type Law: LawState;
    type In: Default;
    type Out: Default;
    fn law(&self) -> &Self::Law;
    /// Put lane `i`'s contact state into `inp`; false for a state of another law.
    fn load(x: &ContactState, i: usize, inp: &mut Self::In) -> bool;
    fn kin(inp: &mut Self::In) -> &mut PairKin;
    fn compute(&self, inp: &Self::In, res: &mut Self::Out);
    /// Whether the batch form covers lane `i`; if so, [`LaneLaw::store`] writes it.
    fn fast(res: &Self::Out, i: usize) -> bool;
    /// Write lane `i`'s state, output and statistics (its state is the one loaded); whether
    /// the contact is active is the law's to say, as in the scalar kernel.
    fn store(
        &self,
        res: &Self::Out,
        i: usize,
        x: &mut ContactState,
        o: &mut ContactOut,
        s: &mut ForceStats,
    );
}

/// The output of lane `i`.
#[inline(always)]
fn output(h: &linear_lanes::Outs, i: usize) -> ContactOut {
    ContactOut {
        f: [h.fx[i], h.fy[i]],
        m: [h.ma[i], h.mb[i]],
    }
}

/// The linear law's batch form (dashpot-free).
pub(super) struct LinearLanes<'a> {
    pub law: &'a LinearLaw,
    pub p: LaneParams,
}

impl LaneLaw for LinearLanes<'_> {
    type Law = LinearLaw;
    type In = LaneIn;
    type Out = LaneOut;
    fn law(&self) -> &LinearLaw {
        self.law
    }
    #[inline(always)]
    fn load(x: &ContactState, i: usize, inp: &mut LaneIn) -> bool {
        match x {
            ContactState::Linear(x) => {
                (inp.kn[i], inp.ks[i], inp.fs[i]) = (x.kn, x.ks, x.fs);
                true
            }
            _ => false,
        }
    }
    #[inline(always)]
    fn kin(inp: &mut LaneIn) -> &mut PairKin {
        &mut inp.kin
    }
    #[inline(always)]
    fn compute(&self, inp: &LaneIn, res: &mut LaneOut) {
        linear_lanes::compute(&self.p, inp, res)
    }
    #[inline(always)]
    fn fast(res: &LaneOut, i: usize) -> bool {
        res.fast[i] != 0.0
    }
    #[inline(always)]
    fn store(
        &self,
        res: &LaneOut,
        i: usize,
        x: &mut ContactState,
        o: &mut ContactOut,
        s: &mut ForceStats,
    ) {
        if let ContactState::Linear(x) = x {
            (x.fs, x.fn_) = (res.fs[i], res.fn_[i]);
            *o = output(&res.out, i);
            s.friction += res.friction[i];
            s.active += self.law.active(x) as usize;
        }
    }
}

/// The parallel bond's batch form (its linear part dashpot-free).
pub(super) struct BondLanes<'a> {
    pub law: &'a ParallelBondLaw,
    pub p: LaneParams,
    pub b: BondParams,
}

impl LaneLaw for BondLanes<'_> {
    type Law = ParallelBondLaw;
    type In = BondIn;
    type Out = BondOut;
    fn law(&self) -> &ParallelBondLaw {
        self.law
    }
    #[inline(always)]
    fn load(x: &ContactState, i: usize, inp: &mut BondIn) -> bool {
        let ContactState::ParallelBond(x) = x else {
            return false;
        };
        (inp.kn[i], inp.ks[i], inp.fs[i]) = (x.lin.kn, x.lin.ks, x.lin.fs);
        let b = x.bond.as_deref().copied().unwrap_or_default();
        inp.bonded[i] = if x.bond.is_some() { 1.0 } else { 0.0 };
        (inp.radius[i], inp.kn_b[i], inp.ks_b[i]) = (b.radius, b.kn_b, b.ks_b);
        (inp.fn_b[i], inp.fs_b[i], inp.m_b[i]) = (b.fn_b, b.fs_b, b.m_b);
        true
    }
    #[inline(always)]
    fn kin(inp: &mut BondIn) -> &mut PairKin {
        &mut inp.kin
    }
    #[inline(always)]
    fn compute(&self, inp: &BondIn, res: &mut BondOut) {
        parallel_bond_lanes::compute(&self.p, &self.b, inp, res)
    }
    #[inline(always)]
    fn fast(res: &BondOut, i: usize) -> bool {
        res.fast[i] != 0.0
    }
    #[inline(always)]
    fn store(
        &self,
        res: &BondOut,
        i: usize,
        x: &mut ContactState,
        o: &mut ContactOut,
        s: &mut ForceStats,
    ) {
        if let ContactState::ParallelBond(x) = x {
            (x.lin.fs, x.lin.fn_) = (res.fs[i], res.fn_[i]);
            if let Some(b) = x.bond.as_deref_mut() {
                (b.fn_b, b.fs_b, b.m_b) = (res.fn_b[i], res.fs_b[i], res.m_b[i]);
            }
            *o = output(&res.out, i);
            s.friction += res.friction[i];
            s.active += self.law.active(x) as usize;
        }
    }
}

impl PairChunk<'_> {
    /// The chunk through `b`'s batch form, compiled for the best vector instructions the CPU
    /// has. Every variant gives the same bits: the lanes are independent IEEE operations.
    pub(super) fn lanes<B: LaneLaw>(
        &self,
        b: &B,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        match isa::best() {
            // SAFETY (both): isa::best found the CPU supports the instruction set.
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { self.lanes_avx512(b, st, out, s) },
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { self.lanes_avx2(b, st, out, s) },
            _ => self.lanes_body(b, st, out, s),
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn lanes_avx512<B: LaneLaw>(
        &self,
        b: &B,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        self.lanes_body(b, st, out, s)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn lanes_avx2<B: LaneLaw>(
        &self,
        b: &B,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        self.lanes_body(b, st, out, s)
    }

    /// The batch loop. A batch with a bad index or a state of another law (only a corrupt
    /// checkpoint has either) goes wholly through the scalar kernel, which leaves such a
    /// contact inert; so do the chunk's tail and the lanes the batch form does not cover.
    #[inline(always)]
    fn lanes_body<B: LaneLaw>(
        &self,
        b: &B,
        st: &mut [ContactState],
        out: &mut [ContactOut],
        s: &mut ForceStats,
    ) {
        let scalar = |k: usize, x: &mut ContactState, o: &mut ContactOut, s: &mut ForceStats| match (
            self.pair(k),
            B::Law::state_mut(x),
        ) {
            (Some(pair), Some(x)) => pair_kernel(b.law(), x, &pair, o, s),
            _ => *o = ContactOut::default(),
        };
        let bodies = self.bodies;
        let mut inp = B::In::default();
        let mut res = B::Out::default();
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
                ok &= B::load(x, i, &mut inp);
            }
            if !ok {
                for k in k0..k0 + LANES {
                    scalar(k, &mut st[k], &mut out[k], s);
                }
                continue;
            }
            let kin = B::kin(&mut inp);
            // SAFETY: every index was checked against the particle count just above.
            unsafe {
                kin.xa = bodies.gather(bodies.x, &ia);
                kin.ya = bodies.gather(bodies.y, &ia);
                kin.vxa = bodies.gather(bodies.vx, &ia);
                kin.vya = bodies.gather(bodies.vy, &ia);
                kin.wa = bodies.gather(bodies.w, &ia);
                kin.ra = bodies.gather(bodies.r, &ia);
                kin.xb = bodies.gather(bodies.x, &ib);
                kin.yb = bodies.gather(bodies.y, &ib);
                kin.vxb = bodies.gather(bodies.vx, &ib);
                kin.vyb = bodies.gather(bodies.vy, &ib);
                kin.wb = bodies.gather(bodies.w, &ib);
                kin.rb = bodies.gather(bodies.r, &ib);
            }
            b.compute(&inp, &mut res);
            // Scatter, in contact order.
            for i in 0..LANES {
                let k = k0 + i;
                if B::fast(&res, i) {
                    b.store(&res, i, &mut st[k], &mut out[k], s);
                } else {
                    scalar(k, &mut st[k], &mut out[k], s);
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
    use crate::contact::law::parallel_bond::{Bond, BondStiffness};
    use crate::contact::{LinearState, ParallelBondState};
    use crate::particles::Particles;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// Discs scattered in a small box so that pairs are apart, touching lightly, overlapping
    /// past the guard and (two of them) coincident, moving and spinning at random, plus one
    /// disc at NaN; every pair within 1.3 radii sums is a contact with a random linear state
    /// (stored shear force sometimes past the friction limit, ks = 0 in a tenth), and a last
    /// contact has an index beyond the particles.
    fn case(seed: u64, n: usize) -> (Particles, Vec<[u32; 2]>, Vec<LinearState>) {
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
                    st.push(LinearState {
                        kn: rng.random_range(1e3..1e4),
                        ks: if rng.random_bool(0.1) { 0.0 } else { 5e3 },
                        fs: rng.random_range(-2e3..2e3),
                        fn_: 0.0,
                    });
                }
            }
        }
        ids.push([0, n as u32]);
        st.push(LinearState::default());
        (p, ids, st)
    }

    /// The bits of a number, every NaN as one: which NaN an operation on NaNs returns depends
    /// on the order of its operands, which the compiler may pick differently in each build (the
    /// disc at NaN meets the scalar kernel inlined into the AVX-512 loop and on its own). A NaN
    /// stops any run at the blow-up guard, so only finite results must match bit for bit.
    fn to_bits(x: f64) -> u64 {
        if x.is_nan() {
            f64::NAN.to_bits()
        } else {
            x.to_bits()
        }
    }

    fn bits(o: &[ContactOut]) -> Vec<u64> {
        o.iter()
            .flat_map(|o| [o.f[0], o.f[1], o.m[0], o.m[1]])
            .map(to_bits)
            .collect()
    }

    /// Every number of every state, as bits (a missing bond as one marker).
    fn state_bits(st: &[ContactState]) -> Vec<u64> {
        let lin = |x: &LinearState| [x.kn, x.ks, x.fs, x.fn_].map(to_bits).to_vec();
        st.iter()
            .flat_map(|s| match s {
                ContactState::Linear(x) => lin(x),
                ContactState::ParallelBond(x) => {
                    let mut v = lin(&x.lin);
                    match x.bond.as_deref() {
                        Some(b) => {
                            v.extend([b.radius, b.kn_b, b.ks_b, b.fn_b, b.fs_b, b.m_b].map(to_bits))
                        }
                        None => v.push(u64::MAX),
                    }
                    v
                }
                _ => unreachable!(),
            })
            .collect()
    }

    /// The failures of a pass as (contact, mode, bits of every number): NaN compares too.
    fn failure_bits(s: &ForceStats) -> Vec<(usize, bool, [u64; 4])> {
        let f = |f: &crate::contact::FailureInfo| {
            [f.normal_stress, f.shear_stress, f.width, f.energy].map(to_bits)
        };
        let tension = |f: &crate::contact::FailureInfo| f.mode == crate::CrackMode::Tension;
        s.failures
            .iter()
            .map(|(c, x)| (*c, tension(x), f(x)))
            .collect()
    }

    /// The batch path, as dispatched and in each of its builds, must give the scalar kernel's
    /// results bit for bit: forces, moments, states and every statistic, including which
    /// contact the guard reports and which bonds break.
    fn check<B: LaneLaw>(
        b: &B,
        p: &Particles,
        ids: &[[u32; 2]],
        st0: &[ContactState],
    ) -> ForceStats {
        assert!(ids.len() > 3 * LANES, "{} contacts", ids.len());
        let bodies = Bodies::new(p);
        let chunk = PairChunk {
            bodies: &bodies,
            ids,
            start: 0,
            dt: 1e-2,
            guard: 0.3,
        };
        // 0: the scalar kernel; 1: the batch path as dispatched; 2: its x86-64 baseline
        // build; 3: its AVX2 build, where the CPU has AVX2.
        let run = |variant: u8| {
            let mut st = st0.to_vec();
            let mut out = vec![ContactOut::default(); st.len()];
            let mut s = ForceStats::default();
            match variant {
                0 => chunk.uniform(b.law(), &mut st, &mut out, &mut s),
                1 => chunk.lanes(b, &mut st, &mut out, &mut s),
                #[cfg(target_arch = "x86_64")]
                3 if std::arch::is_x86_feature_detected!("avx2") => {
                    // SAFETY: the CPU supports AVX2.
                    unsafe { chunk.lanes_avx2(b, &mut st, &mut out, &mut s) }
                }
                _ => chunk.lanes_body(b, &mut st, &mut out, &mut s),
            }
            (st, out, s)
        };
        let (st_a, out_a, s_a) = run(0);
        for variant in 1..4 {
            let (st_b, out_b, s_b) = run(variant);
            let at = format!("variant {variant}");
            assert_eq!(bits(&out_a), bits(&out_b), "{at}: outputs");
            assert_eq!(state_bits(&st_a), state_bits(&st_b), "{at}: states");
            assert_eq!(to_bits(s_a.friction), to_bits(s_b.friction), "{at}");
            assert_eq!(to_bits(s_a.dashpot), to_bits(s_b.dashpot), "{at}");
            assert_eq!(s_a.active, s_b.active, "{at}");
            let (ra, rb) = (s_a.max_overlap_ratio, s_b.max_overlap_ratio);
            assert_eq!(to_bits(ra), to_bits(rb), "{at}");
            assert_eq!(s_a.worst_contact, s_b.worst_contact, "{at}");
            assert!(failure_bits(&s_a) == failure_bits(&s_b), "{at}: failures");
        }
        // The case covers what it claims to: slipping contacts, open ones, the guard.
        assert!(s_a.friction > 0.0 && s_a.active > 0 && s_a.max_overlap_ratio > 0.3);
        assert!(s_a.active < ids.len() - 1);
        s_a
    }

    fn linear_law() -> LinearLaw {
        LinearLaw {
            stiffness: Stiffness::Direct { kn: 1e4, ks: 5e3 },
            fric: 0.4,
            dp_nratio: 0.0,
            dp_sratio: 0.0,
        }
    }

    fn params(fric: f64) -> LaneParams {
        LaneParams {
            fric,
            dt: 1e-2,
            guard: 0.3,
        }
    }

    #[test]
    fn linear_lanes_match_the_scalar_kernel_bit_for_bit() {
        let law = linear_law();
        for seed in 0..20 {
            let (p, ids, lin) = case(seed, 90);
            let st: Vec<_> = lin.into_iter().map(ContactState::Linear).collect();
            check(
                &LinearLanes {
                    law: &law,
                    p: params(law.fric),
                },
                &p,
                &ids,
                &st,
            );
        }
    }

    /// Two thirds of the contacts bonded, with bond forces and moments drawn around the
    /// strengths, so that some bonds break in tension, some in shear and most hold; bonded
    /// pairs that are apart keep their bond force.
    #[test]
    fn parallel_bond_lanes_match_the_scalar_kernel_bit_for_bit() {
        let law = ParallelBondLaw {
            linear: linear_law(),
            bond: BondStiffness::Direct { kn: 1e4, ks: 4e3 },
            pb_ten: 1e3,
            pb_coh: 1.5e3,
            pb_fa: 20f64.to_radians(),
            pb_mcf: 0.5,
            pb_rmul: 1.0,
        };
        let b = BondLanes {
            law: &law,
            p: params(law.linear.fric),
            b: BondParams::of(&law),
        };
        let (mut tension, mut shear) = (0, 0);
        for seed in 0..20 {
            let (p, ids, lin) = case(seed, 90);
            let mut rng = Pcg64::seed_from_u64(1000 + seed);
            let st: Vec<_> = lin
                .into_iter()
                .map(|lin| {
                    let bond = rng.random_bool(0.67).then(|| {
                        let radius = rng.random_range(0.3..0.8);
                        let a = 2.0 * radius;
                        Box::new(Bond {
                            radius,
                            kn_b: 1e4,
                            ks_b: 4e3,
                            fn_b: rng.random_range(-1.2..1.0) * law.pb_ten * a,
                            fs_b: rng.random_range(-1.2..1.2) * law.pb_coh * a,
                            m_b: rng.random_range(-0.1..0.1) * law.pb_ten * radius * radius,
                        })
                    });
                    ContactState::ParallelBond(ParallelBondState { lin, bond })
                })
                .collect();
            let s = check(&b, &p, &ids, &st);
            for (_, f) in &s.failures {
                match f.mode {
                    crate::CrackMode::Tension => tension += 1,
                    crate::CrackMode::Shear => shear += 1,
                }
            }
        }
        assert!(
            tension > 0 && shear > 0,
            "{tension} tension, {shear} shear failures"
        );
    }
}
