//! Collision checks: head-on and oblique impacts against the analytic solutions.
mod common;
use common::{lin, params};
use dem2d::{TimeStep, World};
use std::f64::consts::PI;

const R: f64 = 0.01;
const RHO: f64 = 2650.0;
const KN: f64 = 1e6;

fn mass() -> f64 {
    RHO * PI * R * R
}

/// Head-on, no damping: contact lasts pi sqrt(m_eff / kn) and the discs leave with the speed
/// they came in with (restitution 1).
#[test]
fn head_on_duration_and_restitution() {
    let m_eff = mass() / 2.0;
    let t_contact = PI * (m_eff / KN).sqrt();
    let dt = t_contact / 1000.0;
    let mut w = World::new(params(|p| {
        p.local_damping = 0.0;
        p.timestep = TimeStep::Fixed(dt);
    }))
    .unwrap();
    let gap = 1e-4;
    w.add_particles(
        &[-R - gap / 2.0, R + gap / 2.0],
        &[0.0, 0.0],
        &[R, R],
        &[RHO, RHO],
        &[0, 0],
    )
    .unwrap();
    w.define_law("l", "linear", &lin(KN, KN, 0.0)).unwrap();
    w.set_default_law("l").unwrap();
    let v0 = 0.1;
    w.particles_mut().vx[0] = v0;
    w.particles_mut().vx[1] = -v0;
    let (mut start, mut end) = (None, None);
    for _ in 0..20_000 {
        w.cycle(1).unwrap();
        let touching = w.active()[0] > 0;
        if touching && start.is_none() {
            start = Some(w.time());
        }
        if !touching && start.is_some() && end.is_none() {
            end = Some(w.time());
            break;
        }
    }
    let duration = end.unwrap() - start.unwrap();
    // Contact onset and release are each seen at step resolution (+-1 dt each); the leapfrog
    // frequency error (omega dt)^2 / 24 ~ 4e-7 is negligible beside that.
    assert!(
        (duration - t_contact).abs() <= 2.0 * dt,
        "duration {duration} vs {t_contact}"
    );
    let e = (w.particles().vx[1] - w.particles().vx[0]) / (2.0 * v0);
    // A force switching on part-way through a step changes the impulse by at most
    // kn v dt^2, i.e. a relative velocity error (omega dt)^2 / 2 ~ 5e-6 per event.
    assert!((e - 1.0).abs() < 1e-4, "restitution {e}");
    // Momentum is conserved exactly up to rounding: the pair forces are equal and opposite.
    assert!((w.particles().vx[0] + w.particles().vx[1]).abs() < 1e-15);
}

/// Halving the time step leaves the collision outcome unchanged (to the accuracy above).
#[test]
fn head_on_independent_of_timestep() {
    let run = |safety: f64| {
        let mut w = World::new(params(|p| {
            p.local_damping = 0.0;
            p.timestep = TimeStep::Auto { safety };
        }))
        .unwrap();
        w.add_particles(&[-R, R + 1e-4], &[0.0, 0.0], &[R, R], &[RHO, RHO], &[0, 0])
            .unwrap();
        w.define_law("l", "linear", &lin(KN, KN, 0.0)).unwrap();
        w.set_default_law("l").unwrap();
        w.particles_mut().vx[0] = 0.1;
        while w.time() < 0.01 {
            w.cycle(1).unwrap();
        }
        (w.particles().vx[0], w.particles().vx[1])
    };
    // Equal masses exchange velocities: 0.1 -> 0 and 0 -> 0.1. The only error is where the
    // contact switches on and off inside a step; it shrinks with dt (measured: 2.3e-2, 4.5e-3,
    // 5.8e-4, 4.0e-4 of v0 at safety 0.8, 0.4, 0.2, 0.1). At the safety factors a collision
    // study would use, halving dt must change the outcome by less than 0.1% of v0.
    let (a0, a1) = run(0.2);
    let (b0, b1) = run(0.1);
    for v in [a0, b0] {
        assert!(v.abs() < 1e-3 * 0.1, "{v}");
    }
    assert!((a1 - b1).abs() < 1e-3 * 0.1, "{a1} vs {b1}");
}

/// Result of a disc striking a fixed horizontal wall: impulses and final state.
struct Impact {
    jn: f64,
    jt: f64,
    /// Largest |Fs| / Fn over the whole contact, and over the steps where Fn is above half
    /// its peak (away from the first and last steps, where the onset inside a step distorts it).
    max_ratio: f64,
    max_ratio_core: f64,
    vt_after: f64,
    w_after: f64,
}

