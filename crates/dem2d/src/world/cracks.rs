//! Logging bond failures: each failure the force pass reports becomes a crack record, in contact
//! order, and its released energy goes to the books.

use super::World;
use crate::contact::FailureInfo;
use crate::cracks::Crack;
use crate::geometry::contact_point;

impl World {
    /// Append a crack record for each failure reported by the particle-particle force pass.
    /// `failures` holds (contact index, info) in contact order.
    pub(crate) fn log_cracks(&mut self, failures: &[(usize, FailureInfo)]) {
        let p = &self.particles;
        for &(c, info) in failures {
            self.energy.bond_break += info.energy;
            let [a, b] = self.pp.ids[c];
            self.cracks.push(Crack {
                time: self.time,
                step: self.step,
                point: contact_point(p, a as usize, b as usize),
                mode: info.mode,
                a,
                b,
                width: info.width,
                normal_stress: info.normal_stress,
                shear_stress: info.shear_stress,
            });
        }
    }
}
