//! Genesis support: cycling to an equilibrium ratio inside the engine, contact
//! counts per disc, and the damping / density-scaling setters.
mod common;
use common::{packing_world, params};

/// A packing squeezed by grown radii settles below the ratio asked for, the count of active
/// contacts matches the contact views, and the same run on 2 threads is bitwise the same.
#[test]
fn cycle_until_reaches_ratio_and_counts_contacts() {
    let run = |threads: usize| {
        let mut w = packing_world(12, 12, 3, params(|p| p.density_scaling = true), 0.0);
        w.set_threads(threads).unwrap();
        let r: Vec<f64> = w.particles().r.iter().map(|r| r * 1.2).collect();
        w.set_radii(&r).unwrap();
        // dt = 1 under density scaling: the jostling velocities would fly discs apart.
        w.particles_mut().vx.fill(0.0);
        w.particles_mut().vy.fill(0.0);
        let (steps, q) = w.cycle_until(200_000, 1e-3, 100, 300).unwrap();
        (w, steps, q)
    };
    let (w, steps, q) = run(1);
    assert!(
        q < 1e-3 && (300..200_000).contains(&steps),
        "{steps} steps, ratio {q}"
    );
    assert_eq!(steps % 100, 0);
    assert!((w.equilibrium_ratio() - q).abs() == 0.0);
    let (pp, pw) = w.contact_counts();
    let (c, cw) = (w.particle_contacts(), w.wall_contacts());
    assert_eq!(pp.iter().sum::<u32>() as usize, 2 * c.a.len());
    assert_eq!(pw.iter().sum::<u32>() as usize, cw.a.len());
    assert!(pw.iter().any(|&k| k > 0));
    if dem2d::PARALLEL {
        let (w2, steps2, q2) = run(2);
        assert_eq!((steps, q.to_bits()), (steps2, q2.to_bits()));
        assert_eq!(w.state_checksum(), w2.state_checksum());
    }
}

/// The step budget bounds the run; bad arguments are errors, not panics.
#[test]
fn cycle_until_stops_at_max_steps_and_rejects_bad_input() {
    let mut w = packing_world(6, 6, 5, params(|_| {}), 0.5);
    let (steps, q) = w.cycle_until(130, 1e-12, 50, 0).unwrap();
    assert_eq!(steps, 130);
    assert!(q >= 1e-12);
    assert!(w.cycle_until(100, 0.0, 10, 0).is_err());
    assert!(w.cycle_until(100, f64::NAN, 10, 0).is_err());
    assert!(w.cycle_until(100, 1e-3, 0, 0).is_err());
    assert!(w.cycle_until(0, 1e-3, 10, 0).is_err());
}

#[test]
fn damping_and_density_scaling_setters() {
    let mut w = packing_world(4, 4, 7, params(|_| {}), 0.5);
    let m0 = w.particles().inv_m.clone();
    w.set_local_damping(0.2).unwrap();
    assert_eq!(w.params().local_damping, 0.2);
    assert!(w.set_local_damping(1.0).is_err());
    assert_eq!(w.params().local_damping, 0.2);
    w.set_density_scaling(true).unwrap();
    w.cycle(10).unwrap();
    assert_eq!(w.dt(), 1.0);
    assert_ne!(w.particles().inv_m, m0);
    w.set_density_scaling(false).unwrap();
    assert_eq!(w.particles().inv_m, m0);
    w.cycle(10).unwrap();
    assert!(w.dt() < 1e-3);
}

/// Moving discs (genesis seats floaters in their holes): contacts follow the new centres at the
/// next step, a wrong length or a non-finite centre is an error and leaves the world as it was.
#[test]
fn set_positions_moves_discs_and_rejects_bad_input() {
    let mut w = packing_world(4, 4, 7, params(|p| p.density_scaling = true), 0.0);
    w.cycle(1).unwrap();
    let (x0, y0) = (w.particles().x.clone(), w.particles().y.clone());
    let r0 = w.particles().r[0];
    // Disc 0 onto disc 1's centre line, overlapping it by 10% of the smaller radius.
    let (dx, dy) = (x0[1] - x0[0], y0[1] - y0[0]);
    let d = dx.hypot(dy);
    let gap = d - r0 - w.particles().r[1];
    let shift = gap + 0.1 * r0.min(w.particles().r[1]);
    let mut x = x0.clone();
    let mut y = y0.clone();
    x[0] += dx / d * shift;
    y[0] += dy / d * shift;
    w.set_positions(&x, &y).unwrap();
    assert_eq!((w.particles().x[0], w.particles().y[0]), (x[0], y[0]));
    w.cycle(1).unwrap();
    let c = w.particle_contacts();
    let pair = |k: usize| (c.a[k].min(c.b[k]), c.a[k].max(c.b[k]));
    assert!((0..c.a.len()).any(|k| pair(k) == (0, 1) && c.normal[k] > 0.0));
    let short = vec![0.0; x.len() - 1];
    assert!(w.set_positions(&short, &y).is_err());
    let mut bad = x.clone();
    bad[3] = f64::NAN;
    let before = w.particles().x.clone();
    assert!(w.set_positions(&bad, &y).is_err());
    assert_eq!(w.particles().x, before);
}
