//! The table of contact laws. Every law the engine knows is one row of the [`laws!`] call at the
//! bottom of this file: its kind name (what `define_law` and Python call it), its variant name,
//! its law type and the type its contacts' state has inside [`ContactState`]. The macro writes
//! from the table what is otherwise written once per law: the [`Law`] and [`ContactState`]
//! enums, [`LAW_KINDS`], building a law from its kind name and parameters, picking a law's state
//! out of a contact's ([`LawState`]), and the `with_law!` / `with_each_law!` dispatches the force
//! pass and the world use. Everything else a law does is a method of its [`ContactLaw`] impl in
//! its folder under `law/`.
//!
//! The order of the rows is the order of the enums' variants, which the checkpoint format
//! records: a new law goes at the end.

use serde::{Deserialize, Serialize};

use crate::contact::interface::{ContactLaw, LawHooks, Pair, Reference};
use crate::contact::law::linear::{LinearLaw, LinearState};
use crate::contact::law::parallel_bond::{ParallelBondLaw, ParallelBondState};
use crate::contact::law::smooth_joint::{SmoothJointLaw, SmoothJointState};
use crate::contact::params::Param;
use crate::error::{Error, Result};

/// A law's own state inside a contact's [`ContactState`]: written by [`laws!`] for every row.
pub trait LawState: LawHooks {
    /// The state of this law's kind in `s`; None for a state of another law (only a corrupt
    /// checkpoint has one, which `check_consistency` rejects).
    fn state_mut(s: &mut ContactState) -> Option<&mut Self::State>;
    fn state(s: &ContactState) -> Option<&Self::State>;
}

/// Writes the law table's code from its rows (`"kind" => Variant(LawType, StateType)`); see the
/// module header. The inner arm receives a `$` token so that it can define macros of its own.
macro_rules! laws {
    ($($kind:literal => $variant:ident($law:ty, $state:ty)),+ $(,)?) => {
        laws!(@with [$] $($kind => $variant($law, $state)),+);
    };
    (@with [$d:tt] $($kind:literal => $variant:ident($law:ty, $state:ty)),+) => {
        /// Every contact law the engine knows, with its parameters.
        #[derive(Clone, Debug, Serialize, Deserialize)]
        pub enum Law {
            $($variant($law),)+
        }

        /// The persistent state of one contact; the variant matches the contact's [`Law`].
        #[derive(Clone, Debug, Serialize, Deserialize)]
        pub enum ContactState {
            $($variant($state),)+
        }

        /// Names accepted by [`Law::from_params`].
        pub const LAW_KINDS: &[&str] = &[$($kind),+];

        impl Law {
            /// Build a law from its kind name and named parameters (SI units, angles in
            /// radians, flags as booleans).
            pub fn from_params(kind: &str, params: &[(String, Param)]) -> Result<Law> {
                match kind {
                    $($kind => Ok(Law::$variant(<$law>::from_params(params)?)),)+
                    _ => Err(Error::UnknownLaw(kind.to_string(), LAW_KINDS.join(", "))),
                }
            }

            /// Whether `s` is a state of this law's kind.
            pub fn owns(&self, s: &ContactState) -> bool {
                matches!((self, s), $((Law::$variant(_), ContactState::$variant(_)))|+)
            }

            pub fn kind(&self) -> &'static str {
                match self {
                    $(Law::$variant(_) => $kind,)+
                }
            }

            #[inline]
            pub fn new_state(&self, pair: Pair) -> ContactState {
                match self {
                    $(Law::$variant(l) => ContactState::$variant(l.new_state(pair).into()),)+
                }
            }

            /// The state of a new contact across a joint whose normal, oriented from a's side
            /// into b's, is `nj`, and whose section is `scale` times the law's own (the joint's
            /// factor), with its place at the joint's reference if it has one; see
            /// [`LawHooks::new_joint_state`].
            #[inline]
            pub fn new_joint_state(
                &self,
                pair: Pair,
                nj: [f64; 2],
                scale: f64,
                reference: Option<Reference>,
            ) -> ContactState {
                match self {
                    $(Law::$variant(l) => ContactState::$variant(
                        LawHooks::new_joint_state(l, pair, nj, scale, reference).into(),
                    ),)+
                }
            }

            /// The kinds whose contacts `World::install_bonds` may bond, in table order.
            pub fn bond_kinds() -> Vec<&'static str> {
                [$((<$law as LawHooks>::BONDS, $kind)),+]
                    .into_iter()
                    .filter_map(|(on, kind)| on.then_some(kind))
                    .collect()
            }

            /// The kinds a joint may use, in table order.
            pub fn joint_kinds() -> Vec<&'static str> {
                [$((<$law as LawHooks>::JOINTS, $kind)),+]
                    .into_iter()
                    .filter_map(|(on, kind)| on.then_some(kind))
                    .collect()
            }

            /// Whether `World::install_bonds` may bond this law's contacts.
            pub fn bonds(&self) -> bool {
                match self {
                    $(Law::$variant(_) => <$law as LawHooks>::BONDS,)+
                }
            }

            /// Whether a joint may use this law.
            pub fn joins(&self) -> bool {
                match self {
                    $(Law::$variant(_) => <$law as LawHooks>::JOINTS,)+
                }
            }
        }

        $(
            impl LawState for $law {
                #[inline(always)]
                fn state_mut(s: &mut ContactState) -> Option<&mut <$law as ContactLaw>::State> {
                    match s {
                        ContactState::$variant(x) => Some(x),
                        #[allow(unreachable_patterns)]
                        _ => None,
                    }
                }

                #[inline(always)]
                fn state(s: &ContactState) -> Option<&<$law as ContactLaw>::State> {
                    match s {
                        ContactState::$variant(x) => Some(x),
                        #[allow(unreachable_patterns)]
                        _ => None,
                    }
                }
            }
        )+

        /// Run `$body` with `$l` bound to the concrete law and `$s` to its state, for a (law,
        /// state) pair of the same family: one match serves every dispatch, here and in the
        /// force pass. A state of another law can only come from a corrupt checkpoint, which
        /// check_consistency rejects; `$otherwise` keeps such a contact inert rather than panic.
        macro_rules! with_law {
            ($d law:expr, $d state:expr, |$d l:ident, $d s:ident| $d body:expr, $d otherwise:expr) => {
                match ($d law, $d state) {
                    $((
                        $crate::contact::laws::Law::$variant($d l),
                        $crate::contact::laws::ContactState::$variant($d s),
                    ) => $d body,)+
                    _ => $d otherwise,
                }
            };
        }
        pub(crate) use with_law;

        /// Run `$body` with `$l` bound to the concrete law of `$law` (a `&Law` or `&mut Law`).
        macro_rules! with_each_law {
            ($d law:expr, |$d l:ident| $d body:expr) => {
                match $d law {
                    $($crate::contact::laws::Law::$variant($d l) => $d body,)+
                }
            };
        }
        pub(crate) use with_each_law;
    };
}

