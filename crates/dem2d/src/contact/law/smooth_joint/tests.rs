//! The smooth joint's hooks: the mean mobilisation after a pass, the wall check, bonding.

use super::*;
use crate::contact::interface::{ContactLaw, LawHooks};
use crate::contact::params::{to_params, Param};

fn law(extra: &[(&str, Param)]) -> SmoothJointLaw {
    let mut p = to_params(&[("sj_kn", 1e12), ("sj_ks", 1e12), ("sj_fric", 0.5)]);
    p.extend(to_params(extra));
    SmoothJointLaw::from_params(&p).unwrap()
}

fn state(delta: f64, fs: f64, bonded: bool) -> SmoothJointState {
    SmoothJointState {
        delta,
        fs,
        area: 2e-3,
        nj: [0.0, 1.0],
        bonded,
        ..SmoothJointState::default()
    }
}

#[test]
fn the_mobilisation_is_the_mean_over_loaded_unbonded_contacts() {
    let mut l = law(&[("sj_mob", true.into())]);
    assert!(l.after_force_pass_wanted());
    let states = [
        state(1e-9, 0.4, false),
        state(2e-9, -0.1, false),
        state(1e-9, 5.0, true),   // bonded: not counted
        state(-1e-9, 5.0, false), // open: not counted
    ];
    l.after_force_pass(states.iter());
    let fn_ = |d: f64| 1e12 * d * 2e-3;
    let want = (0.4 + -0.1) / (0.5 * fn_(1e-9) + 0.5 * fn_(2e-9));
    assert_eq!(l.mob, want.clamp(-1.0, 1.0));
    // Nothing loaded: no mobilisation.
    l.after_force_pass([state(-1e-9, 1.0, false)].iter());
    assert_eq!(l.mob, 0.0);
    // Off by default, and then never asked.
    assert!(!law(&[]).after_force_pass_wanted());
}

#[test]
fn walls_refuse_the_mobilised_start_and_the_geometric_closure() {
    assert!(law(&[]).check_wall_use("j").is_ok());
    let e = law(&[("sj_mob", true.into())])
        .check_wall_use("j")
        .unwrap_err();
    assert!(e.to_string().contains("wall law j") && e.to_string().contains("sj_mob"));
    let e = law(&[("sj_geom", true.into())])
        .check_wall_use("j")
        .unwrap_err();
    assert!(e.to_string().contains("sj_geom"));
}

#[test]
fn a_joint_is_bonded_once_and_is_a_joints_law() {
    let l = law(&[]);
    let mut s = LawHooks::new_joint_state(
        &l,
        Pair::Particles { ra: 1e-3, rb: 2e-3 },
        [0.0, -1.0],
        2.0,
        None,
    );
    assert_eq!((s.nj, s.area), ([0.0, -1.0], 2.0 * 2.0 * 1e-3));
    assert!(!l.bonded(&s) && !l.persistent(&s));
    assert!(l.install_bond(&mut s, 1e-3, 2e-3, 0.0, 3e-3));
    assert!(l.bonded(&s) && l.persistent(&s));
    assert!(!l.install_bond(&mut s, 1e-3, 2e-3, 0.0, 3e-3));
}

#[test]
fn a_new_section_keeps_the_shear_stress() {
    let l = law(&[("sj_rmul", 0.5.into())]);
    assert_eq!(l.natural_section(1e-3, 2e-3), Some(2.0 * 0.5 * 1e-3));
    let mut s = state(1e-9, 0.4, false);
    l.set_section(&mut s, 4e-3);
    assert_eq!((s.area, s.fs), (4e-3, 0.4 * (4e-3 / 2e-3)));
}
