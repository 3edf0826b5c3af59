//! The integration's batch path for chunks without gravity or applied loads (every lab test):
//! `LANES` particles at a time, each lane doing the scalar loop's IEEE operations in the same
//! order, so the same bits. The gather of each particle's contact forces stays scalar (vector
//! gathers of the contact outputs measured slower than scalar loads on this CPU); after it,
//! branches become selects and the chunk's sums (damping and constraint work, largest
//! displacement) are kept per lane and added in particle order after each batch, exactly as the
//! scalar loop adds them, so the compiler turns the lanes into vector instructions, compiled
//! for AVX-512, AVX2 or the x86-64 baseline at run time. About 20% fewer instructions than the
//! scalar loop (callgrind, AVX2) and 3-5% faster steps at 10k and 50k discs.

use super::{damp, IntegrateStats, Rows, StepParams};
use crate::contact::adjacency::Gather;
use crate::isa::{self, Isa};
use crate::particles::fix;

/// Particles per batch (two AVX-512 registers of f64 per quantity, as in the force pass).
const LANES: usize = 16;

/// The batch of `LANES` values starting at `k0`.
#[inline(always)]
fn lanes(v: &mut [f64], k0: usize) -> &mut [f64; LANES] {
    (&mut v[k0..k0 + LANES]).try_into().expect("LANES long")
}

