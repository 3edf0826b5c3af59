//! The smooth joint's geometric (flat-surface) closure, `sj_geom = true`: delta = r_a + r_b -
//! (x_b - x_a) . n_j (+ what the contact added: dilation, a bond's offset), against the
//! incremental default.
//!
//! Set-up: discs of radius R = 0.01 m on either side of the horizontal joint y = 0 (side 2 above,
//! so n_j = (0, 1) for a pair whose b is above), every degree of freedom fixed (velocities exactly
//! as prescribed), dt = 1e-6 s, no damping. Joint law: kn = 1e10 Pa/m, ks = 5e9 Pa/m, mu = 0.5,
//! A = 2 R = 0.02 m^2 per metre, so kn A = 2e8 N/m.
//!
//! Tolerances: the geometric closure is recomputed every step from the centres and kept in f32
//! (relative rounding 2^-24 = 6e-8), so forces derived from it match the hand value to 1e-7
//! relative; the f64 arithmetic before the rounding loses at most ~1e-13 of the closures used here.
mod common;
use common::{law_params, lin, params};
use dem2d::{fix, CrackMode, Error, Law, Param, TimeStep, World};

const R: f64 = 0.01;
const DT: f64 = 1e-6;
const KN: f64 = 1e10;
const KS: f64 = 5e9;
const A: f64 = 2.0 * R;
const F32_REL: f64 = 1e-7;

fn joint_law(geom: bool, extra: &[(&str, f64)]) -> Vec<(String, Param)> {
    let mut numbers = vec![("sj_kn", KN), ("sj_ks", KS), ("sj_fric", 0.5)];
    numbers.extend(extra);
    law_params(&numbers, &[("sj_geom", geom)])
}

