"""Jennings' criterion (the non-persistent joint study's eqs. 1-4)."""

import math

import pytest

from jointlab.theory import (
    CriterionError,
    jennings_parameters,
    jennings_shear_strength,
    persistence,
)

MPA = 1e6
KW = {"c_joint": 0.1 * MPA, "phi_joint_deg": 30.0, "c_intact": 5.0 * MPA, "phi_intact_deg": 50.0}


def test_persistence_zero_is_intact_and_one_is_joint():
    s = 2.0 * MPA
    intact = 5.0 * MPA + s * math.tan(math.radians(50.0))
    joint = 0.1 * MPA + s * math.tan(math.radians(30.0))
    assert jennings_shear_strength(s, 0.0, **KW) == pytest.approx(intact, rel=1e-15)
    assert jennings_shear_strength(s, 1.0, **KW) == pytest.approx(joint, rel=1e-15)
    assert jennings_parameters(0.0, **KW) == pytest.approx((5.0 * MPA, 50.0), rel=1e-14)
    assert jennings_parameters(1.0, **KW) == pytest.approx((0.1 * MPA, 30.0), rel=1e-14)


def test_half_persistence_by_hand_and_equivalent_line():
    # eta = 0.5: c = 2.55 MPa, tan phi = (tan 30 + tan 50) / 2 = 0.884552 -> phi = 41.494 deg.
    c, phi = jennings_parameters(0.5, **KW)
    assert c == pytest.approx(2.55 * MPA)
    assert math.tan(math.radians(phi)) == pytest.approx(0.884552, rel=1e-6)
    # eq. 4 is the line with the equivalent c, phi of eqs. 2, 3 at any stress.
    for s in (0.0, 1.0 * MPA, 7.0 * MPA):
        assert jennings_shear_strength(s, 0.5, **KW) == pytest.approx(
            c + s * math.tan(math.radians(phi)), rel=1e-12
        )


def test_persistence_from_lengths_and_errors():
    assert persistence(60.0, 40.0) == pytest.approx(0.6)
    with pytest.raises(CriterionError, match=r"\[0, 1\]"):
        jennings_shear_strength(MPA, 1.2, **KW)
    with pytest.raises(CriterionError, match="positive"):
        persistence(0.0, 0.0)
