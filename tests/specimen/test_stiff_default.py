"""The default genesis on stiff rock at a small locked-in stress in a small box (the packing
checks). The default (``floater_elimination = "auto"``) first seats floaters from
the first round with learned stress steps; a box this small stays near its jamming porosity
that way and misses the porosity target, so the genesis starts again growing floaters and
seating the ones growth leaves (``"grow_then_seat"``, docs/specimen.md steps 7-8).

Granite defaults (E = 62 GPa, 0.1 MPa locked in: sigma0 / E = 1.6e-6), 1505 discs. Seating from
the start ends at porosity 0.1666 here (measured), outside 0.16 +- 0.005. Growth alone leaves
0.66% floaters in this box (measured: 10 of 1505 in the bonded specimen it made); one seating
round in the genesis world brings that to 1 (0.066%). Each build takes ~20-30 s on two cores.
"""

import numpy as np
import pytest
from granite_boxes import assert_packing_checks, granite_box

pytestmark = pytest.mark.validation  # a 1505-disc granite genesis, twice

SIGMA0 = 1e5


def granite(threads):
    return granite_box(0.0252, threads)  # ~1500 discs of 0.25-0.415 mm at porosity 0.16


@pytest.fixture(scope="module")
def spec():
    return granite(2)


def test_seating_first_misses_the_porosity_and_growth_leaves_floaters_here(spec):
    # The premises: the default's seat-first attempt was given up for its porosity, and then
    # the specimen growth made was given up for its floaters (the log entries carry why), so
    # this box tests both fallbacks.
    assert spec.packing.floater_elimination == "auto"
    stages = [stage for stage, _ in spec.log]
    given_up = [info for stage, info in spec.log if stage == "seat_first_given_up"]
    assert len(given_up) == 1 and "porosity: reached 0.16" in given_up[0]["reason"]
    assert stages.index("seat_first_given_up") < stages.index("seating")
    left = [info["floating_fraction"] for stage, info in spec.log if stage == "seating"]
    assert len(left) == 1 and left[0] > spec.packing.floating_max_fraction
    assert spec.floater_method == "grow_then_seat, affine stress steps"


def test_default_meets_the_packing_checks(spec):
    # The packing checks: porosity within 0.005 of the target, floating fraction at most 0.1%, mean
    # isotropic stress within 5% of 0.1 MPa. Seating moves a few floaters into their holes and
    # grows none by more than 20%, so the porosity stays where growth left it (measured 0.16376
    # before, 0.16375 after: a box ~40 discs across jams looser than 0.16, docs/specimen.md);
    # the stress is installed again after seating (the genesis aims at 1% of it; measured
    # 100.7 kPa).
    assert spec.particles > 1450
    assert_packing_checks(spec, SIGMA0)


def test_default_is_grow_then_seat_after_the_attempt_on_one_thread(spec):
    # What the attempt leaves behind is its steps only: the specimen is the one
    # "grow_then_seat" makes (here on one thread, the default's on two), bit for bit, and
    # genesis_steps counts the attempt's steps on top of its own.
    s1 = granite_box(0.0252, 1, floater_elimination="grow_then_seat")
    np.testing.assert_array_equal(s1.world.positions, spec.world.positions)
    np.testing.assert_array_equal(s1.world.radii, spec.world.radii)
    assert s1.world.state_checksum() == spec.world.state_checksum()
    assert s1.bonds == spec.bonds
    attempt = next(info["steps"] for stage, info in spec.log if stage == "seat_first_given_up")
    assert spec.genesis_steps == s1.genesis_steps + attempt
