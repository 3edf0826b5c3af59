"""Generators: PHV statistics (the soft gypsum joint study's eq. 2), saw-tooth geometry,
sinusoid."""

import math

import numpy as np
import pytest

from jointlab.profiles import (
    ProfileError,
    irregular_sawtooth_profile,
    jrc_phv,
    max_angle_deg,
    phv_profile,
    phv_sigma,
    sawtooth_profile,
    sinusoid_profile,
    z2,
)

SEEDS = range(200)


def test_phv_sigma_is_the_gypsum_study_eq_2_in_metres():
    # The soft gypsum joint study's eq. 2 by hand: JRC 16.8 -> 0.0277 * exp(1.15416) mm
    # = 0.087808 mm.
    assert phv_sigma(16.8) == pytest.approx(0.0277 * math.exp(0.0687 * 16.8) * 1e-3, rel=1e-15)
    assert phv_sigma(0.0) == pytest.approx(2.77e-5)


def test_phv_shape_and_reproducibility():
    p = phv_profile(10.0, 0.1, seed=3)
    assert len(p) == 401 and p.length == pytest.approx(0.1)
    np.testing.assert_allclose(np.diff(p.x), 0.25e-3, rtol=1e-9)
    assert p.y[0] == 0.0
    assert np.array_equal(p.y, phv_profile(10.0, 0.1, seed=3).y)
    assert not np.array_equal(p.y, phv_profile(10.0, 0.1, seed=4).y)


def test_phv_level_puts_the_end_at_zero_and_keeps_the_jrc():
    free = phv_profile(16.8, seed=7)
    level = phv_profile(16.8, seed=7, level=True)
    assert level.y[0] == 0.0 and abs(level.y[-1]) < 1e-18
    # Levelling adds one constant to every height difference; the PHV estimator removes the
    # mean difference, so the estimate is unchanged up to round-off.
    assert jrc_phv(level) == pytest.approx(jrc_phv(free), abs=1e-9)


@pytest.mark.parametrize("jrc", [5.0, 10.0, 16.8, 20.0])
def test_phv_estimator_recovers_input_jrc_on_average(jrc):
    # The estimate's mean within 0.5 over many seeds. Theory: the sample std of 400 normal steps has
    # relative spread 1/sqrt(2*399) = 3.5 %, i.e. 0.51 JRC units per profile, so the mean of 200
    # has standard error 0.036: a 0.5 miss would be a real bias, not bad luck.
    est = np.array([jrc_phv(phv_profile(jrc, 0.1, seed=s)) for s in SEEDS])
    assert abs(est.mean() - jrc) < 0.5
    assert 0.35 < est.std() < 0.7  # the 0.51 above, with room for 200-sample noise (~5 %)


def test_phv_spread_shrinks_with_length():
    # The spread of ln(sigma) is 1/sqrt(2(n-1)), so each 4x in length halves the spread.
    spreads = []
    for length in (0.025, 0.1, 0.4):
        est = [jrc_phv(phv_profile(16.8, length, seed=s)) for s in SEEDS]
        spreads.append(float(np.std(est)))
    assert spreads[0] > spreads[1] > spreads[2]
    for a, b in zip(spreads, spreads[1:], strict=False):
        assert 1.6 < a / b < 2.5  # 2 in theory; 200 samples give each std about 5 % noise


def test_phv_bad_arguments():
    with pytest.raises(ProfileError, match="jrc"):
        phv_profile(25.0)
    with pytest.raises(ProfileError, match="jrc"):
        phv_profile(float("nan"))
    with pytest.raises(ProfileError, match="length"):
        phv_profile(10.0, 0.0)
    with pytest.raises(ProfileError, match="fewer than 3"):
        phv_profile(10.0, 0.0003)
    with pytest.raises(ProfileError, match="seed or rng"):
        phv_profile(10.0, seed=1, rng=np.random.default_rng(1))


