//! dem2d: a fast, deterministic 2D discrete element engine for bonded rock and rock joints.
//!
//! Discs (cylinders of unit thickness) and wall segments interact through contact laws chosen
//! per contact by an assignment rule. The time-step loop is explicit central difference with
//! local damping; contact forces are computed per contact in parallel and gathered per particle
//! in a fixed order, so results are bitwise identical for any number of threads.
//! See `docs/engine.md` for the equations and their sources.

pub mod contact;
pub mod cracks;
pub mod error;
pub mod forces;
pub mod geometry;
pub mod grid;
pub mod integrate;
pub mod isa;
pub mod joints;
pub mod par;
pub mod particles;
pub mod servo;
pub mod walls;
pub mod world;

pub use contact::{ContactState, Law, Param, LAW_KINDS};
pub use cracks::{Crack, CrackMode};
pub use error::{Error, Result};
pub use particles::fix;
pub use servo::{NormalMode, Servo};
pub use world::checkpoint;
pub use world::measure::{JointSum, MeasureOut};
pub use world::output::ContactsView;
pub use world::params::{Params, TimeStep};
pub use world::tally::{EnergyReport, EnergyTally};
pub use world::World;

/// Whether this build runs the parallel passes on threads (the `parallel` feature).
pub const PARALLEL: bool = cfg!(feature = "parallel");
