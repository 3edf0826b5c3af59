//! The linear law alone: stiffness by either method, the Coulomb cap with its friction work,
//! an open contact, and parameter errors.

use super::*;

fn law(params: &[(&str, f64)]) -> Result<LinearLaw> {
    LinearLaw::from_params(&crate::contact::params::to_params(params))
}

fn touching(overlap: f64, dv: [f64; 2]) -> Geometry {
    Geometry {
        n: [1.0, 0.0],
        overlap,
        dv,
        dw: 0.0,
        ra: 1e-3,
        rb: 2e-3,
        inv_m_sum: 1.0,
        dt: 1e-6,
    }
}

#[test]
fn stiffness_is_given_or_from_the_deformability_method() {
    let direct = law(&[("kn", 2e6)]).unwrap();
    assert_eq!(direct.stiffness_for(Pair::Wall { r: 1.0 }), (2e6, 2e6));
    let deform = law(&[("emod", 1e9), ("kratio", 2.0)]).unwrap();
    // kn = 2 r E / L with r = min(r_a, r_b), L = r_a + r_b; a wall: r = L = r_b.
    let (kn, ks) = deform.stiffness_for(Pair::Particles { ra: 1e-3, rb: 3e-3 });
    assert_eq!(
        (kn, ks),
        (2.0 * 1e-3 * 1e9 / 4e-3, 2.0 * 1e-3 * 1e9 / 4e-3 / 2.0)
    );
    assert_eq!(deform.stiffness_for(Pair::Wall { r: 1e-3 }).0, 2e9);
}

#[test]
fn shear_is_capped_at_mu_fn_and_the_slip_is_booked_as_friction() {
    let l = law(&[("kn", 1e6), ("ks", 5e5), ("fric", 0.5)]).unwrap();
    let mut s = l.new_state(Pair::Particles { ra: 1e-3, rb: 2e-3 });
    let g = touching(1e-6, [0.0, -10.0]);
    let out = l.force(&g, &mut s);
    let (fn_, limit) = (1e6 * 1e-6, 0.5 * 1e6 * 1e-6);
    let trial = -5e5 * -10.0 * 1e-6; // fs - ks vt dt, t = (0, 1)
    assert_eq!((s.fn_, s.fs), (fn_, limit));
    assert_eq!(out.friction, limit * (trial - limit) / 5e5);
    assert_eq!(out.f, [fn_, limit]);
    assert!(l.active(&s));
}

#[test]
fn an_open_contact_forgets_its_shear_force() {
    let l = law(&[("kn", 1e6), ("fric", 0.5)]).unwrap();
    let mut s = LinearState {
        kn: 1e6,
        ks: 1e6,
        fs: 0.3,
        fn_: 1.0,
    };
    let out = l.force(&touching(-1e-9, [0.0, 0.0]), &mut s);
    assert_eq!((s.fs, s.fn_, out.f), (0.0, 0.0, [0.0, 0.0]));
    assert!(!l.active(&s));
}

#[test]
fn bad_parameters_name_the_law_and_the_parameter() {
    let e = law(&[("kn", 1e6), ("kk", 1.0)]).unwrap_err().to_string();
    assert!(e.contains("kk") && e.contains("linear"), "{e}");
    let e = law(&[("kn", -1.0)]).unwrap_err().to_string();
    assert!(e.contains("linear.kn"), "{e}");
    let e = law(&[("kn", 1e6), ("emod", 1e9)]).unwrap_err().to_string();
    assert!(e.contains("not both"), "{e}");
}
