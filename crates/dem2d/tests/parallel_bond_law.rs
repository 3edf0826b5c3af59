//! Checks of the linear parallel bond (docs/models/parallel_bond.md): two bonded discs under
//! prescribed motion break in tension and in shear at the strengths worked out by hand, the bond
//! moment resists relative rotation, a broken (or never bonded) contact is exactly the linear law,
//! bonds survive separation until they break, cracks are logged and checkpointed, bad parameters
//! are errors.
//!
//! Set-up shared by the tests: discs of radius R = 0.01 m, both with every degree of freedom
//! fixed, so their velocities are exactly the prescribed ones, a fixed step dt = 1e-6 s and no
//! damping. Bond by the deformability method: E_b = 1 GPa, L = r1 + r2 = 0.02 m, so
//! kn_b = E_b / L = 5e10 Pa/m; pb_kratio = 2 gives ks_b = 2.5e10 Pa/m. Bond radius R_b = R
//! (pb_rmul 1): A = 2 R_b = 0.02 m^2, I = (2/3) R_b^3 = 6.667e-7 m^4, per metre of thickness.
mod common;
use common::{lin, params};
use dem2d::{fix, CrackMode, Error, TimeStep, World};

const R: f64 = 0.01;
const DT: f64 = 1e-6;
const KN_B: f64 = 5e10;
const KS_B: f64 = 2.5e10;
const A: f64 = 2.0 * R;
const TEN: f64 = 1e5;
const COH: f64 = 1e5;
/// The bond's friction angle, degrees (the engine takes radians).
const FA_DEG: f64 = 30.0;

fn pb(extra: &[(&str, f64)]) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = [
        ("kn", 1e6),
        ("ks", 1e6),
        ("fric", 0.5),
        ("pb_emod", 1e9),
        ("pb_kratio", 2.0),
        ("pb_ten", TEN),
        ("pb_coh", COH),
        ("pb_fa", FA_DEG.to_radians()),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), *v))
    .collect();
    for (k, x) in extra {
        v.retain(|(n, _)| n != k);
        v.push((k.to_string(), *x));
    }
    v
}

