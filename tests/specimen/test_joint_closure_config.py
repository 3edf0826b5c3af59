"""The smooth joint's closure mode in the config (``joint.law.sj_closure``): the default,
PFC's "incremental", keeps the engine's ``sj_geom = False``, "geometric" maps to ``sj_geom =
True`` (a cut joint's reference surfaces: tests/specimen/test_cut_joints.py)."""

import numpy as np
import pydantic
import pytest

from jointlab.engine import EngineError, World
from jointlab.specimen.joint_config import SmoothJointConfig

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
