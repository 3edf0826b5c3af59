//! Determinism checks: bitwise determinism across thread counts, repeated runs and
//! checkpoint-restore-continue.
mod common;
use common::{packing_world, params};
use dem2d::World;

/// 60 x 60 = 3600 discs: more than one chunk of particles and of contacts, so the parallel
/// passes really split the work.
fn world(threads: usize) -> World {
    let mut w = packing_world(60, 60, 42, params(|p| p.gravity = [0.0, -9.81]), 0.5);
    w.set_wall_velocity(2, [0.0, -0.02]).unwrap();
    w.set_threads(threads).unwrap();
    w
}

fn fingerprint(w: &World) -> (u64, Vec<u64>, Vec<u64>) {
    let walls = w
        .walls()
        .iter()
        .flat_map(|x| [x.force[0].to_bits(), x.force[1].to_bits()])
        .collect();
    let e = w.energy_report();
    let energy = [
        e.kinetic, e.strain, e.friction, e.damping, e.boundary, e.body,
    ]
    .iter()
    .map(|v| v.to_bits())
    .collect();
    (w.state_checksum(), walls, energy)
}

#[test]
fn one_and_two_threads_are_bitwise_identical() {
    let mut a = world(1);
    let mut b = world(2);
    let mut c = world(3);
    for _ in 0..4 {
        a.cycle(150).unwrap();
        b.cycle(150).unwrap();
        c.cycle(150).unwrap();
        assert_eq!(fingerprint(&a), fingerprint(&b));
        assert_eq!(fingerprint(&a), fingerprint(&c));
    }
    assert!(
        a.pp().len() > dem2d::par::CHUNK,
        "too few contacts to exercise the parallel pass"
    );
    assert!(
        a.rebuilds() > 1,
        "the run should cross neighbour-list rebuilds"
    );
}

#[test]
fn repeated_runs_are_bitwise_identical() {
    let mut a = world(2);
    let mut b = world(2);
    a.cycle(400).unwrap();
    b.cycle(400).unwrap();
    assert_eq!(fingerprint(&a), fingerprint(&b));
}

#[test]
fn checkpoint_restore_continue_matches_straight_run() {
    let mut straight = world(2);
    straight.cycle(600).unwrap();

    let mut first = world(1);
    first.cycle(250).unwrap();
    let dir = std::env::temp_dir().join(format!("dem2d-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("state.ckpt");
    first.save(&path).unwrap();
    drop(first);
    let mut resumed = World::load(&path).unwrap();
    resumed.set_threads(2).unwrap();
    resumed.cycle(350).unwrap();
    assert_eq!(fingerprint(&straight), fingerprint(&resumed));
    assert_eq!(straight.step(), resumed.step());
    assert_eq!(straight.time().to_bits(), resumed.time().to_bits());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn corrupt_checkpoints_are_errors() {
    let w = world(1);
    let bytes = w.to_bytes().unwrap();
    assert!(World::from_bytes(&bytes[..bytes.len() / 2]).is_err());
    assert!(World::from_bytes(b"not a checkpoint at all").is_err());
    let mut wrong_version = bytes.clone();
    wrong_version[8] = 99;
    let err = World::from_bytes(&wrong_version).err().unwrap().to_string();
    assert!(err.contains("format version 99"), "{err}");
    assert!(World::load("/nonexistent/dir/x.ckpt").is_err());
}

/// The particles' resultant forces are stored by the last step of each call only (and by a
/// step that fails): after any split of the same steps into calls, and after the same failure
/// reached in one call or step by step, they are the same bits. No gravity, so the steps take
/// the batch path, which is the one that skips the store.
#[test]
fn resultants_do_not_depend_on_how_the_steps_are_split() {
    let make = || {
        let mut w = packing_world(24, 24, 7, params(|_| {}), 0.5);
        w.set_wall_velocity(2, [0.0, -0.02]).unwrap();
        w
    };
    let resultants = |w: &World| -> Vec<u64> {
        let p = &w.particles();
        [&p.fx, &p.fy, &p.moment]
            .iter()
            .flat_map(|v| v.iter().map(|x| x.to_bits()))
            .collect()
    };
    let (mut a, mut b) = (make(), make());
    a.cycle(300).unwrap();
    for _ in 0..300 {
        b.cycle(1).unwrap();
    }
    assert_eq!(a.state_checksum(), b.state_checksum());
    assert_eq!(resultants(&a), resultants(&b));
    assert!(a.particles().fx.iter().any(|&f| f != 0.0));
    // The top wall driven into the packing far too fast: the overlap guard trips.
    for w in [&mut a, &mut b] {
        w.set_wall_velocity(2, [0.0, -200.0]).unwrap();
    }
    let ta = a.time();
    assert!(a.cycle(10_000).is_err());
    let mut failed = false;
    for _ in 0..10_000 {
        if b.cycle(1).is_err() {
            failed = true;
            break;
        }
    }
    assert!(failed && a.time() > ta);
    assert_eq!(a.time().to_bits(), b.time().to_bits());
    assert_eq!(resultants(&a), resultants(&b));
}
