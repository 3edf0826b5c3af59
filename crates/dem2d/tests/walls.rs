//! Removing walls: contacts go with them, the rest are renumbered, servo walls are protected.
mod common;
use common::{packing_world, params};
use dem2d::NormalMode;

#[test]
fn remove_side_walls() {
    let mut w = packing_world(10, 10, 1, params(|_| {}), 0.5);
    // bottom 0, right 1, top 2, left 3
    let s = w
        .add_servo(
            vec![2],
            [0.0, -1.0],
            1e4,
            Some(0.02),
            NormalMode::Cnl,
            0.5,
            0.05,
        )
        .unwrap();
    w.cycle(3000).unwrap();
    assert!(
        w.pw().ids.iter().any(|id| id[0] == 1 || id[0] == 3),
        "side walls were touched"
    );
    let top = w.walls()[2].p0;
    assert!(w
        .remove_walls(&[2])
        .unwrap_err()
        .to_string()
        .contains("servo"));
    assert!(w.remove_walls(&[9]).is_err());
    w.remove_walls(&[1, 3]).unwrap();
    assert_eq!(w.walls().len(), 2);
    assert_eq!(w.walls()[1].p0, top, "the top wall is now wall 1");
    assert_eq!(w.servos()[s].walls, vec![1]);
    assert!(w.pw().ids.iter().all(|id| id[0] < 2));
    assert!(
        w.pw().ids.windows(2).all(|p| p[0] < p[1]),
        "wall contacts stay sorted"
    );
    // The right wall held particles in contact: once removed, those particles are pushed out
    // by their neighbours' contact forces.
    let pressed: Vec<usize> = (0..w.particles().len())
        .filter(|&i| w.particles().x[i] + w.particles().r[i] > 0.02 - 1e-6)
        .collect();
    assert!(!pressed.is_empty());
    let before: Vec<f64> = pressed.iter().map(|&i| w.particles().x[i]).collect();
    w.cycle(2000).unwrap();
    let moved_out = pressed
        .iter()
        .zip(&before)
        .filter(|(&i, &x0)| w.particles().x[i] > x0)
        .count();
    assert!(
        moved_out * 2 > pressed.len(),
        "{moved_out} of {} moved outwards",
        pressed.len()
    );
    // No contact refers to a removed wall after the next rebuilds either.
    assert!(w.pw().ids.iter().all(|id| id[0] < 2));
}
