//! Reading results: contact lists with forces and contact points, energies, a state checksum.

use super::tally::EnergyReport;
use super::World;
use crate::contact::store::ContactList;
use crate::geometry::contact_point;

/// Active contacts of one kind, one entry per contact.
#[derive(Clone, Debug, Default)]
pub struct ContactsView {
    /// Body a (particle index, or wall index for wall contacts) and body b (particle index).
    pub a: Vec<u32>,
    pub b: Vec<u32>,
    pub law: Vec<u16>,
    /// Normal force (compression positive) and shear force in the contact frame (N per metre).
    pub normal: Vec<f64>,
    pub shear: Vec<f64>,
    /// Force on body b (N per metre); body a carries the negative.
    pub force: Vec<[f64; 2]>,
    /// Contact point (m).
    pub point: Vec<[f64; 2]>,
}

impl World {
    fn view(&self, list: &ContactList, walls: bool) -> ContactsView {
        let p = &self.particles;
        let mut v = ContactsView::default();
        for c in 0..list.len() {
            let law = &self.laws[list.law[c] as usize];
            let st = &list.state[c];
            if !law.active(st) {
                continue;
            }
            let [a, b] = list.ids[c];
            let (ai, bi) = (a as usize, b as usize);
            let point = if walls {
                self.walls[ai].contact_point(p.x[bi], p.y[bi], p.r[bi])
            } else {
                contact_point(p, ai, bi)
            };
            let (fn_, fs) = law.normal_shear(st);
            v.a.push(a);
            v.b.push(b);
            v.law.push(list.law[c]);
            v.normal.push(fn_);
            v.shear.push(fs);
            v.force.push(list.out[c].f);
            v.point.push(point);
        }
        v
    }

    /// Active particle-particle contacts.
    pub fn particle_contacts(&self) -> ContactsView {
        self.view(&self.pp, false)
    }

    /// Active particle-wall contacts (a = wall index).
    pub fn wall_contacts(&self) -> ContactsView {
        self.view(&self.pw, true)
    }

    pub fn energy_report(&self) -> EnergyReport {
        let p = &self.particles;
        let mut kinetic = 0.0;
        for i in 0..p.len() {
            kinetic += 0.5 * p.m[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i])
                + 0.5 * p.inertia[i] * p.w[i] * p.w[i];
        }
        let mut strain = 0.0;
        for list in [&self.pp, &self.pw] {
            for c in 0..list.len() {
                strain += self.laws[list.law[c] as usize].strain_energy(&list.state[c]);
            }
        }
        let e = self.energy;
        EnergyReport {
            kinetic,
            strain,
            friction: e.friction,
            damping: e.damping,
            dashpot: e.dashpot,
            boundary: e.boundary,
            body: e.body,
            bond_break: e.bond_break,
            supplied: e.supplied,
        }
    }

    /// FNV-1a hash of the bit patterns of positions, velocities and angular velocities, in
    /// particle order: equal checksums mean bitwise-equal kinematic state.
    pub fn state_checksum(&self) -> u64 {
        let p = &self.particles;
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for arr in [&p.x, &p.y, &p.vx, &p.vy, &p.w] {
            for v in arr.iter() {
                for byte in v.to_bits().to_le_bytes() {
                    h ^= byte as u64;
                    h = h.wrapping_mul(0x0000_0100_0000_01b3);
                }
            }
        }
        h
    }

    /// Mean number of active contacts per particle (each contact counted once).
    pub fn contacts_per_particle(&self) -> f64 {
        (self.active[0] + self.active[1]) as f64 / self.particles.len().max(1) as f64
    }
}
