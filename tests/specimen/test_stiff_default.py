"""The default genesis on stiff rock at a small locked-in stress (jointlab issue 3's packing
checks): floaters are grown, and where growth leaves more than ``floating_max_fraction`` the
floaters that remain are seated (``floater_elimination = "grow_then_seat"``, docs/specimen.md
step 7).

Granite defaults (E = 62 GPa, 0.1 MPa locked in: sigma0 / E = 1.6e-6), 1505 discs. Growth
alone leaves 0.66% floaters in this box (measured: 10 of 1505 in the bonded specimen it made);
one seating round in the genesis world brings that to 1 (0.066%). Each build takes ~20 s on
two cores (293k steps, 1.5k of them for the fallback).
"""

import pytest
from granite_boxes import assert_packing_checks, assert_same_specimen, granite_box

SIGMA0 = 1e5


def granite(threads):
    return granite_box(0.0252, threads)  # ~1500 discs of 0.25-0.415 mm at porosity 0.16


@pytest.fixture(scope="module")
def spec():
    return granite(2)


def test_growth_alone_leaves_floaters_here(spec):
    # The premise: the specimen growth made was given up for its floaters (the fallback's log
    # entry carries the fraction it had), so this box tests the fallback, not growth.
    assert spec.packing.floater_elimination == "grow_then_seat"
    left = [info["floating_fraction"] for stage, info in spec.log if stage == "seating"]
    assert len(left) == 1 and left[0] > spec.packing.floating_max_fraction


def test_default_meets_the_packing_checks(spec):
    # Issue 3: porosity within 0.005 of the target, floating fraction at most 0.1%, mean
    # isotropic stress within 5% of 0.1 MPa. Seating moves a few floaters into their holes and
    # grows none by more than 20%, so the porosity stays where growth left it (measured 0.16376
    # before, 0.16375 after: a box ~40 discs across jams looser than 0.16, docs/specimen.md);
    # the stress is installed again after seating (the genesis aims at 1% of it; measured
    # 100.7 kPa).
    assert spec.particles > 1450
    assert_packing_checks(spec, SIGMA0)


def test_same_seed_same_specimen_on_one_thread(spec):
    s1 = granite(1)
    assert_same_specimen(s1, spec)
    assert s1.world.state_checksum() == spec.world.state_checksum()
