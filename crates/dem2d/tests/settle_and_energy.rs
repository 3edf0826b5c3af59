//! Gravity and energy checks: a disc settling on a wall under gravity, and energy conservation.
mod common;
use common::{lin, packing_world, params};
use dem2d::{TimeStep, World};

/// A disc resting on a wall under gravity settles to the overlap m g / kn. The static
/// equilibrium of the central-difference scheme is exact, so once local damping has removed
/// the motion the overlap matches to rounding.
#[test]
fn disc_on_wall_settles_to_mg_over_kn() {
    let (r, rho, kn, g) = (0.005, 2650.0, 1e6, 9.81);
    let mut w = World::new(params(|p| {
        p.local_damping = 0.7;
        p.gravity = [0.0, -g];
    }))
    .unwrap();
    w.add_particles(&[0.0], &[r * 1.01], &[r], &[rho], &[0])
        .unwrap();
    w.define_law("l", "linear", &lin(kn, kn / 2.0, 0.5))
        .unwrap();
    w.set_default_law("l").unwrap();
    w.add_wall([-0.1, 0.0], [0.1, 0.0], [0.0, 0.0], "l", 0)
        .unwrap();
    w.cycle(20_000).unwrap();
    let m = w.particles().m[0];
    let overlap = r - w.particles().y[0];
    let expected = m * g / kn;
    assert!(
        (overlap - expected).abs() < 1e-9 * expected,
        "{overlap} vs {expected}"
    );
    assert!(w.particles().vy[0].abs() < 1e-12);
}

/// No damping, no friction: the total mechanical energy (kinetic + strain) of 400 discs
/// colliding inside a rigid box stays constant.
///
/// Bound: the leapfrog scheme conserves a shadow energy that differs from the true one by
/// O((omega dt)^2) of the energy held in the springs; with dt = 0.1 of the critical step that
/// is ~1e-2 of the spring energy, and here (a dilute, gas-like box) the springs hold well under
/// a third of the total at any instant. Contacts that open and close inside a step add random
/// errors of the same order per event that do not accumulate systematically. So the energy
/// must stay within 5e-3 of its initial value over 10^5 steps (measured 5.8e-4), and must not
/// drift: the mean of the last 10% of samples within 2e-3 of the first 10%.
#[test]
fn energy_is_conserved_without_dissipation() {
    let prm = params(|p| {
        p.local_damping = 0.0;
        p.timestep = TimeStep::Auto { safety: 0.1 };
    });
    let mut w = packing_world(20, 20, 7, prm, 0.0);
    let total = |w: &World| {
        let e = w.energy_report();
        e.kinetic + e.strain
    };
    let e0 = total(&w);
    let mut samples = Vec::new();
    for _ in 0..1000 {
        w.cycle(100).unwrap();
        samples.push(total(&w));
    }
    assert_eq!(w.step(), 100_000);
    let worst = samples
        .iter()
        .map(|e| (e - e0).abs() / e0)
        .fold(0.0, f64::max);
    assert!(
        worst < 5e-3,
        "energy deviates by {worst:.2e} of its initial value"
    );
    let head: f64 = samples[..100].iter().sum::<f64>() / 100.0;
    let tail: f64 = samples[900..].iter().sum::<f64>() / 100.0;
    assert!(
        (tail - head).abs() < 2e-3 * e0,
        "energy drifts: {head} -> {tail}"
    );
    // Something did happen: the discs collided (energy moved into the springs and back).
    assert!(w.rebuilds() > 10);
    assert!(w.energy().friction == 0.0 && w.energy().damping == 0.0);
}

/// With friction and damping, the energy books balance: kinetic + strain + dissipated - work
/// in stays at its initial value. Errors are again O(dt) per step in the work terms.
#[test]
fn energy_balance_with_dissipation() {
    let prm = params(|p| {
        p.local_damping = 0.3;
        p.gravity = [0.0, -9.81];
        p.timestep = TimeStep::Auto { safety: 0.2 };
    });
    let mut w = packing_world(15, 15, 3, prm, 0.5);
    w.set_wall_velocity(2, [0.0, -0.01]).unwrap(); // the top wall pushes down: boundary work
    let b0 = w.energy_report().balance();
    w.cycle(20_000).unwrap();
    let e = w.energy_report();
    assert!(e.friction > 0.0 && e.damping > 0.0 && e.boundary > 0.0 && e.body > 0.0);
    let scale = e.friction + e.damping + e.boundary.abs() + e.body.abs() + e.kinetic + e.strain;
    // Each work term is summed with the half-step velocity, an O(dt) quadrature error of
    // order dt / t_contact ~ safety / pi ~ 6% per contact event at worst, averaging out over
    // many events (measured 3.2e-3 of the energy turnover): bound 1e-2.
    assert!(
        (e.balance() - b0).abs() < 1e-2 * scale,
        "balance {} vs {b0} (scale {scale})",
        e.balance()
    );
}
