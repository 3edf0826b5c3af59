"""Cutting a joint into a bonded specimen (the "cut" method), its reference surfaces, and the
errors for joints that do not fit."""

import numpy as np
import pytest

from jointlab.profiles.generate import sawtooth_profile
from jointlab.specimen import MaterialConfig, PackingConfig, build_specimen
from jointlab.specimen.joint_config import JointConfig
from jointlab.specimen.joints import (
    JointError,
    SmoothJointConfig,
    add_joint,
    cut_joint,
    place_profile,
)

JOINT = SmoothJointConfig(sj_kn="11.6 GPa/m", sj_ks="4.5 GPa/m", sj_fric=0.7)


def bonded_specimen():
    return build_specimen(
        PackingConfig(
            width=0.03,
            height=0.02,
            r_min=0.0004,
            r_max=0.00066,
            seed=3,
            porosity=0.165,
            porosity_tolerance=0.02,
            isotropic_stress=1e5,
        ),
        MaterialConfig(emod=1e9, pb_emod=1e9, pb_ten=4e6, pb_coh=4e6),
    )


@pytest.fixture(scope="module")
def spec():
    return bonded_specimen()


def sides(world, joint):
    return (world.joint_sides >> joint) & 1


def test_cut_removes_the_bonds_across_and_makes_smooth_joints(spec):
    w = spec.world
    intact0, _ = w.bond_counts()
    poly = place_profile(sawtooth_profile(20.0, 0.006, count=5), spec)
    j = cut_joint(spec, poly, JOINT)
    s = sides(w, j)
    assert 0 < s.sum() < len(w)  # discs on both sides
    w.cycle(50)
    c = w.contacts()
    across = s[c["a"]] != s[c["b"]]
    assert across.sum() > 10
    joint_law = w.contacts()["law"][across]
    assert np.all(joint_law == joint_law[0]) and joint_law[0] == 2  # rock 0, platen 1, joint 2
    intact, _ = w.bond_counts()
    # Exactly the bonds that crossed the profile are gone (about one per disc diameter along it).
    assert 10 < intact0 - intact < 0.2 * intact0
    assert np.all(c["law"][~across] != 2)


def test_profile_shorter_than_the_specimen(spec):
    with pytest.raises(JointError, match="shorter than the specimen width 30 mm"):
        place_profile(sawtooth_profile(20.0, 0.005, count=4), spec)


def test_profile_outside_the_specimen(spec):
    with pytest.raises(JointError, match="outside the specimen"):
        place_profile(sawtooth_profile(60.0, 0.03, count=1), spec)  # 26 mm high teeth
    with pytest.raises(JointError, match="outside the specimen"):
        cut_joint(spec, [[0.05, 0.0], [0.08, 0.01]], JOINT)


def test_self_intersecting_polyline(spec):
    with pytest.raises(JointError, match="intersect"):
        cut_joint(spec, [[0.0, 0.005], [0.03, 0.015], [0.03, 0.005], [0.0, 0.015]], JOINT)


def test_maximum_closure_past_the_smallest_disc_is_refused_before_the_cut(spec):
    # docs/models/smooth_joint.md: delta_max below the smallest particle diameter. This specimen's
    # smallest disc is ~0.4 mm (0.8 mm across): 1 mm is refused, before the world is touched.
    law = SmoothJointConfig(
        sj_ks="4.5 GPa/m",
        sj_fric=0.7,
        sj_bb_kini="6 GPa/m",
        sj_bb_vm="1.2 mm",
        sj_bb_kwall="100 GPa/m",
        sj_bb_dmax="1 mm",
    )
    before = spec.world.state_checksum()
    with pytest.raises(JointError, match=r"sj_bb_dmax: 1 mm is not below .* smallest disc"):
        cut_joint(spec, [[0.0, 0.01], [0.03, 0.01]], law)
    assert spec.world.state_checksum() == before


def test_a_cut_geometric_joint_starts_unloaded_from_its_reference():
    # A bonded packing cut along y = h/2: pairs across the line overlap in their extents along
    # the joint normal by up to a diameter. With the reference the cut takes, every joint
    # contact's closure is its discs' approach since the cut, 0 before anything moves: the joint
    # carries nothing. Without it (the bare engine call) the straddling pairs carry W(u) kn A
    # times their extent overlap (~0.1-1 mm): little at rest, where the packing's discs barely
    # overlap so the creation ramp W ~ 0 (a few N/m at most), but kn A g once sliding
    # pushes them into each other. The bound: one step at rest moves no disc by more than
    # ~1e-12 m, so a referenced contact carries < kn A 1e-12 ~ 1e-5 N/m.
    law = JOINT.model_copy(update={"sj_closure": "geometric"})
    JointConfig(law=law.model_dump(mode="json"), method="cut")  # accepted
    forces = {}
    for how in ("reference", "bare"):
        s = bonded_specimen()
        line = [[-0.001, s.height / 2], [s.width + 0.001, s.height / 2]]
        if how == "reference":
            j = cut_joint(s, line, law)
        else:
            j = add_joint(s.world, line, law)
        s.world.cycle(1)
        c = s.world.contacts()
        sides = (s.world.joint_sides >> j) & 1
        across = sides[c["a"]] != sides[c["b"]]
        forces[how] = np.abs(c["normal_force"][across])
    # The views list the contacts that carry load: with the reference, none or only ~0 forces.
    assert forces["reference"].size == 0 or forces["reference"].max() < 1e-3
    assert forces["bare"].size > 5, "the cut must cross contacts"
    assert forces["bare"].max() > 1.0
