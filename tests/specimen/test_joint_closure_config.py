"""The smooth joint's closure mode in the config (``joint.law.sj_closure``): the default,
PFC's "incremental", keeps the engine's ``sj_geom = False``, "geometric" maps to ``sj_geom =
True``, and a cut joint takes the packing as cut as its reference surfaces, so the discs
straddling the line do not load it."""

import numpy as np
import pydantic
import pytest

from jointlab.engine import EngineError, World
from jointlab.specimen import MaterialConfig, PackingConfig, build_specimen
from jointlab.specimen.joint_config import JointConfig, SmoothJointConfig
from jointlab.specimen.joints import add_joint, cut_joint

LAW = {"sj_kn": "11.6 GPa/m", "sj_ks": "4.5 GPa/m", "sj_fric": 0.7}


def test_default_is_incremental_and_passes_the_flag_off():
    law = SmoothJointConfig(**LAW)
    assert law.sj_closure == "incremental"
    assert law.engine_law().engine_params()["sj_geom"] is False


def test_geometric_maps_to_sj_geom_and_the_engine_takes_it():
    params = SmoothJointConfig(**LAW, sj_closure="geometric").engine_law().engine_params()
    assert params["sj_geom"] is True
    w = World(np.zeros((1, 2)), np.full(1, 1e-3), 2650.0)
    w.define_law("joint", "smooth_joint", **params)
    with pytest.raises(EngineError, match="sj_geom"):
        w.define_law("bad", "smooth_joint", **(params | {"sj_geom": 2.0}))


def test_unknown_closure_mode_is_a_validation_error():
    with pytest.raises(pydantic.ValidationError, match="sj_closure"):
        SmoothJointConfig(**LAW, sj_closure="absolute")


def test_a_cut_geometric_joint_starts_unloaded_from_its_reference():
    # A bonded packing cut along y = h/2: pairs across the line overlap in their extents along
    # the joint normal by up to a diameter. With the reference the cut takes, every joint
    # contact's closure is its discs' approach since the cut, 0 before anything moves: the joint
    # carries nothing. Without it (the bare engine call) the straddling pairs carry W(u) kn A
    # times their extent overlap (~0.1-1 mm): little at rest, where the packing's discs barely
    # overlap so the creation ramp W ~ 0 (measured 0.2-7 N/m here), but kn A g once sliding
    # pushes them into each other. The bound: one step at rest moves no disc by more than
    # ~1e-12 m, so a referenced contact carries < kn A 1e-12 ~ 1e-5 N/m.
    law = SmoothJointConfig(**LAW, sj_closure="geometric")
    JointConfig(law=law.model_dump(mode="json"), method="cut")  # accepted
    forces = {}
    for how in ("reference", "bare"):
        s = small_specimen()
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


def small_specimen():
    return build_specimen(
        PackingConfig(
            width=0.02,
            height=0.012,
            r_min=0.0004,
            r_max=0.00066,
            seed=3,
            porosity=0.165,
            porosity_tolerance=0.02,
            isotropic_stress=1e5,
        ),
        MaterialConfig(emod=1e9, pb_emod=1e9, pb_ten=4e6, pb_coh=4e6),
    )
