//! Input validation: bad input is an error naming the value, never a panic.
mod common;
use common::{lin, params};
use dem2d::{Error, Params, TimeStep, World};

fn world() -> World {
    let mut w = World::new(Params::default()).unwrap();
    w.define_law("l", "linear", &lin(1e6, 1e6, 0.5)).unwrap();
    w
}

fn msg<T>(r: Result<T, Error>) -> String {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_particles() {
    let mut w = world();
    assert!(msg(w.add_particles(&[0.0], &[0.0], &[-1.0], &[2650.0], &[0])).contains("radii[0]"));
    assert!(
        msg(w.add_particles(&[0.0, 1.0], &[0.0, 0.0], &[1.0, 0.0], &[1.0, 1.0], &[0, 0]))
            .contains("radii[1]")
    );
    assert!(
        msg(w.add_particles(&[f64::NAN], &[0.0], &[1.0], &[2650.0], &[0]))
            .contains("positions[0].x")
    );
    assert!(
        msg(w.add_particles(&[0.0], &[f64::INFINITY], &[1.0], &[2650.0], &[0]))
            .contains("positions[0].y")
    );
    assert!(msg(w.add_particles(&[0.0], &[0.0], &[1.0], &[0.0], &[0])).contains("density[0]"));
    let m = msg(w.add_particles(&[0.0, 1.0], &[0.0], &[1.0, 1.0], &[1.0, 1.0], &[0, 0]));
    assert!(m.contains("y has 1 entries, expected 2"), "{m}");
    assert_eq!(w.particles().len(), 0, "a rejected batch must add nothing");
}

#[test]
fn bad_walls_and_laws() {
    let mut w = world();
    assert!(msg(w.add_wall([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], "l", 0)).contains("non-zero length"));
    assert!(msg(w.add_wall([0.0, 0.0], [1.0, 0.0], [0.0, 0.0], "nope", 0)).contains("\"nope\""));
    assert!(msg(w.define_law::<&str, f64>("x", "hertz", &[]))
        .contains("unknown contact law kind \"hertz\""));
    assert!(msg(w.define_law("x", "linear", &[("kk", 1.0)])).contains("\"kk\""));
    assert!(msg(w.define_law("x", "linear", &lin(-1.0, 1.0, 0.5))).contains("linear.kn"));
    assert!(msg(w.define_law("x", "linear", &lin(1.0, 1.0, f64::NAN))).contains("linear.fric"));
    assert!(msg(w.define_law("x", "linear", &[("kn", 1.0), ("emod", 1e9)])).contains("either kn"));
    assert!(msg(w.set_default_law("missing")).contains("missing"));
    assert!(msg(w.set_threads(0)).contains("threads"));
    assert!(msg(w.set_wall_velocity(3, [0.0, 0.0])).contains("wall index 3"));
}

#[test]
fn bad_params() {
    assert!(msg(World::new(params(|p| p.local_damping = 1.5))).contains("local_damping"));
    assert!(msg(World::new(params(|p| p.timestep = TimeStep::Fixed(0.0)))).contains("timestep"));
    assert!(msg(World::new(params(
        |p| p.timestep = TimeStep::Auto { safety: 2.0 }
    )))
    .contains("safety"));
    assert!(msg(World::new(params(|p| p.gravity = [f64::NAN, 0.0]))).contains("gravity"));
}

#[test]
fn cycling_without_a_law_or_particles_is_an_error() {
    let mut w = world();
    assert!(msg(w.cycle(1)).contains("no particles"));
    w.add_particles(&[0.0, 1.5], &[0.0, 0.0], &[1.0, 1.0], &[1.0, 1.0], &[0, 0])
        .unwrap();
    assert!(msg(w.cycle(1)).contains("no law for contacts between groups 0 and 0"));
    w.set_default_law("l").unwrap();
    w.cycle(1).unwrap();
}

/// A disc fired at a soft wall far faster than its stiffness can stop: the guard stops the run
/// with a message instead of letting the disc pass through.
#[test]
fn blow_up_guard_trips() {
    let mut w = World::new(params(|p| {
        p.local_damping = 0.0;
        p.timestep = TimeStep::Fixed(1e-4);
    }))
    .unwrap();
    w.define_law("soft", "linear", &lin(1.0, 0.0, 0.0)).unwrap();
    w.set_default_law("soft").unwrap();
    w.add_particles(&[0.0], &[0.0011], &[1e-3], &[2650.0], &[0])
        .unwrap();
    w.add_wall([-1.0, 0.0], [1.0, 0.0], [0.0, 0.0], "soft", 0)
        .unwrap();
    w.particles_mut().vy[0] = -1.0;
    let m = msg(w.cycle(1000));
    assert!(
        m.contains("unstable") && m.contains("overlaps wall 0"),
        "{m}"
    );
}

/// A disc of radius 1 cm resting on a wall under gravity, linear contact with ks = 2 kn, no
/// damping, with time step `dt` (None: automatic) and a small initial sideways velocity `vx`.
fn resting_disc(dt: Option<f64>, vx: f64) -> World {
    let (r, rho, kn) = (0.01, 2650.0, 1e6);
    let m = rho * std::f64::consts::PI * r * r;
    let mut w = World::new(params(|p| {
        p.local_damping = 0.0;
        p.gravity = [0.0, -9.81];
        if let Some(dt) = dt {
            p.timestep = TimeStep::Fixed(dt);
        }
    }))
    .unwrap();
    w.define_law("l", "linear", &lin(kn, 2.0 * kn, 0.5))
        .unwrap();
    w.set_default_law("l").unwrap();
    w.add_particles(&[0.0], &[r - m * 9.81 / kn], &[r], &[rho], &[0])
        .unwrap();
    w.add_wall([-1.0, 0.0], [1.0, 0.0], [0.0, 0.0], "l", 0)
        .unwrap();
    w.particles_mut().vx[0] = vx;
    w
}

/// A tangential mode above its stability limit: the resting disc with w_n dt = 1 < 2, so the
/// normal mode is stable, but the stuck tangential mode (frequency sqrt(3 ks / m) for a solid
/// disc, here w_t dt = sqrt(6) = 2.45 > 2) unstable. The overlap stays at m g / kn, so the
/// overlap guard sees nothing; the energy guard must stop the run, long before anything turns
/// non-finite.
#[test]
fn energy_guard_catches_an_unstable_tangential_mode() {
    let m = 2650.0 * std::f64::consts::PI * 1e-4;
    let mut w = resting_disc(Some((m / 1e6f64).sqrt()), 1e-12);
    let msg = msg(w.cycle(10_000));
    assert!(msg.contains("energy grew"), "{msg}");
    assert!(w.particles().vx[0].is_finite());
}

/// The same disc with the automatic (stable) step, set rolling along the wall: the energy
/// guard stays quiet over 1e5 steps (gravity does no net work on it, nothing is dissipated).
#[test]
fn energy_guard_is_quiet_when_stable() {
    let mut w = resting_disc(None, 1e-3);
    w.cycle(100_000).unwrap();
}