@pytest.mark.parametrize("angle", [5.0, 20.0, 30.0, 45.0, 60.0])
@pytest.mark.parametrize("spacing", [None, 0.25e-3, 1.0e-3])
def test_sawtooth_z2_is_tan_i_and_max_angle_is_i(angle, spacing):
    # Every facet has slope +-tan(i) and the teeth are mirror-symmetric, so the best-fit line is
    # flat and Z2 = tan(i) exactly; only float round-off (1e-12) remains. Base 10 mm: vertices
    # every 5 mm lie on the 0.25 mm and 1 mm grids.
    p = sawtooth_profile(angle, 0.01, count=10, spacing=spacing)
    assert p.length == pytest.approx(0.1)
    t = math.tan(math.radians(angle))
    assert z2(p) == pytest.approx(t, rel=1e-12)
    assert z2(p, 1.0e-3) == pytest.approx(t, rel=1e-12)
    assert max_angle_deg(p) == pytest.approx(angle, abs=1e-9)


def test_sawtooth_height_and_tooth_count():
    p = sawtooth_profile(20.0, 0.01, length=0.1)
    assert len(p) == 21
    assert p.y.max() == pytest.approx(0.005 * math.tan(math.radians(20.0)), rel=1e-15)
    assert len(sawtooth_profile(30.0, count=4, length=0.02)) == 9
    with pytest.raises(ProfileError, match="whole number"):
        sawtooth_profile(20.0, 0.01, length=0.105)
    with pytest.raises(ProfileError):
        sawtooth_profile(20.0)
    with pytest.raises(ProfileError):
        sawtooth_profile(95.0, 0.01)


def test_irregular_sawtooth_angles_in_order():
    # The improved shear box genesis study: 10, 20, 30 deg asperities in order, each symmetric.
    p = irregular_sawtooth_profile([10, 20, 30], 0.01, repeat=2)
    assert p.length == pytest.approx(0.06)
    ang = p.segment_angles_deg
    expected = [10, -10, 20, -20, 30, -30] * 2
    np.testing.assert_allclose(ang, expected, atol=1e-12)
    # The angle is measured from the least-squares line through the vertices, slope bv, which
    # rises here (the steep teeth come last), so the 30 deg falling facets become steeper.
    bv = p.trend()[1]
    t = np.tan(np.radians([10, 20, 30]))
    steepest = np.max(np.abs(np.degrees(np.arctan(np.concatenate([t - bv, -t - bv])))))
    assert max_angle_deg(p) == pytest.approx(steepest, abs=1e-9)
    assert max_angle_deg(irregular_sawtooth_profile([10, 30, 10])) == pytest.approx(30, abs=1e-9)
    # The facets have equal length and the profile returns to y = 0 after every tooth, so the
    # mean slope is 0 and detrending by the least-squares slope b gives
    # Z2^2 = mean(tan^2) + b^2 (b is not 0: this sequence is not mirror-symmetric).
    b = p.resample(0.25e-3).trend()[1]
    mean_sq = np.mean(np.tan(np.radians([10, 20, 30])) ** 2)
    assert abs(b) > 1e-3
    assert z2(p) == pytest.approx(math.sqrt(mean_sq + b * b), rel=1e-12)
    with pytest.raises(ProfileError, match="angle 2"):
        irregular_sawtooth_profile([10, -5])
    with pytest.raises(ProfileError):
        irregular_sawtooth_profile([])


def test_sampled_sawtooth_must_fit_the_grid():
    with pytest.raises(ProfileError, match="divide"):
        sawtooth_profile(20.0, 0.01, count=1, spacing=0.3e-3)


def test_sinusoid():
    a, lam = 1e-3, 0.01
    # A cosine over whole periods has a flat best-fit line, so detrending changes nothing.
    p = sinusoid_profile(a, lam, 0.1, spacing=0.05e-3, phase_deg=90.0)
    assert p.y[0] == pytest.approx(a, rel=1e-12)
    # Max slope 2 pi a / lambda = 0.6283 -> 32.14 deg; chords of 0.05 mm cut it by < 0.01 deg.
    assert max_angle_deg(p) == pytest.approx(
        math.degrees(math.atan(2 * math.pi * a / lam)), abs=0.01
    )
    # Z2 of a sinusoid over whole periods is (2 pi a / lambda) / sqrt(2); the finite difference
    # loses a factor sinc(dx / lambda) = 0.99997 here, well inside 1e-4.
    assert z2(p) == pytest.approx(2 * math.pi * a / lam / math.sqrt(2), rel=1e-4)
