"""The smooth joint's closure mode in the config (``joint.law.sj_closure``): the default keeps
the engine's parameters as they were, "geometric" maps to the engine's ``sj_geom = 1``, and a
cut specimen refuses it (its discs straddle the joint line)."""

import numpy as np
import pydantic
import pytest

from jointlab.engine import EngineError, World
from jointlab.specimen.joint_config import JointConfig, SmoothJointConfig
from jointlab.specimen.joints import JointError, cut_joint

LAW = {"sj_kn": "11.6 GPa/m", "sj_ks": "4.5 GPa/m", "sj_fric": 0.7}


def test_default_is_incremental_and_adds_no_engine_parameter():
    law = SmoothJointConfig(**LAW)
    assert law.sj_closure == "incremental"
    assert "sj_geom" not in law.engine_params()


def test_geometric_maps_to_sj_geom_and_the_engine_takes_it():
    params = SmoothJointConfig(**LAW, sj_closure="geometric").engine_params()
    assert params["sj_geom"] == 1.0
    w = World(np.zeros((1, 2)), np.full(1, 1e-3), 2650.0)
    w.define_law("joint", "smooth_joint", **params)
    with pytest.raises(EngineError, match="sj_geom"):
        w.define_law("bad", "smooth_joint", **(params | {"sj_geom": 2.0}))


def test_unknown_closure_mode_is_a_validation_error():
    with pytest.raises(pydantic.ValidationError, match="sj_closure"):
        SmoothJointConfig(**LAW, sj_closure="absolute")


def test_geometric_closure_needs_shear_box_genesis():
    law = {**LAW, "sj_closure": "geometric"}
    JointConfig(law=law, method="shear_box")
    JointConfig(law=LAW, method="cut")
    with pytest.raises(pydantic.ValidationError, match="needs method = 'shear_box'"):
        JointConfig(law=law, method="cut")
    # The lower-level cut refuses it before touching the specimen.
    with pytest.raises(JointError, match="needs method = 'shear_box'"):
        cut_joint(None, [[0.0, 0.0], [1.0, 0.0]], SmoothJointConfig(**law))


def test_a_shear_test_closes_a_shear_box_joint_geometrically_by_default():
    # docs/shear.md, "Closure mode": in a shear test the incremental mode sinks and interlocks
    # a shear box joint, so there the default is geometric; a cut joint (which refuses it), an
    # explicit choice and every other use of the law keep what they had.
    from jointlab.lab.shear_config import ShearConfig

    base = {
        "specimen": {"width": "30 mm", "height": "20 mm", "r_min": "0.4 mm", "r_max": "0.6 mm"},
        "normal": {"stress": "1 MPa"},
        "shearing": {"displacement": "1 mm"},
    }

    def closure(joint):
        return ShearConfig.model_validate({**base, "joint": joint}).joint.law.sj_closure

    assert closure({"law": LAW}) == "geometric"  # method defaults to shear_box
    assert closure({"method": "shear_box", "law": LAW}) == "geometric"
    assert closure({"method": "cut", "law": LAW}) == "incremental"
    assert closure({"law": {**LAW, "sj_closure": "incremental"}}) == "incremental"
    assert closure(JointConfig(law=LAW)) == "geometric"
    assert closure(JointConfig(law={**LAW, "sj_closure": "incremental"})) == "incremental"
    assert closure({"law": SmoothJointConfig(**LAW)}) == "geometric"
    # Outside the shear test the joint's own default is unchanged.
    assert JointConfig(law=LAW).law.sj_closure == "incremental"
