//! Bond installation (Potyondy & Cundall 2004; docs/models/parallel_bond.md): bonds are installed
//! once, on the contacts that exist when the specimen is ready, and never again on contacts that
//! form later.

use super::World;
use crate::contact::{with_law, Law, LawHooks};
use crate::error::{finite, Error, Result};

impl World {
    /// Bond every particle-particle candidate contact whose law is `law_name` (a
    /// `linear_pbond` law, or a `smooth_joint` law: a bonded joint) and whose surface gap d - r1 - r2 is at most `gap_tolerance` (m;
    /// 0 bonds touching pairs only, as PFC's default gap interval (-inf, 0]). New bonds start
    /// with zero force and moment. Returns how many bonds were installed; contacts already
    /// bonded are left as they are and not counted.
    pub fn install_bonds(&mut self, law_name: &str, gap_tolerance: f64) -> Result<usize> {
        finite("gap_tolerance", gap_tolerance)?;
        let l = self.law_index(law_name)?;
        if !self.laws[l as usize].bonds() {
            return Err(Error::invalid(
                format!("law {law_name:?}"),
                format!(
                    "is a {} law; bonds need a {} law",
                    self.laws[l as usize].kind(),
                    Law::bond_kinds().join(" or ")
                ),
            ));
        }
        if self.particles.is_empty() {
            return Ok(0);
        }
        // The candidate lists must hold every pair within the gap tolerance now; a pair that
        // is not a candidate is farther apart than the Verlet margin.
        if self.needs_rebuild() {
            self.rebuild()?;
        }
        let p = &self.particles;
        let mut count = 0;
        for c in 0..self.pp.len() {
            if self.pp.law[c] != l {
                continue;
            }
            let [a, b] = self.pp.ids[c];
            let (a, b) = (a as usize, b as usize);
            let (dx, dy) = (p.x[b] - p.x[a], p.y[b] - p.y[a]);
            let gap = (dx * dx + dy * dy).sqrt() - p.r[a] - p.r[b];
            if gap > gap_tolerance {
                continue;
            }
            // A contact already bonded is left as it is (and not counted).
            let (ra, rb) = (p.r[a], p.r[b]);
            let law = &self.laws[l as usize];
            let bonded = with_law!(
                law,
                &mut self.pp.state[c],
                |law, s| law.install_bond(s, ra, rb, dx, dy),
                false
            );
            count += bonded as usize;
        }
        self.bonds_installed += count as u64;
        // Bonds stiffen the contacts: the next step rebuilds and so recomputes the time step.
        self.dirty = true;
        Ok(count)
    }

    /// (intact, installed): bonds intact now and bonds ever installed, for crack percentages.
    pub fn bond_counts(&self) -> (usize, u64) {
        let list = &self.pp;
        let intact = (0..list.len())
            .filter(|&c| self.laws[list.law[c] as usize].bonded(&list.state[c]))
            .count();
        (intact, self.bonds_installed)
    }
}
