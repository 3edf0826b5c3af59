//! Engine checks of the smooth-joint law (docs/models/smooth_joint.md): friction, dilation,
//! bonded breaks, Barton-Bandis closure, joint-side checking in the assignment rule, joint
//! validation and checkpoints.
//!
//! Pair set-up (`pair`): discs of radius R = 0.01 m, a at the origin below a horizontal joint
//! y = R, b at (0, 2R) above it, both with every degree of freedom fixed (velocities exactly
//! as prescribed), dt = 1e-6 s, no damping. Joint law: sj_kn = 1e10 Pa/m, sj_ks = 5e9 Pa/m,
//! A = 2 R = 0.02 m^2 per metre, so kn A = 2e8 N/m and ks A = 1e8 N/m. b lies on side 2, so the
//! contact's joint normal is n_j = (0, 1) and its shear axis t_j = (-1, 0).
mod common;
use common::{lin, params};
use dem2d::{fix, CrackMode, Error, Law, TimeStep, World};

const R: f64 = 0.01;
const DT: f64 = 1e-6;
const KN: f64 = 1e10;
const KS: f64 = 5e9;
const A: f64 = 2.0 * R;

fn kv(list: &[(&str, f64)]) -> Vec<(String, f64)> {
    list.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

fn joint_params(extra: &[(&str, f64)]) -> Vec<(String, f64)> {
    let mut v = kv(&[("sj_kn", KN), ("sj_ks", KS), ("sj_fric", 0.5)]);
    for (k, x) in extra {
        v.retain(|(n, _)| n != k);
        v.push((k.to_string(), *x));
    }
    v
}

fn pair(p: &[(String, f64)], b: [f64; 2]) -> World {
    let mut w = World::new(params(|q| {
        q.local_damping = 0.0;
        q.timestep = TimeStep::Fixed(DT);
    }))
    .unwrap();
    w.add_particles(&[0.0, b[0]], &[0.0, b[1]], &[R, R], &[2650.0; 2], &[0, 0])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    w.define_law("joint", "smooth_joint", p).unwrap();
    w.set_default_law("rock").unwrap();
    w.add_joint(&[[-1.0, R], [1.0, R]], "joint").unwrap();
    for i in 0..2 {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    w
}

/// (Fn, Fs) of the only particle-particle contact, read from the candidate list.
fn forces(w: &World) -> (f64, f64) {
    let law = &w.laws()[w.pp().law[0] as usize];
    law.normal_shear(&w.pp().state[0])
}

fn set_v(w: &mut World, i: usize, v: [f64; 2]) {
    w.particles_mut().vx[i] = v[0];
    w.particles_mut().vy[i] = v[1];
}

#[test]
fn contact_state_stays_small() {
    eprintln!(
        "sizes: ContactState {} LinearState {} ParallelBondState {} SmoothJointState {}",
        std::mem::size_of::<dem2d::ContactState>(),
        std::mem::size_of::<dem2d::contact::LinearState>(),
        std::mem::size_of::<dem2d::contact::ParallelBondState>(),
        std::mem::size_of::<dem2d::contact::SmoothJointState>()
    );
    // The parallel bond's state (40 bytes) sets the enum's size; the joint's (56 bytes, with the
    // geometric mode's force across and reference offset) is boxed so that it does not grow
    // every contact's slot.
    assert!(std::mem::size_of::<dem2d::contact::SmoothJointState>() <= 56);
    assert!(std::mem::size_of::<dem2d::ContactState>() <= 48);
}

// Normal motion blocked, dilation psi = 20 degrees. b is first pressed down at 1 mm/s for 1000
// steps (b starts 1 nm inside touching, so every step counts): delta = 1000 * 1e-9 = 1e-6 m and
// Fn0 = kn A delta = 200 N. Then b slides along +x at 1 mm/s with no normal motion. Elastic until
// |Fs| = mu Fn0 = 100 N, i.e. 100 / (ks A * 1e-9) = 1000 steps; after that every step slips by
// ds = (|Fs*| - mu Fn_prev) / (ks A), Fs = mu Fn_prev (the limit uses Fn before dilation) and
// Fn += kn A tan(psi) ds. Summed: Fn - Fn0 = kn A tan(psi) * slip, with slip = total shear
// displacement - |Fs| / (ks A) (the elastic part). Both relations hold to rounding (1e-9
// relative), and the steady slip per step tends to v dt / (1 + mu tan(psi) kn / ks).
#[test]
fn blocked_dilation_raises_normal_force_by_kn_a_tan_psi_per_slip() {
    let psi = 20f64.to_radians();
    let mut w = pair(
        &joint_params(&[("sj_da", 20f64.to_radians())]),
        [0.0, 2.0 * R - 1e-9],
    );
    set_v(&mut w, 1, [0.0, -1e-3]);
    w.cycle(1000).unwrap();
    let (fn0, fs0) = forces(&w);
    assert!((fn0 - 200.0).abs() < 1e-6, "{fn0}");
    assert_eq!(fs0, 0.0);
    assert_eq!(w.pp().law[0], w.law_index("joint").unwrap());
    set_v(&mut w, 1, [1e-3, 0.0]);
    let mut prev_fn = fn0;
    let mut slipping = 0;
    for k in 1..=4000u32 {
        w.cycle(1).unwrap();
        let (fnk, fsk) = forces(&w);
        let shear_disp = k as f64 * 1e-9;
        if fnk > prev_fn {
            slipping += 1;
            // Shear force at the limit of the previous normal force; b pushed back along -x.
            assert!(
                (fsk - 0.5 * prev_fn).abs() < 1e-9 * fsk,
                "step {k}: {fsk} vs {prev_fn}"
            );
            let slip = shear_disp - fsk.abs() / (KS * A);
            let expect = fn0 + KN * A * psi.tan() * slip;
            assert!(
                (fnk - expect).abs() < 1e-9 * fnk,
                "step {k}: {fnk} vs {expect}"
            );
        } else {
            assert!(k <= 1000, "elastic beyond step {k}");
            assert!((fsk - KS * A * shear_disp).abs() < 1e-9, "step {k}");
        }
        prev_fn = fnk;
    }
    assert!(slipping >= 2999, "{slipping} slipping steps");
    let (f1, _) = forces(&w);
    w.cycle(1).unwrap();
    let step_slip = (forces(&w).0 - f1) / (KN * A * psi.tan());
    let steady = 1e-9 / (1.0 + 0.5 * psi.tan() * KN / KS);
    assert!(
        (step_slip - steady).abs() < 1e-3 * steady,
        "{step_slip} vs {steady}"
    );
}

// Bonded joint, pulled apart at 1 mm/s: the closure drops by 1e-9 m a step, so the normal stress
// Fn/A = kn delta falls by kn * 1e-9 = 10 Pa a step and reaches -sj_ten = -1e4 Pa after 1000
// steps (crack recorded at step 999, +-1 for the rounding of the sum).
#[test]
fn bonded_joint_breaks_in_tension_at_its_tensile_strength() {
    let p = joint_params(&[
        ("sj_ten", 1e4),
        ("sj_coh", 1e4),
        ("sj_fa", 30f64.to_radians()),
    ]);
    let mut w = pair(&p, [0.0, 2.0 * R]);
    assert_eq!(w.install_bonds("joint", 1e-9).unwrap(), 1);
    assert_eq!(w.bond_counts(), (1, 1));
    set_v(&mut w, 1, [0.0, 1e-3]);
    let b0 = w.energy_report().balance(); // the prescribed velocity's kinetic energy
    w.cycle(990).unwrap();
    let (fn_, _) = forces(&w);
    assert!(
        (fn_ + 990.0 * 10.0 * A).abs() < 1e-6,
        "bonded joints carry tension: {fn_}"
    );
    w.cycle(20).unwrap();
    assert_eq!(w.cracks().len(), 1);
    let c = w.cracks()[0];
    assert_eq!(c.mode, CrackMode::Tension);
    assert!((c.step as i64 + 1 - 1000).abs() <= 1, "step {}", c.step);
    assert!(
        (-c.normal_stress - 1e4).abs() <= 10.0 + 1e-6,
        "{}",
        c.normal_stress
    );
    assert!((c.width - A).abs() < 1e-15);
    assert_eq!(w.bond_counts(), (0, 1));
    assert_eq!(forces(&w), (0.0, 0.0), "a broken joint in tension is open");
    // The work of the pull went into the bond and came out as released energy: the books
    // balance through the break, to the last step's work increment, which the break removes
    // before it is summed (2 parts in 1000 steps of a quadratic energy).
    let e = w.energy_report();
    let released = 0.5 * (1e4 * A).powi(2) / (KN * A); // Fn^2 / (2 kn A) at the break
    assert!(
        (e.bond_break - released).abs() < 3e-3 * released,
        "{} vs {released}",
        e.bond_break
    );
    assert!(
        (e.balance() - b0).abs() < 3e-3 * released,
        "balance moved by {}",
        e.balance() - b0
    );
}

// Pre-compressed by 500 steps at 1 mm/s: sigma = kn * 500e-9 = 5000 Pa (Fn = 100 N). Then sheared
// at 1 mm/s: tau = ks * 1e-9 = 5 Pa per step; strength c + sigma tan(phi) = 1e4 + 5000 tan(30)
// = 12886.75 Pa, reached at step ceil(12886.75 / 5) = 2578 of shearing. Once broken, friction
// holds the shear force at mu Fn = 50 N from that same step on.
#[test]
fn bonded_joint_breaks_in_shear_at_cohesion_plus_friction() {
    let p = joint_params(&[
        ("sj_ten", 1e4),
        ("sj_coh", 1e4),
        ("sj_fa", 30f64.to_radians()),
    ]);
    let mut w = pair(&p, [0.0, 2.0 * R]);
    w.install_bonds("joint", 1e-9).unwrap();
    set_v(&mut w, 1, [0.0, -1e-3]);
    w.cycle(500).unwrap();
    assert!((forces(&w).0 - 100.0).abs() < 1e-6);
    set_v(&mut w, 1, [1e-3, 0.0]);
    let b0 = w.energy_report().balance(); // the new prescribed velocity changed the kinetic energy
    let strength = 1e4 + 5000.0 * 30f64.to_radians().tan();
    let mut broke_at = None;
    for k in 1..=2700u64 {
        w.cycle(1).unwrap();
        if !w.cracks().is_empty() {
            broke_at = Some(k);
            break;
        }
    }
    let k = broke_at.expect("no shear break");
    assert_eq!(k, (strength / 5.0).ceil() as u64);
    let c = w.cracks()[0];
    assert_eq!(c.mode, CrackMode::Shear);
    assert!(
        (c.shear_stress - strength).abs() <= 5.0,
        "{}",
        c.shear_stress
    );
    assert!((c.normal_stress - 5000.0).abs() < 1e-6);
    let (fn_, fs) = forces(&w);
    assert!(
        (fn_ - 100.0).abs() < 1e-6 && (fs - 50.0).abs() < 1e-9,
        "{fn_} {fs}"
    );
    w.cycle(10).unwrap();
    assert!((forces(&w).1 - 50.0).abs() < 1e-9);
    // Energy: the shear spring drops from the strength to mu Fn at the break; the difference,
    // less the friction booked on that step's slip, is released; the books balance.
    let e = w.energy_report();
    assert!(e.bond_break > 0.0);
    let scale = e.boundary.abs();
    assert!(
        (e.balance() - b0).abs() < 3e-3 * scale,
        "balance moved {} of {scale}",
        e.balance() - b0
    );
}

// Barton-Bandis closure with the planar mortar joint of the improved shear box genesis study
// (its Table 4; docs/references.md): k_ini = 6 GPa/m, delta_lim = 0.397 mm,
// k_wall = 100 GPa/m, delta_max = 0.3 mm. b (radius 1 mm here, A = 2 mm) closes at 10 mm/s,
// 1e-8 m a step, to 0.35 mm. Below delta_max sigma_n = Fn / A must be the hyperbola
// k_ini delta / (1 - delta / delta_lim); above it the slope must be k_wall, continuing from
// sigma(delta_max) = 6e9 * 3e-4 / (1 - 0.3/0.397) = 7.3670 MPa. The law evaluates the closed
// form on the accumulated closure, so the 3% the requirement allows is met with 1e-9 to spare;
// the hyperbola would reach 6e9 * 3.5e-4 / (1 - 0.35/0.397) = 17.7 MPa at 0.35 mm where the wall
// stiffness gives 12.37 MPa: the switch is what keeps the closure bounded.
#[test]
fn barton_bandis_closure_follows_the_hyperbola_then_the_wall_stiffness() {
    let (kini, vm, kwall, dmax) = (6e9, 0.397e-3, 100e9, 0.3e-3);
    let r = 1e-3;
    let mut w = World::new(params(|q| {
        q.local_damping = 0.0;
        q.timestep = TimeStep::Fixed(DT);
    }))
    .unwrap();
    w.add_particles(
        &[0.0, 0.0],
        &[0.0, 2.0 * r - 1e-12],
        &[r, r],
        &[2650.0; 2],
        &[0, 0],
    )
    .unwrap();
    w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    let bb = kv(&[
        ("sj_bb_kini", kini),
        ("sj_bb_vm", vm),
        ("sj_bb_kwall", kwall),
        ("sj_bb_dmax", dmax),
    ]);
    w.define_law("joint", "smooth_joint", &bb).unwrap();
    w.set_default_law("rock").unwrap();
    w.add_joint(&[[-1.0, r], [1.0, r]], "joint").unwrap();
    for i in 0..2 {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    set_v(&mut w, 1, [0.0, -1e-2]);
    let sigma_max = kini * dmax / (1.0 - dmax / vm);
    assert!((sigma_max - 7.3670e6).abs() < 1e3);
    for k in 1..=350u32 {
        w.cycle(100).unwrap();
        let delta = k as f64 * 100.0 * 1e-8;
        let sigma = forces(&w).0 / (2.0 * r);
        let expect = if delta <= dmax {
            kini * delta / (1.0 - delta / vm)
        } else {
            sigma_max + kwall * (delta - dmax)
        };
        assert!(
            (sigma - expect).abs() < 1e-9 * expect,
            "delta {delta}: {sigma} vs {expect}"
        );
    }
}

/// Contacts (a, b, law) of the candidate list.
fn laws_of(w: &World) -> Vec<(u32, u32, u16)> {
    (0..w.pp().len())
        .map(|c| (w.pp().ids[c][0], w.pp().ids[c][1], w.pp().law[c]))
        .collect()
}

// Joint y = 0. Particle 0 at (0, -R) and 2 at (0.05, -R) lie on side 1, particle 1 at
// (0.1, R) on side 2. Particle 1 is then moved across the joint, to touch 0 from the right, and 2
// is moved to touch 0 from the left: 0-1 must be a smooth joint (1 keeps its recorded side even
// though it now sits below the joint), 0-2 the group table's law. With checking off, the same
// crossing contact gets the group table's law.
#[test]
fn contacts_across_recorded_sides_are_smooth_joints_whenever_they_form() {
    for checking in [true, false] {
        let mut w = World::new(params(|_| {})).unwrap();
        let (xs, ys) = ([0.0, 0.1, 0.05], [-R, R, -R]);
        w.add_particles(&xs, &ys, &[R; 3], &[2650.0; 3], &[0; 3])
            .unwrap();
        w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
        w.define_law("joint", "smooth_joint", &joint_params(&[]))
            .unwrap();
        w.set_default_law("rock").unwrap();
        assert_eq!(w.add_joint(&[[-1.0, 0.0], [1.0, 0.0]], "joint").unwrap(), 0);
        assert_eq!(w.joint_sides(), &[0, 1, 0]);
        w.set_joint_side_checking(checking);
        for i in 0..3 {
            w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
        }
        w.cycle(1).unwrap();
        assert!(w.pp().is_empty(), "nothing is near anything yet");
        w.particles_mut().x[1] = 1.99 * R;
        w.particles_mut().y[1] = -R;
        w.particles_mut().x[2] = -1.99 * R;
        w.invalidate();
        w.cycle(1).unwrap();
        let (rock, joint) = (w.law_index("rock").unwrap(), w.law_index("joint").unwrap());
        let across = if checking { joint } else { rock };
        assert_eq!(
            laws_of(&w),
            vec![(0, 1, across), (0, 2, rock)],
            "checking {checking}"
        );
        assert_eq!(w.joint_sides(), &[0, 1, 0], "recorded sides never change");
    }
}

// The "cut" method: contacts that exist when a joint is added become smooth joints at once, and
// install_bonds then bonds the rock contacts but never one across the joint with the rock law.
#[test]
fn adding_a_joint_cuts_existing_contacts() {
    let mut w = World::new(params(|_| {})).unwrap();
    let ys = [-R, R, 3.0 * R];
    w.add_particles(&[0.0; 3], &ys, &[R; 3], &[2650.0; 3], &[0; 3])
        .unwrap();
    let pb = kv(&[
        ("kn", 1e6),
        ("pb_kn", 1e9),
        ("pb_ten", 1e6),
        ("pb_coh", 1e6),
    ]);
    w.define_law("rock", "linear_pbond", &pb).unwrap();
    w.define_law("joint", "smooth_joint", &joint_params(&[]))
        .unwrap();
    w.set_default_law("rock").unwrap();
    w.cycle(1).unwrap();
    let rock = w.law_index("rock").unwrap();
    assert_eq!(laws_of(&w), vec![(0, 1, rock), (1, 2, rock)]);
    w.add_joint(&[[-1.0, 0.0], [1.0, 0.0]], "joint").unwrap();
    let joint = w.law_index("joint").unwrap();
    assert_eq!(laws_of(&w), vec![(0, 1, joint), (1, 2, rock)]);
    assert_eq!(w.install_bonds("rock", 1e-9).unwrap(), 1);
    match &w.laws()[joint as usize] {
        Law::SmoothJoint(_) => {}
        l => panic!("{}", l.kind()),
    }
}

// Side rule on a saw-tooth (0,0) (1,1) (2,0) (3,1) (4,0), walked left to right so side 2 is
// above: points just above and below a peak and a valley (where the nearest point is a vertex),
// on the flanks, beyond the ends, and on an inclined segment at 30 degrees (side 2 is on its
// left, i.e. towards (-sin 30, cos 30)).
#[test]
fn side_rule_for_profiles_and_inclined_segments() {
    let saw = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0], [4.0, 0.0]];
    let cases = [
        ([1.0, 1.1], true),
        ([1.0, 0.9], false),
        ([2.0, -0.1], false),
        ([2.0, 0.1], true),
        ([0.9, 1.2], true),
        ([1.5, 0.6], true),
        ([1.5, 0.4], false),
        ([-0.5, 0.2], true),
        ([4.5, -0.7], false),
    ];
    let mut w = World::new(params(|_| {})).unwrap();
    let x: Vec<f64> = cases.iter().map(|c| c.0[0]).collect();
    let y: Vec<f64> = cases.iter().map(|c| c.0[1]).collect();
    let n = x.len();
    w.add_particles(&x, &y, &vec![0.01; n], &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("joint", "smooth_joint", &joint_params(&[]))
        .unwrap();
    w.add_joint(&saw, "joint").unwrap();
    let (s, c) = 30f64.to_radians().sin_cos();
    w.add_joint(&[[-c, -s], [c, s]], "joint").unwrap();
    // Particles added after the joints record their sides when added.
    w.add_particles(
        &[-0.1 * s, 0.1 * s],
        &[0.1 * c, -0.1 * c],
        &[0.01; 2],
        &[2650.0; 2],
        &[0; 2],
    )
    .unwrap();
    let sides = w.joint_sides();
    for (i, (p, above)) in cases.iter().enumerate() {
        assert_eq!(sides[i] & 1 == 1, *above, "point {p:?}");
    }
    assert_eq!(sides[n] >> 1, 1);
    assert_eq!(sides[n + 1] >> 1, 0);
}

#[test]
fn bad_joints_are_clear_errors() {
    let mut w = World::new(params(|_| {})).unwrap();
    w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    w.define_law("joint", "smooth_joint", &joint_params(&[]))
        .unwrap();
    let msg = |r: Result<usize, Error>| r.unwrap_err().to_string();
    let mut m = msg(w.add_joint(&[[0.0, 0.0]], "joint"));
    assert!(m.contains("at least 2 points"), "{m}");
    m = msg(w.add_joint(&[[0.0, 0.0], [f64::NAN, 1.0]], "joint"));
    assert!(
        m.contains("joint polyline[1]") && m.contains("not a finite point"),
        "{m}"
    );
    m = msg(w.add_joint(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]], "joint"));
    assert!(
        m.contains("segment 1 (points 1 and 2) has zero length"),
        "{m}"
    );
    let z = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
    m = msg(w.add_joint(&z, "joint"));
    assert!(m.contains("segments 0 and 2 intersect"), "{m}");
    m = msg(w.add_joint(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]], "joint"));
    assert!(m.contains("doubles back"), "{m}");
    m = msg(w.add_joint(&[[0.0, 0.0], [1.0, 0.0]], "rock"));
    assert!(m.contains("needs a smooth_joint law"), "{m}");
    m = msg(w.add_joint(&[[0.0, 0.0], [1.0, 0.0]], "nope"));
    assert!(m.contains("nope"), "{m}");
    for j in 0..32 {
        let y = j as f64;
        w.add_joint(&[[0.0, y], [1.0, y]], "joint").unwrap();
    }
    m = msg(w.add_joint(&[[0.0, 40.0], [1.0, 40.0]], "joint"));
    assert!(m.contains("at most 32 joints"), "{m}");
    // Law parameters.
    let bad = |p: &[(&str, f64)]| {
        World::new(params(|_| {}))
            .unwrap()
            .define_law("j", "smooth_joint", &kv(p))
            .unwrap_err()
            .to_string()
    };
    assert!(bad(&[("sj_ks", 1.0)]).contains("sj_kn"));
    assert!(bad(&[("sj_kn", -1.0)]).contains("smooth_joint.sj_kn"));
    assert!(bad(&[("sj_kn", 1.0), ("sj_da", 95f64.to_radians())]).contains("sj_da"));
    assert!(bad(&[("sj_kn", 1.0), ("sj_bb_kini", 1.0)]).contains("not a mix"));
    let bb = [
        ("sj_bb_kini", 1.0),
        ("sj_bb_vm", 1e-3),
        ("sj_bb_kwall", 1.0),
    ];
    assert!(bad(&[bb[0], bb[1], bb[2], ("sj_bb_dmax", 2e-3)]).contains("sj_bb_dmax"));
    assert!(bad(&[("sj_kn", 1.0), ("sj_foo", 1.0)]).contains("sj_foo"));
}

