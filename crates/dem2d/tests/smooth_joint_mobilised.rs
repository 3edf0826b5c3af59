//! The smooth joint's mobilised start (`sj_mob = true`, docs/models/smooth_joint.md): a pair in the
//! entry half of its lateral window keeps at least m mu Fn of shear force, m the law's mean
//! mobilisation at the last pass.
//! Hand-derived single-contact cases on the law, a two-pair world where m comes from the other
//! pair, and determinism (threads, checkpoints) with the option on.
mod common;
use common::{law_params, lin, packing_world, params};
use dem2d::contact::{ContactLaw, Geometry, LawOutput, Pair, SmoothJointLaw, SmoothJointState};
use dem2d::{fix, ContactState, Law, Param, TimeStep, World};

const R: f64 = 0.01;
const DT: f64 = 1e-6;
const KN: f64 = 1e10;
const KS: f64 = 5e9;
const MU: f64 = 0.5;
const A: f64 = 2.0 * R;

fn law(mob: bool, geom: bool) -> SmoothJointLaw {
    let p = law_params(
        &[("sj_kn", KN), ("sj_ks", KS), ("sj_fric", MU)],
        &[("sj_mob", mob), ("sj_geom", geom)],
    );
    SmoothJointLaw::from_params(&p).unwrap()
}

/// One pass of two discs of radius R with the joint normal (0, 1) (b on side 2, t_j = (-1, 0)),
/// the pair's unit normal `n`, at overlap `overlap`, b moving at `v` relative to a.
fn pass(
    l: &SmoothJointLaw,
    s: &mut SmoothJointState,
    n: [f64; 2],
    overlap: f64,
    v: [f64; 2],
) -> LawOutput {
    let g = Geometry {
        n,
        overlap,
        dv: v,
        dw: 0.0,
        ra: R,
        rb: R,
        inv_m_sum: 1.0,
        dt: DT,
    };
    l.force(&g, s)
}

fn fresh(l: &SmoothJointLaw) -> SmoothJointState {
    l.new_joint_state(Pair::Particles { ra: R, rb: R }, [0.0, 1.0], 1.0)
}

// Incremental closure, b pressed straight down at 1 mm/s: each pass closes by 1e-9 m and there is
// no shear increment, so without the option Fs stays 0. b sits up and to the left of a (pair
// normal n = (-0.6, 0.8)): lateral offset (x_b - x_a) . t_j = 0.6 d > 0, the entry half of its
// window for m > 0 (b sliding along -t_j = +x). With m = 0.6 the contact holds
// Fs = 0.6 mu Fn = 0.6 * 0.5 * kn A delta at every pass (delta = k * 1e-9 after k passes:
// Fn = 2e8 N/m * delta), and the energy supplied each pass is the spring energy it adds,
// (Fs_k^2 - Fs_{k-1}^2) / (2 ks A), summing to Fs^2 / (2 ks A), the stored shear energy. On the
// other side (n = (0.6, 0.8), the exit half for m > 0) Fs stays 0 and nothing is supplied.
// m = -0.6 gives the mirror image. Exact up to rounding (1e-12 relative).
#[test]
fn an_entering_contact_holds_m_mu_fn_and_a_leaving_one_does_not() {
    for m in [0.6, -0.6] {
        let mut l = law(true, false);
        l.mob = m;
        let (entry, exit) = ([-0.6 * m.signum(), 0.8], [0.6 * m.signum(), 0.8]);
        let (mut s, mut t) = (fresh(&l), fresh(&l));
        let mut supplied = 0.0;
        for k in 1..=10 {
            let o = pass(&l, &mut s, entry, 0.0, [0.0, -1e-3]);
            let fn_ = KN * A * (k as f64 * 1e-9);
            let want = m * MU * fn_;
            assert!(
                (s.fs - want).abs() < 1e-12 * want.abs(),
                "{k}: {} {want}",
                s.fs
            );
            supplied += o.supplied;
            let o = pass(&l, &mut t, exit, 0.0, [0.0, -1e-3]);
            assert_eq!((t.fs, o.supplied), (0.0, 0.0));
        }
        let stored = s.fs * s.fs / (2.0 * KS * A);
        assert!((supplied - stored).abs() < 1e-12 * stored);
        let closure = KN * A * 1e-16 / 2.0;
        assert!((l.strain_energy(&s) - closure - stored).abs() < 1e-9 * stored);
        // Past the centre the pair keeps what it holds: the floor never lowers a force.
        let held = s.fs;
        let o = pass(&l, &mut s, exit, 0.0, [0.0, -1e-3]);
        assert_eq!((s.fs, o.supplied), (held, 0.0));
    }
}

