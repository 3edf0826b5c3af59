//! Servo check: a dense packing under a servo-controlled wall holds the target stress.
mod common;
use common::{add_box, lattice, lin, params};
use dem2d::{NormalMode, World};

#[test]
fn servo_wall_holds_target_stress() {
    let (nx, ny) = (20, 20);
    let (x, y, r) = lattice(nx, ny, 0.8e-3, 1.0e-3, 11);
    let n = x.len();
    let mut w = World::new(params(|p| p.local_damping = 0.7)).unwrap();
    w.add_particles(&x, &y, &r, &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e7, 5e6, 0.5)).unwrap();
    w.define_law("platen", "linear", &lin(1e7, 0.0, 0.0))
        .unwrap();
    w.set_default_law("rock").unwrap();
    let (width, height) = (nx as f64 * 2e-3, ny as f64 * 2e-3);
    let [_, _, top, _] = add_box(&mut w, width, height, "platen");
    let target = 1e5;
    // The top wall is 3 widths long; measure the stress over the specimen width.
    let s = w
        .add_servo(
            vec![top],
            [0.0, -1.0],
            target,
            Some(width),
            NormalMode::Cnl,
            0.5,
            0.05,
        )
        .unwrap();
    w.cycle(30_000).unwrap();
    let mut worst = 0.0f64;
    for _ in 0..5_000 {
        w.cycle(1).unwrap();
        let measured = w.walls()[top].force[1] / width; // particles push the top wall up
        assert!((w.servos()[s].measured - measured).abs() <= 1e-9 * target);
        worst = worst.max((measured - target).abs() / target);
    }
    assert!(
        worst < 0.01,
        "servo stress off target by {:.3}%",
        100.0 * worst
    );
    // The wall really moved in to compact the lattice.
    assert!(w.walls()[top].displacement[1] < -1e-4);
}

/// CNS: the target follows sigma_n0 + k_cns delta_n as the wall moves out (dilation positive).
#[test]
fn cns_target_follows_normal_displacement() {
    let (x, y, r) = lattice(10, 10, 0.8e-3, 1.0e-3, 5);
    let n = x.len();
    let mut w = World::new(params(|p| p.local_damping = 0.7)).unwrap();
    w.add_particles(&x, &y, &r, &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e7, 5e6, 0.5)).unwrap();
    w.set_default_law("rock").unwrap();
    let [_, _, top, _] = add_box(&mut w, 0.02, 0.02, "rock");
    let k_cns = 1e9;
    let s = w
        .add_servo(
            vec![top],
            [0.0, -1.0],
            5e4,
            Some(0.02),
            NormalMode::Cns { k_cns },
            0.5,
            0.05,
        )
        .unwrap();
    for i in 0..200 {
        w.cycle(50).unwrap();
        if i == 100 {
            // Push the specimen's side walls in: the packing dilates against the servo.
            w.set_wall_velocity(1, [-0.002, 0.0]).unwrap();
            w.set_wall_velocity(3, [0.002, 0.0]).unwrap();
        }
        let sv = &w.servos()[s];
        let expected = 5e4 + k_cns * sv.delta_n;
        assert!((sv.target - expected).abs() <= 1e-9 * 5e4);
        // delta_n is the wall's own displacement, counted dilation (upward) positive, as it was
        // when the stress was measured (before the wall's last move of v dt).
        let before_move = w.walls()[top].displacement[1] - w.walls()[top].velocity[1] * w.dt();
        assert!((sv.delta_n - before_move).abs() < 1e-12);
    }
    // The run really exercised the stiffness term: the wall moved and the target changed.
    assert!(w.servos()[s].delta_n.abs() > 1e-6);
}

/// A servo that is removed leaves its wall free to be removed (a wall driven by a servo may
/// not be), and removing a servo index that does not exist is an error, not a panic.
#[test]
fn removed_servo_frees_its_wall() {
    let (x, y, r) = lattice(6, 6, 0.8e-3, 1.0e-3, 3);
    let n = x.len();
    let mut w = World::new(params(|p| p.local_damping = 0.7)).unwrap();
    w.add_particles(&x, &y, &r, &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e7, 5e6, 0.5)).unwrap();
    w.set_default_law("rock").unwrap();
    let [_, _, top, _] = add_box(&mut w, 0.012, 0.012, "rock");
    let s = w
        .add_servo(
            vec![top],
            [0.0, -1.0],
            1e4,
            None,
            NormalMode::Cnl,
            0.5,
            0.05,
        )
        .unwrap();
    w.cycle(200).unwrap();
    assert!(w.remove_walls(&[top]).is_err());
    assert!(w.remove_servo(s + 1).is_err());
    let gone = w.remove_servo(s).unwrap();
    assert_eq!(gone.walls, vec![top]);
    assert!(w.servos().is_empty());
    w.set_wall_velocity(top, [0.0, 0.0]).unwrap();
    w.cycle(10).unwrap();
    w.remove_walls(&[top]).unwrap();
    assert_eq!(w.walls().len(), 3);
}
