//! Measurement checks in the engine: the cross-joint contact sum and measurement-circle
//! stresses (docs/engine.md, "Measurements"; Potyondy & Cundall 2004), against forces and
//! stresses worked out by hand.
mod common;
use std::f64::consts::PI;

use common::{lin, params};
use dem2d::{fix, Error, World};

fn kv(list: &[(&str, f64)]) -> Vec<(String, f64)> {
    list.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn rel(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs()
}

// ---------------------------------------------------------------------------------------------
// Measurement circles on a square lattice under a known uniform stress.
//
// 21 x 21 equal discs, r = 1 mm, centred on the origin with pitches px = 2r - dx and
// py = 2r - dy (dx = 2 um, dy = 1 um): every horizontal contact overlaps by dx, every vertical
// one by dy; diagonal neighbours are 2.83 r apart and do not touch. Four walls at the edges
// overlap the outer discs by dx (sides) and dy (top, bottom). Linear law kn = 1e8 N/m for discs
// and walls, every disc fixed at rest: after one step each horizontal contact carries
// Fx = kn dx and each vertical one Fy = kn dy, with no shear force, and the walls hold it all.
// Stress from the walls: sigma_xx = 21 kn dx / (21 py) = kn dx / py, sigma_yy = kn dy / px.
//
// Per particle, the contact points lie at +-px/2 and +-py/2 from its centre (equal discs: half
// way into each overlap; the wall contact is half way into the wall overlap, r - dx/2 = px/2),
// and the forces on it point inwards: sum_c (x_c - x_p)_x F_x = -2 (px/2) kn dx = -px kn dx.
// So one particle alone gives sigma_xx = (1 - n) px kn dx / V_p with V_p = pi r^2, and
// sigma_yy = (1 - n) py kn dy / V_p; with the lattice's solid fraction 1 - n = V_p / (px py)
// this is exactly the wall stress.
// ---------------------------------------------------------------------------------------------

const R: f64 = 1e-3;
const DX: f64 = 2e-6;
const DY: f64 = 1e-6;
const KN: f64 = 1e8;
const HALF: i32 = 10;

struct Lattice {
    w: World,
    px: f64,
    py: f64,
    walls: [usize; 4], // left, right, bottom, top
}

fn lattice() -> Lattice {
    let (px, py) = (2.0 * R - DX, 2.0 * R - DY);
    let (mut x, mut y) = (vec![], vec![]);
    for j in -HALF..=HALF {
        for i in -HALF..=HALF {
            x.push(i as f64 * px);
            y.push(j as f64 * py);
        }
    }
    let n = x.len();
    let mut w = World::new(params(|_| {})).unwrap();
    w.add_particles(&x, &y, &vec![R; n], &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("rock", "linear", &lin(KN, 5e7, 0.5)).unwrap();
    w.define_law("wall", "linear", &lin(KN, 5e7, 0.0)).unwrap();
    w.set_default_law("rock").unwrap();
    let (xe, ye) = (HALF as f64 * px + R - DX, HALF as f64 * py + R - DY);
    let far = 0.1;
    let walls = [
        w.add_wall([-xe, -far], [-xe, far], [0.0; 2], "wall", 0),
        w.add_wall([xe, -far], [xe, far], [0.0; 2], "wall", 0),
        w.add_wall([-far, -ye], [far, -ye], [0.0; 2], "wall", 0),
        w.add_wall([-far, ye], [far, ye], [0.0; 2], "wall", 0),
    ]
    .map(|r| r.unwrap());
    for i in 0..n {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    w.cycle(1).unwrap();
    Lattice { w, px, py, walls }
}

#[test]
fn one_particle_circle_gives_the_particle_stress_walls_included() {
    let l = lattice();
    let w = &l.w;
    // The walls carry 21 contacts each: the known load.
    let fx = w.walls()[l.walls[1]].force[0];
    let fy = w.walls()[l.walls[3]].force[1];
    assert!(rel(fx, 21.0 * KN * DX) < 1e-9, "{fx}");
    assert!(rel(fy, 21.0 * KN * DY) < 1e-9, "{fy}");
    assert!(rel(-w.walls()[l.walls[0]].force[0], fx) < 1e-12);
    let (sxx_wall, syy_wall) = (fx / (21.0 * l.py), fy / (21.0 * l.px));
    assert!(rel(sxx_wall, KN * DX / l.py) < 1e-9);
    // A circle of radius r - dx around a disc lies inside that disc and just touches the discs
    // beside it (they are px = r + (r - dx) away): porosity 0 and one centre, so the estimate
    // is the particle's own stress, sum / V_p, exactly. Interior, edge (one wall contact),
    // corner (two): the same stress only if wall contacts are in the sum (without them the
    // edge disc would show half of sxx).
    let vp = PI * R * R;
    let at = |i: i32, j: i32| [i as f64 * l.px, j as f64 * l.py];
    let centres = [at(0, 0), at(-HALF, 3), at(HALF, HALF), at(4, -HALF)];
    let out = w.measure_stress(&centres, R - DX).unwrap();
    for (k, m) in out.iter().enumerate() {
        assert_eq!(m.count, 1, "circle {k}");
        assert!(m.porosity.abs() < 1e-12, "circle {k}: {}", m.porosity);
        // Every disc has 4 contacts, walls counted (edge: 3 discs + 1 wall, corner: 2 + 2).
        assert_eq!(m.coordination, 4.0, "circle {k}");
        assert!(rel(m.sxx, l.px * KN * DX / vp) < 1e-9, "circle {k}: {m:?}");
        assert!(rel(m.syy, l.py * KN * DY / vp) < 1e-9, "circle {k}: {m:?}");
        assert!(m.sxy.abs() < 1e-9 * m.sxx, "circle {k}: {m:?}");
        // Scaled by the lattice's solid fraction V_p / (px py): the wall stress.
        let phi = vp / (l.px * l.py);
        assert!(rel(m.sxx * phi, sxx_wall) < 1e-9 && rel(m.syy * phi, syy_wall) < 1e-9);
    }
}

// A circle of radius 8 pitches (16 r) at the centre holds the 197 lattice points with
// i^2 + j^2 <= 64 (Gauss's count N(8); the points with i^2 + j^2 = 65 lie 8.06 pitches out), all
// with 4 contacts and the same sum as above. Since every disc inside carries the same stress
// the estimate is (1 - n) px kn dx / V_p exactly, whatever n is; and it equals the wall stress
// up to the ratio of the circle's solid fraction to the lattice's, which differs from 1 only by
// the share of the cut discs' area that falls inside the circle. That boundary term is a small
// fraction of the ~100 cut discs' area (their parts in and out roughly cancel): a separate
// lens-by-lens sum for this geometry gives 1 - 0.28%, and 0.5% is allowed here. Taking 1 - n
// from the whole discs whose centres are inside instead (197 V_p / circle area) would be 2.2%
// off: that is what the intersection-area porosity buys.
#[test]
fn large_circle_matches_the_wall_stress() {
    let l = lattice();
    let w = &l.w;
    let fx = w.walls()[l.walls[1]].force[0];
    let fy = w.walls()[l.walls[3]].force[1];
    let (sxx_wall, syy_wall) = (fx / (21.0 * l.py), fy / (21.0 * l.px));
    let m = w.measure_stress(&[[0.0, 0.0]], 16.0 * R).unwrap()[0];
    assert_eq!(m.count, 197);
    assert_eq!(m.coordination, 4.0);
    let vp = PI * R * R;
    let solid = 1.0 - m.porosity;
    assert!(rel(m.sxx, solid * l.px * KN * DX / vp) < 1e-9, "{m:?}");
    assert!(rel(m.syy, solid * l.py * KN * DY / vp) < 1e-9, "{m:?}");
    let lattice_porosity = 1.0 - vp / (l.px * l.py);
    assert!(
        (m.porosity - lattice_porosity).abs() < 0.005 * (1.0 - lattice_porosity),
        "{} vs {lattice_porosity}",
        m.porosity
    );
    assert!(rel(m.sxx, sxx_wall) < 0.005, "{} vs {sxx_wall}", m.sxx);
    assert!(rel(m.syy, syy_wall) < 0.005, "{} vs {syy_wall}", m.syy);
    assert!(m.sxy.abs() < 1e-9 * m.sxx);
}

// Porosity by hand: a disc wholly inside the circle (n = 1 - r^2 / Rc^2), and a disc of the
// circle's own radius whose centre lies on the circle (outside the sum, inside the porosity):
// the lens of two circles of radius Rc, Rc apart, has area Rc^2 (2 pi / 3 - sqrt(3) / 2).
#[test]
fn porosity_by_hand_and_empty_circles() {
    let mut w = World::new(params(|_| {})).unwrap();
    w.add_particles(&[0.0, 1.0], &[0.0, 0.0], &[0.1, 0.5], &[2650.0; 2], &[0; 2])
        .unwrap();
    let out = w
        .measure_stress(&[[0.0, 0.0], [1.5, 0.0], [10.0, 0.0]], 0.5)
        .unwrap();
    assert_eq!(out[0].count, 1);
    assert!((out[0].porosity - (1.0 - 0.1f64.powi(2) / 0.25)).abs() < 1e-14);
    // No forces yet: zero stress, and the disc has no contacts.
    assert_eq!(
        (out[0].sxx, out[0].syy, out[0].coordination),
        (0.0, 0.0, 0.0)
    );
    let lens = 0.25 * (2.0 * PI / 3.0 - 3f64.sqrt() / 2.0);
    // Circle at (1.5, 0): disc 1's centre lies on its rim (counted: distance <= radius) and the
    // disc covers the lens; disc 0 is 1.5 away, out of reach.
    assert_eq!(out[1].count, 1);
    assert!((out[1].porosity - (1.0 - lens / (PI * 0.25))).abs() < 1e-12);
    assert_eq!(
        out[2],
        dem2d::MeasureOut {
            porosity: 1.0,
            ..Default::default()
        }
    );
    // Centre on the rim of disc 1's circle: disc 1 reaches in but is not counted.
    let rim = w.measure_stress(&[[1.0, 0.5 + 1e-12]], 0.5).unwrap()[0];
    assert_eq!(rim.count, 0);
    assert_eq!(
        (rim.sxx, rim.syy, rim.sxy, rim.coordination),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert!((rim.porosity - (1.0 - lens / (PI * 0.25))).abs() < 1e-9);
}

#[test]
fn bad_measurement_input_is_an_error() {
    let w = lattice().w;
    for radius in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(w.measure_stress(&[[0.0, 0.0]], radius), Err(Error::Invalid { ref field, .. }) if field == "measurement radius"),
            "radius {radius}"
        );
    }
    let e = w.measure_stress(&[[0.0, 0.0], [f64::NAN, 0.0]], 1e-3);
    assert!(
        matches!(e, Err(Error::Invalid { ref field, .. }) if field == "measurement centres[1].x")
    );
    let e = w.measure_stress(&[[0.0, f64::INFINITY]], 1e-3);
    assert!(
        matches!(e, Err(Error::Invalid { ref field, .. }) if field == "measurement centres[0].y")
    );
    assert!(w.measure_stress(&[], 1e-3).unwrap().is_empty());
    assert!(matches!(
        w.joint_contact_sum(0),
        Err(Error::Index {
            what: "joint",
            index: 0,
            count: 0
        })
    ));
}

// The same packing settling under gravity, cycled with 1 and 4 threads, measures bitwise the
// same stresses (the circles then run on the 4-thread world's pool).
#[test]
fn measurements_do_not_depend_on_the_thread_count() {
    let run = |threads: usize| {
        let prm = params(|p| p.gravity = [0.0, -9.81]);
        let mut w = common::packing_world(30, 30, 7, prm, 0.5);
        w.set_threads(threads).unwrap();
        w.cycle(6000).unwrap();
        // Along the bottom, where the falling discs have piled up by now.
        let centres: Vec<[f64; 2]> = (0..8).map(|k| [6e-3 + 6e-3 * k as f64, 6e-3]).collect();
        w.measure_stress(&centres, 5e-3).unwrap()
    };
    let (one, four) = (run(1), run(4));
    assert!(one.iter().all(|m| m.count > 10 && m.syy > 0.0), "{one:?}");
    for (a, b) in one.iter().zip(&four) {
        assert_eq!(a.sxx.to_bits(), b.sxx.to_bits());
        assert_eq!(a.syy.to_bits(), b.syy.to_bits());
        assert_eq!(a.sxy.to_bits(), b.sxy.to_bits());
        assert_eq!(a.porosity.to_bits(), b.porosity.to_bits());
        assert_eq!((a.count, a.coordination), (b.count, b.coordination));
    }
}

// ---------------------------------------------------------------------------------------------
// Joint sums. Discs of radius RJ = 1 cm; joint law sj_kn = 1e10 Pa/m, sj_ks = 5e9 Pa/m,
// sj_fric 0.8, A = 2 RJ = 0.02 m^2 per metre.
// ---------------------------------------------------------------------------------------------

const RJ: f64 = 0.01;

fn joint_world(xs: &[f64], ys: &[f64]) -> World {
    let mut w = World::new(params(|_| {})).unwrap();
    let n = xs.len();
    w.add_particles(xs, ys, &vec![RJ; n], &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e8, 5e7, 0.5)).unwrap();
    let sj = kv(&[("sj_kn", 1e10), ("sj_ks", 5e9), ("sj_fric", 0.8)]);
    w.define_law("joint", "smooth_joint", &sj).unwrap();
    w.set_default_law("rock").unwrap();
    w
}

// A joint through the origin inclined at 30 degrees (tangent s = (cos 30, sin 30), normal into
// side 2 n = (-sin 30, cos 30)). The lower disc sits at -RJ n, fixed; the upper one at +RJ n,
// free to translate (rotation fixed), loaded with -F (cos 20 n + sin 20 s), F = 100 N/m. At rest
// the joint holds it: the force on the upper disc by the lower is +F (cos 20 n + sin 20 s), its
// normal part F cos 20 = 93.97 N/m and its shear part F sin 20 = 34.20 N/m, within friction
// (0.8 Fn = 75 N/m). With local damping 0.7 the residual force decays geometrically; after 4000
// steps it is at rounding level, so the sums must match to 1e-9 F. Both index orders are run
// (upper disc first or second), so the side-2 half is picked from either end of the contact.
#[test]
fn pressed_pair_across_an_inclined_joint() {
    let f = 100.0;
    let (theta, alpha) = (30f64.to_radians(), 20f64.to_radians());
    let s = [theta.cos(), theta.sin()];
    let n = [-theta.sin(), theta.cos()];
    let load = [
        -f * (alpha.cos() * n[0] + alpha.sin() * s[0]),
        -f * (alpha.cos() * n[1] + alpha.sin() * s[1]),
    ];
    for upper_first in [false, true] {
        let (lo, up) = ([-RJ * n[0], -RJ * n[1]], [RJ * n[0], RJ * n[1]]);
        let order = if upper_first { [up, lo] } else { [lo, up] };
        let mut w = joint_world(&[order[0][0], order[1][0]], &[order[0][1], order[1][1]]);
        let (iu, il) = if upper_first { (0, 1) } else { (1, 0) };
        let j = w
            .add_joint(&[[-s[0], -s[1]], [s[0], s[1]]], "joint")
            .unwrap();
        assert_eq!(w.joint_sides()[iu], 1);
        assert_eq!(w.joint_sides()[il], 0);
        w.particles_mut().fixity[il] = fix::X | fix::Y | fix::ROT;
        w.particles_mut().fixity[iu] = fix::ROT;
        w.particles_mut().ax[iu] = load[0];
        w.particles_mut().ay[iu] = load[1];
        w.cycle(4000).unwrap();
        let sum = w.joint_contact_sum(j).unwrap();
        let tol = 1e-9 * f;
        assert!((sum.force[0] + load[0]).abs() < tol, "{sum:?}");
        assert!((sum.force[1] + load[1]).abs() < tol, "{sum:?}");
        // The contact keeps its joint frame in f32 (a direction good to ~6e-8 rad), and its
        // normal and shear parts are read in that frame: they may differ from the exact
        // projections by up to F * 6e-8 (1e-6 N/m was seen), hence 1e-7 F for these.
        let tol_frame = 1e-7 * f;
        assert!((sum.normal - f * alpha.cos()).abs() < tol_frame, "{sum:?}");
        assert!((sum.shear - f * alpha.sin()).abs() < tol_frame, "{sum:?}");
        assert!((dot(sum.force, n) - sum.normal).abs() < tol_frame);
        assert!((dot(sum.force, s) - sum.shear).abs() < tol_frame);
        let counts = (sum.contacts, sum.smooth, sum.other, sum.bonded);
        assert_eq!(counts, (1, 1, 0, 0), "upper first {upper_first}");
        // The measurement circle around the pair (radius 3 RJ, both discs wholly inside, so
        // 1 - n = 2 RJ^2 / (3 RJ)^2): the two particles' sums add up to (x_a - x_b) (x) F_b,
        // so sigma = d sym(n_ab (x) F) / (pi (3 RJ)^2), with n_ab from lower to upper and F
        // the force on the upper disc; sxy > 0 goes with a positive shear sum.
        let p = &w.particles();
        let (dx, dy) = (p.x[iu] - p.x[il], p.y[iu] - p.y[il]);
        let m = w.measure_stress(&[[0.0, 0.0]], 3.0 * RJ).unwrap()[0];
        let area = PI * 9.0 * RJ * RJ;
        let fu = [-load[0], -load[1]];
        assert_eq!((m.count, m.coordination), (2, 1.0));
        assert!((m.porosity - (1.0 - 2.0 / 9.0)).abs() < 1e-12);
        assert!(rel(m.sxx, dx * fu[0] / area) < 1e-6, "{m:?}");
        assert!(rel(m.syy, dy * fu[1] / area) < 1e-6, "{m:?}");
        assert!(
            rel(m.sxy, 0.5 * (dx * fu[1] + dy * fu[0]) / area) < 1e-6,
            "{m:?}"
        );
    }
}

// A smooth joint carries load only while it is closed: a pair that overlaps when the contact
// forms starts at zero closure (the joint ignores the overlap it forms with), so it is not
// counted; pressed together it is; pulled apart again, with the discs still overlapping and the
// contact still in the list, it is open and not counted.
#[test]
fn open_smooth_joint_is_not_counted() {
    let mut w = joint_world(&[0.0, 0.0], &[-RJ, RJ - 1e-4]);
    let j = w.add_joint(&[[-1.0, 0.0], [1.0, 0.0]], "joint").unwrap();
    for i in 0..2 {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    let joint = w.law_index("joint").unwrap();
    w.cycle(1).unwrap();
    assert_eq!((w.pp().len(), w.pp().law[0]), (1, joint));
    assert_eq!(w.joint_contact_sum(j).unwrap(), dem2d::JointSum::default());
    // Close by 1e-9 m a step for 10 steps: delta = 1e-8 m, Fn = kn A delta = 2 N/m, upwards on
    // the upper disc (particle 1, side 2).
    w.particles_mut().vy[1] = -1e-9 / w.dt();
    w.cycle(10).unwrap();
    let sum = w.joint_contact_sum(j).unwrap();
    assert_eq!((sum.contacts, sum.smooth, sum.other), (1, 1, 0));
    assert!(
        rel(sum.normal, 2.0) < 1e-6 && rel(sum.force[1], 2.0) < 1e-6,
        "{sum:?}"
    );
    // Open again by twice that: still overlapping by ~1e-4 m, in the list, open.
    w.particles_mut().vy[1] = 1e-9 / w.dt();
    w.cycle(20).unwrap();
    assert_eq!((w.pp().len(), w.pp().law[0]), (1, joint));
    assert_eq!(w.joint_contact_sum(j).unwrap(), dem2d::JointSum::default());
}

// Joint y = 0, lower disc at (0, -RJ), upper one leaning at beta = 25 degrees from the vertical,
// overlapping it by 1 um. With side checking off the contact gets the rock law and counts as
// "other"; its force on the upper disc is kn * overlap along the line of centres, so its
// normal part (on the joint normal (0, 1)) is kn u cos(beta) and its shear part (along +x)
// kn u sin(beta). With checking on the same contact is a smooth joint that formed overlapping,
// so it carries nothing and counts for nothing.
#[test]
fn rock_contact_across_counts_as_other_with_checking_off() {
    let beta = 25f64.to_radians();
    let d = 2.0 * RJ - 1e-6;
    let (bx, by) = (d * beta.sin(), -RJ + d * beta.cos());
    for checking in [false, true] {
        let mut w = joint_world(&[0.0, bx], &[-RJ, by]);
        w.set_joint_side_checking(checking);
        let j = w.add_joint(&[[-1.0, 0.0], [1.0, 0.0]], "joint").unwrap();
        for i in 0..2 {
            w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
        }
        w.cycle(1).unwrap();
        let sum = w.joint_contact_sum(j).unwrap();
        if checking {
            assert_eq!(sum, dem2d::JointSum::default());
            continue;
        }
        let p = &w.particles();
        let dist = (p.x[1] - p.x[0]).hypot(p.y[1] - p.y[0]);
        let fn_ = 1e8 * (2.0 * RJ - dist);
        assert!(rel(fn_, 100.0) < 1e-6); // kn * 1 um
        assert_eq!(
            (sum.contacts, sum.smooth, sum.other, sum.bonded),
            (1, 0, 1, 0)
        );
        assert!(rel(sum.normal, fn_ * beta.cos()) < 1e-9, "{sum:?}");
        assert!(rel(sum.shear, fn_ * beta.sin()) < 1e-9, "{sum:?}");
        assert!(rel(sum.force[0], fn_ * beta.sin()) < 1e-9, "{sum:?}");
    }
}

// A bonded smooth joint is active with zero closure: counted, and counted as bonded. A second
// joint below the first separates nothing here, so its sum is empty.
#[test]
fn bonded_joint_is_counted_as_bonded() {
    let mut w = joint_world(&[0.0, 0.0], &[-RJ, RJ]);
    let j = w.add_joint(&[[-1.0, 0.0], [1.0, 0.0]], "joint").unwrap();
    let k = w.add_joint(&[[-1.0, -0.5], [1.0, -0.5]], "joint").unwrap();
    for i in 0..2 {
        w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
    }
    assert_eq!(w.install_bonds("joint", 1e-9).unwrap(), 1);
    w.cycle(1).unwrap();
    let sum = w.joint_contact_sum(j).unwrap();
    assert_eq!(
        (sum.contacts, sum.smooth, sum.other, sum.bonded),
        (1, 1, 0, 1)
    );
    assert_eq!(w.joint_contact_sum(k).unwrap(), dem2d::JointSum::default());
    assert!(matches!(
        w.joint_contact_sum(2),
        Err(Error::Index {
            what: "joint",
            index: 2,
            count: 2
        })
    ));
}