// Joints, sides and joint contacts survive a checkpoint, and the restored world goes on exactly
// as the original (bitwise-equal kinematics).
#[test]
fn checkpoint_round_trip_with_joints() {
    let mut w = pair(
        &joint_params(&[("sj_da", 5f64.to_radians())]),
        [0.0, 2.0 * R - 1e-9],
    );
    set_v(&mut w, 1, [1e-3, -1e-3]);
    w.cycle(500).unwrap();
    w.set_joint_side_checking(false);
    let mut copy = World::from_bytes(&w.to_bytes().unwrap()).unwrap();
    assert_eq!(copy.joints(), w.joints());
    assert!(!copy.joint_side_checking());
    assert_eq!(forces(&copy), forces(&w));
    w.cycle(300).unwrap();
    copy.cycle(300).unwrap();
    assert_eq!(copy.state_checksum(), w.state_checksum());
    assert_eq!(forces(&copy), forces(&w));
}

#[path = "common/joint_block.rs"]
mod joint_block;

/// Settle the block under its load, push it, and return the settled sample then window averages
/// of the joint forces (4000 steps each, 25 windows: 0.1 million steps of 0.67 us at 10 mm/s,
/// about 0.7 mm of slip) with the block's position at the end of each window.
fn slide(theta: f64, psi: f64) -> (joint_block::Block, Vec<joint_block::Sample>) {
    let mut b = joint_block::block(theta, psi);
    b.w.cycle(3000).unwrap();
    let s0 = b.sample();
    assert!(
        (s0.normal - 1000.0).abs() < 1e-6,
        "settled under its load: {s0:?}"
    );
    b.start_pushing();
    let mut out = vec![s0];
    for _ in 0..25 {
        let (mut shear, mut normal) = (0.0, 0.0);
        for _ in 0..4000 {
            b.w.cycle(1).unwrap();
            let s = b.sample();
            shear += s.shear / 4000.0;
            normal += s.normal / 4000.0;
        }
        assert!(
            b.only_joints_across(),
            "a contact across the joint that is not a joint"
        );
        out.push(joint_block::Sample {
            shear,
            normal,
            ..b.sample()
        });
    }
    (b, out)
}

