//! The time-step loop's parameters and how the time step is chosen.

use serde::{Deserialize, Serialize};

use crate::error::{finite, non_negative, positive, Error, Result};

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TimeStep {
    /// PFC-style critical step from per-particle stiffness sums, times `safety`.
    Auto { safety: f64 },
    /// A fixed step (s).
    Fixed(f64),
}

/// Parameters of the time-step loop.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Local damping coefficient alpha. 0.7 is PFC's default for quasi-static tests; dynamic
    /// tests (collisions, energy) use 0.
    pub local_damping: f64,
    /// Gravitational acceleration (m/s^2).
    pub gravity: [f64; 2],
    /// Automatic critical step with safety 0.8 by default: PFC's estimate sqrt(m/k) is already
    /// below the true limit 2 sqrt(m/k_eff) of a contact chain, and 0.8 covers contacts that form
    /// between list rebuilds.
    pub timestep: TimeStep,
    /// Density scaling: inertial masses chosen so that dt = 1 is stable (quasi-static only).
    pub density_scaling: bool,
    /// Verlet margin (m). `None` uses 0.2 times the smallest radius: quasi-static runs move far
    /// less than that between rebuilds, and a larger margin only adds candidate pairs.
    pub margin: Option<f64>,
    /// Blow-up guard: the run stops when an overlap exceeds this fraction of the smaller radius.
    /// Bonded rock at lab stresses overlaps by ~1e-3 r; 0.5 r only happens when something blew up.
    pub guard_overlap: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            local_damping: 0.7,
            gravity: [0.0, 0.0],
            timestep: TimeStep::Auto { safety: 0.8 },
            density_scaling: false,
            margin: None,
            guard_overlap: 0.5,
        }
    }
}

impl Params {
    pub fn validate(&self) -> Result<()> {
        let a = non_negative("local_damping", self.local_damping)?;
        if a >= 1.0 {
            return Err(Error::invalid("local_damping", format!("{a} must be < 1")));
        }
        finite("gravity.x", self.gravity[0])?;
        finite("gravity.y", self.gravity[1])?;
        match self.timestep {
            TimeStep::Auto { safety } => {
                positive("timestep.safety", safety)?;
                if safety > 1.0 {
                    return Err(Error::invalid(
                        "timestep.safety",
                        format!("{safety} must be <= 1"),
                    ));
                }
            }
            TimeStep::Fixed(dt) => {
                positive("timestep", dt)?;
            }
        }
        if let Some(m) = self.margin {
            positive("margin", m)?;
        }
        positive("guard_overlap", self.guard_overlap)?;
        Ok(())
    }
}