impl Rows<'_> {
    /// Gather and integrate the whole chunk, adding to `s`; false if a velocity became
    /// non-finite.
    pub(super) fn batched(
        &mut self,
        gather: &Gather,
        sp: StepParams,
        s: &mut IntegrateStats,
    ) -> bool {
        match isa::best() {
            // SAFETY (both): isa::best found the CPU supports the instruction set.
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { self.batched_avx512(gather, sp, s) },
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { self.batched_avx2(gather, sp, s) },
            _ => self.batched_body(gather, sp, s),
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn batched_avx512(
        &mut self,
        gather: &Gather,
        sp: StepParams,
        s: &mut IntegrateStats,
    ) -> bool {
        self.batched_body(gather, sp, s)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn batched_avx2(
        &mut self,
        gather: &Gather,
        sp: StepParams,
        s: &mut IntegrateStats,
    ) -> bool {
        self.batched_body(gather, sp, s)
    }

    #[inline(always)]
    fn batched_body(&mut self, gather: &Gather, sp: StepParams, s: &mut IntegrateStats) -> bool {
        let n = self.n;
        let full = n - n % LANES;
        let mut finite = true;
        for k0 in (0..full).step_by(LANES) {
            let r = k0..k0 + LANES;
            // The gather stays scalar, one particle at a time (vector gathers of the outputs
            // were slower on this CPU).
            let (mut f0, mut f1, mut mo) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for l in 0..LANES {
                [f0[l], f1[l], mo[l]] = gather.sum(self.c.start + k0 + l, [0.0; 3]);
            }
            if sp.store_forces {
                (
                    *lanes(self.c.fx, k0),
                    *lanes(self.c.fy, k0),
                    *lanes(self.c.moment, k0),
                ) = (f0, f1, mo);
            }
            let fixity: [u8; LANES] = self.a.fixity[r.clone()].try_into().expect("LANES long");
            let copy = |v: &[f64]| -> [f64; LANES] { v[r.clone()].try_into().expect("LANES long") };
            // The batch is copied into local arrays, which the compiler knows alias nothing, so
            // that it vectorizes the lanes (with the chunk's slices themselves it did not).
            let b = Batch {
                f: [f0, f1, mo],
                v: [copy(self.c.vx), copy(self.c.vy), copy(self.c.w)],
                x: [copy(self.c.x), copy(self.c.y), copy(self.c.theta)],
                inv_m: copy(self.a.inv_m),
                inv_i: copy(self.a.inv_i),
                x_ref: [copy(self.a.x_ref), copy(self.a.y_ref)],
                fixity,
            };
            let o = b.step(sp.dt, sp.local_damping);
            (
                *lanes(self.c.vx, k0),
                *lanes(self.c.vy, k0),
                *lanes(self.c.w, k0),
            ) = (o.v[0], o.v[1], o.v[2]);
            (
                *lanes(self.c.x, k0),
                *lanes(self.c.y, k0),
                *lanes(self.c.theta, k0),
            ) = (o.x[0], o.x[1], o.x[2]);
            let (damping, constraint, d2, fin) = (o.damping, o.constraint, o.d2, o.finite);
            // The chunk's sums, in particle order, as the scalar loop makes them.
            for l in 0..LANES {
                if fixity[l] != 0 {
                    s.constraint_work += constraint[l];
                }
                s.damping_work += damping[l];
                if d2[l] > s.max_disp2 {
                    s.max_disp2 = d2[l];
                }
                finite &= fin[l];
            }
        }
        finite &= self.scalar::<false>(full, gather, sp, s);
        finite
    }
}

/// One batch's inputs: forces (x, y, moment), velocities (x, y, rotation), positions (x, y,
/// angle), inverse masses, reference positions and fixity bits.
struct Batch {
    f: [[f64; LANES]; 3],
    v: [[f64; LANES]; 3],
    x: [[f64; LANES]; 3],
    inv_m: [f64; LANES],
    inv_i: [f64; LANES],
    x_ref: [[f64; LANES]; 2],
    fixity: [u8; LANES],
}

/// One batch's results: new velocities and positions, and each particle's terms of the
/// chunk's sums.
struct Stepped {
    v: [[f64; LANES]; 3],
    x: [[f64; LANES]; 3],
    damping: [f64; LANES],
    constraint: [f64; LANES],
    d2: [f64; LANES],
    finite: [bool; LANES],
}

impl Batch {
    /// The scalar loop's step for each lane (Rows::scalar without body forces).
    #[inline(always)]
    fn step(&self, dt: f64, alpha: f64) -> Stepped {
        let mut o = Stepped {
            v: self.v,
            x: self.x,
            damping: [0.0; LANES],
            constraint: [0.0; LANES],
            d2: [0.0; LANES],
            finite: [true; LANES],
        };
        let [f0, f1, mo] = &self.f;
        let [vx, vy, w] = &mut o.v;
        let [x, y, theta] = &mut o.x;
        let (inv_m, inv_i) = (&self.inv_m, &self.inv_i);
        for l in 0..LANES {
            let fixed = self.fixity[l];
            let (free_x, free_y, free_r) = (
                fixed & fix::X == 0,
                fixed & fix::Y == 0,
                fixed & fix::ROT == 0,
            );
            // A free degree of freedom is damped and moves; a fixed one keeps its velocity
            // and adds to the constraint work (which starts at 0.0).
            let fdx = if free_x {
                damp(f0[l], vx[l], alpha)
            } else {
                0.0
            };
            let fdy = if free_y {
                damp(f1[l], vy[l], alpha)
            } else {
                0.0
            };
            let md = if free_r {
                damp(mo[l], w[l], alpha)
            } else {
                0.0
            };
            let c = if free_x { 0.0 } else { 0.0 - f0[l] * vx[l] };
            let c = if free_y { c } else { c - f1[l] * vy[l] };
            let c = if free_r { c } else { c - mo[l] * w[l] };
            o.constraint[l] = c * dt;
            let (vx0, vy0, w0) = (vx[l], vy[l], w[l]);
            vx[l] = if free_x {
                vx0 + (f0[l] + fdx) * inv_m[l] * dt
            } else {
                vx0
            };
            vy[l] = if free_y {
                vy0 + (f1[l] + fdy) * inv_m[l] * dt
            } else {
                vy0
            };
            w[l] = if free_r {
                w0 + (mo[l] + md) * inv_i[l] * dt
            } else {
                w0
            };
            o.damping[l] = (fdx * vx[l] + fdy * vy[l] + md * w[l]) * dt;
            x[l] += vx[l] * dt;
            y[l] += vy[l] * dt;
            theta[l] += w[l] * dt;
            o.finite[l] = (vx[l] + vy[l] + w[l]).is_finite();
            let (ddx, ddy) = (x[l] - self.x_ref[0][l], y[l] - self.x_ref[1][l]);
            o.d2[l] = ddx * ddx + ddy * ddy;
        }
        o
    }
}

#[cfg(test)]
mod tests {
    use super::super::{parts, store_resultants};
    use super::*;
    use crate::contact::adjacency::Adjacency;
    use crate::contact::store::{ContactList, ContactOut};
    use crate::contact::{ContactState, LinearState};
    use crate::particles::Particles;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// 100 particles (six batches and a tail) with random kinematics, a third of them with
    /// fixed degrees of freedom, 2 to 13 particle contacts each (so some rows overflow the
    /// eight-half head), some wall contacts, random contact outputs with signed zeros, and, for
    /// odd seeds, one particle whose velocity is NaN.
    fn case(seed: u64) -> (Particles, ContactList, ContactList) {
        let n = 100;
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut v =
            |lo: f64, hi: f64| -> Vec<f64> { (0..n).map(|_| rng.random_range(lo..hi)).collect() };
        let mut p = Particles {
            x: v(0.0, 1.0),
            y: v(0.0, 1.0),
            vx: v(-1.0, 1.0),
            vy: v(-1.0, 1.0),
            w: v(-5.0, 5.0),
            theta: v(-1.0, 1.0),
            m: v(1.0, 2.0),
            inv_m: v(0.5, 1.0),
            inv_i: v(1.0, 4.0),
            fx: vec![0.0; n],
            fy: vec![0.0; n],
            moment: vec![0.0; n],
            ax: vec![0.0; n],
            ay: vec![0.0; n],
            am: vec![0.0; n],
            ..Particles::default()
        };
        p.x_ref = p.x.iter().map(|x| x - 0.01).collect();
        p.y_ref = p.y.clone();
        if seed % 2 == 1 {
            p.vx[37] = f64::NAN;
        }
        let mut rng = Pcg64::seed_from_u64(seed + 99);
        p.fixity = (0..n)
            .map(|_| {
                if rng.random_bool(0.3) {
                    rng.random_range(1..8)
                } else {
                    0
                }
            })
            .collect();
        let out = |rng: &mut Pcg64| {
            let f = |rng: &mut Pcg64| match rng.random_range(0..10) {
                0 => 0.0,
                1 => -0.0,
                _ => rng.random_range(-1.0..1.0),
            };
            ContactOut {
                f: [f(rng), f(rng)],
                m: [f(rng), f(rng)],
            }
        };
        let mut pp = ContactList::default();
        let mut ids: Vec<[u32; 2]> = (0..n as u32)
            .flat_map(|a| {
                let k = if a % 7 == 0 { 7 } else { 1 + a % 2 };
                (1..=k).map(move |d| [a, (a + d * 3) % n as u32])
            })
            .map(|[a, b]| [a.min(b), a.max(b)])
            .filter(|[a, b]| a != b)
            .collect();
        ids.sort_unstable();
        ids.dedup();
        for id in ids {
            pp.ids.push(id);
            pp.law.push(0);
            pp.state.push(ContactState::Linear(LinearState::default()));
            pp.out.push(out(&mut rng));
        }
        let mut pw = ContactList::default();
        for b in (0..n as u32).step_by(9) {
            pw.ids.push([b % 3, b]);
            pw.law.push(0);
            pw.state.push(ContactState::Linear(LinearState::default()));
            pw.out.push(out(&mut rng));
        }
        (p, pp, pw)
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter()
            .map(|x| {
                if x.is_nan() {
                    f64::NAN.to_bits()
                } else {
                    x.to_bits()
                }
            })
            .collect()
    }

    /// The batch path, as dispatched and in each of its builds, must give the scalar loop's
    /// results bit for bit (NaN payloads aside, see
    /// forces/batch.rs): every array it writes and every sum; and without storing the
    /// resultants, everything else, the resultants then coming from store_resultants.
    #[test]
    fn batched_integration_matches_the_scalar_loop_bit_for_bit() {
        let sp = StepParams {
            dt: 1e-3,
            local_damping: 0.7,
            gravity: [0.0, 0.0],
            applied: false,
            store_forces: true,
        };
        for seed in 0..10 {
            let (p0, pp, pw) = case(seed);
            let adj = Adjacency::build(p0.len(), &pp, &pw, false);
            assert!((0..p0.len()).any(|i| adj.pp.of(i).len() > 8), "a long row");
            let gather = adj.gather(&pp.out, &pw.out);
            // 0: the scalar loop; 1: the batch path as dispatched; 2: its x86-64 baseline
            // build; 3: its AVX2 build, where the CPU has AVX2.
            let run = |variant: u8| {
                let mut p = p0.clone();
                let (c, a) = parts(&mut p);
                let mut rows = Rows::new(c, &a);
                let mut s = IntegrateStats::default();
                let finite = match variant {
                    0 => rows.scalar::<false>(0, &gather, sp, &mut s),
                    1 => rows.batched(&gather, sp, &mut s),
                    4 => {
                        let sp = StepParams {
                            store_forces: false,
                            ..sp
                        };
                        rows.batched(&gather, sp, &mut s)
                    }
                    #[cfg(target_arch = "x86_64")]
                    3 if std::arch::is_x86_feature_detected!("avx2") => {
                        // SAFETY: the CPU supports AVX2.
                        unsafe { rows.batched_avx2(&gather, sp, &mut s) }
                    }
                    _ => rows.batched_body(&gather, sp, &mut s),
                };
                let s = rows.finish(finite, s);
                (p, s)
            };
            let (pa, sa) = run(0);
            for variant in 1..5 {
                let (mut pb, sb) = run(variant);
                if variant == 4 {
                    // Not stored: the batches leave the resultants as they were (the tail,
                    // scalar, stores them); store_resultants then writes the scalar loop's.
                    let full = p0.len() - p0.len() % LANES;
                    assert_eq!(bits(&pb.fx[..full]), bits(&p0.fx[..full]));
                    assert_eq!(bits(&pb.fx[full..]), bits(&pa.fx[full..]));
                    store_resultants(&mut pb, &adj, &pp.out, &pw.out, sp);
                }
                for (name, a, b) in [
                    ("x", &pa.x, &pb.x),
                    ("y", &pa.y, &pb.y),
                    ("vx", &pa.vx, &pb.vx),
                    ("vy", &pa.vy, &pb.vy),
                    ("w", &pa.w, &pb.w),
                    ("theta", &pa.theta, &pb.theta),
                    ("fx", &pa.fx, &pb.fx),
                    ("fy", &pa.fy, &pb.fy),
                    ("moment", &pa.moment, &pb.moment),
                ] {
                    assert_eq!(bits(a), bits(b), "seed {seed}, variant {variant}: {name}");
                }
                let sums = |s: &IntegrateStats| {
                    bits(&[s.max_disp2, s.damping_work, s.constraint_work, s.body_work])
                };
                assert_eq!(sums(&sa), sums(&sb), "seed {seed}, variant {variant}: sums");
                assert_eq!(sa.nonfinite, sb.nonfinite, "seed {seed}, variant {variant}");
            }
            if seed % 2 == 1 {
                assert_eq!(sa.nonfinite, Some(37));
            } else {
                // The case covers what it claims to: fixed and damped degrees of freedom.
                assert_eq!(sa.nonfinite, None);
                assert!(sa.constraint_work.abs() > 0.0 && sa.damping_work < 0.0);
            }
        }
    }
}
