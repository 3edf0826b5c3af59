//! Setting up and editing the discs: adding them, changing their radii, moving them.

use super::World;
use crate::error::{positive, Error, Result};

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
}