/// Discs at (x, y), all of radius R and fully fixed, with the joint y = 0.
fn world(law: &[(String, Param)], x: &[f64], y: &[f64]) -> World {
    let mut w = World::new(params(|q| {
        q.local_damping = 0.0;
        q.timestep = TimeStep::Fixed(DT);
    }))
    .unwrap();
    let n = x.len();
    w.add_particles(x, y, &vec![R; n], &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    w.define_law("joint", "smooth_joint", law).unwrap();
    w.set_default_law("rock").unwrap();
    w.add_joint(&[[-10.0, 0.0], [10.0, 0.0]], "joint").unwrap();
    for i in 0..n {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    w
}

/// (Fn, Fs) of the only particle-particle contact.
fn forces(w: &World) -> (f64, f64) {
    w.laws()[w.pp().law[0] as usize].normal_shear(&w.pp().state[0])
}

// Head-on: b above a, pressed down along n_j at 1 mm/s from 1 um of overlap. The force pass sees
// the positions before the step's move, so after each step Fn = kn A (2R - (y_b - y_a)) with y_b
// read before that step. In incremental mode the closure counts only the motion since the first
// step (the first 1 um never loads it); in geometric mode it is the extent overlap itself.
// With b offset sideways by 0.6 R (n at 37 deg from n_j) the geometric closure is still the
// overlap along n_j, g = 2R - (y_b - y_a), and the normal force passes through the centres: no
// moment on either disc (there is no shear motion, so Fs = 0). That pair is on its creation
// ramp (u = s / g = 0.72 at the start, s = 2R - d the discs' overlap): it carries W(u) kn A g
// (W kept to 1/65535), and its force on b is kn A g [(W - u W' / 2) n_j + (W' / 2) n] (minus the
// gradient of A W e, e = kn g^2 / 2; derivation in the creation test below), to 1e-6 of kn A g
// (f32 closure) plus half a unit of W's 1/65535 storage, which the force uses too (so that the
// Coulomb limit, the reported force and the strain energy agree). Head-on, u = 1: the full
// kn A g along n_j.
#[test]
fn head_on_geometric_normal_force_is_kn_a_times_extent_overlap() {
    for x_b in [0.0, 0.6 * R] {
        let y0 = if x_b == 0.0 { 2.0 * R - 1e-6 } else { 1.6 * R };
        let mut w = world(&joint_law(true, &[]), &[0.0, x_b], &[-R, y0 - R]);
        w.particles_mut().vy[1] = -1e-3;
        for k in 0..300 {
            let before = w.particles().y[1] - w.particles().y[0];
            w.cycle(1).unwrap();
            let (fn_, fs) = forces(&w);
            let g = 2.0 * R - before;
            let dist = (x_b * x_b + before * before).sqrt();
            let u = ((2.0 * R - dist) / g).min(1.0);
            let (ww, dw) = (smoothstep(u), smoothstep_slope(u));
            let scale = KN * A * g;
            // Reported: the force across the joint, F_b . n_j (the ramp's own term included).
            let expect = scale * (ww - 0.5 * u * dw + 0.5 * dw * before / dist);
            let tol = (F32_REL + 1.0 / 65535.0) * scale;
            assert!(
                (fn_ - expect).abs() <= tol,
                "x_b {x_b} step {k}: {fn_} vs {expect}"
            );
            assert_eq!(fs, 0.0);
            let out = [w.pp().out[0].half(0), w.pp().out[0].half(1)];
            assert_eq!((out[0].m, out[1].m), (0.0, 0.0), "central normal force");
            if x_b == 0.0 {
                assert_eq!(u, 1.0);
                assert_eq!(out[1].f[0], 0.0);
                assert!((out[1].f[1] - fn_).abs() <= 1e-12 * fn_, "{:?}", out[1].f);
            } else {
                assert!(u > 0.7 && u < 0.8, "on the ramp: u = {u}");
                let (f_nj, f_n) = (scale * (ww - 0.5 * u * dw), 0.5 * scale * dw);
                let want = [f_n * x_b / dist, f_nj + f_n * before / dist];
                for i in 0..2 {
                    let tol = (1e-6 + 0.5 / 65535.0) * scale;
                    assert!(
                        (out[1].f[i] - want[i]).abs() <= tol,
                        "{:?} {want:?}",
                        out[1].f
                    );
                }
            }
        }
    }
    // The same head-on press, incremental: 300 steps of 1 nm, the initial 1 um ignored.
    let mut w = world(&joint_law(false, &[]), &[0.0, 0.0], &[-R, R - 1e-6]);
    w.particles_mut().vy[1] = -1e-3;
    w.cycle(300).unwrap();
    let expect = KN * A * 300.0 * 1e-9;
    assert!(
        (forces(&w).0 - expect).abs() < 1e-6 * expect,
        "{:?}",
        forces(&w)
    );
}

/// The creation ramp's factor W(u) = u^2 (3 - 2 u) on [0, 1] (1 beyond, 0 below) and dW/du.
fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

fn smoothstep_slope(u: f64) -> f64 {
    if (0.0..1.0).contains(&u) {
        6.0 * u * (1.0 - u)
    } else {
        0.0
    }
}

// A disc above the joint slides along +x at 10 m/s (1e-5 m a step), with no normal motion, over
// a row of four fixed discs below it (centres 2R apart at y = -R), its own centre at y = R - D:
// the two "surfaces" interpenetrate by D = 1e-4 m. Every lower disc it meets is touched over the
// lateral window |x - x_i| < w = sqrt((2R)^2 - (2R - D)^2) = 1.9975e-3 m (399.5 steps of
// 1e-5 m, so 399 or 400 steps in contact), one at a time (windows 4 mm wide, 20 mm apart).
//   geometric: the closure is D from the first step of each contact, Fn = W(u) kn A D on every
//     disc met, W the creation ramp (u = s / D, s the discs' overlap), to f32 rounding
//     and the ramp's 1/65535 storage; the full 2e4 N at the window's centre;
//   incremental: ddelta = -dU . n_j = 0 (the motion is along the joint, no rotation), so every new
//     contact keeps delta = 0 and carries nothing: the artifact the geometric mode removes.
#[test]
fn sliding_disc_carries_kn_a_d_on_every_disc_it_meets_only_in_geometric_mode() {
    let d = 1e-4;
    let half_window = ((2.0 * R).powi(2) - (2.0 * R - d).powi(2)).sqrt();
    let steps_in_contact = 2.0 * half_window / 1e-5;
    let x_row = [0.0, 2.0 * R, 4.0 * R, 6.0 * R];
    for geom in [false, true] {
        let mut x = vec![-3.0 * R];
        let mut y = vec![R - d];
        x.extend(x_row);
        y.extend([-R; 4]);
        let mut w = world(&joint_law(geom, &[]), &x, &y);
        w.particles_mut().vx[0] = 10.0;
        let joint = w.law_index("joint").unwrap();
        let mut met = [0usize; 4]; // steps in contact, per lower disc
        let mut fn_max = [0.0f64; 4];
        for _ in 0..10_000 {
            w.cycle(1).unwrap();
            for c in 0..w.pp().len() {
                let law: &Law = &w.laws()[w.pp().law[c] as usize];
                let st = &w.pp().state[c];
                let [a, b] = w.pp().ids[c];
                if a != 0 {
                    // The row's discs sit exactly touching: rock-law candidates, never loaded.
                    assert_ne!(w.pp().law[c], joint);
                    continue;
                }
                assert_eq!(w.pp().law[c], joint);
                let i = b as usize - 1;
                // Touching in this step's force pass: the overlap, from the positions before the
                // step's move (x_0 - 1e-5).
                let dx = w.particles().x[b as usize] - (w.particles().x[0] - 1e-5);
                let dy = w.particles().y[b as usize] - w.particles().y[0];
                if dx * dx + dy * dy >= (2.0 * R).powi(2) {
                    assert!(!law.active(st));
                    continue;
                }
                met[i] += 1;
                let (fn_, _) = law.normal_shear(st);
                fn_max[i] = fn_max[i].max(fn_);
                if geom {
                    assert!(law.active(st));
                    // The creation ramp: the share W(u), u = s / D, s = 2R - d the discs'
                    // overlap, D their extent overlap; the state keeps 1 - W to 1/65535.
                    // Reported: the force across, kn A D [W - u W'/2 + (W'/2) n . n_j] (c = 0).
                    let dist = (dx * dx + dy * dy).sqrt();
                    let s = 2.0 * R - dist;
                    let (u, cos) = (s / d, dy.abs() / dist); // n . n_j, both across
                    let (ww, dw) = if u >= 1.0 {
                        (1.0, 0.0)
                    } else {
                        (smoothstep(u), smoothstep_slope(u))
                    };
                    let expect = KN * A * d * (ww - 0.5 * u * dw + 0.5 * dw * cos);
                    let tol = (F32_REL + 1.0 / 65535.0) * KN * A * d;
                    assert!((fn_ - expect).abs() <= tol, "disc {i}: {fn_} vs {expect}");
                } else {
                    assert_eq!(fn_, 0.0, "disc {i}: incremental closure stays 0");
                }
            }
        }
        for (i, n) in met.iter().enumerate() {
            assert!(
                (*n as f64 - steps_in_contact).abs() <= 1.0,
                "geom {geom}: disc {i} touched for {n} steps, {steps_in_contact} expected"
            );
        }
        // The full kn A D at the window's centre. Geometric: the force across peaks 4.5e-6 above
        // it next to the centre, where u is just below 1 (the ramp's own term W' (n . n_j - u) / 2,
        // second order in the lateral offset): within the per-step check's tolerance above.
        let carried = if geom { KN * A * d } else { 0.0 };
        let tol = if geom {
            F32_REL + 1.0 / 65535.0
        } else {
            F32_REL
        };
        for f in fn_max {
            assert!((f - carried).abs() <= tol * KN * A * d, "{fn_max:?}");
        }
    }
}

// Bonded, geometric: b sits 0.5 nm above touching a (within the 1 nm bonding gap), so its
// contact has never been loaded and its extent overlap is -0.5 nm. install_bonds moves the
// geometric reference to the present positions, so the bond starts from zero force, as in
// incremental mode; pulled apart at 1 mm/s the closure falls by 1e-9 m a step and the normal
// stress by kn 1e-9 = 10 Pa a step, reaching -sj_ten = -1e4 Pa after 1000 steps of motion: the
// tension break of the incremental mode's test, logged as a crack with its mode, width and
// stress. The geometric closure sees the positions before the step's move, so the force pass of
// pull step k sees k - 1 moves (the incremental closure counts the prescribed velocity's step at
// once) and the break comes in pull step 1001 (+-1: the closure reaches the strength exactly, to
// the rounding of the positions).
#[test]
fn bonded_geometric_joint_starts_unloaded_and_breaks_in_tension() {
    let law = joint_law(
        true,
        &[
            ("sj_ten", 1e4),
            ("sj_coh", 1e4),
            ("sj_fa", 30f64.to_radians()),
        ],
    );
    let mut w = world(&law, &[0.0, 0.0], &[-R, R + 0.5e-9]);
    w.cycle(1).unwrap();
    assert_eq!(w.install_bonds("joint", 1e-9).unwrap(), 1);
    w.cycle(1).unwrap();
    assert_eq!(
        forces(&w),
        (0.0, 0.0),
        "a new bond starts from the current (zero) force"
    );
    w.particles_mut().vy[1] = 1e-3;
    let step0 = w.step();
    w.cycle(990).unwrap();
    let (fn_, _) = forces(&w);
    let expect = -989.0 * 10.0 * A;
    assert!(
        (fn_ - expect).abs() < 1e-6 * expect.abs(),
        "bonded joints carry tension: {fn_} vs {expect}"
    );
    assert!(w.cracks().is_empty());
    w.cycle(20).unwrap();
    assert_eq!(w.cracks().len(), 1);
    let c = w.cracks()[0];
    assert_eq!(c.mode, CrackMode::Tension);
    let k = (c.step - step0 + 1) as i64;
    assert!((k - 1001).abs() <= 1, "pull step {k}");
    assert!((-c.normal_stress - 1e4).abs() <= 10.0 + 1e-3);
    assert!((c.width - A).abs() < 1e-15);
    assert_eq!(w.bond_counts(), (0, 1));
    assert_eq!(forces(&w), (0.0, 0.0), "a broken joint in tension is open");
}

// Shear break, geometric: b pressed 500 nm into a (Fn = kn A 5e-7 = 100 N, sigma = 5000 Pa)
// before bonding, then sheared at 1 mm/s: tau = ks 1e-9 = 5 Pa a step up to c + sigma tan(phi)
// = 12886.75 Pa, step ceil(12886.75 / 5) = 2578; friction holds mu Fn = 50 N from then on.
#[test]
fn bonded_geometric_joint_breaks_in_shear_at_cohesion_plus_friction() {
    let law = joint_law(
        true,
        &[
            ("sj_ten", 1e4),
            ("sj_coh", 1e4),
            ("sj_fa", 30f64.to_radians()),
        ],
    );
    let mut w = world(&law, &[0.0, 0.0], &[-R, R - 5e-7]);
    w.cycle(1).unwrap();
    assert_eq!(w.install_bonds("joint", 1e-9).unwrap(), 1);
    w.particles_mut().vx[1] = 1e-3;
    let strength = 1e4 + 5000.0 * 30f64.to_radians().tan();
    let mut broke_at = None;
    for k in 1..=2700u64 {
        w.cycle(1).unwrap();
        if !w.cracks().is_empty() {
            broke_at = Some(k);
            break;
        }
        // While bonded (no ramp). Once broken, the pair, 2.6 um off head-on, is on the creation
        // ramp's outer edge, where the force across has the ramp's own term (3e-7 of it here).
        assert!((forces(&w).0 - 100.0).abs() < F32_REL * 100.0);
    }
    assert_eq!(broke_at, Some((strength / 5.0).ceil() as u64));
    assert_eq!(w.cracks()[0].mode, CrackMode::Shear);
    w.cycle(10).unwrap();
    let (fn_, fs) = forces(&w);
    assert!((fs.abs() - 0.5 * fn_).abs() < 1e-9 * fn_, "{fn_} {fs}");
}

#[test]
fn sj_geom_must_be_a_flag_and_geometric_walls_are_rejected() {
    for geometric in [false, true] {
        match Law::from_params("smooth_joint", &joint_law(geometric, &[])).unwrap() {
            Law::SmoothJoint(l) => assert_eq!(l.geometric, geometric),
            l => panic!("{}", l.kind()),
        }
    }
    let default = Law::from_params("smooth_joint", &law_params(&[("sj_kn", KN)], &[])).unwrap();
    assert!(matches!(default, Law::SmoothJoint(l) if !l.geometric));
    // A number, even 0 or 1, is not a flag.
    for bad in [0.0, 1.0, 2.0, 0.5, -1.0] {
        let mut p = joint_law(false, &[]);
        p.retain(|(n, _)| n != "sj_geom");
        p.push(("sj_geom".into(), Param::Number(bad)));
        match Law::from_params("smooth_joint", &p) {
            Err(Error::Invalid { field, .. }) => assert_eq!(field, "smooth_joint.sj_geom"),
            other => panic!("sj_geom = {bad}: {other:?}"),
        }
    }
    let mut w = world(&joint_law(true, &[]), &[0.0], &[R]);
    let err = w
        .add_wall([-1.0, -1.0], [1.0, -1.0], [0.0, 0.0], "joint", 0)
        .unwrap_err();
    assert!(err.to_string().contains("sj_geom"), "{err}");
    w.define_law("inc", "smooth_joint", &joint_law(false, &[]))
        .unwrap();
    w.add_wall([-1.0, -1.0], [1.0, -1.0], [0.0, 0.0], "inc", 0)
        .unwrap();
    // Redefining the wall's law as geometric is refused the same way, and the law stays as it
    // was (the wall keeps the incremental closure).
    let err = w
        .define_law("inc", "smooth_joint", &joint_law(true, &[]))
        .unwrap_err();
    assert!(err.to_string().contains("sj_geom"), "{err}");
    let inc = w.law_index("inc").unwrap() as usize;
    assert!(matches!(&w.laws()[inc], Law::SmoothJoint(l) if !l.geometric));
    // A law no wall uses may still be redefined as geometric.
    w.define_law("joint", "smooth_joint", &joint_law(true, &[]))
        .unwrap();
}

// Force continuity at creation, geometric mode. b (fixed) sits at normal separation h = 2R - D
// above a, D = 1e-4 m, at a lateral offset l such that the discs overlap by s = 2R - d. With the
// linear closure, e = kn delta^2 / 2, and c = 0 the ramp's force on b (minus the gradient of
// A W(u) e(delta), u = s / g, g = D the extent overlap) is by hand
//   along n_j: A (W kn D - e W' s / D^2) = kn A D (W - u W' / 2),
//   along n (a to b): A e W' / D = kn A D W' / 2,
// W = u^2 (3 - 2u), W' = 6u (1 - u); the n_j part is kn A D u^3 on the ramp. As s -> 0 both vanish
// (linearly in s, |F| -> 3 kn A s: at s = 1e-6 D, |F| < 4e-6 kn A D); at u = 1 the force is
// kn A D along n_j, the plateau, continuous. Discs that do not touch (s < 0) carry nothing.
// Tolerance: delta is kept in f32 (6e-8 relative), which moves the force by a few 1e-8 of
// kn A D, 1e-6 allows for it; and the force uses W as the state stores it, to 1/65535 (rounded:
// half a unit, 7.6e-6 kn A D).
#[test]
fn geometric_force_is_continuous_at_contact_creation() {
    let d = 1e-4;
    let h = 2.0 * R - d;
    let scale = KN * A * d;
    for frac in [-1e-3, 1e-6, 1e-4, 1e-2, 0.1, 0.25, 0.5, 0.9, 0.9999, 1.0] {
        let s = frac * d; // the overlap; u = frac
        let l = ((2.0 * R - s).powi(2) - h * h).sqrt();
        let mut w = world(&joint_law(true, &[("sj_ks", 0.0)]), &[0.0, l], &[-R, h - R]);
        w.cycle(1).unwrap();
        let u = s / d;
        let (ww, dw) = (smoothstep(u), smoothstep_slope(u));
        let dist = (l * l + h * h).sqrt();
        let (nx, ny) = (l / dist, h / dist);
        let (f_nj, f_n) = (scale * (ww - 0.5 * u * dw), 0.5 * scale * dw);
        let expect = [f_n * nx, f_nj + f_n * ny];
        let got = if !w.pp().is_empty() {
            w.pp().out[0].f
        } else {
            [0.0, 0.0]
        };
        for k in 0..2 {
            assert!(
                (got[k] - expect[k]).abs() <= (1e-6 + 0.5 / 65535.0) * scale,
                "s = {frac} D: force on b {got:?}, expected {expect:?}"
            );
        }
        if s <= 0.0 {
            assert_eq!(got, [0.0, 0.0]);
        }
        if frac == 1e-6 {
            assert!(got[0].hypot(got[1]) < 4e-6 * scale, "{got:?}");
        }
    }
}

// Energy through a contact's life, geometric mode, no dissipation (ks = 0, so no shear force and
// no friction; no damping): b, free along x only (y and rotation fixed, so delta = D is constant
// and only the ramp does work), passes over fixed a at 10 m/s (kinetic energy 42 J, above the
// ramp's barrier) with D = 1e-4 m. The normal force
// acts through the centres and is minus the gradient of U = A W(u) e(D), so kinetic + strain
// energy is conserved. Without the ramp a pair would enter with A e(D) = kn A D^2 / 2 = 1 J that
// no work paid for and leave with it. Measured: after the pair has parted the total is back to
// within 4.0e-5 J (the force uses W to 1/65535 while its W' term is exact, a mismatch of order
// 1.5e-5 A e; bound 1e-4 J, 1e-4 of the jump the ramp removes). During the contact the report
// differs by up to 5.6e-3 J: the leapfrog's velocities lag the positions by half a step, so the
// kinetic energy is off by F_x v dt / 2 (max |F_x| = 1116 N here: 5.58e-3 J); bound 1.05 times it.
#[test]
fn geometric_contact_life_conserves_energy() {
    let d = 1e-4;
    let half_window = ((2.0 * R).powi(2) - (2.0 * R - d).powi(2)).sqrt();
    let mut w = world(
        &joint_law(true, &[("sj_ks", 0.0), ("sj_fric", 0.0)]),
        &[0.0, -half_window - 1e-4],
        &[-R, R - d],
    );
    w.particles_mut().fixity[1] = fix::Y | fix::ROT;
    w.particles_mut().vx[1] = 10.0;
    let total = |w: &World| {
        let e = w.energy_report();
        e.kinetic + e.strain
    };
    let e0 = total(&w);
    let jump = 0.5 * KN * A * d * d;
    let (mut worst, mut strain_max, mut fx_max) = (0.0f64, 0.0f64, 0.0f64);
    let steps = ((2.0 * half_window + 2e-4) / (10.0 * DT)) as usize + 10;
    for _ in 0..steps {
        w.cycle(1).unwrap();
        worst = worst.max((total(&w) - e0).abs());
        strain_max = strain_max.max(w.energy_report().strain);
        if !w.pp().is_empty() {
            fx_max = fx_max.max(w.pp().out[0].f[0].abs());
        }
    }
    let end = (total(&w) - e0).abs();
    eprintln!("drift: worst {worst:e} J, end {end:e} J, max |F_x| {fx_max} N");
    assert!(w.particles().x[1] > half_window, "b has passed a");
    assert!(
        (strain_max - jump).abs() < 1e-3 * jump,
        "the pair reached its full strain energy {jump} J: {strain_max}"
    );
    assert!(
        end < 1e-4 * jump,
        "energy not recovered: {end} J (jump {jump} J)"
    );
    let lag = 0.5 * fx_max * 10.0 * DT;
    assert!(
        worst <= 1.05 * lag,
        "energy drift {worst} J (half-step lag {lag} J)"
    );
}

// A resting joint settles, geometric mode. Disc b (free in x and y, rotation fixed; ks = 0)
// rests under a constant load P (gravity) on two fixed discs below the joint at x = +-R (the two
// touching), whose lateral windows open only once the joint closes by D_t = 2R - sqrt((2R)^2 -
// R^2) = (2 - sqrt 3) R = 2.68 mm. P = kn A D_t is half what the two pairs would carry at D_t
// without the ramp (2 kn A D_t), so without it b could rest nowhere: above D_t it carries 0,
// just below 2 P, and it chatters about the edge (each step's force jump P gives it about
// P dt / m = 0.64 m/s, kinetic energy ~0.2 J). With the ramp the force grows continuously from 0
// at D_t, so b comes to rest inside the ramp with local damping 0.7: kinetic energy below 1e-12 J
// (measured below; the bound is ~1e-11 of the chatter's) after 0.05 s, the two pairs' vertical
// forces balancing P to 1e-6 (the residual of an exponential decay over 50000 steps).
#[test]
fn geometric_resting_joint_settles_under_constant_load() {
    let l = R;
    let dt_touch = 2.0 * R - (3.0f64).sqrt() * R;
    let p_load = KN * A * dt_touch;
    let mut w = World::new(params(|q| {
        q.local_damping = 0.7;
        q.timestep = TimeStep::Fixed(DT);
        q.gravity = [0.0, 0.0];
    }))
    .unwrap();
    let x = [-l, l, 0.0];
    let y = [-R, -R, R - dt_touch + 1e-5];
    w.add_particles(&x, &y, &[R; 3], &[2650.0; 3], &[0; 3])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    w.define_law("joint", "smooth_joint", &joint_law(true, &[("sj_ks", 0.0)]))
        .unwrap();
    w.set_default_law("rock").unwrap();
    w.add_joint(&[[-10.0, 0.0], [10.0, 0.0]], "joint").unwrap();
    for i in 0..2 {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    w.particles_mut().fixity[2] = fix::ROT;
    let m = w.particles().m[2];
    let mut q = w.params().clone();
    q.gravity = [0.0, -p_load / m];
    w.set_params(q).unwrap(); // before the first step, so the rebuild it asks for changes nothing
    w.cycle(50_000).unwrap();
    let ke = w.energy_report().kinetic;
    let sink = (R - dt_touch + 1e-5) - w.particles().y[2] - 1e-5; // closure beyond D_t
    let fy: f64 = (0..w.pp().len()).map(|c| w.pp().out[c].f[1]).sum();
    eprintln!("kinetic {ke:e} J, closure beyond D_t {sink:e} m, joint force {fy} N vs {p_load}");
    assert!(ke < 1e-12, "kinetic energy {ke} J");
    assert!((fy - p_load).abs() < 1e-6 * p_load, "{fy} vs {p_load}");
    // At rest inside the ramp: each pair carries a share 0 < W < 1 of its kn A delta.
    let delta = dt_touch + sink;
    assert!(sink > 0.0, "{sink}");
    for c in 0..w.pp().len() {
        let (fn_, _) = w.laws()[w.pp().law[c] as usize].normal_shear(&w.pp().state[c]);
        if w.pp().ids[c][1] == 2 || w.pp().ids[c][0] == 2 {
            let full = KN * A * delta;
            assert!(fn_ > 0.0 && fn_ < 0.99 * full, "pair {c}: {fn_} of {full}");
        }
    }
}
