//! Setting up and editing the discs: adding them, changing their radii, moving them.

use super::World;
use crate::error::{positive, Error, Result};
use crate::particles::fix;

impl World {
    /// Add discs; returns the index of the first one. Densities in kg/m^3.
    pub fn add_particles(
        &mut self,
        x: &[f64],
        y: &[f64],
        r: &[f64],
        density: &[f64],
        group: &[u32],
    ) -> Result<usize> {
        let first = self.particles.len();
        if first + x.len() > (u32::MAX >> 2) as usize {
            return Err(Error::invalid(
                "positions",
                "too many particles for 32-bit contact indices",
            ));
        }
        self.particles.push_checked(x, y, r, density, group)?;
        self.joints.push_particles(x, y);
        self.dirty = true;
        Ok(first)
    }

    /// Change every particle's radius, keeping its density (mass and inertia follow). Used by
    /// specimen generation (radius expansion, floating-particle removal, stress installation).
    /// Contacts keep the stiffness fixed when they formed.
    pub fn set_radii(&mut self, r: &[f64]) -> Result<()> {
        let p = &mut self.particles;
        if r.len() != p.len() {
            return Err(Error::Length {
                field: "radii".into(),
                got: r.len(),
                expected: p.len(),
            });
        }
        for (i, &v) in r.iter().enumerate() {
            positive(&format!("radii[{i}]"), v)?;
        }
        for (i, &v) in r.iter().enumerate() {
            let scale = (v / p.r[i]).powi(2);
            p.m[i] *= scale;
            p.inertia[i] *= scale * scale;
            p.r[i] = v;
        }
        p.reset_inertial_mass();
        self.dirty = true;
        Ok(())
    }

    /// Move every disc to the given centres (m). Contacts keep their state; the candidate
    /// lists are rebuilt before the next step. Genesis uses it to seat a floater in the hole
    /// of its neighbours (a few discs move by a fraction of their radius, at rest).
    pub fn set_positions(&mut self, x: &[f64], y: &[f64]) -> Result<()> {
        let n = self.particles.len();
        for (field, v) in [("positions x", x), ("positions y", y)] {
            if v.len() != n {
                return Err(Error::Length {
                    field: field.into(),
                    got: v.len(),
                    expected: n,
                });
            }
        }
        if let Some(i) = (0..n).find(|&i| !(x[i].is_finite() && y[i].is_finite())) {
            return Err(Error::invalid(format!("positions[{i}]"), "must be finite"));
        }
        self.particles.x.copy_from_slice(x);
        self.particles.y.copy_from_slice(y);
        self.dirty = true;
        Ok(())
    }

    /// An error unless `i` is a particle's index.
    pub fn check_particle(&self, i: usize) -> Result<()> {
        let count = self.particles.len();
        if i >= count {
            return Err(Error::Index {
                what: "particle",
                index: i,
                count,
            });
        }
        Ok(())
    }

    /// Set every disc's velocity (m/s), one finite value per disc and component.
    pub fn set_velocities(&mut self, vx: Vec<f64>, vy: Vec<f64>) -> Result<()> {
        let n = self.particles.len();
        if vx.len() != n || vy.len() != n {
            return Err(Error::Input(format!(
                "length mismatch: velocities has {} rows, expected {n}",
                vx.len()
            )));
        }
        if let Some(i) = (0..n).find(|&i| !(vx[i].is_finite() && vy[i].is_finite())) {
            return Err(Error::Input(format!("velocities[{i}] is not finite")));
        }
        (self.particles.vx, self.particles.vy) = (vx, vy);
        Ok(())
    }

    /// Set every disc's angular velocity (rad/s), one finite value per disc.
    pub fn set_angular_velocities(&mut self, w: Vec<f64>) -> Result<()> {
        let n = self.particles.len();
        if w.len() != n {
            return Err(Error::Length {
                field: "angular velocities".into(),
                got: w.len(),
                expected: n,
            });
        }
        if let Some(i) = w.iter().position(|v| !v.is_finite()) {
            return Err(Error::Input(format!(
                "angular_velocities[{i}] is not finite"
            )));
        }
        self.particles.w = w;
        Ok(())
    }

    /// Fix the degrees of freedom in `bits` (see [`fix`]) of the given discs and free the
    /// others; nothing changes if any index is out of range. A fixed degree keeps its current
    /// velocity whatever the forces.
    pub fn fix(&mut self, indices: &[usize], bits: u8) -> Result<()> {
        if bits & !(fix::X | fix::Y | fix::ROT) != 0 {
            return Err(Error::invalid(
                "fixity",
                format!("{bits:#x} has unknown bits"),
            ));
        }
        for &i in indices {
            self.check_particle(i)?;
        }
        for &i in indices {
            self.particles.fixity[i] = bits;
        }
        Ok(())
    }

    /// Set a constant applied force (N/m) and moment (N m/m) on disc `i`.
    pub fn set_applied_load(&mut self, i: usize, force: [f64; 2], moment: f64) -> Result<()> {
        self.check_particle(i)?;
        if !(force[0].is_finite() && force[1].is_finite() && moment.is_finite()) {
            return Err(Error::Input(format!(
                "applied load on particle {i} is not finite"
            )));
        }
        let p = &mut self.particles;
        p.ax[i] = force[0];
        p.ay[i] = force[1];
        p.am[i] = moment;
        Ok(())
    }
}
