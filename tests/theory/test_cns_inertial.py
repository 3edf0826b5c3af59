"""CNS normal-stress law (the CNS roughness study's eq. 16) and the inertial number."""

import math

import numpy as np
import pytest

from jointlab.theory import (
    QUASI_STATIC_LIMIT,
    CriterionError,
    cns_normal_stress,
    inertial_number,
    is_quasi_static,
)


def test_cns_by_hand():
    # The CNS roughness study's setting: sigma_n0 = 0.5 MPa, k_cns = 1 GPa/m; 0.4 mm dilation
    # adds 0.4 MPa.
    assert cns_normal_stress(0.4e-3, sigma_n0=0.5e6, k_cns=1e9) == pytest.approx(0.9e6)
    # Contraction lowers the stress; k_cns = 0 is CNL.
    assert cns_normal_stress(-0.1e-3, sigma_n0=0.5e6, k_cns=1e9) == pytest.approx(0.4e6)
    d = np.linspace(0, 1e-3, 5)
    np.testing.assert_array_equal(cns_normal_stress(d, sigma_n0=0.5e6, k_cns=0.0), 0.5e6)


def test_cns_is_linear_in_increments():
    # d sigma = k d delta: summing increments equals applying the total.
    steps = np.full(10, 0.05e-3)
    s = 1e6
    for ds in steps:
        s = cns_normal_stress(ds, sigma_n0=s, k_cns=1.5e9)
    assert s == pytest.approx(cns_normal_stress(steps.sum(), sigma_n0=1e6, k_cns=1.5e9))
    with pytest.raises(CriterionError):
        cns_normal_stress(0.0, sigma_n0=1e6, k_cns=-1.0)


def test_inertial_number_by_hand():
    # 1/s, 1 mm, 2650 kg/m3, 1 MPa: I = 1e-3 * sqrt(2.65e-3) = 5.1478e-5.
    i = inertial_number(1.0, 1e-3, 2650.0, 1e6)
    assert i == pytest.approx(1e-3 * math.sqrt(2650.0 / 1e6), rel=1e-15)
    assert is_quasi_static(i)
    assert not is_quasi_static(2 * QUASI_STATIC_LIMIT)
    with pytest.raises(CriterionError, match="pressure"):
        inertial_number(1.0, 1e-3, 2650.0, 0.0)