laws! {
    "linear" => Linear(LinearLaw, LinearState),
    "linear_pbond" => ParallelBond(ParallelBondLaw, ParallelBondState),
    // Boxed (48 bytes): joint contacts are a small share of any specimen, and unboxed the state
    // would make every contact's slot, the linear and bonded ones included, 56 bytes instead of
    // 48 (the parallel bond's 40 plus the tag).
    "smooth_joint" => SmoothJoint(SmoothJointLaw, Box<SmoothJointState>),
}

impl Law {
    /// Whether contacts of this law may overlap deeply by design (smooth joints let discs pass
    /// through each other), so the blow-up guard must not judge them by their overlap.
    #[inline]
    pub fn allows_overlap(&self) -> bool {
        with_each_law!(self, |l| l.allows_overlap())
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

    /// Whether the contact holds an intact bond.
    pub fn bonded(&self, s: &ContactState) -> bool {
        with_law!(self, s, |l, st| l.bonded(st), false)
    }

    /// A joint law's own section for a contact between discs of radii `ra`, `rb`.
    pub fn natural_section(&self, ra: f64, rb: f64) -> Option<f64> {
        with_each_law!(self, |l| l.natural_section(ra, rb))
    }

    /// Give a joint contact of this law the section `area` (a state of another law is left).
    pub fn set_section(&self, s: &mut ContactState, area: f64) {
        with_law!(self, s, |l, st| l.set_section(st, area), ())
    }

    /// An error if a particle-wall contact cannot use this law (named `name`).
    pub fn check_wall_use(&self, name: &str) -> Result<()> {
        with_each_law!(self, |l| l.check_wall_use(name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(kind: &str, params: &[(&str, f64)]) -> Law {
        Law::from_params(kind, &crate::contact::params::to_params(params)).unwrap()
    }

    /// The table's lists, which the bindings export and the error messages quote.
    #[test]
    fn the_table_names_every_law_once_in_order() {
        assert_eq!(LAW_KINDS, ["linear", "linear_pbond", "smooth_joint"]);
        assert_eq!(Law::bond_kinds(), ["linear_pbond", "smooth_joint"]);
        assert_eq!(Law::joint_kinds(), ["smooth_joint"]);
        let e = Law::from_params("hertz", &[]).unwrap_err().to_string();
        assert!(e.contains("\"hertz\"") && e.contains("linear, linear_pbond, smooth_joint"));
    }

    #[test]
    fn each_law_makes_and_owns_its_own_states() {
        let laws = [
            law("linear", &[("kn", 1e6)]),
            law(
                "linear_pbond",
                &[
                    ("kn", 1e6),
                    ("pb_kn", 1e12),
                    ("pb_ten", 1.0),
                    ("pb_coh", 1.0),
                ],
            ),
            law("smooth_joint", &[("sj_kn", 1e12)]),
        ];
        let pair = Pair::Particles { ra: 1e-3, rb: 1e-3 };
        for (i, l) in laws.iter().enumerate() {
            assert_eq!(l.kind(), LAW_KINDS[i]);
            for (j, other) in laws.iter().enumerate() {
                assert_eq!(l.owns(&other.new_state(pair)), i == j);
                assert_eq!(
                    l.owns(&other.new_joint_state(pair, [0.0, 1.0], 1.0, None)),
                    i == j
                );
            }
            assert_eq!((l.bonds(), l.joins()), (i > 0, i == 2));
        }
    }
}
