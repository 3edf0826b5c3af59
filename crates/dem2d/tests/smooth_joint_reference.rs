//! A joint's reference surfaces (`World::set_joint_reference`): in the geometric closure a pair
//! across the joint closes by its discs' approach along n_j since the reference, whenever it
//! meets, instead of by its discs' whole extent overlap.
//!
//! Set-up: discs of radius R = 0.01 m on either side of the horizontal joint y = 0 (side 2 above,
//! so n_j = (0, 1) with b above), every degree of freedom fixed, dt = 1e-6 s, no damping. Joint
//! law: kn = 1e10 Pa/m, ks = 5e9 Pa/m, mu = 0.5, A = 2 R = 0.02 m^2 per metre, so kn A = 2e8
//! N/m. Disc a sits at (0, -0.4 R): its centre 0.4 R below the joint, as a cut leaves a disc that
//! straddles the line. b's reference place is (0, 1.2 R), aligned with a: their extents overlap by
//! g0 = 2R - 1.6 R = 0.4 R at the reference, which the reference makes the unloaded state.
//! Aligned (x_b = x_a) the pair is off the creation ramp (u = s / g = 1), so Fn = kn A delta.
//!
//! Tolerance: the geometric closure is kept in f32 (6e-8 relative of the extent overlap 0.4 R =
//! 4 mm, i.e. 2.4e-10 m, and the offset likewise), against the 1 um closures asserted: 1e-3
//! relative of kn A 1 um covers both roundings with a margin of four.
mod common;
use common::{law_params, lin, params};
use dem2d::{fix, Param, TimeStep, World};

const R: f64 = 0.01;
const DT: f64 = 1e-6;
const KN: f64 = 1e10;
const A: f64 = 2.0 * R;
const CLOSE: f64 = 1e-6;
const Y_A: f64 = -0.4 * R;
const Y_B: f64 = 1.2 * R;

fn joint_law(geom: bool) -> Vec<(String, Param)> {
    law_params(
        &[("sj_kn", KN), ("sj_ks", 5e9), ("sj_fric", 0.5)],
        &[("sj_geom", geom)],
    )
}

/// a at (0, Y_A), b at (x_b, y_b), both fixed, the joint y = 0; the reference taken now if
/// `reference`.
fn world(geom: bool, x_b: f64, y_b: f64, reference: bool) -> World {
    world_with(&joint_law(geom), x_b, y_b, reference)
}

/// The joint law psi = atan(0.5), ks = 5e9 Pa/m, mu = 0.5, geometric, plus `extra`.
fn dilating_law(extra: &[(&str, f64)]) -> Vec<(String, Param)> {
    let mut numbers = vec![
        ("sj_kn", KN),
        ("sj_ks", 5e9),
        ("sj_fric", 0.5),
        ("sj_da", 0.5f64.atan()),
    ];
    numbers.extend(extra);
    law_params(&numbers, &[("sj_geom", true)])
}

