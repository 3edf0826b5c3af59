//! Contacts: the geometry handed to a law and the law interface (`interface.rs`), the laws
//! themselves (`law/`, one folder each), the table of laws (`laws.rs`), the parameters they are built from (`params.rs`), the contact lists
//! (`store.rs`) and the group-pair assignment rule (`assign.rs`).
//!
//! A contact law sees only the contact's kinematics ([`Geometry`]) and its own persistent state,
//! and returns the force on body b and a couple. The store turns that into particle forces and
//! moments (lever arms from the contact point), so adding a law never touches the integrator.
//! Laws are gathered in the [`Law`] enum and their states in [`ContactState`], both written from
//! the table; dispatch is a `match`, with no allocation per contact.

pub mod adjacency;
pub mod assign;
pub mod interface;
pub mod law;
pub mod laws;
pub mod params;
pub mod store;

pub use interface::{
    ContactLaw, CrackMode, FailureInfo, Geometry, LawHooks, LawOutput, Pair, Reference,
};
pub use law::linear::{LinearLaw, LinearState};
pub use law::parallel_bond::{ParallelBondLaw, ParallelBondState};
pub use law::smooth_joint::{SmoothJointLaw, SmoothJointState};
pub(crate) use laws::{with_each_law, with_law};
pub use laws::{ContactState, Law, LawState, LAW_KINDS};
pub use params::{LawParams, Param};
