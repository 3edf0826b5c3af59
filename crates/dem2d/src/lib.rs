//! dem2d: a fast, deterministic 2D discrete element engine for bonded rock and rock joints.
//!
//! Discs (cylinders of unit thickness) and wall segments interact through contact laws chosen
//! per contact by an assignment rule. The time-step loop is explicit central difference with
//! local damping; contact forces are computed per contact in parallel and gathered per particle
//! in a fixed order, so results are bitwise identical for any number of threads.
//! See `docs/engine.md` for the equations and their sources.

pub mod bonds;
pub mod checkpoint;
pub mod contact;
pub mod cracks;
pub mod equilibrium;
pub mod error;
pub mod forces;
pub mod grid;
pub mod integrate;
pub mod isa;
pub mod joints;
pub mod measure;
pub mod mobilisation;
pub mod output;
pub mod par;
pub mod particles;
pub mod servo;
pub mod step;
pub mod walls;
pub mod world;

pub use contact::{ContactState, Law, LAW_KINDS};
pub use cracks::{Crack, CrackMode};
pub use error::{Error, Result};
pub use measure::{JointSum, MeasureOut};
pub use output::{ContactsView, EnergyReport};
pub use particles::fix;
pub use servo::{NormalMode, Servo};
pub use world::{EnergyTally, Params, TimeStep, World};

/// Whether this build runs the parallel passes on threads (the `parallel` feature).
pub const PARALLEL: bool = cfg!(feature = "parallel");