// m = 0, or the option off, is today's law bit for bit: the same states and forces over a
// history with closing, sliding past the limit, opening and re-closing, in both closure modes.
#[test]
fn zero_mobilisation_is_the_law_without_the_option() {
    for geom in [false, true] {
        let (off, on) = (law(false, geom), law(true, geom));
        let (mut a, mut b) = (fresh(&off), fresh(&on));
        let mut overlap = 0.0;
        for k in 0..400 {
            let v = match k {
                0..=99 => [0.0, -1e-3],
                100..=299 => [2e-3, -1e-4],
                300..=349 => [0.0, 3e-3],
                _ => [1e-3, -2e-3],
            };
            overlap = (overlap - v[1] * DT).max(-1e-9);
            let n = [-0.6, 0.8];
            let (oa, ob) = (
                pass(&off, &mut a, n, overlap, v),
                pass(&on, &mut b, n, overlap, v),
            );
            assert_eq!(oa.f, ob.f);
            assert_eq!(oa.f_central, ob.f_central);
            assert_eq!(oa.friction, ob.friction);
            assert_eq!(ob.supplied, 0.0);
            assert_eq!((a.delta, a.fs, a.geo), (b.delta, b.fs, b.geo));
        }
    }
}

#[test]
fn bad_mobilised_start_values_are_errors_naming_the_field() {
    let bad = |p: &[(String, Param)]| SmoothJointLaw::from_params(p).unwrap_err().to_string();
    // A flag given as a number is refused, whatever the number.
    for m in [0.0, 0.5, 1.0] {
        let mut p = law_params(&[("sj_kn", KN), ("sj_ks", KS)], &[]);
        p.push(("sj_mob".into(), Param::Number(m)));
        let e = bad(&p);
        assert!(e.contains("sj_mob") && e.contains("true or false"), "{e}");
    }
    let e = bad(&law_params(&[("sj_kn", KN)], &[("sj_mob", true)]));
    assert!(e.contains("sj_mob") && e.contains("sj_ks"), "{e}");
    let mut w = World::new(params(|_| {})).unwrap();
    let sj = law_params(&[("sj_kn", KN), ("sj_ks", KS)], &[("sj_mob", true)]);
    w.define_law("joint", "smooth_joint", &sj).unwrap();
    let e = w
        .add_wall([0.0, 0.0], [1.0, 0.0], [0.0, 0.0], "joint", 0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("sj_mob"), "{e}");
    // Nor can a wall's law be redefined with it afterwards.
    let plain = law_params(&[("sj_kn", KN), ("sj_ks", KS)], &[]);
    w.define_law("wall_joint", "smooth_joint", &plain).unwrap();
    w.add_wall([0.0, 0.0], [1.0, 0.0], [0.0, 0.0], "wall_joint", 0)
        .unwrap();
    let e = w
        .define_law("wall_joint", "smooth_joint", &sj)
        .unwrap_err()
        .to_string();
    assert!(e.contains("sj_mob") && e.contains("wall_joint"), "{e}");
}

/// The smooth-joint state of contact `c`.
fn joint_state(w: &World, c: usize) -> &SmoothJointState {
    match &w.pp().state[c] {
        ContactState::SmoothJoint(s) => s,
        _ => panic!("contact {c} is not a smooth joint"),
    }
}

fn joint_law(w: &World) -> &SmoothJointLaw {
    match &w.laws()[w.law_index("joint").unwrap() as usize] {
        Law::SmoothJoint(l) => l,
        _ => unreachable!(),
    }
}

