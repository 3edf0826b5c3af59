"""Curve analysis used by the lab tests, on curves whose answers are known by construction."""

import numpy as np
import pytest

from jointlab.errors import JointlabError
from jointlab.lab.platen.analysis import PostPeakStop, peak, poisson_at_strain, secant_at_fraction


def elastic_brittle(e_mod=10e9, ucs=30e6, n=400):
    """Linear to the peak at ucs, then a linear drop: the secant at any fraction of the peak
    is exactly e_mod."""
    eps_peak = ucs / e_mod
    eps = np.linspace(0.0, 2 * eps_peak, n)
    sig = np.where(eps <= eps_peak, e_mod * eps, ucs - 3 * e_mod * (eps - eps_peak))
    return eps, sig


def test_peak_and_secant_on_a_linear_curve():
    eps, sig = elastic_brittle()
    i, e_at_peak, s = peak(eps, sig)
    assert s == pytest.approx(30e6, rel=1e-2)  # sampled within one step of the true peak
    e50, e_at, s_at = secant_at_fraction(eps, sig, 0.5)
    assert s_at == pytest.approx(0.5 * s)
    assert e50 == pytest.approx(10e9, rel=1e-12)  # linear: interpolation is exact
    assert e_at == pytest.approx(0.5 * s / 10e9)


def test_secant_on_a_nonlinear_curve():
    # sigma = a eps - b eps^2 (peak at a/(2b)); at half the peak, solve the quadratic by hand.
    a, b = 20e9, 1e12
    eps = np.linspace(0, a / (2 * b) * 1.5, 20001)
    sig = a * eps - b * eps**2
    peak_s = a * a / (4 * b)
    e_half = (a - np.sqrt(a * a - 4 * b * 0.5 * peak_s)) / (2 * b)
    e50, e_at, _ = secant_at_fraction(eps, sig, 0.5)
    assert e_at == pytest.approx(e_half, rel=1e-6)  # fine sampling: interpolation error ~1e-9
    assert e50 == pytest.approx(0.5 * peak_s / e_half, rel=1e-6)


def test_poisson():
    ea = np.linspace(0, 1e-3, 11)
    el = -0.25 * ea
    assert poisson_at_strain(ea, el, 5e-4) == pytest.approx(0.25)


def test_stop_rule():
    stop = PostPeakStop(drop_fraction=0.7, max_strain=0.01, min_strain=1e-4)
    assert stop.reason(5e-5, 1.0, 10.0) is None  # before min_strain: noise, not a drop
    assert stop.reason(2e-3, 8.0, 10.0) is None
    assert "fell" in stop.reason(2e-3, 7.0, 10.0)
    assert "strain limit" in stop.reason(0.01, 9.0, 10.0)
    with pytest.raises(JointlabError, match="drop_fraction"):
        PostPeakStop(drop_fraction=1.5)
    with pytest.raises(JointlabError, match="max_strain"):
        PostPeakStop(max_strain=0.0)


def test_bad_curves():
    with pytest.raises(JointlabError, match="same length"):
        peak([0, 1], [0, 1, 2])
    with pytest.raises(JointlabError, match="never rose"):
        secant_at_fraction([0, 1, 2], [0, -1, -2])
