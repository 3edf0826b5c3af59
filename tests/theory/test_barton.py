"""Barton JRC-JCS peak strength, scale corrections and peak dilation angle."""

import math

import numpy as np
import pytest

from jointlab.errors import JointlabError
from jointlab.theory import (
    CriterionError,
    barton_peak_shear_strength,
    peak_dilation_angle_deg,
    residual_friction_angle_deg,
    scale_corrected,
)

MPA = 1e6


@pytest.mark.parametrize(("sigma", "tau"), [(0.4, 0.572), (1.0, 1.124), (2.0, 1.884)])
def test_soft_gypsum_study_numbers(sigma, tau):
    # The soft gypsum joint study: JRC 16.8, JCS 4.42 MPa, phi_b 37.5 deg give 0.572, 1.124,
    # 1.884 MPa. The study rounds to 3 decimals, so 0.5 % is ample and still catches a wrong log
    # base or degrees/radians mix-up (either changes tau by > 10 %).
    got = barton_peak_shear_strength(sigma * MPA, jrc=16.8, jcs=4.42 * MPA, phi_b_deg=37.5)
    assert got == pytest.approx(tau * MPA, rel=5e-3)


def test_vectorised_matches_scalar_and_phi_r_is_the_same_formula():
    s = np.array([0.4, 1.0, 2.0]) * MPA
    vec = barton_peak_shear_strength(s, jrc=16.8, jcs=4.42 * MPA, phi_b_deg=37.5)
    assert isinstance(vec, np.ndarray) and vec.shape == (3,)
    for si, ti in zip(s, vec, strict=True):
        assert barton_peak_shear_strength(si, jrc=16.8, jcs=4.42 * MPA, phi_r_deg=37.5) == ti


def test_jrc_zero_is_plain_friction_and_sigma_equal_jcs_too():
    # log10(JCS / sigma_n) = 0 at sigma_n = JCS, and JRC = 0 removes the term everywhere.
    t30 = math.tan(math.radians(30.0))
    assert barton_peak_shear_strength(MPA, jrc=0.0, jcs=50 * MPA, phi_b_deg=30) == pytest.approx(
        MPA * t30, rel=1e-14
    )
    assert barton_peak_shear_strength(5 * MPA, jrc=12, jcs=5 * MPA, phi_b_deg=30) == (
        pytest.approx(5 * MPA * t30, rel=1e-14)
    )


def test_bad_arguments():
    kw = {"jrc": 10, "jcs": 50 * MPA}
    for bad in (dict(phi_b_deg=30, phi_r_deg=25), {}):
        with pytest.raises(CriterionError, match="exactly one"):
            barton_peak_shear_strength(MPA, **kw, **bad)
    with pytest.raises(CriterionError, match="normal_stress"):
        barton_peak_shear_strength(-MPA, **kw, phi_b_deg=30)
    with pytest.raises(CriterionError, match="jrc"):
        barton_peak_shear_strength(MPA, jrc=25, jcs=50 * MPA, phi_b_deg=30)
    with pytest.raises(CriterionError, match=">= 90"):
        barton_peak_shear_strength(1.0, jrc=20, jcs=200 * MPA, phi_b_deg=40)
    assert issubclass(CriterionError, JointlabError)


def test_scale_correction_by_hand():
    # JRC0 = 10, Ln / L0 = 10: JRC_n = 10 * 10^-0.2 = 6.3096, JCS_n = JCS0 * 10^-0.3 = 0.50119.
    jrc_n, jcs_n = scale_corrected(10.0, 100 * MPA, 0.1, 1.0)
    assert jrc_n == pytest.approx(6.309573, rel=1e-6)
    assert jcs_n == pytest.approx(50.11872 * MPA, rel=1e-6)
    assert scale_corrected(10.0, 100 * MPA, 0.1, 0.1) == (10.0, 100 * MPA)


def test_peak_dilation_angle_by_hand():
    # sigma_n = JCS / 10: log10 = 1, so d_n = JRC / M = 10 / 2 = 5 deg.
    assert peak_dilation_angle_deg(10 * MPA, jrc=10, jcs=100 * MPA) == pytest.approx(5.0)
    assert peak_dilation_angle_deg(10 * MPA, jrc=10, jcs=100 * MPA, m=1) == pytest.approx(10.0)


def test_residual_friction_angle():
    # Barton & Choubey: phi_r = phi_b - 20 + 20 r / R; fresh wall (r = R) gives phi_b back.
    assert residual_friction_angle_deg(30.0, 40.0, 40.0) == pytest.approx(30.0)
    assert residual_friction_angle_deg(30.0, 20.0, 40.0) == pytest.approx(20.0)
