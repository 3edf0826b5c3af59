"""Barton-Bandis closure hyperbola, its inverse and tangent stiffness."""

import numpy as np
import pytest

from jointlab.theory import (
    CriterionError,
    capped_closure_from_stress,
    capped_closure_stress,
    closure_from_stress,
    closure_stress,
    fit_hyperbola,
    tangent_stiffness,
)

K, VM = 1e10, 1e-3  # 10 GPa/m initial stiffness, 1 mm maximum closure


def test_half_the_maximum_closure_by_hand():
    # delta = V_m / 2: sigma = k delta / (1/2) = 1e10 * 5e-4 * 2 = 1e7 Pa; k_n = k / (1/2)^2.
    assert closure_stress(0.5e-3, k_ni=K, v_m=VM) == pytest.approx(1e7, rel=1e-14)
    assert tangent_stiffness(closure=0.5e-3, k_ni=K, v_m=VM) == pytest.approx(4e10, rel=1e-14)
    assert tangent_stiffness(normal_stress=1e7, k_ni=K, v_m=VM) == pytest.approx(4e10, rel=1e-14)


def test_round_trip_and_limits():
    d = np.linspace(0.0, 0.99e-3, 50)
    s = closure_stress(d, k_ni=K, v_m=VM)
    np.testing.assert_allclose(closure_from_stress(s, k_ni=K, v_m=VM), d, rtol=1e-12, atol=1e-18)
    assert tangent_stiffness(closure=0.0, k_ni=K, v_m=VM) == K  # initial stiffness at zero load
    assert closure_from_stress(1e15, k_ni=K, v_m=VM) == pytest.approx(VM, rel=1e-6)


def test_tangent_is_the_derivative():
    # Central difference of sigma(delta), step 1e-9 m: truncation error ~ (h/V_m)^2 ~ 1e-12.
    d, h = 0.3e-3, 1e-9
    num = (closure_stress(d + h, k_ni=K, v_m=VM) - closure_stress(d - h, k_ni=K, v_m=VM)) / (2 * h)
    assert tangent_stiffness(closure=d, k_ni=K, v_m=VM) == pytest.approx(num, rel=1e-6)


def test_domain_errors():
    with pytest.raises(CriterionError, match="below the maximum closure"):
        closure_stress(1e-3, k_ni=K, v_m=VM)
    with pytest.raises(CriterionError, match="negative"):
        closure_stress(-1e-6, k_ni=K, v_m=VM)
    with pytest.raises(CriterionError, match="exactly one"):
        tangent_stiffness(k_ni=K, v_m=VM)
    with pytest.raises(CriterionError, match="k_ni"):
        closure_from_stress(1e6, k_ni=0.0, v_m=VM)


# The smooth joint's capped law with the improved shear box genesis study's Table 4: k_ini
# 6 GPa/m, V_m 0.397 mm, k_wall 100 GPa/m, d_max 0.3 mm.
T4 = dict(k_ni=6e9, v_m=0.397e-3, k_wall=100e9, d_max=0.3e-3)


def test_capped_law_by_hand():
    # At d_max: 6e9 * 3e-4 / (1 - 0.3/0.397) = 1.8e6 / 0.24433 = 7.3670 MPa; 0.05 mm beyond it
    # the wall adds 100e9 * 5e-5 = 5 MPa (the engine's docs: 12.4 MPa at 0.35 mm).
    s_max = 6e9 * 3e-4 / (1 - 0.3 / 0.397)
    assert capped_closure_stress(0.3e-3, **T4) == pytest.approx(s_max, rel=1e-14)
    assert capped_closure_stress(0.35e-3, **T4) == pytest.approx(s_max + 5e6, rel=1e-14)
    assert capped_closure_stress(0.1e-3, **T4) == pytest.approx(
        closure_stress(0.1e-3, k_ni=6e9, v_m=0.397e-3), rel=1e-14
    )
    d = np.linspace(0, 0.5e-3, 101)
    back = capped_closure_from_stress(capped_closure_stress(d, **T4), **T4)
    np.testing.assert_allclose(back, d, rtol=1e-12, atol=1e-18)
    with pytest.raises(CriterionError, match="d_max"):
        capped_closure_stress(0.1e-3, **(T4 | dict(d_max=0.4e-3)))


def test_fit_recovers_the_hyperbola_from_a_seated_start():
    # Closure measured from a seating stress of 10 kPa, as a closure test records it: the fit
    # must add the hyperbola's own closure at 10 kPa back and find both parameters.
    s = np.linspace(1e4, 5e6, 60)
    d = closure_from_stress(s, k_ni=6e9, v_m=0.397e-3) - closure_from_stress(
        1e4, k_ni=6e9, v_m=0.397e-3
    )
    k, v = fit_hyperbola(d, s, start_stress=1e4)
    assert k == pytest.approx(6e9, rel=1e-9) and v == pytest.approx(0.397e-3, rel=1e-9)
    # A linear joint does not stiffen: V_m is infinite, k its stiffness.
    k, v = fit_hyperbola(s / 2e10, s)
    assert k == pytest.approx(2e10, rel=1e-9) and v == np.inf
