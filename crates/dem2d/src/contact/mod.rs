//! Contacts: the geometry handed to a law, the law interface, and the table of laws.
//!
//! A contact law sees only the contact's kinematics ([`Geometry`]) and its own persistent state,
//! and returns the force on body b and a couple. The store turns that into particle forces and
//! moments (lever arms from the contact point), so adding a law never touches the integrator.
//! Laws are gathered in the [`Law`] enum and their states in [`ContactState`]; dispatch is a
//! `match`, with no allocation per contact.

pub mod assign;
pub mod interface;
pub mod law;
pub mod store;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
pub use interface::{ContactLaw, CrackMode, FailureInfo, Geometry, LawOutput, Pair};
pub use law::linear::{LinearLaw, LinearState};
pub use law::parallel_bond::{ParallelBondLaw, ParallelBondState};
pub use law::smooth_joint::{SmoothJointLaw, SmoothJointState};

/// Run `$body` with `$l` bound to the concrete law and `$s` to its state, for a (law, state)
/// pair of the same family: one match serves every dispatch, here and in the force pass. A
/// state of another law can only come from a corrupt checkpoint, which check_consistency
/// rejects; `$otherwise` keeps such a contact inert rather than panic.
macro_rules! with_law {
    ($law:expr, $state:expr, |$l:ident, $s:ident| $body:expr, $otherwise:expr) => {
        match ($law, $state) {
            ($crate::contact::Law::Linear($l), $crate::contact::ContactState::Linear($s)) => $body,
            (
                $crate::contact::Law::ParallelBond($l),
                $crate::contact::ContactState::ParallelBond($s),
            ) => $body,
            (
                $crate::contact::Law::SmoothJoint($l),
                $crate::contact::ContactState::SmoothJoint($s),
            ) => $body,
            _ => $otherwise,
        }
    };
}
pub(crate) use with_law;

/// Every contact law the engine knows, with its parameters.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Law {
    Linear(LinearLaw),
    ParallelBond(ParallelBondLaw),
    SmoothJoint(SmoothJointLaw),
}

/// The persistent state of one contact; the variant matches the contact's [`Law`].
///
/// The smooth joint's state (48 bytes) is boxed: joint contacts are a small share of any
/// specimen, and unboxed it would make every contact's slot, the linear and bonded ones
/// included, 56 bytes instead of 48 (the parallel bond's 40 plus the tag).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum ContactState {
    Linear(LinearState),
    ParallelBond(ParallelBondState),
    SmoothJoint(Box<SmoothJointState>),
}

/// Names accepted by [`Law::from_params`].
pub const LAW_KINDS: &[&str] = &["linear", "linear_pbond", "smooth_joint"];

impl Law {
    /// Build a law from its kind name and named parameters (SI units).
    pub fn from_params(kind: &str, params: &[(String, f64)]) -> Result<Law> {
        match kind {
            "linear" => Ok(Law::Linear(LinearLaw::from_params(params)?)),
            "linear_pbond" => Ok(Law::ParallelBond(ParallelBondLaw::from_params(params)?)),
            "smooth_joint" => Ok(Law::SmoothJoint(SmoothJointLaw::from_params(params)?)),
            _ => Err(Error::UnknownLaw(kind.to_string(), LAW_KINDS.join(", "))),
        }
    }

    /// Whether `s` is a state of this law's kind.
    pub fn owns(&self, s: &ContactState) -> bool {
        matches!(
            (self, s),
            (Law::Linear(_), ContactState::Linear(_))
                | (Law::ParallelBond(_), ContactState::ParallelBond(_))
                | (Law::SmoothJoint(_), ContactState::SmoothJoint(_))
        )
    }

    pub fn kind(&self) -> &'static str {
        match self {
            Law::Linear(_) => "linear",
            Law::ParallelBond(_) => "linear_pbond",
            Law::SmoothJoint(_) => "smooth_joint",
        }
    }

    #[inline]
    pub fn new_state(&self, pair: Pair) -> ContactState {
        match self {
            Law::Linear(l) => ContactState::Linear(l.new_state(pair)),
            Law::ParallelBond(l) => ContactState::ParallelBond(l.new_state(pair)),
            Law::SmoothJoint(l) => ContactState::SmoothJoint(Box::new(l.new_state(pair))),
        }
    }

    /// The state of a new contact across a joint whose normal, oriented from a's side into
    /// b's, is `nj`, and whose section is `scale` times the law's own (the joint's factor).
    /// Only smooth-joint laws use them.
    #[inline]
    pub fn new_joint_state(&self, pair: Pair, nj: [f64; 2], scale: f64) -> ContactState {
        match self {
            Law::SmoothJoint(l) => {
                ContactState::SmoothJoint(Box::new(l.new_joint_state(pair, nj, scale)))
            }
            _ => self.new_state(pair),
        }
    }

    /// Whether contacts of this law may overlap deeply by design (smooth joints let discs pass
    /// through each other), so the blow-up guard must not judge them by their overlap.
    #[inline]
    pub fn allows_overlap(&self) -> bool {
        match self {
            Law::Linear(l) => l.allows_overlap(),
            Law::ParallelBond(l) => l.allows_overlap(),
            Law::SmoothJoint(l) => l.allows_overlap(),
        }
    }

    #[inline]
    pub fn stiffness(&self, s: &ContactState) -> (f64, f64) {
        with_law!(self, s, |l, st| l.stiffness(st), (0.0, 0.0))
    }

    pub fn strain_energy(&self, s: &ContactState) -> f64 {
        with_law!(self, s, |l, st| l.strain_energy(st), 0.0)
    }

    #[inline]
    pub fn active(&self, s: &ContactState) -> bool {
        with_law!(self, s, |l, st| l.active(st), false)
    }

    pub fn normal_shear(&self, s: &ContactState) -> (f64, f64) {
        with_law!(self, s, |l, st| l.normal_shear(st), (0.0, 0.0))
    }

    /// Whether a contact must be kept while its bodies are apart (bonded contacts).
    #[inline]
    pub fn persistent(&self, s: &ContactState) -> bool {
        with_law!(self, s, |l, st| l.persistent(st), false)
    }

    #[inline]
    pub fn rotational_stiffness(&self, s: &ContactState) -> f64 {
        with_law!(self, s, |l, st| l.rotational_stiffness(st), 0.0)
    }
}
