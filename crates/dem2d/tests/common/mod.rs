//! Shared set-ups for the engine's integration tests.
#![allow(dead_code)]

use dem2d::{Param, Params, World};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

pub fn params(p: impl FnOnce(&mut Params)) -> Params {
    let mut prm = Params::default();
    p(&mut prm);
    prm
}

/// Law parameters from numbers (SI units, angles in radians) and flags.
pub fn law_params(numbers: &[(&str, f64)], flags: &[(&str, bool)]) -> Vec<(String, Param)> {
    let numbers = numbers
        .iter()
        .map(|(k, v)| (k.to_string(), Param::Number(*v)));
    let flags = flags.iter().map(|(k, v)| (k.to_string(), Param::Flag(*v)));
    numbers.chain(flags).collect()
}

pub fn lin(kn: f64, ks: f64, fric: f64) -> Vec<(String, f64)> {
    vec![("kn".into(), kn), ("ks".into(), ks), ("fric".into(), fric)]
}

/// Discs on a square lattice of pitch 2 r_max inside [0, nx 2 r_max] x [0, ny 2 r_max], radii
/// uniform in [r_min, r_max]: no initial overlaps.
pub fn lattice(
    nx: usize,
    ny: usize,
    r_min: f64,
    r_max: f64,
    seed: u64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let (mut x, mut y, mut r) = (vec![], vec![], vec![]);
    let pitch = 2.0 * r_max;
    for j in 0..ny {
        for i in 0..nx {
            x.push((i as f64 + 0.5) * pitch);
            y.push((j as f64 + 0.5) * pitch);
            r.push(rng.random_range(r_min..=r_max));
        }
    }
    (x, y, r)
}

/// A box of four walls around [0, w] x [0, h] using law `wall`; returns (bottom, right, top, left).
pub fn add_box(world: &mut World, w: f64, h: f64, law: &str) -> [usize; 4] {
    let b = world
        .add_wall([-w, 0.0], [2.0 * w, 0.0], [0.0, 0.0], law, 0)
        .unwrap();
    let r = world
        .add_wall([w, -h], [w, 2.0 * h], [0.0, 0.0], law, 0)
        .unwrap();
    let t = world
        .add_wall([-w, h], [2.0 * w, h], [0.0, 0.0], law, 0)
        .unwrap();
    let l = world
        .add_wall([0.0, -h], [0.0, 2.0 * h], [0.0, 0.0], law, 0)
        .unwrap();
    [b, r, t, l]
}

/// A jostled lattice packing of nx * ny discs in a box, with random initial velocities.
pub fn packing_world(nx: usize, ny: usize, seed: u64, prm: Params, fric: f64) -> World {
    let (x, y, r) = lattice(nx, ny, 0.8e-3, 1.0e-3, seed);
    let n = x.len();
    let mut w = World::new(prm).unwrap();
    w.add_particles(&x, &y, &r, &vec![2650.0; n], &vec![0; n])
        .unwrap();
    w.define_law("rock", "linear", &lin(1e7, 5e6, fric))
        .unwrap();
    w.define_law("wall", "linear", &lin(1e7, 0.0, 0.0)).unwrap();
    w.set_default_law("rock").unwrap();
    add_box(&mut w, nx as f64 * 2e-3, ny as f64 * 2e-3, "wall");
    let mut rng = Pcg64::seed_from_u64(seed + 1);
    for i in 0..n {
        w.particles_mut().vx[i] = rng.random_range(-0.05..0.05);
        w.particles_mut().vy[i] = rng.random_range(-0.05..0.05);
    }
    w
}