// Two pairs across the joint y = R, all discs' motion prescribed. Pair 1 (discs 0 below, 1
// above, x = 0, 1e-9 m inside touching so that every step counts): pressed by 1e-6 m (Fn1 = 200 N), then slid along +x until it slips at
// Fs = mu Fn1 (1000 steps of elastic shear, run 1500): m = Fs1 / (mu Fn1) = 1 exactly. Pair 2
// (x = 10 R) lists the upper disc first (disc 2 above, disc 3 below), so its contact's b is the
// lower disc, n_j = (0, -1) and t_j = (1, 0): the other side's frame. Disc 2 sits 0.2 R behind
// disc 3 in the slip direction: the lateral offset x_3 - x_2 = 0.2 R > 0 along t_j is the entry
// half for m > 0. It is then pressed straight down, with no shear increment of its own (no
// tangential relative motion along t_j): from its first loaded pass it holds
// Fs2 = m mu Fn2 = mu Fn2, and the force on its upper disc (a) is along -x like pair 1's on its
// upper disc: the same direction on the joint. (m counts pair 2 too once it is loaded, and pair
// 2 at its floor adds Fs2 / (mu Fn2) = 1 to the mean: m stays exactly 1.)
#[test]
fn a_new_contact_takes_the_mobilisation_of_the_joint_on_either_side() {
    let mut w = World::new(params(|q| {
        q.local_damping = 0.0;
        q.timestep = TimeStep::Fixed(DT);
    }))
    .unwrap();
    // Disc 2 is 0.2 R left of disc 3 (the entry half for the +x slip) and 2e-9 m from touching.
    let h = ((2.0 * R + 2e-9).powi(2) - (0.2 * R).powi(2)).sqrt();
    let (x, y) = ([0.0, 0.0, 9.8 * R, 10.0 * R], [0.0, 2.0 * R - 1e-9, h, 0.0]);
    w.add_particles(&x, &y, &[R; 4], &[2650.0; 4], &[0; 4])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    let sj = law_params(
        &[("sj_kn", KN), ("sj_ks", KS), ("sj_fric", MU)],
        &[("sj_mob", true)],
    );
    w.define_law("joint", "smooth_joint", &sj).unwrap();
    w.set_default_law("rock").unwrap();
    w.add_joint(&[[-1.0, R], [1.0, R]], "joint").unwrap();
    for i in 0..4 {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    w.particles_mut().vy[1] = -1e-3;
    w.cycle(1000).unwrap();
    w.particles_mut().vy[1] = 0.0;
    w.particles_mut().vx[1] = 1e-3;
    w.cycle(1500).unwrap();
    let c1 = (0..w.pp().len())
        .find(|&c| w.pp().ids[c] == [0, 1])
        .unwrap();
    let c2 = (0..w.pp().len())
        .find(|&c| w.pp().ids[c] == [2, 3])
        .unwrap();
    let fn1 = joint_law(&w).normal_force(joint_state(&w, c1));
    assert!((fn1 - KN * A * 1e-6).abs() < 1e-6 * fn1);
    assert_eq!(joint_state(&w, c1).fs, MU * fn1);
    assert_eq!(joint_law(&w).mob, 1.0);
    assert_eq!(joint_state(&w, c2).normal(), [0.0, -1.0]);
    // Pair 2 is 2e-9 m apart: pressed at 1 mm/s (0.98e-9 m of approach per step) it touches on
    // the fourth pass.
    w.particles_mut().vy[2] = -1e-3;
    let mut loaded = 0;
    for _ in 0..50 {
        w.cycle(1).unwrap();
        let s2 = joint_state(&w, c2);
        let fn2 = joint_law(&w).normal_force(s2);
        if fn2 > 0.0 {
            loaded += 1;
            assert!((s2.fs - MU * fn2).abs() < 1e-12 * fn2, "{} {fn2}", s2.fs);
            let on_upper = w.pp().out[c2].half(0).f; // disc 2, body a
            assert!(on_upper[0] < 0.0 && (on_upper[0] + MU * fn2).abs() < 1e-9 * fn2);
        }
        assert_eq!(joint_law(&w).mob, 1.0);
    }
    assert!(loaded >= 45, "{loaded}");
    assert!(w.energy_report().supplied > 0.0);
}

/// 3600 discs (more than one chunk of contacts) cut by a joint at mid-height whose contacts use
/// the incremental closure with the mobilised start, under gravity.
fn jointed(threads: usize) -> World {
    let mut w = packing_world(60, 60, 7, params(|p| p.gravity = [0.0, -9.81]), 0.5);
    let sj = law_params(
        &[("sj_kn", 6e9), ("sj_ks", 3e9), ("sj_fric", 0.5)],
        &[("sj_mob", true)],
    );
    w.define_law("joint", "smooth_joint", &sj).unwrap();
    w.add_joint(&[[-1.0, 60e-3], [1.0, 60e-3]], "joint")
        .unwrap();
    // The halves driven into each other and the upper one sideways, so that contacts across the
    // joint form, load and shear within the test's few hundred steps.
    for i in 0..w.particles().len() {
        let up = w.particles().y[i] > 60e-3;
        w.particles_mut().vy[i] += if up { -0.2 } else { 0.2 };
        w.particles_mut().vx[i] += if up { 0.1 } else { 0.0 };
    }
    w.set_threads(threads).unwrap();
    w
}

fn fingerprint(w: &World) -> (u64, u64, u64, u64) {
    let e = w.energy_report();
    (
        w.state_checksum(),
        joint_law(w).mob.to_bits(),
        e.supplied.to_bits(),
        e.strain.to_bits(),
    )
}

// Bitwise the same on 1 and 2 threads, and a world restored from a checkpoint goes on as the
// original (m travels with its law). The option is exercised: m is nonzero and energy supplied.
#[test]
fn mobilised_start_is_deterministic_across_threads_and_checkpoints() {
    let (mut a, mut b) = (jointed(1), jointed(2));
    for _ in 0..3 {
        a.cycle(200).unwrap();
        b.cycle(200).unwrap();
        assert_eq!(fingerprint(&a), fingerprint(&b));
    }
    assert!(a.pp().len() > dem2d::par::CHUNK);
    let mut c = World::from_bytes(&a.to_bytes().unwrap()).unwrap();
    assert_eq!(joint_law(&c).mob, joint_law(&a).mob);
    a.cycle(300).unwrap();
    c.cycle(300).unwrap();
    assert_eq!(fingerprint(&a), fingerprint(&c));
}
