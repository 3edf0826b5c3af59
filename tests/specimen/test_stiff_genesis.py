"""The default genesis for a stiff rock at a small locked-in stress (so that a
50k-particle specimen builds in minutes): floaters seated in their holes from the first round
(``floater_elimination = "seat"``) with learned stress steps (``stress_steering = "learned"``),
which the default ``"auto"`` picks below sigma0 / E = 1e-5 (docs/specimen.md).

The seating geometry is checked against a hand-derived case; the genesis on 3000 discs of the
granite defaults (E = 62 GPa, 0.1 MPa locked in: sigma0 / E = 1.6e-6) against the packing
checks. That specimen takes ~13 s on one core.
"""

import math

import numpy as np
import pytest
from granite_boxes import assert_packing_checks, assert_same_specimen, granite_box
from pydantic import ValidationError

from jointlab.specimen import MaterialConfig, PackingConfig
from jointlab.specimen import packing as pk
from jointlab.specimen.divider import Divider
from jointlab.specimen.genesis import _attempts


def test_floater_seated_in_an_equilateral_hole():
    # Three discs of radius a on an equilateral triangle of side L: the disc tangent to all
    # three, overlapping each by delta, has its centre at the centroid and radius
    # L / sqrt(3) - a + delta. The floater starts off-centre and smaller.
    a, L = 1.0e-3, 2.3e-3
    tri = np.array([[0.0, 0.0], [L, 0.0], [L / 2, L * math.sqrt(3) / 2]]) + 0.01
    centroid = tri.mean(axis=0)
    r_hole = L / math.sqrt(3) - a
    r0 = 0.9 * r_hole
    pos = np.vstack([tri, centroid + (0.02 * r0, -0.03 * r0)])
    radii = np.array([a, a, a, r0])
    walls = pk.wall_lines([((0, 0), (1, 0)), ((1, 0), (1, 1)), ((1, 1), (0, 1)), ((0, 1), (0, 0))])
    delta = 1e-4
    new_pos, new_r, seated = pk.cage_floaters(pos, radii, np.array([3]), delta, walls)
    assert seated.tolist() == [True]
    # Newton's iteration converges to round-off: 1e-12 of a radius is far below any overlap.
    np.testing.assert_allclose(new_pos[3], centroid, rtol=0, atol=1e-12 * a)
    assert new_r[3] == pytest.approx(r_hole + delta * r0, rel=1e-9)
    np.testing.assert_array_equal(new_pos[:3], pos[:3])
    np.testing.assert_array_equal(new_r[:3], radii[:3])


def test_floater_too_small_for_its_hole_is_left_to_grow():
    # A hole more than 20% larger than the floater: seating would grow it past the cap, so it
    # is not seated (the genesis then grows it in place, at most 20% per round).
    a, L = 1.0e-3, 2.6e-3
    tri = np.array([[0.0, 0.0], [L, 0.0], [L / 2, L * math.sqrt(3) / 2]]) + 0.01
    r0 = 0.5 * (L / math.sqrt(3) - a)
    pos = np.vstack([tri, tri.mean(axis=0)])
    walls = pk.wall_lines([((0, 0), (1, 0)), ((1, 0), (1, 1)), ((1, 1), (0, 1)), ((0, 1), (0, 0))])
    _, new_r, seated = pk.cage_floaters(pos, np.array([a, a, a, r0]), np.array([3]), 1e-4, walls)
    assert seated.tolist() == [False] and new_r[3] == r0


def stiff(threads, **packing):
    # 3000 discs of 0.25-0.415 mm at porosity 0.16
    return granite_box(0.0356, threads, **packing)


@pytest.fixture(scope="module")
def spec():
    # The default: "auto" resolves to seating with learned stress steps here.
    return stiff(1)


@pytest.mark.validation
def test_stiff_specimen_meets_the_packing_checks(spec):
    # The packing checks: porosity within 0.005 of the target, floating fraction at most 0.1%, mean
    # isotropic stress within 5% of 0.1 MPa. (Seated floaters fill their holes only: a box of
    # ~1000-1500 discs stays near its jamming porosity, 0.167-0.168, docs/specimen.md.)
    assert spec.particles > 2900
    assert_packing_checks(spec)
    # Every seated floater kept its radius within the 20% growth a round allows, so the radii
    # stay near their range (the per-band area scaling moves them by O(1/sqrt(N)) only).
    r = spec.world.radii
    assert r.min() >= 0.25e-3 * 0.98 and r.max() <= 0.415e-3 * 1.2 * 1.2


@pytest.mark.validation
def test_stiff_specimen_same_on_two_threads_and_named_explicitly(spec):
    # The default took the seat-first path and kept it (no attempt given up: the steps are
    # the explicit method's, and the same on two threads).
    assert spec.packing.floater_elimination == "auto"
    assert spec.floater_method == "seat, learned stress steps"
    assert "seat_first_given_up" not in [stage for stage, _ in spec.log]
    assert_same_specimen(stiff(2, floater_elimination="seat", stress_steering="learned"), spec)


@pytest.mark.parametrize("field", ["floater_elimination", "stress_steering"])
def test_unknown_method_names_the_field(field):
    with pytest.raises(ValidationError, match=field):
        PackingConfig(width=0.01, height=0.01, r_min=1e-4, r_max=2e-4, **{field: "fast"})


def _methods(material, divider=None, **packing):
    cfg = PackingConfig(width=0.02, height=0.02, r_min="0.25 mm", r_max="0.415 mm", **packing)
    return [(c.floater_elimination, c.stress_steering) for c in _attempts(cfg, material, divider)]


def test_auto_seats_first_only_for_stiff_rock_at_a_small_stress():
    granite = MaterialConfig()  # E = 62 GPa
    seat_first = [("seat", "learned"), ("grow_then_seat", "affine")]
    # 0.1 MPa / 62 GPa = 1.6e-6 and 0.6 MPa / 62 GPa = 9.7e-6: below the 1e-5 threshold.
    assert _methods(granite, isotropic_stress="0.1 MPa") == seat_first
    assert _methods(granite, isotropic_stress="0.6 MPa") == seat_first
    # 0.63 MPa / 62 GPa = 1.02e-5, the examples' 4e-5 (gypsum, 0.04 MPa / 1 GPa) and no
    # locked-in stress at all: growth with the seating fallback, as before "auto".
    grow = [("grow_then_seat", "affine")]
    assert _methods(granite, isotropic_stress="0.63 MPa") == grow
    assert _methods(MaterialConfig(emod="1 GPa"), isotropic_stress="0.04 MPa") == grow
    assert _methods(granite) == grow
    # Shear box genesis (a divider) grows only: seating knows the container's walls.
    divider = Divider(np.array([[0.0, 0.01], [0.02, 0.01]]), (2.5e-4, 4.15e-4), (2.5e-4, 4.15e-4))
    assert _methods(granite, divider, isotropic_stress="0.1 MPa") == grow
    # A method named is kept, and so is a named stress steering.
    assert _methods(granite, isotropic_stress="0.1 MPa", floater_elimination="grow") == [
        ("grow", "affine")
    ]
    assert _methods(granite, isotropic_stress="0.1 MPa", stress_steering="affine") == [
        ("seat", "affine"),
        ("grow_then_seat", "affine"),
    ]
