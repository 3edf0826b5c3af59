"""Roughness estimators: the correlations' constants, their intervals, and property tests."""

import json
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from jointlab.profiles import (
    Profile,
    ProfileError,
    estimate_all,
    irregular_sawtooth_profile,
    jrc_phv,
    jrc_tse_cruden,
    jrc_yu_vayssade,
    jrc_yu_vayssade_all,
    max_angle_deg,
    phv_profile,
    rms_height,
    sawtooth_profile,
    z2,
)
from jointlab.profiles.estimate import phv_sigma_estimate


def _tooth_with_z2(z: float, base: float) -> Profile:
    return sawtooth_profile(math.degrees(math.atan(z)), base, count=8)


def test_tse_cruden_intercept_and_slope_32_47():
    # A saw-tooth has Z2 = tan(i) on any grid that hits its vertices; base 2.54 mm puts them
    # every 1.27 mm, the Tse & Cruden interval. Then JRC(Z2 = 1) = 32.2 and one decade of Z2
    # is worth 32.47 (not the misprinted 32.37 or 34.27).
    j1 = jrc_tse_cruden(_tooth_with_z2(1.0, 2.54e-3))
    j01 = jrc_tse_cruden(_tooth_with_z2(0.1, 2.54e-3))
    assert j1 == pytest.approx(32.2, abs=1e-9)
    assert j1 - j01 == pytest.approx(32.47, abs=1e-9)


@pytest.mark.parametrize(
    ("spacing", "a", "b"), [(0.25e-3, 60.32, -4.51), (0.5e-3, 61.79, -3.47), (1.0e-3, 64.22, -2.31)]
)
def test_yu_vayssade_at_each_interval(spacing, a, b):
    # Base 2 mm: vertices every 1 mm lie on all three grids, so Z2 = 0.3 exactly there.
    p = _tooth_with_z2(0.3, 2e-3)
    assert jrc_yu_vayssade(p, spacing) == pytest.approx(a * 0.3 + b, abs=1e-9)


def test_yu_vayssade_all_keys_and_bad_interval():
    out = jrc_yu_vayssade_all(_tooth_with_z2(0.3, 2e-3))
    assert list(out) == ["0.25mm", "0.5mm", "1.0mm"]
    with pytest.raises(ProfileError, match="0.25, 0.5 and 1.0 mm"):
        jrc_yu_vayssade(_tooth_with_z2(0.3, 2e-3), 0.3e-3)


def test_estimators_resample_to_their_interval():
    # A random walk's Z2 grows as 1/sqrt(dx): the estimators must not all see one grid.
    p = phv_profile(16.8, 0.1, seed=0)
    assert z2(p, 1.0e-3) < 0.7 * z2(p, 0.25e-3)
    # A profile given at 0.125 mm must give the PHV estimator the same 0.25 mm differences as
    # the original: every second point of the refined profile is an original point.
    fine = p.resample(0.125e-3)
    assert jrc_phv(fine) == pytest.approx(jrc_phv(p), abs=1e-9)


def test_coarse_profile_has_same_z2_when_refined():
    # Linear interpolation keeps each segment's slope s_i and splits every 1 mm segment into
    # four, so on the default 0.25 mm grid Z2^2 = mean((s_i - b)^2), with b the least-squares
    # slope of the refined points (it differs slightly from the 1 mm fit).
    rng = np.random.default_rng(5)
    p = Profile.uniform(np.cumsum(rng.normal(0, 1e-4, 50)), 1e-3)
    slopes = np.diff(p.y) / 1e-3
    b_fine = p.resample(0.25e-3).trend()[1]
    assert z2(p) == pytest.approx(math.sqrt(np.mean((slopes - b_fine) ** 2)), rel=1e-9)
    b_coarse = p.trend()[1]
    assert z2(p, 1e-3) == pytest.approx(math.sqrt(np.mean((slopes - b_coarse) ** 2)), rel=1e-12)


def test_rms_of_sawtooth_and_flat_profile():
    # A triangle wave of height h has RMS h / (2 sqrt 3) about its mean. Sampled at 0.25 mm (20
    # points per 5 mm facet) the discrete mean square differs by O(1/20^2) = 0.25 %.
    p = sawtooth_profile(20.0, 0.01, count=10)
    h = 0.005 * math.tan(math.radians(20.0))
    assert rms_height(p) == pytest.approx(h / (2 * math.sqrt(3)), rel=0.01)
    flat = Profile([0.0, 1e-3, 2e-3, 3e-3], [0.0, 0.0, 0.0, 0.0])
    assert rms_height(flat) == 0.0
    assert z2(flat) == 0.0
    assert math.isnan(jrc_tse_cruden(flat)) and math.isnan(jrc_phv(flat))


def test_max_angle_is_measured_on_the_given_points():
    # A single narrow spike would vanish on a coarse grid; max angle must still see it.
    p = Profile([0.0, 1e-3, 1.01e-3, 1.02e-3, 2e-3], [0.0, 0.0, 1e-5, 0.0, 0.0])
    assert max_angle_deg(p) == pytest.approx(45.0, abs=0.5)  # detrend tilts it by < 0.01 deg