/// A solid disc (I = m r^2 / 2) strikes a fixed wall with velocity (vt, -vn); wall contact with
/// normal stiffness KN and shear stiffness KN / 3.
fn oblique(vt: f64, vn: f64, fric: f64) -> Impact {
    let dt = PI * (mass() / KN).sqrt() / 2000.0;
    let mut w = World::new(params(|p| {
        p.local_damping = 0.0;
        p.timestep = TimeStep::Fixed(dt);
    }))
    .unwrap();
    w.add_particles(&[0.0], &[R + 1e-5], &[R], &[RHO], &[0])
        .unwrap();
    w.define_law("l", "linear", &lin(KN, KN / 3.0, fric))
        .unwrap();
    w.set_default_law("l").unwrap();
    w.add_wall([-1.0, 0.0], [1.0, 0.0], [0.0, 0.0], "l", 0)
        .unwrap();
    w.particles_mut().vx[0] = vt;
    w.particles_mut().vy[0] = -vn;
    let (mut jn, mut jt, mut max_ratio) = (0.0, 0.0, 0.0f64);
    let mut touched = false;
    let mut history = Vec::new();
    for _ in 0..100_000 {
        w.cycle(1).unwrap();
        let f = w.walls()[0].force; // force of the disc on the wall
        if f[1] != 0.0 {
            touched = true;
            max_ratio = max_ratio.max(f[0].abs() / (-f[1]));
            history.push((-f[1], f[0].abs()));
        } else if touched {
            break;
        }
        jn += -f[1] * dt;
        jt += -f[0] * dt;
    }
    let peak = history.iter().map(|h| h.0).fold(0.0, f64::max);
    let max_ratio_core = history
        .iter()
        .filter(|h| h.0 > 0.5 * peak)
        .map(|h| h.1 / h.0)
        .fold(0.0, f64::max);
    Impact {
        jn,
        jt,
        max_ratio,
        max_ratio_core,
        vt_after: w.particles().vx[0],
        w_after: w.particles().w[0],
    }
}

// Theory for the impact above. Normally the disc is a mass m on a spring kn: contact lasts
// pi sqrt(m / kn), Fn = kn (vn / w) sin(w t), w = sqrt(kn / m), and J_n = 2 m vn. Tangentially,
// while the contact point sticks, it is a mass m_t = m / (1 + m r^2 / I) = m / 3 on the spring
// ks = kn / 3, whose frequency sqrt(3 ks / m) equals w: Fs = (ks vt / w) sin(w t), so
// Fs / Fn = vt / (3 vn) is constant. Hence:
//  - vt / vn <= 3 mu: the contact sticks throughout, J_t = 2 m_t vt = (2/3) m vt, and the
//    contact point leaves with its tangential velocity reversed (-vt): the "rolling" regime;
//  - vt / vn >= 6 mu: it slides throughout (rigid-body theory, e = 1: mu (1+e)(1 + m r^2 / I)),
//    J_t = mu J_n, v_t' = vt - mu J_n / m and omega' = -mu J_n r / I.
// The discrete contact acts at r - overlap / 2 instead of r; the overlap peaks at
// vn / w = 0.9% of r here, which sets the 1% tolerances on rotation-dependent quantities.

#[test]
fn oblique_impact_sliding_regime() {
    let mu = 0.3;
    let vn = 0.1;
    let m = mass();
    let inertia = 0.5 * m * R * R;
    let vt = 10.0 * mu * vn;
    let s = oblique(vt, vn, mu);
    // Restitution 1 to the accuracy of the head-on test, plus the step resolution 1/2000.
    assert!((s.jn - 2.0 * m * vn).abs() < 1e-3 * s.jn, "jn {}", s.jn);
    // The tangential force sits on the Coulomb limit every step, so the impulse ratio is mu to
    // within the first and last partial steps.
    assert!(
        (s.jt.abs() - mu * s.jn).abs() < 2e-3 * mu * s.jn,
        "jt {} vs {}",
        s.jt,
        mu * s.jn
    );
    assert!(
        s.max_ratio <= mu * (1.0 + 1e-12),
        "force ratio {} > mu",
        s.max_ratio
    );
    assert!((s.vt_after - (vt - mu * s.jn / m)).abs() < 1e-3 * vt);
    let w_theory = -mu * s.jn * R / inertia;
    assert!(
        (s.w_after - w_theory).abs() < 1e-2 * w_theory.abs(),
        "{} vs {w_theory}",
        s.w_after
    );
}