// Sliding at mu: the shear and normal force the joint transmits (summed over the contacts across
// it, as the improved shear box genesis study measures them) keep |shear| / normal = mu_j = 0.5
// within 2% once the block slides. Each slipping contact holds Fs = mu Fn exactly; what departs
// from mu are the contacts renewed as the discs slide past each other, which start at zero force
// and stick briefly (about 1% on the inclined joint, 0 on the horizontal one where the lattice
// renews whole columns at once). The first two windows hold the onset (the wall closing its 0.05 mm
// gap, then the elastic shear), so checks start at the third. The normal force stays at the applied
// 1000 N within 2%. The wall's push is not used: local damping (0.7 per world axis) adds a drag to
// the vibrating bonded block, so the push exceeds the joint's shear by 5-55%.
#[test]
fn bonded_block_slides_at_mu_on_horizontal_and_inclined_joints() {
    for theta in [0.0, 30.0] {
        let (_, s) = slide(theta, 0.0);
        for (k, w) in s.iter().enumerate().skip(3) {
            let ratio = -w.shear / w.normal;
            let ok = (ratio - joint_block::MU).abs() < 0.02 * joint_block::MU;
            assert!(ok, "theta {theta}, window {k}: ratio {ratio}");
            assert!((w.normal - 1000.0).abs() < 20.0, "theta {theta}: {w:?}");
        }
        assert!(s[25].u - s[0].u > 6e-4, "slid {}", s[25].u - s[0].u);
    }
}