def test_estimate_all_returns_every_key_as_json():
    est = estimate_all(phv_profile(16.8, seed=1))
    d = est.to_dict()
    expected = {
        "z2",
        "jrc_tse_cruden",
        "jrc_yu_vayssade",
        "jrc_phv",
        "rms_m",
        "max_angle_deg",
        "sampling_interval_m",
        "points",
        "length_m",
    }
    assert expected <= set(d)
    assert d["points"] == 401 and d["length_m"] == pytest.approx(0.1)
    assert d["sampling_interval_m"] == pytest.approx(0.25e-3)
    assert d["z2"] == pytest.approx(z2(phv_profile(16.8, seed=1)))
    json.dumps(d, allow_nan=False)


def test_estimate_all_flat_profile_gives_null_not_nan():
    d = estimate_all(Profile([0.0, 1e-3, 2e-3], [0.0, 0.0, 0.0])).to_dict()
    assert d["jrc_tse_cruden"] is None and d["jrc_phv"] is None
    json.dumps(d, allow_nan=False)


def test_estimate_all_notes_coarse_and_uneven_sampling():
    est = estimate_all(irregular_sawtooth_profile([10, 20, 30]))
    assert est.sampling_interval_m == pytest.approx(0.25e-3)
    assert any("coarser" in n for n in est.notes)
    assert estimate_all(phv_profile(10.0, seed=0)).notes == []
    with pytest.raises(ProfileError):
        estimate_all([1, 2, 3])


def test_estimate_all_on_a_short_profile_leaves_out_what_it_cannot_compute():
    # 2 mm at 1.27 mm leaves 2 points: Tse & Cruden is undefined there, the rest is not.
    d = estimate_all(sawtooth_profile(20.0, 1e-3, count=2)).to_dict()
    assert d["jrc_tse_cruden"] is None
    assert d["z2"] == pytest.approx(math.tan(math.radians(20.0)), rel=1e-12)
    assert any("Tse & Cruden" in n for n in d["notes"])


# --- property tests ---------------------------------------------------------------------------
@st.composite
def profiles(draw, uniform: bool = True):
    # At least 5 mm long, so every estimator's grid (up to 1.27 mm) keeps >= 3 points.
    n = draw(st.integers(40, 120))
    if uniform:
        dx = draw(st.floats(0.13e-3, 2e-3))
        x = dx * np.arange(n)
    else:
        steps = draw(st.lists(st.floats(0.13e-3, 1e-3), min_size=n - 1, max_size=n - 1))
        x = np.concatenate([[0.0], np.cumsum(steps)])
    y = np.array(draw(st.lists(st.floats(-2e-3, 2e-3), min_size=n, max_size=n)))
    return Profile(x, y)


def _estimates(p: Profile) -> dict[str, float]:
    return {
        "z2": z2(p),
        "rms": rms_height(p),
        "angle": max_angle_deg(p),
        "sigma": phv_sigma_estimate(p),
        "z2_127": z2(p, 1.27e-3),
    }


# Adding a line of slope up to 1 to heights of 1e-3 m leaves round-off of ~1e-16 * |trend|
# (<= 1 m) in each height: tolerances are a few orders of magnitude above that.
ABS = {"z2": 1e-9, "rms": 1e-12, "angle": 1e-6, "sigma": 1e-12, "z2_127": 1e-9}


@settings(max_examples=60, deadline=None)
@given(
    p=st.one_of(profiles(), profiles(uniform=False)), a=st.floats(-1.0, 1.0), b=st.floats(-1.0, 1.0)
)
def test_invariant_to_linear_trend_and_shift(p, a, b):
    base = _estimates(p)
    tilted = _estimates(Profile(p.x, p.y + a + b * p.x))
    for k, v in base.items():
        assert tilted[k] == pytest.approx(v, rel=1e-7, abs=ABS[k]), k


@settings(max_examples=60, deadline=None)
@given(p=st.one_of(profiles(), profiles(uniform=False)), dy=st.floats(-10.0, 10.0))
def test_invariant_to_y_shift(p, dy):
    base = _estimates(p)
    moved = _estimates(p.shifted(dy=dy))
    for k, v in base.items():
        assert moved[k] == pytest.approx(v, rel=1e-7, abs=ABS[k] * 10), k


@settings(max_examples=60, deadline=None)
@given(p=st.one_of(profiles(), profiles(uniform=False)), s=st.floats(0.01, 100.0))
def test_scaling_y_scales_z2(p, s):
    q = p.scaled(sy=s)
    assert z2(q) == pytest.approx(s * z2(p), rel=1e-9, abs=1e-12)
    assert rms_height(q) == pytest.approx(s * rms_height(p), rel=1e-9, abs=1e-15)
    # PHV: sigma scales by s, so the JRC moves by ln(s) / 0.0687 (the soft gypsum joint study's
    # eq. 2).
    assume(phv_sigma_estimate(p) > 1e-9)
    assert jrc_phv(q) == pytest.approx(jrc_phv(p) + math.log(s) / 0.0687, abs=1e-6)
