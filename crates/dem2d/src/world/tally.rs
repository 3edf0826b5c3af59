//! The energy books: the terms the time-step loop accumulates, and the report of all of them
//! with their balance.

use serde::{Deserialize, Serialize};

/// Accumulated energy terms (J per metre of thickness).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyTally {
    /// Dissipated by frictional slip (>= 0).
    pub friction: f64,
    /// Dissipated by local damping (>= 0).
    pub damping: f64,
    /// Dissipated by contact dashpots (>= 0).
    pub dashpot: f64,
    /// Work done on the particles by the walls and by prescribed motions (the constraints that
    /// hold fixed degrees of freedom at their velocity).
    pub boundary: f64,
    /// Work done on the particles by gravity and by applied loads.
    pub body: f64,
    /// Elastic energy released by bond failures (>= 0).
    pub bond_break: f64,
    /// Elastic energy put into contacts by no force's work: the shear force the smooth joint's
    /// mobilised start gives entering pairs (`sj_mob`; 0 without it). An input, like `boundary`.
    pub supplied: f64,
}

/// Energy balance terms (J per metre of thickness).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyReport {
    pub kinetic: f64,
    pub strain: f64,
    pub friction: f64,
    pub damping: f64,
    pub dashpot: f64,
    pub boundary: f64,
    pub body: f64,
    pub bond_break: f64,
    /// Energy put into contacts by no force's work (`EnergyTally::supplied`).
    pub supplied: f64,
}

impl EnergyReport {
    /// kinetic + strain + dissipated - work input: constant when the books balance.
    pub fn balance(&self) -> f64 {
        self.kinetic + self.strain + self.friction + self.damping + self.dashpot + self.bond_break
            - self.boundary
            - self.body
            - self.supplied
    }
}