// Dilation psi = 5 degrees with free normal motion: under a constant load each contact's
// closure stays at the value that carries it, so every tan(psi) ds of dilation must be given
// back by the block rising tan(psi) ds: rise / slip = tan(5 deg) = 0.08749. Measured from the
// end of the onset windows to the end (0.63 mm of slip, 0.058 mm of rise, well within the 0.5 mm
// by which the block's discs reach into the lower row, so no contact is lost to the rise). The
// slip includes the elastic shear displacement, constant once sliding. 2% covers the sinking
// of renewed contacts (~1e-7 m each, against a rise of ~6e-5 m).
#[test]
fn block_rises_by_tan_psi_per_unit_slip() {
    for theta in [0.0, 30.0] {
        let (_, s) = slide(theta, 5.0);
        let (a, b) = (s[3], s[25]);
        let slope = (b.v - a.v) / (b.u - a.u);
        let expect = 5f64.to_radians().tan();
        assert!(
            (slope - expect).abs() < 0.02 * expect,
            "theta {theta}: {slope} vs {expect}"
        );
    }
}

// Section normalisation. Four pairs of discs of radius R stacked across the joint y = R at
// x = 0, 2R, 4R, 6R, each pair overlapping by 1 um (b above), and a joint polyline 10R long: the
// PFC sections 2R add up to 8R, so the factor is 10R / 8R = 1.25 and every section becomes 2.5R.
// Each contact keeps its closure and shear stress, so Fn = kn (1.25 A) delta. A fifth pair that
// touches only later gets the same factor. A joint with no loaded contact, or a missing one, is
// an error. Exact arithmetic apart from the sum of four sections (1e-15).
#[test]
fn normalized_sections_add_up_to_the_joint_length() {
    let mut w = World::new(params(|q| {
        q.local_damping = 0.0;
        q.timestep = TimeStep::Fixed(DT);
    }))
    .unwrap();
    let xs = [0.0, 2.0 * R, 4.0 * R, 6.0 * R, 9.0 * R];
    let (mut x, mut y) = (vec![], vec![]);
    for (k, &xi) in xs.iter().enumerate() {
        // The last pair starts 1 um apart: it touches only once its top disc has moved down.
        let gap = if k == 4 { 1e-6 } else { -1e-6 };
        x.extend([xi, xi]);
        y.extend([0.0, 2.0 * R + gap]);
    }
    let n = x.len();
    w.add_particles(&x, &y, &vec![R; n], &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    w.define_law("joint", "smooth_joint", &joint_params(&[]))
        .unwrap();
    w.set_default_law("rock").unwrap();
    let j = w.add_joint(&[[-R, R], [9.0 * R, R]], "joint").unwrap();
    for i in 0..n {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    let err = w.normalize_joint_sections(j).unwrap_err();
    assert!(err.to_string().contains("carries load"), "{err}");
    assert!(w.normalize_joint_sections(1).is_err());
    assert_eq!(w.joint_section_scale(j).unwrap(), 1.0);
    // Each stacked pair closes by 1 um more in its first step (b moves down at 1 mm/s).
    for k in 0..4 {
        w.particles_mut().vy[2 * k + 1] = -1e-3;
    }
    w.cycle(1).unwrap();
    let fns = |w: &World| -> Vec<f64> {
        (0..w.pp().len())
            .map(|c| {
                w.laws()[w.pp().law[c] as usize]
                    .normal_shear(&w.pp().state[c])
                    .0
            })
            .collect()
    };
    let before = fns(&w);
    let scale = w.normalize_joint_sections(j).unwrap();
    assert!((scale - 1.25).abs() < 1e-15, "{scale}");
    let after = fns(&w);
    let mut loaded = 0;
    for c in 0..w.pp().len() {
        // Neighbours on one side (2R apart) are rock candidates.
        let dem2d::ContactState::SmoothJoint(s) = &w.pp().state[c] else {
            continue;
        };
        assert!((s.area - 2.5 * R).abs() < 1e-15);
        if before[c] > 0.0 {
            loaded += 1;
            assert!((after[c] / before[c] - 1.25).abs() < 1e-12);
        }
    }
    assert_eq!(loaded, 4);
    // The fifth pair closes: its top disc moves down 2 um.
    for k in 0..4 {
        w.particles_mut().vy[2 * k + 1] = 0.0;
    }
    w.particles_mut().vy[9] = -1e-3;
    w.cycle(2000).unwrap();
    let last = (0..w.pp().len())
        .find(|&c| w.pp().ids[c] == [8, 9])
        .expect("the fifth pair is a candidate");
    let dem2d::ContactState::SmoothJoint(s) = &w.pp().state[last] else {
        panic!("a joint contact")
    };
    assert!(s.delta > 0.0 && (s.area - 2.5 * R).abs() < 1e-15);
}
