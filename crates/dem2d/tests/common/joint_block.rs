//! A bonded upper block pushed along a planar smooth joint under a fixed normal load, in a frame
//! (u along the joint, v along its normal n_j) rotated by `theta` from the world axes.
//!
//! Lower body: 41 fixed discs of radius 0.5 mm, pitch 1 mm, centres at v = -0.5 mm (their tops
//! touch the joint line v = 0), u from -10 to 30 mm. Upper block: 2 rows x 10 discs of radius
//! 1 mm on a 2 mm square lattice, bonded with linear_pbond (strong enough never to break),
//! bottom row at v = 0.9 mm, i.e. reaching 0.1 mm below the joint line: smooth joints ignore the
//! overlap they form with (they start at zero force), and each upper disc then overlaps the lower
//! discs within |du| < sqrt(1.5^2 - 1.4^2) = 0.54 mm, so always at least one. Each upper disc
//! carries an applied load F_EACH along -n_j (total N = 20 F_EACH = 1000 N per metre). A
//! frictionless wall behind the block, normal to the joint, pushes it along +t_j at `V`.
//! Joint: sj_kn = 1e12 Pa/m, sj_ks = 5e11 Pa/m, A = 2 * 0.5 mm = 1e-3 m^2 per metre, so a contact
//! carrying ~50-100 N closes by only ~1e-7 m: contacts renewed as the discs slide past each
//! other (each new one starts at zero force and needs that closure) cost far less than the
//! dilation being measured.

use dem2d::{fix, World};

use super::{lin, params};

pub const MU: f64 = 0.5;
pub const F_EACH: f64 = 50.0;
pub const N_UPPER: usize = 20;
pub const V: f64 = 0.01;

pub struct Block {
    pub w: World,
    pub t: [f64; 2],
    pub n: [f64; 2],
    pub wall: usize,
    pub joint_law: u16,
}

/// One sample: joint force on the upper block along t_j and n_j, and the upper block's mean
/// position (u, v).
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub shear: f64,
    pub normal: f64,
    pub u: f64,
    pub v: f64,
}

fn kv(list: &[(&str, f64)]) -> Vec<(String, f64)> {
    list.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

pub fn block(theta_deg: f64, psi_deg: f64) -> Block {
    let (s, c) = theta_deg.to_radians().sin_cos();
    let (t, n) = ([c, s], [-s, c]);
    let at = |u: f64, v: f64| [u * t[0] + v * n[0], u * t[1] + v * n[1]];
    let (mut x, mut y, mut r, mut g) = (vec![], vec![], vec![], vec![]);
    for i in 0..=40 {
        let p = at(-10e-3 + i as f64 * 1e-3, -0.5e-3);
        x.push(p[0]);
        y.push(p[1]);
        r.push(0.5e-3);
        g.push(0);
    }
    for row in 0..2 {
        for j in 0..10 {
            let p = at(1e-3 + 2e-3 * j as f64, 0.5e-3 + 2e-3 * row as f64);
            x.push(p[0]);
            y.push(p[1]);
            r.push(1e-3);
            g.push(1);
        }
    }
    let mut w = World::new(params(|_| {})).unwrap();
    let np = x.len();
    w.add_particles(&x, &y, &r, &vec![2650.0; np], &g).unwrap();
    w.define_law("base", "linear", &lin(1e6, 0.0, 0.0)).unwrap();
    let pb = kv(&[
        ("kn", 1e8),
        ("ks", 1e8),
        ("fric", 0.5),
        ("pb_kn", 5e11),
        ("pb_ks", 2.5e11),
        ("pb_ten", 1e10),
        ("pb_coh", 1e10),
    ]);
    w.define_law("rock", "linear_pbond", &pb).unwrap();
    let sj = kv(&[
        ("sj_kn", 1e12),
        ("sj_ks", 5e11),
        ("sj_fric", MU),
        ("sj_da", psi_deg.to_radians()),
    ]);
    let joint_law = w.define_law("joint", "smooth_joint", &sj).unwrap();
    w.define_law("wall", "linear", &lin(1e9, 0.0, 0.0)).unwrap();
    w.set_default_law("base").unwrap();
    w.assign_law(1, 1, "rock").unwrap();
    let (a, b) = (at(-20e-3, 0.0), at(40e-3, 0.0));
    w.add_joint(&[a, b], "joint").unwrap();
    let wall = w
        .add_wall(
            at(-0.05e-3, 0.5e-3),
            at(-0.05e-3, 4e-3),
            [0.0, 0.0],
            "wall",
            0,
        )
        .unwrap();
    for (i, &gi) in g.iter().enumerate() {
        if gi == 0 {
            w.particles_mut().fixity[i] = fix::X | fix::Y | fix::ROT;
        } else {
            w.particles_mut().ax[i] = -F_EACH * n[0];
            w.particles_mut().ay[i] = -F_EACH * n[1];
        }
    }
    assert_eq!(w.install_bonds("rock", 1e-9).unwrap(), 28); // 18 along the rows, 10 across
    Block {
        w,
        t,
        n,
        wall,
        joint_law,
    }
}

impl Block {
    pub fn sample(&self) -> Sample {
        let w = &self.w;
        let p = w.particles();
        let mut f = [0.0, 0.0];
        for c in 0..w.pp().len() {
            if w.pp().law[c] != self.joint_law {
                continue;
            }
            let [a, _] = w.pp().ids[c];
            let side = if p.group[a as usize] == 1 { 0 } else { 1 };
            let h = w.pp().out[c].half(side).f;
            f[0] += h[0];
            f[1] += h[1];
        }
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let (mut u, mut v) = (0.0, 0.0);
        for i in 0..p.len() {
            if p.group[i] == 1 {
                u += dot([p.x[i], p.y[i]], self.t) / N_UPPER as f64;
                v += dot([p.x[i], p.y[i]], self.n) / N_UPPER as f64;
            }
        }
        Sample {
            shear: dot(f, self.t),
            normal: dot(f, self.n),
            u,
            v,
        }
    }

    pub fn start_pushing(&mut self) {
        let (t, wall) = (self.t, self.wall);
        self.w
            .set_wall_velocity(wall, [V * t[0], V * t[1]])
            .unwrap();
    }

    /// Every contact between the two bodies is a smooth joint.
    pub fn only_joints_across(&self) -> bool {
        let w = &self.w;
        let g = &w.particles().group;
        (0..w.pp().len()).all(|c| {
            let [a, b] = w.pp().ids[c];
            g[a as usize] == g[b as usize] || w.pp().law[c] == self.joint_law
        })
    }
}
