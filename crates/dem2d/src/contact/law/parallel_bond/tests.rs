//! The parallel bond's hooks: a bond is installed once, on a contact of this law only.

use super::*;
use crate::contact::params::to_params;

fn law() -> ParallelBondLaw {
    let p = to_params(&[
        ("kn", 1e6),
        ("pb_kn", 1e12),
        ("pb_ten", 1e6),
        ("pb_coh", 1e6),
    ]);
    ParallelBondLaw::from_params(&p).unwrap()
}

#[test]
fn a_bond_is_installed_once_with_zero_force() {
    let l = law();
    let pair = Pair::Particles { ra: 1e-3, rb: 2e-3 };
    let mut s = l.new_state(pair);
    assert!(!l.bonded(&s));
    assert!(l.install_bond(&mut s, 1e-3, 2e-3, 3e-3, 0.0));
    assert!(l.bonded(&s) && l.persistent(&s));
    let b = *s.bond.as_deref().unwrap();
    assert_eq!(b, l.new_bond(pair));
    assert_eq!((b.fn_b, b.fs_b, b.m_b), (0.0, 0.0, 0.0));
    // Installing again changes nothing and is not counted.
    s.bond.as_deref_mut().unwrap().fn_b = 1.0;
    assert!(!l.install_bond(&mut s, 1e-3, 2e-3, 3e-3, 0.0));
    assert_eq!(s.bond.as_deref().unwrap().fn_b, 1.0);
}

#[test]
fn missing_strengths_are_errors() {
    let p = to_params(&[("kn", 1e6), ("pb_kn", 1e12)]);
    let e = ParallelBondLaw::from_params(&p).unwrap_err().to_string();
    assert!(e.contains("linear_pbond.pb_ten"), "{e}");
}