#[test]
fn oblique_impact_sticking_regime() {
    let mu = 0.3;
    let vn = 0.1;
    let m = mass();
    let vt = 2.0 * mu * vn;
    let k = oblique(vt, vn, mu);
    // Friction is never exceeded; in the first step the overlap is a fraction of a step's
    // approach while the shear increment is a full step's, so that step may touch the limit.
    assert!(
        k.max_ratio <= mu * (1.0 + 1e-12),
        "force ratio {} > mu",
        k.max_ratio
    );
    // While Fn is above half its peak the ratio stays at vt / (3 vn) = 2 mu / 3: stuck. The
    // lever arm r - overlap / 2 lowers the tangential frequency by up to 0.3%, a phase lag of
    // 0.01 rad by the end of the contact, which moves the ratio by cot(30 deg) * 0.01 = 1.7% at
    // the edge of that window: tolerance 3%.
    let ratio = vt / (3.0 * vn);
    assert!(
        (k.max_ratio_core - ratio).abs() < 3e-2 * ratio,
        "ratio {}",
        k.max_ratio_core
    );
    let jt_theory = 2.0 / 3.0 * m * vt;
    assert!(
        (k.jt.abs() - jt_theory).abs() < 1e-2 * jt_theory,
        "jt {} vs {jt_theory}",
        k.jt
    );
    let contact_point_after = k.vt_after + k.w_after * R; // tangential velocity of the bottom point
    assert!(
        (contact_point_after + vt).abs() < 2e-2 * vt,
        "{contact_point_after} vs {}",
        -vt
    );
}

/// A normal dashpot of critical damping ratio beta in parallel with the spring. The engine keeps
/// the total normal force from turning tensile, so the contact ends when k x + c x' = 0, before
/// the overlap x returns to zero (Schafer, Dippel & Wolf 1996 discuss both variants). With
/// x = (v0 / wd) exp(-beta w0 t) sin(wd t), wd = w0 sqrt(1 - beta^2), the force vanishes at
/// wd t* = pi - atan(2 beta sqrt(1 - beta^2) / (1 - 2 beta^2)), and the discs leave with
/// e = -x'(t*) / v0 = -exp(-beta w0 t*) (cos(wd t*) - beta w0 / wd sin(wd t*)): 0.74408 at
/// beta = 0.1, against exp(-pi beta / sqrt(1 - beta^2)) = 0.72925 without the clamp.
/// Tolerance 1e-3: the step resolution is 1/2000 of the contact.
#[test]
fn dashpot_restitution() {
    let beta: f64 = 0.1;
    let m_eff = mass() / 2.0;
    let t_contact = PI * (m_eff / KN).sqrt();
    let mut w = World::new(params(|p| {
        p.local_damping = 0.0;
        p.timestep = TimeStep::Fixed(t_contact / 2000.0);
    }))
    .unwrap();
    w.add_particles(
        &[-R - 1e-5, R + 1e-5],
        &[0.0, 0.0],
        &[R, R],
        &[RHO, RHO],
        &[0, 0],
    )
    .unwrap();
    let mut prm = lin(KN, KN, 0.0);
    prm.push(("dp_nratio".into(), beta));
    w.define_law("l", "linear", &prm).unwrap();
    w.set_default_law("l").unwrap();
    w.particles_mut().vx[0] = 0.1;
    w.particles_mut().vx[1] = -0.1;
    w.cycle(8000).unwrap();
    let e = (w.particles().vx[1] - w.particles().vx[0]) / 0.2;
    let root = (1.0 - beta * beta).sqrt();
    let th = PI - (2.0 * beta * root / (1.0 - 2.0 * beta * beta)).atan(); // wd t*
    let theory = -(-beta * th / root).exp() * (th.cos() - beta / root * th.sin());
    assert!((theory - 0.74408).abs() < 1e-5, "hand value {theory}");
    assert!(
        (e - theory).abs() < 1e-3 * theory,
        "e = {e}, theory {theory}"
    );
    // The energy lost went into the dashpot tally.
    let report = w.energy_report();
    let lost = 0.5 * 2.0 * mass() * 0.1f64.powi(2) * (1.0 - e * e);
    assert!(
        (report.dashpot - lost).abs() < 1e-3 * lost,
        "{} vs {lost}",
        report.dashpot
    );
}

/// Density scaling: the step becomes 1 (s, fictitious) and a disc resting on a wall under
/// gravity still settles to m g / kn, because gravity acts on the true mass.
#[test]
fn density_scaling_keeps_static_equilibrium() {
    let mut w = World::new(params(|p| {
        p.density_scaling = true;
        p.gravity = [0.0, -9.81];
        p.local_damping = 0.7;
    }))
    .unwrap();
    w.add_particles(&[0.0], &[R * 1.001], &[R], &[RHO], &[0])
        .unwrap();
    w.define_law("l", "linear", &lin(KN, KN / 2.0, 0.5))
        .unwrap();
    w.set_default_law("l").unwrap();
    w.add_wall([-1.0, 0.0], [1.0, 0.0], [0.0, 0.0], "l", 0)
        .unwrap();
    w.cycle(5000).unwrap();
    assert_eq!(w.dt(), 1.0);
    let expected = mass() * 9.81 / KN;
    let overlap = R - w.particles().y[0];
    assert!(
        (overlap - expected).abs() < 1e-9 * expected,
        "{overlap} vs {expected}"
    );
}