/// `world` with the joint law `law`.
fn world_with(law: &[(String, Param)], x_b: f64, y_b: f64, reference: bool) -> World {
    let mut w = World::new(params(|q| {
        q.local_damping = 0.0;
        q.timestep = TimeStep::Fixed(DT);
    }))
    .unwrap();
    w.add_particles(&[0.0, x_b], &[Y_A, y_b], &[R, R], &[2650.0; 2], &[0; 2])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    w.define_law("joint", "smooth_joint", law).unwrap();
    w.set_default_law("rock").unwrap();
    let j = w.add_joint(&[[-10.0, 0.0], [10.0, 0.0]], "joint").unwrap();
    if reference {
        w.set_joint_reference(j).unwrap();
    }
    for i in 0..2 {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    w
}

/// Move b to (x, y) and take one step; b's normal force on the pair (0 without a contact).
fn put_b(w: &mut World, x: f64, y: f64) -> f64 {
    let p = w.particles();
    let (mut xs, mut ys) = (p.x.clone(), p.y.clone());
    xs[1] = x;
    ys[1] = y;
    w.set_positions(&xs, &ys).unwrap();
    w.cycle(1).unwrap();
    normal_force(w)
}

fn normal_force(w: &World) -> f64 {
    if w.pp().is_empty() {
        return 0.0;
    }
    w.laws()[w.pp().law[0] as usize]
        .normal_shear(&w.pp().state[0])
        .0
}

fn close_to(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-3 * KN * A * CLOSE
}

// At the reference the straddling pair carries nothing; pressed 1 um closer it carries kn A 1 um.
// Without the reference the same pair carries its whole extent overlap, kn A (0.4 R + 1 um),
// 4001 times as much: the reason a cut specimen needs it.
#[test]
fn a_straddling_pair_closes_by_its_approach_since_the_reference() {
    let mut w = world(true, 0.0, Y_B, true);
    w.cycle(1).unwrap();
    assert!(close_to(normal_force(&w), 0.0), "{}", normal_force(&w));
    let f = put_b(&mut w, 0.0, Y_B - CLOSE);
    assert!(close_to(f, KN * A * CLOSE), "{f} vs {}", KN * A * CLOSE);

    let mut plain = world(true, 0.0, Y_B, false);
    let f = put_b(&mut plain, 0.0, Y_B - CLOSE);
    let want = KN * A * (0.4 * R + CLOSE);
    assert!((f - want).abs() <= 1e-6 * want, "{f} vs {want}");
}

// b starts 3 R to the side (no contact), and the pair meets only after the reference, aligned and
// 1 um closer than b's reference height: it closes by that 1 um at once (the surfaces' state),
// where the incremental closure starts a new contact at 0.
#[test]
fn a_pair_that_meets_after_the_reference_starts_with_the_surfaces_closure() {
    let mut w = world(true, 3.0 * R, Y_B, true);
    w.cycle(1).unwrap();
    assert_eq!(w.pp().len(), 0, "no contact at the reference");
    let f = put_b(&mut w, 0.0, Y_B - CLOSE);
    assert!(close_to(f, KN * A * CLOSE), "{f} vs {}", KN * A * CLOSE);

    let mut inc = world(false, 3.0 * R, Y_B, true);
    inc.cycle(1).unwrap();
    let f = put_b(&mut inc, 0.0, Y_B - CLOSE);
    assert_eq!(f, 0.0, "the incremental closure ignores the reference");
}

// A pair that parts and meets again while still in the neighbour list (the force pass sends it
// to `open`) starts again from its offset, not from its whole extent overlap.
#[test]
fn a_pair_that_parts_and_meets_again_keeps_its_offset() {
    let mut w = world(true, 0.0, Y_B, true);
    put_b(&mut w, 0.0, Y_B - CLOSE);
    // Apart by 1% of R: inside the list's margin (0.2 r_min), so the contact stays listed.
    let apart = (2.0 * R + 0.01 * R) - 1.6 * R;
    let f = put_b(&mut w, 0.0, Y_B + apart);
    assert_eq!(f, 0.0);
    assert_eq!(w.pp().len(), 1, "still listed");
    let f = put_b(&mut w, 0.0, Y_B - CLOSE);
    assert!(close_to(f, KN * A * CLOSE), "{f} vs {}", KN * A * CLOSE);
}

// The reference travels with a checkpoint: a pair that meets after the reload starts from it.
#[test]
fn the_reference_survives_a_checkpoint() {
    let mut w = world(true, 3.0 * R, Y_B, true);
    w.cycle(1).unwrap();
    let mut back = World::from_bytes(&w.to_bytes().unwrap()).unwrap();
    let f = put_b(&mut back, 0.0, Y_B - CLOSE);
    assert!(close_to(f, KN * A * CLOSE), "{f} vs {}", KN * A * CLOSE);
}

#[test]
fn a_reference_for_a_missing_joint_is_refused() {
    let mut w = world(true, 0.0, Y_B, false);
    let err = w.set_joint_reference(3).unwrap_err().to_string();
    assert!(err.contains("3 does not exist"), "{err}");
    let err = w.joint_reference(3).unwrap_err().to_string();
    assert!(err.contains("3 does not exist"), "{err}");
}

#[test]
fn the_reference_positions_are_the_particles_as_referenced() {
    let mut w = world(true, 0.0, Y_B, false);
    assert!(w.joint_reference(0).unwrap().is_empty());
    w.set_joint_reference(0).unwrap();
    let before: Vec<[f64; 2]> = w.joint_reference(0).unwrap().to_vec();
    let p = w.particles();
    let now: Vec<[f64; 2]> = p.x.iter().zip(&p.y).map(|(&x, &y)| [x, y]).collect();
    assert_eq!(before, now);
    // Moving a disc afterwards leaves the reference where it was.
    put_b(&mut w, 1e-4, Y_B);
    assert_eq!(w.joint_reference(0).unwrap(), before.as_slice());
}

// Dilation through the joint's slip. psi = atan(0.5), mu = 0.5, ks A = 1e8 N/m. b is pressed
// 1 um (Fn = kn A 1 um = 200 N), then slid along the joint at 1 mm/s (1 nm a step). The closure
// is 1 um plus tan(psi) times the slip, the lateral displacement x less the shear spring's
// stretch Fs / (ks A); once sliding (x > mu Fn / (ks A) = 1 um), Fs = mu Fn, so
// Fn = kn A (1 um + 0.5 (x - 0.5 Fn / (ks A))), i.e. Fn = kn A (1 um + 0.5 x) / 1.5: 800 N at
// x = 10 um. Tolerance 1e-3 relative: the force pass sees the positions a step late (1 nm of x,
// 0.07 N) and the f32 lateral place is 1e-11 m of slip; a per-contact dilation would give the
// same here (no turnover), so the turnover case is checked by the lab (docs).
#[test]
fn a_referenced_pair_dilates_by_the_joints_slip() {
    let mut w = world_with(&dilating_law(&[]), 0.0, Y_B, true);
    let f0 = put_b(&mut w, 0.0, Y_B - CLOSE);
    assert!(close_to(f0, KN * A * CLOSE), "{f0}");
    // The shear spring sees velocities: slide b at 1 mm/s for 10000 steps of 1 us.
    w.particles_mut().vx[1] = 1e-3;
    w.cycle(10_000).unwrap();
    assert!((w.particles().x[1] - 1e-5).abs() < 1e-12);
    let (fn_, fs) = w.laws()[w.pp().law[0] as usize].normal_shear(&w.pp().state[0]);
    assert!((fn_ - 800.0).abs() < 1e-3 * 800.0, "Fn {fn_}");
    assert!(
        (fs.abs() - 0.5 * fn_).abs() < 1e-9 * fn_,
        "Fs {fs} at the limit"
    );
}

// A bond installed on a referenced pair starts from the contact's force (pressed 1 um: kn A 1 um)
// and does not dilate while it holds: slid 10 um along the joint (strengths far above the
// 0.1 MPa-scale stresses here), its normal force stays kn A 1 um, where an unbonded pair would
// have dilated to 800 N (the test above). To the same 1e-3 of kn A 1 um.
#[test]
fn a_bonded_referenced_pair_keeps_its_force_and_does_not_dilate() {
    let law = dilating_law(&[("sj_ten", 1e12), ("sj_coh", 1e12)]);
    let mut w = world_with(&law, 0.0, Y_B, true);
    put_b(&mut w, 0.0, Y_B - CLOSE);
    assert_eq!(w.install_bonds("joint", 0.0).unwrap(), 1);
    w.cycle(1).unwrap();
    assert!(
        close_to(normal_force(&w), KN * A * CLOSE),
        "{}",
        normal_force(&w)
    );
    w.particles_mut().vx[1] = 1e-3;
    w.cycle(10_000).unwrap();
    let f = normal_force(&w);
    assert!(close_to(f, KN * A * CLOSE), "{f}");
}

// Reach: a referenced pair stays active up to 0.05 min(r_a, r_b) beyond touching, its share
// W(u) = u^2 (3 - 2u), u = 1 + s / reach (s < 0: the gap), rising to 1 where the discs touch.
// b's reference place has a gap of half the reach to a (d0 = 2R + 0.025 R, offset sideways);
// pressed 1 um closer along n_j, the pair closes by 1 um and carries W kn A 1 um along n_j only
// (the ramp's gradient is booked as energy supplied, not applied). To the file's 1e-3 of
// kn A 1 um (the f32 offset and extent overlap, 4 mm each, round to 2.3e-10 m; W's 1/65535).
#[test]
fn a_referenced_pair_within_its_reach_carries_its_share() {
    let reach = 0.05 * R;
    let dy0 = Y_B - Y_A;
    let x0 = ((2.0 * R + 0.5 * reach).powi(2) - dy0 * dy0).sqrt();
    let mut w = world(true, x0, Y_B, true);
    w.cycle(1).unwrap();
    let f = put_b(&mut w, x0, Y_B - CLOSE);
    let d = (x0 * x0 + (dy0 - CLOSE).powi(2)).sqrt();
    let u = 1.0 + (2.0 * R - d) / reach;
    let share = u * u * (3.0 - 2.0 * u);
    assert!(share > 0.3 && share < 0.7, "{share}");
    let want = share * KN * A * CLOSE;
    assert!(close_to(f, want), "{f} vs {want}");
    let force = w.particle_contacts().force[0];
    assert!(
        force[0].abs() < 1e-9 * want,
        "no force along the pair's own normal: {force:?}"
    );
}