/// Two touching discs, a at the origin and b at (2R, 0), both fully fixed, law `kind`.
fn pair(kind: &str, p: &[(String, f64)], margin: Option<f64>) -> World {
    let mut w = World::new(params(|q| {
        q.local_damping = 0.0;
        q.timestep = TimeStep::Fixed(DT);
        q.margin = margin;
    }))
    .unwrap();
    w.add_particles(&[0.0, 2.0 * R], &[0.0, 0.0], &[R, R], &[2650.0; 2], &[0, 0])
        .unwrap();
    w.define_law("rock", kind, p).unwrap();
    w.set_default_law("rock").unwrap();
    for i in 0..2 {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    w
}

fn bonded_pair(p: &[(String, f64)], margin: Option<f64>) -> World {
    let mut w = pair("linear_pbond", p, margin);
    assert_eq!(w.install_bonds("rock", 0.0).unwrap(), 1);
    w
}

/// Set the prescribed velocity of b and the spins of a and b.
fn drive(w: &mut World, vb: [f64; 2], wa: f64, wb: f64) {
    w.particles_mut().vx[1] = vb[0];
    w.particles_mut().vy[1] = vb[1];
    w.particles_mut().w[0] = wa;
    w.particles_mut().w[1] = wb;
}

/// Cycle until the first crack (at most `max` steps) and return it.
fn run_to_crack(w: &mut World, max: u64) -> dem2d::Crack {
    for _ in 0..max {
        w.cycle(1).unwrap();
        if let Some(c) = w.cracks().first() {
            return *c;
        }
    }
    panic!("no crack after {max} steps");
}

// Pull b away at v = 1 mm/s: each step opens the gap by v dt = 1e-9 m, so Fn_b drops by
// kn_b A v dt = 1 N and the mean tension rises by 1 N / A = 50 Pa. With beta = 0 (or no
// moment) the rim stress reaches sigma_c = 1e5 Pa after 1e5 / 50 = 2000 steps: the crack comes
// from the configuration after 1999 steps (k = step + 1 increments), give or take one step for
// rounding of the 2000-term sum. The rim stress at failure lies within one increment (50 Pa)
// above sigma_c.
#[test]
fn tension_break_at_tensile_strength() {
    let mut w = bonded_pair(&pb(&[("pb_mcf", 0.0)]), None);
    drive(&mut w, [1e-3, 0.0], 0.0, 0.0);
    w.cycle(1990).unwrap();
    // Separated by 1990 nm yet still bonded: the bond pulls with 1990 N, the linear part is idle.
    let c = w.particle_contacts();
    assert_eq!(c.a.len(), 1, "a bonded contact stays active when apart");
    assert!((c.normal[0] + 1990.0).abs() < 1e-6, "{}", c.normal[0]);
    assert_eq!(w.bond_counts(), (1, 1));
    // The force on b pulls it back towards a (-x) and a towards b.
    assert!((w.particles().fx[1] + 1990.0).abs() < 1e-6 && w.particles().fx[0] > 0.0);

    let crack = run_to_crack(&mut w, 200);
    assert_eq!(crack.mode, CrackMode::Tension);
    assert!(
        (crack.step as i64 + 1 - 2000).abs() <= 1,
        "step {}",
        crack.step
    );
    let sigma = -crack.normal_stress;
    assert!((TEN..TEN + 50.0 + 1e-6).contains(&sigma), "sigma {sigma}");
    assert!(crack.shear_stress.abs() < 1e-9);
    assert_eq!((crack.a, crack.b), (0, 1));
    assert!((crack.width - 2.0 * R).abs() < 1e-15);
    // Contact point halfway across the gap: x = R + gap / 2 with gap = step * v dt.
    let gap = crack.step as f64 * 1e-9;
    assert!(
        (crack.point[0] - (R + 0.5 * gap)).abs() < 1e-12,
        "{:?}",
        crack.point
    );
    assert_eq!(crack.point[1], 0.0);
    assert!((crack.time - crack.step as f64 * DT).abs() < 1e-15);

    // Broken: the bond force is gone at once, the discs are apart, so nothing acts any more.
    w.cycle(10).unwrap();
    assert_eq!(w.cracks().len(), 1);
    assert_eq!(w.active()[0], 0);
    assert_eq!(w.bond_counts(), (0, 1));
    assert_eq!(w.particles().fx[1], 0.0);
}

// A bonded contact is kept when its discs are farther apart than the Verlet margin: with a
// 0.1 nm margin the pair stops being a broad-phase candidate after ~100 steps and the lists are
// rebuilt every 50 steps, yet the bond breaks in exactly the same configuration as above.
#[test]
fn bond_survives_separation_beyond_the_margin() {
    let run = |margin| {
        let mut w = bonded_pair(&pb(&[("pb_mcf", 0.0)]), margin);
        drive(&mut w, [1e-3, 0.0], 0.0, 0.0);
        let c = run_to_crack(&mut w, 3000);
        (c, w.rebuilds())
    };
    let (c_default, _) = run(None);
    let (c_tiny, rebuilds) = run(Some(1e-10));
    assert!(rebuilds > 30, "only {rebuilds} rebuilds");
    assert_eq!(c_default, c_tiny);
}

// Bending: spin a at -w and b at +w with w = 0.05 rad/s. For equal radii the contact points
// move together (no shear), and the relative rotation per step is dtheta = 2 w dt = 1e-7 rad,
// so M_b changes by -kn_b I dtheta = -3.333e-3 N m per step and the bending stress
// |M_b| R_b / I = kn_b R_b dtheta by 50 Pa per step.
//  - pure bending, beta = 1: sigma reaches 1e5 Pa after 2000 steps, Fn_b = 0 at the break;
//  - bending and pulling at 1 mm/s, beta = 1: 50 + 50 Pa per step, break after 1000 steps;
//  - the same with beta = 0: the moment is ignored, 2000 steps as in pure tension;
//  - beta = 0.5: 50 + 25 Pa per step, 1e5 / 75 = 1333.3, so 1334 steps.
#[test]
fn bending_break_with_moment_contribution() {
    let run = |beta: f64, v: f64| {
        let mut w = bonded_pair(&pb(&[("pb_mcf", beta)]), None);
        drive(&mut w, [v, 0.0], -0.05, 0.05);
        run_to_crack(&mut w, 5000)
    };
    for (beta, v, steps, per_step) in [
        (1.0, 0.0, 2000, 50.0),
        (1.0, 1e-3, 1000, 100.0),
        (0.0, 1e-3, 2000, 50.0),
        (0.5, 1e-3, 1334, 75.0),
    ] {
        let c = run(beta, v);
        assert_eq!(c.mode, CrackMode::Tension, "beta {beta}");
        let k = c.step as i64 + 1;
        assert!((k - steps).abs() <= 1, "beta {beta} v {v}: {k} steps");
        // Rim stress at the break, rebuilt from the prescribed increments.
        let sigma = per_step * k as f64;
        assert!(sigma >= TEN - 1e-6 && sigma < TEN + per_step + 1e-6);
        let mean_tension = if v > 0.0 { 50.0 * k as f64 } else { 0.0 };
        assert!(
            (-c.normal_stress - mean_tension).abs() < 1e-6,
            "{}",
            c.normal_stress
        );
    }
}

// The bond couple resists relative rotation: with w_b - w_a > 0 the couple on b is negative and
// the one on a positive. The contact force is zero here (no normal or shear motion, overlap 0),
// so the particle moments are the bond couple alone: after k steps
// M_b = -kn_b I k dtheta = -k * 3.333e-3 N m.
#[test]
fn bond_moment_resists_relative_rotation() {
    let mut w = bonded_pair(&pb(&[]), None);
    drive(&mut w, [0.0, 0.0], -0.05, 0.05);
    w.cycle(100).unwrap();
    let inertia = 2.0 / 3.0 * R * R * R;
    let expected = -KN_B * inertia * 100.0 * 1e-7;
    let (ma, mb) = (w.particles().moment[0], w.particles().moment[1]);
    assert!(
        (mb - expected).abs() < 1e-9 * expected.abs(),
        "{mb} vs {expected}"
    );
    assert_eq!(ma, -mb);
    assert_eq!(w.particles().fx[1], 0.0);
}

// Shear under a normal load. Phase 1: push b towards a at 1 mm/s for 1000 steps (closing
// 1 um): Fn_b = kn_b A 1e-6 = 1000 N, sigma_n = 5e4 Pa (compression), while the linear part
// carries kn u_n = 1 N. Phase 2: move b along +y at 1 mm/s: the bond shear force grows by
// ks_b A v dt = 0.5 N, tau by 25 Pa per step, towards tau_c = c + sigma_n tan(30 deg) =
// 1e5 + 5e4 * 0.57735 = 128867.5 Pa: about 5155 steps. The line of centres turns by at most
// 5.2e-6 / 0.02 = 2.6e-4 rad meanwhile, which opens the bond by ~u^2 / (2 d) = 6.6e-10 m and
// lowers Fn_b by ~0.7 N (7e-4 of it): sigma_n is checked to 1e-3, and the failure criterion
// on the recorded stresses to within one shear increment (25 Pa) plus that drift.
#[test]
fn shear_break_at_coulomb_strength_and_linear_after() {
    let mut w = bonded_pair(&pb(&[]), None);
    let mut l = pair("linear", &lin(1e6, 1e6, 0.5), None);
    for x in [&mut w, &mut l] {
        drive(x, [-1e-3, 0.0], 0.0, 0.0);
        x.cycle(1000).unwrap();
        drive(x, [0.0, 1e-3], 0.0, 0.0);
    }
    // The 1000th force pass saw the overlap after 999 steps (linear, absolute: 0.999 N) and
    // applied its 1000th increment to the bond (incremental: 1000 N).
    let c = w.particle_contacts();
    assert!((c.normal[0] - 1000.999).abs() < 1e-6, "{}", c.normal[0]);
    let mut crack = None;
    for _ in 0..6000 {
        w.cycle(1).unwrap();
        l.cycle(1).unwrap();
        if let Some(k) = w.cracks().first() {
            crack = Some(*k);
            break;
        }
    }
    let crack = crack.expect("the bond breaks in shear");
    assert_eq!(crack.mode, CrackMode::Shear);
    let sigma_n = crack.normal_stress;
    assert!((sigma_n - 5e4).abs() < 1e-3 * 5e4, "sigma_n {sigma_n}");
    let tau_c = COH + sigma_n * FA_DEG.to_radians().tan();
    let excess = crack.shear_stress - tau_c;
    assert!(
        (0.0..25.5).contains(&excess),
        "tau {} vs {tau_c}",
        crack.shear_stress
    );
    let k = crack.step as f64 + 1.0 - 1000.0;
    assert!((k - 128867.5 / 25.0).abs() < 2.0, "{k} shear steps");

    // From the break on, the pair is the linear law, bit for bit: the linear part saw the same
    // motion all along, and a broken bond adds nothing.
    for _ in 0..500 {
        w.cycle(1).unwrap();
        l.cycle(1).unwrap();
        let (a, b) = (w.particle_contacts(), l.particle_contacts());
        assert_eq!(a.normal, b.normal);
        assert_eq!(a.shear, b.shear);
        assert_eq!(w.particles().fx, l.particles().fx);
        assert_eq!(w.particles().fy, l.particles().fy);
        assert_eq!(w.particles().moment, l.particles().moment);
    }
    assert!(
        w.particle_contacts().shear[0].abs() > 0.0,
        "friction still acts"
    );
}

// A linear_pbond law with no bond installed is the linear law: an oblique collision of two free
// discs with friction, on the automatic time step, ends in the same state bit for bit.
#[test]
fn unbonded_is_exactly_linear() {
    let run = |kind: &str, p: &[(String, f64)]| {
        let mut w = World::new(params(|q| q.local_damping = 0.0)).unwrap();
        w.add_particles(
            &[0.0, 2.0 * R + 1e-4],
            &[0.0, 0.5 * R],
            &[R, 0.8 * R],
            &[2650.0; 2],
            &[0, 0],
        )
        .unwrap();
        w.define_law("rock", kind, p).unwrap();
        w.set_default_law("rock").unwrap();
        w.particles_mut().vx[0] = 0.2;
        w.particles_mut().w[1] = 3.0;
        w.cycle(5000).unwrap();
        (w.state_checksum(), w.dt(), w.energy_report())
    };
    let a = run("linear", &lin(1e6, 1e6, 0.5));
    let b = run("linear_pbond", &pb(&[]));
    assert_eq!(a, b);
}

// Bonds go on the contacts within the gap tolerance, once. Discs 0-1 touch, 1-2 have a 0.1 mm
// gap (a candidate: the margin is 0.2 R = 2 mm), 3 is far away. After installation the time step
// includes the bond stiffness (docs/models/parallel_bond.md, "Time step"): for disc 0,
// k_t = kn + ks + (kn_b + ks_b) A = 2e6 + 1.5e9 N/m and k_r = (ks + ks_b A) R^2 + kn_b I.
#[test]
fn install_bonds_by_gap_and_timestep() {
    let mut w = World::new(params(|q| q.local_damping = 0.0)).unwrap();
    let x = [0.0, 2.0 * R, 4.0 * R + 1e-4, 10.0 * R];
    w.add_particles(&x, &[0.0; 4], &[R; 4], &[2650.0; 4], &[0; 4])
        .unwrap();
    w.define_law("rock", "linear_pbond", &pb(&[])).unwrap();
    w.define_law("plain", "linear", &lin(1e6, 1e6, 0.5))
        .unwrap();
    w.set_default_law("rock").unwrap();
    assert_eq!(w.install_bonds("rock", 0.0).unwrap(), 1);
    assert_eq!(w.install_bonds("rock", 0.0).unwrap(), 0, "already bonded");
    assert_eq!(w.install_bonds("rock", 2e-4).unwrap(), 1);
    assert_eq!(w.bond_counts(), (2, 2));
    let m = 2650.0 * std::f64::consts::PI * R * R;
    let inertia_p = 0.5 * m * R * R;
    let kt = 2e6 + (KN_B + KS_B) * A;
    let kr = (1e6 + KS_B * A) * R * R + KN_B * 2.0 / 3.0 * R * R * R;
    // Disc 1 has two bonds, so it sets the step: twice disc 0's sums.
    let dt = 0.8 * (m / (2.0 * kt)).sqrt().min((inertia_p / (2.0 * kr)).sqrt());
    w.cycle(1).unwrap();
    assert!((w.dt() - dt).abs() < 1e-12 * dt, "{} vs {dt}", w.dt());

    let msg = |r: Result<usize, Error>| r.unwrap_err().to_string();
    assert!(msg(w.install_bonds("plain", 0.0)).contains("linear_pbond"));
    assert!(msg(w.install_bonds("nope", 0.0)).contains("\"nope\""));
    assert!(msg(w.install_bonds("rock", f64::NAN)).contains("gap_tolerance"));
}

// Cracks and bond states are part of the checkpoint: a world saved while bonded and one saved
// after a break both carry on exactly as the original.
#[test]
fn checkpoint_keeps_bonds_and_cracks() {
    let mut w = bonded_pair(&pb(&[("pb_mcf", 0.0)]), None);
    drive(&mut w, [1e-3, 0.0], 0.0, 0.0);
    w.cycle(1000).unwrap();
    let mut copy = World::from_bytes(&w.to_bytes().unwrap()).unwrap();
    assert_eq!(copy.bond_counts(), (1, 1));
    w.cycle(1500).unwrap();
    copy.cycle(1500).unwrap();
    assert_eq!(w.cracks().len(), 1);
    assert_eq!(w.cracks(), copy.cracks());
    let again = World::from_bytes(&w.to_bytes().unwrap()).unwrap();
    assert_eq!(again.cracks(), w.cracks());
    assert_eq!(again.bond_counts(), (0, 1));
    assert_eq!(again.state_checksum(), w.state_checksum());
}

#[test]
fn bad_parameters_are_clear_errors() {
    let mut w = World::new(params(|_| {})).unwrap();
    let mut err = |p: Vec<(String, f64)>| {
        w.define_law("x", "linear_pbond", &p)
            .unwrap_err()
            .to_string()
    };
    let m = err(pb(&[("pb_ten", -1.0)]));
    assert!(
        m.contains("linear_pbond.pb_ten") && m.contains(">= 0"),
        "{m}"
    );
    assert!(err(pb(&[("pb_coh", -5.0)])).contains("linear_pbond.pb_coh"));
    assert!(err(pb(&[("pb_rmul", 0.0)])).contains("linear_pbond.pb_rmul"));
    assert!(err(pb(&[("pb_rmul", -1.0)])).contains("linear_pbond.pb_rmul"));
    assert!(err(pb(&[("pb_mcf", 1.5)])).contains("linear_pbond.pb_mcf"));
    assert!(err(pb(&[("pb_mcf", -0.1)])).contains("linear_pbond.pb_mcf"));
    assert!(err(pb(&[("pb_fa", 90f64.to_radians())])).contains("linear_pbond.pb_fa"));
    // 30 read as radians is an angle beyond 90 degrees: refused, naming both units.
    let e = err(pb(&[("pb_fa", 30.0)]));
    assert!(e.contains("linear_pbond.pb_fa") && e.contains("deg"), "{e}");
    assert!(err(pb(&[("pb_emod", -1e9)])).contains("linear_pbond.pb_emod"));
    assert!(err(pb(&[("pb_kn", 1e9)])).contains("not both"));
    assert!(err(pb(&[("kn", -1.0)])).contains("linear_pbond.kn"));
    assert!(err(pb(&[("fric", f64::NAN)])).contains("linear_pbond.fric"));
    let m = err(pb(&[("pb_tension", 1.0)]));
    assert!(m.contains("\"pb_tension\"") && m.contains("pb_ten"), "{m}");
    let mut no_ten = pb(&[]);
    no_ten.retain(|(n, _)| n != "pb_ten");
    assert!(err(no_ten).contains("linear_pbond.pb_ten: is required"));
    // Direct bond stiffness is accepted, with pb_ks defaulting to pb_kn.
    let mut direct = pb(&[]);
    direct.retain(|(n, _)| n != "pb_emod" && n != "pb_kratio");
    direct.push(("pb_kn".into(), 5e10));
    assert!(w.define_law("d", "linear_pbond", &direct).is_ok());
}

/// The energy books balance through a bond failure: the work of the prescribed motion goes
/// into the bond's strain energy, and when the bond breaks that energy is booked as released
/// (Fn_b^2 / (2 kn_b A) here, a pure pull: at the break Fn_b = -sigma_c A = -2000 N, so
/// 2000^2 / (2 * 5e10 * 0.02) = 2.0e-3 J/m). Before that tally existed the balance dropped by
/// exactly that amount at the break.
#[test]
fn energy_balances_through_a_bond_break() {
    let mut w = bonded_pair(&pb(&[("pb_mcf", 0.0)]), None);
    drive(&mut w, [1e-3, 0.0], 0.0, 0.0);
    w.cycle(1).unwrap();
    let b0 = w.energy_report().balance();
    run_to_crack(&mut w, 5000);
    w.cycle(10).unwrap();
    let e = w.energy_report();
    let expected = 2000.0f64.powi(2) / (2.0 * KN_B * A);
    // The break comes within one pull increment (1 N) of 2000 N: 0.1% on the energy.
    assert!(
        (e.bond_break - expected).abs() < 2e-3 * expected,
        "{} vs {expected}",
        e.bond_break
    );
    // Work in by the prescribed motion = strain stored then released, to the O(dt) error of
    // summing force times displacement with the half-step velocity: 1 part in 2000 steps.
    assert!(
        (e.balance() - b0).abs() < 1e-3 * expected,
        "balance moved by {}",
        e.balance() - b0
    );
}
