//! The crack log's record: one per bond failure, appended by the time-step loop after the force
//! pass in contact order (so the log is the same for any thread count) and saved with the world.

use serde::{Deserialize, Serialize};

pub use crate::contact::CrackMode;

/// One bond failure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Crack {
    /// Time (s) and step count of the configuration whose forces broke the bond: the step
    /// that broke it is step number `step + 1`, and `World::step` reads `step + 1` after it.
    pub time: f64,
    pub step: u64,
    /// Contact point (m): on the line of centres, halfway across the overlap or gap.
    pub point: [f64; 2],
    pub mode: CrackMode,
    /// The two particles.
    pub a: u32,
    pub b: u32,
    /// Bond width 2R (m).
    pub width: f64,
    /// Mean normal stress on the bond section Fn_b / A at failure (Pa, compression positive:
    /// tension breaks have it negative; the rim stress adds the bending part).
    pub normal_stress: f64,
    /// Shear stress |Fs_b| / A at failure (Pa).
    pub shear_stress: f64,
}
